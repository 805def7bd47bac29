//! A method after which its caller waits for ever: `m_fitted`'s `pre:` was meant to be
//! `tool(a) == k` ("nothing to do"), so it is chosen when the tool is wrong and does nothing,
//! and `m_make` then waits for the tool to be fitted: it reserves the arm, so no other stack can
//! fit it, and the wait never ends.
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
        /// Whether the cake is baked.
        baked() -> bool = false;
    }
    action! {
        /// `a` takes its tool off.
        unmount(a: Arm)
        eff { tool(a) = nil; }
        /// `a` fits tool `k`.
        mount(a: Arm, k: Tool)
        pre: tool(a) == nil
        eff { tool(a) = k; }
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
        /// Nothing to do: the tool is on (the test is inverted).
        m_fitted(a: Arm, k: Tool) for fit(a, k) pre: tool(a) != k {}
        /// Takes the tool off and fits `k`.
        m_fit(a: Arm, k: Tool) for fit(a, k) pre: tool(a) != k {
            unmount(a);
            mount(a, k);
        }
        /// Fits the tool, waits for it, then bakes.
        m_make(a: Arm, k: Tool) for make(a, k) reserves: a {
            fit(a, k);
            wait_until(tool(a) == k);
            bake(a, k);
        }
    }
}

fn main() {}
