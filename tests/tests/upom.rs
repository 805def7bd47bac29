//! UPOM and the authors' metrics: a hand-checked run of the slippery docks, UPOM's choices on
//! a tiny domain where the answer is known, and a small seeded slice of the evaluation.

use domains::slippery::{self as sl, Domain as S};
use lab::upom::{charger_row, slippery_expected, slippery_row};
use rae_core::acting::sim::{Fault, ModelWorld, Script, Sim};
use rae_core::plan::{Imagined, Rng, Upom, Utility};
use rae_core::{Choose, Domain as _, FirstApplicable, Frames, Parents, Rae, Reason};
use rae_host::upom::{Metrics, FAILED_COMMAND_COST};

fn start() -> sl::State {
    let mut s = sl::State::default();
    s.apply(&sl::Fact::Loc {
        r: sl::R1,
        value: sl::D1,
    })
    .unwrap();
    s.apply(&sl::Fact::Pos {
        c: sl::C1,
        value: sl::D1,
    })
    .unwrap();
    s
}

/// deliver(c1, d2) from d1 in a world that never slips, but with the first fast move failing:
/// load (1), move_to fails (20), Retry picks the crawl (3), unload (1).
#[test]
fn metrics_as_the_authors_count_them() {
    let tasks = [(
        0,
        sl::Task::Deliver {
            c: sl::C1,
            d: sl::D2,
        },
    )];
    let faults = [Fault {
        command: sl::Command::MoveTo {
            r: sl::R1,
            from: sl::D1,
            to: sl::D2,
        },
        occurrence: 1,
        reason: Reason::Platform(1),
    }];
    let script = Script {
        faults: &faults,
        ..Script::tasks(&tasks)
    };
    let mut rae = Rae::<S, 1, 16>::new(start());
    let mut sim: Sim<'_, S, _> = Sim::new(ModelWorld::new(start()), script.clone()).unwrap();
    let mut m = Metrics::<S>::default();
    sim.run_with(&mut rae, &mut m, &mut FirstApplicable, 100);
    assert_eq!(sim.outcomes(), (1, 0));
    assert_eq!(m.cost, 1 + FAILED_COMMAND_COST + 3 + 1);
    // One failed method replaced by another candidate: one retry, one pop.
    assert_eq!((m.retries, m.pops), (1, 1));

    // The log's metrics count the same.
    let mut rae = Rae::<S, 1, 16>::new(start());
    let mut sim: Sim<'_, S, _> = Sim::new(ModelWorld::new(start()), script).unwrap();
    let mut rec = rae_host::render::Recorder::new();
    sim.run_with(&mut rae, &mut rec, &mut FirstApplicable, 100);
    let r = rec.metrics;
    assert_eq!((r.retried, r.retries, r.cost, r.commands), (1, 1, 25, 4));
    assert_eq!(r.authors_efficiency(), 1.0 / 25.0);
}

/// The declared costs and weights reach the generated domain.
#[test]
fn declared_costs_and_weights() {
    let mv = sl::Command::MoveTo {
        r: sl::R1,
        from: sl::D1,
        to: sl::D2,
    };
    let crawl = sl::Command::Crawl {
        r: sl::R1,
        from: sl::D1,
        to: sl::D2,
    };
    assert_eq!((S::cost(&mv), S::cost(&crawl)), (1, 3));
    assert_eq!(S::failure(&mv), (0.34f64 * 65536.0).round() as u16);
    assert_eq!(S::failure(&crawl), 0);
}

/// For navigate(r1, d2): by success, the sure crawl; by efficiency, the fast lane
/// (0.66 × 1/1 against 1/3), which first-applicable takes too.
#[test]
fn upom_chooses_by_its_utility() {
    let task = sl::Task::Navigate {
        r: sl::R1,
        d: sl::D2,
    };
    let s = start();
    let name = |m: Option<sl::Method>| m.map(|m| m.to_string()).unwrap_or_default();
    let mut succ = Upom::<S, 16, 256>::new(100, Utility::Success, 7);
    assert!(name(succ.choose(&task, &s, &[])).starts_with("m_slow"));
    let mut eff = Upom::<S, 16, 256>::new(100, Utility::Efficiency, 7);
    assert!(name(eff.choose(&task, &s, &[])).starts_with("m_fast"));
    let first = <FirstApplicable as Choose<S>>::choose(&mut FirstApplicable, &task, &s, &[]);
    assert!(name(first).starts_with("m_fast"));
    // Both candidates were tried at the root, and the visits add up to the rollouts.
    let visits: u32 = succ.root_stats().map(|(_, n, _)| n).sum();
    assert_eq!((succ.root_stats().count(), visits), (2, 100));
}

#[test]
fn the_generator_is_seeded() {
    let (mut a, mut b) = (Rng::new(3), Rng::new(3));
    assert!((0..100).all(|_| a.next_u64() == b.next_u64()));
    assert_eq!(sl::sim::generate(9), sl::sim::generate(9));
    assert!((0..1000).all(|_| a.below(7) < 7));
}

/// A small slice of the evaluation: UPOM at 100 rollouts by success is at least as successful
/// as first-applicable on the slippery docks, and the ratios are ratios.
#[test]
fn a_small_slice_of_the_evaluation() {
    let first = slippery_row(0, 20, 3);
    let upom = slippery_row(7, 20, 3);
    assert_eq!((first.tasks, upom.tasks), (20, 20));
    assert!(upom.success_ratio() >= first.success_ratio());
    for r in [&first, &upom] {
        assert!((0.0..=1.0).contains(&r.success_ratio()));
        assert!(r.efficiency() <= r.success_ratio());
        assert!(r.retries <= r.pops);
    }
}

/// The chargeable robot's rows are computed as defined, whatever their values.
#[test]
fn the_chargeable_robot_slice() {
    for k in [0, 4] {
        let r = charger_row(k, 10, 5);
        assert!(r.tasks >= 10);
        assert!(r.efficiency() <= r.success_ratio() && r.retries <= r.pops);
    }
    // The battery decides: a move longer than the charge cannot be made.
    let (s, truth, tasks) = domains::charger::sim::generate(5);
    let b = s.battery(domains::charger::R1);
    assert!(b.is_some_and(|b| (1..=4).contains(&b)));
    assert!(truth
        .pos(domains::charger::O1)
        .is_some_and(|p| p != domains::charger::UNKNOWN));
    assert_eq!(tasks[0].0, 0);
}

/// A chooser that records where each choice is made, choosing first-applicable.
#[derive(Default)]
struct Where(Vec<(String, usize, u32)>);

impl Choose<S> for Where {
    fn choose(
        &mut self,
        task: &sl::Task,
        state: &sl::State,
        tried: &[rae_core::InstanceId],
    ) -> Option<sl::Method> {
        <FirstApplicable as Choose<S>>::choose(&mut FirstApplicable, task, state, tried)
    }
    fn choose_within(
        &mut self,
        task: &sl::Task,
        state: &sl::State,
        tried: &[rae_core::InstanceId],
        parents: Parents<'_, S>,
    ) -> Option<sl::Method> {
        self.0
            .push((task.to_string(), parents.len(), parents.spent()));
        self.choose(task, state, tried)
    }
}

/// The engine hands a chooser the frames below the task and what their current refinement
/// has spent (none for the external task, whose stack is new): after load (1), navigate(r1, d2) has m_deliver below it and 1 spent; when its
/// fast move fails, Retry asks again with the same frame below, the failed attempt discarded.
#[test]
fn the_engine_hands_the_parents() {
    let tasks = [(
        0,
        sl::Task::Deliver {
            c: sl::C1,
            d: sl::D2,
        },
    )];
    let faults = [Fault {
        command: sl::Command::MoveTo {
            r: sl::R1,
            from: sl::D1,
            to: sl::D2,
        },
        occurrence: 1,
        reason: Reason::Platform(1),
    }];
    let script = Script {
        faults: &faults,
        ..Script::tasks(&tasks)
    };
    let mut rae = Rae::<S, 1, 16>::new(start());
    let mut sim: Sim<'_, S, _> = Sim::new(ModelWorld::new(start()), script).unwrap();
    let mut chooser = Where::default();
    sim.run_with(&mut rae, &mut (), &mut chooser, 100);
    assert_eq!(sim.outcomes(), (1, 0));
    let seen: Vec<(&str, usize, u32)> =
        chooser.0.iter().map(|(t, n, c)| (&t[..], *n, *c)).collect();
    assert_eq!(
        seen,
        [
            ("deliver(c1, d2)", 0, 0),
            ("navigate(r1, d1)", 1, 0),
            ("navigate(r1, d2)", 1, 1),
            ("navigate(r1, d2)", 1, 1),
        ]
    );
}

/// Frames that have spent `.1`.
struct Spent<'a>(&'a [sl::Method], u32);

impl Frames<S> for Spent<'_> {
    fn count(&self) -> usize {
        self.0.len()
    }
    fn frame(&self, k: usize) -> Option<&sl::Method> {
        self.0.get(k)
    }
    fn spent(&self) -> u32 {
        self.1
    }
}

/// Through the parent stack, UPOM by efficiency values the loaded move by the whole task: alone,
/// navigate(r1, d2) takes the fast lane (0.66 × 1/1 against 1/3); under m_deliver, after a crawl
/// to the container and its load (4 spent), the crawl (1/(4+3+1)) beats the fast lane
/// (0.66 × 1/(4+1+1)).
#[test]
fn rollouts_go_on_through_the_parents() {
    let mut s = start();
    s.apply(&sl::Fact::Pos {
        c: sl::C1,
        value: sl::R1,
    })
    .unwrap();
    s.apply(&sl::Fact::Cargo {
        r: sl::R1,
        value: sl::C1,
    })
    .unwrap();
    let task = sl::Task::Navigate {
        r: sl::R1,
        d: sl::D2,
    };
    // m_deliver(r1, c1, d2, d1), run to its second navigate (navigate, load, navigate).
    let deliver = sl::Task::Deliver {
        c: sl::C1,
        d: sl::D2,
    };
    let mut parent = rae_core::Instances::<S>::new(&deliver, &start())
        .next()
        .unwrap();
    for _ in 0..3 {
        let _ = rae_core::Coroutine::resume(&mut parent, &s);
    }
    let name = |m: Option<sl::Method>| m.map(|m| m.to_string()).unwrap_or_default();
    let mut alone = Upom::<S, 16, 256>::new(200, Utility::Efficiency, 7);
    assert!(name(alone.choose(&task, &s, &[])).starts_with("m_fast"));
    let frames = Spent(core::slice::from_ref(&parent), 4);
    let mut within = Upom::<S, 16, 256>::new(200, Utility::Efficiency, 7);
    let chosen = within.choose_within(&task, &s, &[], Parents::new(&frames));
    assert!(name(chosen).starts_with("m_slow"));
    // Its Q is the whole task's efficiency: 1/8 for the crawl.
    let q_slow = within
        .root_stats()
        .map(|(_, _, q)| q)
        .fold(0.0f32, f32::max);
    assert!((q_slow - 1.0 / 8.0).abs() < 1e-6);
}

/// What a rollout imagines a look shows: the container at the location looked at with one
/// chance in the locations not looked at before.
#[test]
fn imagined_sensing_spreads_the_unseen_evenly() {
    use domains::sensing as se;
    let mut rng = Rng::new(11);
    let mut at_l1 = 0;
    for _ in 0..4000 {
        let mut s = se::State::default();
        s.apply(&se::Fact::View {
            l: se::L1,
            value: true,
        })
        .unwrap();
        let mut trail: rae_core::heapless::Vec<se::Fact, 8, u16> = rae_core::heapless::Vec::new();
        let mut imagined = Imagined::new(&mut s, trail.as_mut_view());
        se::sense(&se::Command::Look { l: se::L1 }, &mut imagined, &mut rng);
        // What it imagined is recorded to be undone.
        assert_eq!(trail.len(), usize::from(s.pos(se::C1) == Some(se::L1)));
        at_l1 += u32::from(s.pos(se::C1) == Some(se::L1));
    }
    // 1 in 4: 1000 expected.
    assert!((900..1100).contains(&at_l1), "{at_l1}");
}

/// The expected metrics over every sequence of slips: first-applicable's success is exactly the
/// chance that the one loaded fast move holds (an empty-handed slip is retried by crawling).
#[test]
fn expected_metrics_enumerate_the_slips() {
    let first = slippery_expected(0, 20, 1);
    let mv = sl::Command::MoveTo {
        r: sl::R1,
        from: sl::D1,
        to: sl::D2,
    };
    let hold = 1.0 - f64::from(S::failure(&mv)) / 65536.0;
    assert_eq!(first.tasks, 20);
    assert!((first.success_ratio() - hold).abs() < 1e-9);
    assert!(first.efficiency() <= first.success_ratio());
}

/// The target on the slippery docks, free of the world's noise: on the 50 problems of seed 1,
/// UPOM by efficiency at 100 rollouts expects at least SeRPE lookahead's success ratio and
/// efficiency.
#[test]
fn upom_meets_serpe_on_the_slippery_docks_in_expectation() {
    let serpe = slippery_expected(1, 50, 1);
    let upom = slippery_expected(4, 50, 1);
    assert!(upom.success_ratio() >= serpe.success_ratio());
    assert!(upom.efficiency() >= serpe.efficiency());
}

/// The chargeable robot carries the charger: with an empty battery it hauls to the object on
/// the charger's power, puts the charger down and takes the object.
#[test]
fn the_charger_carried_powers_the_move() {
    use domains::charger::{self as ch, Domain as C};
    // The map of this problem: one distance, given when the state is built.
    let map = [ch::Given::Dist {
        a: ch::L1,
        b: ch::L3,
        value: 2,
    }];
    let mut s = ch::State::build(ch::Counts {}, &map).unwrap();
    for f in [
        ch::Fact::Battery {
            r: ch::R1,
            value: 0,
        },
        ch::Fact::Pos {
            i: ch::CHARGER,
            value: ch::R1,
        },
        ch::Fact::Load {
            r: ch::R1,
            value: ch::CHARGER,
        },
        ch::Fact::Pos {
            i: ch::O1,
            value: ch::L3,
        },
    ] {
        s.apply(&f).unwrap();
    }
    let tasks = [(
        0,
        ch::Task::Fetch {
            r: ch::R1,
            o: ch::O1,
        },
    )];
    let mut rae = Rae::<C, 2, 16>::new(s.clone());
    let mut sim: Sim<'_, C, _> = Sim::new(ModelWorld::new(s), Script::tasks(&tasks)).unwrap();
    sim.run_with(&mut rae, &mut (), &mut FirstApplicable, 100);
    assert_eq!(sim.outcomes(), (1, 0));
    let xi = rae.state();
    assert_eq!(xi.loc(ch::R1), Some(ch::L3));
    assert_eq!(xi.battery(ch::R1), Some(0));
    assert_eq!(xi.pos(ch::CHARGER), Some(ch::L3));
    assert_eq!(xi.pos(ch::O1), Some(ch::R1));
}

/// An emergency: the robot drops what it holds, hurries there on its battery and addresses
/// it, which ends the emergency.
#[test]
fn an_emergency_drops_the_load() {
    use domains::charger::{self as ch, Domain as C};
    // The map of this problem: one distance, given when the state is built.
    let map = [ch::Given::Dist {
        a: ch::L1,
        b: ch::L2,
        value: 1,
    }];
    let mut s = ch::State::build(ch::Counts {}, &map).unwrap();
    for f in [
        ch::Fact::Pos {
            i: ch::O1,
            value: ch::R1,
        },
        ch::Fact::Load {
            r: ch::R1,
            value: ch::O1,
        },
    ] {
        s.apply(&f).unwrap();
    }
    let tasks = [(
        0,
        ch::Task::Emergency {
            r: ch::R1,
            l: ch::L2,
            i: 1,
        },
    )];
    let mut rae = Rae::<C, 2, 16>::new(s.clone());
    let mut sim: Sim<'_, C, _> = Sim::new(ModelWorld::new(s), Script::tasks(&tasks)).unwrap();
    sim.run_with(&mut rae, &mut (), &mut FirstApplicable, 100);
    assert_eq!(sim.outcomes(), (1, 0));
    let xi = rae.state();
    assert_eq!(xi.pos(ch::O1), Some(ch::L1));
    assert_eq!(xi.loc(ch::R1), Some(ch::L2));
    assert_eq!(xi.battery(ch::R1), Some(3));
    assert_eq!(xi.emergency_handling(ch::R1), Some(false));
}

/// A task whose first method's body says `fail` and whose second does one command.
#[rae_macros::domain]
mod refusing {
    state! {
        /// Doors.
        type Door = { d1 };
        /// Whether door `d` is shut.
        shut(d: Door) -> bool = true;
    }
    action! {
        /// Open door `d`, at cost 2.
        open(d: Door) cost 2 eff { shut(d) = false; }
    }
    task! {
        /// Get door `d` open.
        get_open(d: Door);
    }
    method! {
        /// Gives up at once.
        m_refuse(d: Door) for get_open(d) {
            fail
        }
        /// Opens it.
        m_open(d: Door) for get_open(d) {
            open(d)
        }
    }
}

/// A body's `fail` is the authors' `fail` command: it costs as a failed command, in UPOM's
/// metrics and in the log's alike.
#[test]
fn a_body_fail_costs_as_a_failed_command() {
    use refusing::{Domain as R, State, Task, D1};
    let tasks = [(0, Task::GetOpen { d: D1 })];
    let script = Script::tasks(&tasks);
    let mut rae = Rae::<R, 1, 4>::new(State::default());
    let mut sim: Sim<'_, R, _> =
        Sim::new(ModelWorld::new(State::default()), script.clone()).unwrap();
    let mut m = Metrics::<R>::default();
    sim.run_with(&mut rae, &mut m, &mut FirstApplicable, 20);
    assert_eq!(sim.outcomes(), (1, 0));
    assert_eq!(m.cost, FAILED_COMMAND_COST + 2);

    let mut rae = Rae::<R, 1, 4>::new(State::default());
    let mut sim: Sim<'_, R, _> = Sim::new(ModelWorld::new(State::default()), script).unwrap();
    let mut rec = rae_host::render::Recorder::new();
    sim.run_with(&mut rae, &mut rec, &mut FirstApplicable, 20);
    assert_eq!(rec.metrics.cost, FAILED_COMMAND_COST + 2);
    assert_eq!(
        rec.metrics.authors_efficiency(),
        1.0 / f64::from(FAILED_COMMAND_COST + 2)
    );
}
