//! The command line as a user meets it: the built binary, its output and its exit status.

use std::process::{Command, Output};

fn rae_host(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rae-host"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn help_lists_every_command_and_the_exit_statuses() {
    let o = rae_host(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    for command in [
        "fetch",
        "docks",
        "door",
        "qemu",
        "platform",
        "monitor",
        "sizes",
        "wire-sizes",
        "list",
    ] {
        assert!(
            out.lines()
                .any(|l| l.trim_start().starts_with(&format!("{command} "))),
            "`{command}` missing from --help:\n{out}"
        );
    }
    assert!(out.contains("Exit status"), "{out}");
}

#[test]
fn a_mistyped_command_suggests_the_right_one_and_exits_2() {
    let o = rae_host(&["fech"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("'fech'"), "{err}");
    assert!(err.contains("similar subcommand exists: 'fetch'"), "{err}");
    assert!(o.stdout.is_empty(), "nothing ran");
}

#[test]
fn a_mistyped_scenario_suggests_the_right_one_and_exits_2() {
    let o = rae_host(&["fetch", "sensor-failur"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("similar value exists: 'sensor-failure'"),
        "{err}"
    );
    assert!(o.stdout.is_empty(), "nothing ran");
}

#[test]
fn an_unknown_option_exits_2() {
    let o = rae_host(&["list", "--no-such-option"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--no-such-option"));
}

#[test]
fn list_names_the_scenarios() {
    let o = rae_host(&["list"]);
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    let names: Vec<&str> = out
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    let expected: Vec<&str> = domains::fetch::sim::SCENARIOS
        .iter()
        .map(|s| s.name)
        .collect();
    assert_eq!(names, expected);
    assert!(names.contains(&"sensor-failure"));
}

#[test]
fn one_scenario_prints_the_slides_trace() {
    let o = rae_host(&["fetch", "sensor-failure"]);
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    assert!(out.starts_with("== fetch / sensor-failure: "), "{out}");
    assert!(
        out.contains("[t= 4] s0 failed to accomplish fetch(r1, c2)"),
        "{out}"
    );
    assert!(out.contains("└─ perceive(loc1)  [failure"), "{out}");
    assert_eq!(out.matches("\n== ").count(), 0, "one run only");
}
