//! A `pre:` written after the body, as if clauses could come in any order.
#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Places.
        type Place = { home, dock };
        /// Where robot `r` is.
        at(r: Robot) -> Place = home;
    }
    action! {
        /// Drive `r` to `p`.
        drive(r: Robot, p: Place);
    }
    task! {
        /// Get `r` to `p`.
        goto(r: Robot, p: Place);
    }
    method! {
        /// Already there.
        m_here(r: Robot, p: Place) for goto(r, p) { }
        pre: at(r) == p
        /// Drive there.
        m_drive(r: Robot, p: Place) for goto(r, p) pre: at(r) != p { drive(r, p) }
    }
}

fn main() {}
