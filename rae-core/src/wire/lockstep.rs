//! The deterministic test harness: the engine stepped in time with a simulating peer over a
//! [`Link`], so a run over a wire is the same, tick for tick, as the in-process one.

use crate::acting::engine::Rae;
use crate::acting::trace::Trace;
use crate::wire::link::{Link, Transport};
use crate::wire::message::{Message, WireDomain};

/// The `Sync` step that tells the engine the run is over.
pub const END: u32 = u32::MAX;

/// Runs `rae` in lockstep with a simulating peer: wait for the peer's `Sync { step }`, take one
/// engine step, tick the link, answer `Sync { step }`; until the peer sends [`END`], which is
/// answered too. Returns the steps taken. A `Sync` for the step just taken means the answer was
/// lost: it is answered again, and no step is taken twice. The firmware and the host's tests
/// run the engine through this one loop.
pub fn lockstep<
    D: WireDomain,
    X: Transport,
    T: Trace<D>,
    const STACKS: usize,
    const DEPTH: usize,
    const TRIED: usize,
    const COMMANDS: usize,
    const INBOX: usize,
    const FLIGHT: usize,
    const OUTCOMES: usize,
>(
    rae: &mut Rae<D, STACKS, DEPTH, TRIED, COMMANDS>,
    link: &mut Link<D, X, INBOX, FLIGHT, OUTCOMES>,
    trace: &mut T,
) -> u32 {
    let _ = link.hello();
    let mut steps = 0;
    let mut last = None;
    loop {
        let mut mark = None;
        while mark.is_none() {
            link.pump_with(|m| match m {
                Message::Sync { step, .. } => {
                    mark = Some(*step);
                    true
                }
                _ => false,
            });
        }
        let step = mark.unwrap_or(END);
        if step == END {
            let _ = link.sync(step);
            return steps;
        }
        if last != Some(step) {
            rae.step(link, trace);
            link.tick();
            steps += 1;
            last = Some(step);
        }
        let _ = link.sync(step);
    }
}
