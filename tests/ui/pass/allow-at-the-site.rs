//! A warning silenced at its site: `#[allow(..)]` naming it, on the declaration (or the method
//! whose test) it is about.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Locations.
        type Location = { l1, l2 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = l1;
        /// One gear for now; more to come.
        #[allow(range_with_one_value)]
        gear(r: Robot) -> u8 in 1..=1 = 1;
    }
    action! {
        /// Move `r` to `l`.
        move_to(r: Robot, l: Location);
    }
    task! {
        /// Get `r` to `l`.
        go(r: Robot, l: Location);
    }
    goal! {
        /// Robot `r` is at `l`.
        at(r: Robot, l: Location) = loc(r) == l;
    }
    method! {
        /// Move, always for now.
        #[allow(test_whose_value_is_fixed)]
        m_go(r: Robot, l: Location) for go(r, l) {
            if !false { move_to(r, l) }
            if loc(r) != l1 || loc(r) != l2 { move_to(r, l) }
        }
        /// A placeholder for the goal, kept while its real method is written.
        #[allow(method_that_needs_its_goal)]
        m_at(r: Robot, l: Location) for at(r, l) pre: loc(r) == l { move_to(r, l) }
    }
}

fn main() {}
