//! The fetch domain acting on the micro:bit: free-running on TIMER0, over its UART. The host
//! (`rae-host qemu --board microbit`) plays the platform, as for mps2-an386.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use domains::fetch::{Domain as Fetch, State};
use rae_board::Engine;
use rae_core::Rae;
use rae_microbit::Microbit;

#[entry]
fn main() -> ! {
    // The engine, built at compile time into the image's data (see `rae_board::run`).
    static mut ENGINE: Engine<Fetch> = Rae::new(State::INITIAL);
    rae_board::run::<Microbit, Fetch>(ENGINE)
}
