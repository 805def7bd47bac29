//! The deterministic test harness (feature `harness`): the engine stepped in time with a
//! simulating peer over a [`Link`], so a run over a wire is the same, tick for tick, as the
//! in-process one.

use crate::acting::engine::Engine;
use crate::acting::trace::Trace;
use crate::wire::codec::WireDomain;
use crate::wire::link::Link;
use crate::wire::message::Message;
use crate::wire::transport::Transport;

/// Pumps in a row with no frame after which the harness takes the peer as gone and returns:
/// the wait for a `Sync` has a bound (tens of seconds on a host, seconds under QEMU).
pub const IDLE_PUMPS: u32 = 1 << 24;

impl<D: WireDomain, X: Transport, const INBOX: usize, const FLIGHT: usize, const WINDOW: usize>
    Link<D, X, INBOX, FLIGHT, WINDOW>
{
    /// Runs `engine` in lockstep with a simulating peer: wait for the peer's `Sync { step }`,
    /// take one engine step, tick the link, answer `Sync { step }`; until the peer says the run
    /// is over ([`Message::End`], answered too), or until [`IDLE_PUMPS`] pumps in a row bring
    /// nothing. Returns the steps taken. A `Sync` is taken once every sequenced message its
    /// sender sent before it has arrived, so a step sees all the inputs of its tick even when
    /// some were lost and sent again. A `Sync` for the step just taken means the answer was
    /// lost: it is answered again, and no step is taken twice. The host's lockstep runs
    /// (sockets, the CAN loopback, SLCAN) go through this one loop; a board runs
    /// [`Link::run_free`].
    pub fn run_lockstep(&mut self, engine: &mut impl Engine<D>, trace: &mut impl Trace<D>) -> u32 {
        let _ = self.hello();
        let mut steps = 0;
        let mut last = None;
        loop {
            let mut mark = None;
            let mut idle = 0;
            while mark.is_none() {
                let frames = self.counters().frames;
                self.pump_with(|m| match m {
                    Message::Sync { step, .. } => {
                        mark = Some(Some(*step));
                        true
                    }
                    Message::End { .. } => {
                        mark = Some(None);
                        true
                    }
                    _ => false,
                });
                idle = if self.counters().frames == frames {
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
                let _ = self.end();
                return steps;
            };
            if last != Some(step) {
                engine.step(self, trace);
                self.tick();
                steps += 1;
                last = Some(step);
            }
            let _ = self.sync(step);
        }
    }
}
