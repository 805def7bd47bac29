//! Every construct of a method body, driven step by step through its coroutine.

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Locations.
        type Location = { loc1, loc2, loc3 };
        /// Where `r` is.
        loc(r: Robot) -> Location = loc1;
        /// Whether `l` was seen.
        view(l: Location) -> bool = false;
        /// Charge of `r`.
        battery(r: Robot) -> u8 in 0..=100 = 98;
        /// Adjacency.
        rigid next(a: Location, b: Location) = { (loc1, loc2), (loc2, loc3) };
    }
    action! {
        /// Move.
        move_to(r: Robot, l: Location);
        /// Look.
        look(l: Location);
    }
    task! {
        /// Tour every location.
        tour(r: Robot);
        /// Charge up.
        charge(r: Robot);
    }
    method! {
        /// while ∃, let, if / else if / else, assignment, commands.
        m_tour(r: Robot) for tour(r)
        pre: forall(|l: Location| view(l) == false) && !(loc(r) == loc3)
        {
            let seen = 0;
            while exists(|l: Location| view(l) == false) {
                if next(loc(r), l) {
                    move_to(r, l);
                } else if loc(r) == l {
                    seen = seen + 1;
                } else {
                    look(l);
                }
                view(l) = true;
            }
            loop {
                break;
            }
            if seen > 1 { fail }
        }
        /// Arithmetic checked against the range; a subtask.
        m_charge(r: Robot) for charge(r) {
            battery(r) = battery(r) + 1;
            charge(r)
        }
    }
}

use d::*;
use rae_core::{Coroutine, Failure, Instances, Step};

fn main() {
    let mut s = State::default();
    let mut m = Instances::<Domain>::new(&Task::Tour { r: R1 }, &s).next().unwrap();
    assert_eq!(m.to_string(), "m_tour(r1)");
    let mut steps = Vec::new();
    loop {
        match m.resume(&s) {
            Step::Assign(f) => {
                steps.push(f.to_string());
                s.apply(&f).unwrap();
            }
            Step::Command(c) => steps.push(c.to_string()),
            Step::Done => break,
            other => panic!("unexpected {other:?}"),
        }
    }
    assert_eq!(
        steps,
        ["view(loc1) = true", "move_to(r1, loc2)", "view(loc2) = true", "look(loc3)", "view(loc3) = true"]
    );
    // The precondition no longer holds: every location was seen.
    assert!(Instances::<Domain>::new(&Task::Tour { r: R1 }, &s).next().is_none());

    let mut s = State::default();
    let mut m = Instances::<Domain>::new(&Task::Charge { r: R2 }, &s).next().unwrap();
    let Step::Assign(f) = m.resume(&s) else { panic!() };
    s.apply(&f).unwrap();
    assert_eq!(m.resume(&s), Step::Task(Task::Charge { r: R2 }));
    assert_eq!(s.battery(R2), Some(99));
    let _ = Failure::Fail;
}
