//! Concurrent branches: `concurrent!` splits a stack into sub-stacks progressed side by side;
//! the body goes on when all have ended, and a failing branch cancels its siblings and fails
//! the method.

use rae_core::acting::sim::{Fault, Script, Sim, World};
use rae_core::Rae;
use rae_host::render::Recorder;

#[rae_macros::domain]
mod cell {
    state! {
        /// The robot's arms.
        type Arm = { left, right };
        /// Parts.
        type Part = { bolt, nut };
        /// What arm `a` holds.
        holding(a: Arm) -> Option<Part> = nil;
    }
    action! {
        /// Arm `a` picks part `p`.
        pick(a: Arm, p: Part);
        /// Weld what both arms hold.
        weld();
    }
    task! {
        /// Assemble a bolt and a nut.
        assemble();
        /// Arm `a` gets part `p`.
        get(a: Arm, p: Part);
    }
    method! {
        /// Both arms at once, then weld.
        m_assemble() for assemble() {
            concurrent! {
                { get(left, bolt) }
                { pick(right, nut); holding(right) = nut }
            }
            weld()
        }
        /// Pick it, and remember.
        m_get(a: Arm, p: Part) for get(a, p) {
            pick(a, p);
            holding(a) = p
        }
    }
}

use cell::{Domain as Cell, *};

/// Picking with the left arm takes 3 ticks, with the right one 1.
struct Bench;

impl World<Cell> for Bench {
    fn duration(&self, c: &Command) -> u32 {
        match c {
            Command::Pick { a, .. } if *a == LEFT => 3,
            _ => 1,
        }
    }
    fn finish(&mut self, _: &Command, _: &mut dyn FnMut(Fact)) -> Result<(), rae_core::Reason> {
        Ok(())
    }

    fn code_name(code: u8) -> Option<&'static str> {
        (code == 4).then_some("gripper jammed")
    }
}

fn run(faults: &[Fault<Cell>]) -> (Recorder, Rae<Cell, 4, 4>, (u32, u32)) {
    let tasks = [(0, Task::Assemble {})];
    let mut sim: Sim<'_, Cell, Bench> = Sim::new(
        Bench,
        Script {
            faults,
            ..Script::tasks(&tasks)
        },
    )
    .unwrap();
    let mut rae: Rae<Cell, 4, 4> = Rae::new(State::default());
    let mut rec = Recorder::new().with_code_names(<Bench as World<Cell>>::code_name);
    sim.run(&mut rae, &mut rec, 30);
    let outcomes = sim.outcomes();
    (rec, rae, outcomes)
}

#[test]
fn branches_progress_side_by_side_and_the_body_goes_on_when_all_have_ended() {
    let (rec, rae, outcomes) = run(&[]);
    let log = rec.stamped();
    let at = |t: u32| -> Vec<&str> {
        log.iter()
            .filter(|(k, _)| *k == t)
            .map(|(_, l)| l.as_str())
            .collect()
    };
    assert_eq!(
        at(0),
        [
            "read assemble()",
            "s0 chose m_assemble() for assemble(); push at depth 0",
            "s0 split into s1, s2",
            "s1 chose m_get(left, bolt) for get(left, bolt); push at depth 0",
            "s2 trigger pick(right, nut) #0",
        ]
    );
    assert_eq!(
        at(1),
        [
            "s1 trigger pick(left, bolt) #1",
            "s2 status #0 done",
            "s2 assign holding(right) = nut"
        ]
    );
    assert!(
        at(2).contains(&"s2 branch done"),
        "the short branch ends first: {:?}",
        at(2)
    );
    let weld = log
        .iter()
        .position(|(_, l)| l == "s0 trigger weld() #2")
        .expect("the body goes on");
    let s1_done = log.iter().position(|(_, l)| l == "s1 branch done").unwrap();
    assert!(s1_done < weld, "weld waits for both branches");
    assert_eq!(
        log.last().map(|(_, l)| l.as_str()),
        Some("s0 accomplished assemble()")
    );
    assert_eq!(outcomes, (1, 0));
    assert_eq!(rae.state().holding(LEFT), Some(BOLT));
    assert_eq!(rae.state().holding(RIGHT), Some(NUT));
    assert!(rae.is_idle());
    assert!(rec.tree().contains("branch 1 (s1)"), "{}", rec.tree());
}

#[test]
fn a_failing_branch_cancels_its_siblings_and_fails_the_method() {
    let fault = [Fault {
        command: Command::Pick { a: RIGHT, p: NUT },
        occurrence: 1,
        reason: rae_core::Reason::Platform(4),
    }];
    let (rec, rae, outcomes) = run(&fault);
    let lines = rec.lines();
    let failed = lines
        .iter()
        .position(|l| *l == "s2 status #0 failure (gripper jammed)")
        .unwrap();
    assert_eq!(
        lines[failed + 1..],
        [
            "s1 cancel #1",
            "s0 m_assemble() failed: a concurrent branch failed",
            "s0 Retry: pop m_assemble() of assemble(), tried 1",
            "s0 failed to accomplish assemble()",
        ]
    );
    assert_eq!(outcomes, (0, 1));
    assert_eq!(rae.commands_in_flight(), 0);
    assert!(rae.is_idle());
}

#[test]
fn branches_need_room_on_the_agenda() {
    // Two branches and the body's stack: an engine of 2 stacks has one too few, which
    // `Domain::MAX_BRANCHES` says (`Rae::new` would not compile: `new_narrow` builds it too
    // small on purpose, to see the refusal at run time).
    use rae_core::Domain as _;
    assert_eq!(Cell::MAX_BRANCHES, 2);
    assert_eq!(domains::docks::slides::Domain::MAX_BRANCHES, 2);
    assert_eq!(domains::fetch::Domain::MAX_BRANCHES, 0);
    let tasks = [(0, Task::Assemble {})];
    let mut sim: Sim<'_, Cell, Bench> = Sim::new(Bench, Script::tasks(&tasks)).unwrap();
    let mut rae: Rae<Cell, 2, 4> = Rae::new_narrow(State::default());
    let mut rec = Recorder::new();
    rae.step(&mut sim, &mut rec);
    assert!(
        rec.lines().contains(&"s0 capacity: agenda full (STACKS)"),
        "{:?}",
        rec.lines()
    );
    assert_eq!(
        rec.lines().last().copied(),
        Some("s0 failed to accomplish assemble()")
    );
}

#[test]
fn the_refinement_tree_shows_the_branches() {
    let (rec, _, _) = run(&[]);
    assert_eq!(
        rec.tree(),
        "assemble()  [accomplished]\n\
         └─ m_assemble()  [done]\n   \
            ├─ branch 1 (s1)  [done]\n   \
            │  └─ get(left, bolt)\n   \
            │     └─ m_get(left, bolt)  [done]\n   \
            │        ├─ pick(left, bolt)  [done]\n   \
            │        └─ holding(left) = bolt  [assigned]\n   \
            ├─ branch 2 (s2)  [done]\n   \
            │  ├─ pick(right, nut)  [done]\n   \
            │  └─ holding(right) = nut  [assigned]\n   \
            └─ weld()  [done]\n"
    );
}
