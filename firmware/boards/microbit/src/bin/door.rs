//! The door domain acting on the micro:bit: free-running on TIMER0, over its UART. The host
//! (`rae-host qemu --board microbit --domain door`) plays the doors' world.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use domains::door::{Domain as Door, State};
use rae_microbit::Microbit;

#[entry]
fn main() -> ! {
    rae_board::run::<Microbit, Door>(State::default())
}
