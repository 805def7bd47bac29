//! The engine's step with a live trace, a method of the link: what a board's loop
//! ([`Link::run_ticks`]) calls instead of [`Rae::step`](crate::Rae::step).

use crate::acting::engine::Engine;
use crate::acting::trace::Trace;
use crate::wire::codec::WireDomain;
use crate::wire::link::Link;
use crate::wire::live::trace::{Flushed, LiveTrace};
use crate::wire::transport::Transport;

impl<D: WireDomain, X: Transport, const INBOX: usize, const FLIGHT: usize, const WINDOW: usize>
    Link<D, X, INBOX, FLIGHT, WINDOW>
{
    /// One step of `engine` over this link with the live trace `live` (and `also`, any other
    /// trace): the traces told the link's clock, the step, then the events sent within the
    /// budget. A board's free run with a live trace is
    /// `link.run_ticks(clock, |link| { link.step_live(engine, live, also); })`.
    pub fn step_live<const RING: usize>(
        &mut self,
        engine: &mut impl Engine<D>,
        live: &mut LiveTrace<D, RING>,
        also: &mut impl Trace<D>,
    ) -> Flushed {
        let now = crate::Platform::now(self).unwrap_or(0);
        Trace::<D>::tick(live, now);
        also.tick(now);
        engine.step(self, &mut (&mut *also, &mut *live));
        live.flush(self.transport())
    }
}
