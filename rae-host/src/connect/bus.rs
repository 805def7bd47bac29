//! Several controllers behind one host on one CAN bus: each controller's link is a pair of
//! nodes (controller `n`, the host's end [`host_node`]`(n)`: `rae_core::wire::can`'s layout),
//! each with its own session, and every link of the host shares one CAN controller.
//!
//! - [`Shared`] shares one `embedded-can` controller (an SLCAN adapter, a SocketCAN socket, a
//!   [`VirtualBus`] node) among the host's links: [`Shared::port`] gives each link a controller
//!   of its own that takes only the frames its [`Filter`] accepts, as a controller's hardware
//!   acceptance filter would, so one link's traffic is never read, counted nor queued by
//!   another's. Frames are read from the shared controller by whichever port asks first and
//!   handed to the port whose filter takes them; each port queues at most [`QUEUED`] (the
//!   excess is dropped and counted: the link resends what matters).
//! - [`VirtualBus`] is an in-process CAN bus of any number of nodes for tests and simulations:
//!   every frame a node transmits reaches every other node whose filter takes it, in the order
//!   sent, with optional seeded faults (a frame lost or delivered twice at one receiver, as a
//!   receiver's overrun or the bus's known double delivery after an error at a frame's end).
//! - [`host_end`] and [`controller_end`] build the two `CanBus` transports of controller `n`'s
//!   link; the host runs an `Endpoint` over each [`host_end`], one per controller, as it runs
//!   one today. Over serial there is nothing to share: one serial transport per controller.
//! - [`open`] opens a CAN place of the command line (`slcan:/dev/ttyACM0`, `slcan:tcp:HOST:PORT`,
//!   `socketcan:can0`) as one [`Shared`] adapter of one type whatever the place ([`AnyCan`]),
//!   for [`host_end`] to serve each controller over. A read of a real adapter waits a moment
//!   for a frame (`port::READ_WAIT`) with the adapter locked, so links on several threads take
//!   turns at it.
//!
//! ```
//! use rae_host::connect::bus::{controller_end, host_end, Shared, VirtualBus};
//! let bus = VirtualBus::new();
//! let adapter = Shared::new(bus.attach_all());
//! // Controllers 1..=4: the host's ends over the one adapter, each controller on the bus.
//! let hosts: Vec<_> = (1..=4).map(|n| host_end(&adapter, n)).collect();
//! let controllers: Vec<_> = (1..=4).map(|n| controller_end(&bus, n)).collect();
//! # let _ = (hosts, controllers);
//! ```
//!
//! Each port, node and bus is `Send` (the state behind an `Arc<Mutex<_>>`), so the links may run
//! on one thread or several.

use super::place::Where;
use super::port::{Closed, Options};
use embedded_can::{ErrorKind, Frame, Id};
use rae_core::wire::can::{host_node, split, CanBus, CanFrame, MAX_NODE};
use std::collections::VecDeque;
use std::io;
use std::sync::{Arc, Mutex, MutexGuard};

pub use rae_core::wire::can::MAX_CONTROLLER;

/// The most frames a port or a virtual node queues; past it a frame is dropped and counted.
pub const QUEUED: usize = 256;

/// The most frames one read of a port takes from the shared controller to hand out, so one
/// link's read is bounded however busy the bus is.
pub const READ: usize = 64;

/// Which frames a port or a node takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Filter {
    /// Every frame.
    All,
    /// The frames sent by this node (the identifier's node field, whatever its kind or shape).
    From(u8),
}

impl Filter {
    /// Whether a frame with identifier `id` passes.
    pub fn accepts(self, id: Id) -> bool {
        match self {
            Filter::All => true,
            Filter::From(node) => split(id).is_some_and(|(_, from)| from == node),
        }
    }
}

/// Locks `m`; a lock poisoned by another thread's panic is taken as it is (the queues stay
/// consistent: each change is one push or pop).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// A bounded queue of frames that counts what it had no room for.
struct Queue<F> {
    filter: Filter,
    frames: VecDeque<F>,
    overrun: u64,
}

impl<F> Queue<F> {
    fn new(filter: Filter) -> Self {
        Queue {
            filter,
            frames: VecDeque::new(),
            overrun: 0,
        }
    }

    fn push(&mut self, frame: F) {
        if self.frames.len() < QUEUED {
            self.frames.push_back(frame);
        } else {
            self.overrun += 1;
        }
    }
}

/// One CAN controller shared by several links (see the [module](self)).
pub struct Shared<C: embedded_can::nb::Can> {
    inner: Arc<Mutex<SharedState<C>>>,
}

impl<C: embedded_can::nb::Can> Clone for Shared<C> {
    fn clone(&self) -> Self {
        Shared {
            inner: Arc::clone(&self.inner),
        }
    }
}

struct SharedState<C: embedded_can::nb::Can> {
    can: C,
    /// Each port's queue; `None` once the port is dropped.
    ports: Vec<Option<Queue<C::Frame>>>,
    /// Frames no port's filter took.
    unclaimed: u64,
}

impl<C: embedded_can::nb::Can> Shared<C> {
    /// Shares `can`.
    pub fn new(can: C) -> Self {
        Shared {
            inner: Arc::new(Mutex::new(SharedState {
                can,
                ports: Vec::new(),
                unclaimed: 0,
            })),
        }
    }

    /// A controller of its own for one link: it transmits on the shared controller and takes
    /// the frames `filter` accepts.
    pub fn port(&self, filter: Filter) -> Port<C> {
        let mut s = lock(&self.inner);
        let index = s.ports.len();
        s.ports.push(Some(Queue::new(filter)));
        Port {
            shared: self.clone(),
            index,
        }
    }

    /// Frames read that no port took (a controller not served, a stranger).
    pub fn unclaimed(&self) -> u64 {
        lock(&self.inner).unclaimed
    }

    /// Runs `f` on the shared controller (to configure it, or to read its own counters).
    pub fn with<R>(&self, f: impl FnOnce(&mut C) -> R) -> R {
        f(&mut lock(&self.inner).can)
    }
}

/// One link's controller over a [`Shared`] one.
pub struct Port<C: embedded_can::nb::Can> {
    shared: Shared<C>,
    index: usize,
}

impl<C: embedded_can::nb::Can> Port<C> {
    /// Frames this port had no room for.
    pub fn overrun(&self) -> u64 {
        let s = lock(&self.shared.inner);
        s.ports[self.index].as_ref().map_or(0, |q| q.overrun)
    }
}

impl<C: embedded_can::nb::Can> Drop for Port<C> {
    fn drop(&mut self) {
        lock(&self.shared.inner).ports[self.index] = None;
    }
}

impl<C: embedded_can::nb::Can> embedded_can::nb::Can for Port<C> {
    type Frame = C::Frame;
    type Error = C::Error;

    fn transmit(&mut self, frame: &C::Frame) -> nb::Result<Option<C::Frame>, C::Error> {
        lock(&self.shared.inner).can.transmit(frame)
    }

    fn receive(&mut self) -> nb::Result<C::Frame, C::Error> {
        let mut guard = lock(&self.shared.inner);
        let s = &mut *guard;
        let mine = |s: &mut SharedState<C>| s.ports[self.index].as_mut()?.frames.pop_front();
        if let Some(f) = mine(s) {
            return Ok(f);
        }
        for _ in 0..READ {
            let frame = match s.can.receive() {
                Ok(f) => f,
                Err(nb::Error::WouldBlock) => break,
                Err(e) => return Err(e),
            };
            let id = frame.id();
            match s.ports.iter_mut().flatten().find(|q| q.filter.accepts(id)) {
                Some(q) => q.push(frame),
                None => s.unclaimed += 1,
            }
        }
        mine(s).ok_or(nb::Error::WouldBlock)
    }
}

/// Seeded faults of a [`VirtualBus`], at each receiver of each frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Faults {
    /// The chance a receiver misses a frame.
    pub lose: f64,
    /// The chance a receiver gets a frame twice.
    pub twice: f64,
    /// The seed.
    pub seed: u64,
}

/// An in-process CAN bus of any number of nodes (see the [module](self)).
#[derive(Clone, Default)]
pub struct VirtualBus {
    inner: Arc<Mutex<BusState>>,
}

#[derive(Default)]
struct BusState {
    /// Each node's queue; `None` once the node is dropped.
    nodes: Vec<Option<Queue<CanFrame>>>,
    faults: Option<Faults>,
    rng: u64,
    stats: BusStats,
}

/// What a [`VirtualBus`] carried.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BusStats {
    /// Frames transmitted.
    pub sent: u64,
    /// Of them, frames with an extended identifier (a session's, or segments).
    pub extended: u64,
    /// Frames lost at a receiver by [`Faults::lose`].
    pub lost: u64,
    /// Frames delivered twice by [`Faults::twice`].
    pub doubled: u64,
    /// Frames a node had no room for.
    pub overrun: u64,
}

impl VirtualBus {
    /// A bus without faults.
    pub fn new() -> Self {
        Self::default()
    }

    /// A bus with `faults`.
    pub fn with_faults(faults: Faults) -> Self {
        let bus = Self::default();
        {
            let mut s = lock(&bus.inner);
            s.faults = Some(faults);
            // Xorshift must not start at 0.
            s.rng = faults.seed | 1;
        }
        bus
    }

    /// A node that takes the frames `filter` accepts (its acceptance filter).
    pub fn attach(&self, filter: Filter) -> BusNode {
        let mut s = lock(&self.inner);
        let index = s.nodes.len();
        s.nodes.push(Some(Queue::new(filter)));
        BusNode {
            bus: self.clone(),
            index,
        }
    }

    /// A node that takes every frame: a host's adapter, to share with [`Shared`].
    pub fn attach_all(&self) -> BusNode {
        self.attach(Filter::All)
    }

    /// What the bus carried so far.
    pub fn stats(&self) -> BusStats {
        lock(&self.inner).stats
    }
}

impl BusState {
    /// Whether a draw at chance `p` comes up.
    fn chance(&mut self, p: f64) -> bool {
        if p <= 0.0 {
            return false;
        }
        self.rng ^= self.rng << 13;
        self.rng ^= self.rng >> 7;
        self.rng ^= self.rng << 17;
        (self.rng >> 11) as f64 / (1u64 << 53) as f64 <= p
    }
}

/// One node of a [`VirtualBus`]; dropping it takes it off the bus (a controller's restart
/// drops its node and attaches a new one, with nothing queued).
pub struct BusNode {
    bus: VirtualBus,
    index: usize,
}

impl Drop for BusNode {
    fn drop(&mut self) {
        lock(&self.bus.inner).nodes[self.index] = None;
    }
}

impl embedded_can::nb::Can for BusNode {
    type Frame = CanFrame;
    type Error = embedded_can::ErrorKind;

    fn transmit(&mut self, frame: &CanFrame) -> nb::Result<Option<CanFrame>, Self::Error> {
        let mut guard = lock(&self.bus.inner);
        let s = &mut *guard;
        s.stats.sent += 1;
        s.stats.extended += frame.is_extended() as u64;
        let faults = s.faults;
        for k in 0..s.nodes.len() {
            let takes = match &s.nodes[k] {
                Some(q) => k != self.index && q.filter.accepts(frame.id()),
                None => false,
            };
            if !takes {
                continue;
            }
            let copies = match faults {
                Some(f) if s.chance(f.lose) => 0,
                Some(f) if s.chance(f.twice) => 2,
                _ => 1,
            };
            s.stats.lost += (copies == 0) as u64;
            s.stats.doubled += (copies == 2) as u64;
            for _ in 0..copies {
                if let Some(q) = s.nodes[k].as_mut() {
                    let before = q.overrun;
                    q.push(*frame);
                    s.stats.overrun += q.overrun - before;
                }
            }
        }
        Ok(None)
    }

    fn receive(&mut self) -> nb::Result<CanFrame, Self::Error> {
        lock(&self.bus.inner).nodes[self.index]
            .as_mut()
            .and_then(|q| q.frames.pop_front())
            .ok_or(nb::Error::WouldBlock)
    }
}

/// The host's end of controller `controller`'s link (1..=[`MAX_CONTROLLER`]) over `shared`: node
/// [`host_node`]`(controller)`, taking only the controller's frames.
pub fn host_end<C: embedded_can::nb::Can>(shared: &Shared<C>, controller: u8) -> CanBus<Port<C>> {
    CanBus::new(shared.port(Filter::From(controller)), host_node(controller))
        .only_from(&[controller])
}

/// Controller `controller`'s end of its link on `bus`: node `controller`, its filter taking only
/// its host end's frames, as a controller's acceptance filter is set.
pub fn controller_end(bus: &VirtualBus, controller: u8) -> CanBus<BusNode> {
    let host = host_node(controller);
    CanBus::new(bus.attach(Filter::From(host)), controller).only_from(&[host])
}

// The pairing must leave every controller's node and its host end's on the bus.
const _: () = assert!(host_node(MAX_CONTROLLER) <= MAX_NODE);

/// Any `embedded-can` controller, its frames converted to rae-core's: what [`open`] gives for
/// every kind of adapter, so a host's links have one type whatever carries them.
pub struct AnyCan(Box<dyn embedded_can::nb::Can<Frame = CanFrame, Error = ErrorKind> + Send>);

impl AnyCan {
    /// `can`, behind one type.
    pub fn new<C>(can: C) -> Self
    where
        C: embedded_can::nb::Can + Send + 'static,
    {
        AnyCan(Box::new(Converted(can)))
    }
}

impl embedded_can::nb::Can for AnyCan {
    type Frame = CanFrame;
    type Error = ErrorKind;

    fn transmit(&mut self, frame: &CanFrame) -> nb::Result<Option<CanFrame>, ErrorKind> {
        self.0.transmit(frame)
    }

    fn receive(&mut self) -> nb::Result<CanFrame, ErrorKind> {
        self.0.receive()
    }
}

/// A controller whose frames and errors are converted to rae-core's.
struct Converted<C>(C);

/// `frame` as a frame of type `G`; `None` for one it cannot hold (a remote frame).
fn convert<F: Frame, G: Frame>(frame: &F) -> Option<G> {
    G::new(frame.id(), frame.data())
}

impl<C: embedded_can::nb::Can> embedded_can::nb::Can for Converted<C> {
    type Frame = CanFrame;
    type Error = ErrorKind;

    fn transmit(&mut self, frame: &CanFrame) -> nb::Result<Option<CanFrame>, ErrorKind> {
        let theirs: C::Frame = convert(frame).ok_or(nb::Error::Other(ErrorKind::Other))?;
        match self.0.transmit(&theirs) {
            // A frame displaced from a mailbox is given back as ours.
            Ok(back) => Ok(back.and_then(|f| convert(&f))),
            Err(nb::Error::WouldBlock) => Err(nb::Error::WouldBlock),
            Err(nb::Error::Other(e)) => Err(nb::Error::Other(embedded_can::Error::kind(&e))),
        }
    }

    fn receive(&mut self) -> nb::Result<CanFrame, ErrorKind> {
        match self.0.receive() {
            Ok(f) => convert(&f).ok_or(nb::Error::Other(ErrorKind::Other)),
            Err(nb::Error::WouldBlock) => Err(nb::Error::WouldBlock),
            Err(nb::Error::Other(e)) => Err(nb::Error::Other(embedded_can::Error::kind(&e))),
        }
    }
}

/// Opens the CAN place `place` as one adapter for all of this host's links, and the flag set
/// when its far end goes (an SLCAN line's; a SocketCAN interface has none). A serial place
/// (`--tcp`, a plain device) is one controller's line, not a bus: an error.
pub fn open(place: &Where, options: &Options) -> io::Result<(Shared<AnyCan>, Closed)> {
    match place {
        Where::Slcan(stream) => {
            let mut port = super::port::open_stream(stream, options)?.bell_ends_line();
            super::port::open_adapter(&mut port, options.bitrate)?;
            let closed = port.closed();
            let slcan = rae_core::wire::slcan::Slcan::plain(port);
            Ok((Shared::new(AnyCan::new(slcan)), closed))
        }
        #[cfg(all(feature = "socketcan", target_os = "linux"))]
        Where::SocketCan(iface) => {
            let socket = super::socketcan::open(iface)?;
            Ok((Shared::new(AnyCan::new(socket)), Closed::default()))
        }
        #[cfg(not(all(feature = "socketcan", target_os = "linux")))]
        Where::SocketCan(iface) => Err(io::Error::other(format!(
            "socketcan:{iface}: this rae-host was built without the `socketcan` feature"
        ))),
        Where::Frames(_) => Err(io::Error::other(
            "a serial line carries one controller: open it with connect::port::open",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use embedded_can::nb::Can;
    use embedded_can::StandardId;

    fn frame(node: u8, kind: u8) -> CanFrame {
        let id = StandardId::new(u16::from(kind) << 7 | u16::from(node)).unwrap();
        CanFrame::new(id, &[kind]).unwrap()
    }

    #[test]
    fn each_port_takes_only_its_filters_frames_and_the_rest_is_counted() {
        let bus = VirtualBus::new();
        let mut sender = bus.attach(Filter::From(0));
        let adapter = Shared::new(bus.attach_all());
        let (mut one, mut two) = (adapter.port(Filter::From(1)), adapter.port(Filter::From(2)));
        for (node, kind) in [(1, 3), (2, 6), (3, 9), (1, 13), (2, 2)] {
            sender.transmit(&frame(node, kind)).unwrap();
        }
        // Port two reads first: it hands port one its frames on the way.
        assert_eq!(two.receive().unwrap(), frame(2, 6));
        assert_eq!(two.receive().unwrap(), frame(2, 2));
        assert!(matches!(two.receive(), Err(nb::Error::WouldBlock)));
        assert_eq!(one.receive().unwrap(), frame(1, 3));
        assert_eq!(one.receive().unwrap(), frame(1, 13));
        assert!(matches!(one.receive(), Err(nb::Error::WouldBlock)));
        assert_eq!(adapter.unclaimed(), 1, "node 3's frame is no port's");
        // The sender's filter takes node 0's frames only, and the bus never echoes a frame.
        assert!(matches!(sender.receive(), Err(nb::Error::WouldBlock)));
    }

    #[test]
    fn a_port_never_read_queues_a_bounded_number_of_frames() {
        let bus = VirtualBus::new();
        let mut sender = bus.attach(Filter::From(0));
        let adapter = Shared::new(bus.attach_all());
        let (idle, mut busy) = (adapter.port(Filter::From(1)), adapter.port(Filter::From(2)));
        for _ in 0..2 * QUEUED {
            sender.transmit(&frame(1, 4)).unwrap();
            sender.transmit(&frame(2, 4)).unwrap();
            while busy.receive().is_ok() {}
        }
        assert_eq!(idle.overrun(), QUEUED as u64);
        drop(idle);
        sender.transmit(&frame(1, 4)).unwrap();
        assert!(busy.receive().is_err());
        assert_eq!(adapter.unclaimed(), 1, "a dropped port takes nothing more");
    }

    #[test]
    fn a_faulty_bus_loses_and_doubles_at_the_rate_asked() {
        let bus = VirtualBus::with_faults(Faults {
            lose: 0.1,
            twice: 0.05,
            seed: 7,
        });
        let mut sender = bus.attach(Filter::From(0));
        let mut receiver = bus.attach(Filter::From(1));
        let mut got = 0;
        for _ in 0..10_000 {
            sender.transmit(&frame(1, 4)).unwrap();
            while receiver.receive().is_ok() {
                got += 1;
            }
        }
        let s = bus.stats();
        assert_eq!(got, 10_000 - s.lost + s.doubled);
        assert!((900..1100).contains(&s.lost), "{s:?}");
        assert!((350..600).contains(&s.doubled), "{s:?}");
    }
}
