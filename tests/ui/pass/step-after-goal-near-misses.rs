//! Near misses of "this step never runs" after a goal's command: a command that makes only part
//! of the goal hold, one that puts the shelf elsewhere, and the same steps in a method for a
//! task (no goal monitors it).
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
        /// Whether shelf `s` is checked.
        checked(s: Shelf) -> bool = false;
        /// Whether robot `r` is claimed.
        busy(r: Robot) -> bool = false;
    }
    action! {
        /// `r` puts `s` down at `p`.
        put(r: Robot, s: Shelf, p: Place)
        eff { shelf(s) = p; }
        /// `r` checks `s`.
        check(r: Robot, s: Shelf)
        eff { checked(s) = true; }
    }
    task! {
        /// Put `s` at `p`.
        stow(s: Shelf, p: Place);
    }
    goal! {
        /// Shelf `s` is at `p`, checked.
        done(s: Shelf, p: Place) = shelf(s) == p && checked(s);
        /// Shelf `s` is at `p`.
        placed(s: Shelf, p: Place) = shelf(s) == p;
    }
    method! {
        /// Put, then check: `put` alone does not make the goal hold.
        m_done(s: Shelf, p: Place, r: Robot) for done(s, p) pre: !busy(r) {
            put(r, s, p);
            check(r, s);
        }
        /// Through home first: the first `put` leaves the shelf at home, not at `p`.
        m_placed(s: Shelf, p: Place, r: Robot) for placed(s, p) pre: !busy(r) {
            put(r, s, home);
            busy(r) = true;
            put(r, s, p);
        }
        /// A task: nothing ends it early.
        m_stow(s: Shelf, p: Place, r: Robot) for stow(s, p) reserves: r pre: !busy(r) {
            busy(r) = true;
            put(r, s, p);
            busy(r) = false;
        }
    }
}

fn main() {}
