//! Parameters that nothing reads: `b`, bound by the task, where `a` of its type is read in its
//! place; and `r`, which RAE would choose for nothing.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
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
        /// Carry it, with some robot.
        m_bring(s: Shelf, p: Place, r: Robot) for bring(s, p) { carry(s, p) }
        /// One after the other.
        m_two(a: Shelf, b: Shelf) for bring_two(a, b) {
            bring(a, packing);
            bring(a, home)
        }
    }
}

fn main() {}
