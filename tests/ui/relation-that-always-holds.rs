//! A relation that lists every robot with every shelf: each test of it is always true, so
//! `serves(r, s)` in the `pre:` chooses nothing.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Shelves.
        type Shelf = { s1, s2, s3 };
        /// Which robots may handle which shelf.
        rigid serves(r: Robot, s: Shelf) = { (r1, s1), (r2, s1), (r1, s2), (r2, s2), (r1, s3), (r2, s3) };
    }
    action! {
        /// `r` carries `s`.
        carry(r: Robot, s: Shelf);
    }
    task! {
        /// Carry `s`.
        #[external]
        move_shelf(s: Shelf);
    }
    method! {
        /// A robot that serves the shelf carries it.
        m_move(s: Shelf, r: Robot) for move_shelf(s) pre: serves(r, s) {
            carry(r, s)
        }
    }
}

fn main() {}
