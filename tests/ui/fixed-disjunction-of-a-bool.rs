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
        /// Get `r` to `l` once it is charged.
        go(r: Robot, l: Location);
    }
    method! {
        /// Waits for a charge, or for no charge: it never waits.
        m_go(r: Robot, l: Location) for go(r, l) {
            wait_until(charged(r) || !charged(r));
            move_to(r, l)
        }
    }
}

fn main() {}
