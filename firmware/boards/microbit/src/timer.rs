//! TIMER0 as the engine's clock: 1 MHz (the 16 MHz clock divided by 2^4), compare 0 at one
//! tick, cleared by the compare itself (a shortcut), so the period holds however late the loop
//! polls. Polled, no interrupt. QEMU models the nRF51's timers; its RTC it does not.
// Tasks and events are written as raw words, which the PAC marks unsafe.
#![allow(unsafe_code)]

use nrf51_pac::TIMER0;
use rae_board::TICK_MS;
use rae_core::wire::free::Clock;

/// The timer's prescaler: 16 MHz / 2^4 = 1 MHz.
const PRESCALER: u32 = 4;

/// Timer counts a tick.
const TICK_COUNTS: u32 = 1_000 * TICK_MS;

/// TIMER0, running.
pub struct Timer0(TIMER0);

impl Timer0 {
    /// Configures TIMER0 to raise compare 0 every tick, and starts it.
    pub fn start(timer: TIMER0) -> Self {
        timer.mode.write(|w| w.mode().timer());
        timer.bitmode.write(|w| w.bitmode()._32bit());
        // SAFETY: 4 is a valid prescaler (0..=9); any 32-bit value is a valid compare value.
        unsafe {
            timer
                .prescaler
                .write(|w| w.prescaler().bits(PRESCALER as u8));
            timer.cc[0].write(|w| w.bits(TICK_COUNTS));
        }
        timer.shorts.write(|w| w.compare0_clear().enabled());
        // SAFETY: writing 1 to a task register triggers it.
        unsafe {
            timer.tasks_clear.write(|w| w.bits(1));
            timer.tasks_start.write(|w| w.bits(1));
        }
        Timer0(timer)
    }
}

impl Clock for Timer0 {
    fn tick(&mut self) -> bool {
        let due = self.0.events_compare[0].read().bits() != 0;
        if due {
            // SAFETY: writing 0 to an event register clears it.
            self.0.events_compare[0].write(|w| unsafe { w.bits(0) });
        }
        due
    }
}
