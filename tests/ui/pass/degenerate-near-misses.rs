//! Near-misses of the degenerate-declaration warnings, which must compile without one: a type
//! of one object used as a parameter, a fallback that does nothing after the real methods, an
//! empty body with a `pre:`, priorities that differ, a timeout on a command a method triggers,
//! tests that read a parameter or the state, `loop`, and an "already done" method whose test
//! is the working method's opposite, or overlaps it only in part.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// One robot, for now.
        type Robot = { r1 };
        /// Locations.
        type Location = { l1, l2 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = l1;
        /// A range of two values.
        mode(r: Robot) -> u8 in 3..=4 = 3;
        /// Battery of `r`, in percent.
        battery(r: Robot) -> u8 in 0..=100 = 100;
    }
    action! {
        /// Move `r` to `l`; the platform answers within 20 ticks.
        move_to(r: Robot, l: Location) timeout 20;
        /// Charge `r` to full.
        plug(r: Robot) eff { battery(r) = 100; }
    }
    task! {
        /// Get `r` to `l`.
        go(r: Robot, l: Location);
        /// Patrol for ever.
        patrol(r: Robot) priority 1;
        /// Charge enough for a round.
        recharge(r: Robot);
        /// Charge enough for a long round.
        top_up(r: Robot);
    }
    event! {
        /// An alarm at `l`: before the tasks.
        alarm(l: Location) priority 5;
    }
    method! {
        /// Nothing to do when there.
        m_there(r: Robot, l: Location) for go(r, l) pre: loc(r) == l {}
        /// Move when elsewhere.
        m_go(r: Robot, l: Location) for go(r, l) {
            if l != l1 || mode(r) == 4 { move_to(r, l) }
        }
        /// When both failed, give up quietly.
        m_give_up(r: Robot, l: Location) for go(r, l) {}
        /// Round and round.
        m_patrol(r: Robot) for patrol(r) {
            loop { move_to(r, l2); move_to(r, l1) }
        }
        /// Go to the alarm.
        m_alarm(r: Robot, l: Location) for alarm(l) { go(r, l) }
        /// Charged enough: the opposite of the next method's test.
        m_charged(r: Robot) for recharge(r) pre: battery(r) >= 40 {}
        /// Low: charge.
        m_recharge(r: Robot) for recharge(r) pre: battery(r) < 40 { plug(r) }
        /// Full enough for now: overlaps the next method's test, not all of it.
        m_full(r: Robot) for top_up(r) pre: battery(r) >= 30 {}
        /// Low: charge.
        m_top_up(r: Robot) for top_up(r) pre: battery(r) < 80 { plug(r) }
    }
}

fn main() {}
