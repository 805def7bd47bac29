//! The fetch domain acting on the no_std engine, on a Cortex-M4, talking to its execution
//! platform over UART0.
//!
//! The engine runs free on SysTick: a step every [`TICK_CYCLES`] core cycles (10 ms at the
//! board's 25 MHz), the UART pumped in between. The host (`rae-host qemu`) plays the platform:
//! it sends tasks, statuses and facts as its simulator produces them and answers triggers when
//! they come. When the host says the run is over, the firmware exits QEMU through semihosting
//! with status 0.
#![no_std]
#![no_main]

mod stack;
mod uart;
mod watchdog;

use cortex_m::peripheral::{syst::SystClkSource, SYST};
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hio};
use domains::fetch::{Domain as Fetch, State};
use embedded_io::ReadReady;
use rae_core::wire::free::{free_run, Clock};
use rae_core::wire::link::Link;
use rae_core::wire::serial::Serial;
use rae_core::Rae;

/// Ticks a command may run before the link fails it, as on the host.
const COMMAND_TIMEOUT: u32 = 50;

/// The watchdog's period: 4 s of its clock (the reset after 8), past any wait of a healthy loop.
const WATCHDOG_TICKS: u32 = 4 * watchdog::CLOCK_HZ;

/// Core cycles a tick: 10 ms at mps2-an386's 25 MHz (SysTick counts 24 bits).
const TICK_CYCLES: u32 = 250_000;

/// Ticks without a frame from the host after which it is taken as lost (the host acknowledges
/// every tick of its own, so this is a second of silence).
const SILENCE: u32 = 100;

/// Ticks an unacknowledged message waits before it is sent again.
const RETRANSMIT: u32 = 2;

/// The most polls of the UART spent waiting for the host's first byte.
const FIRST_BYTE_POLLS: u32 = 1 << 22;

/// SysTick as the engine's clock: a tick each time the counter wrapped.
struct SysTick(SYST);

impl SysTick {
    fn start(mut syst: SYST) -> Self {
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(TICK_CYCLES - 1);
        syst.clear_current();
        syst.enable_counter();
        SysTick(syst)
    }
}

impl Clock for SysTick {
    fn tick(&mut self) -> bool {
        self.0.has_wrapped()
    }
}

/// The engine: 4 stacks of depth 16, as on the host.
type Engine = Rae<Fetch, 4, 16>;

#[entry]
fn main() -> ! {
    // The engine, evaluated at compile time into the image's data: `#[entry]` hands it over
    // as `&'static mut`, safely since `main` runs once, and it never passes through the stack.
    static mut ENGINE: Engine = Rae::new(State::INITIAL);
    watchdog::boot_report();
    watchdog::start(WATCHDOG_TICKS);
    stack::paint();
    run(ENGINE);
    report_stack(stack::high_water());
    debug::exit(debug::EXIT_SUCCESS);
    #[allow(clippy::empty_loop)]
    loop {}
}

/// Prints the stack's high-water mark to the host, in decimal by hand: `core::fmt` would cost
/// more flash than the engine's Progress.
fn report_stack(bytes: usize) {
    let mut digits = [0u8; 10];
    let mut k = digits.len();
    let mut n = bytes;
    loop {
        k -= 1;
        digits[k] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 || k == 0 {
            break;
        }
    }
    if let Ok(mut out) = hio::hstdout() {
        let _ = out.write_all(b"firmware: stack high-water ");
        let _ = out.write_all(&digits[k..]);
        let _ = out.write_all(b" bytes\n");
    }
}

/// What carries the messages over UART0.
#[cfg(not(feature = "secoc"))]
type Wire = Serial<uart::Uart0>;

/// What carries the messages over UART0: authenticated, for measuring.
#[cfg(feature = "secoc")]
type Wire = rae_core::wire::auth::Authenticated<Serial<uart::Uart0>>;

#[cfg(not(feature = "secoc"))]
fn wire(uart: uart::Uart0) -> Wire {
    Serial::new(uart)
}

/// A fixed key and counters from zero: a build to measure, not one to deploy, which would take
/// its key and counters from the board's non-volatile memory.
#[cfg(feature = "secoc")]
fn wire(uart: uart::Uart0) -> Wire {
    use rae_core::wire::auth::{Authenticated, Freshness};
    const MEASURING_KEY: [u8; 16] = *b"measurement only";
    Authenticated::new(Serial::new(uart), MEASURING_KEY, 0, 1, Freshness::default())
}

/// The engine acting, free-running, until the host ends the run.
#[inline(never)]
fn run(rae: &mut Engine) {
    // SAFETY: taken once, here, before anything else touches SysTick.
    let syst = unsafe { cortex_m::Peripherals::steal() }.SYST;
    let mut uart = uart::Uart0::new();
    // A fresh session number: how long the host took to say its first byte, counted in polls,
    // which differs from start to start.
    let mut polls = 0u32;
    while !uart.read_ready().unwrap_or(true) && polls < FIRST_BYTE_POLLS {
        polls += 1;
    }
    let mut link: Link<Fetch, Wire, 32> = Link::new(wire(uart), COMMAND_TIMEOUT)
        .with_session((polls ^ (polls >> 8)) as u8)
        .with_retransmit(RETRANSMIT)
        .with_silence(SILENCE);
    free_run(rae, &mut link, &mut (), &mut SysTick::start(syst));
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    debug::exit(debug::EXIT_FAILURE);
    #[allow(clippy::empty_loop)]
    loop {}
}
