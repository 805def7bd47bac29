//! Serial framing: a message, its CRC-16, COBS-encoded, ended by a `0x00`.
//!
//! [`Accumulator`] is fed the bytes of a stream one at a time and hands back each whole, checked
//! payload; a corrupt, truncated or oversize frame is reported and dropped, and the accumulator
//! resynchronises at the next `0x00`. Nothing here panics on any input.

use crate::domain::Domain;
use crate::wire::{Full, Message};
use crc::{Crc, NoTable, CRC_16_IBM_3740};

/// CRC-16/IBM-3740 (CCITT-FALSE), bitwise: no table in flash.
const CRC: Crc<u16, NoTable> = Crc::<u16, NoTable>::new(&CRC_16_IBM_3740);

/// The most bytes a frame of `payload` bytes takes on the wire, delimiter included.
pub const fn frame_size(payload: usize) -> usize {
    cobs::max_encoding_length(payload + 2) + 1
}

/// The most bytes a frame of a message of domain `D` takes.
pub const fn max_frame<D: Domain>() -> usize {
    frame_size(Message::<D>::MAX_SIZE)
}

/// Encodes `message` as a frame into `out`, using `raw` for the unframed bytes; returns the
/// frame's length.
pub fn encode<D: Domain>(
    message: &Message<D>,
    raw: &mut [u8],
    out: &mut [u8],
) -> Result<usize, Full> {
    let n = message.encode(raw)?;
    let crc = CRC.checksum(&raw[..n]).to_le_bytes();
    raw.get_mut(n..n + 2).ok_or(Full)?.copy_from_slice(&crc);
    let mut enc = cobs::CobsEncoder::new(out);
    enc.push(&raw[..n + 2]).map_err(|_| Full)?;
    let len = enc.finalize();
    *out.get_mut(len).ok_or(Full)? = 0;
    Ok(len + 1)
}

/// Why a frame was dropped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameError {
    /// More bytes than the accumulator holds before a delimiter.
    Oversize,
    /// Not valid COBS.
    Cobs,
    /// Too short to hold a CRC.
    Truncated,
    /// The CRC did not match.
    Crc,
}

/// What one fed byte completed.
#[derive(Debug, PartialEq, Eq)]
pub enum Feed<'a> {
    /// The byte was stored, or was a delimiter of an empty frame.
    Consumed,
    /// A whole frame, checked: its payload.
    Frame(&'a [u8]),
    /// A frame was dropped.
    Dropped(FrameError),
}

/// Collects a byte stream into frames, `N` bytes at most per frame.
pub struct Accumulator<const N: usize> {
    buf: [u8; N],
    len: usize,
    overfull: bool,
}

impl<const N: usize> Default for Accumulator<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> Accumulator<N> {
    /// An empty accumulator.
    pub const fn new() -> Self {
        Accumulator {
            buf: [0; N],
            len: 0,
            overfull: false,
        }
    }

    /// Feeds one byte of the stream.
    pub fn feed(&mut self, byte: u8) -> Feed<'_> {
        if byte != 0 {
            if self.overfull {
                return Feed::Consumed;
            }
            match self.buf.get_mut(self.len) {
                Some(slot) => {
                    *slot = byte;
                    self.len += 1;
                    return Feed::Consumed;
                }
                None => {
                    self.overfull = true;
                    self.len = 0;
                    return Feed::Dropped(FrameError::Oversize);
                }
            }
        }
        let n = core::mem::take(&mut self.len);
        if core::mem::take(&mut self.overfull) || n == 0 {
            return Feed::Consumed;
        }
        let frame = &mut self.buf[..n];
        let Ok(m) = cobs::decode_in_place(frame) else {
            return Feed::Dropped(FrameError::Cobs);
        };
        if m < 3 {
            return Feed::Dropped(FrameError::Truncated);
        }
        let (payload, crc) = frame[..m].split_at(m - 2);
        if CRC.checksum(payload).to_le_bytes() != [crc[0], crc[1]] {
            return Feed::Dropped(FrameError::Crc);
        }
        Feed::Frame(payload)
    }
}
