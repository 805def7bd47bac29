//! The fetch domain acting on the no_std engine, on a Cortex-M4, talking to its execution
//! platform over UART0.
//!
//! The host (`rae-host qemu`) plays the platform in lockstep: it sends tasks, statuses and facts,
//! and a `Sync` per step; the firmware answers with its triggers and outcomes. When the host says
//! the run is over, the firmware exits QEMU through semihosting with status 0.
#![no_std]
#![no_main]

mod stack;
mod uart;
mod watchdog;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hio};
use domains::fetch::{Domain as Fetch, State};
use rae_core::wire::link::Link;
use rae_core::wire::lockstep::lockstep;
use rae_core::wire::serial::Serial;
use rae_core::Rae;

/// Ticks a command may run before the link fails it, as on the host.
const COMMAND_TIMEOUT: u32 = 50;

/// The watchdog's period: 4 s of its clock (the reset after 8), past any wait of a healthy loop.
const WATCHDOG_TICKS: u32 = 4 * watchdog::CLOCK_HZ;

/// The engine: 4 stacks of depth 16, as on the host.
type Engine = Rae<Fetch, 4, 16>;

#[entry]
fn main() -> ! {
    watchdog::boot_report();
    watchdog::start(WATCHDOG_TICKS);
    stack::paint();
    run();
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
fn wire() -> Wire {
    Serial::new(uart::Uart0::new())
}

/// A fixed key and counters from zero: a build to measure, not one to deploy, which would take
/// its key and counters from the board's non-volatile memory.
#[cfg(feature = "secoc")]
fn wire() -> Wire {
    use rae_core::wire::auth::{Authenticated, Freshness};
    const MEASURING_KEY: [u8; 16] = *b"measurement only";
    Authenticated::new(
        Serial::new(uart::Uart0::new()),
        MEASURING_KEY,
        0,
        1,
        Freshness::default(),
    )
}

/// The engine acting, in lockstep with the host, until the host ends the run.
#[inline(never)]
fn run() {
    let mut rae: Engine = Rae::new(State::default());
    let mut link: Link<Fetch, Wire, 32> = Link::new(wire(), COMMAND_TIMEOUT);
    lockstep(&mut rae, &mut link, &mut ());
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    debug::exit(debug::EXIT_FAILURE);
    #[allow(clippy::empty_loop)]
    loop {}
}
