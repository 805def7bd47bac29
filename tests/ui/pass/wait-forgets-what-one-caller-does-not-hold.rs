//! A helper's parameter that one caller passes without holding it is not held: another stack
//! may take that arm and change `holding(a)` while `fit` waits (`m_take` passes an arm it does
//! not reserve), so nothing is assumed of the hand after the wait.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Arms.
        type Arm = { a1, a2 };
        /// Things.
        type Thing = { t1 };
        /// Places.
        type Place = { table, shelf };
        /// What arm `a` holds.
        holding(a: Arm) -> Thing | nil = nil;
        /// Whether the tool is ready.
        ready() -> bool = false;
        /// Whether arm `a` wears the tool.
        tool_on(a: Arm) -> bool = false;
    }
    action! {
        /// `a` puts what it holds, `t`, at `p`.
        place(a: Arm, t: Thing, p: Place)
        pre: holding(a) == t && tool_on(a)
        eff { holding(a) = nil; }
        /// `a` grasps `t`.
        grasp(a: Arm, t: Thing)
        eff { holding(a) = t; }
        /// `a` mounts the tool.
        mount(a: Arm)
        eff { tool_on(a) = true; }
        /// The tool is made ready.
        prepare(a: Arm)
        eff { ready() = true; }
    }
    task! {
        /// `t` is served.
        serve(t: Thing);
        /// `a` brings `t` to `p`.
        bring(a: Arm, t: Thing, p: Place);
        /// `a` is fitted with the tool.
        fit(a: Arm);
        /// `t` is taken.
        take(t: Thing);
        /// The tool is made ready.
        tool();
        /// `a` holds `t`.
        hold(a: Arm, t: Thing);
    }
    method! {
        /// Holds an arm and has it bring the thing.
        m_serve(t: Thing, a: Arm) for serve(t) reserves: a { bring(a, t, shelf) }
        /// Another caller passes an arm it does not hold.
        m_take(t: Thing, a: Arm) for take(t) { bring(a, t, table) }
        /// Waits for the tool, then places: but the hand is empty.
        m_carry(a: Arm, t: Thing, p: Place) for bring(a, t, p) pre: holding(a) == nil {
            fit(a);
            place(a, t, p);
        }
        /// Waits for the tool, then mounts it.
        m_fit(a: Arm) for fit(a) { wait_until(ready()); mount(a) }
        /// Grasps with an arm it holds.
        m_hold(a: Arm, t: Thing) for hold(a, t) reserves: a { grasp(a, t) }
        /// Another stack readies the tool.
        m_tool(a: Arm) for tool() reserves: a { prepare(a) }
    }
}

fn main() {}
