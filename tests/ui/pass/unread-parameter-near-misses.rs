//! Near-misses of the unread-parameter warnings, which must compile without one: a goal that
//! reads each parameter, a derived function that reads its parameter inside a quantifier, a
//! task whose parameter only one of its methods reads (the other is for when nothing is left
//! to do), and an unread parameter silenced at its declaration.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Places.
        type Place = { home, dock };
        /// Where robot `r` is.
        loc(r: Robot) -> Place = home;
        /// Whether `a` and `b` are joined by a road.
        road(a: Place, b: Place) -> bool = true;
    }
    action! {
        /// Move `r` to `p`.
        move_to(r: Robot, p: Place) pre: true eff { loc(r) = p; }
    }
    task! {
        /// Bring `r` to `p`.
        go(r: Robot, p: Place);
    }
    goal! {
        /// Robot `r` is at `p`.
        at(r: Robot, p: Place) = loc(r) == p;
        /// Kept for a later version of the domain, on purpose.
        #[allow(parameter_that_nothing_reads)]
        anywhere(r: Robot, p: Place) = loc(r) == home;
    }
    function! {
        /// Some road leaves `p`.
        open(p: Place) -> bool = exists(|q: Place| road(p, q));
        /// Kept for a later version of the domain, on purpose.
        #[allow(parameter_that_nothing_reads)]
        always(p: Place) -> bool = true;
    }
    method! {
        /// Already there: nothing to do.
        m_there(r: Robot, p: Place) for go(r, p) pre: loc(r) == p && always(p) {}
        /// Move when a road leaves.
        m_move(r: Robot, p: Place) for go(r, p) pre: open(loc(r)) { move_to(r, p) }
        /// Reach it.
        m_at(r: Robot, p: Place) for at(r, p) { move_to(r, p) }
        /// Anywhere will do.
        m_anywhere(r: Robot, p: Place) for anywhere(r, p) { move_to(r, home) }
    }
}

fn main() {}
