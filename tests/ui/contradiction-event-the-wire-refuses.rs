#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Locations.
        type Location = { l1, l2 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = l1;
    }
    action! {
        /// Move `r` to `l`.
        move_to(r: Robot, l: Location);
    }
    task! {
        /// Get `r` to `l`: the platform may ask for it.
        #[external]
        go(r: Robot, l: Location);
    }
    event! {
        /// An alarm at `l`: not marked, so a link refuses it.
        alarm(l: Location);
    }
    method! {
        /// Move when elsewhere.
        m_go(r: Robot, l: Location) for go(r, l)
        pre: loc(r) != l
        { move_to(r, l) }
        /// Send `r1` to the alarm.
        m_alarm(l: Location) for alarm(l) { go(r1, l) }
    }
}

fn main() {}
