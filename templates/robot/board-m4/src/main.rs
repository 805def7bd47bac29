//! The garden robot's engine on QEMU's mps2-an386 (a Cortex-M4): the domain acting
//! free-running on SysTick, over UART0, until the platform ends the run. On the PC, `cargo run
//! -- platform --free` (the domain's crate) plays the platform: see
//! `../run-qemu`.
#![no_std]
#![no_main]

use core::mem::MaybeUninit;
use cortex_m_rt::entry;
use rae_board::Engine;
use rae_firmware::Mps2An386;
use robot::Domain;

#[entry]
fn main() -> ! {
    // The engine's place, in .bss: `rae_board::run` builds the engine into it.
    static mut ENGINE: MaybeUninit<Engine<Domain>> = MaybeUninit::uninit();
    rae_board::run::<Mps2An386, Domain>(ENGINE)
}
