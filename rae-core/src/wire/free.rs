//! Free-running: the engine steps on its own clock, and the platform answers when it answers.
//! Between two ticks the link is pumped, so statuses and facts are taken as they come; at each
//! tick the engine takes one step and the link moves on (liveness, retransmission, hellos,
//! a heartbeat). This is how a board runs the engine; [`crate::wire::lockstep`] is the
//! deterministic harness for tests.

use crate::acting::engine::Rae;
use crate::acting::trace::Trace;
use crate::wire::link::Link;
use crate::wire::message::{Message, WireDomain};
use crate::wire::transport::Transport;

/// A board's clock, as the engine needs it.
pub trait Clock {
    /// Whether a tick has passed since the last call (a timer that wrapped).
    fn tick(&mut self) -> bool;
}

/// Runs `rae` over `link` on `clock`: one step a tick, the link pumped in between, until the
/// peer says the run is over (a [`Message::End`], answered). Returns the steps taken.
pub fn free_run<
    D: WireDomain,
    X: Transport,
    T: Trace<D>,
    C: Clock,
    const STACKS: usize,
    const DEPTH: usize,
    const TRIED: usize,
    const COMMANDS: usize,
    const INBOX: usize,
    const FLIGHT: usize,
    const WINDOW: usize,
>(
    rae: &mut Rae<D, STACKS, DEPTH, TRIED, COMMANDS>,
    link: &mut Link<D, X, INBOX, FLIGHT, WINDOW>,
    trace: &mut T,
    clock: &mut C,
) -> u32 {
    run_ticks(link, clock, |link| rae.step(link, trace))
}

/// The loop of [`free_run`], with `step` as each tick's work on the link (the engine's step,
/// traced as the caller likes): hello, then the link pumped between ticks, one `step` and one
/// link tick a tick, until the peer says the run is over. Returns the steps taken.
pub fn run_ticks<
    D: WireDomain,
    X: Transport,
    C: Clock,
    const INBOX: usize,
    const FLIGHT: usize,
    const WINDOW: usize,
>(
    link: &mut Link<D, X, INBOX, FLIGHT, WINDOW>,
    clock: &mut C,
    mut step: impl FnMut(&mut Link<D, X, INBOX, FLIGHT, WINDOW>),
) -> u32 {
    let _ = link.hello();
    let mut steps = 0u32;
    loop {
        let mut over = false;
        link.pump_with(|m| {
            over = matches!(m, Message::End);
            over
        });
        if over {
            let _ = link.end();
            return steps;
        }
        if clock.tick() {
            step(link);
            link.tick();
            steps = steps.wrapping_add(1);
        }
    }
}
