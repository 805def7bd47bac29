//! Controllers reached over a real link: a serial device, a TCP address (a board under QEMU,
//! a serial-to-TCP bridge) or a node of a CAN bus (an SLCAN adapter, SocketCAN), named on the
//! command line as rae-host names places (`connect::place`).
//!
//! Each such controller is an engine that runs elsewhere, free on its own clock; the gateway
//! plays its platform: an [`Endpoint`] serving the scenario's world ([`Served`]) over the link,
//! with a session of its own, turned at a board's tick ([`FREE_TICK`]) so that its liveness
//! bounds are the board's, on a thread of its own (the links of one CAN adapter on one thread
//! together, as they share the adapter). What the endpoint sees (each
//! task's end, the triggers, the statuses, the facts, the live trace) waits in a mailbox for
//! the fleet's thread, which hands it to Zenoh ([`Remote`] is its [`Controller`]).
//!
//! **Restarts, per link.** The endpoint is the durable side: when the engine restarts (a new
//! incarnation's hello) or the two ends lose each other, it cancels the old session's commands,
//! tells the facts again and asks every open task again, and gives a task up after
//! [`rae_core::wire::endpoint::ASKS`] renumbered sessions with the named failure
//! `engine restarted`. A stream place whose far end goes (the engine's process ended, a cable
//! pulled) is dialled again every [`REDIAL`] ([`Redial`]), under the same endpoint, so the next
//! incarnation finds its tasks. Every task's end is taken where the endpoint tells its
//! platform (`report_why`), the engine's own outcomes and the endpoint's give-ups alike: so each
//! task has exactly one end.

use crate::fleet::{Controller, Out, Stream, Wants};
use crate::served::Served;
use rae_core::acting::sim::World;
use rae_core::wire::auth::{AuthCounters, Authenticated, Freshness, Key};
use rae_core::wire::endpoint::{Endpoint, Event as End};
use rae_core::wire::live::Live;
use rae_core::wire::transport::MAX_MESSAGE;
use rae_core::wire::{Dropped, Message, Transport, WireDomain};
use rae_core::{CommandId, Domain, ErrorKind, Input, Outcome, Platform, Reason, Status};
use rae_host::connect::bus::{self, AnyCan, Shared};
use rae_host::connect::place::{Stream as Bytes, Where};
use rae_host::connect::port::{self, Closed, Opened, Options};
use rae_host::remote::{fresh_session, Paced, FREE_TICK};
use std::collections::{HashMap, VecDeque};
use std::fmt;
use std::str::FromStr;
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};
use tokio::sync::mpsc::UnboundedSender;

/// The most events one link's endpoint is asked for before the next link's turn.
const EVENTS: usize = 16;

/// How long a stream place whose far end went waits before it is dialled again.
pub const REDIAL: Duration = Duration::from_millis(100);

/// A controller on the command line: `NAME=PLACE`, and for a CAN bus `NAME=PLACE#NODE` (the
/// controller's node number, 1 unless given); `,key=FILE` after it puts the link under the MAC
/// key in FILE ([`LinkKey`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Spec {
    /// The robot's name, its key expressions' `rae/<name>/...`.
    pub name: String,
    /// Where its engine is.
    pub place: Where,
    /// Its node on a CAN bus (1 for a serial line, where it means nothing).
    pub node: u8,
    /// The link's own MAC key, if its frames are authenticated.
    pub key: Option<LinkKey>,
}

/// A link's MAC key (rae-core's `wire::auth`, SipHash-2-4 under 128 bits), read from a file of
/// its own: 32 hex digits, and nothing else but blanks. A file, never the command line, where
/// every user of the machine reads it (`ps`, `/proc/PID/cmdline`) and the shell's history keeps
/// it; the file must not be readable by the group or others (as `ssh` asks of a private key).
#[derive(Clone, PartialEq, Eq)]
pub struct LinkKey {
    /// The file it was read from.
    pub file: std::path::PathBuf,
    /// The key.
    pub key: Key,
}

// The key itself is never printed, only where it came from.
impl fmt::Debug for LinkKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "LinkKey({})", self.file.display())
    }
}

impl LinkKey {
    /// Reads the key in `file`; says what is wrong with it, if anything.
    pub fn read(file: &std::path::Path) -> Result<LinkKey, String> {
        let at = file.display();
        let meta = std::fs::metadata(file).map_err(|e| format!("key file {at}: {e}"))?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            if meta.permissions().mode() & 0o077 != 0 {
                return Err(format!(
                    "key file {at} may be read by others (mode {:o}): `chmod 600` it",
                    meta.permissions().mode() & 0o777
                ));
            }
        }
        #[cfg(not(unix))]
        let _ = meta;
        let text = std::fs::read_to_string(file).map_err(|e| format!("key file {at}: {e}"))?;
        let hex: String = text.split_whitespace().collect();
        let mut key = [0u8; 16];
        let bad = || format!("key file {at}: a key is 32 hex digits (16 bytes)");
        if hex.len() != 32 || !hex.is_ascii() {
            return Err(bad());
        }
        for (k, byte) in key.iter_mut().enumerate() {
            *byte = u8::from_str_radix(&hex[2 * k..2 * k + 2], 16).map_err(|_| bad())?;
        }
        Ok(LinkKey {
            file: file.to_path_buf(),
            key,
        })
    }
}

impl FromStr for Spec {
    type Err = String;

    fn from_str(spec: &str) -> Result<Self, String> {
        let (spec, key) = match spec.split_once(',') {
            Some((spec, option)) => match option.strip_prefix("key=") {
                Some(file) if !file.is_empty() => {
                    (spec, Some(LinkKey::read(std::path::Path::new(file))?))
                }
                _ => {
                    return Err(format!(
                        "`{option}`: the only option of a controller is `key=FILE`"
                    ))
                }
            },
            None => (spec, None),
        };
        let (name, rest) = spec
            .split_once('=')
            .ok_or_else(|| format!("`{spec}`: a controller is NAME=PLACE"))?;
        if name.is_empty() || name.contains(['/', '*', '$', '?', '#']) {
            return Err(format!(
                "`{spec}`: `{name}` is not a robot's name (a key expression's chunk: no `/`, \
                 `*`, `$`, `?`, `#`)"
            ));
        }
        let (place, node) = match rest.rsplit_once('#') {
            Some((place, node)) => {
                let node = node
                    .parse::<u8>()
                    .ok()
                    .filter(|n| (1..=bus::MAX_CONTROLLER).contains(n))
                    .ok_or_else(|| {
                        format!(
                            "`{spec}`: the node is a number from 1 to {}",
                            bus::MAX_CONTROLLER
                        )
                    })?;
                (place, Some(node))
            }
            None => (rest, None),
        };
        let place: Where = place.parse().map_err(|e| format!("{e}"))?;
        if node.is_some() && !place.is_can() {
            return Err(format!("`{spec}`: only a CAN bus has nodes (`#N`)"));
        }
        Ok(Spec {
            name: name.to_string(),
            place,
            node: node.unwrap_or(port::ENGINE_NODE),
            key,
        })
    }
}

impl fmt::Display for Spec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}", self.name, self.place)?;
        if self.place.is_can() {
            write!(f, "#{}", self.node)?;
        }
        if let Some(k) = &self.key {
            write!(f, ",key={}", k.file.display())?;
        }
        Ok(())
    }
}

/// Any transport, its type hidden, so that every kind of link is one type here ([`Any`]).
trait Wire: Send {
    fn put(&mut self, message: &[u8]) -> Result<(), ErrorKind>;
    fn take(&mut self) -> Option<Result<&[u8], Dropped>>;
    fn key(&mut self, key: u16);
    fn put_bound(&mut self, message: &[u8]) -> Result<(), ErrorKind>;
    fn is_bound(&self) -> bool;
}

impl<T: Transport + Send> Wire for T {
    fn put(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.send(message)
    }
    fn take(&mut self) -> Option<Result<&[u8], Dropped>> {
        self.receive()
    }
    fn key(&mut self, key: u16) {
        self.bind(key)
    }
    fn put_bound(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.send_bound(message)
    }
    fn is_bound(&self) -> bool {
        self.bound()
    }
}

/// A boxed [`Wire`] as a transport of rae-core's largest message.
struct Any(Box<dyn Wire>);

impl Any {
    fn new<T: Transport + Send + 'static>(t: T) -> Self {
        // Every message of a domain fits a link's buffer; the transport must carry as much.
        const { assert!(T::MAX_MESSAGE >= MAX_MESSAGE) };
        Any(Box::new(t))
    }
}

impl Transport for Any {
    const MAX_MESSAGE: usize = MAX_MESSAGE;
    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.0.put(message)
    }
    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        self.0.take()
    }
    fn bind(&mut self, key: u16) {
        self.0.key(key)
    }
    fn send_bound(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.0.put_bound(message)
    }
    fn bound(&self) -> bool {
        self.0.is_bound()
    }
}

/// The ids of a serial link's two ends in its frames' MACs: the engine 0, its platform 1, as
/// the firmware built with `secoc` has them (`rae-board`'s `wire`). On a CAN bus they are the
/// engine's node and its host's (`wire::can::host_node`).
const ENGINE_ID: u8 = 0;
const PLATFORM_ID: u8 = 1;

/// A link's authentication: its key, the two ends' ids, and its freshness counters and
/// counts, kept across the redials of its place (a new connection to the same engine must not
/// send values the engine already took, nor take again what it took before), and across the
/// gateway's restarts in the link's freshness file ([`Store`]).
#[derive(Clone)]
struct Seal {
    key: Key,
    me: u8,
    peer: u8,
    state: Arc<Mutex<Sealing>>,
}

#[derive(Default)]
struct Sealing {
    fresh: Freshness,
    counters: AuthCounters,
    store: Option<Store>,
}

/// How many values a link's freshness file reserves ahead of the last one sent: it is written
/// once every `STEP / 2` messages or so, and a restarted gateway skips at most `STEP` values,
/// well inside the window of 65,535 the receiver tolerates (`rae_core::wire::auth`).
const STEP: u64 = 1024;

/// A keyed link's freshness counters kept across the gateway's restarts, as rae-core's
/// `wire::auth` asks of a board: in `FILE.fresh` beside the key file `FILE`, its text
/// `sent S accepted A`. `S` is reserved ahead ([`STEP`]): every value the gateway sent is at
/// most `S`, so a restarted gateway resumes its sending at `S` and the board, which kept its
/// own counters, takes its frames. `A` is the last value taken from the board when the file was
/// written, so frames of the board older than that are refused as replays; those it sent
/// between that write and the restart are covered by the session key (the restarted gateway
/// opens a new session, so its sequenced messages of the old one fail their MAC).
#[derive(Debug)]
struct Store {
    path: std::path::PathBuf,
    /// The value of `sent` in the file.
    reserved: u64,
    /// A failure to write is said once.
    failed: bool,
}

impl Store {
    /// The file beside `key`.
    fn path(key: &LinkKey) -> std::path::PathBuf {
        let mut name = key.file.as_os_str().to_owned();
        name.push(".fresh");
        name.into()
    }

    /// The counters in `key`'s freshness file (zero if there is none yet), and the store, its
    /// reservation already moved on past them; says what is wrong with the file, if anything.
    fn open(key: &LinkKey) -> Result<(Freshness, Store), String> {
        let path = Self::path(key);
        let at = path.display().to_string();
        let fresh = match std::fs::read_to_string(&path) {
            Ok(text) => parse_fresh(&text)
                .ok_or_else(|| format!("freshness file {at}: not `sent N accepted N`"))?,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Freshness::default(),
            Err(e) => return Err(format!("freshness file {at}: {e}")),
        };
        let mut store = Store {
            path,
            reserved: fresh.sent,
            failed: false,
        };
        // Reserved before the first frame goes: a restart before the next write still skips
        // every value this run could have sent.
        store.write(fresh);
        if store.failed {
            return Err(format!("freshness file {at}: cannot be written"));
        }
        Ok((fresh, store))
    }

    /// Writes the counters again if the last value sent nears the reservation.
    fn keep(&mut self, fresh: Freshness) {
        if fresh.sent.saturating_add(STEP / 2) >= self.reserved {
            self.write(fresh);
        }
    }

    /// Writes `fresh` with `STEP` values reserved ahead, whole and on the disk (written aside,
    /// synced and renamed: a gateway killed or a power lost mid-write leaves the file before or
    /// after, never half of it, and never behind a value sent, which the board would refuse).
    fn write(&mut self, fresh: Freshness) {
        let reserved = fresh.sent.saturating_add(STEP);
        let text = format!("sent {reserved} accepted {}\n", fresh.accepted);
        let mut aside = self.path.as_os_str().to_owned();
        aside.push(".new");
        let aside = std::path::PathBuf::from(aside);
        match crate::ledger::durable_replace(&aside, &self.path, text.as_bytes()) {
            Ok(()) => self.reserved = reserved,
            Err(e) => {
                if !self.failed {
                    eprintln!("rae-gateway: freshness file {}: {e}", self.path.display());
                }
                self.failed = true;
            }
        }
    }
}

/// The counters of a freshness file's text, `sent S accepted A`.
fn parse_fresh(text: &str) -> Option<Freshness> {
    let mut words = text.split_whitespace();
    let mut field = |name: &str| -> Option<u64> {
        (words.next()? == name).then_some(())?;
        words.next()?.parse().ok()
    };
    let fresh = Freshness {
        sent: field("sent")?,
        accepted: field("accepted")?,
    };
    words.next().is_none().then_some(fresh)
}

impl Seal {
    /// A seal whose counters start at zero and are kept in memory only.
    #[cfg(test)]
    fn new(key: Key, me: u8, peer: u8) -> Self {
        Seal {
            key,
            me,
            peer,
            state: Arc::default(),
        }
    }

    /// The seal of a link under `key`, the ids `me` and `peer` in its MACs, its counters
    /// resumed from its freshness file.
    fn open(key: &LinkKey, me: u8, peer: u8) -> Result<Self, String> {
        let (fresh, store) = Store::open(key)?;
        Ok(Seal {
            key: key.key,
            me,
            peer,
            state: Arc::new(Mutex::new(Sealing {
                fresh,
                counters: AuthCounters::default(),
                store: Some(store),
            })),
        })
    }

    /// `t` with every message authenticated, resumed where the link's last transport was.
    fn wrap<T: Transport + Send + 'static>(&self, t: T) -> Any {
        let s = lock(&self.state);
        let (fresh, before) = (s.fresh, s.counters);
        drop(s);
        Any::new(Sealed {
            auth: Authenticated::new(t, self.key, self.me, self.peer, fresh),
            state: self.state.clone(),
            before,
            rx: [0; MAX_MESSAGE],
        })
    }
}

/// `t` as it is, or under the link's key.
fn sealed<T: Transport + Send + 'static>(seal: &Option<Seal>, t: T) -> Any {
    match seal {
        Some(seal) => seal.wrap(t),
        None => Any::new(t),
    }
}

/// An authenticated transport that notes its counters for the link after each call.
struct Sealed<T> {
    auth: Authenticated<T>,
    state: Arc<Mutex<Sealing>>,
    /// What the link's transports before this one counted.
    before: AuthCounters,
    rx: [u8; MAX_MESSAGE],
}

impl<T: Transport> Sealed<T> {
    fn note(&self) {
        let (a, b) = (self.before, self.auth.counters());
        let mut s = lock(&self.state);
        s.fresh = self.auth.freshness();
        s.counters = AuthCounters {
            authentic: a.authentic.saturating_add(b.authentic),
            forged: a.forged.saturating_add(b.forged),
            replayed: a.replayed.saturating_add(b.replayed),
        };
        let fresh = s.fresh;
        if let Some(store) = &mut s.store {
            store.keep(fresh);
        }
    }
}

impl<T: Transport> Transport for Sealed<T> {
    const MAX_MESSAGE: usize = <Authenticated<T> as Transport>::MAX_MESSAGE;

    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        let r = self.auth.send(message);
        self.note();
        r
    }

    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        let got = match self.auth.receive() {
            Some(Ok(m)) => {
                let n = m.len().min(MAX_MESSAGE);
                self.rx[..n].copy_from_slice(&m[..n]);
                Some(Ok(n))
            }
            Some(Err(e)) => Some(Err(e)),
            None => None,
        };
        self.note();
        Some(got?.map(|n| &self.rx[..n]))
    }

    fn bind(&mut self, key: u16) {
        self.auth.bind(key)
    }

    fn send_bound(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        let r = self.auth.send_bound(message);
        self.note();
        r
    }

    fn bound(&self) -> bool {
        self.auth.bound()
    }
}

/// How a link is (re)opened.
enum Dial {
    /// A stream place of its own: dialled again when its far end goes.
    Place(Where, Options),
    /// Opened once: a node of a shared CAN adapter (with the adapter), an in-memory wire.
    Bus,
}

/// A link's transport that opens its place again when the far end goes (see the
/// [module](self)); while it is down, sends fail as [`ErrorKind::Link`] and nothing is
/// received, so the endpoint's liveness bound runs as over a silent wire.
pub struct Redial {
    dial: Dial,
    wire: Option<(Paced<Any>, Closed)>,
    key: u16,
    next: Instant,
    dials: u32,
    /// The link's MAC key, if it has one.
    seal: Option<Seal>,
}

impl Redial {
    /// Opens `place` for the first time, trying for `options.patience`; a place not there yet
    /// is dialled again later. Says why it could not be opened, if it could not.
    fn place(place: Where, options: Options, seal: Option<Seal>) -> (Self, Option<String>) {
        let mut r = Redial {
            dial: Dial::Place(place, options),
            wire: None,
            key: 0,
            next: Instant::now(),
            dials: 0,
            seal,
        };
        let why = r.open(options.patience).err();
        (r, why)
    }

    /// A link over `transport`, opened once: an in-memory wire to an engine in process.
    pub(crate) fn fixed<T: Transport + Send + 'static>(transport: T) -> Self {
        Redial {
            dial: Dial::Bus,
            wire: Some((Paced::new(Any::new(transport)), Closed::default())),
            key: 0,
            next: Instant::now(),
            dials: 1,
            seal: None,
        }
    }

    /// Controller `node`'s end on the shared CAN adapter `shared`, whose far end's going
    /// `closed` says.
    fn bus(shared: &Shared<AnyCan>, node: u8, closed: Closed, seal: Option<Seal>) -> Self {
        let wire = sealed(&seal, bus::host_end(shared, node));
        Redial {
            dial: Dial::Bus,
            wire: Some((Paced::new(wire), closed)),
            key: 0,
            next: Instant::now(),
            dials: 1,
            seal,
        }
    }

    fn open(&mut self, patience: Duration) -> Result<(), String> {
        let Dial::Place(place, options) = &self.dial else {
            return Ok(());
        };
        let options = Options {
            patience,
            ..*options
        };
        let (opened, closed) = port::open(place, &options).map_err(|e| e.to_string())?;
        let mut wire = match opened {
            Opened::Frames(t) => sealed(&self.seal, t),
            Opened::Slcan(t) => sealed(&self.seal, t),
            #[allow(unreachable_patterns)]
            _ => return Err(format!("{place}: not a kind of link the gateway opens")),
        };
        wire.bind(self.key);
        self.wire = Some((Paced::new(wire), closed));
        self.dials += 1;
        Ok(())
    }

    /// Dials again if the link is down and it is time to.
    fn redial(&mut self) {
        if self.wire.is_none() && Instant::now() >= self.next {
            self.next = Instant::now() + REDIAL;
            let _ = self.open(Duration::ZERO);
        }
    }

    /// Times the place was opened.
    pub fn dials(&self) -> u32 {
        self.dials
    }

    /// What its authentication counted, if it has a key.
    fn auth(&self) -> Option<AuthCounters> {
        self.seal.as_ref().map(|s| lock(&s.state).counters)
    }
}

impl Transport for Redial {
    const MAX_MESSAGE: usize = MAX_MESSAGE;

    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        match &mut self.wire {
            Some((w, _)) => w.send(message),
            None => Err(ErrorKind::Link),
        }
    }

    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        if self.wire.as_ref().is_some_and(|(_, c)| c.get()) && matches!(self.dial, Dial::Place(..))
        {
            // The far end went: what it sent is gone with it; dial again after a pause.
            self.wire = None;
            self.next = Instant::now() + REDIAL;
        }
        self.wire.as_mut()?.0.receive()
    }

    fn bind(&mut self, key: u16) {
        self.key = key;
        if let Some((w, _)) = &mut self.wire {
            w.bind(key);
        }
    }

    fn send_bound(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        match &mut self.wire {
            Some((w, _)) => w.send_bound(message),
            None => Err(ErrorKind::Link),
        }
    }

    fn bound(&self) -> bool {
        self.wire.as_ref().is_none_or(|(w, _)| w.bound())
    }
}

/// The platform a link's endpoint serves: the scenario's world at the gateway ([`Served`]), or a
/// platform on another machine over Zenoh (`crate::platform::Outside`). Its tasks are given at
/// run time and its clock moves a tick at each of the link's.
pub trait Serving<D: Domain>: Platform<D> + Send {
    /// A new external task, for the engine.
    fn give(&mut self, task: D::Task);
    /// Moves time on by one tick.
    fn tick(&mut self);
}

impl<D: Domain, W: World<D> + Send> Serving<D> for Served<D, W>
where
    D::Task: Send,
    D::Command: Send,
    D::Fact: Send,
{
    fn give(&mut self, task: D::Task) {
        Served::give(self, task);
    }
    fn tick(&mut self) {
        Served::tick(self);
    }
}

/// The platform `P`, each task's end noted as the endpoint tells it: the engine's outcomes and
/// the endpoint's give-ups alike.
struct Reporting<D: Domain, P> {
    inner: P,
    ended: Vec<(D::Task, Outcome, Option<Reason>)>,
}

impl<D: Domain, P: Platform<D>> Platform<D> for Reporting<D, P> {
    type Error = P::Error;

    fn trigger(&mut self, id: CommandId, command: &D::Command) -> Result<(), P::Error> {
        self.inner.trigger(id, command)
    }
    fn poll(&mut self) -> Option<Input<D>> {
        self.inner.poll()
    }
    fn now(&self) -> Option<u32> {
        self.inner.now()
    }
    fn cancel(&mut self, id: CommandId) {
        self.inner.cancel(id)
    }
    fn report_why(&mut self, task: &D::Task, outcome: Outcome, why: Option<Reason>) {
        self.ended.push((task.clone(), outcome, why));
        self.inner.report_why(task, outcome, why);
    }
}

/// What the link's thread saw, for the fleet's.
enum Seen<D: Domain> {
    Ended(D::Task, Outcome, Option<Reason>),
    Trigger(CommandId, D::Command),
    Cancel(CommandId),
    Status(CommandId, Status),
    Fact(D::Fact),
    Trace(Live<D>),
}

/// Between the link's thread and the fleet's.
struct Mailbox<D: Domain> {
    tasks: Vec<D::Task>,
    seen: VecDeque<Seen<D>>,
    stop: bool,
    /// The link's counts: sessions the engine restarted, losses, dials, frames authenticated.
    restarts: u32,
    losses: u32,
    dials: u32,
    auth: Option<AuthCounters>,
}

type Mail<D> = Arc<Mutex<Mailbox<D>>>;

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// What a remote controller's link counted so far.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinkCounts {
    /// Times the engine started a new session.
    pub restarts: u32,
    /// Times the engine was lost under the liveness bound.
    pub losses: u32,
    /// Times the place was opened.
    pub dials: u32,
    /// With a MAC key: the engine's frames taken, and those dropped as forged (a wrong MAC:
    /// another key, none, damage) or replayed. None of the dropped reached the endpoint.
    pub auth: Option<AuthCounters>,
}

impl fmt::Display for LinkCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "dials {}, restarts {}, losses {}",
            self.dials, self.restarts, self.losses
        )?;
        if let Some(a) = self.auth {
            write!(
                f,
                ", frames authentic {}, forged {}, replayed {}",
                a.authentic, a.forged, a.replayed
            )?;
        }
        Ok(())
    }
}

/// A controller over a link: the handle the fleet's thread turns; the link itself is served
/// on a thread of its own, or, on a CAN bus, the thread of its adapter's links (see the
/// [module](self)). Dropping it ends the run on the link (the engine is told, as a host ends a
/// board's run); the last handle of a thread ends it.
pub struct Remote<D: Domain> {
    mail: Mail<D>,
    thread: Arc<Mutex<Option<JoinHandle<()>>>>,
}

impl<D: Domain> Drop for Remote<D> {
    fn drop(&mut self) {
        lock(&self.mail).stop = true;
        if Arc::strong_count(&self.thread) == 1 {
            if let Some(t) = lock(&self.thread).take() {
                let _ = t.join();
            }
        }
    }
}

impl<D: Domain> Remote<D> {
    /// What its link counted so far.
    pub fn counts(&self) -> LinkCounts {
        let m = lock(&self.mail);
        LinkCounts {
            restarts: m.restarts,
            losses: m.losses,
            dials: m.dials,
            auth: m.auth,
        }
    }

    /// Reads what its link counted, from another thread, after the handle is given away.
    pub fn watch(&self) -> impl Fn() -> LinkCounts + Send + 'static
    where
        D: 'static,
        D::Task: Send,
        D::Command: Send,
        D::Fact: Send,
    {
        let mail = self.mail.clone();
        move || {
            let m = lock(&mail);
            LinkCounts {
                restarts: m.restarts,
                losses: m.losses,
                dials: m.dials,
                auth: m.auth,
            }
        }
    }
}

/// Links served by one thread: the CAN place they share (none for a stream place's link), and
/// each link with its controller's place in the command line's order.
type Group = (Option<String>, Vec<(usize, Redial)>);

/// The remote controllers `specs`, each serving `world` and telling its engine `known`; the
/// controllers on one CAN place share one adapter and one thread. A place that cannot be
/// opened yet is dialled again while the gateway serves; what each first attempt met is in the
/// second list.
pub fn open<D, W>(
    specs: &[Spec],
    world: &W,
    known: &[D::Fact],
    options: Options,
) -> Result<(Vec<Remote<D>>, Vec<String>), String>
where
    D: WireDomain + 'static,
    W: World<D> + Clone + Send + 'static,
    D::Task: Send,
    D::Command: Send,
    D::Fact: Send,
{
    // Each group is served by one thread: a stream place alone, a CAN place's links together
    // (one adapter: its reads wait for a byte with it locked, so one thread takes them in turn).
    let mut groups: Vec<Group> = Vec::new();
    let mut adapters: HashMap<String, (Shared<AnyCan>, Closed)> = HashMap::new();
    let mut nodes: HashMap<(String, u8), &str> = HashMap::new();
    let mut keys: HashMap<&std::path::Path, &str> = HashMap::new();
    let mut notes = Vec::new();
    for (k, s) in specs.iter().enumerate() {
        if let Some(key) = &s.key {
            // One freshness file a key file: two links under one would spend the same values.
            if let Some(other) = keys.insert(&key.file, &s.name) {
                return Err(format!(
                    "{} and {other} share the key file {}: each link has a key of its own",
                    s.name,
                    key.file.display()
                ));
            }
        }
        if s.place.is_can() {
            let at = s.place.to_string();
            if let Some(other) = nodes.insert((at.clone(), s.node), &s.name) {
                return Err(format!(
                    "{} and {other} are both node {} of {at}",
                    s.name, s.node
                ));
            }
            if !adapters.contains_key(&at) {
                let opened = open_bus(&s.place, &options).map_err(|e| format!("{s}: {e}"))?;
                adapters.insert(at.clone(), opened);
                groups.push((Some(at.clone()), Vec::new()));
            }
            let (shared, closed) = &adapters[&at];
            let seal = s
                .key
                .as_ref()
                .map(|k| Seal::open(k, rae_core::wire::can::host_node(s.node), s.node))
                .transpose()
                .map_err(|e| format!("{s}: {e}"))?;
            let redial = Redial::bus(shared, s.node, closed.clone(), seal);
            if let Some((_, g)) = groups.iter_mut().find(|(a, _)| a.as_ref() == Some(&at)) {
                g.push((k, redial));
            }
        } else {
            let seal = s
                .key
                .as_ref()
                .map(|k| Seal::open(k, PLATFORM_ID, ENGINE_ID))
                .transpose()
                .map_err(|e| format!("{s}: {e}"))?;
            let (r, why) = Redial::place(s.place.clone(), options, seal);
            if let Some(why) = why {
                notes.push(format!("{s}: {why}; dialling again every {REDIAL:?}"));
            }
            groups.push((None, vec![(k, r)]));
        }
    }
    let mut remotes: Vec<Option<Remote<D>>> = specs.iter().map(|_| None).collect();
    for (_, group) in groups {
        let (order, links): (Vec<usize>, Vec<Redial>) = group.into_iter().unzip();
        let served = links
            .into_iter()
            .map(|r| (r, Served::new(world.clone(), known)));
        for (k, r) in order.into_iter().zip(start(served.collect())) {
            remotes[k] = Some(r);
        }
    }
    Ok((remotes.into_iter().flatten().collect(), notes))
}

/// Opens the CAN place `place` as one adapter for its links. An SLCAN adapter over TCP is read
/// without waiting (a socket set non-blocking): `bus::open`'s port waits a millisecond for a
/// byte at every read that finds none, and one thread polling several links in turn would
/// spend its tick waiting (measured in `tests/can.rs`, 4 links: a tick every 0.06 to 4.6 s
/// instead of 10 ms; `docs/gateway.md`).
fn open_bus(place: &Where, options: &Options) -> std::io::Result<(Shared<AnyCan>, Closed)> {
    use embedded_io::Write as _;
    let Where::Slcan(Bytes::Tcp(addr)) = place else {
        return bus::open(place, options);
    };
    let socket = rae_host::connect::connect(addr, options.patience)?;
    let mut port = port::Port::new(socket.try_clone()?).bell_ends_line();
    // Close the channel (open from a run before), set the bit rate, open it: SLCAN's lines.
    let code = port::BITRATES
        .iter()
        .position(|b| *b == options.bitrate)
        .ok_or_else(|| {
            std::io::Error::other(format!("SLCAN has no bit rate {}", options.bitrate))
        })?;
    port.write_all(format!("C\rS{code}\rO\r").as_bytes())
        .map_err(|e| std::io::Error::other(format!("SLCAN adapter: {e:?}")))?;
    socket.set_nonblocking(true)?;
    let closed = port.closed();
    let slcan = rae_core::wire::slcan::Slcan::plain(port);
    Ok((Shared::new(AnyCan::new(slcan)), closed))
}

/// Serves each platform over its link, all of them on one thread of their own.
pub(crate) fn start<D, P>(links: Vec<(Redial, P)>) -> Vec<Remote<D>>
where
    D: WireDomain + 'static,
    P: Serving<D> + 'static,
    D::Task: Send,
    D::Command: Send,
    D::Fact: Send,
{
    let mut ends = Vec::new();
    let mut mails = Vec::new();
    for (redial, platform) in links {
        let mail: Mail<D> = Arc::new(Mutex::new(Mailbox {
            tasks: Vec::new(),
            seen: VecDeque::new(),
            stop: false,
            restarts: 0,
            losses: 0,
            dials: redial.dials(),
            auth: redial.auth(),
        }));
        let reporting = Reporting {
            inner: platform,
            ended: Vec::new(),
        };
        ends.push((
            Endpoint::new(redial, reporting).with_session(fresh_session()),
            mail.clone(),
        ));
        mails.push(mail);
    }
    let thread = std::thread::Builder::new()
        .name("links".into())
        .spawn(move || serve(ends))
        .expect("a thread for the links");
    let thread = Arc::new(Mutex::new(Some(thread)));
    mails
        .into_iter()
        .map(|mail| Remote {
            mail,
            thread: thread.clone(),
        })
        .collect()
}

/// The platform's end of one link, as its thread runs it.
type LinkEnd<D, P> = Endpoint<D, Redial, Reporting<D, P>>;

/// The links' loop: a tick every [`FREE_TICK`], the links read in between, each until told to
/// stop (then the engine is told the run is over).
fn serve<D: WireDomain, P: Serving<D>>(mut links: Vec<(LinkEnd<D, P>, Mail<D>)>) {
    while !links.is_empty() {
        let mut seen: Vec<Vec<Seen<D>>> = Vec::new();
        links.retain_mut(|(end, mail)| {
            let (tasks, stop) = {
                let mut m = lock(mail);
                (std::mem::take(&mut m.tasks), m.stop)
            };
            if stop {
                let _ = end.end();
            }
            for t in tasks {
                end.platform().inner.give(t);
            }
            !stop
        });
        for (end, _) in &mut links {
            let mut s = Vec::new();
            end.transport().redial();
            let _ = end.forward_with(|input| match input {
                Input::Status(id, status) => s.push(Seen::Status(*id, *status)),
                Input::Fact(f) => s.push(Seen::Fact(f.clone())),
                _ => {}
            });
            seen.push(s);
        }
        let due = Instant::now() + FREE_TICK;
        while Instant::now() < due {
            let mut quiet = true;
            for ((end, _), s) in links.iter_mut().zip(&mut seen) {
                // A bounded turn for each link, so that one busy link neither starves the
                // others nor keeps its own tick from coming.
                for _ in 0..EVENTS {
                    let Some(event) = end.receive() else {
                        break;
                    };
                    quiet = false;
                    match event {
                        End::Trigger { id, command } => s.push(Seen::Trigger(id, command)),
                        End::Cancel { id } => s.push(Seen::Cancel(id)),
                        End::Other(Message::Trace(live)) => s.push(Seen::Trace(live)),
                        _ => {}
                    }
                }
            }
            if quiet {
                // A stream's read waits a moment for a byte; a CAN node's does not.
                std::thread::sleep(Duration::from_micros(500));
            }
        }
        for ((end, mail), mut s) in links.iter_mut().zip(seen) {
            let _ = end.tick(2);
            end.platform().inner.tick();
            let ended = std::mem::take(&mut end.platform().ended);
            s.extend(ended.into_iter().map(|(t, o, w)| Seen::Ended(t, o, w)));
            let dials = end.transport().dials();
            let mut m = lock(mail);
            m.seen.extend(s);
            (m.restarts, m.losses, m.dials) = (end.restarts(), end.losses(), dials);
            m.auth = end.transport().auth();
        }
    }
}

impl<D> Controller<D> for Remote<D>
where
    D: WireDomain,
    D::Task: Send,
    D::Command: Send,
    D::Fact: Send,
{
    fn give(&mut self, task: D::Task) {
        lock(&self.mail).tasks.push(task);
    }

    /// Only what the link's thread saw is work here: the link itself turns on its own.
    fn busy(&mut self, _open: bool) -> bool {
        !lock(&self.mail).seen.is_empty()
    }

    fn turn(
        &mut self,
        robot: usize,
        wants: &Wants,
        out: &UnboundedSender<Out<D>>,
        ended: &mut dyn FnMut(D::Task, Outcome, Option<Reason>),
    ) {
        let seen = std::mem::take(&mut lock(&self.mail).seen);
        let on = |s| wants.get(robot, s);
        for s in seen {
            let _ = match s {
                Seen::Ended(t, o, w) => {
                    ended(t, o, w);
                    Ok(())
                }
                Seen::Trigger(id, command) if on(Stream::Commands) => {
                    out.send(Out::Command { robot, id, command })
                }
                Seen::Cancel(id) if on(Stream::Commands) => out.send(Out::Cancel { robot, id }),
                Seen::Status(id, status) if on(Stream::Statuses) => {
                    out.send(Out::Status { robot, id, status })
                }
                Seen::Fact(fact) if on(Stream::Facts) => out.send(Out::Fact { robot, fact }),
                Seen::Trace(live) if on(Stream::Trace) => {
                    // The board sends the live trace only: its line is the event as it came.
                    let line = format!("{:?}", live.event);
                    let mut buf = [0u8; MAX_MESSAGE];
                    let bytes = match Message::Trace(live).encode(&mut buf) {
                        Ok(n) => buf.get(..n).unwrap_or(&[]),
                        Err(_) => &[],
                    };
                    let mut live = vec![bytes.len() as u8];
                    live.extend_from_slice(bytes);
                    out.send(Out::Trace { robot, line, live })
                }
                _ => Ok(()),
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use domains::fetch::sim::SCENARIOS;
    use domains::fetch::Domain as Fetch;
    use rae_core::wire::link::Link;
    use rae_host::connect::bus::{controller_end, VirtualBus};
    use rae_host::remote::WallClock;
    use rae_host::run::HostRae;
    use rae_host::scenario::file::Lexicon;

    /// The MAC key of node `n` in the bus test: nodes 2 and 4 have one each, 1 and 3 none.
    fn node_key(n: u8) -> Option<Key> {
        n.is_multiple_of(2).then_some([n; 16])
    }

    /// Engines `nodes` on `bus`, free-running on one thread for `secs` seconds, each under its
    /// [`node_key`] (the engine's node and its host's in the MAC, as the gateway's CAN links).
    fn engines(bus: &VirtualBus, nodes: &[u8], secs: u64) -> JoinHandle<()> {
        let mut links: Vec<_> = nodes
            .iter()
            .map(|&n| {
                let end = controller_end(bus, n);
                let wire = match node_key(n) {
                    Some(key) => {
                        let host = rae_core::wire::can::host_node(n);
                        Any::new(Authenticated::new(end, key, n, host, Freshness::default()))
                    }
                    None => Any::new(end),
                };
                let link: Link<Fetch, _, 32> = Link::new(wire)
                    .with_session(30 + u16::from(n))
                    .with_silence(100);
                let engine = HostRae::<Fetch>::with_default_timeout(Default::default(), 50);
                (link, engine, WallClock::new())
            })
            .collect();
        std::thread::spawn(move || {
            let end = Instant::now() + Duration::from_secs(secs);
            for (link, ..) in &mut links {
                let _ = link.hello();
            }
            while Instant::now() < end {
                for (link, engine, clock) in &mut links {
                    link.pump();
                    if rae_core::wire::free::Clock::tick(clock) {
                        engine.step(link, &mut ());
                        link.tick();
                    }
                }
                std::thread::sleep(Duration::from_micros(300));
            }
        })
    }

    #[test]
    fn four_engines_on_one_bus_two_under_keys_each_end_their_task_once_through_one_adapter() {
        let s = SCENARIOS
            .iter()
            .find(|s| s.name == "known-position")
            .unwrap();
        let bus = VirtualBus::new();
        let shared = Shared::new(AnyCan::new(bus.attach_all()));
        let nodes = [1, 2, 3, 4];
        let _engines = engines(&bus, &nodes, 20);
        let links = nodes
            .iter()
            .map(|&n| {
                let host = rae_core::wire::can::host_node(n);
                let seal = node_key(n).map(|k| Seal::new(k, host, n));
                (
                    Redial::bus(&shared, n, Closed::default(), seal),
                    Served::new(s.world(), s.known),
                )
            })
            .collect();
        let mut remotes = start::<Fetch, _>(links);
        let task = Lexicon::<Fetch>::new()
            .task("fetch", "fetch(r1, c1)")
            .unwrap();
        for r in &mut remotes {
            r.give(task);
        }
        let (tx, _rx) = tokio::sync::mpsc::unbounded_channel();
        let wants = Wants::new(4);
        let mut ends = vec![Vec::new(); 4];
        let deadline = Instant::now() + Duration::from_secs(15);
        while ends.iter().any(Vec::is_empty) && Instant::now() < deadline {
            for (k, r) in remotes.iter_mut().enumerate() {
                r.turn(k, &wants, &tx, &mut |t, o, w| ends[k].push((t, o, w)));
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        for (k, e) in ends.iter().enumerate() {
            assert_eq!(e, &[(task, Outcome::Accomplished, None)], "node {}", k + 1);
        }
        assert!(remotes.iter().all(|r| r.counts().losses == 0));
        // The keyed links took their engines' frames, every one authentic.
        for (r, n) in remotes.iter().zip(nodes) {
            let auth = r.counts().auth;
            match node_key(n) {
                Some(_) => assert!(
                    auth.is_some_and(|a| a.authentic > 0 && a.forged == 0 && a.replayed == 0),
                    "node {n}: {auth:?}"
                ),
                None => assert_eq!(auth, None, "node {n}"),
            }
        }
    }

    #[test]
    fn a_links_freshness_file_resumes_its_sending_past_every_value_sent_before() {
        let dir = std::env::temp_dir().join(format!("rae-gateway-fresh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let key = LinkKey {
            file: dir.join("arm.key"),
            key: [7; 16],
        };
        let _ = std::fs::remove_file(Store::path(&key));
        // None yet: from zero, the first values reserved at once.
        let (fresh, mut store) = Store::open(&key).unwrap();
        assert_eq!(fresh, Freshness::default());
        let on_disk = || parse_fresh(&std::fs::read_to_string(Store::path(&key)).unwrap());
        assert_eq!(on_disk().unwrap().sent, STEP);
        // Sending on: the file is kept ahead of every value sent.
        let mut last = Freshness::default();
        for sent in 1..=5 * STEP {
            last = Freshness {
                sent,
                accepted: sent / 2,
            };
            store.keep(last);
            assert!(on_disk().unwrap().sent > sent, "{sent}");
        }
        let (resumed, _) = Store::open(&key).unwrap();
        assert!(resumed.sent > last.sent && resumed.sent <= last.sent + STEP);
        assert!(resumed.accepted <= last.accepted && resumed.accepted + STEP >= last.accepted);
        std::fs::write(Store::path(&key), "sent 12 taken 3\n").unwrap();
        assert!(Store::open(&key)
            .unwrap_err()
            .contains("not `sent N accepted N`"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_key_comes_from_a_file_of_its_owner_only_and_is_never_printed() {
        use std::os::unix::fs::PermissionsExt;
        let dir = std::env::temp_dir().join(format!("rae-gateway-key-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("arm.key");
        let write = |text: &str, mode: u32| {
            std::fs::write(&file, text).unwrap();
            std::fs::set_permissions(&file, std::fs::Permissions::from_mode(mode)).unwrap();
        };
        let spec = format!("arm=tcp:127.0.0.1:7001,key={}", file.display());
        write("000102030405060708090a0b0c0d0e0f\n", 0o600);
        let s: Spec = spec.parse().unwrap();
        let key = s.key.as_ref().unwrap();
        assert_eq!(key.key, core::array::from_fn(|k| k as u8));
        assert_eq!(s.to_string(), spec);
        assert!(!format!("{s:?}").contains("0a0b"), "{s:?}");
        for (text, mode, why) in [
            ("000102030405060708090a0b0c0d0e0f", 0o644, "read by others"),
            ("000102030405060708090a0b0c0d0e", 0o600, "32 hex digits"),
            ("000102030405060708090a0b0c0d0e0g", 0o600, "32 hex digits"),
        ] {
            write(text, mode);
            let e = spec.parse::<Spec>().unwrap_err();
            assert!(e.contains(why), "{text} {mode:o}: {e}");
        }
        let e = "arm=tcp:127.0.0.1:7001,secret=x"
            .parse::<Spec>()
            .unwrap_err();
        assert!(e.contains("key=FILE"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_controller_reads_as_a_name_a_place_and_a_node() {
        let s: Spec = "arm=tcp:127.0.0.1:7001".parse().unwrap();
        assert_eq!(s.name, "arm");
        assert_eq!(s.place, "tcp:127.0.0.1:7001".parse().unwrap());
        let s: Spec = "gripper=slcan:tcp:127.0.0.1:9#3".parse().unwrap();
        assert_eq!(
            (s.node, s.to_string().as_str()),
            (3, "gripper=slcan:tcp:127.0.0.1:9#3")
        );
        for (bad, why) in [
            ("tcp:127.0.0.1:7001", "NAME=PLACE"),
            ("a/b=tcp:127.0.0.1:1", "not a robot's name"),
            ("arm=tcp:127.0.0.1:7001#2", "only a CAN bus"),
            ("arm=slcan:/dev/ttyACM0#0", "node is a number"),
            ("arm=usb:x", "not a kind of place"),
        ] {
            let e = bad.parse::<Spec>().unwrap_err();
            assert!(e.contains(why), "{bad}: {e}");
        }
    }
}
