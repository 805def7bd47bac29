//! Serial framing: a message, its CRC-16 (big-endian), COBS-encoded, ended by a `0x00`.
//!
//! [`Accumulator`] is fed the bytes of a stream one at a time and hands back each whole, checked
//! payload; a corrupt, truncated or oversize frame is reported and dropped, and the accumulator
//! resynchronises at the next `0x00`. It undoes COBS and runs the CRC as the bytes arrive, so a
//! frame is never read twice: the CRC of a payload followed by its own CRC is 0. Nothing here
//! panics on any input.

use crate::wire::codec::Full;
use crate::wire::message::{Message, WireDomain};

/// CRC-16/IBM-3740 (CCITT-FALSE: polynomial 0x1021, initial 0xFFFF, no reflection), one table
/// lookup a byte. Written here rather than taken from a crate because the accumulator feeds it
/// one byte at a time, where a slice-based API costs more than the CRC itself.
mod crc16 {
    const fn table() -> [u16; 256] {
        let mut t = [0u16; 256];
        let mut i = 0;
        while i < 256 {
            let mut c = (i as u16) << 8;
            let mut k = 0;
            while k < 8 {
                c = if c & 0x8000 != 0 {
                    (c << 1) ^ 0x1021
                } else {
                    c << 1
                };
                k += 1;
            }
            t[i] = c;
            i += 1;
        }
        t
    }

    static TABLE: [u16; 256] = table();

    /// The CRC before any byte.
    pub const INIT: u16 = 0xFFFF;

    /// The CRC after one more byte.
    #[inline(always)]
    pub fn update(crc: u16, byte: u8) -> u16 {
        (crc << 8) ^ TABLE[((crc >> 8) as u8 ^ byte) as usize]
    }

    /// The CRC of `bytes`.
    pub fn checksum(bytes: &[u8]) -> u16 {
        bytes.iter().fold(INIT, |c, b| update(c, *b))
    }
}

/// The bytes of the frame check.
pub const CHECK_SIZE: usize = core::mem::size_of::<u16>();

/// The bytes of the delimiter that ends a frame.
pub const DELIMITER_SIZE: usize = 1;

/// The most bytes a frame of `payload` bytes takes on the wire, delimiter included.
pub const fn frame_size(payload: usize) -> usize {
    cobs::max_encoding_length(payload + CHECK_SIZE) + DELIMITER_SIZE
}

/// The longest payload whose frame fits `frame` bytes.
pub const fn payload_room(frame: usize) -> usize {
    let mut p = frame;
    while p > 0 && frame_size(p) > frame {
        p -= 1;
    }
    p
}

/// The most bytes a frame of a message of domain `D` takes.
pub const fn max_frame<D: WireDomain>() -> usize {
    frame_size(Message::<D>::MAX_SIZE)
}

/// Encodes `payload` (an encoded message) as a frame into `out`; returns the frame's length.
pub fn encode(payload: &[u8], out: &mut [u8]) -> Result<usize, Full> {
    let crc = crc16::checksum(payload).to_be_bytes();
    let mut enc = cobs::CobsEncoder::new(out);
    enc.push(payload).map_err(|_| Full)?;
    enc.push(&crc).map_err(|_| Full)?;
    let len = enc.finalize();
    *out.get_mut(len).ok_or(Full)? = 0;
    Ok(len + DELIMITER_SIZE)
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

/// Collects a byte stream into frames, `N` payload bytes at most per frame.
pub struct Accumulator<const N: usize> {
    buf: [u8; N],
    /// Bytes stored; [`OVERFULL`] while a frame too long for `buf` is being skipped.
    len: usize,
    /// Bytes left in the current COBS block; 0 means the next byte is a code byte.
    left: u8,
    /// The current block's code byte (0 before the first).
    code: u8,
    /// CRC of the bytes stored so far.
    crc: u16,
}

/// `len` of an accumulator skipping an oversize frame up to its delimiter.
const OVERFULL: usize = usize::MAX;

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
            left: 0,
            code: 0,
            crc: crc16::INIT,
        }
    }

    /// Feeds one byte of the stream.
    #[inline]
    pub fn feed(&mut self, byte: u8) -> Feed<'_> {
        if byte != 0 {
            let value = if self.left != 0 {
                // The common case: a data byte inside a block.
                self.left -= 1;
                byte
            } else {
                // A code byte: the block before it ended with a zero unless it was a full block.
                let zero = self.code != 0 && self.code != 0xFF;
                self.code = byte;
                self.left = byte - 1;
                if !zero {
                    return Feed::Consumed;
                }
                0
            };
            // One test covers both a full buffer and a frame already being skipped.
            if self.len >= N {
                let first = self.len != OVERFULL;
                self.len = OVERFULL;
                return if first {
                    Feed::Dropped(FrameError::Oversize)
                } else {
                    Feed::Consumed
                };
            }
            self.buf[self.len] = value;
            self.len += 1;
            self.crc = crc16::update(self.crc, value);
            return Feed::Consumed;
        }
        let (n, left, crc) = (core::mem::take(&mut self.len), self.left, self.crc);
        self.left = 0;
        self.code = 0;
        self.crc = crc16::INIT;
        if n == OVERFULL || (n == 0 && left == 0) {
            Feed::Consumed
        } else if left != 0 {
            Feed::Dropped(FrameError::Cobs)
        } else if n <= CHECK_SIZE {
            Feed::Dropped(FrameError::Truncated)
        } else if crc != 0 {
            // A payload followed by its own CRC checks to 0.
            Feed::Dropped(FrameError::Crc)
        } else {
            Feed::Frame(&self.buf[..n - CHECK_SIZE])
        }
    }

    /// The first `len` bytes of the last frame, for a caller that kept only its length.
    pub fn payload(&self, len: usize) -> &[u8] {
        self.buf.get(..len).unwrap_or(&[])
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn crc_matches_the_catalogue_check_value() {
        assert_eq!(super::crc16::checksum(b"123456789"), 0x29B1);
    }
}
