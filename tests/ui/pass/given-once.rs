//! Under `#![deny(warnings)]`: what looks given twice but is not: a relation's tuple and its
//! reverse, effects on one variable with other arguments, a body that assigns a variable again
//! later (a change over time), and two methods of a task that differ only in their test.
#![deny(warnings)]

#[rae_macros::domain(max_instances = 64, max_resume_ops = 400)]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Locations.
        type Location = { loc1, loc2 };
        /// Where `r` is.
        loc(r: Robot) -> Location = loc1;
        /// Which locations are next to each other.
        rigid adjacent(a: Location, b: Location) = { (loc1, loc2), (loc2, loc1) };
    }
    action! {
        /// `r` and `o` swap places.
        swap(r: Robot, o: Robot, a: Location, b: Location)
        pre: loc(r) == a && loc(o) == b
        eff { loc(r) = b; loc(o) = a; }
    }
    task! {
        /// Bring `r` to `l`.
        bring(r: Robot, l: Location);
    }
    method! {
        /// Swap with the other robot there.
        m_swap(r: Robot, o: Robot, l: Location) for bring(r, l)
        pre: loc(o) == l && adjacent(loc(r), l)
        {
            swap(r, o, loc(r), l);
            loc(o) = loc1;
            loc(o) = loc2;
        }
        /// Already there.
        m_there(r: Robot, o: Robot, l: Location) for bring(r, l)
        pre: loc(r) == l
        {
            swap(r, o, loc(r), l);
            loc(o) = loc1;
            loc(o) = loc2;
        }
    }
}

fn main() {}
