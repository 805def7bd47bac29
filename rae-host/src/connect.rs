//! Reaching an engine that runs elsewhere: over a serial device, a TCP address (QEMU's
//! `-serial tcp:...` socket, or a bridge from a serial line), or a CAN bus (an SLCAN adapter,
//! or a Linux SocketCAN interface with the feature `socketcan`). [`place`] reads where the
//! engine is, [`port`] opens it as a transport. The host either plays a fetch scenario as the
//! engine's platform ([`platform`]), or only watches what the engine sends ([`monitor`]).

pub mod place;
pub mod port;
#[cfg(all(feature = "socketcan", target_os = "linux"))]
pub mod socketcan;

use crate::remote::{serve, serve_free, WireReport};
use domains::fetch::sim::Scenario;
use domains::fetch::Domain as Fetch;
use place::Where;
use port::{Carry, Closed, Options};
use rae_core::wire::{Message, Transport};
use std::io::{self, Write};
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

/// Plays `scenario` as the platform of the engine at `place`, in lockstep (or in real time for
/// a `free`-running one), and returns what crossed the wire.
pub fn platform(
    place: &Where,
    scenario: &Scenario,
    options: &Options,
    free: bool,
) -> io::Result<WireReport> {
    struct Play<'a>(&'a Scenario, bool);
    impl Carry for Play<'_> {
        type Output = io::Result<WireReport>;
        fn carry<T: Transport>(self, transport: T) -> Self::Output {
            if self.1 {
                serve_free(transport, self.0, 1000)
            } else {
                serve(transport, self.0, 500)
            }
        }
    }
    port::open(place, options)?.0.carry(Play(scenario, free))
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

/// Prints to `out` every message the engine at `place` sends, each with the seconds since the
/// watch began, until the engine closes the connection or `duration` has passed. Sends
/// nothing (but an SLCAN adapter's opening lines): an engine in lockstep waits for its
/// platform, so this is for free-running ones.
pub fn monitor(
    place: &Where,
    duration: Duration,
    options: &Options,
    out: &mut impl Write,
) -> io::Result<Watched> {
    let (opened, closed) = port::open(place, options)?;
    opened.carry(Watch {
        duration,
        closed,
        out,
    })
}

/// A watch of the wire, over whichever transport.
struct Watch<'a, W> {
    duration: Duration,
    closed: Closed,
    out: &'a mut W,
}

impl<W: Write> Carry for Watch<'_, W> {
    type Output = io::Result<Watched>;

    fn carry<T: Transport>(self, mut transport: T) -> Self::Output {
        let start = Instant::now();
        let mut watched = Watched::default();
        while start.elapsed() < self.duration {
            let line = match transport.receive() {
                // The port's reads wait a little for a byte, so this loop does not spin.
                None if self.closed.get() => break,
                None => continue,
                Some(Ok(bytes)) => match Message::<Fetch>::decode(bytes) {
                    Ok(m) => {
                        watched.messages += 1;
                        describe(&m)
                    }
                    Err(e) => {
                        watched.dropped += 1;
                        format!("dropped a frame: {e:?}")
                    }
                },
                Some(Err(e)) => {
                    watched.dropped += 1;
                    format!("dropped a frame: {e:?}")
                }
            };
            writeln!(self.out, "[{:>8.3}s] {line}", start.elapsed().as_secs_f64())?;
        }
        Ok(watched)
    }
}
