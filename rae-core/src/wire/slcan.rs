//! SLCAN (Lawicel): CAN frames as ASCII lines over a serial line, the protocol of common USB-CAN
//! adapters. [`Slcan`] is an `embedded-can` controller over a byte stream, so a [`CanBus`]
//! transport runs over a serial port or a socket unchanged.
//!
//! A standard frame is `t` + 3 hex digits of identifier + 1 digit of length + 2 digits a data
//! byte + `\r`; an extended one starts with `T` and has 8 identifier digits. Other lines
//! (adapter acknowledgements such as `z`) are skipped; malformed ones are reported.
//!
//! [`CanBus`]: crate::wire::can::CanBus

use crate::wire::can::{CanFrame, DATA_SIZE};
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

/// The longest line: the tag, an extended identifier, the length digit, two digits a data byte
/// and the CR.
pub const MAX_LINE: usize = 1 + EXTENDED_DIGITS + 1 + 2 * DATA_SIZE + 1;

/// A CAN controller speaking SLCAN over `io`; lines are at most [`MAX_LINE`] bytes.
pub struct Slcan<IO> {
    io: IO,
    line: [u8; MAX_LINE],
    len: usize,
    overlong: bool,
}

impl<IO> Slcan<IO> {
    /// SLCAN over `io`.
    pub const fn new(io: IO) -> Self {
        Slcan {
            io,
            line: [0; MAX_LINE],
            len: 0,
            overlong: false,
        }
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
pub fn encode(frame: &CanFrame, out: &mut [u8; MAX_LINE]) -> usize {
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
        let n = encode(frame, &mut out);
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
                    match decode(&self.line[..n]) {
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
