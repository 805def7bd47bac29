//! The nRF51's UART0, polled, as an `embedded-io` stream: 115200 baud, 8N1, on the micro:bit's
//! pins to its USB interface chip (TX P0.24, RX P0.25).
//!
//! A byte received raises `EVENTS_RXDRDY`; the event is cleared before `RXD` is read, as the
//! reference manual asks, so a byte that arrives meanwhile raises it again. A byte written to
//! `TXD` is sent when `EVENTS_TXDRDY` comes.
// Tasks and events are written as raw words, which the PAC marks unsafe.
#![allow(unsafe_code)]

use core::convert::Infallible;
use nrf51_pac::UART0;

/// The micro:bit's UART transmit pin (to the interface chip).
const TX_PIN: u32 = 24;
/// The micro:bit's UART receive pin.
const RX_PIN: u32 = 25;

/// UART0, transmitter and receiver started.
pub struct Uart(UART0);

impl Uart {
    /// Configures and starts UART0.
    pub fn new(uart: UART0) -> Self {
        // SAFETY: pin numbers 24 and 25 are pins of this chip; 1 triggers a task.
        unsafe {
            uart.pseltxd.write(|w| w.bits(TX_PIN));
            uart.pselrxd.write(|w| w.bits(RX_PIN));
        }
        uart.baudrate.write(|w| w.baudrate().baud115200());
        uart.enable.write(|w| w.enable().enabled());
        // SAFETY: writing 1 to a task register starts the task.
        unsafe {
            uart.tasks_starttx.write(|w| w.bits(1));
            uart.tasks_startrx.write(|w| w.bits(1));
        }
        Uart(uart)
    }

    fn received(&self) -> bool {
        self.0.events_rxdrdy.read().bits() != 0
    }
}

impl embedded_io::ErrorType for Uart {
    type Error = Infallible;
}

impl embedded_io::ReadReady for Uart {
    fn read_ready(&mut self) -> Result<bool, Infallible> {
        Ok(self.received())
    }
}

impl embedded_io::Read for Uart {
    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Infallible> {
        let Some(first) = buf.first_mut() else {
            return Ok(0);
        };
        while !self.received() {}
        // SAFETY: writing 0 to an event register clears it.
        self.0.events_rxdrdy.write(|w| unsafe { w.bits(0) });
        *first = self.0.rxd.read().rxd().bits();
        Ok(1)
    }
}

impl embedded_io::Write for Uart {
    fn write(&mut self, buf: &[u8]) -> Result<usize, Infallible> {
        for &b in buf {
            self.0.txd.write(|w| w.txd().variant(b));
            while self.0.events_txdrdy.read().bits() == 0 {}
            // SAFETY: writing 0 to an event register clears it.
            self.0.events_txdrdy.write(|w| unsafe { w.bits(0) });
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> Result<(), Infallible> {
        Ok(())
    }
}
