//! A goal's method that only looks, with `look` modelled by a `pre:` alone: in the models
//! nothing changes what the goal reads, so the goal stays false to the method's end. Only the
//! platform changes `seen` (no model writes it): the warning says to add `senses: seen` to
//! `look`'s model.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Carts.
        type Cart = { c1, c2 };
        /// Places.
        type Place = { dock, ward };
        /// Where robot `r` is.
        at(r: Robot) -> Place = dock;
        /// Whether cart `c` has been seen.
        seen(c: Cart) -> bool = false;
    }
    action! {
        /// `r` drives to `p`.
        drive(r: Robot, p: Place)
        pre: at(r) != p
        eff { at(r) = p; }
        /// `r` looks for `c` where it stands.
        look(r: Robot, c: Cart)
        pre: at(r) == ward;
    }
    goal! {
        /// Cart `c` has been seen.
        found(c: Cart) = seen(c);
    }
    method! {
        /// Drive to the ward and look.
        m_find(c: Cart, r: Robot) for found(c) pre: at(r) != ward {
            drive(r, ward);
            look(r, c)
        }
    }
}

fn main() {}
