//! Near misses of "this `wait_until` waits for ever": another method frees the robot, a command
//! that frees it is triggered elsewhere too, and a wait for what the claim does not touch.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Places.
        type Place = { home, packing };
        /// Whether robot `r` is claimed.
        busy(r: Robot) -> bool = false;
        /// Whether robot `r` is held by the operator.
        held(r: Robot) -> bool = false;
        /// Whether the door is open.
        door_open() -> bool = false;
    }
    action! {
        /// `r` parks at `p`, and is free again.
        park(r: Robot, p: Place)
        eff { busy(r) = false; held(r) = false; }
    }
    task! {
        /// Hold `r`, wait for the operator to let it go.
        hold(r: Robot);
        /// Let `r` go.
        release(r: Robot);
        /// Claim `r`, wait for the door.
        pass(r: Robot);
        /// Claim `r`, wait for it to be parked by another stack.
        claim(r: Robot);
    }
    method! {
        /// Another method (`m_release`) clears `held`.
        m_hold(r: Robot) for hold(r) {
            held(r) = true;
            wait_until(!held(r));
            park(r, home);
        }
        /// Let it go.
        m_release(r: Robot) for release(r) { held(r) = false; }
        /// The claim is not what the wait reads.
        m_pass(r: Robot) for pass(r) {
            busy(r) = true;
            wait_until(door_open());
            park(r, packing);
        }
        /// `park` frees it, and `m_release_by_parking` triggers it too.
        m_claim(r: Robot) for claim(r) {
            busy(r) = true;
            wait_until(!busy(r));
        }
        /// Parks the robot from another stack.
        m_release_by_parking(r: Robot) for release(r) pre: busy(r) { park(r, home) }
    }
}

fn main() {}
