//! A cost written as an expression over the command's parameters and rigid functions: each
//! problem gives its own (`State::build`), `cost_in` reads it, `cost` (no state) is 1.

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Locations.
        type Location = { l1, l2, l3 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = l1;
        /// The problem's distances.
        rigid dist(a: Location, b: Location) -> u8 in 0..=9 = 0;
    }
    action! {
        /// Move `r` from `a` to `b`: its distance, and a fixed 2 to start.
        move_to(r: Robot, a: Location, b: Location) cost dist(a, b) + 2
        pre: loc(r) == a
        eff { loc(r) = b; }
        /// Look around.
        look(r: Robot) cost 4;
    }
    task! {
        /// Go to `l`.
        go(r: Robot, l: Location);
    }
    method! {
        /// Move there.
        m_go(r: Robot, l: Location) for go(r, l) {
            move_to(r, loc(r), l)
        }
    }
}

use rae_core::Domain as _;

fn main() {
    let s = d::State::build(
        d::Counts {},
        &[d::Given::Dist { a: d::L1, b: d::L3, value: 7 }],
    )
    .unwrap();
    let far = d::Command::MoveTo { r: d::R1, a: d::L1, b: d::L3 };
    let near = d::Command::MoveTo { r: d::R1, a: d::L1, b: d::L2 };
    let look = d::Command::Look { r: d::R1 };
    assert_eq!(d::Domain::cost_in(&far, &s), 9);
    assert_eq!(d::Domain::cost_in(&near, &s), 2);
    assert_eq!(d::Domain::cost(&far), 1);
    assert_eq!((d::Domain::cost(&look), d::Domain::cost_in(&look, &s)), (4, 4));
}
