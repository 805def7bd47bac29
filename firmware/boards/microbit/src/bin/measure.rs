//! Instruction counts on the Cortex-M0: the engine's `Progress` and the link's frame decoding,
//! as on the M4 (`rae_board::measure`), counted by `scripts/measure microbit` under QEMU
//! `-M microbit`.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
// The board's crate brings the panic handler.
use rae_microbit as _;

#[entry]
fn main() -> ! {
    rae_board::measure::progress_and_decode();
    rae_board::host::exit(0)
}
