//! A live view of the engine: its trace events sent over the link as they happen, compactly,
//! unreliably and within a budget, so a host can draw the refinement trees as they grow.
//!
//! [`LiveTrace`] is a [`Trace`] that encodes each event as a [`Message::Trace`] into a small
//! fixed ring of bytes; [`LiveTrace::flush`], called once a tick after the step, sends what the
//! ring holds, up to a [`Budget`] of events and bytes a tick. Nothing here waits or retries:
//! a trace message is not sequenced, so it is never acknowledged nor sent again, and an event
//! that finds the ring full is dropped and counted. The next event that finds room is preceded
//! by [`LiveEvent::Lost`] with the count, so the host knows where it missed some and how many.
//! The trace never changes what the engine does: it reads the events, and nothing reads it.
//!
//! An event is a code byte (the event's kind in the low [`KIND_BITS`], the ticks since the
//! previous event in the top bits), then its fields: a stack's number (its low byte), a method
//! instance's [`InstanceId`], a command's id, and the domain's own encoding of the task,
//! command or fact it names. Method instances are not encoded: the host rebuilds one from its
//! task and number ([`Domain::next_instance`] in its copy of ξ, which the `Assign` and `Fact`
//! events keep). Every kind fits the budget of the messages that already cross a classic CAN
//! frame: a push takes what a deadline takes (a task and four bytes), a trigger what a trigger
//! takes.
//!
//! The trace and its encoder are built with the feature `live`, the decoder with `live-read`
//! (the host's): an engine built without `live-read` refuses a trace message as not one of the
//! domain and pays no flash for reading one; without `live` a trace event cannot even be built
//! ([`Live`] is empty), so the message kind costs nothing.

// The trace's items are built with `live` only: without it, the links above name nothing.
#![cfg_attr(not(feature = "live"), allow(rustdoc::broken_intra_doc_links))]

use crate::acting::domain::{Domain, Failure, InstanceId};
use crate::acting::engine::StackId;
use crate::acting::platform::{CommandId, ErrorKind, Outcome, Status};
#[cfg(feature = "live")]
use crate::acting::trace::Trace;
use crate::acting::trace::{Capacity, Event};
use crate::wire::codec::{max_of, Codec, Full, Reader, Writer, TAG_SIZE};
#[cfg(feature = "live")]
use crate::wire::link::{Transport, MAX_MESSAGE};
#[cfg(feature = "live")]
use crate::wire::message::Message;
use crate::wire::message::WireDomain;
#[cfg(feature = "live")]
use heapless::Deque;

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
    never: core::convert::Infallible,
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

impl<D: WireDomain> Codec for Live<D> {
    /// The code byte and the largest event's fields: a push (stack, depth, instance, task), a
    /// trigger (stack, id, command), an assignment (stack, fact), a range failure (stack, tag,
    /// value), a tick.
    const MAX_SIZE: usize = TAG_SIZE
        + max_of(&[
            4 + <D::Task as Codec>::MAX_SIZE,
            2 + <D::Command as Codec>::MAX_SIZE,
            1 + <D::Fact as Codec>::MAX_SIZE,
            2 + <Status as Codec>::MAX_SIZE + 1,
            2 + 4,
            4,
        ]);

    #[cfg(feature = "live")]
    fn encode(&self, w: &mut Writer<'_>) -> Result<(), Full> {
        form::encode(self, w)
    }

    #[cfg(not(feature = "live"))]
    fn encode(&self, _: &mut Writer<'_>) -> Result<(), Full> {
        match self.never {}
    }

    #[cfg(feature = "live-read")]
    fn decode(r: &mut Reader<'_>) -> Option<Self> {
        form::decode(r)
    }

    /// Without the feature `live-read` no trace message is read: an engine has no use for one.
    #[cfg(not(feature = "live-read"))]
    fn decode(_: &mut Reader<'_>) -> Option<Self> {
        None
    }
}

/// The encoding, built with the feature `live`.
#[cfg(feature = "live")]
mod form {
    use super::*;

    /// The kind codes, the low [`KIND_BITS`] of an event's code byte.
    mod code {
        pub const TICK: u8 = 0;
        pub const LOST: u8 = 1;
        pub const READ: u8 = 2;
        pub const PUSH: u8 = 3;
        pub const PUSH_RETRY: u8 = 4;
        pub const ASSIGN: u8 = 5;
        pub const TRIGGER: u8 = 6;
        pub const STATUS: u8 = 7;
        pub const TRIGGER_FAILED: u8 = 8;
        pub const FAIL: u8 = 9;
        pub const NO_CANDIDATE: u8 = 10;
        pub const RETRY: u8 = 11;
        pub const GOAL: u8 = 12;
        pub const CANCEL: u8 = 13;
        pub const SPLIT: u8 = 14;
        pub const JOINED: u8 = 15;
        pub const SUSPENDED: u8 = 16;
        pub const RESUMED: u8 = 17;
        pub const POP: u8 = 18;
        pub const OUTCOME: u8 = 19;
        pub const OUTCOME_UNSTACKED: u8 = 20;
        pub const CAPACITY: u8 = 21;
        pub const CAPACITY_AGENDA: u8 = 22;
        pub const FACT: u8 = 23;
        pub const FACT_REJECTED: u8 = 24;
        pub const UNKNOWN_STATUS: u8 = 25;
    }

    const ERROR_BUSY: u8 = 0;
    const ERROR_LINK: u8 = 1;
    const ERROR_OTHER: u8 = 2;

    const FAILURE_FAIL: u8 = 0;
    const FAILURE_RANGE: u8 = 1;
    const FAILURE_OVERFLOW: u8 = 2;
    const FAILURE_GOAL: u8 = 3;
    const FAILURE_BRANCH: u8 = 4;
    const FAILURE_STOPPED: u8 = 5;

    /// The kind code of `event`.
    fn code_of<T, C, F>(event: &LiveEvent<T, C, F>) -> u8 {
        use LiveEvent as L;
        match event {
            L::Tick { .. } => code::TICK,
            L::Lost { .. } => code::LOST,
            L::Read { .. } => code::READ,
            L::Push { retry: false, .. } => code::PUSH,
            L::Push { retry: true, .. } => code::PUSH_RETRY,
            L::Assign { .. } => code::ASSIGN,
            L::Trigger { .. } => code::TRIGGER,
            L::Status { .. } => code::STATUS,
            L::TriggerFailed { .. } => code::TRIGGER_FAILED,
            L::Fail { .. } => code::FAIL,
            L::NoCandidate { .. } => code::NO_CANDIDATE,
            L::Retry { .. } => code::RETRY,
            L::GoalReached { .. } => code::GOAL,
            L::Cancel { .. } => code::CANCEL,
            L::Split { .. } => code::SPLIT,
            L::Joined { .. } => code::JOINED,
            L::Suspended {
                suspended: true, ..
            } => code::SUSPENDED,
            L::Suspended { .. } => code::RESUMED,
            L::Pop { .. } => code::POP,
            L::Outcome { stack: Some(_), .. } => code::OUTCOME,
            L::Outcome { .. } => code::OUTCOME_UNSTACKED,
            L::Capacity { stack: Some(_), .. } => code::CAPACITY,
            L::Capacity { .. } => code::CAPACITY_AGENDA,
            L::Fact { applied: true, .. } => code::FACT,
            L::Fact { .. } => code::FACT_REJECTED,
            L::UnknownStatus { .. } => code::UNKNOWN_STATUS,
        }
    }

    pub(super) fn encode<D: WireDomain>(live: &Live<D>, w: &mut Writer<'_>) -> Result<(), Full> {
        use LiveEvent as L;
        let kind = code_of(&live.event);
        w.u8(kind | (live.after.min(MAX_AFTER) << KIND_BITS))?;
        match &live.event {
            L::Tick { now } => w.u32(*now),
            L::Lost { count } => w.u16(*count),
            L::Read { task } => task.encode(w),
            L::Push {
                stack,
                depth,
                instance,
                task,
                ..
            } => {
                w.put(&[*stack, *depth])?;
                w.u16(instance.0)?;
                task.encode(w)
            }
            L::Assign { stack, fact } => {
                w.u8(*stack)?;
                fact.encode(w)
            }
            L::Trigger { stack, id, command } => {
                w.put(&[*stack, *id])?;
                command.encode(w)
            }
            L::Status { stack, id, status } => {
                w.u8(*stack)?;
                id.encode(w)?;
                status.encode(w)
            }
            L::TriggerFailed {
                stack,
                command,
                error,
            } => {
                w.u8(*stack)?;
                command.encode(w)?;
                w.u8(match error {
                    ErrorKind::Busy => ERROR_BUSY,
                    ErrorKind::Link => ERROR_LINK,
                    _ => ERROR_OTHER,
                })
            }
            L::Fail { stack, why, value } => {
                w.u8(*stack)?;
                match why {
                    Why::Range => {
                        w.u8(FAILURE_RANGE)?;
                        w.u32(*value as u32)
                    }
                    Why::Overflow => w.u8(FAILURE_OVERFLOW),
                    Why::GoalNotReached => w.u8(FAILURE_GOAL),
                    Why::Branch => w.u8(FAILURE_BRANCH),
                    Why::Stopped => w.u8(FAILURE_STOPPED),
                    Why::Fail => w.u8(FAILURE_FAIL),
                }
            }
            L::NoCandidate { stack, task } | L::GoalReached { stack, task } => {
                w.u8(*stack)?;
                task.encode(w)
            }
            other => encode_more::<D>(other, w),
        }
    }

    /// [`encode`]'s fields of the events that end or change stacks.
    fn encode_more<D: WireDomain>(event: &LiveEventOf<D>, w: &mut Writer<'_>) -> Result<(), Full> {
        use LiveEvent as L;
        match event {
            L::Retry { stack, tried } => w.put(&[*stack, *tried]),
            L::Cancel { stack, id } => {
                w.u8(*stack)?;
                id.encode(w)
            }
            L::Split {
                stack,
                first,
                count,
            } => w.put(&[*stack, *first, *count]),
            L::Joined { stack } | L::Suspended { stack, .. } | L::Pop { stack } => w.u8(*stack),
            L::Outcome {
                stack,
                outcome,
                task,
            } => {
                if let Some(s) = stack {
                    w.u8(*s)?;
                }
                outcome.encode(w)?;
                task.encode(w)
            }
            L::Capacity { stack, capacity } => {
                if let Some(s) = stack {
                    w.u8(*s)?;
                }
                w.u8(*capacity as u8)
            }
            L::Fact { fact, .. } => fact.encode(w),
            L::UnknownStatus { id } => id.encode(w),
            // The others are written by `encode`.
            _ => Ok(()),
        }
    }

    #[cfg(feature = "live-read")]
    pub(super) fn decode<D: WireDomain>(r: &mut Reader<'_>) -> Option<Live<D>> {
        use LiveEvent as L;
        let byte = r.u8()?;
        let after = byte >> KIND_BITS;
        let event = match byte & ((1 << KIND_BITS) - 1) {
            code::TICK => L::Tick { now: r.u32()? },
            code::LOST => L::Lost { count: r.u16()? },
            code::READ => L::Read {
                task: Codec::decode(r)?,
            },
            k @ (code::PUSH | code::PUSH_RETRY) => L::Push {
                stack: r.u8()?,
                depth: r.u8()?,
                instance: InstanceId(r.u16()?),
                task: Codec::decode(r)?,
                retry: k == code::PUSH_RETRY,
            },
            code::ASSIGN => L::Assign {
                stack: r.u8()?,
                fact: Codec::decode(r)?,
            },
            code::TRIGGER => L::Trigger {
                stack: r.u8()?,
                id: r.u8()?,
                command: Codec::decode(r)?,
            },
            code::STATUS => L::Status {
                stack: r.u8()?,
                id: Codec::decode(r)?,
                status: Codec::decode(r)?,
            },
            code::TRIGGER_FAILED => L::TriggerFailed {
                stack: r.u8()?,
                command: Codec::decode(r)?,
                error: match r.u8()? {
                    ERROR_BUSY => ErrorKind::Busy,
                    ERROR_LINK => ErrorKind::Link,
                    ERROR_OTHER => ErrorKind::Other,
                    _ => return None,
                },
            },
            code::FAIL => {
                let stack = r.u8()?;
                let why = match r.u8()? {
                    FAILURE_FAIL => Why::Fail,
                    FAILURE_RANGE => Why::Range,
                    FAILURE_OVERFLOW => Why::Overflow,
                    FAILURE_GOAL => Why::GoalNotReached,
                    FAILURE_BRANCH => Why::Branch,
                    FAILURE_STOPPED => Why::Stopped,
                    _ => return None,
                };
                let value = if why == Why::Range {
                    r.u32()? as i32
                } else {
                    0
                };
                L::Fail { stack, why, value }
            }
            code::NO_CANDIDATE => L::NoCandidate {
                stack: r.u8()?,
                task: Codec::decode(r)?,
            },
            k => decode_more::<D>(k, r)?,
        };
        Some(Live { after, event })
    }

    /// [`decode`]'s fields of the events that end or change stacks, by kind code `k`.
    #[cfg(feature = "live-read")]
    fn decode_more<D: WireDomain>(k: u8, r: &mut Reader<'_>) -> Option<LiveEventOf<D>> {
        use LiveEvent as L;
        Some(match k {
            code::RETRY => L::Retry {
                stack: r.u8()?,
                tried: r.u8()?,
            },
            code::GOAL => L::GoalReached {
                stack: r.u8()?,
                task: Codec::decode(r)?,
            },
            code::CANCEL => L::Cancel {
                stack: r.u8()?,
                id: Codec::decode(r)?,
            },
            code::SPLIT => L::Split {
                stack: r.u8()?,
                first: r.u8()?,
                count: r.u8()?,
            },
            code::JOINED => L::Joined { stack: r.u8()? },
            k @ (code::SUSPENDED | code::RESUMED) => L::Suspended {
                stack: r.u8()?,
                suspended: k == code::SUSPENDED,
            },
            code::POP => L::Pop { stack: r.u8()? },
            k @ (code::OUTCOME | code::OUTCOME_UNSTACKED) => L::Outcome {
                stack: if k == code::OUTCOME {
                    Some(r.u8()?)
                } else {
                    None
                },
                outcome: Codec::decode(r)?,
                task: Codec::decode(r)?,
            },
            k @ (code::CAPACITY | code::CAPACITY_AGENDA) => L::Capacity {
                stack: if k == code::CAPACITY {
                    Some(r.u8()?)
                } else {
                    None
                },
                capacity: match r.u8()? {
                    0 => Capacity::Stacks,
                    1 => Capacity::Depth,
                    2 => Capacity::Tried,
                    3 => Capacity::Commands,
                    _ => return None,
                },
            },
            k @ (code::FACT | code::FACT_REJECTED) => L::Fact {
                fact: Codec::decode(r)?,
                applied: k == code::FACT,
            },
            code::UNKNOWN_STATUS => L::UnknownStatus {
                id: Codec::decode(r)?,
            },
            _ => return None,
        })
    }
}

#[cfg(feature = "live")]
/// How much of the link a live trace may take a tick. A message larger than `bytes` is dropped
/// (and counted) rather than sent, so `bytes` should be at least the domain's largest message
/// ([`Message::MAX_SIZE`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// The most events sent a tick.
    pub events: u16,
    /// The most bytes of encoded messages sent a tick (before framing).
    pub bytes: u16,
}

#[cfg(feature = "live")]
impl Budget {
    /// No limit beyond the ring's size.
    pub const UNLIMITED: Budget = Budget {
        events: u16::MAX,
        bytes: u16::MAX,
    };
}

#[cfg(feature = "live")]
/// What one [`LiveTrace::flush`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Flushed {
    /// Events sent.
    pub events: u16,
    /// Bytes of encoded messages sent.
    pub bytes: u16,
    /// Events left in the ring for later ticks.
    pub waiting: u16,
}

#[cfg(feature = "live")]
/// A [`Trace`] that sends the engine's events over a link (see the [module](self)): `RING`
/// bytes of encoded messages wait to be sent, each behind its length byte.
pub struct LiveTrace<D: Domain, const RING: usize = 64> {
    ring: Deque<u8, RING>,
    /// Events in the ring.
    queued: u16,
    budget: Budget,
    /// The clock, as the last [`Trace::tick`] said.
    now: u32,
    /// The tick of the last event put in the ring.
    last: u32,
    /// Events dropped since the last [`LiveEvent::Lost`] went into the ring.
    pending_lost: u16,
    /// Events dropped in all.
    dropped: u32,
    /// Events put in the ring in all.
    recorded: u32,
    /// The tick and what the budget has spent of it.
    spent: (u32, Flushed),
    _domain: core::marker::PhantomData<fn() -> D>,
}

#[cfg(feature = "live")]
impl<D: WireDomain, const RING: usize> Default for LiveTrace<D, RING> {
    fn default() -> Self {
        Self::new(Budget::UNLIMITED)
    }
}

#[cfg(feature = "live")]
impl<D: WireDomain, const RING: usize> LiveTrace<D, RING> {
    /// An empty trace that sends at most `budget` a tick.
    pub const fn new(budget: Budget) -> Self {
        const {
            assert!(
                Message::<D>::MAX_SIZE < 256 && RING > Message::<D>::MAX_SIZE,
                "the ring must hold the largest message and its length byte"
            )
        };
        LiveTrace {
            ring: Deque::new(),
            queued: 0,
            budget,
            now: 0,
            last: 0,
            pending_lost: 0,
            dropped: 0,
            recorded: 0,
            spent: (
                0,
                Flushed {
                    events: 0,
                    bytes: 0,
                    waiting: 0,
                },
            ),
            _domain: core::marker::PhantomData,
        }
    }

    /// Events dropped so far: the ring was full, or a send failed.
    pub fn dropped(&self) -> u32 {
        self.dropped
    }

    /// Events put in the ring so far (the stream's own `Tick` and `Lost` included).
    pub fn recorded(&self) -> u32 {
        self.recorded
    }

    /// Events waiting in the ring.
    pub fn waiting(&self) -> u16 {
        self.queued
    }

    /// Encodes `event` into `buf`, returning its length.
    fn encode(after: u8, event: LiveEventOf<D>, buf: &mut [u8]) -> Option<usize> {
        Message::<D>::Trace(Live { after, event }).encode(buf).ok()
    }

    /// Puts one encoded message in the ring (the caller made sure it has room).
    fn push(&mut self, bytes: &[u8]) {
        let _ = self.ring.push_back(bytes.len() as u8);
        for &b in bytes {
            let _ = self.ring.push_back(b);
        }
        self.queued = self.queued.saturating_add(1);
        self.recorded = self.recorded.wrapping_add(1);
    }

    /// Puts `event` in the ring with what must come before it (a long wait's `Tick`, the count
    /// of events dropped), or drops and counts it if they do not all fit. With no event, puts
    /// the count alone, if there is one and room for it.
    fn put(&mut self, event: Option<LiveEventOf<D>>) {
        let delta = self.now.wrapping_sub(self.last);
        let tick = (delta > u32::from(MAX_AFTER)).then_some(LiveEvent::Tick { now: self.now });
        let lost = (self.pending_lost > 0).then_some(LiveEvent::Lost {
            count: self.pending_lost,
        });
        let mut after = if tick.is_some() { 0 } else { delta as u8 };
        // The tick and the count are small: their own little buffers; the event gets one of the
        // largest message's size, and the ring takes all three or none.
        let (mut small, mut big) = ([[0u8; 8]; 2], [0u8; MAX_MESSAGE]);
        let mut lens = [0usize; 3];
        for (k, part) in [tick, lost].into_iter().enumerate() {
            if let (Some(part), Some(buf)) = (part, small.get_mut(k)) {
                match Self::encode(after, part, buf) {
                    Some(n) => lens[k] = n,
                    None => return self.lose(u16::from(event.is_some())),
                }
                after = 0;
            }
        }
        let has_event = event.is_some();
        if let Some(event) = event {
            match Self::encode(after, event, &mut big) {
                Some(n) => lens[2] = n,
                None => return self.lose(1),
            }
        }
        let need: usize = lens.iter().filter(|n| **n > 0).map(|n| n + 1).sum();
        if (!has_event && self.pending_lost == 0) || RING - self.ring.len() < need {
            return self.lose(u16::from(has_event));
        }
        for (k, buf) in [&small[0][..], &small[1][..], &big[..]]
            .into_iter()
            .enumerate()
        {
            if let Some(bytes) = lens
                .get(k)
                .and_then(|n| buf.get(..*n))
                .filter(|b| !b.is_empty())
            {
                self.push(bytes);
            }
        }
        self.pending_lost = 0;
        self.last = self.now;
    }

    fn lose(&mut self, count: u16) {
        self.pending_lost = self.pending_lost.saturating_add(count);
        self.dropped = self.dropped.saturating_add(u32::from(count));
    }

    /// Sends what the ring holds over `transport`, oldest first, as far as this tick's budget
    /// allows (several calls in one tick share it); the rest waits for the next tick. A send
    /// that fails drops its event, counted; nothing is ever sent twice.
    pub fn flush<T: Transport>(&mut self, transport: &mut T) -> Flushed {
        if self.spent.0 != self.now {
            self.spent = (self.now, Flushed::default());
        }
        let mut spent = self.spent.1;
        let mut buf = [0u8; MAX_MESSAGE];
        while let Some(&len) = self.ring.front() {
            let len = usize::from(len);
            let bytes = u16::try_from(len).unwrap_or(u16::MAX);
            let over = spent.bytes.saturating_add(bytes) > self.budget.bytes;
            if spent.events >= self.budget.events || (over && bytes <= self.budget.bytes) {
                break;
            }
            let _ = self.ring.pop_front();
            for slot in buf.iter_mut().take(len) {
                *slot = self.ring.pop_front().unwrap_or(0);
            }
            self.queued = self.queued.saturating_sub(1);
            // What no tick's budget could ever send is dropped, so the stream goes on.
            let sent = if bytes > self.budget.bytes {
                Err(ErrorKind::Busy)
            } else {
                transport.send(buf.get(..len).unwrap_or(&[]))
            };
            match sent {
                Ok(()) => {
                    spent.events += 1;
                    spent.bytes = spent.bytes.saturating_add(bytes);
                }
                Err(_) => self.lose(1),
            }
        }
        // Drops are told even when no event follows them.
        if self.pending_lost > 0 {
            self.put(None);
        }
        spent.waiting = self.queued;
        self.spent.1 = spent;
        spent
    }
}

#[cfg(feature = "live")]
impl<D: WireDomain, const RING: usize> Trace<D> for LiveTrace<D, RING> {
    fn record(&mut self, event: &Event<'_, D>) {
        if let Some(e) = live_event(event) {
            self.put(Some(e));
        }
    }

    fn tick(&mut self, now: u32) {
        self.now = now;
    }
}

#[cfg(feature = "live")]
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

#[cfg(feature = "live")]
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
