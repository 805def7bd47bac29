//! Near-misses of the half-edited rigid data notes, which must compile without one: a chain
//! (`next`, whose ends have no successor or predecessor, every object named), a one-column
//! classification leaving an object out, a type of two objects one of which no tuple names
//! (the hall is next to every door, the room to none), a many-to-many relation, and a note
//! silenced at its relation.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Places along a line.
        type Place = { p1, p2, p3, p4 };
        /// Doors.
        type Door = { d1, d2, d3 };
        /// Rooms.
        type Room = { hall, room };
        /// Where the robot is.
        at() -> Place = p1;
        /// Which door is open.
        open(d: Door) -> bool = false;
        /// The next place along the line.
        rigid next(a: Place, b: Place) = { (p1, p2), (p2, p3), (p3, p4) };
        /// Doors that slide.
        rigid slides(d: Door) = { d1, d2 };
        /// Rooms next to doors.
        rigid beside(r: Room, d: Door) = { (hall, d1), (hall, d2), (hall, d3) };
        /// Which doors can be seen from which place.
        rigid sees(p: Place, d: Door) = { (p1, d1), (p1, d2), (p2, d2), (p3, d3), (p4, d1), (p4, d3) };
        /// Kept as it is until the last door is built.
        #[allow(rigid_data_that_looks_half_edited)]
        rigid built(a: Place, b: Place) = { (p1, p2), (p2, p1), (p2, p3), (p3, p2) };
    }
    action! {
        /// Step to `b`.
        step(b: Place);
        /// Open `d`.
        push(d: Door);
    }
    task! {
        /// Walk on.
        walk();
        /// Open a door seen from here.
        open_one();
    }
    method! {
        /// One step.
        m_walk() for walk() {
            if exists(|b: Place| next(at(), b) && built(at(), b)) {
                step(b)
            }
        }
        /// A door beside the hall, seen from here, that slides.
        m_open(d: Door) for open_one() pre: sees(at(), d) && beside(hall, d) && slides(d) && !open(d) {
            push(d)
        }
    }
}

fn main() {}
