//! The lab's command line as the project meets it: the built binary, its help and its exit
//! statuses.

use std::process::{Command, Output};

fn lab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lab"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Whether `help` lists `command` as a subcommand (a line that starts with its name).
fn lists(help: &str, command: &str) -> bool {
    help.lines()
        .any(|l| l.trim_start().starts_with(&format!("{command} ")))
}

#[test]
fn help_lists_every_command_and_qemu_every_mode() {
    let o = lab(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    for command in [
        "qemu",
        "bounds",
        "upom",
        "sizes",
        "wire-sizes",
        "faults",
        "explore",
        "hostile",
    ] {
        assert!(lists(&out, command), "`{command}` missing:\n{out}");
    }
    assert!(out.contains("Exit status"), "{out}");
    let o = lab(&["qemu", "--help"]);
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    for mode in ["run", "faults", "resets", "live"] {
        assert!(lists(&out, mode), "`qemu {mode}` missing:\n{out}");
    }
}

#[test]
fn qemu_without_a_mode_or_with_a_mode_s_wrong_option_is_a_usage_error() {
    assert_eq!(lab(&["qemu"]).status.code(), Some(2));
    // `--html` belongs to `qemu live`, `--board` not to `qemu faults` (mps2-an386 only).
    assert_eq!(
        lab(&["qemu", "run", "--html", "x.html"]).status.code(),
        Some(2)
    );
    assert_eq!(
        lab(&["qemu", "faults", "--board", "microbit"])
            .status
            .code(),
        Some(2)
    );
    let o = lab(&["qemu", "reset"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("similar subcommand exists: 'resets'"), "{err}");
}

#[test]
fn sizes_prints_the_engine_s_bytes() {
    let o = lab(&["sizes"]);
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    let engine = std::mem::size_of::<rae_host::run::FetchRae>();
    assert!(
        out.contains(&format!("4 commands>: {engine} bytes")),
        "{out}"
    );
}
