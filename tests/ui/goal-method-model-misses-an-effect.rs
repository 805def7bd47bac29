//! The model of the command that ends a goal's method forgets the effect the goal reads: in
//! the models `placed(s, p)` never holds at the end of `m_place`, and a planner finds no plan.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Shelves.
        type Shelf = { s1 };
        /// Places.
        type Place = { home, packing };
        /// Where shelf `s` is: at a place, or on a robot.
        shelf(s: Shelf) -> Place | Robot = home;
        /// How many shelves robot `r` put down.
        puts(r: Robot) -> u8 in 0..=9 = 0;
    }
    action! {
        /// `r` lifts `s`.
        lift(r: Robot, s: Shelf)
        eff { shelf(s) = r; }
        /// `r` puts `s` down at `p`.
        put(r: Robot, s: Shelf, p: Place)
        eff { puts(r) = puts(r) + 1; }
    }
    goal! {
        /// Shelf `s` is at `p`.
        placed(s: Shelf, p: Place) = shelf(s) == p;
    }
    method! {
        /// Lift, put.
        m_place(s: Shelf, p: Place, r: Robot) for placed(s, p) {
            lift(r, s);
            put(r, s, p);
        }
    }
}

fn main() {}
