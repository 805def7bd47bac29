//! A firmware built to stall: it acts in the fetch domain, feeding the watchdog once per
//! engine step, and after [`STALL_AFTER`] steps spins without feeding it, as a step that never
//! ends would. The watchdog resets the board; the next boot finds the marker its NMI handler
//! left, reports the stall over semihosting and exits QEMU with status 0. A reset that never
//! comes exits with `watchdog::NOT_RESET`; a boot that finds no stall where one was due, 1.
#![no_std]
#![no_main]

use core::hint::black_box;
use cortex_m_rt::entry;
use domains::fetch::{Command, Domain as Fetch, State, Task, C2, R1};
use rae_core::{CommandId, Input, Platform, Rae};
use rae_firmware::watchdog;

/// Steps fed before the stall.
const STALL_AFTER: u32 = 40;

/// The watchdog's period here: 20 ms of its clock, so the test is quick.
const PERIOD: u32 = watchdog::CLOCK_HZ / 50;

/// A platform that takes every command and never answers, with a task to hand over first.
struct Silent(Option<Task>);

impl Platform<Fetch> for Silent {
    type Error = core::convert::Infallible;
    fn trigger(&mut self, _: CommandId, _: &Command) -> Result<(), Self::Error> {
        Ok(())
    }
    fn poll(&mut self) -> Option<Input<Fetch>> {
        self.0.take().map(Input::Task)
    }
}

#[entry]
fn main() -> ! {
    if watchdog::boot_report().is_some() {
        watchdog::exit(0);
    }
    watchdog::say(&[b"stall: first boot, watchdog started\n"]);
    watchdog::start(PERIOD);
    let mut rae: Rae<Fetch, 4, 16> = Rae::new(State::default());
    let mut platform = Silent(Some(Task::Fetch { r: R1, c: C2 }));
    for _ in 0..STALL_AFTER {
        rae.step(&mut platform, &mut ());
        watchdog::feed();
    }
    let mut digits = [0u8; 10];
    watchdog::say(&[
        b"stall: ",
        watchdog::decimal(STALL_AFTER, &mut digits),
        b" steps fed; now stalling\n",
    ]);
    // The stall: a loop the watchdog is not fed in.
    loop {
        black_box(&rae);
    }
}
