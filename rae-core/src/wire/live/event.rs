//! The trace events as they cross the wire: [`Live`], what it says ([`LiveEvent`]), and the
//! translation of the engine's [`Event`]s into them ([`live_event`]).

use crate::acting::domain::{Domain, Failure, InstanceId};
use crate::acting::engine::StackId;
use crate::acting::platform::{CommandId, ErrorKind, Outcome, Status};
use crate::acting::trace::{Capacity, Event};

/// The bits of an event's code byte that hold its kind.
pub const KIND_BITS: u32 = 5;

/// The most ticks the code byte itself says passed since the previous event; a longer wait is
/// a [`LiveEvent::Tick`] of its own.
pub const MAX_AFTER: u8 = (1 << (8 - KIND_BITS)) - 1;

/// The range error a host shows for a value refused on the engine: the variable's name does not
/// cross the wire, only the value.
pub const UNNAMED: &str = "a variable";

/// One trace event as it crosses the wire: the ticks since the previous event, and what
/// happened. Stacks are numbered by their id's low byte; the host unwraps them.
#[cfg(feature = "live")]
#[derive(Debug, PartialEq)]
pub struct Live<D: Domain> {
    /// Ticks since the previous event of the stream (at most [`MAX_AFTER`]).
    pub after: u8,
    /// What happened.
    pub event: LiveEventOf<D>,
}

/// Without the feature `live` a trace event cannot exist: the message kind is in the table, and
/// every match on a message drops its arm.
#[cfg(not(feature = "live"))]
#[derive(Debug, PartialEq)]
pub struct Live<D: Domain> {
    pub(super) never: core::convert::Infallible,
    _domain: core::marker::PhantomData<fn() -> D>,
}

impl<D: Domain> Clone for Live<D> {
    #[cfg(feature = "live")]
    fn clone(&self) -> Self {
        Live {
            after: self.after,
            event: self.event.clone(),
        }
    }

    #[cfg(not(feature = "live"))]
    fn clone(&self) -> Self {
        match self.never {}
    }
}

/// What a [`Live`] event says: the engine's [`Event`]s with what the host can rebuild left out
/// (the method instance on top of a stack), and two of the stream's own. `T`, `C`, `F`: the
/// domain's task, command and fact ([`LiveEventOf`]).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum LiveEvent<T, C, F> {
    /// The clock reads `now` (a wait longer than [`MAX_AFTER`] ticks).
    Tick {
        /// The tick.
        now: u32,
    },
    /// `count` events were dropped just before this point (the ring was full, or a send failed).
    Lost {
        /// How many.
        count: u16,
    },
    /// [`Event::Read`].
    Read {
        /// The task or event read.
        task: T,
    },
    /// [`Event::Push`]; the instance is rebuilt from `task` and `instance`.
    Push {
        /// The stack's low byte.
        stack: u8,
        /// The entry's depth.
        depth: u8,
        /// The instance's number.
        instance: InstanceId,
        /// The task being refined.
        task: T,
        /// Whether `Retry` chose it.
        retry: bool,
    },
    /// [`Event::Assign`].
    Assign {
        /// The stack's low byte.
        stack: u8,
        /// The assignment.
        fact: F,
    },
    /// [`Event::Trigger`]; command ids grow by one a trigger, so the low byte is enough.
    Trigger {
        /// The stack's low byte.
        stack: u8,
        /// The command id's low byte.
        id: u8,
        /// The command.
        command: C,
    },
    /// [`Event::Status`].
    Status {
        /// The stack's low byte.
        stack: u8,
        /// The command's id.
        id: CommandId,
        /// The status seen.
        status: Status,
    },
    /// [`Event::TriggerFailed`].
    TriggerFailed {
        /// The stack's low byte.
        stack: u8,
        /// The command.
        command: C,
        /// Why.
        error: ErrorKind,
    },
    /// [`Event::Fail`]: of the stack's top instance, or, on a sub-stack with no entry of its
    /// own, of the instance whose `concurrent!` branch it runs (a branch's body runs only when
    /// nothing is pushed above it, so the host tells the two apart).
    Fail {
        /// The stack's low byte.
        stack: u8,
        /// Why.
        why: Why,
        /// A range error's refused value (its variable's name does not cross the wire); 0 for
        /// the other failures.
        value: i32,
    },
    /// [`Event::NoCandidate`].
    NoCandidate {
        /// The stack's low byte.
        stack: u8,
        /// The subtask.
        task: T,
    },
    /// [`Event::Retry`] of the stack's top entry.
    Retry {
        /// The stack's low byte.
        stack: u8,
        /// Instances tried, this one included.
        tried: u8,
    },
    /// [`Event::GoalReached`].
    GoalReached {
        /// The stack's low byte.
        stack: u8,
        /// The goal.
        task: T,
    },
    /// [`Event::Cancel`].
    Cancel {
        /// The stack's low byte.
        stack: u8,
        /// The command's id.
        id: CommandId,
    },
    /// [`Event::Split`].
    Split {
        /// The stack's low byte.
        stack: u8,
        /// The first sub-stack's low byte.
        first: u8,
        /// How many branches.
        count: u8,
    },
    /// [`Event::Joined`].
    Joined {
        /// The sub-stack's low byte.
        stack: u8,
    },
    /// [`Event::Suspended`].
    Suspended {
        /// The stack's low byte.
        stack: u8,
        /// Whether it is now suspended.
        suspended: bool,
    },
    /// [`Event::Pop`] of the stack's top entry.
    Pop {
        /// The stack's low byte.
        stack: u8,
    },
    /// [`Event::Outcome`].
    Outcome {
        /// The stack's low byte, if it had one.
        stack: Option<u8>,
        /// What became of it.
        outcome: Outcome,
        /// The external task or event.
        task: T,
    },
    /// [`Event::Capacity`].
    Capacity {
        /// The stack's low byte, if the capacity is a stack's.
        stack: Option<u8>,
        /// Which capacity.
        capacity: Capacity,
    },
    /// [`Event::Fact`]; the host applies it to its ξ, which says again whether it fits.
    Fact {
        /// The fact.
        fact: F,
        /// Whether the engine applied it.
        applied: bool,
    },
    /// [`Event::UnknownStatus`].
    UnknownStatus {
        /// The id it named.
        id: CommandId,
    },
}

/// Why a body failed, as it crosses the wire: a [`Failure`] without its range error's value,
/// which [`LiveEvent::Fail`] carries beside it. Kept apart so an event stays a few bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Why {
    /// [`Failure::Fail`].
    Fail,
    /// [`Failure::Range`].
    Range,
    /// [`Failure::Overflow`].
    Overflow,
    /// [`Failure::GoalNotReached`].
    GoalNotReached,
    /// [`Failure::Branch`].
    Branch,
    /// [`Failure::Stopped`].
    Stopped,
}

impl Why {
    /// The wire's form of `failure`, and its range error's value (else 0).
    pub fn of(failure: &Failure) -> (Why, i32) {
        match failure {
            Failure::Range(e) => (Why::Range, e.value),
            Failure::Overflow => (Why::Overflow, 0),
            Failure::GoalNotReached => (Why::GoalNotReached, 0),
            Failure::Branch => (Why::Branch, 0),
            Failure::Stopped => (Why::Stopped, 0),
            _ => (Why::Fail, 0),
        }
    }

    /// The failure it stands for, a range error's variable named [`UNNAMED`].
    pub fn failure(self, value: i32) -> Failure {
        match self {
            Why::Fail => Failure::Fail,
            Why::Range => Failure::Range(crate::acting::domain::RangeError {
                what: UNNAMED,
                value,
            }),
            Why::Overflow => Failure::Overflow,
            Why::GoalNotReached => Failure::GoalNotReached,
            Why::Branch => Failure::Branch,
            Why::Stopped => Failure::Stopped,
        }
    }
}

/// The [`LiveEvent`] of domain `D`.
pub type LiveEventOf<D> =
    LiveEvent<<D as Domain>::Task, <D as Domain>::Command, <D as Domain>::Fact>;

/// A stack's number on the wire: its id's low byte.
fn low(stack: StackId) -> u8 {
    stack.0 as u8
}

/// The wire's form of `event`, or `None` for one the host does not need.
pub fn live_event<D: Domain>(event: &Event<'_, D>) -> Option<LiveEventOf<D>> {
    {
        use LiveEvent as L;
        Some(match event {
            Event::Read { task } => L::Read {
                task: (*task).clone(),
            },
            Event::Push {
                stack,
                depth,
                task,
                method,
                retry,
            } => L::Push {
                stack: low(*stack),
                // DEPTH is at most 255.
                depth: *depth as u8,
                instance: crate::Coroutine::instance(*method),
                task: (*task).clone(),
                retry: *retry,
            },
            Event::Assign { stack, fact } => L::Assign {
                stack: low(*stack),
                fact: (*fact).clone(),
            },
            Event::Trigger { stack, id, command } => L::Trigger {
                stack: low(*stack),
                id: id.0 as u8,
                command: (*command).clone(),
            },
            Event::Status { stack, id, status } => L::Status {
                stack: low(*stack),
                id: *id,
                status: *status,
            },
            Event::TriggerFailed {
                stack,
                command,
                error,
            } => L::TriggerFailed {
                stack: low(*stack),
                command: (*command).clone(),
                error: *error,
            },
            Event::Fail { stack, failure, .. } => {
                let (why, value) = Why::of(failure);
                L::Fail {
                    stack: low(*stack),
                    why,
                    value,
                }
            }
            Event::NoCandidate { stack, task } => L::NoCandidate {
                stack: low(*stack),
                task: (*task).clone(),
            },
            Event::Retry { stack, tried, .. } => L::Retry {
                stack: low(*stack),
                tried: (*tried).min(255) as u8,
            },
            _ => return live_event_more(event),
        })
    }
}

/// [`live_event`] of the events that end or change stacks.
fn live_event_more<D: Domain>(event: &Event<'_, D>) -> Option<LiveEventOf<D>> {
    {
        use LiveEvent as L;
        Some(match event {
            Event::GoalReached { stack, task } => L::GoalReached {
                stack: low(*stack),
                task: (*task).clone(),
            },
            Event::Cancel { stack, id } => L::Cancel {
                stack: low(*stack),
                id: *id,
            },
            Event::Split {
                stack,
                first,
                count,
            } => L::Split {
                stack: low(*stack),
                first: low(*first),
                count: *count,
            },
            Event::Joined { stack } => L::Joined { stack: low(*stack) },
            Event::Suspended { stack, suspended } => L::Suspended {
                stack: low(*stack),
                suspended: *suspended,
            },
            Event::Pop { stack, .. } => L::Pop { stack: low(*stack) },
            Event::Outcome {
                stack,
                task,
                outcome,
            } => L::Outcome {
                stack: stack.map(low),
                outcome: *outcome,
                task: (*task).clone(),
            },
            Event::Capacity { stack, capacity } => L::Capacity {
                stack: stack.map(low),
                capacity: *capacity,
            },
            Event::Fact { fact, result } => L::Fact {
                fact: (*fact).clone(),
                applied: result.is_ok(),
            },
            Event::UnknownStatus { id } => L::UnknownStatus { id: *id },
            #[allow(unreachable_patterns)]
            _ => return None,
        })
    }
}
