//! The CAN transport: one message per classic CAN data frame.
//!
//! Identifier scheme (11-bit standard identifiers): the message kind in the top 4 bits, the
//! sender's node number in the low 7, so lower kinds (hello, trigger, status) win arbitration.
//! The payload is the message without its kind byte, at most 8 bytes: a domain whose largest
//! message does not fit cannot be used with [`CanBus`] (a compile error where it is built).
//! Multi-frame transfers are not implemented.

use crate::acting::domain::Domain;
use crate::acting::platform::ErrorKind;
use crate::wire::link::{Dropped, Transport};
use crate::wire::Message;
use embedded_can::{Frame, Id, StandardId};

/// A classic CAN data frame (standard or extended identifier, up to 8 bytes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CanFrame {
    id: Id,
    len: u8,
    data: [u8; 8],
}

impl Frame for CanFrame {
    fn new(id: impl Into<Id>, data: &[u8]) -> Option<Self> {
        if data.len() > 8 {
            return None;
        }
        let mut d = [0u8; 8];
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

/// The identifier of a message of `kind` sent by `node` (0..=127).
pub fn identifier(kind: u8, node: u8) -> Option<StandardId> {
    if kind > 0x0F || node > 0x7F {
        return None;
    }
    StandardId::new(((kind as u16) << 7) | node as u16)
}

/// The kind and sender of an identifier of the scheme.
pub fn split(id: Id) -> Option<(u8, u8)> {
    match id {
        Id::Standard(s) => Some(((s.as_raw() >> 7) as u8, (s.as_raw() & 0x7F) as u8)),
        Id::Extended(_) => None,
    }
}

/// Messages over the CAN controller `can`, sent as node `node`; frames from `node` itself (an
/// echo) are skipped.
pub struct CanBus<C> {
    can: C,
    node: u8,
}

impl<C> CanBus<C> {
    /// The transport of node `node` (0..=127) on `can`.
    pub const fn new(can: C, node: u8) -> Self {
        CanBus { can, node }
    }

    /// The controller.
    pub fn controller(&mut self) -> &mut C {
        &mut self.can
    }
}

/// How many times a send retries a controller whose mailboxes are full.
const SEND_TRIES: u32 = 10_000;

impl<D: Domain, C: embedded_can::nb::Can> Transport<D> for CanBus<C> {
    fn send(&mut self, message: &Message<D>) -> Result<(), ErrorKind> {
        const {
            assert!(
                Message::<D>::MAX_SIZE <= 9,
                "a message of this domain does not fit a classic CAN frame (8 bytes after the kind)"
            )
        };
        let mut buf = [0u8; 9];
        let n = message.encode(&mut buf).map_err(|_| ErrorKind::Other)?;
        let id = identifier(buf[0], self.node).ok_or(ErrorKind::Other)?;
        let frame = C::Frame::new(id, &buf[1..n]).ok_or(ErrorKind::Other)?;
        for _ in 0..SEND_TRIES {
            match self.can.transmit(&frame) {
                Ok(_) => return Ok(()),
                Err(nb::Error::WouldBlock) => continue,
                Err(nb::Error::Other(_)) => return Err(ErrorKind::Link),
            }
        }
        Err(ErrorKind::Busy)
    }

    fn receive(&mut self) -> Option<Result<Message<D>, Dropped>> {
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
            let mut buf = [0u8; 9];
            let data = frame.data();
            let Some(body) = buf.get_mut(1..1 + data.len()) else {
                return Some(Err(Dropped::Oversize));
            };
            body.copy_from_slice(data);
            buf[0] = kind;
            return Some(Message::decode(&buf[..1 + data.len()]).map_err(|_| Dropped::Unknown));
        }
    }
}
