//! What the check of steps in the wrong order must not report: the order the models want, a
//! pick and a drop (the drop needs what the pick did), a try that a repair and a second try
//! follow, and a `pre:` that says what the first step needs.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Shelves.
        type Shelf = { s1 };
        /// Places.
        type Place = { dock, aisle };
        /// Where robot `r` is.
        at(r: Robot) -> Place = dock;
        /// Where shelf `s` is: at a place, or on a robot.
        shelf(s: Shelf) -> Place | Robot = aisle;
        /// What robot `r` carries.
        load(r: Robot) -> Shelf | nil = nil;
    }
    action! {
        /// `r` drives to `p`.
        drive(r: Robot, p: Place)
        pre: at(r) != p
        eff { at(r) = p; }
        /// `r` lifts `s` at `p`.
        lift(r: Robot, s: Shelf, p: Place)
        pre: at(r) == p && shelf(s) == p && load(r) == nil
        eff { shelf(s) = r; load(r) = s; }
        /// `r` drops what it carries.
        drop(r: Robot, s: Shelf)
        pre: load(r) == s
        eff { load(r) = nil; shelf(s) = aisle; }
        /// `r` tries to dock: the platform says whether it did.
        try_dock(r: Robot)
        pre: at(r) == dock;
    }
    task! {
        /// `r` fetches `s`.
        fetch(r: Robot, s: Shelf);
        /// `r` docks.
        park(r: Robot);
    }
    method! {
        /// Drive, then lift.
        m_fetch(r: Robot, s: Shelf) for fetch(r, s) pre: shelf(s) == aisle && load(r) == nil {
            drive(r, aisle);
            lift(r, s, aisle);
        }
        /// Lift and drop where it stands.
        m_shake(r: Robot, s: Shelf) for fetch(r, s) pre: at(r) == aisle && shelf(s) == aisle {
            lift(r, s, aisle);
            drop(r, s);
        }
        /// Try, drive back, try again.
        m_park(r: Robot) for park(r) {
            try_dock(r);
            drive(r, dock);
            try_dock(r);
        }
        /// Already home.
        m_home(r: Robot) for park(r) pre: at(r) == dock {
            try_dock(r);
            drive(r, aisle);
        }
    }
}

fn main() {}
