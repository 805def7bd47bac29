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
        /// Get `r` to `l`.
        go(r: Robot, l: Location);
    }
    method! {
        /// Move, or not, by a test of constants.
        m_go(r: Robot, l: Location) for go(r, l) {
            if !false { move_to(r, l) }
        }
    }
}

fn main() {}
