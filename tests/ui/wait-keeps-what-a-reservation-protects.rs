//! A wait forgets what other stacks may change, but not what the method's reservation
//! protects: `at(r)` of the reserved robot keeps the `pre:`'s `dock` across the wait for the
//! door, so `lift`, which needs the robot in the aisle, cannot apply after it.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Shelves.
        type Shelf = { s1 };
        /// Places.
        type Place = { dock, aisle };
        /// Where robot `r` is.
        at(r: Robot) -> Place = dock;
        /// Where shelf `s` is: at a place, or on a robot.
        shelf(s: Shelf) -> Place | Robot = aisle;
        /// Whether the door is open.
        door() -> bool = false;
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
        /// `r` opens the door.
        open_door(r: Robot)
        eff { door() = true; }
    }
    task! {
        /// `s` is fetched.
        fetch(s: Shelf);
        /// `r` goes to `p`.
        goto(r: Robot, p: Place);
        /// The door is opened.
        opening();
    }
    method! {
        /// A robot held by this method waits for the door, then lifts.
        m_fetch(s: Shelf, r: Robot) for fetch(s) reserves: r pre: at(r) == dock && shelf(s) == aisle {
            wait_until(door());
            lift(r, s, aisle);
        }
        /// Another stack moves only a robot it holds.
        m_goto(r: Robot, p: Place) for goto(r, p) reserves: r { drive(r, p) }
        /// Another stack opens the door.
        m_open(r: Robot) for opening() reserves: r { open_door(r) }
    }
}

fn main() {}
