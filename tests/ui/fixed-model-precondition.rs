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
    }
    action! {
        /// Move `r` to `l`, from anywhere but `l1` or anywhere but `l2`: from anywhere.
        move_to(r: Robot, l: Location)
        pre: loc(r) != l1 || loc(r) != l2
        eff { loc(r) = l; }
    }
    task! {
        /// Get `r` to `l`.
        go(r: Robot, l: Location);
    }
    method! {
        /// Move.
        m_go(r: Robot, l: Location) for go(r, l) { move_to(r, l) }
    }
}

fn main() {}
