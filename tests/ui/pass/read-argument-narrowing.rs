//! A read whose argument may be `nil` or a symbol, accepted where a test has ruled them out:
//! `!=` and `==` in `&&`, `||`, `if`, `else`, `while` and after an `if` that fails.

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Containers.
        type Container = { c1, c2 };
        /// Locations.
        type Location = { loc1, loc2 };
        /// Whether location `l` was seen.
        view(l: Location) -> bool = false;
        /// Where `c` should go: a location, or nowhere yet.
        goal_loc(c: Container) -> Location | nowhere = nowhere;
        /// Who holds `c`, if anyone.
        holder(c: Container) -> Robot | nil = nil;
        /// Battery of `r`.
        battery(r: Robot) -> u8 in 0..=100 = 100;
    }
    action! {
        /// Move `r` to `l`.
        move_to(r: Robot, l: Location);
    }
    task! {
        /// Bring `c` where it goes.
        bring(r: Robot, c: Container);
    }
    goal! {
        /// `c`'s goal place was seen.
        seen(c: Container) = goal_loc(c) != nowhere && view(goal_loc(c));
    }
    method! {
        /// Every way to rule the values out.
        m_bring(r: Robot, c: Container) for bring(r, c)
        pre: holder(c) == nil || battery(holder(c)) > 10
        {
            if goal_loc(c) == nowhere {
                fail
            }
            if view(goal_loc(c)) == false {
                view(goal_loc(c)) = true;
            }
            let l = goal_loc(c);
            if l == nowhere {
                move_to(r, loc2);
            } else if view(l) {
                move_to(r, loc1);
            }
            while holder(c) != nil && battery(holder(c)) < 5 {
                move_to(r, loc2);
            }
        }
        /// Nothing to do when it is seen.
        m_seen(r: Robot, c: Container) for seen(c) { move_to(r, loc1) }
    }
}

use d::*;
use rae_core::{Coroutine, Instances, Step};

fn main() {
    let mut s = State::default();
    s.apply(&Fact::GoalLoc { c: C1, value: LOC2 }).unwrap();
    let mut m = Instances::<Domain>::new(&Task::Bring { r: R1, c: C1 }, &s).next().unwrap();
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
    assert_eq!(steps, ["view(loc2) = true", "move_to(r1, loc1)"]);
    // Where the goal place is `nowhere`, the method fails before any read with it.
    let s = State::default();
    let mut m = Instances::<Domain>::new(&Task::Bring { r: R1, c: C2 }, &s).next().unwrap();
    assert!(matches!(m.resume(&s), Step::Fail(_)));
}
