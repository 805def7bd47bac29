//! The hostile-platform campaign's slice: seeded runs of the engine against a platform that
//! sends it anything (`lab hostile` runs the whole), and the checks shown to fail on
//! what they are meant to catch, so that their zero means something.
//!
//! `lab hostile --domain NAME --engine SHAPE --runs N --seed S` prints the first run with a
//! violation and its seed; `hostile::Case::run_traced` replays it with a trace of one's own.

use domains::fetch::sim::FetchWorld;
use domains::fetch::{Command, Domain as Fetch, State, Task, C2, LOC1, R1};
use lab::campaigns;
use rae_core::acting::sim::{ModelWorld, World};
use rae_core::{
    CommandId, Domain, ErrorKind, Event, Input, Outcome, Platform, StackId, Trace, Waiting,
};
use rae_host::hostile::{self, Config, End, Engine, Hostile, Pool, Shape, Watch, STUCK};

/// Runs per domain: a few hundred, well under a second each in a debug build.
const RUNS: u32 = 500;

#[test]
fn a_slice_of_the_campaign_finds_no_violation() {
    let config = Config::default();
    for name in campaigns::DOMAINS {
        let tallies = campaigns::campaign(name, &config, &Shape::ALL, 7, RUNS).expect("a domain");
        for (shape, t) in Shape::ALL.iter().zip(tallies) {
            let name = format!("{name} {}", shape.name());
            assert_eq!(t.runs, RUNS, "{name}");
            assert_eq!(
                t.violations.total(),
                0,
                "{name}: {} (first: {:?})",
                t.violations,
                t.first
            );
            // The runs did drive the engine: tasks read, commands triggered, some accomplished.
            assert!(t.reads > u64::from(RUNS), "{name}: {} reads", t.reads);
            assert!(
                t.triggers > u64::from(RUNS),
                "{name}: {} triggers",
                t.triggers
            );
            assert!(t.accomplished > 0, "{name}: none accomplished");
        }
    }
}

#[test]
fn a_run_replays_the_same_from_its_seed() {
    let case = campaigns::docks();
    let config = Config::default();
    for k in 0..20 {
        let seed = hostile::run_seed(3, case.name, Shape::Small, k);
        assert_eq!(
            hostile::run(&case, &config, Shape::Small, seed),
            hostile::run(&case, &config, Shape::Small, seed)
        );
    }
}

#[test]
fn the_pools_hold_every_ground_task_of_the_domains() {
    // fetch: fetch, search, fetch_by_goal and known over r1 × c1..c3, and emergency(l, i)
    // over 4 locations × the byte values drawn (0..=39 and four edges).
    let fetch = campaigns::fetch();
    let sizes: Vec<usize> = fetch.pool.tasks.iter().map(Vec::len).collect();
    assert_eq!(sizes.iter().sum::<usize>(), 4 * 3 + 4 * 44, "{sizes:?}");
    // docks: put_in_pile 3 × 3, uncover 3, navigate 2 × 3, both 3^4.
    let docks = campaigns::docks();
    let sizes: Vec<usize> = docks.pool.tasks.iter().map(Vec::len).collect();
    assert_eq!(sizes, [9, 3, 6, 81]);
    // Facts out of range are there too (a location's value that is a container, say).
    assert!(!docks.pool.wild.is_empty() && !fetch.pool.wild.is_empty());
}

/// Tells `w` of a fetch event.
fn tell(w: &mut Watch, e: &Event<'_, Fetch>) {
    Trace::<Fetch>::record(w, e);
}

/// A fetch task's method instance, for hand-made events.
fn method(task: &Task) -> <Fetch as Domain>::Method {
    Fetch::next_instance(task, &State::default(), 0)
        .expect("fetch(r1, c2) has an instance")
        .1
}

#[test]
fn the_platform_flags_a_command_triggered_twice_while_it_runs() {
    let pool = Pool::<Fetch>::new();
    let mut p = Hostile::<Fetch, FetchWorld>::new(&pool, 1, 4, 0);
    // Quiet: the platform takes every trigger, so the counts below do not depend on its draws.
    p.quiet(FetchWorld::new(&[]));
    let command = Command::Perceive { l: LOC1 };
    assert_eq!(p.trigger(CommandId(5), &command), Ok::<(), ErrorKind>(()));
    assert_eq!(p.doubled, 0);
    p.trigger(CommandId(5), &command).expect("taken");
    assert_eq!(p.doubled, 1, "#5 triggered while it runs");
    // Once cancelled, or answered with a final status, the id is free again.
    p.cancel(CommandId(5));
    p.trigger(CommandId(5), &command).expect("taken");
    assert_eq!(p.doubled, 1);
    p.next_step();
    while let Some(input) = p.poll() {
        let _ = input;
    }
    p.trigger(CommandId(5), &command).expect("taken");
    assert_eq!(p.doubled, 1, "#5 was answered on the poll");
    assert_eq!(p.running(), 1);
}

#[test]
fn the_watch_flags_a_second_outcome_and_a_trigger_after_the_first() {
    let task = Task::Fetch { r: R1, c: C2 };
    let m = method(&task);
    let command = Command::Perceive { l: LOC1 };
    let (s0, s1, s2) = (StackId(0), StackId(1), StackId(2));
    let mut w = Watch::default();
    let events: [Event<'_, Fetch>; 4] = [
        Event::Read { task: &task },
        Event::Push {
            stack: s0,
            depth: 0,
            task: &task,
            method: &m,
            retry: false,
        },
        Event::Split {
            stack: s0,
            first: s1,
            count: 2,
        },
        Event::Trigger {
            stack: s2,
            id: CommandId(0),
            command: &command,
        },
    ];
    for e in &events {
        tell(&mut w, e);
    }
    assert_eq!((w.twice, w.after, w.unanswered()), (0, 0, 1));
    let outcome = Event::Outcome {
        stack: Some(s0),
        task: &task,
        outcome: Outcome::Accomplished,
    };
    tell(&mut w, &outcome);
    assert_eq!((w.twice, w.after, w.unanswered()), (0, 0, 0));
    // A branch of the stack triggers after the stack's outcome; then a second outcome.
    tell(&mut w, &events[3]);
    assert_eq!(w.after, 1);
    tell(&mut w, &outcome);
    assert_eq!(w.twice, 1);
    // Another stack looks at the status of s2's command.
    tell(
        &mut w,
        &Event::Status {
            stack: StackId(9),
            id: CommandId(0),
            status: rae_core::Status::Done,
        },
    );
    assert_eq!(w.crossed, 1);
    // An outcome for a task that was never read.
    tell(
        &mut w,
        &Event::Outcome {
            stack: None,
            task: &task,
            outcome: Outcome::FailedToAddress,
        },
    );
    assert_eq!(w.twice, 2);
    let v = End {
        agenda: 0,
        in_flight: 0,
        still: 0,
        waiting: false,
    }
    .check(&w);
    assert_eq!((v.twice, v.after, v.crossed), (2, 1, 1));
}

#[test]
fn the_end_of_a_run_flags_a_task_without_outcome_and_a_command_left_in_flight() {
    let task = Task::Fetch { r: R1, c: C2 };
    let m = method(&task);
    let mut w = Watch::default();
    tell(&mut w, &Event::Read { task: &task });
    tell(
        &mut w,
        &Event::Push {
            stack: StackId(0),
            depth: 0,
            task: &task,
            method: &m,
            retry: false,
        },
    );
    let idle = End {
        agenda: 0,
        in_flight: 1,
        still: 0,
        waiting: false,
    };
    let v = idle.check(&w);
    assert_eq!((v.lost, v.leaked, v.hang), (1, 1, 0));
    // The same with the stack still there: busy while the engine acts, a hang once it has
    // not for STUCK steps.
    let acting = End {
        agenda: 1,
        in_flight: 1,
        still: STUCK - 1,
        waiting: false,
    };
    assert!(acting.busy());
    assert_eq!(acting.check(&w).total(), 0);
    let stuck = End {
        still: STUCK,
        ..acting
    };
    assert_eq!(stuck.check(&w).hang, 1);
}

/// A platform without a clock that sends one task and never answers a command: the engine has
/// nothing to time its command out against, so it waits for ever.
struct Mute {
    sent: bool,
}

impl Platform<Fetch> for Mute {
    type Error = ErrorKind;
    fn trigger(&mut self, _: CommandId, _: &Command) -> Result<(), ErrorKind> {
        Ok(())
    }
    fn poll(&mut self) -> Option<Input<Fetch>> {
        (!std::mem::replace(&mut self.sent, true))
            .then_some(Input::Task(Task::Fetch { r: R1, c: C2 }))
    }
}

#[test]
fn an_engine_left_waiting_is_flagged_as_a_hang() {
    let mut rae = Engine::<Fetch>::with_default_timeout(State::default(), 32);
    let mut platform = Mute { sent: false };
    let mut watch = Watch::default();
    let mut still = 0;
    for _ in 0..2 * STUCK {
        let before = watch.acts;
        rae.step(&mut platform, &mut watch);
        still = if watch.acts == before { still + 1 } else { 0 };
    }
    // Its stack waits for a command, not at a wait_until: not waiting on purpose.
    let waits: Vec<_> = rae.stacks().map(|s| (s, rae.waiting(s).unwrap())).collect();
    assert_eq!(waits, [(StackId(0), Waiting::Command(CommandId(0)))]);
    let end = End {
        agenda: rae.agenda_len(),
        in_flight: rae.commands_in_flight(),
        still,
        waiting: hostile::waits_on_purpose(&waits),
    };
    assert_eq!((end.agenda, end.in_flight), (1, 1));
    assert_eq!(end.check(&watch).hang, 1);
}

/// A door only the platform opens: `enter` waits at a `wait_until` for a fact no command of
/// the domain reports.
#[rae_macros::domain]
mod gate {
    state! {
        /// Doors.
        type Door = { front };
        /// Whether door `d` is open: a fact of the platform's, never a command's effect.
        open(d: Door) -> bool = false;
        /// Whether the robot went through `d`.
        through(d: Door) -> bool = false;
    }
    action! {
        /// Knock on `d`: nothing changes.
        knock(d: Door)
        eff { }
        /// Walk through `d`.
        walk(d: Door)
        eff { through(d) = true; }
    }
    task! {
        /// Go through `d`.
        enter(d: Door);
    }
    method! {
        /// Knock, wait for the door to open, then walk through.
        m_enter(d: Door) for enter(d) {
            knock(d);
            wait_until(open(d));
            walk(d)
        }
    }
}

fn gate_case() -> hostile::Case<gate::Domain, ModelWorld<gate::Domain>> {
    hostile::Case {
        name: "gate",
        xi: gate::State::default(),
        world: |xi| ModelWorld::new(xi.clone()),
        pool: Pool::new(),
    }
}

#[test]
fn a_stack_at_a_wait_until_that_does_not_hold_is_waiting_not_a_hang() {
    let (case, config) = (gate_case(), Config::default());
    for shape in Shape::ALL {
        let t = hostile::tally(&case, &config, shape, 1, 200);
        // Some runs end with the door shut and `enter` at its wait_until: counted as waiting.
        assert!(t.waiting > 0, "{}: {t:?}", shape.name());
        assert_eq!(t.violations.hang, 0, "{}: {t:?}", shape.name());
        assert_eq!(
            t.violations.total(),
            0,
            "{}: {}",
            shape.name(),
            t.violations
        );
    }
}

#[test]
fn the_engine_tells_a_wait_until_from_a_command_and_from_a_test_that_holds() {
    let tasks = [(0, gate::Task::Enter { d: gate::FRONT })];
    // What stack s0 waits for after each step, until the agenda empties (20 steps at most).
    let waits = |xi: gate::State| {
        let mut sim = sim_with(&tasks);
        let mut rae: Engine<gate::Domain> = Engine::new(xi);
        let mut seen = Vec::new();
        for _ in 0..20 {
            rae.step(&mut sim, &mut ());
            sim.tick();
            let Some(s) = rae.stacks().next() else { break };
            let w = rae.waiting(s).expect("a live stack");
            // Asking changes nothing: asked again, the same.
            assert_eq!(rae.waiting(s), Some(w));
            seen.push(w);
        }
        assert_eq!(rae.waiting(StackId(99)), None);
        seen
    };
    // The door shut: the knock's command, then the wait_until for good.
    let shut = waits(gate::State::default());
    assert!(matches!(shut[0], Waiting::Command(_)), "{shut:?}");
    assert_eq!(shut.last(), Some(&Waiting::Condition), "{shut:?}");
    assert_eq!(shut.len(), 20, "{shut:?}");
    // The door open: the test holds, so never Condition; knock and walk, then done.
    let mut opened = gate::State::default();
    gate::Domain::apply(
        &mut opened,
        &gate::Fact::Open {
            d: gate::FRONT,
            value: true,
        },
    )
    .unwrap();
    let open = waits(opened);
    assert!(open.len() < 20, "{open:?}");
    assert!(!open.contains(&Waiting::Condition), "{open:?}");
    assert!(
        open.iter()
            .filter(|w| matches!(w, Waiting::Command(_)))
            .count()
            >= 2,
        "{open:?}"
    );
}

/// A simulator that sends `tasks` at tick 0; ticked, it answers the commands triggered, so
/// just after a trigger the stack waits for its command.
fn sim_with(tasks: &[(u32, gate::Task)]) -> rae_core::acting::sim::Sim<'_, gate::Domain, Done> {
    rae_core::acting::sim::Sim::new(Done, rae_core::acting::sim::Script::tasks(tasks)).unwrap()
}

/// A world in which every command succeeds.
struct Done;

impl World<gate::Domain> for Done {
    fn finish(
        &mut self,
        _: &gate::Command,
        _: &mut dyn FnMut(gate::Fact),
    ) -> Result<(), rae_core::Reason> {
        Ok(())
    }
}

#[test]
fn hostile_replay_names_the_open_stack_and_its_wait() {
    let (case, config) = (gate_case(), Config::default());
    // The first run that ends waiting, replayed in words.
    let seed = (0..200)
        .map(|k| hostile::run_seed(1, case.name, Shape::Small, k))
        .find(|&s| hostile::run(&case, &config, Shape::Small, s).waiting)
        .expect("a run ends waiting");
    let told = hostile::replay(&case, &config, Shape::Small, seed);
    assert!(
        told.contains("waiting: every open stack waits on purpose"),
        "{told}"
    );
    assert!(
        told.contains(
            "enter(front): m_enter(front) waits at a wait_until whose test does not hold: `open(d)` (`open`: only a fact from the platform writes it)"
        ),
        "{told}"
    );
    assert!(told.contains("violations: none"), "{told}");
}

#[test]
fn plan_says_why_a_wait_until_has_no_plan_and_marks_the_partial_plan() {
    let task = gate::Task::Enter { d: gate::FRONT };
    let (text, found) = rae_host::tools::plan::plan::<gate::Domain>(
        "gate / s",
        &task,
        &gate::State::default(),
        false,
    );
    assert!(!found, "{text}");
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0].starts_with("== gate / s: SeRPE(enter(front)): NoPlan"),
        "{text}"
    );
    assert!(
        lines[1].starts_with(
            "   no plan: every refinement failed; the deepest failed in m_enter(front)"
        ),
        "{text}"
    );
    assert!(
        lines[1].contains("a wait_until whose test does not hold"),
        "{text}"
    );
    assert!(lines[2].starts_with("   partial plan"), "{text}");
    assert_eq!(lines[3], " 1. knock(front)", "{text}");
    // With the door open the same search finds the plan, printed as before: no reason, no mark.
    let mut open = gate::State::default();
    gate::Domain::apply(
        &mut open,
        &gate::Fact::Open {
            d: gate::FRONT,
            value: true,
        },
    )
    .unwrap();
    let (text, found) =
        rae_host::tools::plan::plan::<gate::Domain>("gate / s", &task, &open, false);
    assert!(found, "{text}");
    assert!(
        !text.contains("no plan") && !text.contains("partial"),
        "{text}"
    );
    assert!(
        text.ends_with(" 1. knock(front)\n 2. walk(front)\n"),
        "{text}"
    );
}
