//! A command after an `if`/`else` whose branches end with different values, and whose model
//! holds on each way: one branch ends holding the thing, the other says nothing of the hand.
//! (With `place`'s model asking for an empty hand, it cannot apply after the first way, and is
//! warned so: `tests/ui/models-command-after-one-way.rs`.)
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
        pre: at(t) == p && (p != fridge || fridge_open())
        eff { holding(a) = t; at(t) = a; }
        /// `a` puts `t` at `p`, holding it.
        place(a: Arm, t: Thing, p: Place)
        pre: holding(a) == t
        eff { holding(a) = nil; at(t) = p; }
    }
    task! {
        /// `a` picks `t` at `p`.
        pick(a: Arm, t: Thing, p: Place);
        /// `t` is moved from `from` to `p`.
        move_it(t: Thing, from: Place, p: Place);
    }
    method! {
        /// Grasps.
        m_pick(a: Arm, t: Thing, p: Place) for pick(a, t, p) { grasp(a, t, p) }
        /// Picks from the fridge, or only closes it, then places.
        m_move(t: Thing, from: Place, p: Place, a: Arm) for move_it(t, from, p) reserves: a {
            if from == fridge {
                open_fridge(a);
                pick(a, t, from);
                close_fridge(a);
            } else {
                close_fridge(a);
            }
            place(a, t, p)
        }
    }
}

fn main() {}
