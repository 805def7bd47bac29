//! Weighted outcomes and costs: `failure` is the `fail` weight in 65536ths, `cost` as declared
//! (1 without `cost`), and the success outcome is the model the planners already use.

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Locations.
        type Location = { l1, l2 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = l1;
    }
    action! {
        /// Move `r` to `l`; it slips one time in four.
        move_to(r: Robot, l: Location) cost 3
        pre: loc(r) != l
        eff 0.75 { loc(r) = l; } | 0.25 fail
        /// Look around: sure, and cheap.
        look(r: Robot) eff { }
    }
    task! {
        /// Go to `l`.
        go(r: Robot, l: Location);
    }
    method! {
        /// Move there.
        m_go(r: Robot, l: Location) for go(r, l) {
            move_to(r, l);
            look(r)
        }
    }
}

use rae_core::Domain as _;

fn main() {
    let mv = d::Command::MoveTo { r: d::R1, l: d::L2 };
    let look = d::Command::Look { r: d::R1 };
    assert_eq!(d::Domain::cost(&mv), 3);
    assert_eq!(d::Domain::cost(&look), 1);
    assert_eq!(d::Domain::failure(&mv), 16384);
    assert_eq!(d::Domain::failure(&look), 0);
    let mut facts = 0;
    let ok = d::Domain::model(&mv, &d::State::default(), &mut |_| facts += 1);
    assert_eq!((ok, facts), (Ok(()), 1));
}
