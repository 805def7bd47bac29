//! Commands, tasks and events: their enums, display and kinds.

#[rae_macros::domain]
mod d {
    state! {
        /// Locations.
        type Location = { loc1 };
    }
    action! {
        /// Sound the siren `n` times at `l`.
        siren(l: Location, n: u8 in 1..=3);
        /// No parameters.
        halt();
    }
    task! {
        /// Patrol.
        patrol(l: Location);
    }
    event! {
        /// Fire at `l`.
        fire(l: Location);
    }
}

use d::*;
use rae_core::{Domain as _, Kind};

fn main() {
    assert_eq!(Command::Siren { l: LOC1, n: 2 }.to_string(), "siren(loc1, 2)");
    assert_eq!(Command::Halt {}.to_string(), "halt()");
    assert_eq!(Domain::kind(&Task::Patrol { l: LOC1 }), Kind::Task);
    assert_eq!(Domain::kind(&Task::Fire { l: LOC1 }), Kind::Event);
    // No method serves either yet.
    assert!(rae_core::Instances::<Domain>::new(&Task::Fire { l: LOC1 }, &State::default()).next().is_none());
}
