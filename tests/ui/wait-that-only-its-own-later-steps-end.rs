//! A wait that only the method's own later step can end: `m_go` waits for the lift to be
//! its own (`== r`, meant `== nil`), and the only step giving `lift_user()` the robot `r`,
//! which `m_go` reserves, is its own take after the wait.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Floors.
        type Floor = { f1, f2 };
        /// Who rides the one lift.
        lift_user() -> Robot | nil = nil;
        /// Where robot `r` is.
        at(r: Robot) -> Floor = f1;
    }
    action! {
        /// `r` rides the lift to `f`.
        ride(r: Robot, f: Floor)
        eff { at(r) = f; }
    }
    task! {
        /// `r` goes to `f`.
        go(r: Robot, f: Floor);
    }
    method! {
        /// Waits for the lift, takes it, rides, gives it back.
        m_go(r: Robot, f: Floor) for go(r, f) reserves: r {
            wait_until(lift_user() == r);
            lift_user() = r;
            ride(r, f);
            lift_user() = nil;
        }
    }
}

fn main() {}
