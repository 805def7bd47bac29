//! A subtask whose every method needs on entry what the caller's state contradicts: every
//! method of `pick` starts with a `grasp`, whose model needs the fridge open to grasp in it,
//! and `close_fridge(a)` closed it just before.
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
    }
    method! {
        /// Grasps.
        m_pick(a: Arm, t: Thing, p: Place) for pick(a, t, p) { grasp(a, t, p) }
        /// Grasps after a look (still a grasp first).
        m_pick_slowly(a: Arm, t: Thing, p: Place) for pick(a, t, p) pre: at(t) == p { grasp(a, t, p) }
        /// Opens the fridge, closes it too early, then picks.
        m_fetch(t: Thing, a: Arm) for fetch(t) reserves: a {
            open_fridge(a);
            close_fridge(a);
            pick(a, t, fridge);
            place(a, t, table);
        }
    }
}

fn main() {}
