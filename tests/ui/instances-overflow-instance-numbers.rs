#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Locations.
        type Location = 300;
        /// Where robot `r` is.
        loc(r: Robot) -> Location | nowhere = nowhere;
    }
    action! {
        /// Move `r` to `l`.
        move_to(r: Robot, l: Location);
    }
    task! {
        /// Get `r` going.
        go(r: Robot);
    }
    method! {
        /// Anywhere else: three instances (`l` is free), three operations (a command, `r`, `l`).
        m_go(r: Robot, l: Location, a: Location, b: Location) for go(r)
        pre: loc(r) != l && a != b
        {
            move_to(r, l)
        }
        /// One instance; the test and the longer branch make 8 operations.
        m_stay(r: Robot) for go(r) {
            if loc(r) == nowhere {
                move_to(r, loc(r))
            }
        }
    }
}

fn main() {}
