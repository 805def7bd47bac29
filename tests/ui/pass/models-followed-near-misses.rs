//! What following the bodies over the commands' models must not report: a `pre:` that asks
//! for what the first command needs, a subtask that ends where the next command needs it, a
//! wait for what another stack changes, a goal method that ends with `achieve` of its goal or
//! with a command without a model (the platform's facts tell), a goal that holds at the end,
//! and an engine with room for the widest `concurrent!`.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Shelves.
        type Shelf = { s1, s2, s3 };
        /// Places.
        type Place = { dock, aisle, packing };
        /// Where robot `r` is.
        at(r: Robot) -> Place = dock;
        /// Where shelf `s` is: at a place, or on a robot.
        shelf(s: Shelf) -> Place | Robot = aisle;
        /// What robot `r` carries.
        load(r: Robot) -> Shelf | nil = nil;
        /// Whether robot `r` is claimed.
        busy(r: Robot) -> bool = false;
        /// The packing door is open.
        door_open() -> bool = false;
        /// Whether shelf `s` was seen.
        seen(s: Shelf) -> bool = false;
    }
    action! {
        /// `r` drives to `p`.
        drive(r: Robot, p: Place)
        pre: at(r) != p
        eff { at(r) = p; }
        /// `r` lifts `s` at `p`.
        lift(r: Robot, s: Shelf, p: Place)
        pre: at(r) == p && shelf(s) == p && load(r) == nil
        eff { load(r) = s; shelf(s) = r; }
        /// `r` puts `s` down at `p`, and is free again.
        put(r: Robot, s: Shelf, p: Place)
        pre: at(r) == p && load(r) == s
        eff { load(r) = nil; shelf(s) = p; busy(r) = false; }
        /// `r` passes the door.
        pass(r: Robot)
        pre: door_open()
        eff { at(r) = packing; }
        /// The camera looks for `s`: the platform reports it.
        look(s: Shelf);
    }
    task! {
        /// `r` goes to `p`.
        goto(r: Robot, p: Place);
        /// `r` goes to packing.
        enter(r: Robot);
        /// Three at once.
        three(a: Shelf, b: Shelf, c: Shelf);
    }
    goal! {
        /// Shelf `s` is at `p`.
        placed(s: Shelf, p: Place) = shelf(s) == p;
        /// Shelf `s` was seen.
        known(s: Shelf) = seen(s);
    }
    method! {
        /// A free robot fetches the shelf where it is and carries it.
        m_place(s: Shelf, p: Place, r: Robot) for placed(s, p)
        reserves: r
        pre: !busy(r) && load(r) == nil
        {
            busy(r) = true;
            if exists(|l: Place| shelf(s) == l) {
                goto(r, l);
                lift(r, s, l);
            } else {
                busy(r) = false;
                fail
            }
            goto(r, p);
            put(r, s, p);
        }
        /// A busy robot: wait for it, then try again.
        m_place_later(s: Shelf, p: Place, r: Robot) for placed(s, p) pre: busy(r) {
            wait_until(!busy(r));
            achieve(placed(s, p));
        }
        /// Already there.
        m_here(r: Robot, p: Place) for goto(r, p) pre: at(r) == p { }
        /// Drive there.
        m_drive(r: Robot, p: Place) for goto(r, p) pre: at(r) != p { drive(r, p) }
        /// Wait for the door another stack opens, then pass.
        m_enter(r: Robot) for enter(r) pre: !door_open() {
            wait_until(door_open());
            pass(r);
        }
        /// Look: the platform reports what it saw.
        m_known(s: Shelf) for known(s) { look(s) }
        /// Three shelves at once: the body's stack and three.
        m_three(a: Shelf, b: Shelf, c: Shelf) for three(a, b, c) {
            concurrent! {
                { achieve(placed(a, packing)) }
                { achieve(placed(b, packing)) }
                { achieve(placed(c, packing)) }
            }
        }
    }
}

fn main() {
    let _ = rae_core::Rae::<d::Domain, 4, 8>::new(d::State::default());
}
