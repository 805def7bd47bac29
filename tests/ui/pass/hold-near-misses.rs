//! What compiles beside `hold-taken-*.rs` and `wait-that-only-its-own-later-steps-end.rs`: a
//! hold given back on every way (one through a subtask); a hold taken by one task and given back
//! by another (`board` then `leave`); a take without a wait in a task that runs on one stack
//! only; a take after the wait in a task from outside; a wait for the lift to be the robot's
//! where another method, which does not reserve the robot, may give it; a hold kept on one way
//! on purpose, silenced with `#[allow(hold_taken_and_not_given_back)]`.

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
        #[external]
        go(r: Robot, f: Floor);
        /// `r` boards the lift.
        board(r: Robot);
        /// `r` leaves the lift.
        leave(r: Robot);
        /// The lift is free again.
        free();
        /// `r` rides when the lift is sent for it.
        wait_ride(r: Robot, f: Floor);
        /// The lift is sent for `r`.
        send(r: Robot);
    }
    method! {
        /// Waits, takes, rides if it must, gives back on both ways.
        m_go(r: Robot, f: Floor) for go(r, f) reserves: r {
            wait_until(lift_user() == nil);
            lift_user() = r;
            if at(r) != f {
                ride(r, f);
                lift_user() = nil;
            } else {
                free();
            }
        }
        /// Gives the lift back.
        m_free() for free() { lift_user() = nil; }
        /// Takes the lift, no wait: `board` runs on one stack only.
        m_board(r: Robot) for board(r) reserves: r { lift_user() = r; }
        /// Gives it back.
        m_leave(r: Robot) for leave(r) reserves: r { lift_user() = nil; }
        /// Waits for the lift to be sent for `r`.
        m_wait_ride(r: Robot, f: Floor) for wait_ride(r, f) reserves: r {
            wait_until(lift_user() == r);
            ride(r, f);
            lift_user() = nil;
        }
        /// Keeps the lift on one way, on purpose: silenced at its site.
        #[allow(hold_taken_and_not_given_back)]
        m_keep(r: Robot) for leave(r) reserves: r {
            wait_until(lift_user() == nil);
            lift_user() = r;
            if at(r) == f1 {
                lift_user() = nil;
            }
        }
        /// Sends the lift for `r`, which it does not hold.
        m_send(r: Robot) for send(r) { lift_user() = r; }
    }
}

fn main() {}
