//! Retry over several candidates, capacities running out, and values out of range, on a small
//! domain written for these rules.

use rae_core::acting::sim::{Script, Sim, World};
use rae_core::{Capacity, Event, Input, Outcome, Platform, Rae, Trace};
use rae_host::render::Recorder;

#[rae_macros::domain]
mod shop {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Doors.
        type Door = { d1 };
        /// Whether door `d` is open.
        open(d: Door) -> bool = false;
        /// Whether someone pushed door `d`.
        pushed(d: Door) -> bool = false;
        /// Battery of robot `r`, in percent.
        battery(r: Robot) -> u8 in 0..=100 = 100;
    }
    action! {
        /// Push door `d`.
        push(r: Robot, d: Door);
        /// Pull door `d`.
        pull(r: Robot, d: Door);
    }
    task! {
        /// Open door `d`.
        open_door(d: Door);
        /// Charge robot `r` one percent.
        charge(r: Robot);
        /// Refine `n` levels deep.
        deep(n: u8 in 0..=20);
        /// Refine `deep(n - 1)`, without looking.
        down(n: u8 in 0..=20);
    }
    goal! {
        /// Door `d` is open.
        opened(d: Door) = open(d) == true;
    }
    method! {
        /// Push, any robot (r is enumerated by Instances).
        m_push(r: Robot, d: Door) for open_door(d) {
            pushed(d) = true;
            push(r, d)
        }
        /// Pull, only once a push was tried.
        m_pull(r: Robot, d: Door) for open_door(d)
        pre: pushed(d) == true
        {
            pull(r, d)
        }
        /// Overflows the battery's range at 100.
        m_charge(r: Robot) for charge(r) {
            battery(r) = battery(r) + 1
        }
        /// Computes an argument that may leave deep's range.
        m_down(n: u8 in 0..=20) for down(n) {
            deep(n - 1)
        }
        /// Nests as deep as `deep(20)` goes.
        // Only the depth it nests to matters here, not the goal.
        #[allow(goal_method_that_cannot_end_with_its_goal)]
        m_opened(d: Door) for opened(d) {
            deep(20)
        }
        /// One entry per level.
        m_deep(n: u8 in 0..=20) for deep(n) {
            if n > 0 {
                deep(n - 1)
            }
        }
    }
}

use shop::{Domain as Shop, *};

/// Doors open only when pulled.
struct Doors;

impl World<Shop> for Doors {
    fn finish(
        &mut self,
        command: &Command,
        observe: &mut dyn FnMut(Fact),
    ) -> Result<(), rae_core::Reason> {
        match *command {
            Command::Push { .. } => Err(rae_core::Reason::Platform(1)),
            Command::Pull { d, .. } => {
                observe(Fact::Open { d, value: true });
                Ok(())
            }
        }
    }
}

fn run<const S: usize, const D: usize, const C: usize>(
    tasks: &[(u32, Task)],
) -> (Rae<Shop, S, D, 4, C>, Recorder) {
    let mut rae: Rae<Shop, S, D, 4, C> = Rae::new(State::default());
    let script = Script::tasks(tasks);
    let mut sim: Sim<'_, Shop, Doors> = Sim::new(Doors, script).unwrap();
    let mut rec = Recorder::new();
    sim.run(&mut rae, &mut rec, 100);
    (rae, rec)
}

#[test]
fn retry_chooses_the_next_untried_instance_in_the_current_state() {
    let (rae, rec) = run::<4, 8, 4>(&[(0, Task::OpenDoor { d: D1 })]);
    let chosen: Vec<&str> = rec
        .lines()
        .into_iter()
        .filter(|l| l.contains("chose"))
        .collect();
    assert_eq!(
        chosen,
        [
            // Free parameter r is enumerated in declaration order.
            "s0 chose m_push(r1, d1) for open_door(d1); push at depth 0",
            // m_pull became applicable only through m_push's assignment: Retry recomputes
            // Instances in the current state, minus what was tried.
            "s0 Retry chose m_push(r2, d1) for open_door(d1); push at depth 0",
            "s0 Retry chose m_pull(r1, d1) for open_door(d1); push at depth 0",
        ]
    );
    assert!(rec
        .lines()
        .contains(&"s0 Retry: pop m_push(r2, d1) of open_door(d1), tried 2"));
    assert_eq!(
        rec.lines().last().copied(),
        Some("s0 accomplished open_door(d1)")
    );
    assert_eq!(rae.state().open(D1), Some(true));
}

#[test]
fn an_assignment_out_of_range_fails_the_method_and_leaves_the_state() {
    let (rae, rec) = run::<4, 8, 4>(&[(0, Task::Charge { r: R1 })]);
    assert!(rec
        .lines()
        .contains(&"s0 m_charge(r1) failed: value 101 is outside the range of battery"));
    assert_eq!(
        rec.lines().last().copied(),
        Some("s0 failed to accomplish charge(r1)")
    );
    assert_eq!(rae.state().battery(R1), Some(100));
}

#[test]
fn a_fact_out_of_range_is_rejected_and_counted() {
    struct Once(Option<Input<Shop>>);
    impl Platform<Shop> for Once {
        type Error = core::convert::Infallible;
        fn trigger(&mut self, _: rae_core::CommandId, _: &Command) -> Result<(), Self::Error> {
            Ok(())
        }
        fn poll(&mut self) -> Option<Input<Shop>> {
            self.0.take()
        }
    }
    let mut rae: Rae<Shop, 1, 2> = Rae::new(State::default());
    let mut rec = Recorder::new();
    rae.step(
        &mut Once(Some(Input::Fact(Fact::Battery { r: R2, value: 150 }))),
        &mut rec,
    );
    assert_eq!(
        rec.lines(),
        ["fact battery(r2) = 150 rejected: value 150 is outside the range of battery"]
    );
    assert_eq!(rae.state().battery(R2), Some(100));
    assert_eq!(rae.counters().rejected_facts, 1);
    rae.step(
        &mut Once(Some(Input::Fact(Fact::Battery { r: R2, value: 40 }))),
        &mut rec,
    );
    assert_eq!(rae.state().battery(R2), Some(40));
}

#[test]
fn a_computed_argument_out_of_range_fails_the_method() {
    let (_, rec) = run::<4, 8, 4>(&[(0, Task::Down { n: 2 })]);
    assert_eq!(rec.lines().last().copied(), Some("s0 accomplished down(2)"));
    let (_, rec) = run::<4, 8, 4>(&[(0, Task::Down { n: 0 })]);
    assert!(
        rec.lines().contains(
            &"s0 m_down(0) failed: value -1 is outside the range of parameter `n` of task `deep`"
        ),
        "{:?}",
        rec.lines()
    );
    assert_eq!(
        rec.lines().last().copied(),
        Some("s0 failed to accomplish down(0)")
    );
}

#[test]
fn a_stack_deeper_than_depth_is_a_reported_failure() {
    let (rae, rec) = run::<4, 4, 4>(&[(0, Task::Deep { n: 3 })]);
    assert_eq!(
        rec.lines().last().copied(),
        Some("s0 accomplished deep(3)"),
        "4 entries fit in DEPTH 4"
    );
    assert_eq!(rae.counters().capacity, 0);

    let (rae, rec) = run::<4, 4, 4>(&[(0, Task::Deep { n: 4 })]);
    assert!(rec
        .lines()
        .contains(&"s0 capacity: refinement stack full (DEPTH)"));
    assert_eq!(
        rec.lines().last().copied(),
        Some("s0 failed to accomplish deep(4)")
    );
    assert_eq!(rae.counters().capacity, 1);
}

#[test]
fn a_full_agenda_fails_to_address_the_new_task() {
    let (rae, rec) = run::<1, 4, 4>(&[(0, Task::OpenDoor { d: D1 }), (0, Task::Charge { r: R2 })]);
    assert!(rec.lines().contains(&"capacity: agenda full (STACKS)"));
    assert!(rec.lines().contains(&"failed to address charge(r2)"));
    assert_eq!(rae.counters().capacity, 1);
}

#[test]
fn no_room_for_another_command_in_flight_fails_that_method() {
    #[derive(Default)]
    struct Seen(Vec<Capacity>, Vec<Outcome>);
    impl Trace<Shop> for Seen {
        fn record(&mut self, e: &Event<'_, Shop>) {
            match e {
                Event::Capacity { capacity, .. } => self.0.push(*capacity),
                Event::Outcome { outcome, .. } => self.1.push(*outcome),
                _ => {}
            }
        }
    }
    let mut rae: Rae<Shop, 4, 4, 4, 1> = Rae::new(State::default());
    let tasks = [(0, Task::OpenDoor { d: D1 }), (0, Task::OpenDoor { d: D1 })];
    let mut sim: Sim<'_, Shop, Doors> = Sim::new(Doors, Script::tasks(&tasks)).unwrap();
    let mut seen = Seen::default();
    sim.run(&mut rae, &mut seen, 100);
    assert!(seen.0.contains(&Capacity::Commands));
    assert_eq!(seen.1.len(), 2, "both tasks got an outcome");
}

/// Steps `rae` once on a platform that hands it `task` (if any) and answers nothing; returns the
/// lines traced.
fn step_once<const S: usize, const D: usize>(
    rae: &mut Rae<Shop, S, D>,
    task: Option<Task>,
) -> Vec<String> {
    step_on(rae, task.map(Input::Task))
}

/// Steps `rae` once on a platform that hands it `input` (if any) and answers nothing; returns
/// the lines traced.
fn step_on<const S: usize, const D: usize>(
    rae: &mut Rae<Shop, S, D>,
    input: Option<Input<Shop>>,
) -> Vec<String> {
    struct Hands(Option<Input<Shop>>);
    impl Platform<Shop> for Hands {
        type Error = core::convert::Infallible;
        fn trigger(&mut self, _: rae_core::CommandId, _: &Command) -> Result<(), Self::Error> {
            Ok(())
        }
        fn poll(&mut self) -> Option<Input<Shop>> {
            self.0.take()
        }
    }
    let mut rec = Recorder::new();
    rae.step(&mut Hands(input), &mut rec);
    rec.lines().into_iter().map(String::from).collect()
}

#[test]
fn a_deep_failure_unwinds_at_most_retry_pops_entries_per_step() {
    // deep(20) nests one entry per level: the 17th finds the stack full, and Retry pops all 16.
    let mut rae: Rae<Shop, 4, 16> = Rae::new(State::default());
    let mut lines = step_once(&mut rae, Some(Task::Deep { n: 20 }));
    while !lines.iter().any(|l| l.contains("refinement stack full")) {
        lines = step_once(&mut rae, None);
        assert!(rae.entries(rae_core::StackId(0)).count() <= 16);
    }
    let mut popped = Vec::new();
    let mut steps = 0;
    loop {
        let pops: Vec<&String> = lines.iter().filter(|l| l.contains("Retry: pop")).collect();
        assert!(
            pops.len() <= rae_core::RETRY_POPS,
            "step {steps} popped {}: {lines:?}",
            pops.len()
        );
        popped.extend(pops.into_iter().cloned());
        steps += 1;
        if rae.is_idle() {
            break;
        }
        // The stack unwinding stays on the agenda, its top entry the next to pop.
        let left = rae.entries(rae_core::StackId(0)).count();
        assert_eq!(left, 16 - popped.len(), "{lines:?}");
        lines = step_once(&mut rae, None);
    }
    assert_eq!(steps, 16usize.div_ceil(rae_core::RETRY_POPS));
    // Top first, as the slides' recursive Retry pops them: deep(5) on top, deep(20) last.
    let expected: Vec<String> = (5..=20)
        .map(|n| format!("s0 Retry: pop m_deep({n}) of deep({n}), tried 1"))
        .collect();
    assert_eq!(popped, expected);
    assert_eq!(
        lines.last().map(String::as_str),
        Some("s0 failed to accomplish deep(20)")
    );
}

#[test]
fn other_stacks_progress_while_one_unwinds() {
    // Two stacks fill at the same step; each Progress pops RETRY_POPS entries of one, then
    // the other has its turn, until both have failed.
    let deep = Task::Deep { n: 20 };
    let (_, rec) = run::<4, 16, 4>(&[(0, deep), (0, deep)]);
    let turns: Vec<&str> = rec
        .lines()
        .into_iter()
        .filter(|l| l.contains("Retry: pop"))
        .map(|l| &l[..2])
        .collect();
    let chunk = rae_core::RETRY_POPS;
    let expected: Vec<&str> = (0..32)
        .map(|k| {
            if (k / chunk).is_multiple_of(2) {
                "s0"
            } else {
                "s1"
            }
        })
        .collect();
    assert_eq!(turns, expected, "{:?}", rec.lines());
    assert!(rec.lines().contains(&"s0 failed to accomplish deep(20)"));
    assert!(rec.lines().contains(&"s1 failed to accomplish deep(20)"));
}

#[test]
fn a_goal_reached_while_its_stack_unwinds_ends_the_unwinding() {
    // opened(d1) refines deep(20), which fills the stack: Retry starts popping, four a step.
    let mut rae: Rae<Shop, 4, 16> = Rae::new(State::default());
    let mut lines = step_once(&mut rae, Some(Task::Opened { d: D1 }));
    while !lines.iter().any(|l| l.contains("refinement stack full")) {
        lines = step_once(&mut rae, None);
    }
    let pops = |lines: &[String]| lines.iter().filter(|l| l.contains("Retry: pop")).count();
    assert_eq!(pops(&lines), rae_core::RETRY_POPS, "{lines:?}");
    // The door is seen open: at the next step the goal at the bottom holds, the entries still
    // to pop go with the ones above it, and nothing more is retried.
    let lines = step_on(
        &mut rae,
        Some(Input::Fact(Fact::Open { d: D1, value: true })),
    );
    assert_eq!(pops(&lines), 0, "{lines:?}");
    assert_eq!(
        lines.last().map(String::as_str),
        Some("s0 accomplished opened(d1)"),
        "{lines:?}"
    );
    assert!(rae.is_idle());
}
