//! What the check of detours tried first must not report: the retry declared after what it
//! retries, a special case first where the later method's command cannot apply (no charge
//! left, `drive` needs some), a method first that applies where the later does not, and a
//! detour meant, allowed at its site.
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
        /// Charge of robot `r`.
        charge(r: Robot) -> u8 in 0..=3 = 3;
    }
    action! {
        /// `r` drives to `p`.
        drive(r: Robot, p: Place)
        pre: at(r) != p && charge(r) >= 1
        eff { at(r) = p; charge(r) = charge(r) - 1; }
        /// `r` charges where it is.
        fill(r: Robot)
        eff { charge(r) = 3; }
    }
    task! {
        /// `r` goes to `p`.
        #[external]
        goto(r: Robot, p: Place);
        /// `r` goes to `p`, by the dock when it can.
        #[external]
        tour(r: Robot, p: Place);
    }
    method! {
        /// Empty: charge first, then there.
        m_fill(r: Robot, p: Place) for goto(r, p)
        pre: at(r) != p && charge(r) == 0
        {
            fill(r);
            drive(r, p)
        }
        /// Charge and show the dock on the way, wherever it is.
        m_show(r: Robot, p: Place) for goto(r, p)
        {
            fill(r);
            drive(r, dock);
            drive(r, p)
        }
        /// Straight there.
        m_drive(r: Robot, p: Place) for goto(r, p)
        pre: at(r) != p
        {
            drive(r, p)
        }
        /// The retry: back to the dock first, then there.
        m_via_dock(r: Robot, p: Place) for goto(r, p)
        pre: at(r) != p && at(r) != dock && p != dock
        {
            drive(r, dock);
            drive(r, p)
        }
        /// By the dock first, meant.
        #[allow(detour_tried_first)]
        m_tour_dock(r: Robot, p: Place) for tour(r, p)
        pre: at(r) != p && at(r) != dock && p != dock
        {
            drive(r, dock);
            drive(r, p)
        }
        /// Straight there.
        m_tour(r: Robot, p: Place) for tour(r, p)
        pre: at(r) != p
        {
            drive(r, p)
        }
    }
}

fn main() {}
