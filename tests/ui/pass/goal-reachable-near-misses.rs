//! What compiles beside `goal-that-no-method-can-make-hold-by-ends.rs` and
//! `goal-whose-callers-need-its-opposite.rs`: a goal one of whose methods' calls can leave it
//! holding; a goal that holds at the start where the step after `achieve` needs what it says;
//! a goal false at the start.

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
        /// Notes that `t` is lost.
        note_lost(t: Thing)
        pre: pos(t) == unknown
        eff { held(t) = false; }
    }
    task! {
        /// Looks for `t`, or forgets it.
        find(t: Thing);
        /// Fetches `t`.
        fetch(t: Thing);
        /// Gives `t` up.
        lose(t: Thing);
    }
    goal! {
        /// Where `t` is is known.
        located(t: Thing) = pos(t) != unknown;
        /// Where `t` is is not known.
        unplaced(t: Thing) = pos(t) == unknown;
    }
    method! {
        /// On the shelf.
        m_shelf(t: Thing) for find(t) { see(t, shelf) }
        /// Forgets it.
        m_forget(t: Thing) for find(t) { forget(t) }
        /// Looks.
        m_located(t: Thing) for located(t) { find(t) }
        /// Forgets it.
        m_unplaced(t: Thing) for unplaced(t) { find(t) }
        /// Locates, then grabs.
        m_fetch(t: Thing, p: Place) for fetch(t) {
            achieve(located(t));
            grab(t, p);
        }
        /// Unplaces, then notes it.
        m_lose(t: Thing) for lose(t) {
            achieve(unplaced(t));
            note_lost(t);
        }
    }
}

fn main() {}
