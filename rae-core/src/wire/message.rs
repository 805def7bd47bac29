//! The messages of the protocol, each described once in the [`messages!`] table below: its kind
//! byte, its fields and their types. The enum, the kind constants, the encoder, the decoder and
//! the largest size all come from that one table.

use crate::acting::domain::Domain;
use crate::acting::platform::{CommandId, Input, Outcome, Reason, Status};
use crate::wire::codec::{max, max_of, tagged, Codec, Full, Reader, Writer, TAG_SIZE};

/// A domain whose tasks, commands and facts have a wire encoding (the macros generate it), so
/// its messages can cross a link. Every such domain is one.
pub trait WireDomain: Domain<Task: Codec, Command: Codec, Fact: Codec> {}

impl<D: Domain<Task: Codec, Command: Codec, Fact: Codec>> WireDomain for D {}

/// What a [`Message::Control`] asks of an external task's stack.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// Drop it, cancelling its commands.
    Cancel,
    /// Stop progressing it.
    Suspend,
    /// Progress it again.
    Resume,
    /// Drop it if it is not accomplished at this tick of the platform's clock.
    Deadline(u32),
}

tagged!(Control {
    0 => Cancel,
    1 => Suspend,
    2 => Resume,
    3 => Deadline(at: u32),
});

tagged!(Outcome {
    0 => Accomplished,
    1 => FailedToAddress,
    2 => FailedToAccomplish,
    3 => Cancelled,
    4 => DeadlineMissed,
});

// A failure's reason is the status byte itself, so its tags start after running and done.
tagged!(Reason {
    2 => Platform(code: u8),
    3 => Precondition,
    4 => NoModel,
    5 => Timeout,
    6 => LinkLost,
    7 => Cancelled,
    8 => Untracked,
    9 => Refused,
});

/// The status byte of a running command.
const RUNNING: u8 = 0;
/// The status byte of a finished command; a failure's byte is its [`Reason`]'s tag.
const DONE: u8 = 1;

impl Codec for Status {
    const MAX_SIZE: usize = max(TAG_SIZE, Reason::MAX_SIZE);

    fn encode(&self, w: &mut Writer<'_>) -> Result<(), Full> {
        match self {
            Status::Running => w.u8(RUNNING),
            Status::Done => w.u8(DONE),
            Status::Failed(reason) => reason.encode(w),
        }
    }

    fn decode(r: &mut Reader<'_>) -> Option<Self> {
        match r.peek()? {
            RUNNING | DONE => Some(if r.u8()? == DONE {
                Status::Done
            } else {
                Status::Running
            }),
            _ => Reason::decode(r).map(Status::Failed),
        }
    }
}

/// Why bytes were not a message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DecodeError {
    /// The kind byte names no message.
    UnknownKind(u8),
    /// The fields did not decode (unknown variant, object of the wrong type, too short).
    BadFields(u8),
    /// Bytes were left after the message.
    TrailingBytes(u8),
}

/// Writes the message enum, its kind constants and its codec from the table of messages.
macro_rules! messages {
    ($(
        $(#[$doc:meta])*
        $kind:ident = $tag:literal => $name:ident
        $( { $( $(#[$fdoc:meta])* $f:ident : $ft:ty ),* $(,)? } )?
        $( ( $tf:ident : $tt:ty ) )?
    ),* $(,)?) => {
        /// One message of the protocol.
        #[derive(Clone, Debug, PartialEq)]
        pub enum Message<D: Domain> {
            $( $(#[$doc])* $name $( { $( $(#[$fdoc])* $f : $ft ),* } )? $( ($tt) )?, )*
        }

        /// The kind byte of each message, the first byte of its encoding.
        pub mod kind {
            $(
                #[doc = concat!("The kind of [`Message::", stringify!($name), "`](super::Message::", stringify!($name), ").")]
                pub const $kind: u8 = $tag;
            )*
            /// Every kind, in the table's order.
            pub const ALL: &[u8] = &[$($tag),*];
        }

        impl<D: WireDomain> Message<D> {
            /// The most bytes a message of this domain takes: its kind and its largest fields.
            pub const MAX_SIZE: usize = TAG_SIZE + max_of(&[
                $( 0 $($( + <$ft as Codec>::MAX_SIZE )*)? $( + <$tt as Codec>::MAX_SIZE )? ),*
            ]);

            /// The message's kind byte.
            pub fn kind(&self) -> u8 {
                match self {
                    $( Message::$name { .. } => kind::$kind, )*
                }
            }

            /// Writes the message; returns its length.
            pub fn encode(&self, buf: &mut [u8]) -> Result<usize, Full> {
                let mut w = Writer::new(buf);
                match self {
                    $( Message::$name $( { $($f),* } )? $( ($tf) )? => {
                        w.u8(kind::$kind)?;
                        $($( Codec::encode($f, &mut w)?; )*)?
                        $( Codec::encode($tf, &mut w)?; )?
                    } )*
                }
                Ok(w.len())
            }

            /// Reads one whole message from `bytes`.
            pub fn decode(bytes: &[u8]) -> Result<Self, DecodeError> {
                let mut r = Reader::new(bytes);
                let k = r.u8().ok_or(DecodeError::BadFields(0))?;
                let bad = DecodeError::BadFields(k);
                let m = match k {
                    $( kind::$kind => Message::$name
                        $( { $( $f: <$ft as Codec>::decode(&mut r).ok_or(bad)? ),* } )?
                        $( ( <$tt as Codec>::decode(&mut r).ok_or(bad)? ) )?, )*
                    other => return Err(DecodeError::UnknownKind(other)),
                };
                if r.remaining() != 0 {
                    return Err(DecodeError::TrailingBytes(k));
                }
                Ok(m)
            }
        }
    };
}

messages! {
    /// Sent first by both ends: the domain's hash; a peer with another hash is refused.
    HELLO = 1 => Hello {
        /// [`Domain::HASH`].
        hash: u32,
    },
    /// Engine → platform: start a command.
    TRIGGER = 2 => Trigger {
        /// The command's id.
        id: CommandId,
        /// The command.
        command: D::Command,
    },
    /// Platform → engine: a command's status.
    STATUS = 3 => Status {
        /// The command's id.
        id: CommandId,
        /// Its status.
        status: Status,
    },
    /// Platform → engine: a state update.
    FACT = 4 => Fact(fact: D::Fact),
    /// Platform → engine: a new external task or event.
    TASK = 5 => Task(task: D::Task),
    /// Engine → platform: what became of an external task; repeated until acknowledged.
    OUTCOME = 6 => Outcome {
        /// The outcome's sequence number.
        seq: u16,
        /// What became of it.
        outcome: Outcome,
        /// The external task or event.
        task: D::Task,
    },
    /// Platform → engine: outcome `seq` arrived.
    OUTCOME_ACK = 7 => OutcomeAck {
        /// The acknowledged sequence number.
        seq: u16,
    },
    /// Engine → platform: stop a running command.
    CANCEL = 8 => Cancel {
        /// The command's id.
        id: CommandId,
    },
    /// Either way: the link is alive.
    HEARTBEAT = 9 => Heartbeat {
        /// A counter.
        seq: u16,
    },
    /// Either way, in lockstep simulation: the sender finished step `step`.
    SYNC = 10 => Sync {
        /// The step.
        step: u32,
    },
    /// Platform → engine: control of an external task's progress.
    CONTROL = 11 => Control {
        /// What to do.
        control: Control,
        /// The external task or event.
        task: D::Task,
    },
}

impl<D: Domain> Message<D> {
    /// The message that carries a platform's input to the engine.
    pub fn from_input(input: Input<D>) -> Self {
        match input {
            Input::Task(task) => Message::Task(task),
            Input::Status(id, status) => Message::Status { id, status },
            Input::Fact(fact) => Message::Fact(fact),
            Input::Cancel(task) => Message::Control {
                control: Control::Cancel,
                task,
            },
            Input::Suspend(task) => Message::Control {
                control: Control::Suspend,
                task,
            },
            Input::Resume(task) => Message::Control {
                control: Control::Resume,
                task,
            },
            Input::Deadline(task, at) => Message::Control {
                control: Control::Deadline(at),
                task,
            },
        }
    }

    /// The engine's input a platform's message carries, if it carries one.
    pub fn into_input(self) -> Option<Input<D>> {
        Some(match self {
            Message::Status { id, status } => Input::Status(id, status),
            Message::Fact(fact) => Input::Fact(fact),
            Message::Task(task) => Input::Task(task),
            Message::Control { control, task } => match control {
                Control::Cancel => Input::Cancel(task),
                Control::Suspend => Input::Suspend(task),
                Control::Resume => Input::Resume(task),
                Control::Deadline(at) => Input::Deadline(task, at),
            },
            _ => return None,
        })
    }
}
