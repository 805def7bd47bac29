//! The serial transport: framed messages ([`crate::wire::frame`]) over a byte stream (`embedded-io`).

use crate::acting::platform::ErrorKind;
use crate::wire::frame::{self, Accumulator, Feed, FrameError};
use crate::wire::transport::{Dropped, Transport};
use embedded_io::{Read, ReadReady, Write};

/// Frames over the byte stream `io`, `N` bytes at most a frame (at least [`frame::max_frame`] of
/// the domain, checked at compile time where a link is built).
pub struct Serial<IO, const N: usize = 32> {
    io: IO,
    acc: Accumulator<N>,
    /// The session key frames are bound to ([`Transport::bind`]).
    key: u16,
}

impl<IO, const N: usize> Serial<IO, N> {
    /// Frames over `io`.
    pub const fn new(io: IO) -> Self {
        Serial {
            io,
            acc: Accumulator::new(),
            key: 0,
        }
    }

    /// The byte stream.
    pub fn io(&mut self) -> &mut IO {
        &mut self.io
    }
}

impl<IO: Write, const N: usize> Serial<IO, N> {
    /// Frames `message` bound to `key` (0: none) and writes it.
    fn write(&mut self, message: &[u8], key: u16) -> Result<(), ErrorKind> {
        let mut out = [0u8; N];
        let n = frame::encode_bound(message, key, &mut out).map_err(|_| ErrorKind::Other)?;
        self.io
            .write_all(out.get(..n).ok_or(ErrorKind::Other)?)
            .map_err(|_| ErrorKind::Link)?;
        self.io.flush().map_err(|_| ErrorKind::Link)
    }
}

impl<IO: Read + ReadReady + Write, const N: usize> Transport for Serial<IO, N> {
    const MAX_MESSAGE: usize = frame::payload_room(N);

    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.write(message, 0)
    }

    fn bind(&mut self, key: u16) {
        self.key = key;
        self.acc.bind(key);
    }

    fn send_bound(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.write(message, self.key)
    }

    fn bound(&self) -> bool {
        self.acc.bound()
    }

    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        let mut byte = [0u8; 1];
        while self.io.read_ready().unwrap_or(false) {
            if !matches!(self.io.read(&mut byte), Ok(1)) {
                return None;
            }
            match self.acc.feed(byte[0]) {
                Feed::Consumed => {}
                // Only the length leaves the loop: the payload is borrowed again below.
                Feed::Frame(payload) => {
                    let len = payload.len();
                    return Some(Ok(self.acc.payload(len)));
                }
                Feed::Dropped(FrameError::Oversize) => return Some(Err(Dropped::Oversize)),
                Feed::Dropped(_) => return Some(Err(Dropped::Corrupt)),
            }
        }
        None
    }
}
