//! The near miss of `command-cannot-apply-after-a-recursive-subtask.rs`: the robot goes to the
//! shelf first, so `load` applies after a `goto` that may end by refining `goto` again.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Shelves.
        type Shelf = { s1 };
        /// Places.
        type Place = { dock, lobby, ward };
        /// Where robot `r` is.
        at(r: Robot) -> Place = dock;
        /// Where shelf `s` is: a place or a robot.
        pos(s: Shelf) -> Place | Robot = dock;
        /// Places a robot drives between directly.
        rigid near(a: Place, b: Place) = { (dock, lobby), (lobby, dock), (lobby, ward), (ward, lobby) };
    }
    action! {
        /// `r` drives to `p`.
        drive(r: Robot, p: Place)
        pre: near(at(r), p)
        eff { at(r) = p; }
        /// `r` takes `s` at `p`.
        load(r: Robot, s: Shelf, p: Place)
        pre: at(r) == p && pos(s) == p
        eff { pos(s) = r; }
        /// `r` puts `s` down at `p`.
        unload(r: Robot, s: Shelf, p: Place)
        pre: at(r) == p && pos(s) == r
        eff { pos(s) = p; }
    }
    task! {
        /// `r` goes to `p`.
        goto(r: Robot, p: Place);
        /// `r` brings `s` to `p`.
        #[external]
        bring(s: Shelf, p: Place, r: Robot);
    }
    method! {
        /// Already there.
        m_here(r: Robot, p: Place) for goto(r, p)
        pre: at(r) == p
        { }
        /// Next door.
        m_drive(r: Robot, p: Place) for goto(r, p)
        pre: near(at(r), p)
        { drive(r, p) }
        /// By way of the lobby: there, then on.
        m_via(r: Robot, p: Place) for goto(r, p)
        pre: at(r) != p && !near(at(r), p) && at(r) != lobby
        {
            goto(r, lobby);
            goto(r, p)
        }
        /// Fetch `s` where it is and bring it.
        m_bring(s: Shelf, p: Place, r: Robot, from: Place) for bring(s, p, r)
        pre: pos(s) == from && from != p
        {
            goto(r, from);
            load(r, s, from);
            goto(r, p);
            unload(r, s, p)
        }
    }
}

fn main() {}
