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
        /// Get `r` to `l2`.
        go(r: Robot);
    }
    goal! {
        /// `r` is at `l`: no method serves it, so `achieve` can only find it true already.
        at(r: Robot, l: Location) = loc(r) == l;
    }
    method! {
        /// Be at `l2`.
        m_go(r: Robot) for go(r) { achieve(at(r, l2)) }
    }
}

fn main() {}
