//! Two steps swapped where the later one is a subtask: `lift` needs the robot in the aisle,
//! which nothing before it makes hold, and `goto(r, aisle)` after it, every method of which
//! ends with the robot there and none of which needs the shelf, makes exactly that hold.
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
    }
    action! {
        /// `r` drives to `p`.
        drive(r: Robot, p: Place)
        pre: at(r) != p
        eff { at(r) = p; }
        /// `r` lifts `s` at `p`.
        lift(r: Robot, s: Shelf, p: Place)
        pre: at(r) == p && shelf(s) == p
        eff { shelf(s) = r; }
    }
    task! {
        /// `r` fetches `s`.
        fetch(r: Robot, s: Shelf);
        /// `r` goes to `p`.
        goto(r: Robot, p: Place);
    }
    method! {
        /// Lift, then go to the aisle: the other way round.
        m_fetch(r: Robot, s: Shelf) for fetch(r, s) pre: shelf(s) == aisle {
            lift(r, s, aisle);
            goto(r, aisle);
        }
        /// There already.
        m_here(r: Robot, p: Place) for goto(r, p) pre: at(r) == p { }
        /// Drive there.
        m_drive(r: Robot, p: Place) for goto(r, p) pre: at(r) != p {
            drive(r, p)
        }
    }
}

fn main() {}
