//! Runs built to reach the costliest `Progress` the bounds foresee, each step between two
//! marks, so `scripts/measure` finds the costliest step of each and prints it beside the
//! computed bound.
//!
//! - fetch, every command done and no fact ever coming: `search` finds the container nowhere
//!   and refines itself again, until the stack is full (`DEPTH`); the push that finds no room
//!   fails, and `Retry` pops every entry, scanning the instances of each one's task.
//! - fetch, every command failing: a `Retry` at each failure.
//! - docks (the slides' objects, docks in a line d1–d2–d3): `navigate(r1, d3)` from d1 goes
//!   through d2, but without facts `r1` never leaves d1: `m3_navigate` nests until the stack is
//!   full, then `Retry` pops all of it, scanning `navigate`'s instances each time,
//!   [`rae_core::RETRY_POPS`] entries per `Progress`.
//! - docks, every command failing, `put_in_pile(c1, p2)` from the same state: each failure
//!   scans `put_in_pile`'s many ground instances (robots, piles and docks left free).
//! - docks, both at once: `put_in_pile(c1, p3)` with `p3` at d3 loads `c1` at d1, then
//!   navigates to d3 as above until the stack is full; the last `Progress` of the unwinding
//!   pops three `navigate` entries and then `put_in_pile`'s, whose scan, finding no other
//!   candidate, is the costliest.
//!
//! Each run has one stack and at most one input per step, so a step is one `Progress` and at
//! most one input read: its bound is `PROGRESS_OPS + read()`.

use core::convert::Infallible;
use cortex_m_semihosting::hprintln;
use domains::docks::slides;
use domains::fetch;
use rae_board::measure::rae_measure_mark;
use rae_core::{CommandId, Domain, Input, Platform, Rae, Reason, Status};

/// The engine measured: the host's and the firmware's capacities.
type Engine<D> = Rae<D, 4, 16>;

/// Steps at most per run.
const MAX_STEPS: u32 = 200;

/// A platform that answers each command at the next poll, all done or all failed, and never
/// reports a fact.
struct Answering<D: Domain> {
    task: Option<D::Task>,
    last: Option<CommandId>,
    fail: bool,
}

impl<D: Domain> Platform<D> for Answering<D> {
    type Error = Infallible;
    fn trigger(&mut self, id: CommandId, _: &D::Command) -> Result<(), Infallible> {
        self.last = Some(id);
        Ok(())
    }
    fn poll(&mut self) -> Option<Input<D>> {
        if let Some(task) = self.task.take() {
            return Some(Input::Task(task));
        }
        let id = self.last.take()?;
        let status = if self.fail {
            Status::Failed(Reason::Platform(1))
        } else {
            Status::Done
        };
        Some(Input::Status(id, status))
    }
}

/// Steps `rae` on `task` until its agenda is empty, one mark before each step and one after the
/// last; prints the marks' range (counted from `first`) and the bound, and returns the next mark.
fn run<D: Domain>(name: &str, mut rae: Engine<D>, task: D::Task, fail: bool, first: u32) -> u32 {
    let mut platform = Answering::<D> {
        task: Some(task),
        last: None,
        fail,
    };
    let mut mark = first;
    for _ in 0..MAX_STEPS {
        rae_measure_mark(mark);
        mark += 1;
        rae.step(&mut platform, &mut ());
        if rae.is_idle() {
            break;
        }
    }
    rae_measure_mark(mark);
    let bound = Engine::<D>::PROGRESS_OPS.saturating_add(Engine::<D>::FIGURES.read());
    hprintln!("worst {} {} {} {}", name, first, mark, bound);
    mark + 1
}

/// The slides' s0, but with the docks in a line: d1–d2 and d2–d3 adjacent, d1–d3 not.
fn docks_line() -> slides::State {
    use slides::*;
    let mut s = State::default();
    let facts = [
        Fact::Loc { r: R1, value: D1 },
        Fact::Occupied { d: D1, value: true },
        Fact::Pos { c: C2, value: C3 },
        Fact::Pile { c: C1, value: P1 },
        Fact::Pile { c: C2, value: P2 },
        Fact::Pile { c: C3, value: P2 },
        Fact::Top { p: P1, value: C1 },
        Fact::Top { p: P2, value: C2 },
        Fact::At { p: P1, value: D1 },
        Fact::At { p: P2, value: D2 },
        Fact::At { p: P3, value: D2 },
        Fact::Adjacent {
            d: D1,
            e: D2,
            value: true,
        },
        Fact::Adjacent {
            d: D2,
            e: D1,
            value: true,
        },
        Fact::Adjacent {
            d: D2,
            e: D3,
            value: true,
        },
        Fact::Adjacent {
            d: D3,
            e: D2,
            value: true,
        },
    ];
    for f in &facts {
        let _ = s.apply(f);
    }
    s
}

/// [`docks_line`], with pile `p3` at d3, a pile the robot must drive to, and `r2` (nowhere)
/// holding `c3`, so that no other robot can be sent: the last scan finds no candidate.
fn docks_far() -> slides::State {
    use slides::*;
    let mut s = docks_line();
    let _ = s.apply(&Fact::At { p: P3, value: D3 });
    let _ = s.apply(&Fact::Cargo { r: R2, value: C3 });
    s
}

/// Every run, its marks numbered from `first`.
pub fn all(first: u32) {
    use fetch::{C2, R1};
    let fetch_task = fetch::Task::Fetch { r: R1, c: C2 };
    let mut m = first;
    m = run::<fetch::Domain>(
        "fetch-nested",
        Rae::new(fetch::State::default()),
        fetch_task,
        false,
        m,
    );
    m = run::<fetch::Domain>(
        "fetch-failing",
        Rae::new(fetch::State::default()),
        fetch_task,
        true,
        m,
    );
    let navigate = slides::Task::Navigate {
        r: slides::R1,
        d: slides::D3,
    };
    m = run::<slides::Domain>("docks-nested", Rae::new(docks_line()), navigate, false, m);
    let put = slides::Task::PutInPile {
        c: slides::C1,
        p: slides::P2,
    };
    m = run::<slides::Domain>("docks-failing", Rae::new(docks_line()), put, true, m);
    let far = slides::Task::PutInPile {
        c: slides::C1,
        p: slides::P3,
    };
    run::<slides::Domain>("docks-deep", Rae::new(docks_far()), far, false, m);
}
