//! What a `pre:` may need that no step writes: a value some writer gives (`grasp` gives
//! `holding(a)` a thing), a variable only the platform reports (`seen`), and a constant the
//! initial state holds (`pos(t) == unknown`).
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
        /// Where the camera last saw thing `t`.
        seen(t: Thing) -> Place | nil = nil;
        /// Where thing `t` is believed to be.
        pos(t: Thing) -> Place | unknown = unknown;
    }
    action! {
        /// `a` grasps `t` at `p`.
        grasp(a: Arm, t: Thing, p: Place)
        pre: holding(a) == nil && at(t) == p
        eff { holding(a) = t; at(t) = a; }
        /// `a` puts `t` at `p`.
        place(a: Arm, t: Thing, p: Place)
        pre: holding(a) == t
        eff { holding(a) = nil; at(t) = p; }
        /// The camera looks.
        look()
        senses: seen;
        /// `a` aims at `t`, seen at `p`: only the platform reports `seen`.
        aim(a: Arm, t: Thing, p: Place)
        pre: seen(t) == p;
        /// `a` searches for `t`, whose place is not known yet (the initial state's own).
        search(a: Arm, t: Thing)
        pre: pos(t) == unknown
        eff { pos(t) = table; }
    }
    task! {
        /// `a` takes `t`.
        take(a: Arm, t: Thing);
        /// `a` puts `t` at `p`.
        put(a: Arm, t: Thing, p: Place);
    }
    method! {
        /// Grasps at the table.
        m_take(a: Arm, t: Thing) for take(a, t) { search(a, t); grasp(a, t, table) }
        /// Places.
        m_put(a: Arm, t: Thing, p: Place) for put(a, t, p) { look(); aim(a, t, p); place(a, t, p) }
    }
}

fn main() {}
