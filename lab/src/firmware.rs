//! `lab qemu ...`: the firmware built, booted under QEMU and played for, in each mode.

use domains::fetch::sim::{Scenario, SCENARIOS};
use lab::board::Board;
use lab::qemu;
use rae_host::picture::Run;
use std::path::Path;
use std::process::ExitCode;

/// The fetch scenarios named (all when none is).
fn named(names: &[String]) -> impl Iterator<Item = &'static Scenario> + '_ {
    SCENARIOS
        .iter()
        .copied()
        .filter(|s| names.is_empty() || names.iter().any(|n| n == s.name))
}

/// QEMU can be run here, or exit 2 saying how to install it.
fn qemu_ready() -> Result<(), ExitCode> {
    if qemu::available() {
        return Ok(());
    }
    eprintln!(
        "lab: `{}` is not installed (Debian: apt-get install qemu-system-arm)",
        qemu::QEMU
    );
    Err(ExitCode::from(2))
}

/// An image built by `build` once QEMU is known to be there, or the exit status.
fn image(
    build: fn() -> std::io::Result<std::path::PathBuf>,
) -> Result<std::path::PathBuf, ExitCode> {
    qemu_ready()?;
    build().map_err(|e| {
        eprintln!("lab: {e}");
        ExitCode::FAILURE
    })
}

fn status(ok: bool) -> ExitCode {
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// Whether the firmware's commands and outcomes were the in-process run's, in words.
fn same_words(same: bool) -> &'static str {
    if same {
        "same commands and outcomes as the in-process run"
    } else {
        "DIFFERS from the in-process run"
    }
}

/// Whether `lines` (what crossed the wire) has the in-process run's commands and outcomes.
fn same_as_in_process(lines: &[(u32, String)], s: &Scenario) -> bool {
    let local = rae_host::run::fetch(s, 200);
    rae_host::remote::same_commands_and_outcomes(
        lines,
        &rae_host::remote::wire_lines(local.recorder.stamped()),
        s,
    )
}

/// `lab qemu run` on mps2-an386: each scenario played for the firmware, its wire printed and
/// compared with the in-process run.
pub fn run(names: &[String]) -> ExitCode {
    let image = match image(qemu::build_firmware) {
        Ok(i) => i,
        Err(code) => return code,
    };
    let mut ok = true;
    for s in named(names) {
        println!("== firmware under QEMU / {}: {}", s.name, s.about);
        match qemu::run(&image, s) {
            Ok((report, code)) => {
                for (t, l) in &report.lines {
                    println!("[t={t:>2}] {l}");
                }
                let same = same_as_in_process(&report.lines, s);
                println!(
                    "-- {} host ticks, QEMU exit {code}; {}\n",
                    report.steps,
                    same_words(same)
                );
                ok &= same && code == 0;
            }
            Err(e) => {
                println!("-- failed: {e}\n");
                ok = false;
            }
        }
    }
    status(ok)
}

/// `lab qemu run --board NAME` for a board other than mps2-an386.
pub fn board(name: &str, names: &[String]) -> ExitCode {
    let Some(board) = Board::named(name) else {
        eprintln!("lab: no board {name}");
        return ExitCode::from(2);
    };
    if let Err(code) = qemu_ready() {
        return code;
    }
    match lab::board::play(board, names) {
        Ok(ok) => status(ok),
        Err(e) => {
            eprintln!("lab: {e}");
            ExitCode::FAILURE
        }
    }
}

/// `lab qemu faults`: every fetch scenario `runs` times for the firmware through a wire that
/// drops and flips each byte with probability `p`, a verdict per run ([`qemu::verdict`]: a run
/// is *reported* only when every outcome that differs is a failure the firmware put down to
/// the wire, with its reason) and the tally as the last line.
pub fn faults(names: &[String], p: f64, runs: u32) -> ExitCode {
    let image = match image(qemu::build_firmware) {
        Ok(i) => i,
        Err(code) => return code,
    };
    let mut tally = qemu::Tally::default();
    for s in named(names) {
        for seed in 1..=u64::from(runs) {
            let verdict = qemu::fault_run(&image, s, p, seed);
            println!("{} seed {seed}: {verdict}", s.name);
            tally.add(&verdict);
        }
    }
    println!("{tally}");
    status(tally.silent_wrong == 0 && tally.hangs == 0)
}

/// `lab qemu resets`: every fetch scenario `runs` times for the firmware on `board`, the board
/// reset at a seeded tick of each run ([`lab::resets`]), a line per run and the tally last.
pub fn resets(board: &str, names: &[String], runs: u32) -> ExitCode {
    let Some(board) = Board::named(board) else {
        eprintln!("lab: no board {board}");
        return ExitCode::from(2);
    };
    if let Err(code) = qemu_ready() {
        return code;
    }
    match lab::resets::campaign(board, names, runs) {
        Ok(tally) => {
            println!("{tally}");
            status(tally.clean())
        }
        Err(e) => {
            eprintln!("lab: {e}");
            ExitCode::FAILURE
        }
    }
}

/// `lab qemu live`: the fetch scenarios played for the image built with the `live` feature,
/// the trees rebuilt from its trace events drawn as they arrive, checked against the
/// in-process run's, and written as a page to `html` at the end.
pub fn live(names: &[String], html: Option<&Path>) -> ExitCode {
    let image = match image(qemu::build_live_firmware) {
        Ok(i) => i,
        Err(code) => return code,
    };
    let (mut ok, mut runs) = (true, Vec::new());
    for s in named(names) {
        let (same, run) = live_scenario(&image, s);
        ok &= same;
        runs.push(run);
    }
    if let Some(path) = html {
        let page = rae_host::picture::page::html("rae · the firmware, live", &runs);
        if let Err(e) = std::fs::write(path, page) {
            eprintln!("lab: {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
        println!("wrote {}", path.display());
    }
    status(ok)
}

/// One scenario of `lab qemu live`: whether the commands, outcomes and trees were the
/// in-process run's and QEMU exited 0, and the run for the page.
fn live_scenario(image: &Path, s: &Scenario) -> (bool, Run) {
    use domains::fetch::sim::FetchWorld;
    use rae_host::live::LiveView;
    use rae_host::render::Recorder;
    use std::io::Write as _;
    let heading = format!("live: firmware under QEMU / {}: {}", s.name, s.about);
    let mut view = LiveView::with(
        Recorder::new().with_code_names(<FetchWorld as rae_core::acting::sim::World<_>>::code_name),
        // The firmware's engine starts from the default state and is told the facts known.
        domains::fetch::State::default(),
    );
    let mut draw = |v: &LiveView<_>| {
        let mut out = std::io::stdout().lock();
        let _ = out.write_all(v.screen(&heading, 8).as_bytes());
        let _ = out.flush();
    };
    let every = std::time::Duration::from_millis(100);
    let ok = match qemu::run_live(image, s, &mut view, every, &mut draw) {
        Ok((report, code)) => {
            let same = same_as_in_process(&report.lines, s);
            let local = rae_host::run::fetch(s, 200);
            let trees = view.recorder().tree() == local.recorder.tree();
            println!(
                "-- {} host ticks, QEMU exit {code}; {}; trees {}\n",
                report.steps,
                same_words(same),
                if trees {
                    "the in-process run's"
                } else {
                    "DIFFER from the in-process run's"
                }
            );
            same && trees && code == 0
        }
        Err(e) => {
            println!("-- failed: {e}\n");
            false
        }
    };
    (ok, view.run(&heading))
}
