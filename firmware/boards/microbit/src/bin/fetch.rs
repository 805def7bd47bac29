//! The fetch domain acting on the micro:bit: free-running on TIMER0, over its UART. The host
//! (`rae-host qemu --board microbit`) plays the platform, as for mps2-an386.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use domains::fetch::{Domain as Fetch, State};
use rae_microbit::Microbit;

#[entry]
fn main() -> ! {
    rae_board::run::<Microbit, Fetch>(State::default())
}
