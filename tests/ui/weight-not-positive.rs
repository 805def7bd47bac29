#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Locations.
        type Location = { l1, l2 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = l1;
    }
    action! {
        /// Move `r` to `l`.
        move_to(r: Robot, l: Location)
        pre: loc(r) != l
        eff 1.0 { loc(r) = l; } | 0.0 fail
    }
    task! {
        /// Go to `l`.
        go(r: Robot, l: Location);
    }
    method! {
        /// Move there.
        m_go(r: Robot, l: Location) for go(r, l) {
            move_to(r, l)
        }
    }
}

fn main() {}
