//! Why a task failed reaches the platform: the engine reports a failure with the reason of the
//! latest command of the task's that failed or was refused (`Platform::report_why`), and the
//! link carries it in the outcome message, so a platform can tell a lost link or a timeout
//! from its own failure codes (`lab qemu faults` counts a run as *reported* on it).

use domains::fetch::sim::{reason, SCENARIOS, SENSOR_FAILURE};
use domains::fetch::{Command, Domain as Fetch, State, Task, C2, R1};
use rae_core::wire::serial::Serial;
use rae_core::{CommandId, ErrorKind, Input, Outcome, Platform, Rae, Reason, Status};
use rae_host::remote::{remote_and_local, StdIo};
use std::collections::VecDeque;
use std::os::unix::net::UnixStream;

const FETCH: Task = Task::Fetch { r: R1, c: C2 };

/// A platform that answers every command with `answer` (or refuses it with `refuse`), and
/// keeps what it was told of the outcomes.
struct Answering {
    answer: Status,
    refuse: Option<ErrorKind>,
    inbox: VecDeque<Input<Fetch>>,
    outcomes: Vec<(Task, Outcome, Option<Reason>)>,
}

impl Answering {
    fn new(answer: Status, refuse: Option<ErrorKind>) -> Self {
        Answering {
            answer,
            refuse,
            inbox: VecDeque::from([Input::Task(FETCH)]),
            outcomes: Vec::new(),
        }
    }
}

impl Platform<Fetch> for Answering {
    type Error = ErrorKind;
    fn trigger(&mut self, id: CommandId, _: &Command) -> Result<(), ErrorKind> {
        if let Some(e) = self.refuse {
            return Err(e);
        }
        self.inbox.push_back(Input::Status(id, self.answer));
        Ok(())
    }
    fn poll(&mut self) -> Option<Input<Fetch>> {
        self.inbox.pop_front()
    }
    fn report_why(&mut self, task: &Task, outcome: Outcome, why: Option<Reason>) {
        self.outcomes.push((*task, outcome, why));
    }
}

/// What the platform was told after fetch(r1, c2) ran against it.
fn told(mut p: Answering) -> Vec<(Task, Outcome, Option<Reason>)> {
    let mut rae: Rae<Fetch, 4, 16> = Rae::new(State::default());
    for _ in 0..50 {
        rae.step(&mut p, &mut ());
    }
    p.outcomes
}

#[test]
fn a_failure_is_reported_with_why_its_latest_command_failed() {
    for why in [Reason::Platform(7), Reason::Timeout, Reason::LinkLost] {
        assert_eq!(
            told(Answering::new(Status::Failed(why), None)),
            [(FETCH, Outcome::FailedToAccomplish, Some(why))]
        );
    }
}

#[test]
fn a_refused_trigger_is_the_reason_and_a_link_down_is_a_lost_link() {
    assert_eq!(
        told(Answering::new(Status::Done, Some(ErrorKind::Link))),
        [(FETCH, Outcome::FailedToAccomplish, Some(Reason::LinkLost))]
    );
    assert_eq!(
        told(Answering::new(Status::Done, Some(ErrorKind::Busy))),
        [(FETCH, Outcome::FailedToAccomplish, Some(Reason::Refused))]
    );
}

#[test]
fn a_platform_that_only_reports_is_told_the_outcome_as_before() {
    struct Plain(Answering, Vec<Outcome>);
    impl Platform<Fetch> for Plain {
        type Error = ErrorKind;
        fn trigger(&mut self, id: CommandId, c: &Command) -> Result<(), ErrorKind> {
            self.0.trigger(id, c)
        }
        fn poll(&mut self) -> Option<Input<Fetch>> {
            self.0.poll()
        }
        fn report(&mut self, _: &Task, outcome: Outcome) {
            self.1.push(outcome);
        }
    }
    let mut p = Plain(
        Answering::new(Status::Failed(Reason::Timeout), None),
        vec![],
    );
    let mut rae: Rae<Fetch, 4, 16> = Rae::new(State::default());
    for _ in 0..50 {
        rae.step(&mut p, &mut ());
    }
    assert_eq!(p.1, [Outcome::FailedToAccomplish]);
}

#[test]
fn the_reason_crosses_the_wire_with_the_outcome_and_an_accomplished_task_has_none() {
    for scenario in SCENARIOS {
        let (engine_end, host_end) = UnixStream::pair().unwrap();
        engine_end.set_nonblocking(true).unwrap();
        host_end.set_nonblocking(true).unwrap();
        let engine: Serial<StdIo<UnixStream>> = Serial::new(StdIo::new(engine_end));
        let host: Serial<StdIo<UnixStream>> = Serial::new(StdIo::new(host_end));
        let (remote, local) = remote_and_local(engine, host, scenario);
        assert_eq!(remote.lines, local, "scenario {}", scenario.name);
        // Only failures carry a reason, and only the world's own codes fail commands here.
        for (line, why) in &remote.why {
            assert!(line.starts_with("failed to "), "{}: {line}", scenario.name);
            assert!(
                matches!(why, Reason::Platform(_)),
                "{}: {why}",
                scenario.name
            );
        }
        if scenario.name == SENSOR_FAILURE.name {
            assert_eq!(
                remote.why,
                [(format!("failed to accomplish {FETCH}"), reason::FAULT)]
            );
        }
    }
}

#[rae_macros::domain]
mod cell {
    state! {
        /// The robot's arms.
        type Arm = { left, right };
        /// Whether arm `a` holds its part.
        holding(a: Arm) -> bool = false;
    }
    action! {
        /// Arm `a` picks its part.
        pick(a: Arm);
        /// Weld what both arms hold.
        weld();
    }
    task! {
        /// Both arms pick, then weld.
        assemble();
        /// Arm `a` gets its part.
        get(a: Arm);
    }
    method! {
        /// A branch that refines a task, and one that runs a command itself.
        m_assemble() for assemble() {
            concurrent! {
                { get(left) }
                { pick(right); holding(right) = true }
            }
            weld()
        }
        /// Pick it.
        m_get(a: Arm) for get(a) {
            pick(a);
            holding(a) = true
        }
    }
}

/// The cell's platform: arm `fails` fails to pick with the platform's code 4.
struct Cell {
    fails: cell::Obj,
    inbox: VecDeque<Input<cell::Domain>>,
    outcomes: Vec<(Outcome, Option<Reason>)>,
}

impl Platform<cell::Domain> for Cell {
    type Error = ErrorKind;
    fn trigger(&mut self, id: CommandId, c: &cell::Command) -> Result<(), ErrorKind> {
        let status = match c {
            cell::Command::Pick { a } if *a == self.fails => Status::Failed(Reason::Platform(4)),
            _ => Status::Done,
        };
        self.inbox.push_back(Input::Status(id, status));
        Ok(())
    }
    fn poll(&mut self) -> Option<Input<cell::Domain>> {
        self.inbox.pop_front()
    }
    fn report_why(&mut self, _: &cell::Task, outcome: Outcome, why: Option<Reason>) {
        self.outcomes.push((outcome, why));
    }
}

#[test]
fn a_failed_branch_passes_its_reason_to_the_task_it_splits() {
    // The left arm fails inside a refined task of its branch, the right arm in the branch's
    // own command: either way the task's failure says why.
    for fails in [cell::LEFT, cell::RIGHT] {
        let mut p = Cell {
            fails,
            inbox: VecDeque::from([Input::Task(cell::Task::Assemble {})]),
            outcomes: Vec::new(),
        };
        let mut rae: Rae<cell::Domain, 4, 4> = Rae::new(cell::State::default());
        for _ in 0..20 {
            rae.step(&mut p, &mut ());
        }
        assert_eq!(
            p.outcomes,
            [(Outcome::FailedToAccomplish, Some(Reason::Platform(4)))],
            "{fails:?} fails"
        );
    }
}
