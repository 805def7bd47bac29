//! What a subtask may need on entry that the caller's state does not contradict: the fridge
//! opened before `pick` and closed after it, and a `pick` one method of which (`m_pick_asking`)
//! does not start with a `grasp` into the closed fridge.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Arms.
        type Arm = { a1 };
        /// Things.
        type Thing = { t1 };
        /// Places.
        type Place = { fridge, table };
        /// Whether arm `a` reaches the fridge's door.
        near(a: Arm) -> bool = true;
        /// Whether the fridge is open.
        fridge_open() -> bool = false;
        /// What arm `a` holds.
        holding(a: Arm) -> Thing | nil = nil;
        /// Where thing `t` is: at a place, or in an arm.
        at(t: Thing) -> Place | Arm = fridge;
    }
    action! {
        /// `a` opens the fridge.
        open_fridge(a: Arm)
        pre: near(a)
        eff { fridge_open() = true; }
        /// `a` closes the fridge.
        close_fridge(a: Arm)
        pre: near(a)
        eff { fridge_open() = false; }
        /// `a` grasps `t` at `p`, in the fridge only while it is open.
        grasp(a: Arm, t: Thing, p: Place)
        pre: holding(a) == nil && at(t) == p && (p != fridge || fridge_open())
        eff { holding(a) = t; at(t) = a; }
        /// `a` asks someone to hand it `t`.
        ask(a: Arm, t: Thing)
        pre: holding(a) == nil
        eff { at(t) = table; }
        /// `a` puts `t` at `p`.
        place(a: Arm, t: Thing, p: Place)
        pre: holding(a) == t && p != fridge
        eff { holding(a) = nil; at(t) = p; }
    }
    task! {
        /// `a` picks `t` at `p`.
        pick(a: Arm, t: Thing, p: Place);
        /// `t` is fetched from the fridge.
        fetch(t: Thing);
        /// `t` is fetched from the fridge, asking.
        fetch_asking(t: Thing);
    }
    method! {
        /// Grasps.
        m_pick(a: Arm, t: Thing, p: Place) for pick(a, t, p) { grasp(a, t, p) }
        /// Asks for it first: a method that needs nothing known.
        m_pick_asking(a: Arm, t: Thing, p: Place) for pick(a, t, p) { ask(a, t); grasp(a, t, p) }
        /// Opens the fridge, picks, closes it.
        m_fetch(t: Thing, a: Arm) for fetch(t) reserves: a {
            open_fridge(a);
            pick(a, t, fridge);
            close_fridge(a);
            place(a, t, table);
        }
        /// Closes the fridge first: `m_pick_asking` does not start with a `grasp`.
        m_fetch_asking(t: Thing, a: Arm) for fetch_asking(t) reserves: a {
            close_fridge(a);
            pick(a, t, fridge);
            place(a, t, table);
        }
    }
}

fn main() {}
