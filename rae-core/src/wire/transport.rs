//! What carries encoded messages between the two ends of a wire ([`Transport`]), and the
//! encoding of one message onto it and back: below the session, the link and the endpoint,
//! which all send through here, and above the messages, which know nothing of what carries them.

use crate::acting::platform::ErrorKind;
use crate::wire::message::{Header, Message, WireDomain};

/// The most bytes of one encoded message a link sends; a domain's largest message is checked
/// against it when a link is built. Twice the largest of the shipped domains.
pub const MAX_MESSAGE: usize = 32;

/// Why a transport dropped what it received.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dropped {
    /// Damaged on the way (bad COBS or CRC, a malformed line).
    Corrupt,
    /// Longer than the transport holds.
    Oversize,
    /// Intact, but not a message of this domain.
    Unknown,
}

/// What carries encoded messages between the two ends of a wire: it frames the bytes it is
/// given and hands back the bytes of each whole frame it receives; it knows no domain.
pub trait Transport {
    /// The longest encoded message one frame carries.
    const MAX_MESSAGE: usize;
    /// Sends one encoded message.
    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind>;
    /// The bytes of the next message received, if one is complete; `Err` says what was dropped
    /// instead. `None` when nothing more is waiting.
    fn receive(&mut self) -> Option<Result<&[u8], Dropped>>;

    /// Binds what is sent with [`Transport::send_bound`] and checked on receipt to the session
    /// key `key` (0: none), where the transport has room to carry it at no byte more (serial
    /// frames: folded into the check; CAN: in the identifier). A transport without any ignores
    /// it and relies on the message's session tag alone.
    fn bind(&mut self, key: u16) {
        let _ = key;
    }

    /// Sends one encoded message bound to the session key ([`Transport::bind`]).
    fn send_bound(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.send(message)
    }

    /// Whether the message last received was bound to the session key; `true` where the
    /// transport binds nothing.
    fn bound(&self) -> bool {
        true
    }
}

// A transport lent out stays the caller's: a tool wraps it for a run and reads on after.
impl<T: Transport + ?Sized> Transport for &mut T {
    const MAX_MESSAGE: usize = T::MAX_MESSAGE;

    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        (**self).send(message)
    }

    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        (**self).receive()
    }

    fn bind(&mut self, key: u16) {
        (**self).bind(key);
    }

    fn send_bound(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        (**self).send_bound(message)
    }

    fn bound(&self) -> bool {
        (**self).bound()
    }
}

/// What a [`Watched`] transport saw pass: a message sent (bound to the session or not), or what
/// the transport beneath handed back on receipt.
#[derive(Clone, Copy, Debug)]
pub enum Seen<'a> {
    /// Bytes sent with [`Transport::send`] (`bound: false`) or [`Transport::send_bound`].
    Sent {
        /// The encoded message.
        bytes: &'a [u8],
        /// Whether it was sent bound to the session key.
        bound: bool,
    },
    /// A message received, or what was dropped instead.
    Received(Result<&'a [u8], Dropped>),
}

/// What looks at the messages passing a [`Watched`] transport: a closure, or a type of its own
/// where the transport's type must be named.
pub trait Watch {
    /// Takes one message sent or received, before it goes on.
    fn see(&mut self, seen: Seen<'_>);
}

impl<F: FnMut(Seen<'_>)> Watch for F {
    fn see(&mut self, seen: Seen<'_>) {
        self(seen);
    }
}

/// A transport that shows its [`Watch`] everything passing through `inner` and changes nothing:
/// the one wrapper behind every tool that only looks at a link (a live view fed from the
/// wire, a harness counting what each end sent, a test noting hellos).
pub struct Watched<T, W> {
    /// The transport watched.
    pub inner: T,
    /// Shown each message sent and each one received.
    pub watch: W,
}

impl<T, W> Watched<T, W> {
    /// `inner`, watched by `watch`.
    pub fn new(inner: T, watch: W) -> Self {
        Watched { inner, watch }
    }
}

impl<T: Transport, W: Watch> Transport for Watched<T, W> {
    const MAX_MESSAGE: usize = T::MAX_MESSAGE;

    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.watch.see(Seen::Sent {
            bytes: message,
            bound: false,
        });
        self.inner.send(message)
    }

    fn bind(&mut self, key: u16) {
        self.inner.bind(key);
    }

    fn send_bound(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.watch.see(Seen::Sent {
            bytes: message,
            bound: true,
        });
        self.inner.send_bound(message)
    }

    fn bound(&self) -> bool {
        self.inner.bound()
    }

    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        let got = self.inner.receive()?;
        self.watch.see(Seen::Received(got));
        Some(got)
    }
}

/// Encodes `message` once and sends it over `transport` (a sequenced one with a zero header).
pub fn send<D: WireDomain, T: Transport>(
    transport: &mut T,
    message: &Message<D>,
) -> Result<(), ErrorKind> {
    send_with(transport, Header::default(), message)
}

/// Encodes `message` once, a sequenced one with `header`, and sends it over `transport`.
pub fn send_with<D: WireDomain, T: Transport>(
    transport: &mut T,
    header: Header,
    message: &Message<D>,
) -> Result<(), ErrorKind> {
    let mut buf = [0u8; MAX_MESSAGE];
    let n = message
        .encode_with(header, &mut buf)
        .map_err(|_| ErrorKind::Other)?;
    let bytes = buf.get(..n).ok_or(ErrorKind::Other)?;
    if message.is_session() {
        transport.send_bound(bytes)
    } else {
        transport.send(bytes)
    }
}

/// The next message `transport` received, decoded; `None` when nothing more is waiting.
pub fn receive<D: WireDomain, T: Transport>(
    transport: &mut T,
) -> Option<Result<Message<D>, Dropped>> {
    Some(receive_with(transport)?.map(|(_, m)| m))
}

/// A message received with its header (if sequenced), or what was dropped instead.
pub type Received<D> = Result<(Option<Header>, Message<D>), Dropped>;

/// The next message `transport` received, decoded, with its header if it is sequenced.
// Out of line: inlined into the link's one pump, its decoding took some 500 bytes more of the
// micro:bit's flash than called.
#[inline(never)]
pub fn receive_with<D: WireDomain, T: Transport>(transport: &mut T) -> Option<Received<D>> {
    Some(match transport.receive()? {
        Ok(bytes) => Message::decode_with(bytes).map_err(|_| Dropped::Unknown),
        Err(e) => Err(e),
    })
}

/// Fails to compile unless every message of `D` fits both a link's buffer and what `T` carries
/// ([`Transport::MAX_MESSAGE`]); the error says how long the domain's messages are, the limit,
/// and what to change.
pub const fn check_fits<D: WireDomain, T: Transport>() {
    let size = Message::<D>::MAX_SIZE;
    if size > MAX_MESSAGE {
        too_long::<D>(
            size,
            MAX_MESSAGE,
            "a link's buffer (rae_core::wire::transport::MAX_MESSAGE)",
        );
    }
    if size > T::MAX_MESSAGE {
        too_long::<D>(
            size,
            T::MAX_MESSAGE,
            "this transport's messages (its Transport::MAX_MESSAGE; a serial one's grows with \
             its frame size N, Serial<_, N>)",
        );
    }
}

/// Stops the compile-time evaluation with a message naming the sizes of `D`'s messages.
const fn too_long<D: WireDomain>(size: usize, limit: usize, what: &str) {
    use crate::wire::codec::Codec;
    let text = Text::new()
        .put("the longest message of this domain takes ")
        .number(size)
        .put(" bytes, more than the ")
        .number(limit)
        .put(" of ")
        .put(what)
        .put("; its largest command takes ")
        .number(<D::Command as Codec>::MAX_SIZE)
        .put(" bytes, task ")
        .number(<D::Task as Codec>::MAX_SIZE)
        .put(", fact ")
        .number(<D::Fact as Codec>::MAX_SIZE)
        .put(
            " (a variant byte and the parameters; a message carries one with 2 to 6 bytes more: \
               its kind, its header, an id, a deadline): give the widest declaration fewer or \
               smaller parameters, or split it",
        );
    let (head, _) = text.bytes.split_at(text.len);
    match core::str::from_utf8(head) {
        Ok(s) => panic!("{}", s),
        Err(_) => panic!("a message of this domain is too long"),
    }
}

/// A compile-time message: bytes written into a fixed buffer, cut at its end.
struct Text {
    bytes: [u8; 600],
    len: usize,
}

impl Text {
    const fn new() -> Self {
        Text {
            bytes: [0; 600],
            len: 0,
        }
    }

    const fn put(mut self, s: &str) -> Self {
        let s = s.as_bytes();
        let mut k = 0;
        while k < s.len() && self.len < self.bytes.len() {
            self.bytes[self.len] = s[k];
            self.len += 1;
            k += 1;
        }
        self
    }

    const fn number(mut self, mut n: usize) -> Self {
        let mut digits = [0u8; 20];
        let mut k = 0;
        while k < digits.len() {
            digits[k] = b'0' + (n % 10) as u8;
            k += 1;
            n /= 10;
            if n == 0 {
                break;
            }
        }
        while k > 0 && self.len < self.bytes.len() {
            k -= 1;
            self.bytes[self.len] = digits[k];
            self.len += 1;
        }
        self
    }
}
