//! Near misses of the unread-parameter and same-branch warnings: branches that differ, a
//! parameter the task binds that a method ignores on purpose (no other of its type is read), a
//! parameter read only by a clause, and an `allow` on the method.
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
        /// Whether robot `r` is free.
        free(r: Robot) -> bool = true;
    }
    action! {
        /// Carry `s` to `p`.
        carry(s: Shelf, p: Place);
    }
    task! {
        /// Bring `s` to `p` with `r`.
        bring(r: Robot, s: Shelf, p: Place);
        /// Bring both.
        bring_two(a: Shelf, b: Shelf);
        /// Bring one, say which was asked for.
        bring_one(a: Shelf, b: Shelf);
    }
    method! {
        /// Already there: the robot does not matter.
        m_there(r: Robot, s: Shelf, p: Place) for bring(r, s, p) pre: shelf(s) == p { }
        /// Carry it, when the robot is free (a task's parameter no method read would be warned).
        m_bring(r: Robot, s: Shelf, p: Place) for bring(r, s, p) pre: shelf(s) != p && free(r) {
            carry(s, p)
        }
        /// Side by side, with any free robot.
        m_two(a: Shelf, b: Shelf, r: Robot) for bring_two(a, b) pre: free(r) {
            concurrent! {
                { bring(r, a, packing) }
                { bring(r, b, packing) }
            }
        }
        /// Only the first for now.
        #[allow(parameter_that_nothing_reads)]
        m_one(a: Shelf, b: Shelf) for bring_one(a, b) { bring(r1, a, packing) }
    }
}

fn main() {}
