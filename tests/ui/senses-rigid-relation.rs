//! `senses:` names a rigid relation: no fact changes it.

#[rae_macros::domain]
mod d {
    state! {
        /// Places.
        type Place = { dock, ward };
        /// Carts.
        type Cart = { c1 };
        /// Where cart `c` is.
        pos(c: Cart) -> Place | nil = nil;
        /// Which places are next to each other.
        rigid adjacent(a: Place, b: Place) = { (dock, ward) };
    }
    action! {
        /// Look at `p`.
        look(p: Place) senses: pos, adjacent;
    }
}

fn main() {}
