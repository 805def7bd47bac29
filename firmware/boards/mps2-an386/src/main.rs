//! The fetch domain acting on the no_std engine, on mps2-an386's Cortex-M4, talking to its
//! execution platform over UART0.
//!
//! The engine runs free on SysTick: a step every 10 ms, the UART pumped in between. The host
//! (`lab qemu run`) plays the platform: it sends tasks, statuses and facts as its simulator
//! produces them and answers triggers when they come. When the host says the run is over, the
//! firmware prints its stack's high-water mark and exits QEMU through semihosting with status 0.
#![no_std]
#![no_main]

use core::mem::MaybeUninit;
use cortex_m_rt::entry;
use domains::fetch::Domain as Fetch;
use rae_board::Engine;
use rae_firmware::Mps2An386;

#[entry]
fn main() -> ! {
    // Where the engine is built, in .bss (see `rae_board::run`).
    static mut ENGINE: MaybeUninit<Engine<Fetch>> = MaybeUninit::uninit();
    rae_board::run::<Mps2An386, Fetch>(ENGINE)
}
