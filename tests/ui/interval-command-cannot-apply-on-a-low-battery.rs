//! Integers are followed as intervals: the `pre:` says the battery is below 30, each `roll`
//! lowers it by 5, so `sprint`, whose model needs a full battery, cannot apply after them,
//! neither after a loop of rolls nor after a subtask whose methods only roll.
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
        /// `r` sprints back to the dock: it needs a full battery.
        sprint(r: Robot)
        pre: battery(r) == 100
        eff { at(r) = dock; }
    }
    task! {
        /// `r` delivers.
        deliver(r: Robot);
        /// `r` goes to `p`.
        goto(r: Robot, p: Place);
    }
    method! {
        /// Roll out, sprint back.
        m_out(r: Robot) for deliver(r) pre: battery(r) < 30 && at(r) == dock {
            roll(r, aisle);
            sprint(r);
        }
        /// Roll until in the aisle, sprint back.
        m_loop(r: Robot) for deliver(r) pre: battery(r) < 30 {
            while at(r) != aisle { roll(r, aisle) }
            sprint(r);
        }
        /// Go there, sprint back.
        m_sub(r: Robot) for deliver(r) pre: battery(r) < 30 {
            goto(r, aisle);
            sprint(r);
        }
        /// Already there.
        m_here(r: Robot, p: Place) for goto(r, p) pre: at(r) == p { }
        /// Roll there.
        m_roll(r: Robot, p: Place) for goto(r, p) pre: at(r) != p { roll(r, p) }
    }
}

fn main() {}
