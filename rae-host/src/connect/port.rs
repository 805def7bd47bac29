//! Opening a [`Where`]: a std byte stream (a serial device through the `serialport` crate, or a
//! TCP socket) as the `embedded-io` stream rae-core's transports read, and the transport that
//! place calls for.

use super::place::{Stream, Where};
use rae_core::wire::can::CanBus;
use rae_core::wire::serial::Serial;
use rae_core::wire::slcan::Slcan;
use rae_core::wire::Transport;
use std::io::{self, ErrorKind, Read, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How long one read waits for a byte: short, so a poll for nothing costs little, and not
/// zero, so a host waiting for an answer does not spin a core.
pub const READ_WAIT: Duration = Duration::from_millis(1);

/// How long a write may wait for room (a device whose buffer stays full has gone).
const WRITE_PATIENCE: Duration = Duration::from_secs(5);

/// How long opening a place is tried by default: long enough for a peer whose socket opens a
/// moment after it starts, short enough that a refused port, an unreachable host or a missing
/// device is reported within 2 s.
pub const PATIENCE: Duration = Duration::from_millis(1500);

/// The controller's node number on a CAN bus: only its frames are taken.
pub const ENGINE_NODE: u8 = 1;

/// This host's node number on a CAN bus: its end of the link with controller [`ENGINE_NODE`]
/// ([`rae_core::wire::can::host_node`]).
pub const HOST_NODE: u8 = rae_core::wire::can::host_node(ENGINE_NODE);

/// What opening a place needs beside the place itself.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// A serial device's baud rate.
    pub baud: u32,
    /// An SLCAN adapter's CAN bit rate, in bits per second.
    pub bitrate: u32,
    /// How long to keep trying to open the place, for a peer that is still starting.
    pub patience: Duration,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            baud: 115_200,
            bitrate: 500_000,
            patience: PATIENCE,
        }
    }
}

/// Set once the far end of a stream has gone (end of file, a hang-up), so a watch can end.
#[derive(Clone, Debug, Default)]
pub struct Closed(Arc<AtomicBool>);

impl Closed {
    /// Whether the far end has gone.
    pub fn get(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    fn set(&self) {
        self.0.store(true, Ordering::Relaxed)
    }
}

/// A readable and writable std stream that can move to another thread.
pub trait Duplex: Read + Write + Send {}

impl<T: Read + Write + Send> Duplex for T {}

/// A std stream whose reads time out after a short wait ([`READ_WAIT`]), as the non-blocking
/// `embedded-io` stream that rae-core's `Serial` and `Slcan` read.
pub struct Port {
    io: Box<dyn Duplex>,
    buf: [u8; 256],
    at: usize,
    len: usize,
    closed: Closed,
    bell_ends_line: bool,
}

impl Port {
    /// `io`, whose reads must already time out after a short wait.
    pub fn new(io: impl Duplex + 'static) -> Self {
        Port {
            io: Box::new(io),
            buf: [0; 256],
            at: 0,
            len: 0,
            closed: Closed::default(),
            bell_ends_line: false,
        }
    }

    /// The flag set when the far end goes.
    pub fn closed(&self) -> Closed {
        self.closed.clone()
    }

    /// Reads a BELL as the end of a line: an SLCAN adapter answers a command it refuses with
    /// a BELL and no CR, which would otherwise glue onto the next frame line and lose it.
    pub fn bell_ends_line(mut self) -> Self {
        self.bell_ends_line = true;
        self
    }

    /// Reads what has come, if anything; false when nothing has.
    fn fill(&mut self) -> bool {
        if self.at < self.len {
            return true;
        }
        if self.closed.get() {
            return false;
        }
        match self.io.read(&mut self.buf) {
            Ok(0) => self.closed.set(),
            Ok(n) => {
                if self.bell_ends_line {
                    self.buf[..n]
                        .iter_mut()
                        .filter(|b| **b == 0x07)
                        .for_each(|b| *b = b'\r');
                }
                (self.at, self.len) = (0, n);
            }
            Err(e) if quiet(&e) => {}
            Err(_) => self.closed.set(),
        }
        self.at < self.len
    }
}

/// An error that only says nothing came in time.
fn quiet(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        ErrorKind::WouldBlock | ErrorKind::TimedOut | ErrorKind::Interrupted
    )
}

impl embedded_io::ErrorType for Port {
    type Error = embedded_io::ErrorKind;
}

impl embedded_io::ReadReady for Port {
    fn read_ready(&mut self) -> Result<bool, Self::Error> {
        match self.fill() {
            false if self.closed.get() => Err(embedded_io::ErrorKind::BrokenPipe),
            ready => Ok(ready),
        }
    }
}

impl embedded_io::Read for Port {
    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Self::Error> {
        if buf.is_empty() {
            return Ok(0);
        }
        while !self.fill() {
            if self.closed.get() {
                return Err(embedded_io::ErrorKind::BrokenPipe);
            }
        }
        let n = buf.len().min(self.len - self.at);
        buf[..n].copy_from_slice(&self.buf[self.at..self.at + n]);
        self.at += n;
        Ok(n)
    }
}

impl embedded_io::Write for Port {
    fn write(&mut self, buf: &[u8]) -> Result<usize, Self::Error> {
        let start = Instant::now();
        loop {
            match self.io.write(buf) {
                Ok(n) => return Ok(n),
                Err(e) if quiet(&e) && start.elapsed() < WRITE_PATIENCE => {}
                Err(_) => return Err(embedded_io::ErrorKind::BrokenPipe),
            }
        }
    }

    /// Each write has already handed its bytes to the kernel, so a flush has nothing of ours
    /// to push out: on a serial device it only waits for the line to drain (`tcdrain`), and
    /// its failure does not mean the bytes were lost. A pseudo-terminal whose far end has just
    /// closed fails it with `EIO` although the far end read everything (an engine that
    /// answered the host's end and went, while the host was still in its flush), so that is
    /// not taken as the link down: a far end that has gone is found by the next read or write.
    fn flush(&mut self) -> Result<(), Self::Error> {
        let _ = self.io.flush();
        Ok(())
    }
}

/// Opens `stream`, trying again for up to `options.patience`.
pub fn open_stream(stream: &Stream, options: &Options) -> io::Result<Port> {
    match stream {
        Stream::Tcp(addr) => {
            let socket = super::connect(addr, options.patience)?;
            socket.set_read_timeout(Some(READ_WAIT))?;
            Ok(Port::new(socket))
        }
        Stream::Serial(path) => {
            let tried = vec![format!("{path} at {} baud", options.baud)];
            let device = super::keep_trying(path.clone(), tried, options.patience, |_| {
                serialport::new(path, options.baud)
                    .timeout(READ_WAIT)
                    .open()
                    .map_err(io::Error::from)
            })?;
            Ok(Port::new(device))
        }
    }
}

/// SLCAN's code for a CAN bit rate (`S0` is 10 kbit/s ... `S8` 1 Mbit/s).
pub const BITRATES: [u32; 9] = [
    10_000, 20_000, 50_000, 100_000, 125_000, 250_000, 500_000, 800_000, 1_000_000,
];

/// Readies an SLCAN adapter: closes its channel (it may be open from a run before), sets the
/// bit rate, opens it. An engine that reads SLCAN itself skips these lines as not frames.
pub(crate) fn open_adapter(port: &mut Port, bitrate: u32) -> io::Result<()> {
    use embedded_io::Write as _;
    let code = BITRATES
        .iter()
        .position(|b| *b == bitrate)
        .ok_or_else(|| io::Error::other(format!("SLCAN has no bit rate {bitrate}")))?;
    let lines = format!("C\rS{code}\rO\r");
    port.write_all(lines.as_bytes())
        .and_then(|()| port.flush())
        .map_err(|e| io::Error::other(format!("SLCAN adapter: {e:?}")))
}

/// Something to do over whichever transport a place opened as.
pub trait Carry {
    /// What it gives.
    type Output;
    /// Does it over `transport`.
    fn carry<T: Transport>(self, transport: T) -> Self::Output;
}

/// The transport an opened place calls for.
pub enum Opened {
    /// Serial frames over a byte stream.
    Frames(Serial<Port, 64>),
    /// CAN frames as SLCAN lines over a byte stream.
    Slcan(CanBus<Slcan<Port>>),
    /// A SocketCAN interface.
    #[cfg(all(feature = "socketcan", target_os = "linux"))]
    SocketCan(CanBus<socketcan::CanSocket>),
}

impl Opened {
    /// Hands the transport to `job`.
    pub fn carry<C: Carry>(self, job: C) -> C::Output {
        match self {
            Opened::Frames(t) => job.carry(t),
            Opened::Slcan(t) => job.carry(t),
            #[cfg(all(feature = "socketcan", target_os = "linux"))]
            Opened::SocketCan(t) => job.carry(t),
        }
    }
}

/// Opens `place` as this host's end: its transport, and the flag set when its far end goes.
pub fn open(place: &Where, options: &Options) -> io::Result<(Opened, Closed)> {
    match place {
        Where::Frames(stream) => {
            let port = open_stream(stream, options)?;
            let closed = port.closed();
            Ok((Opened::Frames(Serial::new(port)), closed))
        }
        Where::Slcan(stream) => {
            let mut port = open_stream(stream, options)?.bell_ends_line();
            open_adapter(&mut port, options.bitrate)?;
            let closed = port.closed();
            let bus = CanBus::new(Slcan::plain(port), HOST_NODE).only_from(&[ENGINE_NODE]);
            Ok((Opened::Slcan(bus), closed))
        }
        #[cfg(all(feature = "socketcan", target_os = "linux"))]
        Where::SocketCan(iface) => {
            let socket = super::socketcan::open(iface)?;
            let bus = CanBus::new(socket, HOST_NODE).only_from(&[ENGINE_NODE]);
            Ok((Opened::SocketCan(bus), Closed::default()))
        }
        #[cfg(not(all(feature = "socketcan", target_os = "linux")))]
        Where::SocketCan(iface) => Err(io::Error::other(format!(
            "socketcan:{iface}: this rae-host was built without the `socketcan` feature"
        ))),
    }
}
