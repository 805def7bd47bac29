//! The QEMU `mps2-an386` board (an Arm MPS2 FPGA image with a Cortex-M4) as a [`Board`]: its
//! CMSDK UART0 to the host, SysTick as the clock, the CMSDK watchdog.
#![no_std]

pub mod uart;
pub mod watchdog;

use cortex_m::peripheral::{syst::SystClkSource, SYST};
use rae_board::{Board, Parts, TICK_MS};
use rae_core::wire::free::Clock;

/// The core's clock: mps2-an386's 25 MHz.
pub const CORE_HZ: u32 = 25_000_000;

/// Core cycles a tick (250,000 at 25 MHz: SysTick counts 24 bits).
const TICK_CYCLES: u32 = CORE_HZ / 1000 * TICK_MS;

/// The watchdog's period: 4 s of its clock (the reset after 8), past any wait of a healthy loop.
const WATCHDOG_TICKS: u32 = 4 * watchdog::CLOCK_HZ;

/// SysTick as the engine's clock: a tick each time the counter wrapped.
pub struct SysTick(SYST);

impl SysTick {
    /// Starts SysTick on the core clock, wrapping every tick.
    pub fn start(mut syst: SYST) -> Self {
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

/// The CMSDK watchdog, started by [`Mps2An386::start`].
pub struct Cmsdk;

impl rae_board::Watchdog for Cmsdk {
    fn feed(&mut self) {
        watchdog::feed();
    }
}

/// QEMU's mps2-an386.
pub struct Mps2An386;

impl Board for Mps2An386 {
    type Serial = uart::Uart0;
    type Clock = SysTick;
    type Watchdog = Cmsdk;

    fn start() -> Parts<Self> {
        watchdog::boot_report();
        watchdog::start(WATCHDOG_TICKS);
        #[allow(unsafe_code)]
        // SAFETY: taken once, here, before anything else touches SysTick.
        let syst = unsafe { cortex_m::Peripherals::steal() }.SYST;
        Parts {
            serial: uart::Uart0::new(),
            clock: SysTick::start(syst),
            watchdog: Cmsdk,
            incarnation: None,
        }
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    rae_board::host::exit(1)
}
