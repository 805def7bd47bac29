//! `rae-host`: act in a domain against its simulated platform and show what happened.
//!
//! `rae-host --help` lists the commands; with none, it runs the main job: the fetch scenarios,
//! then the docks, then the doors. The command line's shape is in [`cli`].

mod cli;
mod tables;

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
        Some(Command::Qemu {
            scenarios,
            resets: true,
            runs,
            board,
            ..
        }) => qemu_resets(&board, &scenarios, runs),
        Some(Command::Qemu {
            board, live: true, ..
        }) if board != "mps2-an386" => {
            eprintln!("rae-host: --live runs on mps2-an386 only");
            ExitCode::from(2)
        }
        Some(Command::Qemu {
            scenarios,
            faults,
            board,
            ..
        }) if board != "mps2-an386" => qemu_board(&board, &scenarios, faults.is_some()),
        Some(Command::Qemu {
            scenarios,
            live: true,
            html,
            ..
        }) => qemu_live(&scenarios, html.as_deref()),
        Some(Command::Qemu {
            scenarios,
            faults: Some(p),
            runs,
            ..
        }) => qemu_faults(&scenarios, p, runs),
        Some(Command::Qemu { scenarios, .. }) => qemu(&scenarios),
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
        Some(Command::Bounds) => tables::print(),
        Some(Command::Upom {
            authors: true,
            seeds,
            seed,
            only,
            ..
        }) => {
            use rae_host::upom::authors;
            let problems: Vec<u32> = if only.is_empty() {
                authors::PROBLEMS.to_vec()
            } else if only.iter().any(|w| w == "all") {
                domains::cr::problems::all()
                    .iter()
                    .map(|p| p.number)
                    .collect()
            } else {
                let Ok(ns) = only
                    .iter()
                    .map(|w| w.parse())
                    .collect::<Result<Vec<u32>, _>>()
                else {
                    eprintln!("--only takes problem numbers, such as 3,35, or `all`");
                    return ExitCode::from(2);
                };
                ns
            };
            print!("{}", authors::table(&problems, seeds, seed));
            ExitCode::SUCCESS
        }
        Some(Command::Upom { problems, seed, .. }) => {
            print!("{}", rae_host::upom::table(problems, seed));
            ExitCode::SUCCESS
        }
        Some(Command::WireSizes) => {
            wire_sizes();
            ExitCode::SUCCESS
        }
        Some(Command::Sizes) => {
            sizes();
            ExitCode::SUCCESS
        }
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

fn qemu(names: &[String]) -> ExitCode {
    if !rae_host::qemu::available() {
        eprintln!(
            "rae-host: `{}` is not installed (Debian: apt-get install qemu-system-arm)",
            rae_host::qemu::QEMU
        );
        return ExitCode::from(2);
    }
    let image = match rae_host::qemu::build_firmware() {
        Ok(i) => i,
        Err(e) => {
            eprintln!("rae-host: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut ok = true;
    for s in SCENARIOS
        .iter()
        .filter(|s| names.is_empty() || names.iter().any(|n| n == s.name))
    {
        println!("== firmware under QEMU / {}: {}", s.name, s.about);
        match rae_host::qemu::run(&image, s) {
            Ok((report, code)) => {
                for (t, l) in &report.lines {
                    println!("[t={t:>2}] {l}");
                }
                let local = rae_host::run::fetch(s, 200);
                let same = rae_host::remote::same_commands_and_outcomes(
                    &report.lines,
                    &rae_host::remote::wire_lines(local.recorder.stamped()),
                    s,
                );
                println!(
                    "-- {} host ticks, QEMU exit {code}; {}\n",
                    report.steps,
                    if same {
                        "same commands and outcomes as the in-process run"
                    } else {
                        "DIFFERS from the in-process run"
                    }
                );
                ok &= same && code == 0;
            }
            Err(e) => {
                println!("-- failed: {e}\n");
                ok = false;
            }
        }
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// `rae-host qemu --live`: the fetch scenarios played for the image built with the `live`
/// feature, the trees rebuilt from its trace events drawn as they arrive, checked against the
/// in-process run's, and written as a page to `html` at the end.
fn qemu_live(names: &[String], html: Option<&std::path::Path>) -> ExitCode {
    if !rae_host::qemu::available() {
        eprintln!(
            "rae-host: `{}` is not installed (Debian: apt-get install qemu-system-arm)",
            rae_host::qemu::QEMU
        );
        return ExitCode::from(2);
    }
    let image = match rae_host::qemu::build_live_firmware() {
        Ok(i) => i,
        Err(e) => {
            eprintln!("rae-host: {e}");
            return ExitCode::FAILURE;
        }
    };
    let (mut ok, mut runs) = (true, Vec::new());
    for s in SCENARIOS
        .iter()
        .filter(|s| names.is_empty() || names.iter().any(|n| n == s.name))
    {
        let (same, run) = qemu_live_scenario(&image, s);
        ok &= same;
        runs.push(run);
    }
    if let Some(path) = html {
        let page = rae_host::picture::page::html("rae · the firmware, live", &runs);
        if let Err(e) = std::fs::write(path, page) {
            eprintln!("rae-host: {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
        println!("wrote {}", path.display());
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// One scenario of `rae-host qemu --live`: whether the commands, outcomes and trees were the
/// in-process run's and QEMU exited 0, and the run for the page.
fn qemu_live_scenario(image: &std::path::Path, s: &domains::fetch::sim::Scenario) -> (bool, Run) {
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
    let ok = match rae_host::qemu::run_live(image, s, &mut view, every, &mut draw) {
        Ok((report, code)) => {
            let local = rae_host::run::fetch(s, 200);
            let same = rae_host::remote::same_commands_and_outcomes(
                &report.lines,
                &rae_host::remote::wire_lines(local.recorder.stamped()),
                s,
            );
            let trees = view.recorder().tree() == local.recorder.tree();
            println!(
                "-- {} host ticks, QEMU exit {code}; {}; trees {}\n",
                report.steps,
                if same {
                    "same commands and outcomes as the in-process run"
                } else {
                    "DIFFERS from the in-process run"
                },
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

/// `rae-host qemu --board NAME` for a board other than mps2-an386.
fn qemu_board(name: &str, names: &[String], faults: bool) -> ExitCode {
    let Some(board) = rae_host::board::Board::named(name) else {
        eprintln!("rae-host: no board {name}");
        return ExitCode::from(2);
    };
    if faults {
        eprintln!("rae-host: --faults runs on mps2-an386 only");
        return ExitCode::from(2);
    }
    if !rae_host::qemu::available() {
        eprintln!(
            "rae-host: `{}` is not installed (Debian: apt-get install qemu-system-arm)",
            rae_host::qemu::QEMU
        );
        return ExitCode::from(2);
    }
    match rae_host::board::play(board, names) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("rae-host: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The firmware's image, built, or why not (QEMU missing, the build failed).
fn firmware_image() -> Result<std::path::PathBuf, ExitCode> {
    if !rae_host::qemu::available() {
        eprintln!(
            "rae-host: `{}` is not installed (Debian: apt-get install qemu-system-arm)",
            rae_host::qemu::QEMU
        );
        return Err(ExitCode::from(2));
    }
    rae_host::qemu::build_firmware().map_err(|e| {
        eprintln!("rae-host: {e}");
        ExitCode::FAILURE
    })
}

/// Every fetch scenario `runs` times for the firmware under QEMU through a wire that drops and
/// flips each byte with probability `p`, a verdict per run ([`rae_host::qemu::verdict`]: a run
/// is *reported* only when every outcome that differs is a failure the firmware put down to
/// the wire, with its reason) and the tally as the last line.
fn qemu_faults(names: &[String], p: f64, runs: u32) -> ExitCode {
    let image = match firmware_image() {
        Ok(i) => i,
        Err(code) => return code,
    };
    let mut tally = rae_host::qemu::Tally::default();
    for s in SCENARIOS
        .iter()
        .filter(|s| names.is_empty() || names.iter().any(|n| n == s.name))
    {
        for seed in 1..=runs as u64 {
            let verdict = rae_host::qemu::fault_run(&image, s, p, seed);
            println!("{} seed {seed}: {verdict}", s.name);
            tally.add(&verdict);
        }
    }
    println!("{tally}");
    if tally.silent_wrong == 0 && tally.hangs == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// Every fetch scenario `runs` times for the firmware on `board` under QEMU, the board reset
/// at a seeded tick of each run ([`rae_host::resets`]), a line per run and the tally last.
fn qemu_resets(board: &str, names: &[String], runs: u32) -> ExitCode {
    let Some(board) = rae_host::board::Board::named(board) else {
        eprintln!("rae-host: no board {board}");
        return ExitCode::from(2);
    };
    if !rae_host::qemu::available() {
        eprintln!(
            "rae-host: `{}` is not installed (Debian: apt-get install qemu-system-arm)",
            rae_host::qemu::QEMU
        );
        return ExitCode::from(2);
    }
    match rae_host::resets::campaign(board, names, runs) {
        Ok(tally) => {
            println!("{tally}");
            if tally.clean() {
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
            }
        }
        Err(e) => {
            eprintln!("rae-host: {e}");
            ExitCode::FAILURE
        }
    }
}

fn wire_sizes() {
    use domains::fetch::*;
    use rae_core::wire::Message;
    use rae_core::{CommandId, Outcome, Status};
    let examples: [(&str, Message<Domain>); 14] = [
        (
            "hello",
            Message::Hello {
                hash: <Domain as rae_core::Domain>::HASH,
                session: 1,
                peer: 2,
            },
        ),
        (
            "trigger command",
            Message::Trigger {
                id: CommandId(1),
                command: Command::Take {
                    r: R1,
                    o: C2,
                    l: LOC3,
                },
            },
        ),
        (
            "command status",
            Message::Status {
                id: CommandId(1),
                status: Status::Failed(rae_core::Reason::Platform(9)),
            },
        ),
        (
            "fact update",
            Message::Fact(Fact::Pos { c: C2, value: LOC3 }),
        ),
        (
            "new task or event",
            Message::Task(Task::Emergency { l: LOC4, i: 7 }),
        ),
        (
            "task outcome",
            Message::Outcome {
                task: Task::Fetch { r: R1, c: C2 },
                outcome: Outcome::Accomplished,
                why: None,
            },
        ),
        (
            "task failed, why",
            Message::Outcome {
                task: Task::Fetch { r: R1, c: C2 },
                outcome: Outcome::FailedToAccomplish,
                why: Some(rae_core::Reason::Platform(9)),
            },
        ),
        ("ack", Message::Ack { tag: 3, next: 1 }),
        ("cancel", Message::Cancel { id: CommandId(1) }),
        ("heartbeat", Message::Heartbeat { seq: 1 }),
        ("sync", Message::Sync { step: 1, next: 0 }),
        ("end", Message::End),
        (
            "control",
            Message::Control {
                control: rae_core::wire::Control::Suspend,
                task: Task::Emergency { l: LOC4, i: 7 },
            },
        ),
        (
            "deadline",
            Message::Deadline {
                at: 70_000,
                task: Task::Emergency { l: LOC4, i: 7 },
            },
        ),
    ];
    println!("{:<20} {:>8} {:>13}", "message", "payload", "serial frame");
    for (name, m) in examples {
        let (mut raw, mut out) = ([0u8; 64], [0u8; 64]);
        let payload = m.encode(&mut raw).unwrap_or(0);
        let framed = rae_core::wire::frame::encode(&raw[..payload], &mut out).unwrap_or(0);
        println!("{name:<20} {payload:>8} {framed:>13}");
    }
    println!(
        "largest message: {} bytes; largest frame: {} bytes",
        Message::<Domain>::MAX_SIZE,
        rae_core::wire::frame::max_frame::<Domain>()
    );
    print!("\n{}", rae_host::live::wire_sizes());
}

fn sizes() {
    use domains::fetch::{Domain, Method, State};
    println!(
        "engine Rae<fetch, 4 stacks, depth 16, tried 4, 4 commands>: {} bytes",
        std::mem::size_of::<rae_host::run::FetchRae>()
    );
    println!("state ξ: {} bytes", std::mem::size_of::<State>());
    println!(
        "method instance (frame): {} bytes",
        std::mem::size_of::<Method>()
    );
    println!("domain hash: {:#010x}", <Domain as rae_core::Domain>::HASH);
    use domains::docks::{large, slides};
    use rae_core::plan::Serpe;
    println!(
        "planner Serpe<docks slides, depth 16, len 32>: {} bytes; Serpe<docks large, depth 16, len 256>: {} bytes",
        std::mem::size_of::<Serpe<slides::Domain, 16, 32>>(),
        std::mem::size_of::<Serpe<large::Domain, 16, 256>>()
    );
    println!(
        "docks state: slides {} bytes, large {} bytes; frame: slides {} bytes",
        std::mem::size_of::<slides::State>(),
        std::mem::size_of::<large::State>(),
        std::mem::size_of::<slides::Method>()
    );
    println!(
        "least stack depth (task hierarchy): {}",
        <Domain as rae_core::Domain>::MIN_DEPTH
    );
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
