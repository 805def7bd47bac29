//! A branch copied and its argument left unchanged: both branches bring the same shelf.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Shelves.
        type Shelf = { s1, s2 };
        /// Places.
        type Place = { home, packing };
        /// Where shelf `s` is.
        shelf(s: Shelf) -> Place = home;
    }
    action! {
        /// Carry `s` to `p`.
        carry(s: Shelf, p: Place);
    }
    task! {
        /// Bring `s` to `p`.
        bring(s: Shelf, p: Place);
        /// Bring both.
        bring_two(a: Shelf, b: Shelf);
    }
    method! {
        /// Carry it.
        m_bring(s: Shelf, p: Place) for bring(s, p) { carry(s, p) }
        /// Side by side.
        #[allow(parameter_that_nothing_reads)]
        m_two(a: Shelf, b: Shelf) for bring_two(a, b) {
            concurrent! {
                { bring(a, packing) }
                { bring(a, packing) }
            }
        }
    }
}

fn main() {}
