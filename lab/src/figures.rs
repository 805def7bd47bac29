//! `lab sizes` and `lab wire-sizes`: the engine's and the planners' bytes, and the bytes each
//! kind of message takes on the wire, as the README quotes them.

use domains::fetch::{Command, Domain, Fact, Task, C2, LOC3, LOC4, R1};
use rae_core::wire::transport::Transport;
use rae_core::wire::Message;
use rae_core::{CommandId, Outcome, Reason, Status, Trace};
use std::fmt::Write as _;

/// One message of each kind, named, with fetch's values.
fn examples() -> [(&'static str, Message<Domain>); 13] {
    let emergency = Task::Emergency { l: LOC4, i: 7 };
    let fetch = Task::Fetch { r: R1, c: C2 };
    [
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
                status: Status::Failed(Reason::Platform(9)),
            },
        ),
        (
            "fact update",
            Message::Fact(Fact::Pos { c: C2, value: LOC3 }),
        ),
        ("new task or event", Message::Task(emergency)),
        (
            "task outcome",
            Message::Outcome {
                task: fetch,
                outcome: Outcome::Accomplished,
                why: None,
            },
        ),
        (
            "task failed, why",
            Message::Outcome {
                task: fetch,
                outcome: Outcome::FailedToAccomplish,
                why: Some(Reason::Platform(9)),
            },
        ),
        ("ack", Message::Ack { tag: 3, next: 1 }),
        ("cancel", Message::Cancel { id: CommandId(1) }),
        ("heartbeat", Message::Heartbeat { seq: 1 }),
        ("sync", Message::Sync { step: 1, next: 0 }),
        (
            "control",
            Message::Control {
                control: rae_core::wire::Control::Suspend,
                task: emergency,
            },
        ),
        (
            "deadline",
            Message::Deadline {
                at: 70_000,
                task: emergency,
            },
        ),
    ]
}

/// The table of `lab wire-sizes`: a row per message kind (payload and serial frame), the
/// largest of each, then the live trace's figures.
pub fn wire_sizes() -> String {
    let mut out = format!(
        "{:<20} {:>8} {:>13}\n",
        "message", "payload", "serial frame"
    );
    for (name, m) in examples() {
        let (mut raw, mut framed) = ([0u8; 64], [0u8; 64]);
        let payload = m.encode(&mut raw).unwrap_or(0);
        let frame = rae_core::wire::frame::encode(&raw[..payload], &mut framed).unwrap_or(0);
        let _ = writeln!(out, "{name:<20} {payload:>8} {frame:>13}");
    }
    let _ = writeln!(
        out,
        "largest message: {} bytes; largest frame: {} bytes",
        Message::<Domain>::MAX_SIZE,
        rae_core::wire::frame::max_frame::<Domain>()
    );
    out + "\n" + &live_sizes()
}

/// The lines of `lab sizes`: the engine's, state's and frame's bytes, the planners'.
pub fn sizes() -> String {
    use domains::docks::{large, slides};
    use domains::fetch::{Method, State};
    use rae_core::plan::Serpe;
    use std::mem::size_of;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "engine Rae<fetch, 4 stacks, depth 16, tried 4, 4 commands>: {} bytes",
        size_of::<rae_host::run::FetchRae>()
    );
    let _ = writeln!(out, "state ξ: {} bytes", size_of::<State>());
    let _ = writeln!(
        out,
        "method instance (frame): {} bytes",
        size_of::<Method>()
    );
    let _ = writeln!(
        out,
        "domain hash: {:#010x}",
        <Domain as rae_core::Domain>::HASH
    );
    let _ = writeln!(
        out,
        "planner Serpe<docks slides, depth 16, len 32>: {} bytes; Serpe<docks large, depth 16, len 256>: {} bytes",
        size_of::<Serpe<slides::Domain, 16, 32>>(),
        size_of::<Serpe<large::Domain, 16, 256>>()
    );
    let _ = writeln!(
        out,
        "docks state: slides {} bytes, large {} bytes; frame: slides {} bytes",
        size_of::<slides::State>(),
        size_of::<large::State>(),
        size_of::<slides::Method>()
    );
    let _ = writeln!(
        out,
        "least stack depth (task hierarchy): {}",
        <Domain as rae_core::Domain>::MIN_DEPTH
    );
    out
}

/// A wire that keeps the size of every message sent, and of its serial frame.
#[derive(Default)]
struct Sizes {
    sent: Vec<(usize, usize)>,
}

impl Transport for Sizes {
    const MAX_MESSAGE: usize = rae_core::wire::transport::MAX_MESSAGE;

    fn send(&mut self, message: &[u8]) -> Result<(), rae_core::ErrorKind> {
        let mut frame = [0u8; 64];
        let framed = rae_core::wire::frame::encode(message, &mut frame).unwrap_or(0);
        self.sent.push((message.len(), framed));
        Ok(())
    }

    fn receive(&mut self) -> Option<Result<&[u8], rae_core::wire::Dropped>> {
        None
    }
}

/// The bytes of the live trace per event over every fetch scenario, run in process with an
/// unlimited budget: per scenario the events, their mean and largest message and serial frame.
fn live_sizes() -> String {
    let mut out = format!(
        "{:<16} {:>6} {:>13} {:>11} {:>12} {:>10}\n",
        "live trace", "events", "mean message", "largest", "mean frame", "largest"
    );
    let mut all = Vec::new();
    for (name, sent) in live_sent() {
        let _ = writeln!(out, "{}", size_line(name, &sent));
        all.extend(sent);
    }
    let _ = writeln!(out, "{}", size_line("all", &all));
    out
}

/// The live trace's events over every fetch scenario, and their mean message bytes.
pub fn live_totals() -> (usize, f64) {
    let all: Vec<(usize, usize)> = live_sent().into_iter().flat_map(|(_, s)| s).collect();
    let mean = all.iter().map(|s| s.0).sum::<usize>() as f64 / all.len().max(1) as f64;
    (all.len(), mean)
}

/// Per fetch scenario, the message and serial frame bytes of each live trace event it sent.
fn live_sent() -> Vec<(&'static str, Vec<(usize, usize)>)> {
    use domains::fetch::sim::{FetchWorld, SCENARIOS};
    use rae_core::acting::sim::Sim;
    use rae_core::wire::live::{Budget, LiveTrace};
    let mut runs = Vec::new();
    for s in SCENARIOS {
        let mut rae = rae_host::run::FetchRae::new(s.initial_state());
        let Ok(mut sim) = Sim::<'_, Domain, FetchWorld>::new(s.world(), s.script()) else {
            continue;
        };
        let mut live = LiveTrace::<Domain, 1024>::new(Budget::UNLIMITED);
        let mut wire = Sizes::default();
        for _ in 0..200 {
            Trace::<Domain>::tick(&mut live, sim.now());
            rae.step(&mut sim, &mut live);
            live.flush(&mut wire);
            if rae.is_idle() && sim.is_finished() {
                break;
            }
            sim.tick();
        }
        runs.push((s.name, wire.sent));
    }
    runs
}

fn size_line(name: &str, sent: &[(usize, usize)]) -> String {
    let n = sent.len().max(1) as f64;
    let mean = |f: fn(&(usize, usize)) -> usize| sent.iter().map(f).sum::<usize>() as f64 / n;
    let most = |f: fn(&(usize, usize)) -> usize| sent.iter().map(f).max().unwrap_or(0);
    format!(
        "{name:<16} {:>6} {:>13.2} {:>11} {:>12.2} {:>10}",
        sent.len(),
        mean(|s| s.0),
        most(|s| s.0),
        mean(|s| s.1),
        most(|s| s.1)
    )
}
