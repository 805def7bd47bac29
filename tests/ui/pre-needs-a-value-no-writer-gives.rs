//! A command's `pre:` that needs a variable the domain writes at a parameter's value, while no
//! writer gives it a value of that range: `grasp`'s effect forgot `holding(a) = t`, so the only
//! writer of `holding` is `place`, which gives `nil`, and `place` can never apply after a step.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Arms.
        type Arm = { a1 };
        /// Things.
        type Thing = { t1 };
        /// Places.
        type Place = { table, shelf };
        /// What arm `a` holds.
        holding(a: Arm) -> Thing | nil = nil;
        /// Where thing `t` is: at a place, or in an arm.
        at(t: Thing) -> Place | Arm = table;
    }
    action! {
        /// `a` grasps `t` at `p`.
        grasp(a: Arm, t: Thing, p: Place)
        pre: holding(a) == nil && at(t) == p
        eff { at(t) = a; }
        /// `a` puts `t` at `p`.
        place(a: Arm, t: Thing, p: Place)
        pre: holding(a) == t
        eff { holding(a) = nil; at(t) = p; }
    }
    task! {
        /// `a` takes `t`.
        take(a: Arm, t: Thing);
        /// `a` puts `t` at `p`.
        put(a: Arm, t: Thing, p: Place);
    }
    method! {
        /// Grasps at the table.
        m_take(a: Arm, t: Thing) for take(a, t) { grasp(a, t, table) }
        /// Places.
        m_put(a: Arm, t: Thing, p: Place) for put(a, t, p) { place(a, t, p) }
    }
}

fn main() {}
