//! A hold taken without waiting for it to be free, in a task that comes from outside (so two
//! stacks may run it at once) while `m_go` waits for the lift: `m_call` takes it anyway.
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
        #[external]
        go(r: Robot, f: Floor);
        /// `r` calls the lift to the ground floor.
        #[external]
        call(r: Robot);
    }
    method! {
        /// Waits for the lift, takes it, rides, gives it back.
        m_go(r: Robot, f: Floor) for go(r, f) reserves: r {
            wait_until(lift_user() == nil);
            lift_user() = r;
            ride(r, f);
            lift_user() = nil;
        }
        /// Takes the lift at once.
        m_call(r: Robot) for call(r) reserves: r {
            lift_user() = r;
            ride(r, f1);
            lift_user() = nil;
        }
    }
}

fn main() {}
