//! Near-misses of the settled-comparison warning: either of two, a step between two tests, a
//! `!=` that only spells a case out, a test of another expression, integer windows and ends, a
//! `wait_until` for the value an `if` found missing (the wait is for it to change).
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Locations.
        type Location = { l1, l2, l3 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = l1;
        /// Where robot `r` is to be, if anywhere.
        target(r: Robot) -> Location | nowhere = nowhere;
        /// Battery of `r`.
        battery(r: Robot) -> u8 in 0..=100 = 100;
    }
    action! {
        /// Move `r` to `l`.
        move_to(r: Robot, l: Location);
    }
    task! {
        /// Get `r` to `l`.
        go(r: Robot, l: Location);
    }
    method! {
        /// At `l1` or at `l2`.
        m_either(r: Robot, l: Location) for go(r, l)
        pre: loc(r) == l1 || loc(r) == l2
        { move_to(r, l) }
        /// A move between the two tests.
        m_step(r: Robot, l: Location) for go(r, l) {
            if loc(r) == l1 {
                move_to(r, l2);
                if loc(r) == l2 { move_to(r, l) }
            }
        }
        /// Spelled out: `target(r) != nowhere` is redundant after the `||`, not reported.
        m_target(r: Robot, l: Location) for go(r, l)
        pre: target(r) == nowhere || (target(r) != nowhere && target(r) == l)
        { move_to(r, l) }
        /// A window of charge, with a hole in it.
        m_window(r: Robot, l: Location) for go(r, l)
        pre: battery(r) > 10 && battery(r) < 20 && battery(r) != 15
        { move_to(r, l) }
        /// Either end of the charge.
        m_ends(r: Robot, l: Location) for go(r, l)
        pre: battery(r) < 10 || battery(r) > 90
        { move_to(r, l) }
        /// Not there yet: wait until someone else brings it (only a wait between the tests).
        m_wait(r: Robot, l: Location) for go(r, l) {
            if loc(r2) == l1 {
                wait_until(loc(r2) == l2);
                move_to(r, l)
            }
        }
        /// The same with a charge.
        m_charge(r: Robot, l: Location) for go(r, l) {
            if battery(r) < 20 {
                wait_until(battery(r) > 50);
                move_to(r, l)
            }
        }
        /// Two robots' places.
        m_two(r: Robot, l: Location) for go(r, l)
        pre: loc(r) == l1 && loc(r2) == l2
        { move_to(r, l) }
    }
}

fn main() {}
