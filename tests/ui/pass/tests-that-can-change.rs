//! Under `#![deny(warnings)]`: tests that read a rigid relation or a parameter beside something
//! that can change are not fixed: a `wait_until` on a state variable (a fact, a command's
//! effect or an assignment may write it) and a rigid, one on a local, a `stop:` on the
//! battery, a goal on where the robot is, and a `pre:` that reads only a rigid relation (a
//! filter on the instances, evaluated once: not a test that waits).
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Locations.
        type Location = { loc1, loc2 };
        /// Where `r` is.
        loc(r: Robot) -> Location = loc1;
        /// Battery of `r`.
        battery(r: Robot) -> u8 in 0..=100 = 100;
        /// Which locations are next to each other.
        rigid adjacent(a: Location, b: Location) = { (loc1, loc2), (loc2, loc1) };
    }
    action! {
        /// Move `r` to `l`.
        move_to(r: Robot, l: Location) pre: adjacent(loc(r), l) eff { loc(r) = l; }
    }
    task! {
        /// Go to `l`.
        go(r: Robot, l: Location);
    }
    goal! {
        /// `r` is at `l`.
        at(r: Robot, l: Location) = loc(r) == l && adjacent(l, l) == false;
    }
    method! {
        /// Go there, once the robot is next to it.
        m_go(r: Robot, l: Location) for go(r, l)
        pre: adjacent(loc1, l)
        stop: battery(r) < 5
        {
            wait_until(adjacent(loc(r), l));
            let mut rounds: u8 = 0;
            while rounds < 2 { move_to(r, l); rounds = rounds + 1; }
            wait_until(rounds == 2);
            achieve(at(r, l))
        }
        /// Move to reach `at`.
        m_at(r: Robot, l: Location) for at(r, l) { move_to(r, l) }
    }
}

fn main() {}
