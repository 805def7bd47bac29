//! Commands end: a command that runs past its timeout is cancelled on the platform and fails
//! with `Reason::Timeout`, and `Retry` follows, whatever the platform; ticks compare safely
//! across the clock's wrap, for timeouts and deadlines alike.

use domains::fetch::{Command, Domain as Fetch, State, Task, C2, LOC1, R1};
use rae_core::{CommandId, Input, Platform, Rae, Status};
use rae_host::render::Recorder;
use std::collections::VecDeque;
use std::convert::Infallible;

const FETCH: Task = Task::Fetch { r: R1, c: C2 };

/// A platform with a clock that takes commands and answers only what a test hands it.
struct Clock {
    now: u32,
    inbox: VecDeque<Input<Fetch>>,
    triggered: Vec<(CommandId, Command)>,
    cancelled: Vec<CommandId>,
}

impl Clock {
    fn at(now: u32) -> Self {
        Clock {
            now,
            inbox: VecDeque::from([Input::Task(FETCH)]),
            triggered: Vec::new(),
            cancelled: Vec::new(),
        }
    }
}

impl Platform<Fetch> for Clock {
    type Error = Infallible;
    fn trigger(&mut self, id: CommandId, command: &Command) -> Result<(), Infallible> {
        self.triggered.push((id, *command));
        Ok(())
    }
    fn poll(&mut self) -> Option<Input<Fetch>> {
        self.inbox.pop_front()
    }
    fn now(&self) -> Option<u32> {
        Some(self.now)
    }
    fn cancel(&mut self, id: CommandId) {
        self.cancelled.push(id);
    }
}

/// Steps `rae` once a tick for `ticks` ticks.
fn run(rae: &mut Rae<Fetch, 4, 16>, p: &mut Clock, rec: &mut Recorder, ticks: u32) {
    for _ in 0..ticks {
        rae.step(p, rec);
        p.now = p.now.wrapping_add(1);
    }
}

/// The log from the first trigger on, without the statuses that say a command still runs.
fn from_trigger(rec: &Recorder) -> Vec<&str> {
    let lines = rec.lines();
    let first = lines.iter().position(|l| l.contains("trigger")).unwrap();
    lines[first..]
        .iter()
        .copied()
        .filter(|l| !l.ends_with(" running"))
        .collect()
}

const TIMED_OUT: [&str; 6] = [
    "s0 trigger move_to(r1, loc1) #0",
    "s0 cancel #0",
    "s0 status #0 failure (timeout)",
    "s0 Retry: pop m_search(r1, c2) of search(r1, c2), tried 1",
    "s0 Retry: pop m_fetch(r1, c2) of fetch(r1, c2), tried 1",
    "s0 failed to accomplish fetch(r1, c2)",
];

#[test]
fn a_command_the_platform_never_answers_is_waited_for_without_a_timeout() {
    let mut rae: Rae<Fetch, 4, 16> = Rae::new(State::default());
    let mut p = Clock::at(0);
    let mut rec = Recorder::new();
    run(&mut rae, &mut p, &mut rec, 1000);
    assert_eq!(rae.commands_in_flight(), 1);
    assert!(p.cancelled.is_empty());
    assert_eq!(from_trigger(&rec), ["s0 trigger move_to(r1, loc1) #0"]);
}

#[test]
fn a_timeout_fires_cancels_the_command_and_retry_follows() {
    let mut rae: Rae<Fetch, 4, 16> = Rae::with_default_timeout(State::default(), 5);
    let mut p = Clock::at(0);
    let mut rec = Recorder::new();
    // Tick 0: read and push; tick 1: trigger, due at 6.
    run(&mut rae, &mut p, &mut rec, 6);
    assert_eq!(rae.commands_in_flight(), 1, "not yet due at tick 5");
    run(&mut rae, &mut p, &mut rec, 1);
    assert_eq!(p.cancelled, [CommandId(0)]);
    assert_eq!(from_trigger(&rec), TIMED_OUT);
    assert!(rae.is_idle());
    assert_eq!(rae.commands_in_flight(), 0);
}

#[test]
fn a_command_that_ends_in_time_does_not_time_out() {
    let mut rae: Rae<Fetch, 4, 16> = Rae::new(State::default());
    rae.set_default_timeout(Some(5));
    let mut p = Clock::at(0);
    let mut rec = Recorder::new();
    run(&mut rae, &mut p, &mut rec, 5);
    // The answer arrives at tick 5, one tick before the command is due.
    p.inbox.push_back(Input::Status(CommandId(0), Status::Done));
    run(&mut rae, &mut p, &mut rec, 3);
    assert!(p.cancelled.is_empty());
    let lines = from_trigger(&rec);
    assert_eq!(
        lines[..3],
        [
            "s0 trigger move_to(r1, loc1) #0",
            "s0 status #0 done",
            "s0 trigger perceive(loc1) #1",
        ]
    );
    assert!(!lines.iter().any(|l| l.contains("timeout")), "{lines:?}");
    assert_eq!(p.triggered[1].1, Command::Perceive { l: LOC1 });
}

#[test]
fn a_timeout_across_the_clock_wrap_fires_on_time() {
    let start = u32::MAX - 2;
    let mut rae: Rae<Fetch, 4, 16> = Rae::with_default_timeout(State::default(), 5);
    let mut p = Clock::at(start);
    let mut rec = Recorder::new();
    // Triggered at MAX - 1, due at 3 (wrapped): still running at every tick in between.
    run(&mut rae, &mut p, &mut rec, 6);
    assert_eq!(p.now, 3);
    assert!(p.cancelled.is_empty(), "it did not fire at the wrap");
    run(&mut rae, &mut p, &mut rec, 1);
    assert_eq!(p.cancelled, [CommandId(0)]);
    assert_eq!(from_trigger(&rec), TIMED_OUT);
}

#[test]
fn a_deadline_across_the_clock_wrap_is_missed_only_past_it() {
    let mut rae: Rae<Fetch, 4, 16> = Rae::new(State::default());
    let mut p = Clock::at(u32::MAX - 1);
    // Due at tick 2, after the wrap; the clock reads MAX - 1 now.
    p.inbox.push_back(Input::Deadline(FETCH, 2));
    let mut rec = Recorder::new();
    run(&mut rae, &mut p, &mut rec, 4);
    assert!(!rae.is_idle(), "not missed before tick 2");
    run(&mut rae, &mut p, &mut rec, 1);
    assert!(rae.is_idle());
    assert_eq!(p.cancelled, [CommandId(0)]);
    assert_eq!(
        rec.lines().last().copied(),
        Some("s0 deadline missed for fetch(r1, c2)")
    );
}
