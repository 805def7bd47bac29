//! Parameters the task does not bind are enumerated in declaration order, filtered by the
//! precondition; instance numbers are stable.

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2, r3 };
        /// Locations.
        type Location = { loc1, loc2 };
        /// Whether `r` is free.
        free(r: Robot) -> bool = true;
    }
    event! {
        /// Something at `l`.
        alarm(l: Location);
    }
    method! {
        /// Any free robot, either hand.
        m_alarm(r: Robot, l: Location, left: bool) for alarm(l) pre: free(r) { }
    }
}

use d::*;
use rae_core::{Coroutine, Instances};

fn main() {
    let mut s = State::default();
    s.apply(&Fact::Free { r: R2, value: false }).unwrap();
    let all: Vec<String> = Instances::<Domain>::new(&Task::Alarm { l: LOC2 }, &s).map(|m| m.to_string()).collect();
    assert_eq!(all, ["m_alarm(r1, loc2, false)", "m_alarm(r1, loc2, true)", "m_alarm(r3, loc2, false)", "m_alarm(r3, loc2, true)"]);
    let ids: Vec<u16> = Instances::<Domain>::new(&Task::Alarm { l: LOC2 }, &s).map(|m| m.instance().0).collect();
    assert_eq!(ids, [0, 1, 4, 5]);
}
