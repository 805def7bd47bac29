//! Reaching an engine that runs elsewhere through a TCP address: QEMU's `-serial tcp:...`
//! socket, or any bridge from a serial line to TCP. The host either plays a fetch scenario as
//! the engine's platform ([`platform`]), or only watches what the engine sends ([`monitor`]).

use crate::remote::{serve, serve_free, StdIo, WireReport};
use domains::fetch::sim::Scenario;
use domains::fetch::Domain as Fetch;
use rae_core::wire::frame::{Accumulator, Feed};
use rae_core::wire::serial::Serial;
use rae_core::wire::Message;
use std::io::{self, Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

/// Connects to `addr`, trying again for up to `patience`: QEMU opens its socket some time
/// after it starts.
pub fn connect(addr: &str, patience: Duration) -> io::Result<TcpStream> {
    let start = Instant::now();
    loop {
        match TcpStream::connect(addr) {
            Ok(s) => {
                s.set_nodelay(true)?;
                return Ok(s);
            }
            Err(_) if start.elapsed() < patience => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => return Err(io::Error::new(e.kind(), format!("{addr}: {e}"))),
        }
    }
}

/// Plays `scenario` as the platform of the engine at `addr`, in lockstep (or in real time for
/// a `free`-running one), and returns what crossed the wire.
pub fn platform(
    addr: &str,
    scenario: &Scenario,
    patience: Duration,
    free: bool,
) -> io::Result<WireReport> {
    let stream = connect(addr, patience)?;
    stream.set_nonblocking(true)?;
    let transport: Serial<StdIo<TcpStream>, 64> = Serial::new(StdIo::new(stream));
    if free {
        serve_free(transport, scenario, 1000)
    } else {
        serve(transport, scenario, 500)
    }
}

/// What a watch of the wire counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Watched {
    /// Messages decoded.
    pub messages: u32,
    /// Frames dropped: damaged, too long, or not of the fetch domain.
    pub dropped: u32,
}

/// One message in the log's words.
pub fn describe(message: &Message<Fetch>) -> String {
    match message {
        Message::Trigger { id, command } => format!("trigger {command} {id}"),
        Message::Status { id, status } => format!("status {id} {status}"),
        Message::Outcome { task, outcome, .. } => format!("{outcome} {task}"),
        Message::Task(task) => format!("task {task}"),
        Message::Fact(fact) => format!("fact {fact}"),
        other => format!("{other:?}"),
    }
}

/// Prints to `out` every message the engine at `addr` sends, each with the seconds since the
/// watch began, until the engine closes the connection or `duration` has passed. Sends
/// nothing: an engine in lockstep waits for its platform, so this is for free-running ones.
pub fn monitor(
    addr: &str,
    duration: Duration,
    patience: Duration,
    out: &mut impl Write,
) -> io::Result<Watched> {
    let mut stream = connect(addr, patience)?;
    let start = Instant::now();
    let mut acc: Accumulator<64> = Accumulator::new();
    let mut watched = Watched::default();
    let mut buf = [0u8; 256];
    while start.elapsed() < duration {
        let left = duration.saturating_sub(start.elapsed());
        stream.set_read_timeout(Some(
            left.clamp(Duration::from_millis(1), Duration::from_millis(100)),
        ))?;
        let n = match stream.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
                ) =>
            {
                continue
            }
            Err(e) => return Err(e),
        };
        for &byte in &buf[..n] {
            let line = match acc.feed(byte) {
                Feed::Consumed => continue,
                Feed::Frame(payload) => match Message::<Fetch>::decode(payload) {
                    Ok(m) => {
                        watched.messages += 1;
                        describe(&m)
                    }
                    Err(e) => {
                        watched.dropped += 1;
                        format!("dropped a frame: {e:?}")
                    }
                },
                Feed::Dropped(e) => {
                    watched.dropped += 1;
                    format!("dropped a frame: {e:?}")
                }
            };
            writeln!(out, "[{:>8.3}s] {line}", start.elapsed().as_secs_f64())?;
        }
    }
    Ok(watched)
}
