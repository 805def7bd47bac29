//! SeRPE on the docks domain: the slides' put-in-pile example step by step, generated problems
//! whose plans are checked by replaying them, the bounds, and acting with lookahead.

use domains::docks::sim::{generate, slides_s0, Size};
use domains::docks::{large, slides};
use rae_core::plan::{replay, Bound, PlanOutcome, Serpe};
use rae_host::render::Recorder;

#[test]
fn put_in_pile_c1_p2_gives_the_slides_plan_and_refinement_tree() {
    use slides::*;
    let s0 = slides_s0();
    let mut serpe: Serpe<slides::Domain, 16, 32> = Serpe::new();
    let outcome = serpe.run(&Task::PutInPile { c: C1, p: P2 }, &s0, &[], 10_000);
    assert_eq!(outcome, PlanOutcome::Found);
    let plan: Vec<String> = serpe.plan().iter().map(|c| c.to_string()).collect();
    assert_eq!(
        plan,
        [
            "load(r1, c1, nil, p1, d1)",
            "move_to(r1, d1, d2)",
            "unload(r1, c1, c2, p2, d2)"
        ]
    );
    let tree: Vec<String> = serpe
        .tree()
        .iter()
        .map(|r| format!("{}{}", "  ".repeat(r.depth as usize), r.method))
        .collect();
    assert_eq!(
        tree,
        [
            "m2_put_in_pile(r1, c1, p1, d1, p2, d2)",
            "  m1_uncover(c1)",
            "  m2_navigate(r1, d2)",
        ]
    );
    let end = replay::<slides::Domain>(&s0, serpe.plan()).expect("the plan replays");
    assert_eq!(end, *serpe.final_state());
    assert_eq!(end.pile(C1), Some(P2));
    assert_eq!(end.top(P2), Some(C1));
    assert_eq!(end.pos(C1), Some(C2));
}

#[test]
fn nothing_to_do_is_the_empty_plan_of_m1() {
    use slides::*;
    let mut serpe: Serpe<slides::Domain, 16, 32> = Serpe::new();
    assert_eq!(
        serpe.run(&Task::PutInPile { c: C2, p: P2 }, &slides_s0(), &[], 100),
        PlanOutcome::Found
    );
    assert!(serpe.plan().is_empty());
    assert_eq!(serpe.tree()[0].method.to_string(), "m1_put_in_pile(c2, p2)");
}

#[test]
fn uncovering_moves_what_is_on_top_first() {
    use slides::*;
    let s0 = slides_s0();
    let mut serpe: Serpe<slides::Domain, 16, 32> = Serpe::new();
    assert_eq!(
        serpe.run(&Task::PutInPile { c: C3, p: P1 }, &s0, &[], 10_000),
        PlanOutcome::Found
    );
    let plan: Vec<String> = serpe.plan().iter().map(|c| c.to_string()).collect();
    assert_eq!(
        plan,
        [
            "move_to(r1, d1, d2)",
            "load(r1, c2, c3, p2, d2)",
            "unload(r1, c2, nil, p3, d2)",
            "load(r1, c3, nil, p2, d2)",
            "move_to(r1, d2, d1)",
            "unload(r1, c3, c1, p1, d1)",
        ]
    );
    assert!(replay::<slides::Domain>(&s0, serpe.plan()).is_ok());
}

#[test]
fn generated_problems_give_plans_that_replay_to_the_goal() {
    use large::*;
    for size in [
        // Two piles a dock, so what is on a container can be set aside at its dock.
        Size {
            containers: 4,
            piles: 4,
            docks: 2,
            robots: 1,
        },
        Size {
            containers: 12,
            piles: 6,
            docks: 3,
            robots: 2,
        },
        Size {
            containers: 24,
            piles: 8,
            docks: 4,
            robots: 3,
        },
        Size {
            containers: 48,
            piles: 12,
            docks: 6,
            robots: 3,
        },
    ] {
        let s = generate(size).unwrap();
        let c = Container::nth(0).unwrap();
        let target = Pile::nth(1).unwrap();
        let mut serpe: Serpe<large::Domain, 16, 256> = Serpe::new();
        let outcome = serpe.run(&Task::PutInPile { c, p: target }, &s, &[], 200_000);
        assert_eq!(outcome, PlanOutcome::Found, "{size:?}");
        let end =
            replay::<large::Domain>(&s, serpe.plan()).unwrap_or_else(|e| panic!("{size:?}: {e:?}"));
        assert_eq!(end.pile(c), Some(target), "{size:?}");
        // Everything that was on container0 went somewhere: nothing is lost.
        let in_piles = Container::iter()
            .take(size.containers)
            .filter(|x| end.pile(*x).is_some_and(|p| p != Obj::NIL))
            .count();
        assert_eq!(in_piles, size.containers, "{size:?}");
    }
}

/// A generated problem whose task, putting container3 in pile11, recurses past `MIN_DEPTH`
/// (3) on the way: a planner that deep runs out of depth on every line of refinement.
fn deep_problem() -> (large::State, large::Task) {
    let s = generate(Size {
        containers: 48,
        piles: 12,
        docks: 6,
        robots: 3,
    })
    .unwrap();
    let task = large::Task::PutInPile {
        c: large::Container::nth(3).unwrap(),
        p: large::Pile::nth(11).unwrap(),
    };
    (s, task)
}

#[test]
fn bounds_and_unknown_models_are_reported() {
    use slides::*;
    let mut serpe: Serpe<slides::Domain, 16, 32> = Serpe::new();
    assert_eq!(
        serpe.run(&Task::PutInPile { c: C3, p: P1 }, &slides_s0(), &[], 2),
        PlanOutcome::Bound(Bound::Nodes)
    );
    // A DEPTH below MIN_DEPTH does not compile; at MIN_DEPTH (3), uncovering container3 of a
    // generated problem recurses past it; a deeper planner is not stopped by its depth.
    let (s, deep_task) = deep_problem();
    let mut shallow: Serpe<large::Domain, 3, 256> = Serpe::new();
    assert_eq!(
        shallow.run(&deep_task, &s, &[], 100_000),
        PlanOutcome::Bound(Bound::Depth)
    );
    let mut deep: Serpe<large::Domain, 16, 256> = Serpe::new();
    assert_ne!(
        deep.run(&deep_task, &s, &[], 100_000),
        PlanOutcome::Bound(Bound::Depth)
    );
    // A plan of 2 steps at most, with room on the trail: the length stops it.
    let mut short: Serpe<slides::Domain, 16, 2, 1, 64> = Serpe::new();
    assert_eq!(
        short.run(&Task::PutInPile { c: C3, p: P1 }, &slides_s0(), &[], 10_000),
        PlanOutcome::Bound(Bound::Length)
    );
    // Room for the plan but for 2 changes after a choice point: the undo trail stops it.
    let mut forgetful: Serpe<slides::Domain, 16, 32, 1, 2> = Serpe::new();
    assert_eq!(
        forgetful.run(&Task::PutInPile { c: C3, p: P1 }, &slides_s0(), &[], 10_000),
        PlanOutcome::Bound(Bound::Trail)
    );
    // With a trail of 32 the same search finds a plan.
    let mut roomy: Serpe<slides::Domain, 16, 32> = Serpe::new();
    assert_eq!(
        roomy.run(&Task::PutInPile { c: C3, p: P1 }, &slides_s0(), &[], 10_000),
        PlanOutcome::Found
    );

    // The fetch domain's commands have no models: the planner says which one it met.
    use domains::fetch;
    let mut f: Serpe<fetch::Domain, 8, 16> = Serpe::new();
    let out = f.run(
        &fetch::Task::Fetch {
            r: fetch::R1,
            c: fetch::C2,
        },
        &fetch::State::default(),
        &[],
        100,
    );
    assert_eq!(
        out,
        PlanOutcome::NoModel(fetch::Command::MoveTo {
            r: fetch::R1,
            l: fetch::LOC1
        })
    );
}

#[test]
fn a_task_without_any_plan_is_no_plan() {
    use slides::*;
    let mut s = slides_s0();
    // Make every dock unreachable: r1 cannot leave d1, and c3 is at d2.
    for d in Dock::iter() {
        for e in Dock::iter() {
            s.apply(&Fact::Adjacent { d, e, value: false }).unwrap();
        }
    }
    let mut serpe: Serpe<slides::Domain, 16, 32> = Serpe::new();
    assert_eq!(
        serpe.run(&Task::PutInPile { c: C3, p: P1 }, &s, &[], 10_000),
        PlanOutcome::NoPlan
    );
}

#[test]
fn no_plan_says_where_the_search_came_closest() {
    use rae_core::plan::Why;
    use slides::*;
    let mut s = slides_s0();
    for d in Dock::iter() {
        for e in Dock::iter() {
            s.apply(&Fact::Adjacent { d, e, value: false }).unwrap();
        }
    }
    let mut serpe: Serpe<slides::Domain, 16, 32> = Serpe::new();
    assert_eq!(
        serpe.run(&Task::PutInPile { c: C3, p: P1 }, &s, &[], 10_000),
        PlanOutcome::NoPlan
    );
    // r1 would fetch c3 from p2 at d2, but no method drives it there from d1.
    let dead = serpe.dead_end().expect("a failure was recorded");
    assert_eq!(dead.depth, 1);
    assert_eq!(dead.why, Why::NoCandidate(Task::Navigate { r: R1, d: D2 }));
    let method = dead.method.as_ref().expect("inside a method");
    assert!(
        method.to_string().starts_with("m2_put_in_pile(r1, c3"),
        "{method}"
    );

    // A task with no candidate at all fails at the root.
    let mut empty = slides_s0();
    empty
        .apply(&Fact::Pile {
            c: C3,
            value: Obj::NIL,
        })
        .unwrap();
    assert_eq!(
        serpe.run(&Task::PutInPile { c: C3, p: P1 }, &empty, &[], 10_000),
        PlanOutcome::NoPlan
    );
    let dead = serpe.dead_end().expect("a failure was recorded");
    assert_eq!((dead.depth, &dead.method), (0, &None));
    assert_eq!(dead.why, Why::NoCandidate(Task::PutInPile { c: C3, p: P1 }));
}

fn act(lookahead: bool) -> (Recorder, ()) {
    (rae_host::run::blocked_dock(lookahead, 400).recorder, ())
}

#[test]
fn lookahead_needs_no_retry_where_plain_rae_retries_and_fails() {
    let (plain, _) = act(false);
    let retries = plain
        .lines()
        .iter()
        .filter(|l| l.contains("Retry:"))
        .count();
    assert!(retries > 10, "plain RAE retries ({retries})");
    // robot0 holds the container and drives around the occupied dock: 400 ticks do not end it.
    assert!(
        !plain.lines().iter().any(|l| l.contains("accomplished")),
        "{}",
        plain.log()
    );

    let (ahead, ()) = act(true);
    assert_eq!(
        ahead
            .lines()
            .iter()
            .filter(|l| l.contains("Retry:"))
            .count(),
        0,
        "{}",
        ahead.log()
    );
    assert!(ahead.lines().contains(&"s0 chose m2_put_in_pile(robot1, container0, pile0, dock0, pile1, dock1) for put_in_pile(container0, pile1); push at depth 0"), "{}", ahead.log());
    assert_eq!(
        ahead.lines().last().copied(),
        Some("s0 accomplished put_in_pile(container0, pile1)")
    );
    assert_eq!(ahead.metrics.retries, 0);
    assert!(plain.metrics.retry_ratio() > 10.0);
    assert_eq!(plain.metrics.success_ratio(), 0.0);
    assert_eq!(ahead.metrics.success_ratio(), 1.0);
}

/// Runs put_in_pile(c1, p2) from the slides' s0 with a lookahead actor; at tick 1 the robot is
/// pushed from d1 to d3 while it loads, so the load fails.
fn lookahead_actor(mode: rae_core::plan::LookaheadMode) -> (u32, (u32, u32), slides::State) {
    use rae_core::acting::sim::{ModelWorld, Script, Sim};
    use rae_core::plan::LookaheadActor;
    use slides::*;
    let s0 = slides_s0();
    let tasks = [(0, Task::PutInPile { c: C1, p: P2 })];
    let push = [
        (1, Fact::Loc { r: R1, value: D3 }),
        (
            1,
            Fact::Occupied {
                d: D1,
                value: false,
            },
        ),
        (1, Fact::Occupied { d: D3, value: true }),
    ];
    let mut sim: Sim<'_, slides::Domain, ModelWorld<slides::Domain>> = Sim::new(
        ModelWorld::new(s0.clone()),
        Script {
            facts: &push,
            ..Script::tasks(&tasks)
        },
    )
    .unwrap();
    let mut actor: LookaheadActor<slides::Domain, 16, 32> = LookaheadActor::new(mode, s0, 10_000);
    for _ in 0..50 {
        actor.step(&mut sim);
        if actor.is_idle() && sim.is_finished() {
            break;
        }
        sim.tick();
    }
    (actor.plans, sim.outcomes(), sim.world().truth.clone())
}

#[test]
fn refine_lookahead_plans_before_every_command() {
    let (plans, outcomes, truth) = lookahead_actor(rae_core::plan::LookaheadMode::Eager);
    assert_eq!(outcomes, (1, 0));
    assert_eq!(truth.pile(slides::C1), Some(slides::P2));
    // load (fails: pushed), move back, load, move, unload: a plan before each, one at the end.
    assert!(plans >= 5, "{plans}");
}

#[test]
fn refine_lazy_lookahead_replans_only_when_the_plan_breaks() {
    let (plans, outcomes, truth) = lookahead_actor(rae_core::plan::LookaheadMode::Lazy);
    assert_eq!(outcomes, (1, 0));
    assert_eq!(truth.pile(slides::C1), Some(slides::P2));
    assert_eq!(truth.loc(slides::R1), Some(slides::D2));
    assert_eq!(plans, 2, "the first plan, and one after the push broke it");
}

#[test]
fn swap_hands_back_the_fact_that_undoes_it() {
    use rae_core::{acting::model, Domain};
    let s = generate(Size {
        containers: 12,
        piles: 6,
        docks: 3,
        robots: 2,
    })
    .unwrap();
    let task = large::Task::PutInPile {
        c: large::Container::nth(0).unwrap(),
        p: large::Pile::nth(1).unwrap(),
    };
    let mut serpe: Serpe<large::Domain, 16, 256> = Serpe::new();
    assert_eq!(serpe.run(&task, &s, &[], 200_000), PlanOutcome::Found);
    // Every effect of every command of the plan, in the state it meets: the fact handed back
    // restores the state, and differs from the one applied wherever the value changed.
    let mut state = s.clone();
    let mut changed = 0;
    for command in serpe.plan() {
        let effects = model::effects::<large::Domain>(command, &state).unwrap();
        for fact in &effects {
            let before = state.clone();
            let undo = large::Domain::swap(&mut state, fact).unwrap();
            if state != before {
                changed += 1;
                assert_ne!(&undo, fact);
            }
            let mut back = state.clone();
            large::Domain::apply(&mut back, &undo).unwrap();
            assert_eq!(back, before, "{command}: {fact} undone by {undo}");
        }
    }
    assert!(changed > 0);
    assert_eq!(&state, serpe.final_state());
}

#[test]
fn an_exhausted_search_undoes_every_change() {
    // Too shallow for the task: every line of refinement fails, each after changing the state,
    // and the search goes back through all of its choice points.
    let (s, task) = deep_problem();
    let mut shallow: Serpe<large::Domain, 3, 256> = Serpe::new();
    assert_eq!(
        shallow.run(&task, &s, &[], 100_000),
        PlanOutcome::Bound(Bound::Depth)
    );
    assert!(shallow.nodes() > 1);
    assert_eq!(shallow.final_state(), &s);
}
