//! Instruction counts of UPOM on the Cortex-M4: one decision of `ROLLOUTS` rollouts for the
//! slippery docks' deliver(c1, d2) (marks 2 to 3), and one for its loaded navigate(r1, d2) with
//! m_deliver below it, whose rollouts go on through the rest of the task (marks 4 to 5), each
//! between two calls of `rae_measure_mark`, counted under QEMU as `scripts/measure` counts its
//! image's (one instruction per translation block); the instructions per rollout are the count
//! over `ROLLOUTS`, less the calibration (marks 0 to 1).
#![no_std]
#![no_main]

use core::hint::black_box;
use cortex_m_rt::entry;
// The board's crate brings the panic handler.
use cortex_m_semihosting::{debug, hprintln};
use domains::slippery::{Domain as S, Fact, Method, State, Task, C1, D1, D2, R1};
use rae_board::measure::rae_measure_mark;
use rae_core::plan::{Upom, Utility};
use rae_core::{Choose, Coroutine, Domain as _, Instances, Parents};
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
    // m_deliver(r1, c1, d2, d1) at its second navigate (navigate, load, navigate), loaded.
    let Some(mut parent) = Instances::<S>::new(&task, &s).next() else {
        debug::exit(debug::EXIT_FAILURE);
        #[allow(clippy::empty_loop)]
        loop {}
    };
    let _ = S::apply(&mut s, &Fact::Pos { c: C1, value: R1 });
    let _ = S::apply(&mut s, &Fact::Cargo { r: R1, value: C1 });
    for _ in 0..3 {
        let _ = parent.resume(&s);
    }
    let frames: &[Method] = core::slice::from_ref(&parent);
    let navigate = Task::Navigate { r: R1, d: D2 };
    let mut within: Upom<S, 16, 64> = Upom::new(ROLLOUTS, Utility::Efficiency, 1);
    rae_measure_mark(4);
    let chosen_within = black_box(&mut within).choose_within(
        black_box(&navigate),
        black_box(&s),
        &[],
        Parents::new(&frames),
    );
    rae_measure_mark(5);
    hprintln!(
        "upom: {} rollouts, {} nodes, chose {}, {} bytes; through m_deliver: {} nodes, chose {}",
        ROLLOUTS,
        upom.nodes_used(),
        chosen.is_some(),
        core::mem::size_of::<Upom<S, 16, 64>>(),
        within.nodes_used(),
        chosen_within.is_some(),
    );
    debug::exit(debug::EXIT_SUCCESS);
    #[allow(clippy::empty_loop)]
    loop {}
}
