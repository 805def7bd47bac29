//! Only commands have models: a task's `senses:` is an error.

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
        look(p: Place) senses: pos;
    }
    task! {
        /// Find the carts at `p`.
        find(p: Place) senses: pos;
    }
    method! {
        /// Look.
        m_find(p: Place) for find(p) { look(p) }
    }
}

fn main() {}
