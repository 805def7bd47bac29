//! A rigid relation that names every dock but one: `d4` was added to the type and not to the
//! roads, so no robot can ever reach it.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Docks.
        type Dock = { d1, d2, d3, d4 };
        /// Where robot `r` is.
        at(r: Robot) -> Dock = d1;
        /// The roads between docks.
        rigid road(a: Dock, b: Dock) = { (d1, d2), (d2, d1), (d2, d3), (d3, d2) };
    }
    action! {
        /// Drive `r` to `b`.
        drive(r: Robot, b: Dock);
    }
    task! {
        /// Bring `r` to `b`.
        go(r: Robot, b: Dock);
    }
    method! {
        /// One road away.
        m_go(r: Robot, b: Dock) for go(r, b) pre: road(at(r), b) { drive(r, b) }
    }
}

fn main() {}
