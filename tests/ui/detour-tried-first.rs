//! A retry declared before what it retries: `m_via_dock` applies only where `m_drive` does and
//! does `m_drive`'s step after one of its own, so RAE takes the detour whenever it can.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Places.
        type Place = { dock, a, b };
        /// Where robot `r` is.
        at(r: Robot) -> Place = dock;
    }
    action! {
        /// `r` drives to `p`.
        drive(r: Robot, p: Place)
        pre: at(r) != p
        eff { at(r) = p; }
    }
    task! {
        /// `r` goes to `p`.
        #[external]
        goto(r: Robot, p: Place);
    }
    method! {
        /// Back to the dock first, then there.
        m_via_dock(r: Robot, p: Place) for goto(r, p)
        pre: at(r) != p && at(r) != dock && p != dock
        {
            drive(r, dock);
            drive(r, p)
        }
        /// Straight there.
        m_drive(r: Robot, p: Place) for goto(r, p)
        pre: at(r) != p
        {
            drive(r, p)
        }
    }
}

fn main() {}
