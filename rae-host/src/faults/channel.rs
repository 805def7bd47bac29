//! A wire that misbehaves on purpose: the two directions between the engine's end and the
//! platform's end, each a queue of what was sent, with one kind of fault injected at a seeded
//! probability. The ends are a byte stream ([`ByteEnd`], for serial frames and SLCAN lines) or
//! a CAN controller ([`CanEnd`], for the loopback bus).
//!
//! What one send hands the channel is a *unit*: a whole serial frame or SLCAN line (the
//! transports write one frame per `write_all`), or one CAN frame. Byte faults are drawn per
//! byte, frame faults per unit, cuts and restarts per tick. On CAN a damaged frame never
//! arrives: the bus's own CRC catches the flip or the missing bit, and the channel does not
//! retransmit it, so the link's own recovery is what is tried.

use rae_core::wire::can::CanFrame;
use std::cell::RefCell;
use std::collections::VecDeque;
use std::hash::Hasher;
use std::rc::Rc;

/// A small seeded generator (SplitMix64): the same seed, the same faults.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A number in `0..n` (`n` > 0).
    pub fn below(&mut self, n: u32) -> u32 {
        (((self.next_u64() >> 32) * n as u64) >> 32) as u32
    }

    /// Whether an event of probability `p` happens.
    pub fn chance(&mut self, p: f64) -> bool {
        // 53 bits, as a float in [0, 1).
        ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64) < p
    }
}

/// The kinds of fault a channel injects.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Fault {
    /// Each byte is lost with probability p.
    Drop,
    /// Each byte has one of its bits flipped with probability p.
    Flip,
    /// Each frame arrives twice with probability p.
    Duplicate,
    /// Each frame is held back 1 to [`MAX_DELAY`] ticks with probability p, so later ones
    /// overtake it.
    Delay,
    /// Each tick, with probability p, both directions go dead for 1 to [`MAX_CUT`] ticks:
    /// whatever is sent meanwhile is lost.
    Cut,
    /// Each tick, with probability p, the platform's end restarts: its commands in flight,
    /// its half-read frames and what it knew of the engine are lost, and for 1 to
    /// [`MAX_BOOT`] ticks, while it boots, what is sent to it is lost too. It keeps its ledger
    /// of open tasks, as a host keeps its work list.
    Restart,
    /// Each tick, with probability p, the engine's end restarts (a reset: brown-out,
    /// watchdog, flash update): its agenda, its link and its half-read frames are lost, it
    /// boots for 1 to [`MAX_BOOT`] ticks, and comes back with its initial state under its
    /// next session number (a boot counter).
    EngineRestart,
    /// [`Fault::EngineRestart`], the engine coming back under the same session number (a
    /// board with no counter nor RNG).
    EngineRestartSame,
    /// Each tick, with probability p, both directions go dead for a while drawn between
    /// [`MIN_PARTITION`] and [`MAX_PARTITION`] ticks (log-uniform): half the liveness bound
    /// to fifty times it.
    Partition,
    /// [`Fault::Partition`] shorter than the liveness bound: [`MIN_PARTITION`] up to
    /// [`SHORT_PARTITION`] ticks (uniform), which should change no outcome.
    ShortPartition,
    /// The engine restarts once, early in the run; afterwards, each tick with probability p,
    /// a frame recorded before the restart (either way) arrives again, as from a buffer that
    /// held it, or a replay.
    Stale,
    /// Each tick, with probability p, a hello of another domain reaches each end (another
    /// controller on the bus, another program on the port).
    ForeignHello,
    /// Each tick, with probability p, a burst of [`FLOOD`] frames reaches the engine:
    /// heartbeats, acknowledgements of no session and damaged frames.
    Flood,
}

impl Fault {
    /// Every kind, in the order the campaign prints them.
    pub const ALL: [Fault; 13] = [
        Fault::Drop,
        Fault::Flip,
        Fault::Duplicate,
        Fault::Delay,
        Fault::Cut,
        Fault::Restart,
        Fault::EngineRestart,
        Fault::EngineRestartSame,
        Fault::Partition,
        Fault::ShortPartition,
        Fault::Stale,
        Fault::ForeignHello,
        Fault::Flood,
    ];

    /// Its name on the command line and in the table.
    pub fn name(self) -> &'static str {
        match self {
            Fault::Drop => "drop",
            Fault::Flip => "flip",
            Fault::Duplicate => "duplicate",
            Fault::Delay => "delay",
            Fault::Cut => "cut",
            Fault::Restart => "restart",
            Fault::EngineRestart => "engine-restart",
            Fault::EngineRestartSame => "engine-restart-same",
            Fault::Partition => "partition",
            Fault::ShortPartition => "short-partition",
            Fault::Stale => "stale",
            Fault::ForeignHello => "foreign-hello",
            Fault::Flood => "flood",
        }
    }
}

/// The longest a delayed frame is held back, in ticks.
pub const MAX_DELAY: u32 = 4;

/// The longest a cut lasts, in ticks.
pub const MAX_CUT: u32 = 10;

/// The longest a restarting end takes to boot, in ticks.
pub const MAX_BOOT: u32 = 3;

/// The shortest partition, in ticks: half the campaign's liveness bound.
pub const MIN_PARTITION: u32 = 50;

/// The longest partition, in ticks.
pub const MAX_PARTITION: u32 = 5_000;

/// The longest short partition: the liveness bound less the few ticks the ends take, after it,
/// to hear each other again (each answers on its next tick), and a few more for the peer's
/// window to move on.
pub const SHORT_PARTITION: u32 = super::harness::SILENCE - 10;

/// The frames of one flood.
pub const FLOOD: usize = 40;

/// The frames of each direction kept for [`Fault::Stale`] to replay.
const HISTORY: usize = 64;

/// What one send puts on the wire.
pub trait Unit: Clone {
    /// What the receiving end reads: a byte, or a whole CAN frame.
    type Piece;
    /// Per-byte faults on the unit; `None` when it is lost on the way.
    fn damage(self, fault: Fault, p: f64, rng: &mut Rng) -> Option<Self>;
    /// Hands the unit to the receiving end.
    fn deliver(self, rx: &mut VecDeque<Self::Piece>);
    /// A unit that is no frame of ours: random bytes, a frame of no known kind.
    fn junk(rng: &mut Rng) -> Self;
    /// Feeds what `piece` carries to `h`, for the explorer's fingerprint of a state.
    fn hash_piece(piece: &Self::Piece, h: &mut dyn Hasher);
    /// Feeds what the unit carries to `h`.
    fn hash_unit(&self, h: &mut dyn Hasher);
}

impl Unit for Vec<u8> {
    type Piece = u8;

    fn damage(mut self, fault: Fault, p: f64, rng: &mut Rng) -> Option<Self> {
        match fault {
            Fault::Drop => self.retain(|_| !rng.chance(p)),
            Fault::Flip => {
                for b in &mut self {
                    if rng.chance(p) {
                        *b ^= 1 << rng.below(8);
                    }
                }
            }
            _ => {}
        }
        Some(self)
    }

    fn deliver(self, rx: &mut VecDeque<u8>) {
        rx.extend(self);
    }

    fn junk(rng: &mut Rng) -> Self {
        let mut bytes: Vec<u8> = (0..1 + rng.below(12))
            .map(|_| 1 + rng.below(255) as u8)
            .collect();
        bytes.push(0);
        bytes
    }

    fn hash_piece(piece: &u8, h: &mut dyn Hasher) {
        h.write_u8(*piece);
    }

    fn hash_unit(&self, h: &mut dyn Hasher) {
        h.write(self);
    }
}

/// The bytes of a classic CAN frame besides its data, roughly: identifier, control, CRC; of a
/// standard frame (44 bits) and of an extended one (64 bits: what a session's frames are).
const CAN_OVERHEAD: [usize; 2] = [5, 8];

impl Unit for CanFrame {
    type Piece = CanFrame;

    fn damage(self, fault: Fault, p: f64, rng: &mut Rng) -> Option<Self> {
        use embedded_can::Frame;
        if matches!(fault, Fault::Drop | Fault::Flip) {
            // Any damaged byte costs the whole frame: the bus's CRC rejects it.
            for _ in 0..self.dlc() + CAN_OVERHEAD[self.is_extended() as usize] {
                if rng.chance(p) {
                    return None;
                }
            }
        }
        Some(self)
    }

    fn deliver(self, rx: &mut VecDeque<CanFrame>) {
        rx.push_back(self);
    }

    fn junk(rng: &mut Rng) -> Self {
        use embedded_can::{Frame, StandardId};
        // Kind 0 with 3 to 8 data bytes, from any node: a stranger's traffic on the bus, no
        // message of ours (kind 0 is the end of a run, which has 2: the session's key, which a
        // stranger's 2 bytes would match once in 65,536; every other kind is a message's).
        let id = StandardId::new(rng.below(0x80) as u16).unwrap_or(StandardId::ZERO);
        let data: Vec<u8> = (0..3 + rng.below(6))
            .map(|_| rng.below(256) as u8)
            .collect();
        CanFrame::new(id, &data).expect("at most 8 bytes")
    }

    fn hash_piece(piece: &CanFrame, h: &mut dyn Hasher) {
        use embedded_can::{Frame, Id};
        match piece.id() {
            Id::Standard(s) => h.write_u32(s.as_raw() as u32),
            Id::Extended(e) => h.write_u32(e.as_raw() | 1 << 31),
        }
        h.write(piece.data());
    }

    fn hash_unit(&self, h: &mut dyn Hasher) {
        Self::hash_piece(self, h);
    }
}

/// Which end of the wire.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// The engine's end, the `Link`.
    Engine,
    /// The platform's end, the `Endpoint` and its simulated world.
    Platform,
}

impl Side {
    fn index(self) -> usize {
        match self {
            Side::Engine => 0,
            Side::Platform => 1,
        }
    }

    /// The other end.
    pub fn other(self) -> Side {
        match self {
            Side::Engine => Side::Platform,
            Side::Platform => Side::Engine,
        }
    }
}

/// A fault the explorer places at one decision point of a run ([`Channel::scripted`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Placed {
    /// The unit sent at this point is lost.
    Lose,
    /// It arrives twice.
    Duplicate,
    /// It is held back [`SCRIPTED_DELAY`] ticks, so what is sent after it overtakes it.
    Delay,
    /// At the start of this tick this end restarts, and boots for one tick (the engine's comes
    /// back under its next session number; the platform's keeps its ledger of open tasks).
    Restart(Side),
    /// At the start of this tick the engine's end restarts and comes back under the same
    /// session number (a board with neither a boot counter nor an RNG).
    RestartSame,
    /// At the start of this tick a frame of an earlier session reaches end `to`: of the frames
    /// that came its way between the two latest restarts (or the start and the latest), the
    /// first (`first`, the old session's hello as a rule) or the last.
    Stale {
        /// Where it arrives.
        to: Side,
        /// The first of those frames, or the last.
        first: bool,
    },
}

impl Placed {
    /// Its name in a printed schedule.
    pub fn name(self) -> String {
        let end = |s: Side| match s {
            Side::Engine => "engine",
            Side::Platform => "platform",
        };
        match self {
            Placed::Lose => "lose".into(),
            Placed::Duplicate => "duplicate".into(),
            Placed::Delay => format!("delay {SCRIPTED_DELAY}"),
            Placed::Restart(s) => format!("restart {}", end(s)),
            Placed::RestartSame => "restart engine, same number".into(),
            Placed::Stale { to, first } => format!(
                "stale {} to {}",
                if first { "first" } else { "last" },
                end(to)
            ),
        }
    }
}

/// The ticks a [`Placed::Delay`] holds a unit back: past the next retransmission (every tick),
/// so the copy sent again overtakes it.
pub const SCRIPTED_DELAY: u32 = 3;

/// A point of a scripted run where the explorer could place a fault.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Point {
    /// The start of a tick: which ends could restart (those not booting), and which could be
    /// reached by a stale frame (once a restart has made some).
    Tick {
        /// By end: whether it could restart.
        restart: [bool; 2],
        /// By end: whether a frame of an earlier session exists to reach it.
        stale: [bool; 2],
    },
    /// A unit sent by this end that the wire would carry (not cut, its receiver not booting).
    Send(Side),
}

impl Point {
    /// The faults that can be placed here.
    pub fn choices(self) -> Vec<Placed> {
        match self {
            Point::Send(_) => vec![Placed::Lose, Placed::Duplicate, Placed::Delay],
            Point::Tick { restart, stale } => {
                let mut c = Vec::new();
                for side in [Side::Engine, Side::Platform] {
                    if restart[side.index()] {
                        c.push(Placed::Restart(side));
                    }
                }
                if restart[Side::Engine.index()] {
                    c.push(Placed::RestartSame);
                }
                for to in [Side::Engine, Side::Platform] {
                    if stale[to.index()] {
                        c.push(Placed::Stale { to, first: true });
                        c.push(Placed::Stale { to, first: false });
                    }
                }
                c
            }
        }
    }
}

/// A scripted run's faults, and the points it met.
struct Script<U> {
    /// The faults by point number, in order.
    placed: Vec<(u32, Placed)>,
    /// The points met so far, each with its tick.
    points: Vec<(u32, Point)>,
    /// By receiving end: the first and last unit sent its way since the latest restart.
    era: [Option<(U, U)>; 2],
    /// By receiving end: the same, of the era before the latest restart.
    old: [Option<(U, U)>; 2],
    /// Whether the engine's latest restart kept its session number.
    same: bool,
}

impl<U: Unit> Script<U> {
    /// Meets a point: the fault placed at it, if any.
    fn meet(&mut self, now: u32, point: Point) -> Option<Placed> {
        let n = self.points.len() as u32;
        self.points.push((now, point));
        self.placed.iter().find(|(at, _)| *at == n).map(|(_, p)| *p)
    }

    /// A restart ends an era: what was sent in it becomes stale.
    fn new_era(&mut self) {
        for k in 0..2 {
            if let Some(e) = self.era[k].take() {
                self.old[k] = Some(e);
            }
        }
    }
}

/// One direction: what the receiver can read now, and what is held back until a tick.
struct Direction<U: Unit> {
    rx: VecDeque<U::Piece>,
    later: Vec<(u32, U)>,
}

/// What a channel did to the traffic.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Injected {
    /// Units sent.
    pub units: u64,
    /// Units damaged or lost by byte faults (or lost whole, on CAN).
    pub damaged: u64,
    /// Units sent twice.
    pub duplicated: u64,
    /// Units held back.
    pub delayed: u64,
    /// Units lost to a cut or a partition, or sent to an end while it booted.
    pub cut: u64,
    /// Units of before [`Fault::Stale`]'s restart delivered again.
    pub replayed: u64,
    /// Strangers' units delivered ([`Channel::inject`]).
    pub injected: u64,
}

/// Both directions of a wire with one kind of fault at probability `p`.
pub struct Channel<U: Unit> {
    fault: Fault,
    p: f64,
    rng: Rng,
    now: u32,
    /// The first tick the wire is alive again after a cut.
    cut_until: u32,
    /// The first tick each end reads again after a restart.
    boot_until: [u32; 2],
    /// The tick [`Fault::Stale`]'s restart comes at.
    stale_at: u32,
    /// What each direction carried before that restart.
    history: [Vec<U>; 2],
    /// The ticks of partitions so far (a run's budget grows by them).
    parted: u32,
    dirs: [Direction<U>; 2],
    injected: Injected,
    /// The explorer's faults, in place of the seeded ones.
    script: Option<Script<U>>,
}

impl<U: Unit> Channel<U> {
    /// A channel injecting `fault` with probability `p`, its draws seeded by `seed`.
    pub fn new(fault: Fault, p: f64, seed: u64) -> Self {
        let dir = || Direction {
            rx: VecDeque::new(),
            later: Vec::new(),
        };
        let mut rng = Rng::new(seed);
        let stale_at = 10 + rng.below(30);
        Channel {
            fault,
            p,
            rng,
            now: 0,
            cut_until: 0,
            boot_until: [0; 2],
            stale_at,
            history: [Vec::new(), Vec::new()],
            parted: 0,
            dirs: [dir(), dir()],
            injected: Injected::default(),
            script: None,
        }
    }

    /// A channel with no seeded faults, only those `placed`: each a point number (the points
    /// are numbered as a run meets them, see [`Channel::points`]) and the fault placed there.
    /// Over the points before the first fault, the run is the fault-free run, so a schedule
    /// extended past its own last fault replays it up to there.
    pub fn scripted(placed: &[(u32, Placed)]) -> Self {
        let mut c = Self::new(Fault::Drop, 0.0, 0);
        c.script = Some(Script {
            placed: placed.to_vec(),
            points: Vec::new(),
            era: [None, None],
            old: [None, None],
            same: false,
        });
        c
    }

    /// Whether the engine, restarting now, comes back under the same session number: with
    /// [`Fault::EngineRestartSame`], or a scripted [`Placed::RestartSame`].
    pub fn keeps_number(&self) -> bool {
        match &self.script {
            Some(s) => s.same,
            None => self.fault == Fault::EngineRestartSame,
        }
    }

    /// The points a scripted run met, in order, each with its tick.
    pub fn points(&self) -> &[(u32, Point)] {
        self.script.as_ref().map_or(&[], |s| &s.points)
    }

    /// Feeds everything in flight to `h`: what waits unread at each end, what is held back
    /// and until when.
    pub fn fingerprint(&self, h: &mut dyn Hasher) {
        for dir in &self.dirs {
            h.write_usize(dir.rx.len());
            for piece in &dir.rx {
                U::hash_piece(piece, h);
            }
            h.write_usize(dir.later.len());
            for (due, unit) in &dir.later {
                h.write_u32(due.saturating_sub(self.now));
                unit.hash_unit(h);
            }
        }
        h.write_u32(self.boot_until[0].saturating_sub(self.now));
        h.write_u32(self.boot_until[1].saturating_sub(self.now));
    }

    /// The start of tick `now` of a scripted run: a restart or a stale frame, if one is placed.
    fn scripted_tick(&mut self) -> Option<Side> {
        let point = {
            let script = self.script.as_ref()?;
            let ends = [Side::Engine, Side::Platform];
            Point::Tick {
                restart: ends.map(|s| !self.booting(s)),
                stale: ends.map(|s| script.old[s.index()].is_some()),
            }
        };
        let script = self.script.as_mut()?;
        match script.meet(self.now, point)? {
            Placed::Restart(side) => {
                script.new_era();
                script.same = false;
                self.boot_until[side.index()] = self.now + 1;
                self.dirs[side.index()].rx.clear();
                Some(side)
            }
            Placed::RestartSame => {
                script.new_era();
                script.same = true;
                self.boot_until[0] = self.now + 1;
                self.dirs[0].rx.clear();
                Some(Side::Engine)
            }
            Placed::Stale { to, first } => {
                let (a, b) = script.old[to.index()].clone()?;
                self.injected.replayed += 1;
                let unit = if first { a } else { b };
                unit.deliver(&mut self.dirs[to.index()].rx);
                None
            }
            _ => None,
        }
    }

    /// `from` sends `unit` in a scripted run, which the wire carries: the fault placed here,
    /// if any.
    fn scripted_send(&mut self, from: Side, unit: U) {
        let to = from.other().index();
        let Some(script) = self.script.as_mut() else {
            return;
        };
        let era = &mut script.era[to];
        match era {
            Some((_, last)) => *last = unit.clone(),
            None => *era = Some((unit.clone(), unit.clone())),
        }
        match script.meet(self.now, Point::Send(from)) {
            Some(Placed::Lose) => self.injected.damaged += 1,
            Some(Placed::Duplicate) => {
                self.injected.duplicated += 1;
                unit.clone().deliver(&mut self.dirs[to].rx);
                unit.deliver(&mut self.dirs[to].rx);
            }
            Some(Placed::Delay) => {
                self.injected.delayed += 1;
                let due = self.now + SCRIPTED_DELAY;
                self.dirs[to].later.push((due, unit));
            }
            _ => unit.deliver(&mut self.dirs[to].rx),
        }
    }

    /// Moves the wire to tick `now`: held-back units that are due arrive, and a cut, a
    /// partition or a restart may begin. Returns the end that restarts at this tick, if one
    /// does.
    pub fn advance(&mut self, now: u32) -> Option<Side> {
        self.now = now;
        for dir in &mut self.dirs {
            // In the order they were held back: a stable pass keeps the rest in order.
            let mut k = 0;
            while k < dir.later.len() {
                if dir.later[k].0 <= now {
                    dir.later.remove(k).1.deliver(&mut dir.rx);
                } else {
                    k += 1;
                }
            }
        }
        if self.script.is_some() {
            return self.scripted_tick();
        }
        let restarting = match self.fault {
            Fault::Cut | Fault::Partition | Fault::ShortPartition
                if now >= self.cut_until && self.rng.chance(self.p) =>
            {
                let ticks = match self.fault {
                    Fault::Cut => 1 + self.rng.below(MAX_CUT),
                    Fault::ShortPartition => {
                        MIN_PARTITION + self.rng.below(SHORT_PARTITION - MIN_PARTITION + 1)
                    }
                    _ => {
                        // Log-uniform: as many short partitions as long ones.
                        let spread = (MAX_PARTITION as f64 / MIN_PARTITION as f64).ln();
                        let u = self.rng.below(1 << 20) as f64 / (1 << 20) as f64;
                        (MIN_PARTITION as f64 * (u * spread).exp()) as u32
                    }
                };
                self.cut_until = now + ticks;
                if self.fault != Fault::Cut {
                    self.parted += ticks;
                }
                None
            }
            Fault::Restart => Some(Side::Platform),
            Fault::EngineRestart | Fault::EngineRestartSame => Some(Side::Engine),
            Fault::Stale if now == self.stale_at => {
                self.replay();
                return self.restart(Side::Engine);
            }
            Fault::Stale if now > self.stale_at && self.rng.chance(self.p) => {
                self.replay();
                None
            }
            _ => None,
        };
        match restarting {
            Some(side) if self.fault != Fault::Stale && self.rng.chance(self.p) => {
                self.restart(side)
            }
            _ => None,
        }
    }

    /// `side` restarts, unless it is booting already: what waited unread for it is gone.
    fn restart(&mut self, side: Side) -> Option<Side> {
        if self.booting(side) {
            return None;
        }
        self.boot_until[side.index()] = self.now + 1 + self.rng.below(MAX_BOOT);
        self.dirs[side.index()].rx.clear();
        Some(side)
    }

    /// One unit recorded before [`Fault::Stale`]'s restart arrives again where it went.
    fn replay(&mut self) {
        let to = self.rng.below(2) as usize;
        let old = &self.history[1 - to];
        if !old.is_empty() {
            let unit = old[self.rng.below(old.len() as u32) as usize].clone();
            self.injected.replayed += 1;
            unit.deliver(&mut self.dirs[to].rx);
        }
    }

    /// Whether `side` is still booting after a restart: it neither reads nor sends.
    pub fn booting(&self, side: Side) -> bool {
        self.now < self.boot_until[side.index()]
    }

    /// The tick a cut or partition under way ends, if one is.
    pub fn cut_until(&self) -> Option<u32> {
        (self.now < self.cut_until).then_some(self.cut_until)
    }

    /// The ticks the wire spent partitioned so far.
    pub fn parted(&self) -> u32 {
        self.parted
    }

    /// Whether units are still held back in either direction.
    pub fn holding(&self) -> bool {
        self.dirs.iter().any(|d| !d.later.is_empty())
    }

    /// Hands `unit` to `to` as it is, past every fault: a stranger's frame.
    pub fn inject(&mut self, to: Side, unit: U) {
        self.injected.injected += 1;
        unit.deliver(&mut self.dirs[to.index()].rx);
    }

    /// A unit of junk for `to`, past every fault.
    pub fn junk(&mut self, to: Side) {
        let unit = U::junk(&mut self.rng);
        self.inject(to, unit);
    }

    /// The fault it injects.
    pub fn fault(&self) -> Fault {
        self.fault
    }

    /// Whether this tick brings [`Fault::ForeignHello`]'s or [`Fault::Flood`]'s strangers.
    pub fn strangers(&mut self) -> bool {
        matches!(self.fault, Fault::ForeignHello | Fault::Flood) && self.rng.chance(self.p)
    }

    /// A random number from the channel's generator, for what the strangers say.
    pub fn draw(&mut self, n: u32) -> u32 {
        self.rng.below(n)
    }

    /// What was done to the traffic so far.
    pub fn injected(&self) -> Injected {
        self.injected
    }

    /// `from` sends `unit`; what arrives, and when, is the fault's to say.
    pub fn send(&mut self, from: Side, unit: U) {
        self.injected.units += 1;
        if self.fault == Fault::Stale && self.now < self.stale_at {
            let h = &mut self.history[from.index()];
            if h.len() < HISTORY {
                h.push(unit.clone());
            }
        }
        let to_side = match from {
            Side::Engine => Side::Platform,
            Side::Platform => Side::Engine,
        };
        if self.now < self.cut_until || self.booting(to_side) {
            self.injected.cut += 1;
            return;
        }
        if self.script.is_some() {
            return self.scripted_send(from, unit);
        }
        let (fault, p) = (self.fault, self.p);
        let to = 1 - from.index();
        let Some(unit) = unit.damage(fault, p, &mut self.rng) else {
            self.injected.damaged += 1;
            return;
        };
        match fault {
            Fault::Duplicate if self.rng.chance(p) => {
                self.injected.duplicated += 1;
                unit.clone().deliver(&mut self.dirs[to].rx);
                unit.deliver(&mut self.dirs[to].rx);
            }
            Fault::Delay if self.rng.chance(p) => {
                self.injected.delayed += 1;
                let due = self.now + 1 + self.rng.below(MAX_DELAY);
                self.dirs[to].later.push((due, unit));
            }
            _ => unit.deliver(&mut self.dirs[to].rx),
        }
    }

    /// The next piece waiting for `side`.
    pub fn take(&mut self, side: Side) -> Option<U::Piece> {
        self.dirs[side.index()].rx.pop_front()
    }

    /// Whether a piece waits for `side`.
    pub fn ready(&self, side: Side) -> bool {
        !self.dirs[side.index()].rx.is_empty()
    }
}

/// A channel shared by its two ends.
pub type Shared<U> = Rc<RefCell<Channel<U>>>;

/// One end of a byte channel, as an `embedded-io` stream.
pub struct ByteEnd {
    channel: Shared<Vec<u8>>,
    side: Side,
}

impl ByteEnd {
    /// The `side` end of `channel`.
    pub fn new(channel: &Shared<Vec<u8>>, side: Side) -> Self {
        ByteEnd {
            channel: Rc::clone(channel),
            side,
        }
    }
}

impl embedded_io::ErrorType for ByteEnd {
    type Error = core::convert::Infallible;
}

impl embedded_io::Read for ByteEnd {
    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Self::Error> {
        let mut channel = self.channel.borrow_mut();
        let mut n = 0;
        while n < buf.len() {
            let Some(b) = channel.take(self.side) else {
                break;
            };
            buf[n] = b;
            n += 1;
        }
        Ok(n)
    }
}

impl embedded_io::ReadReady for ByteEnd {
    fn read_ready(&mut self) -> Result<bool, Self::Error> {
        Ok(self.channel.borrow().ready(self.side))
    }
}

impl embedded_io::Write for ByteEnd {
    /// Takes all of `buf` as one unit: the transports write a whole frame at once.
    fn write(&mut self, buf: &[u8]) -> Result<usize, Self::Error> {
        self.channel.borrow_mut().send(self.side, buf.to_vec());
        Ok(buf.len())
    }

    fn flush(&mut self) -> Result<(), Self::Error> {
        Ok(())
    }
}

/// One end of a CAN channel, as an `embedded-can` controller on the loopback bus.
pub struct CanEnd {
    channel: Shared<CanFrame>,
    side: Side,
}

impl CanEnd {
    /// The `side` end of `channel`.
    pub fn new(channel: &Shared<CanFrame>, side: Side) -> Self {
        CanEnd {
            channel: Rc::clone(channel),
            side,
        }
    }
}

impl embedded_can::nb::Can for CanEnd {
    type Frame = CanFrame;
    type Error = embedded_can::ErrorKind;

    fn transmit(&mut self, frame: &CanFrame) -> nb::Result<Option<CanFrame>, Self::Error> {
        self.channel.borrow_mut().send(self.side, *frame);
        Ok(None)
    }

    fn receive(&mut self) -> nb::Result<CanFrame, Self::Error> {
        self.channel
            .borrow_mut()
            .take(self.side)
            .ok_or(nb::Error::WouldBlock)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_generator_is_seeded_and_spread() {
        let (mut a, mut b) = (Rng::new(7), Rng::new(7));
        assert_eq!(a.next_u64(), b.next_u64());
        let hits = (0..100_000).filter(|_| a.chance(0.05)).count();
        assert!((4_500..5_500).contains(&hits), "{hits}");
        assert!((0..1000).all(|_| a.below(3) < 3));
    }

    #[test]
    fn a_clean_channel_delivers_everything_in_order() {
        let mut c: Channel<Vec<u8>> = Channel::new(Fault::Drop, 0.0, 1);
        c.send(Side::Engine, vec![1, 2]);
        c.send(Side::Engine, vec![3]);
        let got: Vec<u8> = std::iter::from_fn(|| c.take(Side::Platform)).collect();
        assert_eq!(got, [1, 2, 3]);
        assert_eq!(c.take(Side::Engine), None);
    }

    #[test]
    fn a_delayed_frame_is_overtaken_and_arrives_later() {
        let mut c: Channel<Vec<u8>> = Channel::new(Fault::Delay, 1.0, 1);
        c.send(Side::Platform, vec![1]);
        assert!(c.holding() && !c.ready(Side::Engine));
        c.advance(MAX_DELAY);
        assert_eq!(c.take(Side::Engine), Some(1));
        assert!(!c.holding());
    }

    #[test]
    fn a_scripted_channel_places_each_fault_at_its_point_and_numbers_the_points() {
        let placed = [
            (1, Placed::Lose),
            (2, Placed::Duplicate),
            (3, Placed::Restart(Side::Platform)),
            (
                6,
                Placed::Stale {
                    to: Side::Platform,
                    first: true,
                },
            ),
        ];
        let mut c: Channel<Vec<u8>> = Channel::scripted(&placed);
        for unit in [1, 2, 3] {
            c.send(Side::Engine, vec![unit]);
        }
        let got: Vec<u8> = std::iter::from_fn(|| c.take(Side::Platform)).collect();
        assert_eq!(got, [1, 3, 3], "the second lost, the third twice");
        assert_eq!(c.advance(0), Some(Side::Platform));
        // Sent to an end that boots: lost anyway, so no point.
        c.send(Side::Engine, vec![4]);
        assert_eq!(c.advance(1), None);
        assert_eq!(c.take(Side::Platform), None);
        c.send(Side::Engine, vec![5]);
        assert_eq!(c.advance(2), None);
        let got: Vec<u8> = std::iter::from_fn(|| c.take(Side::Platform)).collect();
        assert_eq!(
            got,
            [5, 1],
            "the first frame of the era before the restart, again"
        );
        let kinds: Vec<Point> = c.points().iter().map(|p| p.1).collect();
        let tick = |stale| Point::Tick {
            restart: [true, true],
            stale,
        };
        assert_eq!(
            kinds,
            [
                Point::Send(Side::Engine),
                Point::Send(Side::Engine),
                Point::Send(Side::Engine),
                tick([false, false]),
                tick([false, true]),
                Point::Send(Side::Engine),
                tick([false, true]),
            ]
        );
        assert_eq!(tick([false, true]).choices().len(), 5);
    }

    #[test]
    fn a_cut_loses_what_is_sent_during_it() {
        let mut c: Channel<Vec<u8>> = Channel::new(Fault::Cut, 1.0, 1);
        assert_eq!(c.advance(0), None);
        c.send(Side::Engine, vec![1]);
        assert!(!c.ready(Side::Platform));
        assert_eq!(c.injected().cut, 1);
    }
}
