//! What following integers as intervals must not report: a charge between the low battery
//! and the sprint, a `pre:` whose bound allows the sprint, a loop whose rounds may charge, a
//! subtask that may charge, and a test in the body that settles the bound.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Places.
        type Place = { dock, aisle };
        /// Where robot `r` is.
        at(r: Robot) -> Place = dock;
        /// Charge left, in percent.
        battery(r: Robot) -> u8 in 0..=100 = 100;
    }
    action! {
        /// `r` rolls to `p` on its battery.
        roll(r: Robot, p: Place)
        pre: at(r) != p && battery(r) >= 5
        eff { at(r) = p; battery(r) = battery(r) - 5; }
        /// `r` charges fully.
        charge(r: Robot)
        eff { battery(r) = 100; }
        /// `r` sprints back to the dock: it needs a full battery.
        sprint(r: Robot)
        pre: battery(r) == 100
        eff { at(r) = dock; }
    }
    task! {
        /// `r` delivers.
        deliver(r: Robot);
        /// `r` gets ready.
        ready(r: Robot);
    }
    method! {
        /// Roll out, charge, sprint back.
        m_charged(r: Robot) for deliver(r) pre: battery(r) < 30 && at(r) == dock {
            roll(r, aisle);
            charge(r);
            sprint(r);
        }
        /// Full enough to start with.
        m_full(r: Robot) for deliver(r) pre: battery(r) > 90 {
            sprint(r);
        }
        /// Rolls and charges, round after round.
        m_loop(r: Robot) for deliver(r) pre: battery(r) < 30 {
            while at(r) != aisle { roll(r, aisle); charge(r) }
            sprint(r);
        }
        /// A subtask that may charge.
        m_ready(r: Robot) for deliver(r) pre: battery(r) < 30 {
            ready(r);
            sprint(r);
        }
        /// A test in the body: only a full robot sprints.
        m_test(r: Robot) for deliver(r) pre: at(r) == aisle {
            if battery(r) == 100 { sprint(r) } else { charge(r); sprint(r) }
        }
        /// Charge to get ready.
        m_ready_charge(r: Robot) for ready(r) { charge(r) }
    }
}

fn main() {}
