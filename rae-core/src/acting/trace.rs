//! What the engine reports as it acts.
//!
//! Every push, pop, command, status, retry and outcome goes through [`Trace::record`], whose
//! default does nothing: the firmware passes `()` and pays nothing, the host renders the events
//! as a log or a refinement tree.

use crate::acting::domain::{Domain, Failure, RangeError};
use crate::acting::engine::StackId;
use crate::acting::platform::{CommandId, ErrorKind, Outcome, Status};
use crate::acting::reserve::Reserved;

/// A capacity of the engine that ran out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Capacity {
    /// No room for another refinement stack on the agenda.
    Stacks,
    /// No room for another entry on a refinement stack.
    Depth,
    /// No room for another method instance in an entry's `tried` set.
    Tried,
    /// No room for another command in flight.
    Commands,
}

impl core::fmt::Display for Capacity {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Capacity::Stacks => "agenda full (STACKS)",
            Capacity::Depth => "refinement stack full (DEPTH)",
            Capacity::Tried => "tried set full (TRIED)",
            Capacity::Commands => "commands in flight full (COMMANDS)",
        })
    }
}

/// One thing the engine did, in the slides' words.
#[derive(Debug)]
#[non_exhaustive]
pub enum Event<'a, D: Domain> {
    /// `read τ in the input stream`.
    Read {
        /// The external task or event read.
        task: &'a D::Task,
    },
    /// A method instance was chosen for a task and pushed onto a stack; `depth` 0 is the
    /// external task's entry. `retry` says it was chosen by `Retry`.
    Push {
        /// The stack.
        stack: StackId,
        /// The entry's position from the bottom of the stack.
        depth: usize,
        /// The task being refined.
        task: &'a D::Task,
        /// The instance chosen.
        method: &'a D::Method,
        /// Whether `Retry` chose it.
        retry: bool,
    },
    /// A body assigned a state variable and ξ was updated.
    Assign {
        /// The stack.
        stack: StackId,
        /// The assignment.
        fact: &'a D::Fact,
    },
    /// A command was triggered.
    Trigger {
        /// The stack.
        stack: StackId,
        /// The command's id.
        id: CommandId,
        /// The command.
        command: &'a D::Command,
    },
    /// `Progress` looked at a command's status.
    Status {
        /// The stack.
        stack: StackId,
        /// The command's id.
        id: CommandId,
        /// The status seen.
        status: Status,
    },
    /// A command could not be triggered; it counts as failed.
    TriggerFailed {
        /// The stack.
        stack: StackId,
        /// The command.
        command: &'a D::Command,
        /// Why.
        error: ErrorKind,
    },
    /// A body failed (`fail`, or a value out of range).
    Fail {
        /// The stack.
        stack: StackId,
        /// The failing instance.
        method: &'a D::Method,
        /// Why.
        failure: Failure,
    },
    /// A subtask had no applicable instance.
    NoCandidate {
        /// The stack.
        stack: StackId,
        /// The subtask.
        task: &'a D::Task,
    },
    /// `Retry(stack)`: the top entry was popped and its instance added to `tried`.
    Retry {
        /// The stack.
        stack: StackId,
        /// The task of the popped entry.
        task: &'a D::Task,
        /// The instance that failed.
        failed: &'a D::Method,
        /// How many instances of `task` have been tried, this one included.
        tried: usize,
    },
    /// A goal holds: its entry, and every entry above it, was popped as accomplished; for a
    /// goal that held before it was refined, nothing was pushed.
    GoalReached {
        /// The stack.
        stack: StackId,
        /// The goal.
        task: &'a D::Task,
    },
    /// A command was cancelled because its result is no longer wanted.
    Cancel {
        /// The stack.
        stack: StackId,
        /// The command's id.
        id: CommandId,
    },
    /// The top entry of a stack reached `concurrent!`: `count` sub-stacks, numbered from
    /// `first`, run its branches.
    Split {
        /// The stack that split.
        stack: StackId,
        /// The first sub-stack's id.
        first: StackId,
        /// How many branches.
        count: u8,
    },
    /// A branch ended; its sub-stack leaves the agenda.
    Joined {
        /// The sub-stack.
        stack: StackId,
    },
    /// The stack was suspended (`true`) or resumed (`false`) by the platform.
    Suspended {
        /// The stack.
        stack: StackId,
        /// Whether it is now suspended.
        suspended: bool,
    },
    /// A method instance that reserves objects (`reserves:`) was pushed: it holds them while
    /// its entry is on the stack.
    Claim {
        /// The stack.
        stack: StackId,
        /// The instance.
        method: &'a D::Method,
        /// The objects it holds; [`crate::acting::reserve::Names`] writes their names.
        objects: Reserved,
    },
    /// The entry of a method instance that reserved objects left its stack (done, failed and
    /// retried, cut, or cancelled with its stack): they are free again.
    Release {
        /// The stack.
        stack: StackId,
        /// The instance.
        method: &'a D::Method,
        /// The objects it held.
        objects: Reserved,
    },
    /// A body ran to its end and its entry was popped.
    Pop {
        /// The stack.
        stack: StackId,
        /// The finished instance.
        method: &'a D::Method,
    },
    /// The outcome of an external task or event (`output(...)`).
    Outcome {
        /// The stack, or `None` for a task that was never put on the agenda.
        stack: Option<StackId>,
        /// The external task or event.
        task: &'a D::Task,
        /// What became of it.
        outcome: Outcome,
    },
    /// A capacity ran out; the failure is handled as the slides handle a missing candidate.
    Capacity {
        /// The stack, if the capacity is a stack's.
        stack: Option<StackId>,
        /// Which capacity.
        capacity: Capacity,
    },
    /// The platform reported a fact; `Err` says it was rejected and ξ kept as it was.
    Fact {
        /// The fact.
        fact: &'a D::Fact,
        /// Whether it was applied.
        result: Result<(), RangeError>,
    },
    /// A status arrived for a command that is not in flight; it was dropped.
    UnknownStatus {
        /// The id it named.
        id: CommandId,
    },
}

/// Receives the engine's events.
pub trait Trace<D: Domain> {
    /// Called for every event, in order. The default ignores it.
    fn record(&mut self, event: &Event<'_, D>) {
        let _ = event;
    }

    /// The platform's clock reads `now` before the next step: for traces that stamp events.
    /// The default ignores it.
    fn tick(&mut self, now: u32) {
        let _ = now;
    }
}

/// The no-op trace.
impl<D: Domain> Trace<D> for () {}

/// A trace passed on by reference.
impl<D: Domain, T: Trace<D> + ?Sized> Trace<D> for &mut T {
    fn record(&mut self, event: &Event<'_, D>) {
        (**self).record(event);
    }

    fn tick(&mut self, now: u32) {
        (**self).tick(now);
    }
}

/// Two traces told the same events, the first first: a log on the host beside a live trace
/// over the link.
impl<D: Domain, A: Trace<D>, B: Trace<D>> Trace<D> for (A, B) {
    fn record(&mut self, event: &Event<'_, D>) {
        self.0.record(event);
        self.1.record(event);
    }

    fn tick(&mut self, now: u32) {
        self.0.tick(now);
        self.1.tick(now);
    }
}
