//! What the check of an effect its model's `pre:` makes void must not report: a `pre:` that
//! requires the other value (`open` needs the door shut), one that requires another cell, one
//! that compares with `!=`, and a flag the effect sets where the `pre:` tests another.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Doors.
        type Door = { d1, d2 };
        /// Places.
        type Place = { hall, ward };
        /// Whether door `d` is open.
        open(d: Door) -> bool = false;
        /// Where the robot is.
        at() -> Place = hall;
        /// Battery, in percent.
        battery() -> u8 in 0..=100 = 100;
    }
    action! {
        /// Opens `d`.
        open_door(d: Door)
        pre: !open(d)
        eff { open(d) = true; }
        /// Drives to `p` through open `d`.
        pass(d: Door, p: Place)
        pre: open(d) && at() != p
        eff { at() = p; }
        /// Charges to full, where it is not.
        charge()
        pre: at() == hall && battery() != 100
        eff { battery() = 100; }
        /// Opens `e` while `d` is open.
        open_second(d: Door, e: Door)
        pre: open(d) && d != e
        eff { open(e) = true; }
    }
    task! {
        /// Go to `p` through `d`.
        go(d: Door, p: Place);
    }
    method! {
        /// Open, charge, pass, open the other.
        m_go(d: Door, p: Place, e: Door) for go(d, p) pre: d != e {
            open_door(d);
            charge();
            open_second(d, e);
            pass(d, p)
        }
    }
}

fn main() {}
