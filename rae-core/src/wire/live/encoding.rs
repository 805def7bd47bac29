//! The bytes of a trace event: a code byte (kind and ticks since the previous event), then the
//! event's fields; written with the feature `live`, read with `live-read`.

use crate::acting::platform::Status;
use crate::wire::codec::{max_of, Codec, Full, Reader, WireDomain, Writer, TAG_SIZE};
use crate::wire::live::event::Live;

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
    use crate::acting::platform::ErrorKind;
    use crate::wire::codec::{Codec, Full, WireDomain, Writer};
    use crate::wire::live::event::{Live, LiveEvent, LiveEventOf, Why, KIND_BITS, MAX_AFTER};
    #[cfg(feature = "live-read")]
    use {
        crate::acting::domain::InstanceId, crate::acting::trace::Capacity,
        crate::wire::codec::Reader,
    };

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
