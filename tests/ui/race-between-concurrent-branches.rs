//! Two branches of a `concurrent!` that may race: each fetches a shelf through `m_fetch`,
//! which chooses the robot for itself and changes where it is and what it holds, without
//! `reserves: r`: both branches may send the same robot.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Shelves.
        type Shelf = { s1, s2 };
        /// Places.
        type Place = { home, s_place };
        /// Where robot `r` is.
        at(r: Robot) -> Place = home;
        /// What robot `r` holds.
        holding(r: Robot) -> Shelf | nil = nil;
    }
    action! {
        /// Drive `r` to `p`.
        drive(r: Robot, p: Place) pre: true eff { at(r) = p; }
        /// `r` picks up `s`.
        pick(r: Robot, s: Shelf) pre: holding(r) == nil eff { holding(r) = s; }
    }
    task! {
        /// Fetch `s`.
        fetch(s: Shelf);
        /// Fetch both shelves at once.
        fetch_both();
    }
    method! {
        /// Some robot with free hands drives there and picks it up.
        m_fetch(s: Shelf, r: Robot) for fetch(s) pre: holding(r) == nil {
            drive(r, s_place);
            pick(r, s)
        }
        /// Both at once.
        m_both() for fetch_both() {
            concurrent! {
                { fetch(s1) }
                { fetch(s2) }
            }
        }
    }
}

fn main() {}
