//! `senses:` names whole state variables, not cells.

#[rae_macros::domain]
mod d {
    state! {
        /// Places.
        type Place = { dock, ward };
        /// Carts.
        type Cart = { c1 };
        /// Where cart `c` is.
        pos(c: Cart) -> Place | nil = nil;
    }
    action! {
        /// Look for `c`.
        look(c: Cart) senses: pos(c);
    }
}

fn main() {}
