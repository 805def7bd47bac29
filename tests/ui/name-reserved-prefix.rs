//! A name with the generated code's prefix is refused where it is written.

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Places.
        type Place = { p1, p2 };
        /// Where `r` is.
        at(r: Robot) -> Place = p1;
    }
    action! {
        /// Moves `__rae_s` to `p`.
        go(__rae_s: Robot, p: Place);
    }
    task! {
        /// Reach `p`.
        reach(r: Robot, p: Place);
    }
    method! {
        /// Go.
        m_reach(r: Robot, p: Place) for reach(r, p) {
            go(r, p)
        }
    }
}

fn main() {}
