//! UART0 of the MPS2 boards (an Arm CMSDK APB UART), polled, as an `embedded-io` stream.
// Memory-mapped registers can only be reached through volatile raw-pointer accesses.
#![allow(unsafe_code)]

use core::convert::Infallible;
use core::ptr::{read_volatile, write_volatile};

const BASE: usize = 0x4000_4000;
const DATA: *mut u32 = BASE as *mut u32;
const STATE: *mut u32 = (BASE + 0x04) as *mut u32;
const CTRL: *mut u32 = (BASE + 0x08) as *mut u32;
const BAUDDIV: *mut u32 = (BASE + 0x10) as *mut u32;

const TX_FULL: u32 = 1 << 0;
const RX_FULL: u32 = 1 << 1;

/// UART0, transmitter and receiver enabled.
pub struct Uart0(());

impl Default for Uart0 {
    fn default() -> Self {
        Self::new()
    }
}

impl Uart0 {
    /// Enables UART0. There is one; calling this twice gives two handles to it.
    pub fn new() -> Self {
        // SAFETY: BASE is UART0's register block on this board; these writes configure it.
        unsafe {
            write_volatile(BAUDDIV, 16);
            write_volatile(CTRL, 0b11);
        }
        Uart0(())
    }

    fn state() -> u32 {
        // SAFETY: reading the STATE register has no side effect.
        unsafe { read_volatile(STATE) }
    }
}

impl embedded_io::ErrorType for Uart0 {
    type Error = Infallible;
}

impl embedded_io::ReadReady for Uart0 {
    fn read_ready(&mut self) -> Result<bool, Infallible> {
        Ok(Self::state() & RX_FULL != 0)
    }
}

impl embedded_io::Read for Uart0 {
    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Infallible> {
        let Some(first) = buf.first_mut() else {
            return Ok(0);
        };
        while Self::state() & RX_FULL == 0 {}
        // SAFETY: RX_FULL is set, so DATA holds a received byte.
        *first = unsafe { read_volatile(DATA) } as u8;
        Ok(1)
    }
}

impl embedded_io::Write for Uart0 {
    fn write(&mut self, buf: &[u8]) -> Result<usize, Infallible> {
        for &b in buf {
            while Self::state() & TX_FULL != 0 {}
            // SAFETY: TX_FULL is clear, so DATA takes a byte to send.
            unsafe { write_volatile(DATA, b as u32) };
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> Result<(), Infallible> {
        Ok(())
    }
}
