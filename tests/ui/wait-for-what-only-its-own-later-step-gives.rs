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
    }
    task! {
        /// Charge `r`.
        #[external]
        recharge(r: Robot);
    }
    method! {
        /// Wait for the dock, take it, charge, give it back: the wait is the wrong way round.
        m_recharge(r: Robot) for recharge(r) {
            wait_until(dock_user() != nil);
            dock_user() = r;
            plug(r);
            dock_user() = nil
        }
    }
}

fn main() {}
