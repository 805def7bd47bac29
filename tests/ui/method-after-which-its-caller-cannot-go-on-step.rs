//! A step of one method leaves what the caller's next subtask cannot start from: `m_rinse`
//! ends by taking the tool off, and every method of `stir` needs the whisk on.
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
        /// Whether the tool on arm `a` is clean.
        clean(a: Arm) -> bool = false;
        /// Whether the bowl is stirred.
        stirred() -> bool = false;
    }
    action! {
        /// `a` takes its tool off.
        unmount(a: Arm)
        eff { tool(a) = nil; }
        /// `a` fits tool `k`.
        mount(a: Arm, k: Tool)
        pre: tool(a) == nil
        eff { tool(a) = k; }
        /// `a` washes its tool.
        wash(a: Arm)
        eff { clean(a) = true; }
        /// `a` stirs with the whisk.
        whisk_it(a: Arm)
        pre: tool(a) == whisk
        eff { stirred() = true; }
    }
    task! {
        /// `a`'s tool is clean and on.
        rinse(a: Arm);
        /// `a` stirs.
        stir(a: Arm);
        /// `a` rinses, then stirs.
        cook(a: Arm);
    }
    method! {
        /// Washes in place.
        m_wash(a: Arm) for rinse(a) pre: tool(a) == whisk { wash(a) }
        /// Washes, then puts the tool away by mistake.
        m_rinse(a: Arm) for rinse(a) pre: tool(a) == whisk {
            wash(a);
            unmount(a);
        }
        /// Stirs.
        m_stir(a: Arm) for stir(a) { whisk_it(a) }
        /// Rinses, then stirs.
        m_cook(a: Arm) for cook(a) reserves: a pre: tool(a) == whisk {
            rinse(a);
            stir(a);
        }
    }
}

fn main() {}
