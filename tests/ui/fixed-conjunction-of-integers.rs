#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Locations.
        type Location = { l1, l2, l3 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = l1;
        /// Where robot `r` is to be, if anywhere.
        target(r: Robot) -> Location | nowhere = nowhere;
        /// Battery of `r`.
        battery(r: Robot) -> u8 in 0..=100 = 100;
    }
    action! {
        /// Move `r` to `l`.
        move_to(r: Robot, l: Location);
    }
    task! {
        /// Get `r` to `l`.
        go(r: Robot, l: Location);
    }
    method! {
        /// Low and high at once: never.
        m_go(r: Robot, l: Location) for go(r, l)
        pre: battery(r) < 10 && battery(r) > 20
        { move_to(r, l) }
    }
}

fn main() {}
