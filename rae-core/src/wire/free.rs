//! Free-running: the engine steps on its own clock, and the platform answers when it answers.
//! Between two ticks the link is pumped, so statuses and facts are taken as they come; at each
//! tick the engine takes one step and the link moves on (liveness, retransmission, hellos,
//! a heartbeat). This is how a board runs the engine ([`Link::run_free`]); the lockstep harness
//! (feature `harness`) is the deterministic one for tests.

use crate::acting::engine::Engine;
use crate::acting::trace::Trace;
use crate::wire::codec::WireDomain;
use crate::wire::link::Link;
use crate::wire::message::Message;
use crate::wire::transport::Transport;

/// A board's clock, as the engine needs it.
pub trait Clock {
    /// Whether a tick has passed since the last call (a timer that wrapped).
    fn tick(&mut self) -> bool;
}

impl<D: WireDomain, X: Transport, const INBOX: usize, const FLIGHT: usize, const WINDOW: usize>
    Link<D, X, INBOX, FLIGHT, WINDOW>
{
    /// Runs `engine` over this link on `clock`: one step a tick, the link pumped in between,
    /// until the peer says the run is over (a [`Message::End`], answered). Returns the steps
    /// taken.
    pub fn run_free(
        &mut self,
        engine: &mut impl Engine<D>,
        trace: &mut impl Trace<D>,
        clock: &mut impl Clock,
    ) -> u32 {
        self.run_ticks(clock, |link| engine.step(link, trace))
    }

    /// The loop of [`Link::run_free`], with `step` as each tick's work on the link (the
    /// engine's step, traced as the caller likes: with a live trace, `Link::step_live`): hello, then the link pumped between ticks, one `step`
    /// and one link tick a tick, until the peer says the run is over. Returns the steps taken.
    pub fn run_ticks(&mut self, clock: &mut impl Clock, mut step: impl FnMut(&mut Self)) -> u32 {
        let _ = self.hello();
        let mut steps = 0u32;
        loop {
            let mut over = false;
            self.pump_with(|m| {
                over = matches!(m, Message::End { .. });
                over
            });
            if over {
                let _ = self.end();
                return steps;
            }
            if clock.tick() {
                step(self);
                self.tick();
                steps = steps.wrapping_add(1);
            }
        }
    }
}
