//! Locals annotated with a range written as in `state!`: a union with `nil`, with a symbol, an
//! integer range; a value outside the annotation fails the instance when the step runs.

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Containers.
        type Container = { c1 };
        /// Locations.
        type Location = { loc1, loc2 };
        /// Where container `c` is.
        pos(c: Container) -> Location | Robot | unknown = unknown;
        /// How many times `r` looked.
        looks(r: Robot) -> u8 in 0..=20 = 0;
    }
    action! {
        /// `r` moves to `l`.
        move_to(r: Robot, l: Location);
    }
    task! {
        /// Go where `c` is.
        go(r: Robot, c: Container);
    }
    method! {
        /// A local that may be nil, one that may be a symbol, a counter in a range.
        m_go(r: Robot, c: Container) for go(r, c) {
            let carrier: Robot | nil = nil;
            let place: Location | Robot | unknown = pos(c);
            let n: u8 in 0..=3 = 0;
            while n < 2 {
                n = n + 1;
                looks(r) = looks(r) + 1;
            }
            if place == unknown {
                move_to(r, loc2);
            } else if place == loc1 {
                move_to(r, loc1);
            }
            if carrier == nil {
                n = n + 2;
            }
        }
    }
}

use d::*;
use rae_core::{Coroutine, Failure, Instances, Step};

fn main() {
    let mut s = State::default();
    let mut m = Instances::<Domain>::new(&Task::Go { r: R1, c: C1 }, &s).next().unwrap();
    let mut steps = Vec::new();
    let failure = loop {
        match m.resume(&s) {
            Step::Assign(f) => {
                steps.push(f.to_string());
                s.apply(&f).unwrap();
            }
            Step::Command(c) => steps.push(c.to_string()),
            Step::Fail(f) => break f,
            other => panic!("unexpected {other:?}"),
        }
    };
    assert_eq!(steps, ["looks(r1) = 1", "looks(r1) = 2", "move_to(r1, loc2)"]);
    // n = 2 + 2 is outside the local's range 0..=3.
    assert!(matches!(failure, Failure::Range(_)), "{failure:?}");
}
