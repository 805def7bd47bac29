//! What compiles beside `method-after-which-its-caller-cannot-go-on*.rs`: a "nothing to do"
//! method whose `pre:` says the tool is on; a method that ends elsewhere but cannot start at the
//! call (the caller's `pre:` rules it out); a method whose end the next step does not read
//! (`tidy` before `rest`); a wait after the call for what another stack may change (the arm not
//! reserved); a method that never ends (every way fails); and a method that leaves
//! the tool wrong on purpose, silenced with
//! `#[allow(method_after_which_its_caller_cannot_go_on)]`.

#[rae_macros::domain]
mod d {
    state! {
        /// Arms.
        type Arm = { a1 };
        /// Tools.
        type Tool = { whisk, knife };
        /// The tool on arm `a`.
        tool(a: Arm) -> Tool | nil = nil;
        /// Whether arm `a` is clean.
        clean(a: Arm) -> bool = false;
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
        /// `a` washes.
        wash(a: Arm)
        eff { clean(a) = true; }
        /// `a` bakes with `k`.
        bake(a: Arm, k: Tool)
        pre: tool(a) == k
        eff { baked() = true; }
        /// `a` rests.
        rest(a: Arm)
        pre: clean(a)
        eff { baked() = false; }
    }
    task! {
        /// `a` has tool `k` on.
        fit(a: Arm, k: Tool);
        /// `a` is clean, its tool off or on.
        tidy(a: Arm);
        /// `a` bakes with `k`.
        make(a: Arm, k: Tool);
        /// `a` bakes with `k`, waiting for the tool.
        make_waiting(a: Arm, k: Tool);
        /// `a` bakes with the whisk from a bare arm.
        make_bare(a: Arm);
        /// `a` tidies, then rests.
        pause(a: Arm);
    }
    method! {
        /// Nothing to do: the tool is on.
        m_fitted(a: Arm, k: Tool) for fit(a, k) pre: tool(a) == k {}
        /// Takes the tool off and fits `k`.
        m_fit(a: Arm, k: Tool) for fit(a, k) pre: tool(a) != k {
            unmount(a);
            mount(a, k);
        }
        /// The knife is on: not chosen where the arm is bare.
        m_knife(a: Arm, k: Tool) for fit(a, k) pre: tool(a) == knife && k == whisk { wash(a) }
        /// Chosen away from `k` and does nothing, on purpose: silenced at its site.
        #[allow(method_after_which_its_caller_cannot_go_on)]
        m_later(a: Arm, k: Tool) for fit(a, k) pre: tool(a) != k && clean(a) {}
        /// Gives up on a dirty arm.
        m_dirty(a: Arm, k: Tool) for fit(a, k) pre: !clean(a) { wash(a); fail; }
        /// Fits the tool, then bakes.
        m_make(a: Arm, k: Tool) for make(a, k) reserves: a {
            fit(a, k);
            bake(a, k);
        }
        /// Fits the tool and waits for it, the arm not reserved: another stack may fit it.
        m_make_waiting(a: Arm, k: Tool) for make_waiting(a, k) {
            fit(a, k);
            wait_until(tool(a) == k);
            bake(a, k);
        }
        /// From a bare arm.
        m_make_bare(a: Arm) for make_bare(a) reserves: a pre: tool(a) == nil {
            fit(a, whisk);
            bake(a, whisk);
        }
        /// Washes, the tool left as it was.
        m_tidy(a: Arm) for tidy(a) { wash(a) }
        /// Washes and takes the tool off.
        m_tidy_off(a: Arm) for tidy(a) { wash(a); unmount(a); }
        /// Tidies, then rests (which reads only `clean`).
        m_pause(a: Arm) for pause(a) reserves: a {
            tidy(a);
            rest(a);
        }
    }
}

fn main() {}
