//! A goal no method can make hold, seen through the ends of the task its method calls:
//! `located` was meant as `pos(t) != unknown`; `m_locate` ends with `find(t)`, and each method of
//! `find` leaves `pos(t)` at a place, so the goal is false after every one. The join over
//! `find`'s methods says nothing of `pos(t)` (two places), so only their own ends show it.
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
    }
    action! {
        /// Finds `t` on the shelf.
        see_on_shelf(t: Thing)
        eff { pos(t) = shelf; }
        /// Finds `t` on the table.
        see_on_table(t: Thing)
        eff { pos(t) = table; }
        /// Forgets where `t` is.
        forget(t: Thing)
        eff { pos(t) = unknown; }
    }
    task! {
        /// Forgets `t`.
        lose(t: Thing);
        /// Looks for `t`.
        find(t: Thing);
    }
    goal! {
        /// Where `t` is is known (inverted).
        located(t: Thing) = pos(t) == unknown;
    }
    method! {
        /// Forgets.
        m_lose(t: Thing) for lose(t) { forget(t) }
        /// On the shelf.
        m_shelf(t: Thing) for find(t) { see_on_shelf(t) }
        /// On the table.
        m_table(t: Thing) for find(t) { see_on_table(t) }
        /// Looks.
        m_locate(t: Thing) for located(t) { find(t) }
    }
}

fn main() {}
