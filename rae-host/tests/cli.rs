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
    for command in ["fetch", "docks", "door", "platform", "monitor", "list"] {
        assert!(
            out.lines()
                .any(|l| l.trim_start().starts_with(&format!("{command} "))),
            "`{command}` missing from --help:\n{out}"
        );
    }
    assert!(out.contains("Exit status"), "{out}");
    assert!(
        out.contains("3 when the engine could not be reached"),
        "{out}"
    );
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

#[test]
fn pictures_are_written_beside_an_unchanged_log() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli-pictures");
    std::fs::create_dir_all(&dir).unwrap();
    let (html, svg, agenda) = (
        dir.join("run.html"),
        dir.join("trees.svg"),
        dir.join("agenda.svg"),
    );
    for f in [&html, &svg, &agenda] {
        let _ = std::fs::remove_file(f);
    }
    let plain = rae_host(&["fetch", "sensor-failure"]);
    let drawn = rae_host(&[
        "fetch",
        "sensor-failure",
        "--html",
        html.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--agenda-svg",
        agenda.to_str().unwrap(),
    ]);
    assert_eq!(drawn.status.code(), Some(0), "{}", stderr(&drawn));
    assert_eq!(stdout(&drawn), stdout(&plain), "the log is the same");
    let page = std::fs::read_to_string(&html).expect("the page is written");
    assert!(page.starts_with("<!DOCTYPE html>"));
    assert!(page.contains("data-label=\"perceive(loc1)\""));
    let trees = std::fs::read_to_string(&svg).expect("the trees are written");
    assert!(trees.contains(">m_search(r1, c2)</text>"));
    let chart = std::fs::read_to_string(&agenda).expect("the agenda is written");
    assert!(chart.contains("class=\"agenda\""));
}

#[test]
fn a_picture_that_cannot_be_written_is_a_failed_run() {
    let o = rae_host(&["door", "--html", "/nonexistent-directory/run.html"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("cannot write /nonexistent-directory/run.html"));
}
