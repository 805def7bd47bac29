//! A command may declare how many ticks it may run: `timeout N`, read back by `Domain::timeout`.

#[rae_macros::domain]
mod d {
    state! {
        /// Locations.
        type Location = { loc1 };
    }
    action! {
        /// Go to `l`; gives up after 20 ticks.
        move_to(l: Location) timeout 20;
        /// Sound the siren: no limit.
        siren();
        /// A model after the limit.
        halt() timeout 3 pre: true;
    }
}

use d::*;
use rae_core::Domain as _;

fn main() {
    assert_eq!(Domain::timeout(&Command::MoveTo { l: LOC1 }), Some(20));
    assert_eq!(Domain::timeout(&Command::Siren {}), None);
    assert_eq!(Domain::timeout(&Command::Halt {}), Some(3));
}
