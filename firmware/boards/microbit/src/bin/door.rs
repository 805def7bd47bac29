//! The door domain acting on the micro:bit: free-running on TIMER0, over its UART. The host
//! (`lab qemu run --board microbit --domain door`) plays the doors' world.
#![no_std]
#![no_main]

use core::mem::MaybeUninit;
use cortex_m_rt::entry;
use domains::door::Domain as Door;
use rae_board::Engine;
use rae_microbit::Microbit;

#[entry]
fn main() -> ! {
    // Where the engine is built, in .bss (see `rae_board::run`).
    static mut ENGINE: MaybeUninit<Engine<Door>> = MaybeUninit::uninit();
    rae_board::run::<Microbit, Door>(ENGINE)
}
