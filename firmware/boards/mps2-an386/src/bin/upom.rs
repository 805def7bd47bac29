//! Instruction counts of UPOM on the Cortex-M4: one decision of `ROLLOUTS` rollouts for the
//! slippery docks' deliver(c1, d2), between two calls of `rae_measure_mark`, counted under QEMU
//! as `scripts/measure` counts its image's (one instruction per translation block); the
//! instructions per rollout are the count over `ROLLOUTS`, less the calibration.
#![no_std]
#![no_main]

use core::hint::black_box;
use cortex_m_rt::entry;
// The board's crate brings the panic handler.
use cortex_m_semihosting::{debug, hprintln};
use domains::slippery::{Domain as S, Fact, State, Task, C1, D1, D2, R1};
use rae_board::measure::rae_measure_mark;
use rae_core::plan::{Upom, Utility};
use rae_core::{Choose, Domain as _};
use rae_firmware as _;

/// Rollouts of the measured decision.
const ROLLOUTS: u32 = 100;

#[entry]
fn main() -> ! {
    rae_measure_mark(0);
    rae_measure_mark(1);
    let mut s = State::default();
    let _ = S::apply(&mut s, &Fact::Loc { r: R1, value: D1 });
    let _ = S::apply(&mut s, &Fact::Pos { c: C1, value: D1 });
    let task = Task::Deliver { c: C1, d: D2 };
    let mut upom: Upom<S, 16, 64> = Upom::new(ROLLOUTS, Utility::Success, 1);
    rae_measure_mark(2);
    let chosen = black_box(&mut upom).choose(black_box(&task), black_box(&s), &[]);
    rae_measure_mark(3);
    hprintln!(
        "upom: {} rollouts, {} nodes, chose {}, {} bytes",
        ROLLOUTS,
        upom.nodes_used(),
        chosen.is_some(),
        core::mem::size_of::<Upom<S, 16, 64>>()
    );
    debug::exit(debug::EXIT_SUCCESS);
    #[allow(clippy::empty_loop)]
    loop {}
}
