//! Integration tests live in `tests/`; this library holds what several of them share.

pub mod warehouse;

use rae_core::wire::can::CanFrame;
use std::collections::VecDeque;
use std::sync::{Arc, Mutex};

/// An in-memory byte stream: what a test pushes into `rx` the link reads; what the link writes
/// lands in `tx`.
#[derive(Default)]
pub struct Pipe {
    /// Bytes waiting to be read.
    pub rx: VecDeque<u8>,
    /// Bytes written so far.
    pub tx: Vec<u8>,
}

impl embedded_io::ErrorType for Pipe {
    type Error = core::convert::Infallible;
}

impl embedded_io::Read for Pipe {
    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Self::Error> {
        let mut n = 0;
        while n < buf.len() {
            let Some(b) = self.rx.pop_front() else { break };
            buf[n] = b;
            n += 1;
        }
        Ok(n)
    }
}

impl embedded_io::ReadReady for Pipe {
    fn read_ready(&mut self) -> Result<bool, Self::Error> {
        Ok(!self.rx.is_empty())
    }
}

impl embedded_io::Write for Pipe {
    fn write(&mut self, buf: &[u8]) -> Result<usize, Self::Error> {
        self.tx.extend_from_slice(buf);
        Ok(buf.len())
    }

    fn flush(&mut self) -> Result<(), Self::Error> {
        Ok(())
    }
}

/// One end of an in-process CAN bus: what it transmits the other end receives.
pub struct Loopback {
    /// Frames this end has transmitted, for the other end.
    pub tx: Arc<Mutex<VecDeque<CanFrame>>>,
    /// Frames the other end has transmitted, for this one.
    pub rx: Arc<Mutex<VecDeque<CanFrame>>>,
}

/// The two ends of a fresh bus.
pub fn bus() -> (Loopback, Loopback) {
    let (a, b) = (Arc::default(), Arc::default());
    (
        Loopback {
            tx: Arc::clone(&a),
            rx: Arc::clone(&b),
        },
        Loopback { tx: b, rx: a },
    )
}

impl embedded_can::nb::Can for Loopback {
    type Frame = CanFrame;
    type Error = embedded_can::ErrorKind;

    fn transmit(&mut self, frame: &CanFrame) -> nb::Result<Option<CanFrame>, Self::Error> {
        // A poisoned lock only follows another test thread's panic.
        self.tx
            .lock()
            .map_err(|_| nb::Error::Other(embedded_can::ErrorKind::Other))?
            .push_back(*frame);
        Ok(None)
    }

    fn receive(&mut self) -> nb::Result<CanFrame, Self::Error> {
        self.rx
            .lock()
            .map_err(|_| nb::Error::Other(embedded_can::ErrorKind::Other))?
            .pop_front()
            .ok_or(nb::Error::WouldBlock)
    }
}

/// Whether QEMU is here to run the firmware. Without it a test says so and passes, unless
/// `RAE_REQUIRE_QEMU` is set (CI sets it), where a missing QEMU fails the test.
pub fn qemu_here() -> bool {
    use lab::qemu;
    if qemu::available() {
        return true;
    }
    assert!(
        std::env::var_os("RAE_REQUIRE_QEMU").is_none(),
        "RAE_REQUIRE_QEMU is set but {} is missing",
        qemu::QEMU
    );
    eprintln!("skipped: {} is not installed", qemu::QEMU);
    false
}

/// The payloads of the serial frames in `bytes`, each checked unbound or bound to the key of
/// a session between an end numbered 1 or 2 and one numbered up to 0x200 (the tests' numbers):
/// what a test reads of what an end sent, whichever session it was in.
pub fn payloads(bytes: &[u8]) -> Vec<Vec<u8>> {
    use rae_core::wire::frame::{Accumulator, Feed};
    use rae_core::wire::session::key;
    let keys = core::iter::once(0).chain(
        [1u16, 2]
            .into_iter()
            .flat_map(|a| (1..=0x200u16).map(move |b| key(a, b))),
    );
    let keys: Vec<u16> = keys.collect();
    let mut out = Vec::new();
    for frame in bytes.split_inclusive(|b| *b == 0) {
        for &k in &keys {
            let mut acc: Accumulator<64> = Accumulator::new();
            acc.bind(k);
            let got = frame.iter().find_map(|&b| match acc.feed(b) {
                Feed::Frame(p) => Some(p.to_vec()),
                _ => None,
            });
            if let Some(p) = got {
                out.push(p);
                break;
            }
        }
    }
    out
}
