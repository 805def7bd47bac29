//! What the check of relations that always hold must not report: a relation with one tuple
//! left out, one over a type of one object ("one robot for now"), and a full one allowed at
//! its site.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Shelves.
        type Shelf = { s1, s2 };
        /// The one dock.
        type Dock = { d1 };
        /// Which robots may handle which shelf.
        rigid serves(r: Robot, s: Shelf) = { (r1, s1), (r2, s1), (r1, s2) };
        /// Which shelves dock `d` holds.
        rigid holds(d: Dock, s: Shelf) = { (d1, s1), (d1, s2) };
        /// Every robot may enter every dock, for now.
        #[allow(relation_that_always_holds)]
        rigid enters(r: Robot, s: Shelf) = { (r1, s1), (r2, s1), (r1, s2), (r2, s2) };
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
        m_move(s: Shelf, r: Robot, d: Dock) for move_shelf(s)
        pre: serves(r, s) && holds(d, s) && enters(r, s)
        {
            carry(r, s)
        }
    }
}

fn main() {}
