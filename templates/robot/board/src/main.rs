//! The garden robot's engine on the micro:bit: the domain acting free-running on the board's
//! clock, over its UART, until the platform ends the run. On the PC, `cargo run --
//! platform --free` (the domain's crate) plays the platform: see
//! `../run-qemu`.
#![no_std]
#![no_main]

use core::mem::MaybeUninit;
use cortex_m_rt::entry;
use rae_board::Engine;
use rae_microbit::Microbit;
use robot::Domain;

#[entry]
fn main() -> ! {
    // The engine's place, in .bss: `rae_board::run` builds the engine into it.
    static mut ENGINE: MaybeUninit<Engine<Domain>> = MaybeUninit::uninit();
    rae_board::run::<Microbit, Domain>(ENGINE)
}
