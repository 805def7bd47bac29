//! A goal's method ends with `put`, whose model forgets the effect the goal reads: the goal is
//! false when `put` runs (its method would have ended otherwise) and still false after it. The
//! `goto` before it may wait for the door, letting other stacks run, so what the state is there
//! is not known; the finding needs none of it, and is at `put`'s effects.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Shelves.
        type Shelf = { s1 };
        /// Places.
        type Place = { home, packing };
        /// Where robot `r` is.
        at(r: Robot) -> Place = home;
        /// Where shelf `s` is: at a place, or on a robot.
        shelf(s: Shelf) -> Place | Robot = home;
        /// What robot `r` carries.
        load(r: Robot) -> Shelf | nil = nil;
        /// Whether the door to `p` is open (the platform reports it).
        open(p: Place) -> bool = true;
    }
    action! {
        /// `r` drives to `p`.
        drive(r: Robot, p: Place)
        pre: at(r) != p && open(p)
        eff { at(r) = p; }
        /// `r` lifts `s` at `p`.
        lift(r: Robot, s: Shelf, p: Place)
        pre: at(r) == p && shelf(s) == p && load(r) == nil
        eff { shelf(s) = r; load(r) = s; }
        /// `r` puts `s` down at `p`.
        put(r: Robot, s: Shelf, p: Place)
        pre: at(r) == p && load(r) == s
        eff { load(r) = nil; }
    }
    task! {
        /// `r` goes to `p`.
        goto(r: Robot, p: Place);
    }
    goal! {
        /// Shelf `s` is at `p`.
        placed(s: Shelf, p: Place) = shelf(s) == p;
    }
    method! {
        /// Lift where it is, go, put.
        m_place(s: Shelf, p: Place, r: Robot, from: Place) for placed(s, p)
        reserves: r
        pre: shelf(s) == from && at(r) == from && load(r) == nil
        {
            lift(r, s, from);
            goto(r, p);
            put(r, s, p)
        }
        /// There already.
        m_here(r: Robot, p: Place) for goto(r, p) pre: at(r) == p { }
        /// Wait for the door, drive.
        m_drive(r: Robot, p: Place) for goto(r, p) pre: at(r) != p {
            wait_until(open(p));
            drive(r, p)
        }
    }
}

fn main() {}
