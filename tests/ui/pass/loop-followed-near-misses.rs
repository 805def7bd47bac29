//! What following loops and `concurrent!` branches must not report: a loop whose rounds change
//! what the command after it needs, a branch that changes it, and a loop that sets it.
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
        /// `r` drops what it carries.
        drop(r: Robot)
        eff { load(r) = nil; }
        /// `r` beeps.
        beep(r: Robot)
        eff { beeps(r) = 3; }
    }
    task! {
        /// Carry `s` with `r`.
        #[external]
        carry(s: Shelf, r: Robot);
        /// Carry `s` with `r`, side by side with a beep.
        #[external]
        carry_beeping(s: Shelf, r: Robot);
        /// Carry `s` with `r`, dropping each round.
        #[external]
        carry_again(s: Shelf, r: Robot);
    }
    method! {
        /// Drop until empty, then lift.
        m_carry(s: Shelf, r: Robot) for carry(s, r)
        pre: load(r) == s
        {
            while load(r) != nil {
                drop(r);
            }
            lift(r, s);
        }
        /// Drop beside a beep, then lift.
        m_carry_beeping(s: Shelf, r: Robot) for carry_beeping(s, r)
        pre: load(r) == s
        {
            concurrent! {
                { drop(r) }
                { beep(r) }
            }
            lift(r, s);
        }
        /// Each round drops, then lifts.
        m_carry_again(s: Shelf, r: Robot) for carry_again(s, r)
        pre: load(r) == s
        {
            while beeps(r) < 3 {
                drop(r);
                lift(r, s);
                beep(r);
            }
        }
    }
}

fn main() {}
