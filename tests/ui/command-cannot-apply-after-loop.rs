//! A loop's rounds do not change what a command after it needs: the loop only counts, so
//! `load(r)` keeps the value the `pre:` asked for, which `lift` cannot start from.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Shelves.
        type Shelf = { s1, s2 };
        /// What robot `r` carries.
        load(r: Robot) -> Shelf | nil = nil;
        /// Beeps robot `r` gave.
        beeps(r: Robot) -> u8 in 0..=3 = 0;
    }
    action! {
        /// `r` lifts `s`.
        lift(r: Robot, s: Shelf)
        pre: load(r) == nil
        eff { load(r) = s; }
        /// `r` beeps.
        beep(r: Robot)
        eff { beeps(r) = 3; }
    }
    task! {
        /// Carry `s` with `r`.
        #[external]
        carry(s: Shelf, r: Robot);
    }
    method! {
        /// Beep until heard, then lift.
        m_carry(s: Shelf, r: Robot) for carry(s, r)
        pre: load(r) == s
        {
            while beeps(r) < 3 {
                beep(r);
            }
            lift(r, s);
        }
    }
}

fn main() {}
