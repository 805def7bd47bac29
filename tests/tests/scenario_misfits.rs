//! A scenario written in Rust whose objects are swapped (`Task::Fetch { r: C2, c: R1 }`: both
//! are `Obj`, so rustc cannot tell) or whose fact is out of its variable's range is refused
//! before anything runs, each named with its tick, instead of a task with no candidate.

use domains::fetch::sim::FetchWorld;
use domains::fetch::{Domain as Fetch, Fact, Task, C2, LOC1, R1};
use rae_core::acting::sim::Script;
use rae_host::scenario::Scenario;
use rae_host::tools::Cli;

const GOOD: [(u32, Task); 1] = [(0, Task::Fetch { r: R1, c: C2 })];
const SWAPPED: [(u32, Task); 2] = [
    (0, Task::Fetch { r: R1, c: C2 }),
    (3, Task::Fetch { r: C2, c: R1 }),
];
const WRONG_FACT: [(u32, Fact); 1] = [(5, Fact::Loc { r: R1, value: C2 })];

/// `script` acted from the declared start in the world of the fetch scenario `found-later`
/// (c2 at loc3), for at most 200 ticks.
fn found_later(script: Script<'static, Fetch>) -> rae_host::run::Report<Fetch, FetchWorld> {
    rae_host::run::act(
        Default::default(),
        domains::fetch::sim::FOUND_LATER.world(),
        script,
        &mut rae_core::FirstApplicable,
        200,
    )
}

fn scenario(
    tasks: &'static [(u32, Task)],
    facts: &'static [(u32, Fact)],
) -> Scenario<Fetch, FetchWorld> {
    let script = Script {
        tasks,
        faults: &[],
        facts,
        controls: &[],
    };
    Scenario::new("s", "a test", FetchWorld::new(&[(C2, LOC1)]), script)
}

#[test]
fn swapped_objects_and_facts_out_of_range_are_named() {
    assert!(scenario(&GOOD, &[]).misfits().is_empty());
    let out = scenario(&SWAPPED, &WRONG_FACT).misfits();
    assert_eq!(out.len(), 2, "{out:?}");
    assert!(
        out[0].starts_with("scenario `s`: the task at tick 3, `fetch(c2, r1)`, has an argument that is not of its parameter's type"),
        "{}",
        out[0]
    );
    assert!(
        out[1].starts_with("scenario `s`: the fact at tick 5, ")
            && out[1].contains("outside its state variable's range"),
        "{}",
        out[1]
    );
}

#[test]
fn a_cli_with_a_misfit_is_a_usage_error() {
    let good = Cli::new("t").domain("fetch", vec![scenario(&GOOD, &[])], |xi| FetchWorld {
        truth: xi.clone(),
    });
    assert_eq!(good.status_from(["t", "list"]), 0);
    let bad = Cli::new("t").domain("fetch", vec![scenario(&SWAPPED, &[])], |xi| FetchWorld {
        truth: xi.clone(),
    });
    assert_eq!(bad.status_from(["t", "list"]), 2);
}

/// A scripted failure whose command the methods never trigger tests nothing: the run names it
/// at its end, with how often the command was triggered, and names none that happened.
#[test]
fn a_scripted_failure_the_run_never_reaches_is_named_at_the_end() {
    use domains::fetch::sim::{reason, FOUND_LATER};
    use domains::fetch::{Command, LOC2, LOC3, LOC4};
    use rae_core::acting::sim::Fault;
    static FAULTS: [Fault<Fetch>; 3] = [
        // The last location the search perceives: reached.
        Fault {
            command: Command::Perceive { l: LOC3 },
            occurrence: 1,
            reason: reason::FAULT,
        },
        // A location this run never perceives.
        Fault {
            command: Command::Perceive { l: LOC4 },
            occurrence: 1,
            reason: reason::FAULT,
        },
        // Reached once, but its second trigger never comes.
        Fault {
            command: Command::Perceive { l: LOC2 },
            occurrence: 2,
            reason: reason::FAULT,
        },
    ];
    let script = Script {
        faults: &FAULTS,
        ..FOUND_LATER.script()
    };
    let report = found_later(script);
    assert_eq!(
        report.unfired,
        [
            "the scripted failure of `perceive(loc4)` (trigger 1) never happened: the run triggered it 0 times",
            "the scripted failure of `perceive(loc2)` (trigger 2) never happened: the run triggered it 1 time",
        ]
    );
    assert!(report
        .unfired()
        .starts_with("-- the scripted failure of `perceive(loc4)`"));
}

/// More scripted failures than the simulator plays: the tools refuse the scenario (a usage
/// error), and acting it from Rust plays the first `MAX_FAULTS`, naming the rest at the end,
/// instead of stopping the program.
#[test]
fn more_failures_than_the_simulator_plays_are_refused_and_named() {
    use domains::fetch::sim::{reason, FOUND_LATER};
    use domains::fetch::{Command, LOC1};
    use rae_core::acting::sim::{Fault, MAX_FAULTS};
    let many: &'static [Fault<Fetch>] = Box::leak(
        (1..=MAX_FAULTS as u16 + 1)
            .map(|occurrence| Fault {
                command: Command::Perceive { l: LOC1 },
                occurrence,
                reason: reason::FAULT,
            })
            .collect::<Vec<_>>()
            .into_boxed_slice(),
    );
    let script = Script {
        faults: many,
        ..FOUND_LATER.script()
    };
    let s = || Scenario::new("many", "a test", FOUND_LATER.world(), script.clone());
    let out = s().misfits();
    assert_eq!(out.len(), 1, "{out:?}");
    assert!(
        out[0].starts_with(&format!(
            "scenario `many`: {} scripted failures, more than the {MAX_FAULTS} a scenario may hold",
            MAX_FAULTS + 1
        )),
        "{}",
        out[0]
    );
    let cli = Cli::new("t").domain("fetch", vec![s()], |xi| FetchWorld { truth: xi.clone() });
    assert_eq!(cli.status_from(["t", "list"]), 2);
    // From Rust: the run ends, and says which failure it did not play.
    let report = found_later(script);
    let last = format!(
        "the scripted failure of `perceive(loc1)` (trigger {}) was not played: a scenario holds at most {MAX_FAULTS} failures",
        MAX_FAULTS + 1
    );
    assert_eq!(report.unfired.last(), Some(&last), "{:?}", report.unfired);
}

/// A task or fact the scenario times after the run stops never reaches the engine: the run
/// says so at its end, with the tick it ended at.
#[test]
fn what_the_script_times_after_the_run_stops_is_named_at_the_end() {
    use domains::fetch::sim::FOUND_LATER;
    use domains::fetch::LOC3;
    const LATE_TASK: [(u32, Task); 2] = [
        (0, Task::Fetch { r: R1, c: C2 }),
        (900, Task::Fetch { r: R1, c: C2 }),
    ];
    const LATE_FACT: [(u32, Fact); 1] = [(950, Fact::Pos { c: C2, value: LOC3 })];
    let script = Script {
        tasks: &LATE_TASK,
        facts: &LATE_FACT,
        ..FOUND_LATER.script()
    };
    let report = found_later(script);
    let end = report.ticks;
    assert!(end <= 200, "{end}");
    assert_eq!(
        report.unfired,
        [
            format!("the scenario's task `fetch(r1, c2)` at tick 900 was never given: the run ended at tick {end} (`run --ticks N` gives more)"),
            format!("the scenario's fact `pos(c2) = loc3` at tick 950 was never told: the run ended at tick {end} (`run --ticks N` gives more)"),
        ]
    );
    // In time, nothing is said.
    let report = found_later(FOUND_LATER.script());
    assert!(report.unfired.is_empty(), "{:?}", report.unfired);
}

/// `run --strict` fails a run whose script did not come to pass in full (here a scripted
/// failure of a location the search never perceives); plain `run` shows it and exits 0.
#[test]
fn strict_fails_a_run_whose_scripted_failure_never_happened() {
    use domains::fetch::sim::{reason, FOUND_LATER};
    use domains::fetch::{Command, LOC4};
    use rae_core::acting::sim::Fault;
    static NEVER: [Fault<Fetch>; 1] = [Fault {
        command: Command::Perceive { l: LOC4 },
        occurrence: 1,
        reason: reason::FAULT,
    }];
    let cli = |faults: &'static [Fault<Fetch>]| {
        let script = Script {
            faults,
            ..FOUND_LATER.script()
        };
        let s = Scenario::new("s", "a test", FOUND_LATER.world(), script);
        Cli::new("t").domain("fetch", vec![s], |xi| FetchWorld { truth: xi.clone() })
    };
    assert_eq!(cli(&[]).status_from(["t", "run", "--strict"]), 0);
    assert_eq!(cli(&NEVER).status_from(["t", "run", "--strict"]), 1);
    assert_eq!(cli(&NEVER).status_from(["t", "run"]), 0);
}
