//! A scenario is checked against its domain before anything runs: a task that no method could
//! take in any state the run reaches (each method's precondition has a test that fails on the
//! task's arguments alone: objects given twice, a pair a rigid relation does not hold) is
//! refused and named, and under `--strict` so is a task or fact the script times where the run
//! stops (said, and run, without it). Tasks
//! whose methods' tests read the state are left to the run, which may make them hold.

use rae_core::acting::sim::{ModelWorld, Script};
use rae_core::Domain as _;
use rae_host::scenario::Scenario;
use rae_host::tools::Cli;

#[rae_macros::domain]
mod rows {
    state! {
        /// Robots.
        type Robot = { p1 };
        /// Rows of the field.
        type Row = { a, b, c };
        /// Rows side by side.
        rigid next(x: Row, y: Row) = { (a, b), (b, a), (b, c), (c, b) };
        /// Where robot `r` is.
        at(r: Robot) -> Row = a;
    }
    action! {
        /// Walk `r` to row `x`.
        walk(r: Robot, x: Row) pre: true eff { at(r) = x; }
    }
    task! {
        /// Work rows `x` and `y`, in turn.
        pair(x: Row, y: Row);
        /// Work row `x` and the one beside it.
        near(x: Row, y: Row);
        /// Bring `r` to `x`.
        go(r: Robot, x: Row);
    }
    method! {
        /// Two rows, each in turn.
        m_pair(x: Row, y: Row, r: Robot) for pair(x, y) pre: x != y { go(r, x); go(r, y) }
        /// Side by side only.
        m_near(x: Row, y: Row, r: Robot) for near(x, y) pre: next(x, y) { go(r, x); go(r, y) }
        /// Walk there.
        m_go(r: Robot, x: Row) for go(r, x) pre: at(r) != x { walk(r, x) }
        /// Already there.
        m_there(r: Robot, x: Row) for go(r, x) pre: at(r) == x {}
    }
}

use rows::*;

fn scenario(tasks: &'static [(u32, Task)]) -> Scenario<Domain, ModelWorld<Domain>> {
    let script = Script {
        tasks,
        faults: &[],
        facts: &[],
        controls: &[],
    };
    Scenario::new("s", "a test", ModelWorld::new(State::default()), script)
}

#[test]
fn a_task_whose_arguments_no_method_takes_is_named() {
    const SAME: &[(u32, Task)] = &[
        (0, Task::Pair { x: A, y: B }),
        (7, Task::Pair { x: C, y: C }),
    ];
    let out = scenario(SAME).misfits();
    assert_eq!(out.len(), 1, "{out:?}");
    assert!(
        out[0]
            .starts_with("scenario `s`: the task at tick 7, `pair(c, c)`: no method could take it"),
        "{}",
        out[0]
    );
    // A rigid relation is as fixed as the arguments: `near(a, c)` has no row between.
    const APART: &[(u32, Task)] = &[
        (0, Task::Near { x: A, y: B }),
        (0, Task::Near { x: A, y: C }),
    ];
    let out = scenario(APART).misfits();
    assert_eq!(out.len(), 1, "{out:?}");
    assert!(
        out[0].contains("`near(a, c)`: no method could take it"),
        "{}",
        out[0]
    );
}

#[test]
fn a_task_whose_methods_read_the_state_is_left_to_the_run() {
    // `go(p1, a)` where p1 stands: `m_go` fails there, `m_there` holds; and later either may.
    const GO: &[(u32, Task)] = &[(0, Task::Go { r: P1, x: A }), (3, Task::Go { r: P1, x: B })];
    assert!(scenario(GO).misfits().is_empty());
    let xi = State::default();
    assert!(Domain::admits(&Task::Go { r: P1, x: A }, &xi));
    assert!(Domain::admits(&Task::Pair { x: A, y: B }, &xi));
    assert!(!Domain::admits(&Task::Pair { x: B, y: B }, &xi));
}

#[test]
fn a_cli_refuses_such_a_task_before_it_runs() {
    const SAME: &[(u32, Task)] = &[(0, Task::Pair { x: B, y: B })];
    let cli = Cli::new("t").domain("rows", vec![scenario(SAME)], |xi| {
        ModelWorld::new(xi.clone())
    });
    assert_eq!(cli.status_from(["t", "run"]), 2);
    let good: &'static [(u32, Task)] = &[(0, Task::Pair { x: B, y: C })];
    let cli = Cli::new("t").domain("rows", vec![scenario(good)], |xi| {
        ModelWorld::new(xi.clone())
    });
    assert_eq!(cli.status_from(["t", "run", "--strict"]), 0);
}

#[test]
fn what_the_script_times_where_the_run_stops_is_refused() {
    const LATE: &[(u32, Task)] = &[
        (0, Task::Pair { x: B, y: C }),
        (400, Task::Go { r: P1, x: A }),
    ];
    let s = scenario(LATE);
    assert_eq!(s.too_late(401), Vec::<String>::new());
    let late = s.too_late(200);
    assert_eq!(late.len(), 1, "{late:?}");
    assert!(
        late[0].starts_with(
            "scenario `s`: the task `go(p1, a)` at tick 400 comes when a run of 200 ticks stops"
        ),
        "{}",
        late[0]
    );
    let cli = Cli::new("t").domain("rows", vec![scenario(LATE)], |xi| {
        ModelWorld::new(xi.clone())
    });
    assert_eq!(cli.status_from(["t", "run", "--strict"]), 2);
    assert_eq!(
        cli.status_from(["t", "run", "--strict", "--ticks", "500"]),
        0
    );
    // Without `--strict` it is said and the run goes on: a run cut short on purpose.
    assert_eq!(cli.status_from(["t", "run"]), 0);
}
