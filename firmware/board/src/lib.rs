//! What every board's firmware runs: the engine acting free-running over the link, whatever the
//! board. A board implements [`Board`] (a byte stream to the platform, a clock that ticks every
//! [`TICK_MS`], a watchdog to feed) and its binary is one call, [`run`]; the engine, the link
//! and the domains are the same on every board and never see a register.
//!
//! `docs/porting.md` walks through adding a board, with `boards/mps2-an386` and
//! `boards/microbit` as the examples.
#![no_std]

pub mod boots;
#[cfg(feature = "defmt")]
pub mod defmt;
pub mod host;
pub mod measure;
pub mod stack;

use core::mem::MaybeUninit;
use embedded_io::{Read, ReadReady, Write};
use rae_core::wire::free::Clock;
use rae_core::wire::link::Link;
use rae_core::wire::serial::Serial;
use rae_core::wire::WireDomain;
use rae_core::{Rae, Trace};

/// The engine's tick: a step every 10 ms, on every board.
pub const TICK_MS: u32 = 10;

/// Ticks a command may run before the link fails it, as on the host.
pub const COMMAND_TIMEOUT: u32 = 50;

/// Ticks without a frame from the host after which it is taken as lost (the host acknowledges
/// every tick of its own, so this is a second of silence).
pub const SILENCE: u32 = 100;

/// Ticks an unacknowledged message waits before it is sent again: every tick, as in the fault
/// campaign (`lab faults`), where it is what lets a session open at 20% byte loss.
pub const RETRANSMIT: u32 = 1;

/// Messages the link keeps for the engine between two steps: a platform says a few per 10 ms
/// tick; past them the link stops acknowledging (backpressure) and the host sends them again.
/// 12 rather than 32 keeps the micro:bit within its 6 KiB of RAM (12, not 16, since a hello
/// carries 16-bit incarnations, which grew every message the link holds by 4 bytes, and the
/// session key the frames are bound to took a little more stack).
pub const INBOX: usize = 12;

/// What the live trace (feature `live`) may send a tick: 4 events, 40 bytes of messages, so
/// the trace takes at most a third of the UART's 115,200 baud and the link keeps the rest.
#[cfg(feature = "live")]
pub const LIVE_BUDGET: rae_core::wire::live::Budget = rae_core::wire::live::Budget {
    events: 4,
    bytes: 40,
};

/// The bytes of encoded trace events waiting to be sent (feature `live`).
#[cfg(feature = "live")]
pub const LIVE_RING: usize = 64;

/// The most polls of the serial port spent waiting for the host's first byte.
const FIRST_BYTE_POLLS: u32 = 1 << 22;

/// The engine on every board: 4 stacks of depth 16, as on the host.
pub type Engine<D> = Rae<D, 4, 16>;

/// A watchdog that the acting loop feeds: once per turn of the loop, so a step or a wait that
/// never ends stops the feeding.
pub trait Watchdog {
    /// Starts the watchdog's count again.
    fn feed(&mut self);
}

/// The watchdog of a board that has none, or whose emulator does not model it: feeding it does
/// nothing.
pub struct NoWatchdog;

impl Watchdog for NoWatchdog {
    fn feed(&mut self) {}
}

/// What a board gives the engine. Everything else (the engine, the link, the domain) is shared.
pub trait Board {
    /// The bytes to and from the platform, usually a UART; the link frames its messages on it.
    type Serial: Read + Write + ReadReady;
    /// A tick every [`TICK_MS`]: a timer polled for its wrap, no interrupt.
    type Clock: Clock;
    /// The watchdog, started; [`NoWatchdog`] where there is none.
    type Watchdog: Watchdog;

    /// Configures the board's peripherals and hands them over. Called once, at boot.
    fn start() -> Parts<Self>;
}

/// A started board's peripherals, as [`Board::start`] hands them over.
pub struct Parts<B: Board + ?Sized> {
    /// The byte stream to the platform.
    pub serial: B::Serial,
    /// The engine's clock.
    pub clock: B::Clock,
    /// The watchdog, fed by the acting loop.
    pub watchdog: B::Watchdog,
    /// This boot's number, where the board has a source of its own that cannot repeat (a
    /// counter in flash, a hardware RNG); `None`: the boot counter every board keeps in RAM
    /// across resets ([`boots`]).
    pub incarnation: Option<u16>,
}

/// The clock as the acting loop polls it, feeding the watchdog at each poll.
struct Fed<C, W> {
    clock: C,
    watchdog: W,
}

impl<C: Clock, W: Watchdog> Clock for Fed<C, W> {
    fn tick(&mut self) -> bool {
        self.watchdog.feed();
        self.clock.tick()
    }
}

/// What carries the messages over the board's serial port.
#[cfg(not(feature = "secoc"))]
pub type Wire<S> = Serial<S>;

/// What carries the messages over the board's serial port: authenticated, for measuring.
#[cfg(feature = "secoc")]
pub type Wire<S> = rae_core::wire::auth::Authenticated<Serial<S>>;

#[cfg(not(feature = "secoc"))]
fn wire<S: Read + Write + ReadReady>(serial: S) -> Wire<S> {
    Serial::new(serial)
}

/// A fixed key and counters from zero: a build to measure, not one to deploy, which would take
/// its key and counters from the board's non-volatile memory.
#[cfg(feature = "secoc")]
fn wire<S: Read + Write + ReadReady>(serial: S) -> Wire<S> {
    use rae_core::wire::auth::{Authenticated, Freshness};
    const MEASURING_KEY: [u8; 16] = *b"measurement only";
    Authenticated::new(
        Serial::new(serial),
        MEASURING_KEY,
        0,
        1,
        Freshness::default(),
    )
}

/// The engine `rae` acting in domain `D`, free-running over the board's serial port, until the
/// host ends the run; returns the steps taken. With the feature `live`, the engine's events
/// also go to the host as trace messages ([`LIVE_BUDGET`] a tick, through a ring of
/// [`LIVE_RING`] bytes), beside `trace`.
pub fn act<B: Board, D: WireDomain, T: Trace<D>>(
    parts: Parts<B>,
    rae: &mut Engine<D>,
    trace: &mut T,
) -> u32 {
    let Parts {
        mut serial,
        clock,
        mut watchdog,
        incarnation,
    } = parts;
    // Wait for the host's first byte; how long it took, in polls, differs from start to start:
    // the boot counter's start after a power cycle.
    let mut polls = 0u32;
    while !serial.read_ready().unwrap_or(true) && polls < FIRST_BYTE_POLLS {
        watchdog.feed();
        polls += 1;
    }
    let incarnation = incarnation.unwrap_or_else(|| boots::next((polls ^ (polls >> 16)) as u16));
    // A command the platform never answers fails after COMMAND_TIMEOUT ticks, unless its
    // `action!` declares its own timeout: the engine enforces it, over any link.
    rae.set_default_timeout(Some(COMMAND_TIMEOUT));
    let mut link: Link<D, Wire<B::Serial>, INBOX> = Link::new(wire(serial))
        .with_session(incarnation)
        .with_retransmit(RETRANSMIT)
        .with_silence(SILENCE);
    let mut clock = Fed { clock, watchdog };
    // With the live trace, the last steps' events still in its ring go out after the run's end,
    // a tick's budget at a time (`Link::run_live`).
    #[cfg(feature = "live")]
    {
        let mut events = rae_core::wire::live::LiveTrace::<D, LIVE_RING>::new(LIVE_BUDGET);
        link.run_live(rae, &mut events, trace, &mut clock)
    }
    #[cfg(not(feature = "live"))]
    link.run_free(rae, trace, &mut clock)
}

/// A board's whole firmware under QEMU: paints the stack, starts the board, acts in `D` until
/// the host ends the run, prints the stack's high-water mark and exits QEMU with status 0.
/// With the `defmt` feature the engine's events go out as defmt frames; with `live`, as trace
/// messages over the link.
///
/// The engine's place is the caller's: a `static mut ENGINE: MaybeUninit<Engine<D>>` of its
/// `#[entry]` function, which `cortex-m-rt` hands over as `&'static mut` (safely: the entry runs
/// once). Left uninitialised it lies in `.bss`, costing no flash (a `static` built by a `const fn`
/// would store the engine's 2 KB initial image in `.data`), and the engine is built into it in
/// place, after the stack is painted so that a copy through the stack would show in the
/// high-water mark. A generic function cannot own the static: a static cannot name `D`.
pub fn run<B: Board, D: WireDomain>(place: &'static mut MaybeUninit<Engine<D>>) -> ! {
    stack::paint();
    let rae = place.write(Rae::new(D::State::default()));
    acting::<B, D>(rae);
    host::say(&[
        b"firmware: stack high-water ",
        host::decimal(stack::high_water() as u32, &mut [0; 10]),
        b" bytes\n",
    ]);
    host::exit(0)
}

/// The acting, out of line so that its frame is below the one [`stack::paint`] left alone.
#[inline(never)]
fn acting<B: Board, D: WireDomain>(rae: &mut Engine<D>) -> u32 {
    #[cfg(feature = "defmt")]
    let mut trace = defmt::Defmt;
    #[cfg(not(feature = "defmt"))]
    let mut trace = ();
    act::<B, D, _>(B::start(), rae, &mut trace)
}
