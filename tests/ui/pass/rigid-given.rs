//! Rigid declarations given when the state is built: each problem brings its own map. A
//! relation (`rigid road(a, b);`) and a function (`rigid dist(a, b) -> u8 in ..`), read like
//! any other, assigned by nothing.

use rae_core::{Domain as _, Instances};

#[rae_macros::domain]
mod d {
    state! {
        /// The robot.
        type Robot = { r1 };
        /// Up to eight places.
        type Place = ..=8;
        /// Where `r` is.
        at(r: Robot) -> Option<Place> = nil;
        /// The roads of the problem's map, one way each.
        rigid road(a: Place, b: Place);
        /// The length of a road.
        rigid dist(a: Place, b: Place) -> u8 in 0..=9 = 0;
    }
    action! {
        /// `r` drives from `a` to `b`.
        drive(r: Robot, a: Place, b: Place)
        pre: at(r) == a && road(a, b)
        eff { at(r) = b; }
    }
    task! {
        /// Drive `r` one road on from `a`.
        step(r: Robot, a: Place);
    }
    method! {
        /// Along a road of at most 5.
        m_step(r: Robot, a: Place, b: Place) for step(r, a)
        pre: road(a, b) && dist(a, b) <= 5
        { drive(r, a, b) }
    }
}

use d::*;

fn main() {
    let p = |k| Place::nth(k).unwrap();
    let map = [
        Given::Road { a: p(0), b: p(1) },
        Given::Dist { a: p(0), b: p(1), value: 7 },
        Given::Road { a: p(0), b: p(2) },
        Given::Dist { a: p(0), b: p(2), value: 3 },
    ];
    let s = State::build(Counts { place: 3 }, &map).unwrap();
    assert_eq!(s.road(p(0), p(1)), Some(true));
    assert_eq!(s.road(p(1), p(0)), Some(false));
    assert_eq!(s.dist(p(0), p(2)), Some(3));
    // Only the road of length 3 is short enough.
    let found: Vec<String> = Instances::<Domain>::new(&Task::Step { r: R1, a: p(0) }, &s)
        .map(|m| m.to_string())
        .collect();
    assert_eq!(found, ["m_step(r1, place0, place2)"]);
    let mut s2 = s.clone();
    s2.apply(&Fact::At { r: R1, value: p(0) }).unwrap();
    let mut facts = Vec::new();
    Domain::model(&Command::Drive { r: R1, a: p(0), b: p(2) }, &s2, &mut |f| facts.push(f)).unwrap();
    assert_eq!(facts, [Fact::At { r: R1, value: p(2) }]);

    // Copying a state into one with more places active leaves no road of the other behind.
    let more = State::build(
        Counts { place: 5 },
        &[Given::Road { a: p(3), b: p(4) }, Given::Road { a: p(0), b: p(4) }],
    )
    .unwrap();
    let mut t = more.clone();
    t.clone_from(&s);
    assert_eq!(t, s);

    // Entries are checked: objects within the active count, values within the range.
    assert_eq!(
        State::build(Counts { place: 3 }, &[Given::Road { a: p(0), b: p(3) }]),
        Err(BuildError::Object { rigid: "road", object: p(3) })
    );
    assert_eq!(
        State::build(Counts { place: 3 }, &[Given::Dist { a: p(0), b: p(1), value: 10 }]),
        Err(BuildError::Value { rigid: "dist", value: 10 })
    );
    assert_eq!(
        State::build(Counts { place: 3 }, &[Given::Road { a: R1, b: p(1) }]),
        Err(BuildError::Object { rigid: "road", object: R1 })
    );
}
