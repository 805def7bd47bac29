//! SLCAN (Lawicel): CAN frames as ASCII lines over a serial line, the protocol of common USB-CAN
//! adapters. [`Slcan`] is an `embedded-can` controller over a byte stream, so a [`CanBus`]
//! transport runs over a serial port or a socket unchanged.
//!
//! A standard frame is `t` + 3 hex digits of identifier + 1 digit of length + 2 digits a data
//! byte + `\r`; an extended one starts with `T` and has 8 identifier digits. Other lines
//! (adapter acknowledgements such as `z`) are skipped; malformed ones are reported.
//!
//! Between two ends of this crate a frame line also carries the serial frames' check
//! ([`crate::wire::frame`]'s CRC-16 over the line's characters) as 4 hex digits before the CR,
//! so a damaged line is dropped rather than read as another frame; [`Slcan::plain`] speaks the
//! bare protocol of an adapter.
//!
//! [`CanBus`]: crate::wire::can::CanBus

use crate::wire::can::{CanFrame, DATA_SIZE};
use crate::wire::frame::check;
use embedded_can::{ExtendedId, Frame, Id, StandardId};
use embedded_io::{Read, ReadReady, Write};

/// What went wrong on an SLCAN line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SlcanError {
    /// A line that is not a frame of the protocol.
    Malformed,
    /// The byte stream failed.
    Io,
}

impl embedded_can::Error for SlcanError {
    fn kind(&self) -> embedded_can::ErrorKind {
        embedded_can::ErrorKind::Other
    }
}

/// Hex digits of a standard identifier.
const STANDARD_DIGITS: usize = 3;
/// Hex digits of an extended identifier.
const EXTENDED_DIGITS: usize = 8;

/// Hex digits of a line's check.
pub const CHECK_DIGITS: usize = 2 * check::SIZE;

/// The longest bare line: the tag, an extended identifier, the length digit, two digits a data
/// byte and the CR.
pub const BARE_LINE: usize = 1 + EXTENDED_DIGITS + 1 + 2 * DATA_SIZE + 1;

/// The longest line, its check included.
pub const MAX_LINE: usize = BARE_LINE + CHECK_DIGITS;

/// A CAN controller speaking SLCAN over `io`; lines are at most [`MAX_LINE`] bytes.
pub struct Slcan<IO> {
    io: IO,
    line: [u8; MAX_LINE],
    len: usize,
    overlong: bool,
    checked: bool,
}

impl<IO> Slcan<IO> {
    /// SLCAN over `io`, each frame line checked, to a peer that is this crate's.
    pub const fn new(io: IO) -> Self {
        Slcan {
            io,
            line: [0; MAX_LINE],
            len: 0,
            overlong: false,
            checked: true,
        }
    }

    /// Bare SLCAN over `io`, as an adapter speaks it: no check on the lines.
    pub const fn plain(io: IO) -> Self {
        Slcan {
            io,
            line: [0; MAX_LINE],
            len: 0,
            overlong: false,
            checked: false,
        }
    }
}

/// Writes `frame` as a checked SLCAN line into `out`; returns its length.
pub fn encode_checked(frame: &CanFrame, out: &mut [u8; MAX_LINE]) -> usize {
    // The bare line, then its check in place of the CR, then the CR.
    let Ok(bare) = <&mut [u8; BARE_LINE]>::try_from(&mut out[..BARE_LINE]) else {
        return 0;
    };
    let n = encode(frame, bare) - 1;
    let c = check::checksum(&out[..n]);
    for k in 0..CHECK_DIGITS {
        out[n + k] = HEX[((c >> (4 * (CHECK_DIGITS - 1 - k))) & 0xF) as usize];
    }
    out[n + CHECK_DIGITS] = b'\r';
    n + CHECK_DIGITS + 1
}

/// Reads a checked SLCAN line (without its CR): a frame line whose check fails is
/// [`SlcanError::Malformed`]; `Ok(None)` for a line that is not a frame.
pub fn decode_checked(line: &[u8]) -> Result<Option<CanFrame>, SlcanError> {
    if !matches!(line.first(), Some(b't' | b'T')) {
        return Ok(None);
    }
    let split = line
        .len()
        .checked_sub(CHECK_DIGITS)
        .ok_or(SlcanError::Malformed)?;
    let (bare, digits) = line.split_at(split);
    match number(digits) {
        Some(c) if c == check::checksum(bare) as u32 => decode(bare),
        _ => Err(SlcanError::Malformed),
    }
}

const HEX: &[u8; 16] = b"0123456789ABCDEF";

fn hex(c: u8) -> Option<u32> {
    (c as char).to_digit(16)
}

fn number(digits: &[u8]) -> Option<u32> {
    digits.iter().try_fold(0u32, |v, c| Some(v << 4 | hex(*c)?))
}

/// Writes `frame` as an SLCAN line into `out`; returns its length.
pub fn encode(frame: &CanFrame, out: &mut [u8; BARE_LINE]) -> usize {
    let mut n = 0;
    let mut put = |b: u8| {
        out[n] = b;
        n += 1;
    };
    let (tag, raw, digits) = match frame.id() {
        Id::Standard(s) => (b't', s.as_raw() as u32, STANDARD_DIGITS),
        Id::Extended(e) => (b'T', e.as_raw(), EXTENDED_DIGITS),
    };
    put(tag);
    for k in (0..digits).rev() {
        put(HEX[((raw >> (4 * k)) & 0xF) as usize]);
    }
    put(HEX[frame.dlc() & 0xF]);
    for b in frame.data() {
        put(HEX[(b >> 4) as usize]);
        put(HEX[(b & 0xF) as usize]);
    }
    put(b'\r');
    n
}

/// Reads an SLCAN line (without its CR): `Ok(None)` for a line that is not a frame.
pub fn decode(line: &[u8]) -> Result<Option<CanFrame>, SlcanError> {
    let (id, rest): (Id, &[u8]) = match line.first() {
        Some(b't') if line.len() >= 5 => {
            let raw = number(&line[1..4]).ok_or(SlcanError::Malformed)?;
            (
                Id::Standard(StandardId::new(raw as u16).ok_or(SlcanError::Malformed)?),
                &line[4..],
            )
        }
        Some(b'T') if line.len() >= 10 => {
            let raw = number(&line[1..9]).ok_or(SlcanError::Malformed)?;
            (
                Id::Extended(ExtendedId::new(raw).ok_or(SlcanError::Malformed)?),
                &line[9..],
            )
        }
        Some(b't' | b'T') => return Err(SlcanError::Malformed),
        _ => return Ok(None),
    };
    let len = hex(rest[0])
        .filter(|l| *l <= 8)
        .ok_or(SlcanError::Malformed)? as usize;
    let data = &rest[1..];
    if data.len() != 2 * len {
        return Err(SlcanError::Malformed);
    }
    let mut bytes = [0u8; 8];
    for (k, pair) in data.chunks(2).enumerate() {
        bytes[k] = number(pair).ok_or(SlcanError::Malformed)? as u8;
    }
    Ok(CanFrame::new(id, &bytes[..len]))
}

impl<IO: Read + ReadReady + Write> embedded_can::nb::Can for Slcan<IO> {
    type Frame = CanFrame;
    type Error = SlcanError;

    fn transmit(&mut self, frame: &CanFrame) -> nb::Result<Option<CanFrame>, SlcanError> {
        let mut out = [0u8; MAX_LINE];
        let n = match <&mut [u8; BARE_LINE]>::try_from(&mut out[..BARE_LINE]) {
            Ok(bare) if !self.checked => encode(frame, bare),
            _ => encode_checked(frame, &mut out),
        };
        self.io
            .write_all(&out[..n])
            .map_err(|_| nb::Error::Other(SlcanError::Io))?;
        self.io
            .flush()
            .map_err(|_| nb::Error::Other(SlcanError::Io))?;
        Ok(None)
    }

    fn receive(&mut self) -> nb::Result<CanFrame, SlcanError> {
        let mut byte = [0u8; 1];
        while self.io.read_ready().unwrap_or(false) {
            if !matches!(self.io.read(&mut byte), Ok(1)) {
                return Err(nb::Error::Other(SlcanError::Io));
            }
            match byte[0] {
                b'\r' | b'\n' => {
                    let n = core::mem::take(&mut self.len);
                    if core::mem::take(&mut self.overlong) {
                        return Err(nb::Error::Other(SlcanError::Malformed));
                    }
                    let line = &self.line[..n];
                    let got = if self.checked {
                        decode_checked(line)
                    } else {
                        decode(line)
                    };
                    match got {
                        Ok(Some(frame)) => return Ok(frame),
                        Ok(None) => {}
                        Err(e) => return Err(nb::Error::Other(e)),
                    }
                }
                b => match self.line.get_mut(self.len) {
                    Some(slot) => {
                        *slot = b;
                        self.len += 1;
                    }
                    None => self.overlong = true,
                },
            }
        }
        Err(nb::Error::WouldBlock)
    }
}
