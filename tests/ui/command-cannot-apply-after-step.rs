//! The wrong argument to a subtask: every method of `goto(r, p)` ends with `at(r) == p`, so
//! `lift(r, s, l)`, which needs the robot where the shelf is, cannot apply after `goto(r, p)`.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Shelves.
        type Shelf = { s1 };
        /// Places.
        type Place = { home, aisle, packing };
        /// Where robot `r` is.
        at(r: Robot) -> Place = home;
        /// Where shelf `s` is: at a place, or on a robot.
        shelf(s: Shelf) -> Place | Robot = aisle;
    }
    action! {
        /// `r` drives to `p`.
        drive(r: Robot, p: Place)
        pre: at(r) != p
        eff { at(r) = p; }
        /// `r` lifts `s` at `p`.
        lift(r: Robot, s: Shelf, p: Place)
        pre: at(r) == p && shelf(s) == p
        eff { shelf(s) = r; }
        /// `r` puts `s` down at `p`.
        put(r: Robot, s: Shelf, p: Place)
        eff { shelf(s) = p; }
    }
    task! {
        /// `r` goes to `p`.
        goto(r: Robot, p: Place);
    }
    goal! {
        /// Shelf `s` is at `p`.
        placed(s: Shelf, p: Place) = shelf(s) == p;
    }
    method! {
        /// Already there.
        m_here(r: Robot, p: Place) for goto(r, p) pre: at(r) == p { }
        /// Drive there.
        m_drive(r: Robot, p: Place) for goto(r, p) pre: at(r) != p { drive(r, p) }
        /// Fetch the shelf where it is, then take it to `p`.
        m_place(s: Shelf, p: Place, r: Robot) for placed(s, p) {
            if exists(|l: Place| shelf(s) == l) {
                goto(r, p);
                lift(r, s, l);
            } else {
                fail
            }
            put(r, s, p);
        }
    }
}

fn main() {}
