//! A Linux SocketCAN interface as rae-core's CAN controller: the `socketcan` crate's socket is
//! an `embedded-can` non-blocking controller already, so `CanBus` runs over it unchanged; only
//! its waits are set here.

use super::port::READ_WAIT;
use socketcan::{CanSocket, Socket};
use std::io;

/// Opens the interface `iface` (such as `can0`, brought up with `ip link set can0 up type can
/// bitrate 500000`). A read waits [`READ_WAIT`] for a frame, so a poll for nothing does not spin;
/// a write waits as long for room in the queue, and the transport tries again.
pub fn open(iface: &str) -> io::Result<CanSocket> {
    let named = |e: io::Error| io::Error::new(e.kind(), format!("socketcan:{iface}: {e}"));
    let socket = CanSocket::open(iface).map_err(named)?;
    socket.set_read_timeout(READ_WAIT).map_err(named)?;
    socket.set_write_timeout(READ_WAIT).map_err(named)?;
    Ok(socket)
}
