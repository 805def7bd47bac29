//! The deterministic test harness: the engine stepped in time with a simulating peer over a
//! [`Link`], so a run over a wire is the same, tick for tick, as the in-process one.

use crate::acting::engine::Rae;
use crate::acting::trace::Trace;
use crate::wire::link::Link;
use crate::wire::message::{Message, WireDomain};
use crate::wire::transport::Transport;

/// Pumps in a row with no frame after which the harness takes the peer as gone and returns:
/// the wait for a `Sync` has a bound (tens of seconds on a host, seconds under QEMU).
pub const IDLE_PUMPS: u32 = 1 << 24;

/// Runs `rae` in lockstep with a simulating peer: wait for the peer's `Sync { step }`, take one
/// engine step, tick the link, answer `Sync { step }`; until the peer says the run is over
/// ([`Message::End`], answered too), or until [`IDLE_PUMPS`] pumps in a row bring nothing.
/// Returns the steps taken.
/// A `Sync` is taken once every sequenced message its sender sent before it has arrived, so a
/// step sees all the inputs of its tick even when some were lost and sent again. A `Sync` for
/// the step just taken means the answer was lost: it is answered again, and no step is taken
/// twice. The host's lockstep runs (sockets, the CAN loopback, SLCAN) go through this one loop;
/// a board runs [`crate::wire::free::free_run`].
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
        let mut idle = 0;
        while mark.is_none() {
            let frames = link.counters().frames;
            link.pump_with(|m| match m {
                Message::Sync { step, .. } => {
                    mark = Some(Some(*step));
                    true
                }
                Message::End => {
                    mark = Some(None);
                    true
                }
                _ => false,
            });
            idle = if link.counters().frames == frames {
                idle + 1
            } else {
                0
            };
            if idle >= IDLE_PUMPS {
                return steps;
            }
        }
        // `Some(None)`: the run is over.
        let Some(Some(step)) = mark else {
            let _ = link.end();
            return steps;
        };
        if last != Some(step) {
            rae.step(link, trace);
            link.tick();
            steps += 1;
            last = Some(step);
        }
        let _ = link.sync(step);
    }
}
