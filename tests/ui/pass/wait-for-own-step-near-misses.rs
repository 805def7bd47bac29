//! Near-misses of the wait for what only the waiting method's later step gives: the wait for
//! the dock to be free (it starts free), and a wait for the dock to be taken, which another
//! method does.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// The robot on the one charging dock, if any.
        dock_user() -> Robot | nil = nil;
        /// Battery of `r`, in percent.
        battery(r: Robot) -> u8 in 0..=100 = 100;
    }
    action! {
        /// Charge `r` to full.
        plug(r: Robot)
        eff { battery(r) = 100; }
        /// `r` sweeps the dock's floor.
        sweep(r: Robot);
    }
    task! {
        /// Charge `r`.
        #[external]
        recharge(r: Robot);
        /// Sweep the dock once someone is on it.
        #[external]
        tidy(r: Robot);
    }
    method! {
        /// Wait for the dock to be free, take it, charge, give it back.
        m_recharge(r: Robot) for recharge(r) {
            wait_until(dock_user() == nil);
            dock_user() = r;
            plug(r);
            dock_user() = nil
        }
        /// Wait until a robot charges (`m_recharge` takes the dock), then sweep.
        m_tidy(r: Robot) for tidy(r) {
            wait_until(dock_user() != nil);
            sweep(r)
        }
    }
}

fn main() {}
