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
        /// Beep `n` times: `n` can only be 2.
        beep(r: Robot, n: u8 in 2..=2);
    }
    task! {
        /// Get `r` to `l`.
        go(r: Robot, l: Location);
    }
    method! {
        /// Move when elsewhere.
        m_go(r: Robot, l: Location) for go(r, l)
        pre: loc(r) != l
        { move_to(r, l) }
        /// Beep where it is.
        m_beep(r: Robot, l: Location) for go(r, l) { beep(r, 2) }
    }
}

fn main() {}
