//! A method after which its caller cannot go on: `m_fitted`'s `pre:` was meant to be
//! `tool(a) == k` ("nothing to do"), so it is chosen when the tool is wrong and does nothing,
//! and `bake` after `fit` needs the tool fitted. The join over `fit`'s methods knows nothing of
//! `tool(a)`, so only the method's own end shows it.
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
        /// Fits the tool, then bakes.
        m_make(a: Arm, k: Tool) for make(a, k) reserves: a {
            fit(a, k);
            bake(a, k);
        }
    }
}

fn main() {}
