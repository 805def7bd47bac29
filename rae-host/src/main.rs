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
        Some(Command::Faults(slice)) => faults(&slice),
        Some(Command::Explore(what)) => explore(&what),
        Some(Command::Hostile(slice)) => hostile(&slice),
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

/// The fault campaign over the fetch and door scenarios, or the slice of it asked for.
fn faults(slice: &cli::Faults) -> ExitCode {
    ExitCode::from(rae_host::tools::faults(
        &rae_host::faults::Cases::all(),
        slice,
    ))
}

/// The exhaustive search: a line per scenario, the violating schedules, the time, and the
/// summary as the last line. Exits 1 on any violation.
fn explore(what: &cli::Explore) -> ExitCode {
    use rae_host::faults::explore::{describe, explore, line, summary, Options};
    use rae_host::faults::{Cases, Wire};
    let cases = Cases::all();
    let scenarios = (0..cases.len())
        .filter(|k| what.scenarios.is_empty() || what.scenarios.iter().any(|n| n == cases.name(*k)))
        .collect();
    let wire = Wire::ALL
        .into_iter()
        .find(|w| w.name() == what.transport)
        .unwrap_or(Wire::Serial);
    let options = Options {
        k: what.k,
        wire,
        scenarios,
        ledger: true,
        threads: what.threads,
    };
    let start = std::time::Instant::now();
    let searched = explore(&cases, &options);
    for s in &searched {
        println!("{}", line(s));
    }
    for v in searched.iter().flat_map(|s| &s.first) {
        println!("{}", describe(v));
    }
    println!(
        "{} schedules over {}, {:.1} s",
        searched.iter().map(|s| s.schedules).sum::<u64>(),
        wire.name(),
        start.elapsed().as_secs_f64()
    );
    println!("{}", summary(what.k, &searched));
    if searched.iter().all(|s| s.violations == 0) {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// The hostile-platform campaign, or the domains asked for: a row per domain, the first
/// violating run of each, then the totals and the wall time. Exits 1 on any violation.
fn hostile(slice: &cli::Hostile) -> ExitCode {
    use rae_host::hostile::{campaign, heading, line, Config, Shape, Violations, DOMAINS};
    let config = Config {
        hostile: slice.steps,
        inputs: slice.inputs,
        ..Config::default()
    };
    let start = std::time::Instant::now();
    println!("{}", heading());
    let (mut total, mut runs, mut firsts) = (Violations::default(), 0, Vec::new());
    for name in DOMAINS {
        if !slice.domain.is_empty() && !slice.domain.iter().any(|d| d == name) {
            continue;
        }
        let shapes: Vec<Shape> = Shape::ALL
            .into_iter()
            .filter(|s| slice.engine.is_empty() || slice.engine.iter().any(|e| e == s.name()))
            .collect();
        let Some(tallies) = campaign(name, &config, &shapes, slice.seed, slice.runs) else {
            continue;
        };
        for (&shape, t) in shapes.iter().zip(&tallies) {
            println!("{}", line(name, shape, t));
            total.merge(&t.violations);
            runs += t.runs;
            if let Some((k, seed)) = t.first {
                firsts.push(format!("{name} {}: run {k}, seed {seed:#x}", shape.name()));
            }
        }
    }
    for f in &firsts {
        println!("first violation: {f}");
    }
    println!(
        "hostile: runs {runs}, seed {}, violations: {total} ({:.1} s)",
        slice.seed,
        start.elapsed().as_secs_f64()
    );
    if total.total() == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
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
