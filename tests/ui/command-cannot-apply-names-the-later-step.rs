//! Two steps swapped where the `pre:` fixes the robot at the dock: `lift` cannot apply, and its
//! warning names the `drive` after it, which makes what `lift` needs hold.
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
    }
    method! {
        /// Lift, then drive: the other way round.
        m_fetch(r: Robot, s: Shelf) for fetch(r, s) pre: at(r) == dock && shelf(s) == aisle {
            lift(r, s, aisle);
            drive(r, aisle);
        }
    }
}

fn main() {}
