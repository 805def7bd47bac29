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
        /// Robot `r` is at `l`, charged.
        at(r: Robot, l: Location) = loc(r) == l && charged(r);
    }
    method! {
        /// Starts only where the robot is at `l` and charged: where the goal holds already.
        m_at(r: Robot, l: Location) for at(r, l)
        pre: charged(r) && loc(r) == l
        { move_to(r, l) }
    }
}

fn main() {}
