//! A method claims the robot, then waits for it to be free: only its own `put`, after the
//! wait, frees it, so the wait never ends.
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
        /// Whether robot `r` is claimed.
        busy(r: Robot) -> bool = false;
        /// Whether the door is open.
        door_open() -> bool = false;
    }
    action! {
        /// `r` puts `s` down at `p`, and is free again.
        put(r: Robot, s: Shelf, p: Place)
        eff { busy(r) = false; }
    }
    task! {
        /// Bring `s` to `p`.
        bring(s: Shelf, p: Place);
    }
    method! {
        /// Claim, wait for the door, put.
        m_bring(s: Shelf, p: Place, r: Robot) for bring(s, p) reserves: r pre: !busy(r) {
            busy(r) = true;
            wait_until(door_open() && !busy(r));
            put(r, s, p);
        }
    }
}

fn main() {}
