//! Reaching an engine that runs elsewhere: over a serial device, a TCP address (QEMU's
//! `-serial tcp:...` socket, or a bridge from a serial line), or a CAN bus (an SLCAN adapter,
//! or a Linux SocketCAN interface with the feature `socketcan`). [`place`] reads where the
//! engine is, [`port`] opens it as a transport; [`bus`] serves several controllers on one CAN
//! bus, one link each. The host either plays a scenario as the
//! engine's platform ([`platform_for`]; a fetch scenario: `platform`), or only watches what
//! the engine sends ([`monitor`]).

pub mod bus;
pub mod place;
pub mod port;
#[cfg(all(feature = "socketcan", target_os = "linux"))]
pub mod socketcan;

use crate::remote::{serve_free_scenario, serve_scenario, WireReport};
#[cfg(feature = "domains")]
use domains::fetch::sim::Scenario;
use place::Where;
use port::{Carry, Closed, Options};
use rae_core::acting::sim::World;
use rae_core::wire::{Message, Transport, WireDomain};
use std::io::{self, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

/// A place that did not answer: nothing listened at the address, the host could not be
/// reached, or the device is not there, at every attempt for as long as the caller was
/// patient. The CLI exits with its own status for it (3, see `rae-host --help`).
#[derive(Debug)]
pub struct Unreached {
    /// The place, as the command line names it (`tcp:127.0.0.1:4444`, `/dev/ttyUSB0`).
    pub place: String,
    /// What was tried: the addresses a host name resolved to, or the device's path.
    pub tried: Vec<String>,
    /// How many times.
    pub attempts: u32,
    /// For how long.
    pub waited: Duration,
    /// What the last attempt met.
    pub cause: io::Error,
}

impl std::fmt::Display for Unreached {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "cannot reach {}: {} (tried {}, {} time{} in {:.1} s)",
            self.place,
            self.cause,
            self.tried.join(", "),
            self.attempts,
            if self.attempts == 1 { "" } else { "s" },
            self.waited.as_secs_f64()
        )
    }
}

impl std::error::Error for Unreached {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.cause)
    }
}

impl Unreached {
    /// The [`Unreached`] inside `e`, if that is what `e` is.
    pub fn of(e: &io::Error) -> Option<&Unreached> {
        e.get_ref().and_then(|inner| inner.downcast_ref())
    }
}

/// Attempts `open` until it succeeds or `patience` has passed (at least once), a short pause
/// between attempts; `open` is given the time left, for a connect that could block. Each
/// failure is taken as the place not there yet (a peer still starting, a device not plugged
/// in); the last one is reported as [`Unreached`], naming `place` and what was `tried`.
pub fn keep_trying<T>(
    place: String,
    tried: Vec<String>,
    patience: Duration,
    mut open: impl FnMut(Duration) -> io::Result<T>,
) -> io::Result<T> {
    let start = Instant::now();
    let mut attempts = 0;
    loop {
        let left = patience.saturating_sub(start.elapsed());
        attempts += 1;
        match open(left) {
            Ok(t) => return Ok(t),
            Err(_) if start.elapsed() + RETRY_PAUSE < patience => std::thread::sleep(RETRY_PAUSE),
            Err(cause) => {
                let kind = cause.kind();
                let unreached = Unreached {
                    place,
                    tried,
                    attempts,
                    waited: start.elapsed(),
                    cause,
                };
                return Err(io::Error::new(kind, unreached));
            }
        }
    }
}

/// The pause between two attempts to open a place.
const RETRY_PAUSE: Duration = Duration::from_millis(50);

/// The least time one TCP connect is given, however little patience is left: a peer on a
/// network answers a connect in a few round trips.
const CONNECT_AT_LEAST: Duration = Duration::from_millis(500);

/// Connects to `addr` (HOST:PORT), trying again for up to `patience`: QEMU opens its socket
/// some time after it starts. Each connect is bounded too, so a host that never answers (a
/// dropped SYN) is reported within the patience instead of the system's minutes. A name that
/// does not resolve is reported at once, as [`Unreached`] too.
pub fn connect(addr: &str, patience: Duration) -> io::Result<TcpStream> {
    use std::net::ToSocketAddrs;
    let addrs: Vec<_> = match addr.to_socket_addrs() {
        Ok(addrs) => addrs.collect(),
        Err(cause) => {
            let kind = cause.kind();
            let unreached = Unreached {
                place: format!("tcp:{addr}"),
                tried: vec![format!("resolving {addr}")],
                attempts: 1,
                waited: Duration::ZERO,
                cause,
            };
            return Err(io::Error::new(kind, unreached));
        }
    };
    let tried = addrs.iter().map(ToString::to_string).collect();
    let socket = keep_trying(format!("tcp:{addr}"), tried, patience, |left| {
        let mut last = io::Error::new(io::ErrorKind::NotFound, "no address");
        for a in &addrs {
            match TcpStream::connect_timeout(a, left.max(CONNECT_AT_LEAST)) {
                Ok(s) => return Ok(s),
                Err(e) => last = e,
            }
        }
        Err(last)
    })?;
    socket.set_nodelay(true)?;
    Ok(socket)
}

#[cfg(feature = "domains")]
/// Plays the fetch `scenario` as the platform of the engine at `place` ([`platform_for`]).
pub fn platform(
    place: &Where,
    scenario: &Scenario,
    options: &Options,
    free: bool,
) -> io::Result<WireReport> {
    platform_for(place, &crate::scenario::fetch(scenario), options, free)
}

/// Plays `scenario` of any domain as the platform of the engine at `place`, in lockstep (or in
/// real time for a `free`-running one), and returns what crossed the wire.
pub fn platform_for<D: WireDomain, W: World<D> + Clone>(
    place: &Where,
    scenario: &crate::scenario::Scenario<D, W>,
    options: &Options,
    free: bool,
) -> io::Result<WireReport> {
    struct Play<'a, D: WireDomain, W>(&'a crate::scenario::Scenario<D, W>, bool);
    impl<D: WireDomain, W: World<D> + Clone> Carry for Play<'_, D, W> {
        type Output = io::Result<WireReport>;
        fn carry<T: Transport>(self, transport: T) -> Self::Output {
            if self.1 {
                serve_free_scenario(transport, self.0, 1000)
            } else {
                serve_scenario(transport, self.0, 500)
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
    /// Frames dropped: damaged, too long, or not of the domain watched.
    pub dropped: u32,
}

/// One message of domain `D` in the log's words. A hello whose hash is not `D`'s says so,
/// naming the domain of `known` (`(name, hash)` pairs) that it is, if any: the messages after
/// it are another domain's, read in `D`'s words or dropped. `D` is named as `known` names it
/// (its module's name otherwise).
pub fn describe<D: WireDomain + std::fmt::Debug>(
    message: &Message<D>,
    known: &[(&str, u32)],
) -> String {
    let name_of = |hash: u32| known.iter().find(|(_, h)| *h == hash).map(|(n, _)| *n);
    match message {
        Message::Hello { hash, .. } if *hash != D::HASH => {
            let ours = name_of(D::HASH).unwrap_or(D::NAME);
            let whose = match name_of(*hash) {
                Some(name) => format!("it is the {name} domain's"),
                None => "a domain this monitor does not know".to_string(),
            };
            format!(
                "hello: NOT the {ours} domain (hash {hash:#010x}, {ours}'s {:#010x}; \
                 {whose}); what follows is another domain's, read here in {ours}'s words",
                D::HASH
            )
        }
        Message::Hello { session, peer, .. } => {
            let ours = name_of(D::HASH).unwrap_or(D::NAME);
            let to = match peer {
                0 => String::new(),
                p => format!(", to peer {p}"),
            };
            format!("hello from the {ours} domain (hash matches), session {session}{to}")
        }
        Message::Trigger { id, command } => format!("trigger {command} {id}"),
        Message::Status { id, status } => format!("status {id} {status}"),
        Message::Outcome { task, outcome, .. } => format!("{outcome} {task}"),
        Message::Task(task) => format!("task {task}"),
        Message::Fact(fact) => format!("fact {fact}"),
        other => format!("{other:?}"),
    }
}

/// Prints to `out` every message the engine of domain `D` at `place` sends, each with the
/// seconds since the watch began, until the engine closes the connection or `duration` has
/// passed; a hello of another domain says so, naming it when it is one of `known`
/// ([`describe`]). Sends nothing (but an SLCAN adapter's opening lines): an engine in lockstep
/// waits for its platform, so this is for free-running ones.
pub fn monitor<D: WireDomain + std::fmt::Debug>(
    place: &Where,
    duration: Duration,
    options: &Options,
    out: &mut impl Write,
    known: &[(&str, u32)],
) -> io::Result<Watched> {
    let (opened, closed) = port::open(place, options)?;
    opened.carry(Watch::<_, D> {
        duration,
        closed,
        out,
        known,
        domain: core::marker::PhantomData,
    })
}

/// What a watch prints of the messages that come again and again: a hello is printed once
/// per session (an engine repeats it until a platform answers), a heartbeat is counted, and
/// what was counted is printed at most once a second ([`Repeats::see`]).
#[derive(Debug, Default)]
pub struct Repeats {
    /// The latest hello printed: its hash, session and peer.
    hello: Option<(u32, u16, u16)>,
    /// Hellos the same as it since the last line.
    hellos: u32,
    /// Heartbeats since the last line, and the first and latest sequence number.
    beats: u32,
    seq: (u16, u16),
    /// When the last line of counts was printed, in seconds since the watch began.
    told: f64,
}

impl Repeats {
    /// Seconds between two lines of counts.
    pub const EVERY: f64 = 1.0;

    /// Message `m`, seen at `now` seconds: whether to print it, and the line of counts due
    /// before it, if any (at most one a second, or before a message that is not a repeat).
    pub fn see<D: WireDomain>(&mut self, m: &Message<D>, now: f64) -> (bool, Option<String>) {
        let repeat = match *m {
            Message::Heartbeat { seq } => {
                if self.beats == 0 {
                    self.seq.0 = seq;
                }
                self.seq.1 = seq;
                self.beats += 1;
                true
            }
            Message::Hello {
                hash,
                session,
                peer,
            } if self.hello == Some((hash, session, peer)) => {
                self.hellos += 1;
                true
            }
            Message::Hello {
                hash,
                session,
                peer,
            } => {
                self.hello = Some((hash, session, peer));
                false
            }
            _ => false,
        };
        let due = !repeat || now - self.told >= Self::EVERY;
        (!repeat, if due { self.flush(now) } else { None })
    }

    /// The line of what was counted since the last one (none when nothing was), at `now`.
    pub fn flush(&mut self, now: f64) -> Option<String> {
        self.told = now;
        let mut parts = Vec::new();
        if self.beats > 0 {
            let (a, b) = self.seq;
            parts.push(format!(
                "{} heartbeat{} (seq {a}..{b})",
                self.beats,
                if self.beats == 1 { "" } else { "s" }
            ));
        }
        if self.hellos > 0 {
            parts.push(format!(
                "{} hello{} again",
                self.hellos,
                if self.hellos == 1 { "" } else { "s" }
            ));
        }
        (self.beats, self.hellos) = (0, 0);
        (!parts.is_empty()).then(|| parts.join(", "))
    }
}

/// A watch of the wire, over whichever transport.
struct Watch<'a, W, D> {
    duration: Duration,
    closed: Closed,
    out: &'a mut W,
    known: &'a [(&'a str, u32)],
    domain: core::marker::PhantomData<D>,
}

impl<W: Write, D: WireDomain + std::fmt::Debug> Carry for Watch<'_, W, D> {
    type Output = io::Result<Watched>;

    fn carry<T: Transport>(self, mut transport: T) -> Self::Output {
        let start = Instant::now();
        let mut watched = Watched::default();
        let mut repeats = Repeats::default();
        let stamp = |out: &mut W, line: &str| {
            writeln!(out, "[{:>8.3}s] {line}", start.elapsed().as_secs_f64())
        };
        while start.elapsed() < self.duration {
            let line = match transport.receive() {
                // The port's reads wait a little for a byte, so this loop does not spin.
                None if self.closed.get() => break,
                None => continue,
                Some(Ok(bytes)) => match Message::<D>::decode(bytes) {
                    Ok(m) => {
                        watched.messages += 1;
                        // A hello naming its peer gives the session's key, which the frames
                        // of the session are bound to: read them too.
                        if let Message::Hello { session, peer, .. } = m {
                            if peer != 0 {
                                transport.bind(rae_core::wire::session::key(session, peer));
                            }
                        }
                        let (print, counts) = repeats.see(&m, start.elapsed().as_secs_f64());
                        if let Some(counts) = counts {
                            stamp(self.out, &counts)?;
                        }
                        if !print {
                            continue;
                        }
                        describe(&m, self.known)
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
            stamp(self.out, &line)?;
        }
        if let Some(counts) = repeats.flush(start.elapsed().as_secs_f64()) {
            stamp(self.out, &counts)?;
        }
        Ok(watched)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_refused_port_is_unreached_naming_the_address_and_the_attempts() {
        let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let addr = listener.local_addr().unwrap().to_string();
        drop(listener);
        let e = connect(&addr, Duration::from_millis(200)).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::ConnectionRefused, "{e}");
        let u = Unreached::of(&e).expect("an Unreached");
        assert_eq!(u.place, format!("tcp:{addr}"));
        assert_eq!(u.tried, std::slice::from_ref(&addr));
        // Tried again within the patience, not once and not for ever.
        assert!(u.attempts > 1, "{u}");
        assert!(u.waited < Duration::from_secs(5), "{u}");
        assert!(
            e.to_string()
                .starts_with(&format!("cannot reach tcp:{addr}: ")),
            "{e}"
        );
    }

    #[test]
    fn a_hello_of_another_domain_says_so_and_fetchs_does_not() {
        use domains::fetch::Domain as Fetch;
        use rae_core::Domain as _;
        let hello = |hash| Message::<Fetch>::Hello {
            hash,
            session: 1,
            peer: 0,
        };
        let other = describe(&hello(Fetch::HASH ^ 1), &[("fetch", Fetch::HASH)]);
        assert!(other.contains("NOT the fetch domain"), "{other}");
        assert!(
            other.contains("a domain this monitor does not know"),
            "{other}"
        );
        assert!(
            other.contains(&format!("{:#010x}", Fetch::HASH ^ 1)),
            "{other}"
        );
        let ours = describe(&hello(Fetch::HASH), &[("fetching", Fetch::HASH)]);
        assert_eq!(
            ours,
            "hello from the fetching domain (hash matches), session 1"
        );
        // A hello of a domain the monitor knows names it.
        let door = <domains::door::Domain as rae_core::Domain>::HASH;
        let named = describe(&hello(door), &[("fetch", Fetch::HASH), ("door", door)]);
        assert!(named.contains("NOT the fetch domain"), "{named}");
        assert!(named.contains("it is the door domain's"), "{named}");
    }

    #[test]
    fn hellos_repeated_and_heartbeats_are_counted_a_line_a_second_at_most() {
        use domains::fetch::Domain as Fetch;
        use rae_core::Domain as _;
        let hello = |session| Message::<Fetch>::Hello {
            hash: Fetch::HASH,
            session,
            peer: 0,
        };
        let beat = |seq| Message::<Fetch>::Heartbeat { seq };
        let mut r = Repeats::default();
        // The first hello is printed; the same again is not.
        assert_eq!(r.see(&hello(64), 0.0), (true, None));
        assert_eq!(r.see(&hello(64), 0.01), (false, None));
        // A heartbeat every quarter of a second for 2.5 s: none printed on its own, a line of
        // counts at 1 s and at 2 s.
        let mut lines = Vec::new();
        for k in 0..10u16 {
            let (print, counts) = r.see(&beat(k), f64::from(k + 1) * 0.25);
            assert!(!print);
            lines.extend(counts);
        }
        assert_eq!(
            lines,
            [
                "4 heartbeats (seq 0..3), 1 hello again",
                "4 heartbeats (seq 4..7)"
            ]
        );
        // A new session's hello is printed, after the counts so far.
        let (print, counts) = r.see(&hello(65), 2.6);
        assert!(print);
        assert_eq!(counts.as_deref(), Some("2 heartbeats (seq 8..9)"));
        assert_eq!(r.flush(2.7), None);
    }

    #[test]
    fn another_error_is_not_unreached() {
        assert!(Unreached::of(&io::Error::other("send: full")).is_none());
    }
}
