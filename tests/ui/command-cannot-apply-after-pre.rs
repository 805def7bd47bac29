//! A `pre:` that asks for what the body's first command cannot start from: `lift` needs the
//! robot empty, the `pre:` asks it to carry `s` already, and nothing between changes `load(r)`.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Shelves.
        type Shelf = { s1, s2 };
        /// What robot `r` carries.
        load(r: Robot) -> Shelf | nil = nil;
        /// Whether robot `r` is claimed.
        busy(r: Robot) -> bool = false;
    }
    action! {
        /// `r` lifts `s`.
        lift(r: Robot, s: Shelf)
        pre: load(r) == nil
        eff { load(r) = s; }
    }
    task! {
        /// Carry `s`.
        carry(s: Shelf);
    }
    method! {
        /// A free robot lifts the shelf.
        m_carry(s: Shelf, r: Robot) for carry(s) reserves: r
        pre: !busy(r) && load(r) == s
        {
            busy(r) = true;
            lift(r, s);
        }
    }
}

fn main() {}
