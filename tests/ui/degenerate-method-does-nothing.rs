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
        /// Nothing, in every state: `m_go` is never taken.
        m_nothing(r: Robot, l: Location) for go(r, l) {}
        /// Move when elsewhere.
        m_go(r: Robot, l: Location) for go(r, l)
        pre: loc(r) != l
        { move_to(r, l) }
    }
}

fn main() {}
