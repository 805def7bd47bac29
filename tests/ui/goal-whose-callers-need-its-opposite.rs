//! A goal that holds in the declared start while its caller needs the opposite: `located` was
//! meant as `pos(t) != unknown`, `pos` starts `unknown`, so `achieve(located(t))` does nothing
//! and `grab(t, p)` after it needs `t` at a place.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Things.
        type Thing = { t1 };
        /// Places.
        type Place = { shelf, table };
        /// Where thing `t` is, once seen.
        pos(t: Thing) -> Place | unknown = unknown;
        /// Whether `t` is held.
        held(t: Thing) -> bool = false;
    }
    action! {
        /// Finds `t` at `p`.
        see(t: Thing, p: Place)
        eff { pos(t) = p; }
        /// Forgets where `t` is.
        forget(t: Thing)
        eff { pos(t) = unknown; }
        /// Grabs `t` at `p`.
        grab(t: Thing, p: Place)
        pre: pos(t) == p
        eff { held(t) = true; }
    }
    task! {
        /// Forgets `t`.
        lose(t: Thing);
        /// Fetches `t`.
        fetch(t: Thing);
    }
    goal! {
        /// Where `t` is is known (inverted).
        located(t: Thing) = pos(t) == unknown;
    }
    method! {
        /// Forgets.
        m_lose(t: Thing) for lose(t) { forget(t) }
        /// Looks at `p`.
        m_locate(t: Thing, p: Place) for located(t) { see(t, p) }
        /// Locates, then grabs (the warning at `grab` silenced, the one at the goal kept).
        #[allow(command_that_cannot_apply_here)]
        m_fetch(t: Thing, p: Place) for fetch(t) {
            achieve(located(t));
            grab(t, p);
        }
    }
}

fn main() {}
