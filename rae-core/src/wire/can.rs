//! The CAN transport: one message per classic CAN data frame.
//!
//! Identifier scheme (11-bit standard identifiers): the message kind in the top 4 bits, the
//! sender's node number in the low 7, so lower kinds (hello, trigger, status) win arbitration.
//! The payload is the message without its kind byte, at most 8 bytes: a domain whose largest
//! message does not fit cannot be used with [`CanBus`] (a compile error where its link is built),
//! and a message kind that does not fit the identifier's kind field is a compile error here.
//! Multi-frame transfers are not implemented.

use crate::acting::platform::ErrorKind;
use crate::wire::codec::TAG_SIZE;
use crate::wire::message::kind;
use crate::wire::transport::{Dropped, Transport};
use embedded_can::{Frame, Id, StandardId};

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

/// The identifier of a message of `kind` sent by `node` (0..=[`MAX_NODE`]).
pub fn identifier(kind: u8, node: u8) -> Option<StandardId> {
    if kind > MAX_KIND || node > MAX_NODE {
        return None;
    }
    StandardId::new(((kind as u16) << NODE_BITS) | node as u16)
}

/// The kind and sender of an identifier of the scheme.
pub fn split(id: Id) -> Option<(u8, u8)> {
    match id {
        Id::Standard(s) => Some((
            (s.as_raw() >> NODE_BITS) as u8,
            (s.as_raw() & MAX_NODE as u16) as u8,
        )),
        Id::Extended(_) => None,
    }
}

/// The bytes of a whole message: its kind, then a frame's data.
const MESSAGE_SIZE: usize = TAG_SIZE + DATA_SIZE;

/// Messages over the CAN controller `can`, sent as node `node`; frames from `node` itself (an
/// echo) are skipped, and frames from a node not configured as a peer are dropped.
pub struct CanBus<C> {
    can: C,
    node: u8,
    /// The nodes whose frames are taken, one bit a node number.
    peers: u128,
    /// Frames dropped for coming from a node that is not a peer.
    strangers: u32,
    /// The last message received, its kind byte restored from the identifier.
    rx: [u8; MESSAGE_SIZE],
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
            rx: [0; MESSAGE_SIZE],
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
}

/// How many times a send retries a controller whose mailboxes are full.
const SEND_TRIES: u32 = 10_000;

impl<C: embedded_can::nb::Can> Transport for CanBus<C> {
    const MAX_MESSAGE: usize = MESSAGE_SIZE;

    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        let (&kind, data) = message.split_first().ok_or(ErrorKind::Other)?;
        let id = identifier(kind, self.node).ok_or(ErrorKind::Other)?;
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

    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        loop {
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
            let len = TAG_SIZE + data.len();
            let Some(body) = self.rx.get_mut(TAG_SIZE..len) else {
                return Some(Err(Dropped::Oversize));
            };
            body.copy_from_slice(data);
            self.rx[0] = kind;
            return Some(Ok(&self.rx[..len]));
        }
    }
}
