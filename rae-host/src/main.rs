//! `rae-host`: act in a domain against its simulated platform and show what happened.
//!
//! `rae-host --help` lists the commands; with none, it runs the main job: the fetch scenarios,
//! then the docks, then the doors. The command line's shape is in [`cli`].

// No function over 80 lines (clippy.toml's threshold): a long one is split along its parts.
#![warn(clippy::too_many_lines)]

mod cli;

use clap::Parser as _;
use cli::{Cli, Command, Peer, Pictures};
use domains::fetch::sim::SCENARIOS;
use rae_host::picture::Run;
use std::process::ExitCode;

fn main() -> ExitCode {
    // A usage error exits 2 with clap's message (and the nearest name on a typo); `--help` 0.
    let cli = Cli::parse();
    match cli.command {
        None => {
            let none = Pictures::default();
            let mut code = fetch(&[], &none);
            if code == ExitCode::SUCCESS {
                code = docks(&none);
            }
            if code == ExitCode::SUCCESS {
                code = door(&none);
            }
            code
        }
        Some(Command::Fetch {
            scenarios,
            pictures,
        }) => fetch(&scenarios, &pictures),
        Some(Command::Docks { pictures }) => docks(&pictures),
        Some(Command::Door { pictures }) => door(&pictures),
        Some(Command::Platform {
            peer,
            free,
            scenario,
        }) => platform(&peer, &scenario, free),
        Some(Command::Monitor {
            peer,
            seconds,
            live,
            html,
        }) if live || html.is_some() => monitor_live(&peer, seconds, live, html.as_deref()),
        Some(Command::Monitor { peer, seconds, .. }) => monitor(&peer, seconds),
        Some(Command::List) => {
            for s in SCENARIOS {
                println!("{:<16} {}", s.name, s.about);
            }
            ExitCode::SUCCESS
        }
    }
}

fn fetch(names: &[String], pictures: &Pictures) -> ExitCode {
    // The names were checked against the scenarios when the command line was parsed.
    let mut runs = Vec::new();
    for s in SCENARIOS
        .iter()
        .filter(|s| names.is_empty() || names.iter().any(|n| n == s.name))
    {
        let report = rae_host::run::fetch(s, 200);
        let title = format!("fetch / {}: {}", s.name, s.about);
        println!("{}", report.text(&title));
        keep(&mut runs, pictures, title, report);
    }
    draw(pictures, "rae · fetch", &runs)
}

/// Keeps a run for its pictures, when some are wanted.
fn keep<D: rae_core::Domain, W>(
    runs: &mut Vec<Run>,
    pictures: &Pictures,
    title: String,
    report: rae_host::run::Report<D, W>,
) {
    if pictures.wanted() {
        runs.push(report.picture(title));
    }
}

/// Writes the pictures asked for; failing to write one is a failed run.
fn draw(pictures: &Pictures, heading: &str, runs: &[Run]) -> ExitCode {
    ExitCode::from(rae_host::tools::draw(pictures, heading, runs))
}

fn docks(pictures: &Pictures) -> ExitCode {
    use domains::docks::{sim, slides};
    use rae_core::plan::{PlanOutcome, Serpe};
    println!("== docks / SeRPE(put_in_pile(c1, p2)) from the slides' s0");
    let mut serpe: Serpe<slides::Domain, 16, 32> = Serpe::new();
    let outcome = serpe.run(
        &slides::Task::PutInPile {
            c: slides::C1,
            p: slides::P2,
        },
        &sim::slides_s0(),
        &[],
        10_000,
    );
    println!("-- outcome: {outcome:?}, {} nodes expanded", serpe.nodes());
    println!("-- refinement tree");
    for r in serpe.tree() {
        println!("{}{}", "   ".repeat(r.depth as usize), r.method);
    }
    println!("-- plan");
    for (k, a) in serpe.plan().iter().enumerate() {
        println!("{:>2}. {a}", k + 1);
    }
    if outcome != PlanOutcome::Found {
        return ExitCode::FAILURE;
    }
    let mut runs = Vec::new();
    for lookahead in [false, true] {
        let report = rae_host::run::blocked_dock(lookahead, 400);
        let how = if lookahead {
            "acting with lookahead (SeRPE chooses each method)"
        } else {
            "plain RAE (first applicable method)"
        };
        println!(
            "\n== docks / blocked dock, {how}: {}",
            sim::BLOCKED_DOCK_ABOUT
        );
        let lines = report.recorder.log();
        let shown: Vec<&str> = lines.lines().collect();
        for l in shown.iter().take(30) {
            println!("{l}");
        }
        if shown.len() > 30 {
            println!("   ... {} more lines", shown.len() - 30);
        }
        println!("-- {} ticks; {}", report.ticks, report.recorder.metrics);
        let title = format!("docks / blocked dock, {how}");
        keep(&mut runs, pictures, title, report);
    }
    println!();
    draw(pictures, "rae · docks", &runs)
}

fn door(pictures: &Pictures) -> ExitCode {
    let mut runs = Vec::new();
    for s in domains::door::sim::SCENARIOS {
        let report = rae_host::run::door(s);
        let title = format!("door / {}: {}", s.name, s.about);
        println!("{}", report.text(&title));
        keep(&mut runs, pictures, title, report);
    }
    draw(pictures, "rae · door", &runs)
}

/// A run with an engine elsewhere that ended in `e`: said on stderr, and exit status 3 when
/// the engine could not be reached, else 1.
fn unreachable_or_failed(e: &std::io::Error) -> ExitCode {
    ExitCode::from(rae_host::tools::unreachable_or_failed(e))
}

/// Plays one scenario for an engine elsewhere, and compares the wire with the in-process run.
fn platform(peer: &Peer, name: &str, free: bool) -> ExitCode {
    let Some(s) = SCENARIOS.iter().find(|s| s.name == name) else {
        return ExitCode::from(2);
    };
    let place = peer.place();
    println!("== platform for {place} / {}: {}", s.name, s.about);
    match rae_host::connect::platform(&place, s, &peer.options(), free) {
        Ok(report) => {
            for (t, l) in &report.lines {
                println!("[t={t:>2}] {l}");
            }
            let local =
                rae_host::remote::wire_lines(rae_host::run::fetch(s, 200).recorder.stamped());
            let same = if free {
                rae_host::remote::same_commands_and_outcomes(&report.lines, &local, s)
            } else {
                report.lines == local
            };
            println!(
                "-- {} steps; {}",
                report.steps,
                if same {
                    "same as the in-process run"
                } else {
                    "DIFFERS from the in-process run"
                }
            );
            if same {
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
            }
        }
        Err(e) => unreachable_or_failed(&e),
    }
}

/// Prints what an engine elsewhere sends.
fn monitor(peer: &Peer, seconds: f64) -> ExitCode {
    let duration = std::time::Duration::from_secs_f64(seconds.max(0.0));
    let mut out = std::io::stdout().lock();
    // The project's domains that talk on the wire, so a hello of one of them is named.
    use rae_core::Domain as _;
    let known = [
        ("fetch", domains::fetch::Domain::HASH),
        ("door", domains::door::Domain::HASH),
    ];
    let watched = rae_host::connect::monitor::<domains::fetch::Domain>(
        &peer.place(),
        duration,
        &peer.options(),
        &mut out,
        &known,
    );
    match watched {
        Ok(w) => {
            println!("-- {} messages, {} frames dropped", w.messages, w.dropped);
            ExitCode::SUCCESS
        }
        Err(e) => unreachable_or_failed(&e),
    }
}

/// Draws the trees of an engine elsewhere from its live trace: redrawn in the terminal with
/// `--live`, written as a page with `--html`.
fn monitor_live(
    peer: &Peer,
    seconds: f64,
    redraw: bool,
    html: Option<&std::path::Path>,
) -> ExitCode {
    let duration = std::time::Duration::from_secs_f64(seconds.max(0.0));
    let mut out = std::io::stdout().lock();
    match rae_host::live::monitor(
        &peer.place(),
        duration,
        &peer.options(),
        &mut out,
        redraw,
        html,
    ) {
        Ok(w) => {
            let c = w.counts;
            println!(
                "-- {} messages, {} trace events; dropped: {} by the engine, {} frames damaged",
                w.messages, c.events, c.lost, c.damaged
            );
            ExitCode::SUCCESS
        }
        Err(e) => unreachable_or_failed(&e),
    }
}
