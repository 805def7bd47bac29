//! Conjunctions and disjunctions that look fixed and are not, and goal methods whose `pre:` is
//! near the goal without implying it: all compile without a word.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Locations.
        type Location = { l1, l2, l3 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = l1;
        /// What robot `r` is doing.
        status(r: Robot) -> idle | busy | lost = idle;
        /// Whether robot `r` is charged.
        charged(r: Robot) -> bool = false;
    }
    action! {
        /// Move `r` to `l`.
        move_to(r: Robot, l: Location);
        /// Charge `r`, where it is not charged or at the charger in `l1`.
        charge(r: Robot) pre: !charged(r) || loc(r) == l1 eff { charged(r) = true; }
    }
    task! {
        /// Get `r` to `l`.
        go(r: Robot, l: Location);
    }
    goal! {
        /// Robot `r` is at `l`, charged.
        at(r: Robot, l: Location) = loc(r) == l && charged(r);
    }
    method! {
        /// `l3` is left out; the other robot is another value; `busy` is left out.
        m_go(r: Robot, l: Location) for go(r, l)
        pre: (loc(r) == l1 || loc(r) == l2) && (loc(r) != l1 || loc(r2) != l1) && (status(r) == idle || status(r) == lost)
        {
            if charged(r) || charged(r2) { move_to(r, l) }
            wait_until(charged(r) || loc(r) == l);
            charge(r);
            move_to(r, l)
        }
        /// At `l`, not yet charged: the goal does not hold, the method can make it.
        m_at_charge(r: Robot, l: Location) for at(r, l)
        pre: loc(r) == l && !charged(r)
        { move_to(r, l) }
        /// Elsewhere, or at `l1` while the goal is for another place.
        m_at(r: Robot, l: Location) for at(r, l)
        pre: charged(r) && loc(r) == l1
        { move_to(r, l) }
    }
}

fn main() {}
