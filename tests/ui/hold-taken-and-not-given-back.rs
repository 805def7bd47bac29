//! A hold written by hand and given back on one way only: a robot already on its floor ends
//! `m_go` holding the lift, and every robot after it waits for ever. Warned at the take.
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
        /// Waits for the lift, takes it, rides if it must.
        m_go(r: Robot, f: Floor) for go(r, f) reserves: r {
            wait_until(lift_user() == nil);
            lift_user() = r;
            if at(r) != f {
                ride(r, f);
                lift_user() = nil;
            }
        }
    }
}

fn main() {}
