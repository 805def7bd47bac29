//! The engine's step with a live trace, a method of the link: what a board's loop
//! ([`Link::run_ticks`]) calls instead of [`Rae::step`](crate::Rae::step), and the whole
//! free run with it ([`Link::run_live`]).

use crate::acting::engine::Engine;
use crate::acting::trace::Trace;
use crate::wire::codec::WireDomain;
use crate::wire::free::Clock;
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

impl<D: WireDomain, X: Transport, const INBOX: usize, const FLIGHT: usize, const WINDOW: usize>
    Link<D, X, INBOX, FLIGHT, WINDOW>
{
    /// [`Link::run_free`] with the live trace `live` (and `also`): one [`Link::step_live`] a
    /// tick until the peer says the run is over, then the events still in the ring sent, a
    /// tick's budget at each tick of `clock` (at most one tick per byte the ring holds, so a
    /// peer gone silent cannot keep the engine here). Returns the steps taken.
    pub fn run_live<const RING: usize>(
        &mut self,
        engine: &mut impl Engine<D>,
        live: &mut LiveTrace<D, RING>,
        also: &mut impl Trace<D>,
        clock: &mut impl Clock,
    ) -> u32 {
        let steps = self.run_ticks(clock, |link| {
            link.step_live(engine, live, also);
        });
        let mut now = crate::Platform::now(self).unwrap_or(0);
        let mut left = RING;
        while live.waiting() > 0 && left > 0 {
            if clock.tick() {
                now = now.wrapping_add(1);
                Trace::<D>::tick(live, now);
                live.flush(self.transport());
                left -= 1;
            }
        }
        steps
    }
}
