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
        #[external]
        go(r: Robot, l: Location);
        /// Come back: only ever a subtask, so its priority is never read.
        back(r: Robot) priority 3;
    }
    method! {
        /// Move when elsewhere.
        m_go(r: Robot, l: Location) for go(r, l)
        pre: loc(r) != l
        { move_to(r, l) }
        /// Back to `l1`.
        m_back(r: Robot) for back(r) { move_to(r, l1) }
    }
}

fn main() {}
