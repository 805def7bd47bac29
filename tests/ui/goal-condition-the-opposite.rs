//! A goal written the other way round: `m_place` ends with `put`, whose model leaves the shelf
//! at `p`, where `shelf(s) != p` is false whatever the state.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Shelves.
        type Shelf = { s1 };
        /// Places.
        type Place = { home, packing };
        /// Where shelf `s` is.
        shelf(s: Shelf) -> Place = home;
    }
    action! {
        /// `r` puts `s` down at `p`.
        put(r: Robot, s: Shelf, p: Place)
        eff { shelf(s) = p; }
    }
    goal! {
        /// Shelf `s` is at `p`.
        placed(s: Shelf, p: Place) = shelf(s) != p;
    }
    method! {
        /// Put it there.
        m_place(s: Shelf, p: Place, r: Robot) for placed(s, p) {
            put(r, s, p);
        }
    }
}

fn main() {}
