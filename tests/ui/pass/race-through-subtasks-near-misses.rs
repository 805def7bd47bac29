//! What is no race through subtasks: the subtask's method that changes what is keyed by the arm
//! reserves it (`m_carry`), and a method that chooses its arm reserves it itself (`m_cool`).
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Arms.
        type Arm = { a1, a2 };
        /// Things.
        type Thing = { t1, t2 };
        /// Places.
        type Place = { table, oven };
        /// What arm `a` holds.
        holding(a: Arm) -> Thing | nil = nil;
        /// Where thing `t` is: at a place, or in an arm.
        at(t: Thing) -> Place | Arm = table;
    }
    action! {
        /// `a` grasps `t`.
        grasp(a: Arm, t: Thing)
        pre: holding(a) == nil
        eff { holding(a) = t; at(t) = a; }
        /// `a` puts `t` at `p`.
        place(a: Arm, t: Thing, p: Place)
        pre: holding(a) == t
        eff { holding(a) = nil; at(t) = p; }
    }
    task! {
        /// `t` is cooled.
        cool(t: Thing);
        /// `t` is baked.
        bake(t: Thing);
        /// `a` brings `t` to `p`.
        bring(a: Arm, t: Thing, p: Place);
        /// Both things are baked at once.
        both();
    }
    method! {
        /// Chooses an arm and has it bring the thing to the oven.
        m_bake(a: Arm, t: Thing) for bake(t) { bring(a, t, oven) }
        /// Carries, holding the arm while it changes what the arm holds.
        m_carry(a: Arm, t: Thing, p: Place) for bring(a, t, p) reserves: a { grasp(a, t); place(a, t, p) }
        /// Chooses an arm and reserves it.
        m_cool(a: Arm, t: Thing) for cool(t) reserves: a { grasp(a, t); place(a, t, table) }
        /// Cools both at once.
        m_cool_both() for both() { concurrent! { { cool(t1) } { cool(t2) } } }
        /// Bakes both at once.
        m_both() for both() { concurrent! { { bake(t1) } { bake(t2) } } }
    }
}

fn main() {}
