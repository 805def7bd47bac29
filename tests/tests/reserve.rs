//! Reservations (`reserves: r`): two concurrent branches, or two stacks, that choose among
//! robots take different ones, in acting and in SeRPE, IRT and UPOM; a claim ends with its
//! entry, on success, failure and `Retry`.

use rae_core::acting::sim::{Fault, Script, Sim, World};
use rae_core::plan::lookahead::Lookahead;
use rae_core::plan::serpe::{PlanOutcome, Serpe};
use rae_core::plan::upom::{Upom, Utility};
use rae_core::{Domain, Rae, Reason};
use rae_host::render::Recorder;

/// The depot of the user's report: without reservations, both branches choose `r1`.
#[rae_macros::domain]
mod plain {
    state! {
        /// Robots.
        type Robot = { r1, r2, r3 };
        /// Parcels.
        type Parcel = { p1, p2, p3 };
        /// Places.
        type Place = { shelf, dock };
        /// Where parcel `p` is.
        at(p: Parcel) -> Place = shelf;
    }
    action! {
        /// `r` carries `p` from the shelf to the dock.
        carry(r: Robot, p: Parcel)
        pre: at(p) == shelf
        eff { at(p) = dock; }
    }
    task! {
        /// Two parcels at once.
        both();
        /// Deliver `p`.
        deliver(p: Parcel);
    }
    method! {
        /// One branch per parcel.
        m_both() for both() {
            concurrent! { { deliver(p1) } { deliver(p2) } }
        }
        /// Any robot.
        m_deliver(r: Robot, p: Parcel) for deliver(p) pre: at(p) == shelf {
            carry(r, p)
        }
    }
}

/// The same depot, each delivery reserving its robot.
#[rae_macros::domain]
mod depot {
    state! {
        /// Robots.
        type Robot = { r1, r2, r3 };
        /// Parcels.
        type Parcel = { p1, p2, p3 };
        /// Places.
        type Place = { shelf, dock };
        /// Where parcel `p` is.
        at(p: Parcel) -> Place = shelf;
        /// Bins.
        type Bin = 9;
        /// Whether bin `b` is full.
        full(b: Bin) -> bool = true;
    }
    action! {
        /// `r` carries `p` from the shelf to the dock.
        carry(r: Robot, p: Parcel)
        pre: at(p) == shelf
        eff { at(p) = dock; }
        /// `r` beeps.
        beep(r: Robot)
        eff { }
        /// Empty bin `b`.
        empty(b: Bin)
        eff { full(b) = false; }
    }
    task! {
        /// Two parcels at once.
        both();
        /// Deliver `p`.
        deliver(p: Parcel);
        /// Deliver `p` after a beep of the same robot.
        relay(p: Parcel);
        /// `r` beeps.
        signal(r: Robot);
        /// Two parcels at once, led by a robot.
        lead();
        /// Empty every bin while delivering p3.
        sweep();
        /// Empty `b`.
        clear(b: Bin);
    }
    method! {
        /// One branch per parcel.
        m_both() for both() {
            concurrent! { { deliver(p1) } { deliver(p2) } }
        }
        /// A free robot.
        m_deliver(r: Robot, p: Parcel) for deliver(p) reserves: r pre: at(p) == shelf {
            carry(r, p)
        }
        /// The robot signals (a subtask that reserves it again), then carries.
        m_relay(r: Robot, p: Parcel) for relay(p) reserves: r pre: at(p) == shelf {
            signal(r);
            carry(r, p)
        }
        /// Beep, holding `r`: its parent's line holds it already.
        m_signal(r: Robot) for signal(r) reserves: r {
            beep(r)
        }
        /// The leading robot is the parent's: a branch may take it, the other may not.
        m_lead(r: Robot) for lead() reserves: r {
            concurrent! { { deliver(p1) } { deliver(p2) } }
        }
        /// Nine bins, one after the other, beside a delivery.
        m_sweep() for sweep() {
            concurrent! {
                { while exists(|b: Bin| full(b)) { clear(b) } }
                { deliver(p3) }
            }
        }
        /// Holding the bin.
        m_clear(b: Bin) for clear(b) reserves: b {
            empty(b)
        }
    }
}

/// Every command takes 3 ticks and succeeds, but for the faults of the script.
struct Slow;

impl<D: Domain> World<D> for Slow {
    fn duration(&self, _: &D::Command) -> u32 {
        3
    }
    fn finish(&mut self, _: &D::Command, _: &mut dyn FnMut(D::Fact)) -> Result<(), Reason> {
        Ok(())
    }
}

/// The log of acting on `tasks` with `faults`, choosing with `chooser`.
fn act<D: Domain, C: rae_core::Choose<D>>(
    tasks: &[(u32, D::Task)],
    faults: &[Fault<D>],
    chooser: &mut C,
) -> (Vec<String>, Rae<D, 6, 4>) {
    act_in(Slow, tasks, faults, chooser)
}

/// [`act`] in `world`.
fn act_in<D: Domain, W: World<D>, C: rae_core::Choose<D>>(
    world: W,
    tasks: &[(u32, D::Task)],
    faults: &[Fault<D>],
    chooser: &mut C,
) -> (Vec<String>, Rae<D, 6, 4>) {
    let script = Script {
        faults,
        ..Script::tasks(tasks)
    };
    let mut sim: Sim<'_, D, W> = Sim::new(world, script).unwrap();
    let mut rae: Rae<D, 6, 4> = Rae::new(D::State::default());
    let mut rec = Recorder::new();
    sim.run_with(&mut rae, &mut rec, chooser, 100);
    let log = rec.stamped().iter().map(|(_, l)| l.clone()).collect();
    (log, rae)
}

/// The commands triggered, as the log writes them (`carry(r1, p1)`).
fn carries(log: &[String]) -> Vec<String> {
    log.iter()
        .filter_map(|l| l.split(" trigger ").nth(1))
        .filter_map(|c| c.split(" #").next())
        .filter(|c| c.starts_with("carry"))
        .map(str::to_string)
        .collect()
}

fn has(log: &[String], line: &str) -> bool {
    log.iter().any(|l| l == line)
}

#[test]
fn without_reservations_both_branches_choose_r1() {
    let tasks = [(0, plain::Task::Both {})];
    let (log, _) = act::<plain::Domain, _>(&tasks, &[], &mut rae_core::FirstApplicable);
    assert_eq!(
        carries(&log),
        ["carry(r1, p1)", "carry(r1, p2)"],
        "{log:#?}"
    );
}

#[test]
fn reserving_branches_choose_different_robots_and_release_them_when_done() {
    use depot::*;
    let tasks = [(0, Task::Both {})];
    let (log, rae) = act::<Domain, _>(&tasks, &[], &mut rae_core::FirstApplicable);
    assert_eq!(
        carries(&log),
        ["carry(r1, p1)", "carry(r2, p2)"],
        "{log:#?}"
    );
    assert!(has(&log, "s1 claim r1 for m_deliver(r1, p1)"), "{log:#?}");
    assert!(has(&log, "s2 claim r2 for m_deliver(r2, p2)"), "{log:#?}");
    assert!(has(&log, "s1 release r1 of m_deliver(r1, p1)"), "{log:#?}");
    assert!(has(&log, "s2 release r2 of m_deliver(r2, p2)"), "{log:#?}");
    assert!(rae.is_idle());
}

#[test]
fn separate_stacks_respect_each_others_claims_and_a_released_robot_is_taken_again() {
    use depot::*;
    let p = |p| Task::Deliver { p };
    // p1 and p2 arrive together; p3 after both deliveries ended.
    let tasks = [(0, p(P1)), (0, p(P2)), (10, p(P3))];
    let (log, _) = act::<Domain, _>(&tasks, &[], &mut rae_core::FirstApplicable);
    assert_eq!(
        carries(&log),
        ["carry(r1, p1)", "carry(r2, p2)", "carry(r1, p3)"],
        "{log:#?}"
    );
}

#[test]
fn a_failed_instance_releases_its_robot_and_retry_chooses_among_the_free_ones() {
    use depot::*;
    let fault = [Fault {
        command: Command::Carry { r: R1, p: P1 },
        occurrence: 1,
        reason: Reason::Platform(1),
    }];
    let tasks = [(0, Task::Both {}), (12, Task::Deliver { p: P3 })];
    let (log, rae) = act::<Domain, _>(&tasks, &fault, &mut rae_core::FirstApplicable);
    // r1 failed (tried), r2 is the other branch's: Retry takes r3.
    assert_eq!(
        carries(&log),
        [
            "carry(r1, p1)",
            "carry(r2, p2)",
            "carry(r3, p1)",
            "carry(r1, p3)"
        ],
        "{log:#?}"
    );
    let release = log
        .iter()
        .position(|l| l == "s1 release r1 of m_deliver(r1, p1)");
    let retried = log
        .iter()
        .position(|l| l == "s1 claim r3 for m_deliver(r3, p1)");
    assert!(release.is_some() && release < retried, "{log:#?}");
    // Every claim ended with a release: none leaked.
    let count = |word: &str| log.iter().filter(|l| l.contains(word)).count();
    assert_eq!(count(" claim "), 4, "{log:#?}");
    assert_eq!(count(" release "), 4, "{log:#?}");
    assert!(rae.is_idle());
}

#[test]
fn a_subtask_may_reserve_what_its_own_line_holds() {
    use depot::*;
    let tasks = [(0, Task::Relay { p: P1 })];
    let (log, _) = act::<Domain, _>(&tasks, &[], &mut rae_core::FirstApplicable);
    assert!(has(&log, "s0 claim r1 for m_signal(r1)"), "{log:#?}");
    assert!(has(&log, "s0 trigger carry(r1, p1) #1"), "{log:#?}");
    // SeRPE plans it the same way.
    let mut serpe: Serpe<Domain, 4, 16> = Serpe::new();
    let found = serpe.run(&Task::Relay { p: P1 }, &State::default(), &[], 100);
    assert_eq!(found, PlanOutcome::Found);
    let plan: Vec<String> = serpe.plan().iter().map(|c| c.to_string()).collect();
    assert_eq!(plan, ["beep(r1)", "carry(r1, p1)"]);
}

/// IRT's plan for `both()` from the default state.
fn irt<D: Domain>(task: &D::Task, interleave: bool) -> Vec<String> {
    let mut irt: Serpe<D, 4, 32, 3> = Serpe::new();
    let found = irt.run_interleaved(task, &D::State::default(), interleave, 1000);
    assert!(matches!(found, PlanOutcome::Found));
    irt.plan().iter().map(|c| c.to_string()).collect()
}

#[test]
fn irt_keeps_a_branch_s_robot_from_the_other_branch() {
    for interleave in [false, true] {
        let without = irt::<plain::Domain>(&plain::Task::Both {}, interleave);
        assert_eq!(without, ["carry(r1, p1)", "carry(r1, p2)"]);
        // The first branch's delivery has ended when the second chooses, sequentially: its
        // claim is kept until the join, since the branches run at the same time when acting.
        let with = irt::<depot::Domain>(&depot::Task::Both {}, interleave);
        assert_eq!(
            with,
            ["carry(r1, p1)", "carry(r2, p2)"],
            "interleave {interleave}"
        );
    }
}

#[test]
fn acting_with_serpe_lookahead_respects_the_claims() {
    let mut chooser: Lookahead<depot::Domain, 4, 16> = Lookahead::new(100);
    let (log, _) = act(&[(0, depot::Task::Both {})], &[], &mut chooser);
    assert_eq!(
        carries(&log),
        ["carry(r1, p1)", "carry(r2, p2)"],
        "{log:#?}"
    );
    // SeRPE itself planned the second delivery without the held robot.
    let last = chooser.planner.tree().first().map(|r| r.method.to_string());
    assert_eq!(last.as_deref(), Some("m_deliver(r2, p2)"));
    // Only both(), whose concurrent! SeRPE does not plan, was left to the default order.
    assert_eq!((chooser.planned, chooser.fallbacks), (2, 1));
}

#[test]
fn acting_with_upom_chooses_only_free_robots() {
    for seed in 1..=8 {
        let mut chooser: Upom<depot::Domain, 4, 64> = Upom::new(20, Utility::Efficiency, seed);
        let (log, _) = act(&[(0, depot::Task::Both {})], &[], &mut chooser);
        let c = carries(&log);
        assert_eq!(c.len(), 2, "{log:#?}");
        let robot = |k: usize| c[k].split(['(', ',']).nth(1).map(str::to_string);
        assert_ne!(robot(0), robot(1), "seed {seed}: {log:#?}");
    }
}

#[test]
fn a_branch_that_keeps_more_claims_than_irt_holds_is_a_named_bound() {
    use depot::*;
    // Acting, each bin's claim ends with its clear.
    let world = rae_core::acting::sim::ModelWorld::<Domain>::new(State::default());
    let tasks = [(0, Task::Sweep {})];
    let (log, rae) = act_in(world, &tasks, &[], &mut rae_core::FirstApplicable);
    assert_eq!(log.iter().filter(|l| l.contains(" release bin")).count(), 9);
    assert!(has(&log, "s0 accomplished sweep()"), "{log:#?}");
    assert!(rae.is_idle());
    // Planning, the branch keeps them until the join: the ninth is past irt::KEPT.
    assert_eq!(rae_core::plan::irt::KEPT, 8);
    let mut irt: Serpe<Domain, 4, 64, 3> = Serpe::new();
    let found = irt.run_interleaved(&Task::Sweep {}, &State::default(), false, 1000);
    assert_eq!(
        found,
        PlanOutcome::Bound(rae_core::plan::serpe::Bound::Claims)
    );
}

#[test]
fn a_parents_claim_is_its_branches_and_a_branchs_claim_excludes_its_sibling() {
    use depot::*;
    let (log, _) = act::<Domain, _>(&[(0, Task::Lead {})], &[], &mut rae_core::FirstApplicable);
    assert!(has(&log, "s0 claim r1 for m_lead(r1)"), "{log:#?}");
    assert_eq!(
        carries(&log),
        ["carry(r1, p1)", "carry(r2, p2)"],
        "{log:#?}"
    );
}

#[test]
fn a_failed_branch_releases_its_siblings_claims_with_them() {
    use depot::*;
    let fail = |r| Fault {
        command: Command::Carry { r, p: P1 },
        occurrence: 1,
        reason: Reason::Platform(1),
    };
    /// `r2` carries slowly: its branch still runs when the other fails.
    struct SlowR2;
    impl World<Domain> for SlowR2 {
        fn duration(&self, c: &Command) -> u32 {
            if matches!(c, Command::Carry { r, .. } if *r == R2) {
                20
            } else {
                3
            }
        }
        fn finish(&mut self, _: &Command, _: &mut dyn FnMut(Fact)) -> Result<(), Reason> {
            Ok(())
        }
    }
    // r1 fails, r2 is held by the other branch, r3 fails: the branch has no candidate left.
    let (log, rae) = act_in(
        SlowR2,
        &[(0, Task::Both {})],
        &[fail(R1), fail(R3)],
        &mut rae_core::FirstApplicable,
    );
    let at = |line: &str| log.iter().position(|l| l == line);
    let sibling = at("s2 release r2 of m_deliver(r2, p2)");
    assert!(sibling.is_some(), "{log:#?}");
    assert!(sibling < at("s0 failed to accomplish both()"), "{log:#?}");
    let count = |word: &str| log.iter().filter(|l| l.contains(word)).count();
    assert_eq!(count(" claim "), count(" release "), "{log:#?}");
    assert!(rae.is_idle());
}

#[test]
fn a_cancelled_task_releases_its_robot() {
    use depot::*;
    let tasks = [(0, Task::Deliver { p: P1 }), (2, Task::Deliver { p: P2 })];
    let controls = [(1, rae_core::Input::Cancel(Task::Deliver { p: P1 }))];
    let script = Script {
        controls: &controls,
        ..Script::tasks(&tasks)
    };
    let mut sim: Sim<'_, Domain, Slow> = Sim::new(Slow, script).unwrap();
    let mut rae: Rae<Domain, 6, 4> = Rae::new(State::default());
    let mut rec = Recorder::new();
    sim.run(&mut rae, &mut rec, 30);
    let log: Vec<String> = rec.stamped().iter().map(|(_, l)| l.clone()).collect();
    assert!(has(&log, "s0 release r1 of m_deliver(r1, p1)"), "{log:#?}");
    // The robot of the cancelled task is free for the next.
    assert!(has(&log, "s1 claim r1 for m_deliver(r1, p2)"), "{log:#?}");
}
