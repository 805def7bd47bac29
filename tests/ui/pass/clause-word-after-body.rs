//! Near miss of "`pre:` goes before the body": a method named like a clause (`stop`, `pre`)
//! right after a body is a method, not a clause (no `:` follows the name).
#![deny(warnings)]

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
        /// Stay where it is.
        halt(r: Robot);
    }
    method! {
        /// Already there.
        m_here(r: Robot, p: Place) for goto(r, p) pre: at(r) == p { }
        /// Stay: a method named like a clause.
        stop(r: Robot) for halt(r) pre: at(r) == home { }
        /// Drive there.
        pre(r: Robot, p: Place) for goto(r, p) pre: at(r) != p { drive(r, p) }
    }
}

fn main() {}
