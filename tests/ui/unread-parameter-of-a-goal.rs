//! A goal's parameter its condition does not read: `to` was written `from`, so the goal names
//! where the robot was, and the destination given is dropped.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Places.
        type Place = { home, dock };
        /// Where robot `r` is.
        loc(r: Robot) -> Place = home;
    }
    action! {
        /// Move `r` to `p`.
        move_to(r: Robot, p: Place) pre: true eff { loc(r) = p; }
    }
    goal! {
        /// Robot `r`, which was at `from`, is at `to`.
        moved(r: Robot, from: Place, to: Place) = loc(r) == from;
    }
    method! {
        /// Move there.
        m_moved(r: Robot, from: Place, to: Place) for moved(r, from, to) {
            if loc(r) == from {
                move_to(r, to)
            }
        }
    }
}

fn main() {}
