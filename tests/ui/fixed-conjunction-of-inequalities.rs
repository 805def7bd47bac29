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
        /// What robot `r` is doing.
        status(r: Robot) -> idle | busy | lost = idle;
        /// Whether robot `r` is charged.
        charged(r: Robot) -> bool = false;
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
        /// At none of the three places: no robot ever is.
        m_go(r: Robot, l: Location) for go(r, l) {
            if loc(r) != l1 && loc(r) != l2 && loc(r) != l3 { move_to(r, l) }
        }
    }
}

fn main() {}
