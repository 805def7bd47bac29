//! A step moved above the one it needs, after an `if` whose subtask may move the robot: `lift`
//! needs the robot in the aisle, which nothing before it makes hold (`recharge` may take it to
//! the dock), and the guarded `drive` after it makes exactly that hold.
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
        /// Battery of robot `r`, in percent.
        battery(r: Robot) -> u8 in 0..=100 = 100;
    }
    action! {
        /// `r` drives to `p`.
        drive(r: Robot, p: Place)
        pre: at(r) != p
        eff { at(r) = p; }
        /// `r` charges on the dock.
        plug(r: Robot)
        pre: at(r) == dock
        eff { battery(r) = 100; }
        /// `r` lifts `s` at `p`.
        lift(r: Robot, s: Shelf, p: Place)
        pre: at(r) == p && shelf(s) == p
        eff { shelf(s) = r; }
    }
    task! {
        /// `r` fetches `s`.
        fetch(r: Robot, s: Shelf);
        /// `r` has charge enough.
        recharge(r: Robot);
    }
    method! {
        /// Charge if low, lift, drive to the aisle: the lift belongs after the drive.
        m_fetch(r: Robot, s: Shelf) for fetch(r, s) pre: shelf(s) == aisle {
            if battery(r) < 40 {
                recharge(r)
            }
            lift(r, s, aisle);
            if at(r) != aisle {
                drive(r, aisle)
            }
        }
        /// Charged enough.
        m_charged(r: Robot) for recharge(r) pre: battery(r) >= 40 { }
        /// To the dock and charge.
        m_plug(r: Robot) for recharge(r) pre: battery(r) < 40 {
            if at(r) != dock {
                drive(r, dock)
            }
            plug(r)
        }
    }
}

fn main() {}
