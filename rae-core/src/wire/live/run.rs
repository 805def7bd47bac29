//! The engine run with a live trace: one [`step`], and a board's [`free_run`].

use crate::acting::trace::Trace;
use crate::wire::codec::WireDomain;
use crate::wire::live::trace::{Flushed, LiveTrace};
use crate::wire::transport::Transport;

/// One engine step with a live trace over `link`: the trace told the link's clock, the step,
/// then the events sent within the budget. What a board's loop calls instead of
/// [`Rae::step`](crate::Rae::step).
pub fn step<
    D: WireDomain,
    X: Transport,
    T: Trace<D>,
    const RING: usize,
    const STACKS: usize,
    const DEPTH: usize,
    const TRIED: usize,
    const COMMANDS: usize,
    const INBOX: usize,
    const FLIGHT: usize,
    const WINDOW: usize,
>(
    rae: &mut crate::Rae<D, STACKS, DEPTH, TRIED, COMMANDS>,
    link: &mut crate::wire::link::Link<D, X, INBOX, FLIGHT, WINDOW>,
    live: &mut LiveTrace<D, RING>,
    also: &mut T,
) -> Flushed {
    let now = crate::Platform::now(link).unwrap_or(0);
    Trace::<D>::tick(live, now);
    also.tick(now);
    rae.step(link, &mut (&mut *also, &mut *live));
    live.flush(link.transport())
}

/// [`free_run`](crate::wire::free::free_run) with a live trace: its loop
/// ([`run_ticks`](crate::wire::free::run_ticks)), one [`step`] a tick. Returns the steps taken.
pub fn free_run<
    D: WireDomain,
    X: Transport,
    T: Trace<D>,
    C: crate::wire::free::Clock,
    const RING: usize,
    const STACKS: usize,
    const DEPTH: usize,
    const TRIED: usize,
    const COMMANDS: usize,
    const INBOX: usize,
    const FLIGHT: usize,
    const WINDOW: usize,
>(
    rae: &mut crate::Rae<D, STACKS, DEPTH, TRIED, COMMANDS>,
    link: &mut crate::wire::link::Link<D, X, INBOX, FLIGHT, WINDOW>,
    live: &mut LiveTrace<D, RING>,
    also: &mut T,
    clock: &mut C,
) -> u32 {
    crate::wire::free::run_ticks(link, clock, |link| {
        step(rae, link, live, also);
    })
}
