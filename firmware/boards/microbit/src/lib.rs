//! The BBC micro:bit (nRF51822: a Cortex-M0 at 16 MHz, 256 KiB of flash, 16 KiB of RAM) as a
//! [`Board`]: its UART to the host (the USB interface chip's serial port on the board, a TCP
//! socket under QEMU `-M microbit`), TIMER0 as the clock, and no watchdog: QEMU does not model
//! the nRF51's (its docs list it among the missing devices), so this board feeds nothing.
#![no_std]

// The run-time ABI's copy and clear routines, small: the flash budget.
mod mem;
pub mod timer;
pub mod uart;

use rae_board::{Board, NoWatchdog, Parts};
// The defmt frames go out over RTT.
#[cfg(feature = "defmt")]
use defmt_rtt as _;

/// The micro:bit.
pub struct Microbit;

impl Board for Microbit {
    type Serial = uart::Uart;
    type Clock = timer::Timer0;
    type Watchdog = NoWatchdog;

    fn start() -> Parts<Self> {
        #[allow(unsafe_code)]
        // SAFETY: taken once, here, at boot; UART0 and TIMER0 go to their drivers and nothing
        // else touches them.
        let p = unsafe { nrf51_pac::Peripherals::steal() };
        Parts {
            serial: uart::Uart::new(p.UART0),
            clock: timer::Timer0::start(p.TIMER0),
            watchdog: NoWatchdog,
            incarnation: None,
        }
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    rae_board::host::exit(1)
}
