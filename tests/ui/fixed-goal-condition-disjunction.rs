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
    goal! {
        /// Robot `r` is settled: idle, busy or lost, which it always is.
        settled(r: Robot) = status(r) == idle || status(r) == busy || status(r) == lost;
    }
    method! {
        /// Settle `r` by moving it.
        m_settle(r: Robot) for settled(r) { move_to(r, l1) }
    }
}

fn main() {}
