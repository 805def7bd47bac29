//! What a wait must forget: without a reservation another stack may move the robot while the
//! method waits, and with one, the platform may still report where it is (a command senses
//! `at`), so neither `lift` after the wait is reported.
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
        /// Where robot `r` was seen.
        spot(r: Robot) -> Place = dock;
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
        /// `r` checks where it stands.
        spot_check(r: Robot, p: Place)
        pre: spot(r) == p;
        /// The camera finds the robots.
        survey()
        senses: spot;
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
        /// Robot `r` is found.
        find(r: Robot);
    }
    method! {
        /// No reservation: another stack's `goto` may bring the robot while this one waits.
        m_fetch(s: Shelf, r: Robot) for fetch(s) pre: at(r) == dock && shelf(s) == aisle {
            wait_until(door());
            lift(r, s, aisle);
        }
        /// Reserved, but the platform reports where it was seen.
        m_find(r: Robot) for find(r) reserves: r pre: spot(r) == dock {
            wait_until(door());
            spot_check(r, aisle);
        }
        /// Another stack moves a robot.
        m_goto(r: Robot, p: Place) for goto(r, p) { drive(r, p) }
        /// Another stack opens the door, and looks.
        m_open(r: Robot) for opening() { open_door(r); survey() }
    }
}

fn main() {}
