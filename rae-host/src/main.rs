//! `rae-host`: act in a domain against its simulated platform and show what happened.
//!
//! ```text
//! rae-host                         the fetch scenarios, then the docks (the main job)
//! rae-host fetch [SCENARIO...]     run the fetch scenarios (all by default), log and trees
//! rae-host docks                   SeRPE on the slides' put-in-pile, then acting with and
//!                                  without lookahead
//! rae-host door                    opening the four kinds of door, and doors that misbehave
//! rae-host qemu [SCENARIO...]      boot the firmware under QEMU and play the scenarios for it
//! rae-host sizes                   print the engine's memory figures
//! rae-host wire-sizes              print the bytes each kind of message takes on the wire
//! rae-host list                    list the scenarios
//! ```

use domains::fetch::sim::SCENARIOS;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        None => {
            let mut code = fetch(&[]);
            if code == ExitCode::SUCCESS {
                code = docks();
            }
            if code == ExitCode::SUCCESS {
                code = door();
            }
            code
        }
        Some("fetch") => fetch(args.get(1..).unwrap_or(&[])),
        Some("docks") => docks(),
        Some("door") => door(),
        Some("qemu") => qemu(args.get(1..).unwrap_or(&[])),
        Some("wire-sizes") => {
            wire_sizes();
            ExitCode::SUCCESS
        }
        Some("sizes") => {
            sizes();
            ExitCode::SUCCESS
        }
        Some("list") => {
            for s in SCENARIOS {
                println!("{:<16} {}", s.name, s.about);
            }
            ExitCode::SUCCESS
        }
        Some(other) => {
            eprintln!(
                "rae-host: unknown command `{other}`; use `fetch [SCENARIO...]`, `sizes` or `list`"
            );
            ExitCode::from(2)
        }
    }
}

fn fetch(names: &[String]) -> ExitCode {
    for n in names {
        if !SCENARIOS.iter().any(|s| s.name == n) {
            eprintln!("rae-host: unknown scenario `{n}`; `rae-host list` shows them");
            return ExitCode::from(2);
        }
    }
    for s in SCENARIOS
        .iter()
        .filter(|s| names.is_empty() || names.iter().any(|n| n == s.name))
    {
        let report = rae_host::run::fetch(s, 200);
        show(
            &format!("fetch / {}: {}", s.name, s.about),
            &report.recorder,
            report.ticks,
        );
    }
    ExitCode::SUCCESS
}

/// A run's log, its refinement trees and its metrics.
fn show(title: &str, recorder: &rae_host::render::Recorder, ticks: u32) {
    println!("== {title}");
    print!("{}", recorder.log());
    println!("-- refinement trees");
    print!("{}", recorder.tree());
    println!("-- {ticks} ticks; {}\n", recorder.metrics);
}

fn docks() -> ExitCode {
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
    }
    println!();
    ExitCode::SUCCESS
}

fn door() -> ExitCode {
    for s in domains::door::sim::SCENARIOS {
        let report = rae_host::run::door(s);
        show(
            &format!("door / {}: {}", s.name, s.about),
            &report.recorder,
            report.ticks,
        );
    }
    ExitCode::SUCCESS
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
                let same = report.lines == rae_host::remote::wire_lines(local.recorder.stamped());
                println!(
                    "-- {} steps, QEMU exit {code}; {}\n",
                    report.steps,
                    if same {
                        "same as the in-process run"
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

fn wire_sizes() {
    use domains::fetch::*;
    use rae_core::wire::Message;
    use rae_core::{CommandId, Outcome, Status};
    let examples: [(&str, Message<Domain>); 10] = [
        (
            "hello",
            Message::Hello {
                hash: <Domain as rae_core::Domain>::HASH,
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
                seq: 1,
                task: Task::Fetch { r: R1, c: C2 },
                outcome: Outcome::Accomplished,
            },
        ),
        ("outcome ack", Message::OutcomeAck { seq: 1 }),
        ("cancel", Message::Cancel { id: CommandId(1) }),
        ("heartbeat", Message::Heartbeat { seq: 1 }),
        ("sync", Message::Sync { step: 1 }),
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
