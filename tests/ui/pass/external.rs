//! Tasks, events and goals marked `#[external]` are the only ones the wire may start; a domain
//! that marks none accepts all.
use rae_core::{Domain, Kind};

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Locations.
        type Location = { loc1, loc2 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = loc1;
    }
    action! {
        /// Move `r` to `l`.
        move_to(r: Robot, l: Location);
    }
    task! {
        /// Go to `l`, from the wire.
        #[external]
        go(r: Robot, l: Location);
        /// A step of going.
        step(r: Robot, l: Location);
    }
    event! {
        /// An alarm at `l`.
        #[external]
        alarm(l: Location);
    }
    goal! {
        /// `r` is at `l`.
        #[external]
        at(r: Robot, l: Location) = loc(r) == l;
    }
    method! {
        /// Step there.
        m_go(r: Robot, l: Location) for go(r, l) {
            step(r, l);
        }
        /// Move there.
        m_step(r: Robot, l: Location) for step(r, l) {
            move_to(r, l);
        }
        /// Go to the alarm.
        m_alarm(l: Location) for alarm(l) {
            move_to(r1, l);
        }
    }
}

#[rae_macros::domain]
mod open {
    state! {
        /// Robots.
        type Robot = { r1 };
    }
    action! {
        /// Wait.
        wait(r: Robot);
    }
    task! {
        /// Wait once.
        idle(r: Robot);
    }
    method! {
        /// Wait.
        m_idle(r: Robot) for idle(r) {
            wait(r);
        }
    }
}

fn main() {
    let go = d::Task::Go { r: d::R1, l: d::LOC2 };
    let step = d::Task::Step { r: d::R1, l: d::LOC2 };
    assert!(d::Domain::external(&go));
    assert!(!d::Domain::external(&step));
    assert!(d::Domain::external(&d::Task::Alarm { l: d::LOC1 }));
    let at = d::Task::At { r: d::R1, l: d::LOC1 };
    assert_eq!(d::Domain::kind(&at), Kind::Goal);
    assert!(d::Domain::external(&at));
    assert!(open::Domain::external(&open::Task::Idle { r: open::R1 }));
}
