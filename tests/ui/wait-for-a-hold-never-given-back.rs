//! A hold taken by hand and never given back: each robot waits for the door to be free and
//! takes it with `owner(d) = r`, but nothing writes `nil` back, so after the first robot the
//! wait never ends. And a goal that needs a value nothing writes.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// The values of a `lamp`.
        type Lamp = { green, red, off };
        /// Robots.
        type Robot = { r1, r2 };
        /// Doors.
        type Door = { d1 };
        /// Who holds door `d`.
        owner(d: Door) -> Robot | nil = nil;
        /// Whether robot `r` is through.
        through(r: Robot) -> bool = false;
        /// What door `d` shows.
        lamp(d: Door) -> Lamp = off;
    }
    action! {
        /// `r` passes `d`, which it holds.
        pass_door(r: Robot, d: Door)
        pre: owner(d) == r
        eff { through(r) = true; lamp(d) = red; }
    }
    task! {
        /// `r` goes through `d`.
        cross(r: Robot, d: Door);
    }
    goal! {
        /// The lamp of `d` is green.
        lit(d: Door) = lamp(d) == green;
    }
    method! {
        /// Wait for the door, take it, pass.
        m_cross(r: Robot, d: Door) for cross(r, d) {
            wait_until(owner(d) == nil);
            owner(d) = r;
            pass_door(r, d);
        }
        /// Pass to light it.
        m_lit(d: Door, r: Robot) for lit(d) pre: owner(d) == r { pass_door(r, d) }
    }
}

fn main() {}
