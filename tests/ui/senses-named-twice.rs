//! A variable named twice in one `senses:`: the error says where the first is.

#[rae_macros::domain]
mod d {
    state! {
        /// Places.
        type Place = { dock, ward };
        /// Carts.
        type Cart = { c1 };
        /// Where cart `c` is.
        pos(c: Cart) -> Place | nil = nil;
        /// Whether `p` has been looked at.
        view(p: Place) -> bool = false;
    }
    action! {
        /// Look at `p`.
        look(p: Place)
        senses: pos, view, pos;
    }
}

fn main() {}
