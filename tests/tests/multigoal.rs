//! A structured goal: a conjunction of conditions (GTPyhop's multigoal), written as a goal
//! whose condition ranges over a goal state variable filled when the state is built, with a
//! derived function for one condition; planned by SeRPE with the goal's monitoring.

use rae_core::plan::{PlanOutcome, Serpe};
use rae_core::Domain as _;

#[rae_macros::domain]
mod depot {
    state! {
        /// Containers.
        type Container = { c1, c2, c3 };
        /// Piles.
        type Pile = { p1, p2, p3 };
        /// The pile `c` is in.
        pos(c: Container) -> Pile = p1;
        /// The multigoal: the pile `c` should be in, or `any` where it does not matter.
        want(c: Container) -> Pile | any = any;
    }
    function! {
        /// `c`'s part of the multigoal holds.
        placed(c: Container) -> bool = want(c) == any || pos(c) == want(c);
    }
    action! {
        /// Carry `c` to pile `p`.
        carry(c: Container, p: Pile) pre: pos(c) != p eff { pos(c) = p; }
    }
    goal! {
        /// Every condition of the multigoal holds.
        all_placed() = forall(|c: Container| placed(c));
        /// One condition: `c` is in `p`.
        placed_in(c: Container, p: Pile) = pos(c) == p;
    }
    method! {
        /// Achieve the conditions one at a time, in container order.
        m_all() for all_placed() {
            while exists(|c: Container| !placed(c)) {
                carry(c, want(c))
            }
        }
        /// Carry it there, then (needlessly) to every pile after: monitoring stops it, as the
        /// warning this silences says.
        #[allow(step_after_its_goal_holds)]
        m_placed_in(c: Container, p: Pile) for placed_in(c, p) {
            carry(c, p);
            carry(c, p3)
        }
    }
}

use depot::*;

fn state(wants: &[(Obj, Obj)]) -> State {
    let mut s = State::default();
    for &(c, p) in wants {
        s.apply(&Fact::Want { c, value: p }).unwrap();
    }
    s
}

#[test]
fn a_multigoal_is_planned_condition_by_condition() {
    let s = state(&[(C1, P2), (C3, P3)]);
    assert!(!Domain::holds(&Task::AllPlaced {}, &s));
    let mut serpe: Serpe<depot::Domain, 4, 16> = Serpe::new();
    assert_eq!(
        serpe.run(&Task::AllPlaced {}, &s, &[], 1000),
        PlanOutcome::Found
    );
    let plan: Vec<String> = serpe.plan().iter().map(|c| c.to_string()).collect();
    assert_eq!(plan, ["carry(c1, p2)", "carry(c3, p3)"]);
}

#[test]
fn a_multigoal_that_holds_needs_no_plan() {
    let s = state(&[(C1, P1), (C2, P1)]);
    assert!(Domain::holds(&Task::AllPlaced {}, &s));
    let mut serpe: Serpe<depot::Domain, 4, 16> = Serpe::new();
    assert_eq!(
        serpe.run(&Task::AllPlaced {}, &s, &[], 1000),
        PlanOutcome::Found
    );
    assert!(serpe.plan().is_empty());
}

#[test]
fn a_goal_ends_as_soon_as_it_holds() {
    let s = State::default();
    let mut serpe: Serpe<depot::Domain, 4, 16> = Serpe::new();
    let task = Task::PlacedIn { c: C2, p: P2 };
    assert_eq!(serpe.run(&task, &s, &[], 1000), PlanOutcome::Found);
    let plan: Vec<String> = serpe.plan().iter().map(|c| c.to_string()).collect();
    assert_eq!(plan, ["carry(c2, p2)"], "the second carry is never planned");
}

/// Multigoals as task arguments, as GTPyhop passes them (`[('achieve', mg1), ('achieve',
/// mg2)]`): each multigoal a set of facts `pos(c) = p` given with the problem, named by an
/// object of a capacity type, so a task or a goal takes one as an argument and the task stays
/// a few bytes on the agenda and on the wire.
#[rae_macros::domain]
mod depots {
    state! {
        type Container = { c1, c2, c3 };
        type Pile = { p1, p2, p3 };
        /// The multigoals a problem names.
        type Goal = ..=4;
        pos(c: Container) -> Pile = p1;
        /// Multigoal `g`'s fact for `c`: where it wants `c`, or `any` where it says nothing.
        rigid want(g: Goal, c: Container) -> Pile | any = any;
    }
    function! {
        placed(g: Goal, c: Container) -> bool = want(g, c) == any || pos(c) == want(g, c);
    }
    action! {
        carry(c: Container, p: Pile) pre: pos(c) != p eff { pos(c) = p; }
    }
    goal! {
        /// Every fact of multigoal `g` holds.
        placed_all(g: Goal) = forall(|c: Container| placed(g, c));
    }
    task! {
        /// Multigoal `a`, then multigoal `b`.
        both(a: Goal, b: Goal);
    }
    method! {
        m_all(g: Goal) for placed_all(g) {
            while exists(|c: Container| !placed(g, c)) {
                carry(c, want(g, c))
            }
        }
        m_both(a: Goal, b: Goal) for both(a, b) {
            achieve(placed_all(a));
            achieve(placed_all(b))
        }
    }
}

#[test]
fn multigoals_are_task_arguments_given_with_the_problem() {
    use depots::*;
    let (g1, g2) = (Goal::nth(0).unwrap(), Goal::nth(1).unwrap());
    let s = State::build(
        Counts { goal: 2 },
        &[
            Given::Want {
                g: g1,
                c: C1,
                value: P2,
            },
            Given::Want {
                g: g1,
                c: C3,
                value: P3,
            },
            Given::Want {
                g: g2,
                c: C1,
                value: P3,
            },
        ],
    )
    .unwrap();
    assert!(!Domain::holds(&Task::PlacedAll { g: g1 }, &s));
    let mut serpe: Serpe<depots::Domain, 4, 16> = Serpe::new();
    assert_eq!(
        serpe.run(&Task::Both { a: g1, b: g2 }, &s, &[], 1000),
        PlanOutcome::Found
    );
    let plan: Vec<String> = serpe.plan().iter().map(|c| c.to_string()).collect();
    assert_eq!(plan, ["carry(c1, p2)", "carry(c3, p3)", "carry(c1, p3)"]);
    // The same goal with the other multigoal: only its own fact is planned for.
    assert_eq!(
        serpe.run(&Task::PlacedAll { g: g2 }, &s, &[], 1000),
        PlanOutcome::Found
    );
    let plan: Vec<String> = serpe.plan().iter().map(|c| c.to_string()).collect();
    assert_eq!(plan, ["carry(c1, p3)"]);
}
