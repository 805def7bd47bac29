//! The UPOM authors' chargeable robot with their problems as they are (`domains::cr`): the
//! converted problems read back, the costs each problem gives, their commands' semantics in the
//! world, UPOM with their semantics, and a seeded slice of `lab upom --authors`.

use domains::cr::{self, problems, Command, Domain as Cr, Fact, Location, State, Task};
use lab::upom::authors;
use rae_core::acting::sim::World;
use rae_core::plan::{Semantics, Upom, Utility};
use rae_core::{Choose, Coroutine as _, Domain as _, Reason};

fn at(k: usize) -> cr::Obj {
    Location::nth(k).unwrap()
}

#[test]
fn their_problems_read_as_they_are() {
    let all = problems::all();
    assert_eq!(all.len(), 123);
    // Their problem3_fetch.py: locations 1-4, edges 1-3, 2-3, 3-4; r1 at 2 with 4 units; c1 at
    // 1; o1 unknown, really in 4; move 10, perceive 3; fetch at tick 5.
    let p = problems::get(3).unwrap();
    assert_eq!(p.locations, 4);
    assert_eq!(p.edges, vec![(0, 2), (1, 2), (2, 3)]);
    assert_eq!(p.containers, vec![(3, cr::O1)]);
    assert_eq!(
        p.tasks,
        vec![(
            5,
            Task::Fetch {
                r: cr::R1,
                o: cr::O1
            }
        )]
    );
    let s = p.state();
    assert_eq!(Location::count(&s), 4);
    assert_eq!(s.loc(cr::R1), Some(at(1)));
    assert_eq!(s.battery(cr::R1), Some(4));
    assert_eq!(s.pos(cr::C1), Some(at(0)));
    assert_eq!(s.pos(cr::O1), Some(cr::UNKNOWN));
    // 1 -> 3 -> 4, and 1 -> 3 -> 2.
    assert_eq!(s.dist(at(0), at(3)), Some(2));
    assert_eq!(s.dist(at(0), at(1)), Some(2));
    // Problem 100: the charger is r2's, which holds it.
    let s = problems::get(100).unwrap().state();
    assert_eq!(s.pos(cr::C1), Some(cr::R2));
    assert_eq!(s.load(cr::R2), Some(cr::C1));
    // Problem 35: an emergency at location 2 two ticks after the task.
    let p = problems::get(35).unwrap();
    assert_eq!(
        p.tasks,
        vec![
            (
                8,
                Task::Fetch {
                    r: cr::R1,
                    o: cr::O1
                }
            ),
            (
                10,
                Task::Emergency {
                    r: cr::R1,
                    l: at(1),
                    i: 1
                }
            )
        ]
    );
}

#[test]
fn each_problem_gives_its_costs() {
    let mv = Command::MoveOn {
        r: cr::R1,
        from: at(0),
        to: at(2),
    };
    let look = Command::Perceive { l: at(0) };
    let s3 = problems::get(3).unwrap().state();
    let s35 = problems::get(35).unwrap().state();
    let s100 = problems::get(100).unwrap().state();
    assert_eq!((Cr::cost_in(&mv, &s3), Cr::cost_in(&look, &s3)), (10, 3));
    assert_eq!((Cr::cost_in(&mv, &s35), Cr::cost_in(&look, &s35)), (2, 2));
    let take = Command::Take {
        r: cr::R1,
        o: cr::O1,
    };
    assert_eq!(Cr::cost_in(&take, &s100), 5);
}

/// Carries `command` out in the world: its result and the facts observed.
fn finish(w: &mut problems::CrWorld, c: &Command) -> (Result<(), Reason>, Vec<Fact>) {
    let mut facts = Vec::new();
    let r = w.finish(c, &mut |f| facts.push(f));
    (r, facts)
}

#[test]
fn the_world_does_what_their_commands_do() {
    let p = problems::get(3).unwrap();
    let mut w = p.world(7);
    // r1 at 2; looking at 4 (which it need not stand at, as in their perceive) shows o1.
    let (r, facts) = finish(&mut w, &Command::Perceive { l: at(3) });
    assert_eq!(r, Ok(()));
    assert!(facts.contains(&Fact::Pos {
        i: cr::O1,
        value: at(3)
    }));
    // During an emergency their move fails, whatever the draw.
    let _ = w.truth.apply(&Fact::EmergencyHandling {
        r: cr::R1,
        value: true,
    });
    let mv = Command::MoveOn {
        r: cr::R1,
        from: at(1),
        to: at(2),
    };
    for _ in 0..20 {
        assert_eq!(finish(&mut w, &mv).0, Err(Reason::Precondition));
    }
    // A failed emergency move ends the emergency; short of charge, it empties the battery.
    let _ = w.truth.apply(&Fact::Battery {
        r: cr::R1,
        value: 1,
    });
    let hurry = Command::MoveToEmergency {
        r: cr::R1,
        from: at(1),
        to: at(3),
    };
    let (r, facts) = finish(&mut w, &hurry);
    assert_eq!(r, Err(Reason::Precondition));
    assert!(facts.contains(&Fact::Battery {
        r: cr::R1,
        value: 0
    }));
    assert_eq!(w.truth.emergency_handling(cr::R1), Some(false));
    // Their wait changes nothing in the world (the emergency's end is another stack's).
    let _ = w.truth.apply(&Fact::EmergencyHandling {
        r: cr::R1,
        value: true,
    });
    let (r, facts) = finish(&mut w, &Command::Wait { r: cr::R1 });
    assert_eq!((r, facts.len()), (Ok(()), 0));
    assert_eq!(w.truth.emergency_handling(cr::R1), Some(true));
}

#[test]
fn their_semantics_plan_only_between_two_candidates() {
    let s: State = problems::get(3).unwrap().state();
    // move_to has one method; fetch has two.
    let one = Task::MoveTo {
        r: cr::R1,
        l: at(0),
    };
    let two = Task::Fetch {
        r: cr::R1,
        o: cr::O1,
    };
    let mut theirs = Upom::<Cr, 32, 4096>::new(10, Utility::Efficiency, 1);
    theirs.semantics = Semantics::AUTHORS;
    theirs.sense = cr::sense;
    assert!(theirs.choose(&one, &s, &[]).is_some());
    assert_eq!(theirs.total_rollouts, 0);
    assert!(theirs.choose(&two, &s, &[]).is_some());
    assert_eq!(theirs.total_rollouts, 10);
    let mut ours = Upom::<Cr, 32, 4096>::new(10, Utility::Efficiency, 1);
    ours.sense = cr::sense;
    assert!(ours.choose(&one, &s, &[]).is_some());
    assert_eq!(ours.total_rollouts, 10);
}

/// The tick of each command trigger.
#[derive(Default)]
struct Triggers {
    now: u32,
    ticks: Vec<u32>,
}

impl rae_core::Trace<Cr> for Triggers {
    fn record(&mut self, event: &rae_core::Event<'_, Cr>) {
        if let rae_core::Event::Trigger { .. } = event {
            self.ticks.push(self.now);
        }
    }

    fn tick(&mut self, now: u32) {
        self.now = now;
    }
}

/// Under their timing a task's first command is triggered in the tick the task arrives (their
/// stacks refine on to a command before handing over); stepped once a tick, some ticks later.
#[test]
fn their_timing_refines_to_the_first_command_within_the_arrival_tick() {
    use rae_core::acting::sim::{Script, Sim};
    let p = problems::get(3).unwrap();
    let tasks = p.tasks();
    let arrival = tasks[0].0;
    let first = |theirs: bool| {
        let mut rae = rae_core::Rae::<Cr, 2, 32>::new(p.state());
        let mut sim: Sim<'_, Cr, _> = Sim::new(p.world(1), Script::tasks(&tasks)).unwrap();
        let mut trace = Triggers::default();
        let mut chooser = rae_core::FirstApplicable;
        if theirs {
            sim.run_with(
                &mut authors::Refining(&mut rae),
                &mut trace,
                &mut chooser,
                50,
            );
        } else {
            sim.run_with(&mut rae, &mut trace, &mut chooser, 50);
        }
        trace.ticks[0]
    };
    assert_eq!(first(true), arrival);
    assert!(first(false) > arrival, "stepped: {}", first(false));
}

#[test]
fn every_run_ends_with_an_outcome_per_task() {
    for n in [3, 35, 110] {
        let p = problems::get(n).unwrap();
        for seed in 0..3 {
            for timing in [authors::Timing::THEIRS, authors::Timing::OURS] {
                let mut plain = rae_core::FirstApplicable;
                let m = authors::run(&p, &mut plain, seed, timing);
                assert_eq!(m.outcomes.len(), p.tasks.len(), "problem {n}, seed {seed}");
                let mut upom = Upom::<Cr, 32, 4096>::new(25, Utility::Efficiency, seed);
                upom.semantics = Semantics::AUTHORS;
                upom.sense = cr::sense;
                let m = authors::run(&p, &mut upom, seed, timing);
                assert_eq!(m.outcomes.len(), p.tasks.len(), "problem {n}, seed {seed}");
                assert!(m.outcomes.iter().all(|(s, _)| s.is_some()));
            }
        }
    }
}

/// The authors' figures (the table): on problem 3 plain RAE succeeds one time in ten
/// and UPOM three times in four or more; on problem 100 plain RAE never does.
#[test]
fn upom_beats_plain_rae_where_their_figures_say() {
    let seeds = 20;
    for (n, plain_at_most, upom_at_least) in [(3, 0.35, 0.7), (100, 0.0, 0.8)] {
        let p = problems::get(n).unwrap();
        let plain = authors::row(&p, 0, seeds, 1, authors::Timing::OURS);
        let upom = authors::row(&p, 2, seeds, 1, authors::Timing::OURS);
        for r in [&plain, &upom] {
            assert!((0.0..=1.0).contains(&r.success_ratio()));
            // A task's efficiency is at most 1 / its cheapest command.
            assert!((0.0..=0.5).contains(&r.efficiency()));
            assert!(r.retry_ratio() >= 0.0);
        }
        assert!(
            plain.success_ratio() <= plain_at_most,
            "problem {n}: plain {}",
            plain.success_ratio()
        );
        assert!(
            upom.success_ratio() >= upom_at_least,
            "problem {n}: UPOM {}",
            upom.success_ratio()
        );
        assert!(upom.efficiency() > plain.efficiency());
    }
    let table = authors::table(&[35], 2, 1, authors::Timing::OURS);
    assert_eq!(table.lines().count(), 2 + authors::CHOOSERS.len());
}

#[test]
fn a_line_the_format_does_not_have_is_refused_naming_its_line() {
    let refused = |text: &str| problems::parse(text).expect_err(text);
    let e = refused("edge 1 2");
    assert_eq!(
        (e.line, e.what.as_str()),
        (1, "outside a problem: `edge 1 2`")
    );
    let e = refused("# a comment\n\nend");
    assert_eq!((e.line, e.what.as_str()), (3, "outside a problem: `end`"));
    let e = refused("problem 7\nlocations 1 2\nedge 1 3\nend");
    assert_eq!((e.line, e.what.as_str()), (3, "an edge: `edge 1 3`"));
    let e = refused("problem 7\ncost fly 3\nend");
    assert_eq!(e.what, "a command's duration: `cost fly 3`");
    let e = refused("problem 7\ncost move 21\nend");
    assert_eq!(e.what, "a duration: `cost move 21`");
    // Their `moveCharger` has no command here: read and left out.
    let p = problems::parse("problem 7\nlocations 1\ncost moveCharger 3\ncost move 4\nend")
        .expect("a problem");
    assert_eq!(p[0].durations, vec![(cr::K_MOVE, 4)]);
}

/// A rollout undone by its trail leaves the state as a copy would: with no trail (every
/// rollout put back by a copy), a trail of one fact (a copy past the first change) and one of
/// 512 (no copy), the same decisions and the same statistics.
#[test]
fn undoing_a_rollout_is_the_same_as_copying_the_state() {
    let s: State = problems::get(35).unwrap().state();
    let task = Task::Fetch {
        r: cr::R1,
        o: cr::O1,
    };
    for semantics in [Semantics::AUTHORS, Semantics::OURS] {
        let mut copied = Upom::<Cr, 32, 4096>::new(50, Utility::Efficiency, 5);
        let mut short = Upom::<Cr, 32, 4096, 1>::new(50, Utility::Efficiency, 5);
        let mut undone = Upom::<Cr, 32, 4096, 512>::new(50, Utility::Efficiency, 5);
        (copied.sense, short.sense, undone.sense) = (cr::sense, cr::sense, cr::sense);
        (copied.semantics, short.semantics, undone.semantics) = (semantics, semantics, semantics);
        for _ in 0..5 {
            let a = copied.choose(&task, &s, &[]).map(|m| m.instance());
            assert_eq!(a, short.choose(&task, &s, &[]).map(|m| m.instance()));
            assert_eq!(a, undone.choose(&task, &s, &[]).map(|m| m.instance()));
            let stats: Vec<_> = copied.root_stats().collect();
            assert_eq!(stats, short.root_stats().collect::<Vec<_>>());
            assert_eq!(stats, undone.root_stats().collect::<Vec<_>>());
            assert!(stats.iter().any(|&(_, visits, _)| visits > 0));
        }
    }
}

/// Their cut-off: a rollout stopped a few tasks and commands past the choice is worth what
/// the heuristic says the rest is worth: nothing without one, the efficiency of what it has
/// spent where the rest is free (an infinite efficiency), and with theirs the cost of the rest
/// `1 / (5 · battery)` more. One rollout, so that the three take the same path.
#[test]
fn a_rollout_cut_off_is_worth_what_the_heuristic_says() {
    let s: State = problems::get(3).unwrap().state();
    let task = Task::Fetch {
        r: cr::R1,
        o: cr::O1,
    };
    let value = |heuristic: fn(&Task, &State) -> f32| {
        let mut u = Upom::<Cr, 32, 4096>::new(1, Utility::Efficiency, 3);
        u.sense = cr::sense;
        u.semantics = Semantics {
            depth: Some(3),
            ..Semantics::AUTHORS
        };
        u.heuristic = heuristic;
        let _ = u.choose(&task, &s, &[]);
        let q: Vec<f32> = u.root_stats().map(|(_, _, q)| q).collect();
        assert_eq!(q.len(), 1);
        q[0]
    };
    // Three tasks and commands do not fetch anything: the rollout is cut off.
    assert_eq!(value(rae_core::plan::no_heuristic::<Cr>), 0.0);
    let free = value(|_, _| f32::INFINITY);
    let theirs = value(cr::heuristic);
    assert!(free > 0.0 && theirs > 0.0, "{free} {theirs}");
    // The difference of the costs is 1 / (5 · b) for a battery b of 1 to 4 units.
    let rest = 1.0 / theirs - 1.0 / free;
    assert!(
        (1..=4).any(|b| (rest - 1.0 / (5.0 * b as f32)).abs() < 1e-3),
        "{rest}"
    );
}

/// With the locks, a robot's second command starts when its first ends: both last their
/// costs, one after the other; without them they run side by side.
#[test]
fn a_robots_commands_wait_for_its_lock() {
    use rae_core::acting::sim::{Script, Sim};
    use rae_core::{CommandId, Input, Platform as _, Status};
    let p = problems::get(3).unwrap();
    let at = p.state().loc(cr::R1).unwrap();
    let ends = |locks: bool| {
        let mut world = p.world(1);
        world.durations = true;
        let mut sim: Sim<'_, Cr, _> = Sim::new(world, Script::tasks(&[])).unwrap();
        let mut locked = authors::Locked::new(&mut sim);
        locked.off = !locks;
        let first = Command::Stay { r: cr::R1, l: at };
        let second = Command::StayForEmergency { r: cr::R1, l: at };
        locked.trigger(CommandId(1), &first).unwrap();
        locked.trigger(CommandId(2), &second).unwrap();
        let mut ends = Vec::new();
        for _ in 0..40 {
            while let Some(input) = locked.poll() {
                if let Input::Status(id, Status::Done) = input {
                    ends.push((id.0, locked.now().unwrap()));
                }
            }
            locked.inner.tick();
        }
        ends
    };
    let s = p.state();
    let cost = |c: &Command| u32::from(<Cr as rae_core::Domain>::cost_in(c, &s));
    let (a, b) = (
        cost(&Command::Stay { r: cr::R1, l: at }),
        cost(&Command::StayForEmergency { r: cr::R1, l: at }),
    );
    assert_eq!(ends(true), vec![(1, a), (2, a + b)]);
    let mut side_by_side = ends(false);
    side_by_side.sort_by_key(|e| e.1);
    assert_eq!(side_by_side.iter().map(|e| e.1).max(), Some(a.max(b)));
}
