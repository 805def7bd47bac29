//! The fetch domain acting on the micro:bit: free-running on TIMER0, over its UART. The host
//! (`lab qemu run --board microbit`) plays the platform, as for mps2-an386.
#![no_std]
#![no_main]

use core::mem::MaybeUninit;
use cortex_m_rt::entry;
use domains::fetch::Domain as Fetch;
use rae_board::Engine;
use rae_microbit::Microbit;

#[entry]
fn main() -> ! {
    // Where the engine is built, in .bss (see `rae_board::run`).
    static mut ENGINE: MaybeUninit<Engine<Fetch>> = MaybeUninit::uninit();
    rae_board::run::<Microbit, Fetch>(ENGINE)
}
