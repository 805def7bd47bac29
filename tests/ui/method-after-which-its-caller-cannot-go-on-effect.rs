//! A command copied from another whose model forgot the write the caller needs next: the other
//! method of `fit` fits the tool with `mount`, whose effects set `tool(a) = k`; `mount_slowly`'s
//! effects only count the turns, so `m_fit_slowly` ends with `tool(a) == nil` and `bake` after
//! `fit` cannot apply.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Arms.
        type Arm = { a1 };
        /// Tools.
        type Tool = { whisk, knife };
        /// The tool on arm `a`.
        tool(a: Arm) -> Tool | nil = nil;
        /// Turns the slow mount took.
        turns(a: Arm) -> u8 in 0..=9 = 0;
        /// Whether the cake is baked.
        baked() -> bool = false;
    }
    action! {
        /// `a` fits tool `k`.
        mount(a: Arm, k: Tool)
        pre: tool(a) == nil
        eff { tool(a) = k; }
        /// `a` fits tool `k` slowly.
        mount_slowly(a: Arm, k: Tool)
        pre: tool(a) == nil
        eff { turns(a) = 9; }
        /// `a` bakes with `k`.
        bake(a: Arm, k: Tool)
        pre: tool(a) == k
        eff { baked() = true; }
    }
    task! {
        /// `a` has tool `k` on.
        fit(a: Arm, k: Tool);
        /// `a` bakes with `k`.
        make(a: Arm, k: Tool);
    }
    method! {
        /// Fits the tool.
        m_fit(a: Arm, k: Tool) for fit(a, k) pre: tool(a) == nil { mount(a, k) }
        /// Fits the tool slowly.
        m_fit_slowly(a: Arm, k: Tool) for fit(a, k) pre: tool(a) == nil { mount_slowly(a, k) }
        /// Fits the tool, then bakes.
        m_make(a: Arm, k: Tool) for make(a, k) reserves: a pre: tool(a) == nil {
            fit(a, k);
            bake(a, k);
        }
    }
}

fn main() {}
