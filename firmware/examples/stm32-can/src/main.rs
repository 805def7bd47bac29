//! The fetch domain acting on an STM32F407 over CAN: rae-core's CAN transport
//! ([`rae_core::wire::can::CanBus`]: a message per classic frame, a longer one in segments) on
//! the chip's bxCAN1,
//! an `embedded-can` controller of our own ([`bxcan`]); SysTick on the 16 MHz internal
//! oscillator as the clock. The host plays the platform from a CAN adapter:
//! `rae-host platform --free --can slcan:/dev/ttyACM0 sensor-failure` (or `socketcan:can0`).
//!
//! Built in CI for `thumbv7em-none-eabihf`, not run: no emulator models the bxCAN. On a board,
//! CAN1 is on PD0 (RX) and PD1 (TX), alternate function 9, to a transceiver; 500 kbit/s.
//! The engine is node [`ENGINE_NODE`] and takes frames from [`HOST_NODE`] only.
#![no_std]
#![no_main]
// The RCC, GPIO and CAN1 set-up and the CAN1 mailboxes are raw register reads and writes.
#![allow(unsafe_code)]

mod bxcan;

use core::ptr::{read_volatile, write_volatile};
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_rt::entry;
use domains::fetch::{Domain as Fetch, State};
use rae_core::wire::can::CanBus;
use rae_core::wire::free::Clock;
use rae_core::wire::link::Link;
use rae_core::Rae;

/// The engine's node number on the bus, as `rae-host` expects it.
pub const ENGINE_NODE: u8 = 1;
/// The host's node number on the bus: its end of this controller's link.
pub const HOST_NODE: u8 = rae_core::wire::can::host_node(ENGINE_NODE);

/// The core and bus clock after reset: the 16 MHz internal RC oscillator, no PLL.
const CLOCK_HZ: u32 = 16_000_000;

/// Core cycles a tick: 10 ms, as on every board.
const TICK_CYCLES: u32 = CLOCK_HZ / 100;

/// 500 kbit/s from the 16 MHz APB1 clock: prescaler 2, 13 quanta before the sample point and 2
/// after (87.5 %), resynchronisation jump 1 (RM0090 §32.7.7, CAN_BTR).
const BIT_TIMING: u32 = (2 - 1) << 20 | (13 - 1) << 16 | (2 - 1);

/// Ticks a command may run before the link fails it, as on the host.
const COMMAND_TIMEOUT: u32 = 50;

/// RCC (reset and clock control, RM0090 §7.3).
const RCC: usize = 0x4002_3800;
const RCC_AHB1ENR: *mut u32 = (RCC + 0x30) as *mut u32;
const RCC_APB1ENR: *mut u32 = (RCC + 0x40) as *mut u32;
const GPIODEN: u32 = 1 << 3;
const CAN1EN: u32 = 1 << 25;

/// GPIO port D (RM0090 §8.4).
const GPIOD: usize = 0x4002_0C00;
const GPIOD_MODER: *mut u32 = GPIOD as *mut u32;
const GPIOD_AFRL: *mut u32 = (GPIOD + 0x20) as *mut u32;

/// Clocks GPIOD and CAN1, and hands PD0 and PD1 to CAN1 (alternate function 9).
fn clocks_and_pins() {
    // SAFETY: read-modify-writes of RCC and GPIOD registers at their reset-time addresses; no
    // other code touches them.
    unsafe {
        write_volatile(RCC_AHB1ENR, read_volatile(RCC_AHB1ENR) | GPIODEN);
        write_volatile(RCC_APB1ENR, read_volatile(RCC_APB1ENR) | CAN1EN);
        let moder = read_volatile(GPIOD_MODER) & !0b1111;
        write_volatile(GPIOD_MODER, moder | 0b10 << 2 | 0b10);
        let afrl = read_volatile(GPIOD_AFRL) & !0xFF;
        write_volatile(GPIOD_AFRL, afrl | 9 << 4 | 9);
    }
}

/// SysTick as the engine's clock: a tick each time the counter wrapped.
struct SysTick(cortex_m::peripheral::SYST);

impl Clock for SysTick {
    fn tick(&mut self) -> bool {
        self.0.has_wrapped()
    }
}

#[entry]
fn main() -> ! {
    clocks_and_pins();
    // Waits for the bus to be idle (11 recessive bits) before the engine starts.
    let can = bxcan::Can1::enable(BIT_TIMING);

    // SAFETY: taken once, here, before anything else touches SysTick.
    let mut syst = unsafe { cortex_m::Peripherals::steal() }.SYST;
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(TICK_CYCLES - 1);
    syst.clear_current();
    syst.enable_counter();

    let bus = CanBus::new(can, ENGINE_NODE).only_from(&[HOST_NODE]);
    let mut rae: Rae<Fetch, 4, 16> = Rae::with_default_timeout(State::default(), COMMAND_TIMEOUT);
    let mut link: Link<Fetch, _, 32> = Link::new(bus).with_retransmit(2).with_silence(100);
    link.run_free(&mut rae, &mut (), &mut SysTick(syst));
    // The host ended the run; a reset starts the next one.
    loop {
        cortex_m::asm::wfi();
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    // No debugger to tell: the watchdog, were one started, or a reset button.
    cortex_m::peripheral::SCB::sys_reset()
}
