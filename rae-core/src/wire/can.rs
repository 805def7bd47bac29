//! The CAN transport: a message in one classic CAN data frame when it fits, else in a few;
//! the frames of a session bound to it in their identifiers; several nodes on one bus.
//!
//! # Identifiers
//! Every identifier starts with the same 11 bits, the message kind in the top 4 and the
//! sender's node number in the low 7. On a CAN bus the lowest identifier wins arbitration, so
//! the kind is the priority: across all the bus's nodes, an end of run (0) goes first, then
//! hellos (1), triggers (2), statuses (3), facts (4), tasks (5), outcomes (6), acknowledgements
//! (7), cancels (8), heartbeats (9), syncs (10), controls (11), deadlines (12), tasks asked
//! again (14), and last trace events (13) and the MAC's split trailers (15, `wire::auth`, feature
//! `secoc`): a live view can fill a bus and delay no status nor outcome. Within a
//! kind the lower node wins. A standard and an extended frame with the same 11 bits: the
//! standard one wins. Three shapes, told apart by the IDE bit and, in an extended identifier,
//! bit 17:
//!
//! | frame | bits 28..18 (or 10..0) | bit 17 | bits 16..0 |
//! |---|---|---|---|
//! | standard, 11 bits: a message of no session | kind (4), node (7) | | |
//! | extended: a message of a session, one frame | kind (4), node (7) | 0 | 0, the session key (16) |
//! | extended: a segment of a longer message | kind (4), node (7) | 1 | counter (3), seal (8), index (3), last (3) |
//!
//! # One frame
//! A message of at most 9 bytes (its kind and 8 more) goes in one frame: the data is the message
//! without its kind byte. Every message of the shipped domains fits so.
//!
//! # Bound to the session
//! A message that belongs to a session (sequenced ones, acknowledgements, the end of a run:
//! [`crate::wire::Message::is_session`]) is sent bound to the session's 16-bit key
//! ([`Transport::bind`], [`crate::wire::session::key`], mixed from both ends' incarnations):
//! in one frame the key fills the identifier's low 16 bits; in segments each carries the key's
//! 8-bit seal. A receiver takes such a frame as bound ([`Transport::bound`]) only when it
//! carries its own session's key, so a frame of an earlier session (either end restarted
//! since) or of another pair of nodes' session is refused, as a serial frame's check bound to
//! the key refuses it: beside the message's 3-bit tag, one frame carries 16 bits of the
//! session's identity, a segment 8. A message of no session (a hello, a heartbeat, a trace
//! event), or any message while no peer is known (key 0), goes in a standard frame as before.
//! The identifier, not the data, because the data has no byte to spare (a trigger of three
//! objects fills it), and the identifier costs no byte: an extended frame is 20 bits longer
//! on the bus (128 bits instead of 108 for 8 data bytes, before stuffing), so a session's
//! traffic takes about a fifth more of the bus's time; what it buys is a CAN bus of many nodes
//! and restarts where the tag alone let one stale frame in eight pass.
//!
//! # Segments
//! A longer message (a task or command of three objects and more: issue 20's warehouse) goes as
//! [`Segment`]s: 2 to [`MAX_SEGMENTS`] frames with extended identifiers, each of 8 data bytes but
//! the last. Their top 11 bits are the standard identifier the message would have had, so a
//! segmented message keeps its kind's place in arbitration; below them a 3-bit message counter
//! of the sender's, the session's seal, the segment's index and the index of the last segment.
//! The counter tells one message's segments from another's of the same kind: without it, the
//! head of a message whose tail was lost could be completed by the tail of the next. Three bits
//! suffice because the receiver assembles one message at a time and every first segment
//! displaces it: a tail could complete a wrong head only behind 8 segmented messages of the
//! same sender whose first segments were all lost. The seal keeps a restarted sender's messages
//! from being taken for its previous incarnation's.
//!
//! Why this and not ISO-TP (ISO 15765-2) or J1939's transport: both add flow control (the
//! receiver grants blocks of frames) and a connection per pair of nodes, for transfers of up to
//! 4 KiB; the messages here are at most [`MAX_MESSAGE`] bytes, and the link above already numbers,
//! acknowledges and resends every message that matters ([`crate::wire::session`]). So the
//! receiver keeps no more than one message in assembly, in one buffer of [`MAX_MESSAGE`] bytes
//! ([`Transport::MAX_MESSAGE`] of [`CanBus`]), and drops it, counted as [`Dropped::Corrupt`],
//! when a segment shows it cannot be completed: a segment missing (one of the same message
//! comes past the one expected), or the first segment of another message coming first (the
//! newer is assembled). A segment of another message that is not its first is dropped and
//! counted, and leaves the message in assembly as it was, so a second sender's traffic
//! interleaved on the bus costs at most one of the two messages (and only on a bus of more than
//! two nodes, where the link's peer should be named with [`CanBus::only_from`]). A segment
//! received again (a frame the bus delivered twice) is ignored; one that claims more segments
//! than the buffer holds is [`Dropped::Oversize`]. After a message is dropped or taken, the rest
//! of its segments are ignored, so one loss is counted once. Every frame costs a fixed amount of
//! work (at most 8 bytes copied or compared), and one [`Transport::receive`] reads at most
//! [`FRAMES_PER_RECEIVE`] frames.
//!
//! Segments rely on the bus delivering one sender's frames in the order they were sent: one
//! transmit at a time, as [`CanBus`] does, or mailboxes sent in the order they were filled (the
//! STM32's bxCAN with `TXFP`). A message kind that does not fit the identifier's kind field is a
//! compile error here; a domain whose largest message is longer than a link's buffer one where
//! its link is built ([`crate::wire::transport::check_fits`]).
//!
//! # Several controllers on one bus
//! Each link is a pair of nodes: a controller numbered `n` in `1..=`[`MAX_CONTROLLER`] and the
//! host's end of its link, node [`host_node`]`(n)` = `n + 64`, so one host serves up to 63
//! controllers on one bus, and a controller's frames and its host end's differ in one bit (the
//! controller's win a tie). Each end takes its peer's frames only ([`CanBus::only_from`]). A
//! controller's acceptance filter should pass its peer's node only (the node field, bits 6..0
//! of a standard identifier and 24..18 of an extended one: [`split`]), so the other links'
//! traffic costs its link nothing: [`Transport::receive`] reads a bounded number of frames,
//! and a stranger's frame counts against the link's reads. Each link has its own session, so
//! its own key: a frame of another link that passes a filter is refused by
//! [`CanBus::only_from`], and one of another session by its key. The host's side (`rae-host`'s
//! `bus` module) shares one adapter among the links of all its controllers.

use crate::acting::platform::ErrorKind;
use crate::wire::codec::TAG_SIZE;
use crate::wire::message::kind;
use crate::wire::transport::{Dropped, Transport, MAX_MESSAGE};
use embedded_can::{ExtendedId, Frame, Id, StandardId};

/// The data bytes of a classic CAN frame.
pub const DATA_SIZE: usize = 8;

/// The bits of an identifier that hold the sender's node number.
pub const NODE_BITS: u32 = 7;

/// The bits of an 11-bit identifier above the node number, which hold the message kind.
pub const KIND_BITS: u32 = 11 - NODE_BITS;

/// The largest node number.
pub const MAX_NODE: u8 = (1 << NODE_BITS) - 1;

/// The largest message kind the identifier holds.
pub const MAX_KIND: u8 = (1 << KIND_BITS) - 1;

// Every message kind must fit the identifier's kind field: a kind past it fails to compile.
const _: () = {
    let mut k = 0;
    while k < kind::ALL.len() {
        assert!(
            kind::ALL[k] <= MAX_KIND,
            "a message kind does not fit the CAN identifier's kind field"
        );
        k += 1;
    }
};

/// A classic CAN data frame (standard or extended identifier, up to 8 bytes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CanFrame {
    id: Id,
    len: u8,
    data: [u8; DATA_SIZE],
}

impl Frame for CanFrame {
    fn new(id: impl Into<Id>, data: &[u8]) -> Option<Self> {
        if data.len() > DATA_SIZE {
            return None;
        }
        let mut d = [0u8; DATA_SIZE];
        d[..data.len()].copy_from_slice(data);
        Some(CanFrame {
            id: id.into(),
            len: data.len() as u8,
            data: d,
        })
    }

    /// Remote frames are not used by the protocol.
    fn new_remote(_: impl Into<Id>, _: usize) -> Option<Self> {
        None
    }

    fn is_extended(&self) -> bool {
        matches!(self.id, Id::Extended(_))
    }

    fn is_remote_frame(&self) -> bool {
        false
    }

    fn id(&self) -> Id {
        self.id
    }

    fn dlc(&self) -> usize {
        self.len as usize
    }

    fn data(&self) -> &[u8] {
        &self.data[..self.len as usize]
    }
}

/// The largest controller number: a host's end of a link takes the controller's number plus 64.
pub const MAX_CONTROLLER: u8 = MAX_NODE >> 1;

/// The node of the host's end of the link with controller `controller` (1..=[`MAX_CONTROLLER`];
/// the number is taken modulo 64): the controller's number with the top node bit set.
pub const fn host_node(controller: u8) -> u8 {
    (controller & MAX_CONTROLLER) | (MAX_CONTROLLER + 1)
}

/// The identifier of a message of `kind` sent by `node` (0..=[`MAX_NODE`]) in one standard
/// frame: a message of no session.
pub fn identifier(kind: u8, node: u8) -> Option<StandardId> {
    if kind > MAX_KIND || node > MAX_NODE {
        return None;
    }
    StandardId::new(((kind as u16) << NODE_BITS) | node as u16)
}

/// The identifier of a message of `kind` sent by `node` in one extended frame, bound to the
/// session key `key`.
pub fn bound_identifier(kind: u8, node: u8, key: u16) -> Option<ExtendedId> {
    let base = identifier(kind, node)?.as_raw() as u32;
    ExtendedId::new(base << LOW_BITS | key as u32)
}

/// The kind and sender of an identifier of the scheme: a standard one's, or the top 11 bits of
/// an extended one's.
pub fn split(id: Id) -> Option<(u8, u8)> {
    let base = match id {
        Id::Standard(s) => s.as_raw(),
        Id::Extended(e) => (e.as_raw() >> LOW_BITS) as u16,
    };
    Some(((base >> NODE_BITS) as u8, (base & MAX_NODE as u16) as u8))
}

/// The bits of an extended identifier below the standard identifier it extends.
const LOW_BITS: u32 = 29 - 11;
/// The bit of an extended identifier set in a segment's, clear in one bound frame's.
const SEGMENTED: u32 = 1 << (LOW_BITS - 1);
/// The bits of a segment's message counter.
pub const COUNTER_BITS: u32 = 3;
/// The bits of a segment's seal: its session key folded.
pub const SEAL_BITS: u32 = 8;
/// The bits of a segment's index, and of the index of its message's last segment.
const INDEX_BITS: u32 = 3;
/// The largest message counter.
pub const MAX_COUNTER: u16 = (1 << COUNTER_BITS) - 1;
/// The most segments of one message.
pub const MAX_SEGMENTS: usize = 1 << INDEX_BITS;
const INDEX_MASK: u32 = (1 << INDEX_BITS) - 1;
const SEAL_MASK: u16 = (1 << SEAL_BITS) - 1;

// The fields and the segment bit fill the 18 bits below the standard identifier exactly; one
// bound frame's key fits below the segment bit.
const _: () = assert!(1 + COUNTER_BITS + SEAL_BITS + 2 * INDEX_BITS == LOW_BITS);
const _: () = assert!(16 < LOW_BITS);
// The buffer a message is assembled in must be reachable with the segments an identifier names.
const _: () = assert!(MAX_MESSAGE - TAG_SIZE <= MAX_SEGMENTS * DATA_SIZE);

/// The seal a segment bound to the session key `key` carries: the key folded into
/// [`SEAL_BITS`], never 0 for a key (0: no session).
pub const fn seal(key: u16) -> u8 {
    if key == 0 {
        return 0;
    }
    let folded = (key ^ (key >> SEAL_BITS)) & SEAL_MASK;
    if folded == 0 {
        1
    } else {
        folded as u8
    }
}

/// One frame of a segmented message, as its extended identifier says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Segment {
    /// The message's kind.
    pub kind: u8,
    /// The sender's node number.
    pub node: u8,
    /// The sender's count of its segmented messages, modulo `MAX_COUNTER + 1`.
    pub counter: u16,
    /// The session's [`seal`] (0: a message of no session).
    pub seal: u8,
    /// This frame's place in the message, from 0.
    pub index: u8,
    /// The index of the message's last frame.
    pub last: u8,
}

impl Segment {
    /// Its identifier; `None` if a field is past its bits.
    pub fn id(self) -> Option<ExtendedId> {
        let base = identifier(self.kind, self.node)?.as_raw() as u32;
        if self.counter > MAX_COUNTER
            || self.index as u32 > INDEX_MASK
            || self.last as u32 > INDEX_MASK
        {
            return None;
        }
        ExtendedId::new(
            base << LOW_BITS
                | SEGMENTED
                | (self.counter as u32) << (SEAL_BITS + 2 * INDEX_BITS)
                | (self.seal as u32) << (2 * INDEX_BITS)
                | (self.index as u32) << INDEX_BITS
                | self.last as u32,
        )
    }

    /// The segment an extended identifier names; `None` for one bound frame's.
    pub fn of(id: ExtendedId) -> Option<Self> {
        let raw = id.as_raw();
        if raw & SEGMENTED == 0 {
            return None;
        }
        let base = (raw >> LOW_BITS) as u16;
        Some(Segment {
            kind: (base >> NODE_BITS) as u8,
            node: (base & MAX_NODE as u16) as u8,
            counter: ((raw >> (SEAL_BITS + 2 * INDEX_BITS)) as u16) & MAX_COUNTER,
            seal: ((raw >> (2 * INDEX_BITS)) as u16 & SEAL_MASK) as u8,
            index: ((raw >> INDEX_BITS) & INDEX_MASK) as u8,
            last: (raw & INDEX_MASK) as u8,
        })
    }
}

/// The bytes of a message in one frame: its kind, then a frame's data.
const FRAME_MESSAGE: usize = TAG_SIZE + DATA_SIZE;

/// The most frames one [`Transport::receive`] reads: the segments of two of the longest
/// messages, so a whole message behind a dropped one is taken in the same call, and a flood of
/// frames (echoes, segments ignored) cannot keep the caller in it.
pub const FRAMES_PER_RECEIVE: usize = 2 * MAX_SEGMENTS;

/// Where the assembly of a segmented message stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Assembly {
    /// No message yet.
    Idle,
    /// The message whose identifier, its index cleared, is `key` has its segments before
    /// `next` in the buffer.
    Filling { key: u32, next: u8 },
    /// The message `key` was taken or dropped: its further segments are ignored.
    Past(u32),
}

/// What one segment made of the message in assembly.
enum Step {
    /// Nothing to report: more segments to come, or a segment ignored.
    More,
    /// The message is whole, this long, its kind byte included.
    Whole(usize),
    /// Something was dropped.
    Dropped(Dropped),
}

/// Messages over the CAN controller `can`, sent as node `node`; frames from `node` itself (an
/// echo) are skipped, and frames from a node not configured as a peer are dropped.
pub struct CanBus<C> {
    can: C,
    node: u8,
    /// The nodes whose frames are taken, one bit a node number.
    peers: u128,
    /// Frames dropped for coming from a node that is not a peer.
    strangers: u32,
    /// The counter of the next segmented message sent.
    counter: u16,
    /// The session key what is sent bound carries, and what is received must carry to be bound.
    key: u16,
    /// Whether the message last received carried the session key.
    last_bound: bool,
    assembly: Assembly,
    /// The last message received in one frame, its kind byte restored from the identifier.
    single: [u8; FRAME_MESSAGE],
    /// The segmented message in assembly, its kind byte first.
    rx: [u8; MAX_MESSAGE],
}

impl<C> CanBus<C> {
    /// The transport of node `node` (0..=127) on `can`, taking frames from every other node;
    /// [`only_from`](Self::only_from) names the peers.
    pub const fn new(can: C, node: u8) -> Self {
        CanBus {
            can,
            node,
            peers: u128::MAX,
            strangers: 0,
            counter: 0,
            key: 0,
            last_bound: true,
            assembly: Assembly::Idle,
            single: [0; FRAME_MESSAGE],
            rx: [0; MAX_MESSAGE],
        }
    }

    /// The transport taking frames from `nodes` only; a frame from any other node is dropped
    /// and counted. A node number past [`MAX_NODE`] names no node.
    pub const fn only_from(mut self, nodes: &[u8]) -> Self {
        self.peers = 0;
        let mut k = 0;
        while k < nodes.len() {
            if nodes[k] <= MAX_NODE {
                self.peers |= 1 << nodes[k];
            }
            k += 1;
        }
        self
    }

    /// Frames dropped so far for coming from a node that is not a peer.
    pub fn strangers(&self) -> u32 {
        self.strangers
    }

    /// The controller.
    pub fn controller(&mut self) -> &mut C {
        &mut self.can
    }

    /// Takes one segment with identifier `id` and `data` into the message in assembly.
    fn segment(&mut self, id: ExtendedId, seg: Segment, data: &[u8]) -> Step {
        let key = id.as_raw() & !(INDEX_MASK << INDEX_BITS);
        let at = TAG_SIZE + seg.index as usize * DATA_SIZE;
        let end = at + data.len();
        // A message of one segment would have gone in a standard frame; one whose segments
        // would not fit the buffer is refused before it displaces anything.
        let full = seg.index == seg.last || data.len() == DATA_SIZE;
        if seg.last == 0 || seg.index > seg.last || !full {
            return Step::Dropped(Dropped::Corrupt);
        }
        if TAG_SIZE + seg.last as usize * DATA_SIZE >= MAX_MESSAGE || end > MAX_MESSAGE {
            match self.assembly {
                // The rest of a message already refused.
                Assembly::Past(k) if k == key && seg.index > 0 => return Step::More,
                Assembly::Filling { key: k, .. } if k != key => {}
                _ => self.assembly = Assembly::Past(key),
            }
            return Step::Dropped(Dropped::Oversize);
        }
        let mut displaced = false;
        match self.assembly {
            Assembly::Filling { key: k, next } if k == key && seg.index < next => {
                // A segment received again (the bus delivered a frame twice) is ignored.
                if self.rx.get(at..end) == Some(data) {
                    return Step::More;
                }
                // Otherwise it is another message under the same counter: a first segment
                // starts it, any other leaves neither complete.
                if seg.index != 0 {
                    self.assembly = Assembly::Past(key);
                    return Step::Dropped(Dropped::Corrupt);
                }
                displaced = true;
            }
            // A segment missing.
            Assembly::Filling { key: k, next } if k == key && seg.index > next => {
                self.assembly = Assembly::Past(key);
                return Step::Dropped(Dropped::Corrupt);
            }
            // The segment expected.
            Assembly::Filling { key: k, .. } if k == key => {}
            // A first segment starts its message: the one in assembly, if any, cannot be
            // completed now.
            _ if seg.index == 0 => displaced = matches!(self.assembly, Assembly::Filling { .. }),
            // The rest of a message taken or dropped.
            Assembly::Past(k) if k == key => return Step::More,
            // Not its first segment, of a message not in assembly: its head lost, or another
            // sender's message. The message in assembly, if any, goes on.
            Assembly::Filling { .. } => return Step::Dropped(Dropped::Corrupt),
            Assembly::Idle | Assembly::Past(_) => {
                self.assembly = Assembly::Past(key);
                return Step::Dropped(Dropped::Corrupt);
            }
        }
        if seg.index == 0 {
            self.rx[0] = seg.kind;
        }
        let Some(slot) = self.rx.get_mut(at..end) else {
            return Step::Dropped(Dropped::Oversize);
        };
        slot.copy_from_slice(data);
        if seg.index == seg.last {
            self.assembly = Assembly::Past(key);
            self.last_bound = seg.seal == seal(self.key);
            return Step::Whole(end);
        }
        self.assembly = Assembly::Filling {
            key,
            next: seg.index + 1,
        };
        if displaced {
            Step::Dropped(Dropped::Corrupt)
        } else {
            Step::More
        }
    }
}

/// How many times a send retries a controller whose mailboxes are full.
const SEND_TRIES: u32 = 10_000;

impl<C: embedded_can::nb::Can> CanBus<C> {
    /// Transmits one frame, retrying while the mailboxes are full.
    fn transmit(&mut self, id: Id, data: &[u8]) -> Result<(), ErrorKind> {
        let frame = C::Frame::new(id, data).ok_or(ErrorKind::Other)?;
        for _ in 0..SEND_TRIES {
            match self.can.transmit(&frame) {
                Ok(_) => return Ok(()),
                Err(nb::Error::WouldBlock) => continue,
                Err(nb::Error::Other(_)) => return Err(ErrorKind::Link),
            }
        }
        Err(ErrorKind::Busy)
    }
}

impl<C: embedded_can::nb::Can> CanBus<C> {
    /// Sends `message` bound to `key` (0: bound to no session).
    fn send_keyed(&mut self, message: &[u8], key: u16) -> Result<(), ErrorKind> {
        let (&kind, data) = message.split_first().ok_or(ErrorKind::Other)?;
        if data.len() <= DATA_SIZE {
            let id = match key {
                0 => Id::Standard(identifier(kind, self.node).ok_or(ErrorKind::Other)?),
                _ => Id::Extended(bound_identifier(kind, self.node, key).ok_or(ErrorKind::Other)?),
            };
            return self.transmit(id, data);
        }
        if message.len() > MAX_MESSAGE {
            return Err(ErrorKind::Other);
        }
        let counter = self.counter;
        self.counter = (counter + 1) & MAX_COUNTER;
        let last = ((data.len() - 1) / DATA_SIZE) as u8;
        for (index, chunk) in data.chunks(DATA_SIZE).enumerate() {
            let segment = Segment {
                kind,
                node: self.node,
                counter,
                seal: seal(key),
                index: index as u8,
                last,
            };
            let id = segment.id().ok_or(ErrorKind::Other)?;
            self.transmit(Id::Extended(id), chunk)?;
        }
        Ok(())
    }
}

impl<C: embedded_can::nb::Can> Transport for CanBus<C> {
    /// The buffer a segmented message is assembled in.
    const MAX_MESSAGE: usize = MAX_MESSAGE;

    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.send_keyed(message, 0)
    }

    /// Binds to the session key: carried in the identifier of what is sent bound, and asked of
    /// what is received for it to be bound.
    fn bind(&mut self, key: u16) {
        self.key = key;
    }

    fn send_bound(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.send_keyed(message, self.key)
    }

    fn bound(&self) -> bool {
        self.last_bound
    }

    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        for _ in 0..FRAMES_PER_RECEIVE {
            let frame = match self.can.receive() {
                Err(nb::Error::WouldBlock) => return None,
                Err(nb::Error::Other(_)) => return Some(Err(Dropped::Corrupt)),
                Ok(f) => f,
            };
            let Some((kind, node)) = split(frame.id()).filter(|_| !frame.is_remote_frame()) else {
                return Some(Err(Dropped::Unknown));
            };
            if node == self.node {
                continue;
            }
            // The node number is at most MAX_NODE (7 bits), so the shift stays in range.
            if self.peers & (1 << node) == 0 {
                self.strangers = self.strangers.saturating_add(1);
                return Some(Err(Dropped::Unknown));
            }
            let data = frame.data();
            let key = match frame.id() {
                Id::Extended(id) => match Segment::of(id) {
                    Some(seg) => match self.segment(id, seg, data) {
                        Step::More => continue,
                        Step::Whole(len) => return Some(Ok(self.rx.get(..len)?)),
                        Step::Dropped(d) => return Some(Err(d)),
                    },
                    // One bound frame: the key in its low 16 bits; the bit between them and
                    // the segment bit is clear, else the frame is no one's.
                    None if id.as_raw() & (SEGMENTED >> 1) == 0 => id.as_raw() as u16,
                    None => return Some(Err(Dropped::Unknown)),
                },
                Id::Standard(_) => 0,
            };
            let len = TAG_SIZE + data.len();
            let Some(body) = self.single.get_mut(TAG_SIZE..len) else {
                return Some(Err(Dropped::Oversize));
            };
            body.copy_from_slice(data);
            self.single[0] = kind;
            self.last_bound = key == self.key;
            return Some(Ok(&self.single[..len]));
        }
        None
    }
}
