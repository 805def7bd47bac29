//! Instruction counts on the Cortex-M4: the engine's `Progress` and the link's frame decoding,
//! each run `RUNS` times between two calls of `rae_measure_mark` (`rae_board::measure`), then the
//! runs built to be worst (worst.rs). `scripts/measure` runs this image under
//! QEMU with one instruction per translation block and counts the instructions executed between
//! the marks.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use domains::fetch::Domain as Fetch;
use rae_board::measure::{self, RUNS};
use rae_core::Rae;
// The board's crate brings the panic handler.
use rae_firmware as _;

mod worst;

#[entry]
fn main() -> ! {
    measure::progress_and_decode();

    worst::all(10);

    hprintln!("runs {}", RUNS);
    hprintln!(
        "size_of Rae<fetch, 4, 16> {}",
        core::mem::size_of::<Rae<Fetch, 4, 16>>()
    );
    hprintln!(
        "size_of Link<fetch, Serial<uart, 32>, 32> {}",
        core::mem::size_of::<
            rae_core::wire::link::Link<Fetch, rae_core::wire::serial::Serial<Silent2, 32>, 32>,
        >()
    );
    debug::exit(debug::EXIT_SUCCESS);
    #[allow(clippy::empty_loop)]
    loop {}
}

/// A stand-in byte stream of the UART's size (zero), to size the link as the firmware has it.
struct Silent2;
impl embedded_io::ErrorType for Silent2 {
    type Error = core::convert::Infallible;
}
impl embedded_io::Read for Silent2 {
    fn read(&mut self, _: &mut [u8]) -> Result<usize, Self::Error> {
        Ok(0)
    }
}
impl embedded_io::ReadReady for Silent2 {
    fn read_ready(&mut self) -> Result<bool, Self::Error> {
        Ok(false)
    }
}
impl embedded_io::Write for Silent2 {
    fn write(&mut self, b: &[u8]) -> Result<usize, Self::Error> {
        Ok(b.len())
    }
    fn flush(&mut self) -> Result<(), Self::Error> {
        Ok(())
    }
}
