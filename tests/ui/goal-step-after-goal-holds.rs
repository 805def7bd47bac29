//! A clean-up step after the command that makes the method's goal hold: the goal's monitoring
//! ends the method when `put` is done, so `busy(r) = false` never runs.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Shelves.
        type Shelf = { s1 };
        /// Places.
        type Place = { home, packing };
        /// Where shelf `s` is.
        shelf(s: Shelf) -> Place = home;
        /// Whether robot `r` is claimed.
        busy(r: Robot) -> bool = false;
    }
    action! {
        /// `r` puts `s` down at `p`.
        put(r: Robot, s: Shelf, p: Place)
        eff { shelf(s) = p; }
    }
    goal! {
        /// Shelf `s` is at `p`.
        placed(s: Shelf, p: Place) = shelf(s) == p;
    }
    method! {
        /// Claim a free robot, put the shelf, free the robot.
        m_place(s: Shelf, p: Place, r: Robot) for placed(s, p) reserves: r pre: !busy(r) {
            busy(r) = true;
            put(r, s, p);
            busy(r) = false;
        }
    }
}

fn main() {}
