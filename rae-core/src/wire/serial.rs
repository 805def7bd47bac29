//! The serial transport: framed messages ([`crate::wire::frame`]) over a byte stream (`embedded-io`).

use crate::acting::domain::Domain;
use crate::acting::platform::ErrorKind;
use crate::wire::frame::{self, Accumulator, Feed, FrameError};
use crate::wire::link::{Dropped, Transport};
use crate::wire::Message;
use embedded_io::{Read, ReadReady, Write};

/// Messages over the byte stream `io`, `N` bytes at most a frame (at least
/// [`frame::max_frame`] of the domain, checked at compile time).
pub struct Serial<IO, const N: usize = 32> {
    io: IO,
    acc: Accumulator<N>,
}

impl<IO, const N: usize> Serial<IO, N> {
    /// Frames over `io`.
    pub const fn new(io: IO) -> Self {
        Serial {
            io,
            acc: Accumulator::new(),
        }
    }

    /// The byte stream.
    pub fn io(&mut self) -> &mut IO {
        &mut self.io
    }
}

impl<D: Domain, IO: Read + ReadReady + Write, const N: usize> Transport<D> for Serial<IO, N> {
    fn send(&mut self, message: &Message<D>) -> Result<(), ErrorKind> {
        const {
            assert!(
                N >= frame::max_frame::<D>(),
                "N is smaller than the domain's largest frame"
            )
        };
        let (mut raw, mut out) = ([0u8; N], [0u8; N]);
        let n = frame::encode(message, &mut raw, &mut out).map_err(|_| ErrorKind::Other)?;
        self.io.write_all(&out[..n]).map_err(|_| ErrorKind::Link)?;
        self.io.flush().map_err(|_| ErrorKind::Link)
    }

    fn receive(&mut self) -> Option<Result<Message<D>, Dropped>> {
        let mut byte = [0u8; 1];
        while self.io.read_ready().unwrap_or(false) {
            if !matches!(self.io.read(&mut byte), Ok(1)) {
                return None;
            }
            match self.acc.feed(byte[0]) {
                Feed::Consumed => {}
                Feed::Frame(payload) => {
                    return Some(Message::decode(payload).map_err(|_| Dropped::Unknown));
                }
                Feed::Dropped(FrameError::Oversize) => return Some(Err(Dropped::Oversize)),
                Feed::Dropped(_) => return Some(Err(Dropped::Corrupt)),
            }
        }
        None
    }
}
