//! Near-misses of the race between concurrent branches, which must compile without one: the
//! robot reserved (`reserves: r`), the robot given by the task, a robot the precondition
//! fixes from the shelf (`carrier(s) == r`), a method only one branch reaches, and a free
//! parameter that keys nothing the method changes.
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
        /// Which robot carries shelf `s`.
        carrier(s: Shelf) -> Robot | nil = nil;
        /// Whether shelf `s` was counted.
        counted(s: Shelf) -> bool = false;
    }
    action! {
        /// Drive `r` to `p`.
        drive(r: Robot, p: Place) pre: true eff { at(r) = p; }
        /// `r` picks up `s`.
        pick(r: Robot, s: Shelf) pre: holding(r) == nil eff { holding(r) = s; }
        /// Count `s`, with `r`'s scanner.
        count(r: Robot, s: Shelf) pre: true eff { counted(s) = true; }
    }
    task! {
        /// Fetch `s`.
        fetch(s: Shelf);
        /// Fetch `s` with `r`.
        fetch_with(s: Shelf, r: Robot);
        /// Bring `s` home, with whichever robot carries it.
        bring(s: Shelf);
        /// Count `s`.
        tally(s: Shelf);
        /// Park some robot.
        park();
        /// All at once.
        all();
    }
    method! {
        /// Some robot, held while it works.
        m_fetch(s: Shelf, r: Robot) for fetch(s) reserves: r pre: holding(r) == nil {
            drive(r, s_place);
            pick(r, s)
        }
        /// The robot given.
        m_fetch_with(s: Shelf, r: Robot) for fetch_with(s, r) {
            drive(r, s_place);
            pick(r, s)
        }
        /// The robot that carries it.
        m_bring(s: Shelf, r: Robot) for bring(s) pre: carrier(s) == r { drive(r, home) }
        /// Any robot's scanner: what changes is keyed by the shelf.
        m_tally(s: Shelf, r: Robot) for tally(s) { count(r, s) }
        /// Some robot, from one branch only.
        m_park(r: Robot) for park() { drive(r, home) }
        /// Branches that share only what is safe.
        m_all() for all() {
            concurrent! {
                { fetch(s1); fetch_with(s1, r1); bring(s1); tally(s1); park() }
                { fetch(s2); fetch_with(s2, r2); bring(s2); tally(s2) }
            }
        }
    }
}

fn main() {}
