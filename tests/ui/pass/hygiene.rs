//! Hygiene: parameters, locals and bound variables named after the identifiers the generated
//! code uses for its own bindings and fields (`s`, `f`, `command`, `emit`, `state`, `task`,
//! `from`, `tried`, `fact`, `found`, `pc`, `branch_pcs`, `t0`, `i`, `slot`, `counts`, `given`)
//! compile, and mean what the author wrote. The generated names are `__rae_`-prefixed.

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Places.
        type Place = { p1, p2, p3 };
        /// Where `s` is.
        at(s: Robot) -> Place = p1;
        /// Moves made by `f`.
        n(f: Robot) -> u8 in 0..=9 = 0;
        /// Roads, fixed.
        rigid link(command: Place, emit: Place) = { (p1, p2), (p2, p3), (p3, p1) };
        /// Roads given per problem.
        rigid road(given: Place, counts: Place);
        /// A number given per problem.
        rigid slot(i: Place) -> u8 in 0..=9 = 0;
    }
    action! {
        /// Moves `s` to `state`.
        go(s: Robot, state: Place)
        pre: at(s) != state && link(at(s), state)
        eff { at(s) = state; n(s) = n(s) + 1; }
        /// Sets `f`'s count to `value`.
        bump(f: Robot, value: u8 in 0..=9)
        pre: n(f) < value
        eff { n(f) = value; }
    }
    goal! {
        /// `s` at `task`.
        be_at(s: Robot, task: Place) = at(s) == task;
    }
    task! {
        /// Reach `state`.
        reach(s: Robot, state: Place);
        /// Count up, two robots at once.
        both(from: Robot, tried: Robot);
    }
    function! {
        /// A road from `s` to `emit`.
        next(s: Place, emit: Place) -> bool = link(s, emit);
    }
    method! {
        /// One road away: take it, then count.
        m_reach(s: Robot, state: Place, found: Place) for reach(s, state)
        pre: at(s) == found && found != state && next(found, state)
        {
            let fact: bool = next(found, state);
            let pc: u8 = n(s);
            if fact {
                go(s, state)
            }
            if exists(|command: Place| command == state && at(s) == command) {
                if pc < 9 {
                    bump(s, 9)
                }
            }
        }
        /// Already there.
        m_there(s: Robot, state: Place) for reach(s, state)
        pre: at(s) == state
        { }
        /// Achieve by moving.
        m_be_at(s: Robot, task: Place, t0: Place) for be_at(s, task)
        pre: at(s) == t0 && forall(|emit: Place| emit == emit) && link(t0, task)
        {
            go(s, task)
        }
        /// Both robots bump side by side.
        m_both(from: Robot, tried: Robot) for both(from, tried)
        pre: from != tried
        {
            let branch_pcs: u8 = 3;
            concurrent! {
                { bump(from, branch_pcs) }
                { bump(tried, branch_pcs) }
            }
        }
    }
}

use d::*;
use rae_core::{Coroutine, Domain as _, Instances, Step};

fn main() {
    let mut s = State::default();
    // The method reads its own `found` and `state`, not the scan's.
    let mut m = Instances::<Domain>::new(&Task::Reach { s: R1, state: P2 }, &s)
        .next()
        .unwrap();
    assert_eq!(m.to_string(), "m_reach(r1, p2, p1)");
    assert_eq!(m.resume(&s), Step::Command(Command::Go { s: R1, state: P2 }));
    s.apply(&Fact::At { s: R1, value: P2 }).unwrap();
    assert_eq!(m.resume(&s), Step::Command(Command::Bump { f: R1, value: 9 }));
    assert_eq!(Command::Go { s: R1, state: P3 }.to_string(), "go(r1, p3)");
    assert_eq!(Fact::N { f: R2, value: 4 }.to_string(), "n(r2) = 4");
    // The model binds `s` and `state` and still reads the state.
    let mut facts = Vec::new();
    let out = Domain::model(&Command::Go { s: R1, state: P3 }, &s, &mut |x| facts.push(x));
    assert_eq!(out, Ok(()));
    assert_eq!(facts[0], Fact::At { s: R1, value: P3 });
    assert!(Domain::holds(&Task::BeAt { s: R1, task: P2 }, &s));
    // The rigid declarations given per problem, with parameters named after build's own.
    let built = State::build(
        Counts {},
        &[Given::Road { given: P1, counts: P3 }, Given::Slot { i: P2, value: 7 }],
    )
    .unwrap();
    assert_eq!((built.road(P1, P3), built.road(P3, P1)), (Some(true), Some(false)));
    assert_eq!(built.slot(P2), Some(7));
    let mut m = Instances::<Domain>::new(&Task::Both { from: R1, tried: R2 }, &s)
        .next()
        .unwrap();
    assert_eq!(m.resume(&s), Step::Concurrent(2));
}
