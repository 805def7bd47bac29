//! A race through subtasks: `m_bake` chooses its arm freely and does not reserve it, and what
//! it changes keyed by the arm happens in the subtasks it passes it to (`bring` → `m_carry` →
//! `grasp(a, t)`, which writes `holding(a)`); both branches of the `concurrent!` may choose the
//! same arm.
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
        /// Carries.
        m_carry(a: Arm, t: Thing, p: Place) for bring(a, t, p) { grasp(a, t); place(a, t, p) }
        /// Bakes both at once.
        m_both() for both() { concurrent! { { bake(t1) } { bake(t2) } } }
    }
}

fn main() {}
