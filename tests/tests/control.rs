//! Control of progress: cancelling an external task, suspending and resuming its stack,
//! deadlines against the platform's clock, and the agenda's priorities.

use domains::fetch::sim::{FetchWorld, EMERGENCY, FOUND_LATER};
use domains::fetch::{Domain as Fetch, Task, C2, R1};
use rae_core::acting::sim::{Script, Sim};
use rae_core::{Input, Rae};
use rae_host::render::Recorder;

/// Runs FOUND_LATER (c2 found at loc3 after 17 steps) with scripted control inputs; returns
/// the log with ticks.
fn run(controls: &[(u32, Input<Fetch>)]) -> (Vec<(u32, String)>, Rae<Fetch, 4, 16>, u32) {
    let s = &FOUND_LATER;
    let mut rae: Rae<Fetch, 4, 16> = Rae::new(s.initial_state());
    let script = Script {
        controls,
        ..s.script()
    };
    let mut sim: Sim<'_, Fetch, FetchWorld> = Sim::new(s.world(), script).unwrap();
    let mut rec = Recorder::new();
    sim.run(&mut rae, &mut rec, 100);
    let ticks = sim.now();
    (rec.stamped().to_vec(), rae, ticks)
}

const FETCH: Task = Task::Fetch { r: R1, c: C2 };

#[test]
fn cancelling_a_task_drops_its_stack_and_cancels_its_running_command() {
    // move_to(r1, loc2) #2 is triggered at tick 5 and runs until tick 7.
    let (log, rae, _) = run(&[(6, Input::Cancel(FETCH))]);
    let at6: Vec<&str> = log
        .iter()
        .filter(|(t, _)| *t == 6)
        .map(|(_, l)| l.as_str())
        .collect();
    assert_eq!(at6, ["s0 cancel #2", "s0 cancelled fetch(r1, c2)"]);
    assert!(
        log.iter().all(|(t, _)| *t <= 6),
        "nothing happens after the cancel"
    );
    assert!(rae.is_idle());
    assert_eq!(
        rae.counters().unknown_statuses,
        0,
        "the simulator stopped the command"
    );
}

#[test]
fn a_suspended_stack_waits_and_resumes_where_it_was() {
    let (log, _, ticks) = run(&[(2, Input::Suspend(FETCH)), (8, Input::Resume(FETCH))]);
    assert!(log.contains(&(2, "s0 suspended".to_string())));
    assert!(
        !log.iter().any(|(t, _)| (3..8).contains(t)),
        "no progress while suspended: {log:?}"
    );
    assert!(log.contains(&(8, "s0 resumed".to_string())));
    assert_eq!(
        log.last().map(|(_, l)| l.as_str()),
        Some("s0 accomplished fetch(r1, c2)")
    );
    let (_, _, plain) = run(&[]);
    // Six ticks without progress, one of which the plain run spends seeing move_to still running.
    assert_eq!(ticks, plain + 5);
}

#[test]
fn a_missed_deadline_stops_the_task() {
    let (log, rae, _) = run(&[(0, Input::Deadline(FETCH, 6))]);
    let n = log.len();
    assert_eq!(
        log[n - 2..],
        [
            (6, "s0 cancel #2".to_string()),
            (6, "s0 deadline missed for fetch(r1, c2)".to_string())
        ]
    );
    assert!(rae.is_idle());
    let (log, _, _) = run(&[(0, Input::Deadline(FETCH, 50))]);
    assert_eq!(
        log.last().map(|(_, l)| l.as_str()),
        Some("s0 accomplished fetch(r1, c2)"),
        "a far deadline is met"
    );
}

#[test]
fn events_are_progressed_before_tasks() {
    let report = rae_host::run::fetch(&EMERGENCY, 100);
    let at3: Vec<&str> = report
        .recorder
        .stamped()
        .iter()
        .filter(|(t, _)| *t == 3)
        .map(|(_, l)| l.as_str())
        .collect();
    assert_eq!(
        at3,
        [
            "read emergency(loc4, 7)",
            "s1 chose m_emergency(r1, loc4, 7) for emergency(loc4, 7); push at depth 0",
            "s1 assign emergency_handling(r1) = true",
            "s0 status #0 done",
            "s0 trigger perceive(loc1) #1",
        ]
    );
}

#[rae_macros::domain]
mod ranked {
    state! {
        /// Robots.
        type Robot = { r1 };
    }
    action! {
        /// Beep.
        beep(r: Robot);
    }
    task! {
        /// An errand.
        errand(r: Robot);
        /// An urgent errand, which the agenda serves first.
        urgent(r: Robot) priority 5;
    }
    event! {
        /// A knock on the door.
        knock(r: Robot);
    }
    method! {
        /// Beep.
        m_errand(r: Robot) for errand(r) { beep(r) }
        /// Beep.
        m_urgent(r: Robot) for urgent(r) { beep(r) }
        /// Beep.
        m_knock(r: Robot) for knock(r) { beep(r) }
    }
}

#[test]
fn a_declared_priority_comes_before_events_and_age() {
    use ranked::*;
    struct Nothing;
    impl rae_core::acting::sim::World<ranked::Domain> for Nothing {
        fn finish(&mut self, _: &Command, _: &mut dyn FnMut(Fact)) -> Result<(), rae_core::Reason> {
            Ok(())
        }
    }
    let tasks = [
        (0, Task::Errand { r: R1 }),
        (0, Task::Knock { r: R1 }),
        (0, Task::Urgent { r: R1 }),
    ];
    let mut sim: Sim<'_, ranked::Domain, Nothing> =
        Sim::new(Nothing, Script::tasks(&tasks)).unwrap();
    let mut rae: Rae<ranked::Domain, 4, 2> = Rae::new(State::default());
    let mut rec = Recorder::new();
    rae.step(&mut sim, &mut rec);
    let triggers: Vec<&str> = rec
        .lines()
        .into_iter()
        .filter(|l| l.contains("trigger"))
        .collect();
    assert_eq!(
        triggers,
        [
            "s2 trigger beep(r1) #0",
            "s1 trigger beep(r1) #1",
            "s0 trigger beep(r1) #2"
        ]
    );
}

#[rae_macros::domain]
mod rover {
    state! {
        /// Rovers.
        type Rover = { v1 };
        /// Places.
        type Spot = { a, b, base };
        /// Where `v` is.
        at(v: Rover) -> Spot = base;
        /// Battery of `v`, in percent.
        battery(v: Rover) -> u8 in 0..=100 = 100;
        /// Whether `v` is charged.
        charged(v: Rover) -> bool = false;
    }
    action! {
        /// Drive `v` to `s`.
        drive(v: Rover, s: Spot);
        /// Plug `v` in.
        plug(v: Rover);
    }
    task! {
        /// Keep watch.
        patrol(v: Rover);
        /// Drive out and wait there for a go-ahead.
        scout(v: Rover);
    }
    method! {
        /// Drive between a and b for as long as the battery lasts.
        m_patrol(v: Rover) for patrol(v)
        pre: battery(v) >= 20
        stop: battery(v) < 20
        {
            loop {
                drive(v, a);
                drive(v, b)
            }
        }
        /// Drive to a, stop the stack until the platform resumes it, come home.
        m_scout(v: Rover) for scout(v) {
            drive(v, a);
            suspend;
            drive(v, base)
        }
        /// Go home, plug in, and wait until charged.
        m_recharge(v: Rover) for patrol(v)
        pre: battery(v) < 20
        {
            drive(v, base);
            plug(v);
            wait_until(charged(v) == true)
        }
    }
}

#[test]
fn a_stop_condition_fails_the_method_and_a_wait_holds_the_stack() {
    use rover::*;
    struct Roads;
    impl rae_core::acting::sim::World<rover::Domain> for Roads {
        fn duration(&self, c: &Command) -> u32 {
            if matches!(c, Command::Drive { .. }) {
                2
            } else {
                1
            }
        }
        fn finish(
            &mut self,
            c: &Command,
            observe: &mut dyn FnMut(Fact),
        ) -> Result<(), rae_core::Reason> {
            if let Command::Drive { v, s } = *c {
                observe(Fact::At { v, value: s });
            }
            Ok(())
        }
    }
    let tasks = [(0, Task::Patrol { v: V1 })];
    let facts = [
        (5, Fact::Battery { v: V1, value: 15 }),
        (12, Fact::Charged { v: V1, value: true }),
    ];
    let script = Script {
        facts: &facts,
        ..Script::tasks(&tasks)
    };
    let mut sim: Sim<'_, rover::Domain, Roads> = Sim::new(Roads, script).unwrap();
    let mut rae: Rae<rover::Domain, 2, 4> = Rae::new(State::default());
    let mut rec = Recorder::new();
    sim.run(&mut rae, &mut rec, 40);
    let log = rec.stamped();
    let at = |t: u32| -> Vec<&str> {
        log.iter()
            .filter(|(k, _)| *k == t)
            .map(|(_, l)| l.as_str())
            .collect()
    };
    assert_eq!(
        at(5),
        [
            "s0 cancel #2",
            "s0 m_patrol(v1) failed: its stop condition holds",
            "s0 Retry: pop m_patrol(v1) of patrol(v1), tried 1",
            "s0 Retry chose m_recharge(v1) for patrol(v1); push at depth 0",
        ]
    );
    // Plugged in by tick 9, it waits for the charge, which comes at tick 12.
    assert!(
        !log.iter().any(|(t, _)| (10..12).contains(t)),
        "nothing happens while waiting: {log:?}"
    );
    assert_eq!(
        log.last(),
        Some(&(12, "s0 accomplished patrol(v1)".to_string()))
    );
}

#[test]
fn a_method_can_suspend_its_stack_until_the_platform_resumes_it() {
    use rover::*;
    struct Roads;
    impl rae_core::acting::sim::World<rover::Domain> for Roads {
        fn finish(
            &mut self,
            c: &Command,
            observe: &mut dyn FnMut(Fact),
        ) -> Result<(), rae_core::Reason> {
            if let Command::Drive { v, s } = *c {
                observe(Fact::At { v, value: s });
            }
            Ok(())
        }
    }
    let tasks = [(0, Task::Scout { v: V1 })];
    let controls = [(6, Input::Resume(Task::Scout { v: V1 }))];
    let script = Script {
        controls: &controls,
        ..Script::tasks(&tasks)
    };
    let mut sim: Sim<'_, rover::Domain, Roads> = Sim::new(Roads, script).unwrap();
    let mut rae: Rae<rover::Domain, 2, 4> = Rae::new(State::default());
    let mut rec = Recorder::new();
    sim.run(&mut rae, &mut rec, 20);
    let log = rec.stamped();
    assert!(log.contains(&(1, "s0 suspended".to_string())), "{log:?}");
    assert!(
        !log.iter().any(|(t, _)| (2..6).contains(t)),
        "nothing while suspended: {log:?}"
    );
    assert!(log.contains(&(6, "s0 resumed".to_string())));
    assert!(
        log.contains(&(6, "s0 trigger drive(v1, base) #1".to_string())),
        "{log:?}"
    );
    assert_eq!(
        log.last().map(|(_, l)| l.as_str()),
        Some("s0 accomplished scout(v1)")
    );
    assert!(rec.tree().contains("(suspended)"), "{}", rec.tree());
}
