//! The messages of the protocol, each described once in the `messages!` table below: its kind
//! byte, its fields and their types. The enum, the kind constants, the encoder, the decoder and
//! the largest size all come from that one table.

use crate::acting::domain::Domain;
use crate::acting::platform::{CommandId, Input, Outcome, Reason, Status};
pub use crate::wire::codec::WireDomain;
use crate::wire::codec::{max, max_of, tagged, Codec, Full, Reader, Writer, TAG_SIZE};

/// What a [`Message::Control`] asks of an external task's stack.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// Drop it, cancelling its commands.
    Cancel,
    /// Stop progressing it.
    Suspend,
    /// Progress it again.
    Resume,
}

// A deadline is a message of its own ([`Message::Deadline`]): with its tag inside a control it
// would not fit a classic CAN frame beside the sequence header.
tagged!(Control {
    0 => Cancel,
    1 => Suspend,
    2 => Resume,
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
    10 => Restarted,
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

    /// Inline: a status frame is the message the link decodes most, and running and done, the
    /// statuses it carries most, are one byte read and compared; a reason's fields are read out
    /// of line, by the code that [`Option<Reason>`] shares.
    #[inline]
    fn decode(r: &mut Reader<'_>) -> Option<Self> {
        // Running and done are the status byte alone; anything else is a reason's tag.
        Some(match r.u8()? {
            RUNNING => Status::Running,
            DONE => Status::Done,
            tag => Status::Failed(Reason::decode_tagged(tag, r)?),
        })
    }
}

/// Why an outcome came about, when a command's failure says: written as a status is, no
/// reason as running's byte and a reason as a failure's, so one codec serves both (a second
/// one measured 350 bytes more firmware flash).
impl Codec for Option<Reason> {
    const MAX_SIZE: usize = Status::MAX_SIZE;

    fn encode(&self, w: &mut Writer<'_>) -> Result<(), Full> {
        match *self {
            None => Status::Running,
            Some(reason) => Status::Failed(reason),
        }
        .encode(w)
    }

    fn decode(r: &mut Reader<'_>) -> Option<Self> {
        // Running's byte is no reason; done's is no reason's tag, so it is refused.
        match r.u8()? {
            RUNNING => Some(None),
            tag => Reason::decode_tagged(tag, r).map(Some),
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

/// What a sequenced message carries between its kind byte and its fields, in one byte: the
/// session's tag (so nothing of an old session is taken in a new one) in the top
/// [`TAG_BITS`], the sender's sequence number in the low [`SEQ_BITS`]. One byte, not two: a
/// classic CAN frame has room for no more beside the largest message (a deadline).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Header {
    /// The session's tag (below `1 << TAG_BITS`).
    pub tag: u8,
    /// The sender's sequence number (below `1 << SEQ_BITS`), one a message, per direction.
    pub seq: u8,
}

/// The bits of a header's sequence number.
pub const SEQ_BITS: u32 = 5;
/// The bits of a header's session tag.
pub const TAG_BITS: u32 = 8 - SEQ_BITS;
/// The mask of a sequence number.
pub const SEQ_MASK: u8 = (1 << SEQ_BITS) - 1;

impl Header {
    /// The header's byte.
    pub fn byte(self) -> u8 {
        (self.tag << SEQ_BITS) | (self.seq & SEQ_MASK)
    }

    /// The header a byte carries.
    pub fn from_byte(b: u8) -> Self {
        Header {
            tag: b >> SEQ_BITS,
            seq: b & SEQ_MASK,
        }
    }
}

/// An end's identity for one boot (its session number on the wire): fresh at every start, from
/// what the board has (a boot counter kept across resets, a hardware RNG, a timer's value),
/// never 0, which means "none". Sixteen bits, so a random one repeats once in 65,536 boots and a
/// counter not for 65,535; a restart that does come back with the same number is still noticed
/// (its hello names no peer, which renumbers the session:
/// [`Greeting::lost`](crate::wire::session::Greeting::lost)).
pub type Incarnation = u16;

/// The bytes of a [`Header`].
pub const HEADER_SIZE: usize = 1;

/// `true` for a table line marked `[sequenced]`.
macro_rules! sequenced {
    () => {
        false
    };
    (sequenced) => {
        true
    };
}

/// Writes the message enum, its kind constants and its codec from the table of messages.
macro_rules! messages {
    ($(
        $(#[$doc:meta])*
        $kind:ident = $tag:literal $([$seq:ident])? => $name:ident
        $( { $( $(#[$fdoc:meta])* $f:ident : $ft:ty ),* $(,)? } )?
        $( ( $tf:ident : $tt:ty ) )?
    ),* $(,)?) => {
        /// One message of the protocol.
        #[derive(Debug, PartialEq)]
        pub enum Message<D: Domain> {
            $( $(#[$doc])* $name $( { $( $(#[$fdoc])* $f : $ft ),* } )? $( ($tt) )?, )*
        }

        // By hand: a derive would ask `D` itself to be `Clone`, not only its types.
        impl<D: Domain> Clone for Message<D> {
            fn clone(&self) -> Self {
                match self {
                    $( Message::$name $( { $($f),* } )? $( ($tf) )? =>
                        Message::$name $( { $( $f: $f.clone() ),* } )? $( ($tf.clone()) )?, )*
                }
            }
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
            /// The most bytes a message of this domain takes: its kind, its header if it is
            /// sequenced, and its largest fields.
            pub const MAX_SIZE: usize = TAG_SIZE + max_of(&[
                $( HEADER_SIZE * (sequenced!($($seq)?) as usize)
                    $($( + <$ft as Codec>::MAX_SIZE )*)? $( + <$tt as Codec>::MAX_SIZE )? ),*
            ]);

            /// The message's kind byte.
            pub fn kind(&self) -> u8 {
                match self {
                    $( Message::$name { .. } => kind::$kind, )*
                }
            }

            /// Writes the message, a sequenced one with a zero header; returns its length.
            pub fn encode(&self, buf: &mut [u8]) -> Result<usize, Full> {
                self.encode_with(Header::default(), buf)
            }

            /// Writes the message, a sequenced one with `header`; returns its length.
            pub fn encode_with(&self, header: Header, buf: &mut [u8]) -> Result<usize, Full> {
                let mut w = Writer::new(buf);
                // The kind and the header written once, before the fields: written in each
                // arm, they took a test of the writer's room per message kind.
                w.u8(self.kind())?;
                if self.is_sequenced() {
                    w.u8(header.byte())?;
                }
                match self {
                    $( Message::$name $( { $($f),* } )? $( ($tf) )? => {
                        $($( Codec::encode($f, &mut w)?; )*)?
                        $( Codec::encode($tf, &mut w)?; )?
                    } )*
                }
                Ok(w.len())
            }

            /// Reads one whole message from `bytes`, its header dropped.
            pub fn decode(bytes: &[u8]) -> Result<Self, DecodeError> {
                Self::decode_with(bytes).map(|(_, m)| m)
            }

            /// Reads one whole message from `bytes`, and its header if it is sequenced.
            pub fn decode_with(bytes: &[u8]) -> Result<(Option<Header>, Self), DecodeError> {
                let mut r = Reader::new(bytes);
                let k = r.u8().ok_or(DecodeError::BadFields(0))?;
                let bad = DecodeError::BadFields(k);
                let mut header = None;
                let m = match k {
                    $( kind::$kind => {
                        if sequenced!($($seq)?) {
                            header = Some(Header::from_byte(r.u8().ok_or(bad)?));
                        }
                        Message::$name
                        $( { $( $f: <$ft as Codec>::decode(&mut r).ok_or(bad)? ),* } )?
                        $( ( <$tt as Codec>::decode(&mut r).ok_or(bad)? ) )?
                    } )*
                    other => return Err(DecodeError::UnknownKind(other)),
                };
                if r.remaining() != 0 {
                    return Err(DecodeError::TrailingBytes(k));
                }
                Ok((header, m))
            }

            /// Whether the message is sequenced: numbered, acknowledged and resent until it is.
            // Out of line: inlined into the encoder, the compiler split the header's write
            // into the arms again.
            #[inline(never)]
            pub fn is_sequenced(&self) -> bool {
                match self {
                    $( Message::$name { .. } => sequenced!($($seq)?), )*
                }
            }
        }
    };
}

messages! {
    /// Sent by both ends until the session is open: the domain's hash (a peer with another is
    /// refused), the sender's session number and the peer's as the sender knows it (0: none yet).
    HELLO = 1 => Hello {
        /// [`Domain::HASH`].
        hash: u32,
        /// The sender's session number, fresh at each start (never 0).
        session: Incarnation,
        /// The receiver's session number as the sender knows it; 0 if it knows none.
        peer: Incarnation,
    },
    /// Engine → platform: start a command.
    TRIGGER = 2 [sequenced] => Trigger {
        /// The command's id.
        id: CommandId,
        /// The command.
        command: D::Command,
    },
    /// Platform → engine: a command's status.
    STATUS = 3 [sequenced] => Status {
        /// The command's id.
        id: CommandId,
        /// Its status.
        status: Status,
    },
    /// Platform → engine: a state update.
    FACT = 4 [sequenced] => Fact(fact: D::Fact),
    /// Platform → engine: a new external task or event.
    TASK = 5 [sequenced] => Task(task: D::Task),
    /// Engine → platform: what became of an external task.
    OUTCOME = 6 [sequenced] => Outcome {
        /// What became of it.
        outcome: Outcome,
        /// The external task or event.
        task: D::Task,
        /// For a failure after a command of the task's failed or was refused, why the latest
        /// one did ([`Platform::report_why`](crate::Platform::report_why)): a platform can tell
        /// a lost link or a timeout from its own failure codes.
        why: Option<Reason>,
    },
    /// Either way: every sequenced message before `next` arrived (cumulative).
    ACK = 7 => Ack {
        /// The session's tag.
        tag: u8,
        /// The sequence number the receiver expects next.
        next: u8,
    },
    /// Engine → platform: stop a running command.
    CANCEL = 8 [sequenced] => Cancel {
        /// The command's id.
        id: CommandId,
    },
    /// Either way: the link is alive.
    HEARTBEAT = 9 => Heartbeat {
        /// A counter.
        seq: u16,
    },
    /// Either way, in lockstep simulation: the sender finished step `step`, after the
    /// sequenced messages before `next`; the receiver takes it once it has all of them.
    SYNC = 10 => Sync {
        /// The step.
        step: u32,
        /// The sender's next sequence number when it said it.
        next: u8,
    },
    /// Platform → engine: control of an external task's progress.
    CONTROL = 11 [sequenced] => Control {
        /// What to do.
        control: Control,
        /// The external task or event.
        task: D::Task,
    },
    /// Platform → engine: drop an external task not accomplished at tick `at` of the
    /// platform's clock.
    DEADLINE = 12 [sequenced] => Deadline {
        /// The tick.
        at: u32,
        /// The external task or event.
        task: D::Task,
    },
    /// Platform → engine: an external task asked again after the session was renumbered (the
    /// engine restarted, or one end lost the other): taken as [`Message::Task`] unless the
    /// engine still has it open, so a task is never run twice for a loss.
    TASK_AGAIN = 14 [sequenced] => TaskAgain(task: D::Task),
    /// Engine → host: one trace event for a live view ([`crate::wire::live`]); never
    /// sequenced, acknowledged nor sent again. Written and read with the feature `live` only.
    TRACE = 13 => Trace(event: crate::wire::live::event::Live<D>),
    /// Either way: the run is over. The engine answers with its own and stops; the platform's
    /// end says it again until the answer comes (or the engine is gone). It carries the
    /// session's 16-bit key (and its frame is bound to it too: on serial its check, on CAN its
    /// identifier), so an end from an earlier session, or a stranger's frame on a CAN bus,
    /// ends no run: one in 65,536 random ones could.
    // Kind 0: a CAN identifier's four kind bits hold no other free one (15 is `auth`'s split).
    END = 0 => End {
        /// The session's key ([`crate::wire::session::Session::key`]).
        key: u16,
    },
}

impl<D: WireDomain> Message<D> {
    /// Whether the message belongs to a session, so it is bound to the session's key on the
    /// wire ([`crate::wire::Transport::bind`]) and refused when it is not: a sequenced one or
    /// an acknowledgement or the end of a run. Hellos, heartbeats, syncs and trace events are
    /// not.
    pub fn is_session(&self) -> bool {
        matches!(self, Message::Ack { .. } | Message::End { .. }) || self.is_sequenced()
    }
}

impl<D: Domain> Message<D> {
    /// Whether the message is still true after the session is renumbered, so it is sent again
    /// under new numbers: an outcome, a fact, a control or a deadline (about a task, not a
    /// command). Triggers, cancellations and statuses belong to commands, which a loss fails
    /// at the engine and cancels at the platform; tasks are asked again from the platform's
    /// ledger ([`Message::TaskAgain`]).
    pub fn survives(&self) -> bool {
        matches!(
            self,
            Message::Outcome { .. }
                | Message::Fact(_)
                | Message::Control { .. }
                | Message::Deadline { .. }
        )
    }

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
            Input::Deadline(task, at) => Message::Deadline { at, task },
        }
    }

    /// The engine's input a platform's message carries, if it carries one.
    pub fn into_input(self) -> Option<Input<D>> {
        Some(match self {
            Message::Status { id, status } => Input::Status(id, status),
            Message::Fact(fact) => Input::Fact(fact),
            Message::Task(task) | Message::TaskAgain(task) => Input::Task(task),
            Message::Control { control, task } => match control {
                Control::Cancel => Input::Cancel(task),
                Control::Suspend => Input::Suspend(task),
                Control::Resume => Input::Resume(task),
            },
            Message::Deadline { at, task } => Input::Deadline(task, at),
            _ => return None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A status and a reason decode from the status byte read once: running and done alone, a
    /// failure's byte as its reason's tag; as a reason, running's byte is none and done's none
    /// of them.
    #[test]
    fn a_status_byte_decodes_as_a_status_and_as_a_reason() {
        let decode = |bytes: &[u8]| {
            let mut r = Reader::new(bytes);
            (Status::decode(&mut r), r.remaining())
        };
        assert_eq!(decode(&[RUNNING]), (Some(Status::Running), 0));
        assert_eq!(decode(&[DONE, 7]), (Some(Status::Done), 1));
        assert_eq!(
            decode(&[2, 9]),
            (Some(Status::Failed(Reason::Platform(9))), 0)
        );
        assert_eq!(decode(&[5]), (Some(Status::Failed(Reason::Timeout)), 0));
        assert_eq!(decode(&[2]).0, None);
        assert_eq!(decode(&[11]).0, None);
        assert_eq!(decode(&[]).0, None);

        let why = |bytes: &[u8]| Option::<Reason>::decode(&mut Reader::new(bytes));
        assert_eq!(why(&[RUNNING]), Some(None));
        assert_eq!(why(&[DONE]), None);
        assert_eq!(why(&[6]), Some(Some(Reason::LinkLost)));
        assert_eq!(why(&[2, 1]), Some(Some(Reason::Platform(1))));
    }
}
