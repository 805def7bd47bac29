//! What a run loop drives: an engine of any capacities, as one trait, so a loop (a board's free
//! run, the simulator's run, the lockstep harness) names one type for it, not the engine's four
//! capacities.

use crate::acting::domain::Domain;
use crate::acting::engine::{Choose, Rae};
use crate::acting::platform::Platform;
use crate::acting::trace::Trace;

/// An engine that steps against a platform: [`Rae`] of any capacities.
pub trait Engine<D: Domain> {
    /// One iteration of the outer loop ([`Rae::step`]).
    fn step<P: Platform<D>, T: Trace<D>>(&mut self, platform: &mut P, trace: &mut T);
    /// One iteration, choosing method instances with `chooser` ([`Rae::step_with`]).
    fn step_with<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        platform: &mut P,
        trace: &mut T,
        chooser: &mut C,
    );
    /// Whether the agenda is empty ([`Rae::is_idle`]).
    fn is_idle(&self) -> bool;
}

impl<
        D: Domain,
        const STACKS: usize,
        const DEPTH: usize,
        const TRIED: usize,
        const COMMANDS: usize,
    > Engine<D> for Rae<D, STACKS, DEPTH, TRIED, COMMANDS>
{
    fn step<P: Platform<D>, T: Trace<D>>(&mut self, platform: &mut P, trace: &mut T) {
        Rae::step(self, platform, trace);
    }

    fn step_with<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        platform: &mut P,
        trace: &mut T,
        chooser: &mut C,
    ) {
        Rae::step_with(self, platform, trace, chooser);
    }

    fn is_idle(&self) -> bool {
        Rae::is_idle(self)
    }
}
