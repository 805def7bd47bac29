//! What the check of steps in the wrong order must not report where an earlier step may write
//! what a command needs: an earlier guarded step that makes it hold, an earlier subtask that
//! ends with it, and a later subtask that ends with it but needs what the command did.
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
        /// `r` drops `s` where it stands.
        drop(r: Robot, s: Shelf, p: Place)
        pre: load(r) == s && at(r) == p
        eff { load(r) = nil; shelf(s) = p; }
    }
    task! {
        /// `r` brings `s` to the dock and comes back.
        shuttle(r: Robot, s: Shelf);
        /// `r` goes to `p`.
        goto(r: Robot, p: Place);
        /// `r` drops what it carries at the dock and comes back to the aisle.
        deliver(r: Robot, s: Shelf);
    }
    method! {
        /// Drive if not there, lift, drop at the dock, back: the first drive makes the lift's need.
        m_guarded(r: Robot, s: Shelf) for shuttle(r, s) pre: shelf(s) == aisle && load(r) == nil {
            if at(r) != aisle {
                drive(r, aisle)
            }
            lift(r, s, aisle);
            drive(r, dock);
            drop(r, s, dock);
            drive(r, aisle)
        }
        /// Go, lift, drop at the dock, back: the first `goto` ends with the lift's need.
        m_by_task(r: Robot, s: Shelf) for shuttle(r, s) pre: shelf(s) == aisle && load(r) == nil {
            goto(r, aisle);
            lift(r, s, aisle);
            drive(r, dock);
            drop(r, s, dock);
            goto(r, aisle)
        }
        /// Lift, deliver: `deliver` ends in the aisle but needs the load.
        m_then_deliver(r: Robot, s: Shelf) for shuttle(r, s) pre: shelf(s) == aisle && load(r) == nil {
            lift(r, s, aisle);
            deliver(r, s)
        }
        /// There already.
        m_here(r: Robot, p: Place) for goto(r, p) pre: at(r) == p { }
        /// Drive there.
        m_drive(r: Robot, p: Place) for goto(r, p) pre: at(r) != p {
            drive(r, p)
        }
        /// To the dock, drop, back.
        m_deliver(r: Robot, s: Shelf) for deliver(r, s) pre: load(r) == s {
            drive(r, dock);
            drop(r, s, dock);
            drive(r, aisle)
        }
    }
}

fn main() {}
