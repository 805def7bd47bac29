//! `senses:` names a state variable that does not exist (one letter off): did you mean.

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
        /// Look at `p`.
        look(p: Place) senses: poss;
    }
}

fn main() {}
