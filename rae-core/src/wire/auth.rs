//! Authenticated messages, in the manner of AUTOSAR SecOC (feature `secoc`).
//!
//! [`Authenticated`] wraps any [`Transport`]: to each message it adds the low
//! [`FRESHNESS_SIZE`] bytes of a 64-bit freshness counter and a [`MAC_SIZE`]-byte MAC, and on
//! receipt it checks and strips them. The MAC is SipHash-2-4 under a 128-bit key shared by the
//! two ends, truncated to 32 bits, over the sender's id, the whole freshness value and the
//! message. A message is taken only if its MAC is right and its freshness is newer than the last
//! one taken from that peer; anything else is dropped (as [`Dropped::Corrupt`], so a flood of
//! forgeries is bounded like one of noise) and counted in [`AuthCounters`].
//!
//! # What a peer without the key can do
//! Nothing but be dropped: it cannot inject a task, set a fact, forge `done` or `failed`, forge
//! an acknowledgement (which would stop the repeats of what it acknowledges), cancel or suspend
//! a task, end a lockstep run, nor cut off the real peer with a `Hello` for another hash, even
//! with the session header the receiver expects (it travels in the clear, and is under the
//! MAC); a recorded frame played again is older than the last one taken and is dropped as a
//! replay, before the session sees it. The freshness is independent of the sessions
//! ([`crate::wire::session`]): a restart opens a new session, but the counters go on. The
//! sender's id in the MAC keeps a frame from being reflected back to the end that sent it. It
//! can still jam the line (drop or garble frames): that is a lost frame, for the link's retries
//! and liveness to handle.
//!
//! # What a peer with the key can still send
//! Every message of the protocol: it *is* the platform, as far as the controller can tell. The
//! controller still refuses, and counts as refused: a peer whose `Hello` carries another domain
//! hash; anything before an accepted `Hello`; and, when the domain declares tasks `#[external]`
//! ([`Domain::external`](crate::Domain::external)), every task, event or goal, and every control
//! of one, that is not declared so: an internal subtask cannot be started from the wire.
//! A status for a command not in flight is counted and traced by the engine as unknown and
//! changes nothing; a fact out of its variable's range is rejected and counted; any other fact
//! is applied: with the key, a peer can mislead the methods as a faulty sensor would. Key handling (provisioning, rotation) is the board's.
//!
//! # Freshness across restarts
//! Each end keeps two 64-bit counters, [`Freshness`]: the last value it sent and the last it
//! took. Both must survive a restart, or a restarted end would send values its peer already took
//! (and be dropped until its counter passed them) and take again frames recorded before. The
//! board provides them: it stores [`Authenticated::freshness`] in non-volatile memory and hands
//! it back to [`Authenticated::new`] at boot. Writing flash on every frame wears it, so store
//! the counters rounded up to a step `S` (at most 2^15, e.g. 4096) every `S` frames, and at boot
//! resume at the stored value plus `S`: a restart skips up to `2S` values, which the receiver's
//! window (below) tolerates. A board with nothing non-volatile (the QEMU image) starts both at
//! zero: it is then exposed to a replay of frames recorded before its restart, until the peer's
//! counter passes them. Left for later: an authenticated challenge-response resynchronisation
//! (a nonce from each end, the counters restarted under the pair), which needs a nonce that
//! never repeats (a hardware RNG or a persistent boot counter), and key rotation.
//!
//! Only the low 16 bits of the freshness travel. The receiver takes the smallest value above its
//! last accepted one with those low bits: up to 65,535 frames may be lost in a row (or skipped
//! at a restart) before the two ends lose step; past that the peer's frames are dropped, a
//! reported failure, never a wrong message.
//!
//! # Sizes, and CAN
//! A message grows by [`TRAILER`] = 6 bytes. On serial (32-byte frames) every message of up to
//! 22 bytes keeps one frame, every message of the shipped domains among them (the fetch
//! domain's trigger frames in 18 bytes instead of 12, its session header included). A classic
//! CAN frame carries 8 data bytes beside the kind in its identifier, so only messages of at most
//! 3 bytes (heartbeat, acknowledgement; a cancel, with its session header, is 4) fit one with
//! their trailer; [`CanBus`](crate::wire::can::CanBus) carries a longer one, up to its 32 bytes,
//! as segments (two frames for every other message of the shipped domains). A message too long
//! for the inner transport with its trailer is sent as two, as SecOC's secured PDU collection
//! does: first a message of kind [`SPLIT`] carrying only the trailer, then the message
//! unchanged. The receiver keeps the trailer until a message checks against it, so a frame
//! slipped between the halves does not lose it; a lost half, or a forged one that displaces the
//! real (jamming, as garbling a frame is), leaves the message unverifiable, so it is dropped.
//! Splitting relies on the transport delivering the two halves in order: one transmit at a
//! time, as [`CanBus`](crate::wire::can::CanBus) does, or a FIFO mailbox. CAN FD (64-byte
//! frames) would carry every message in one frame; it is not implemented.

use crate::acting::platform::ErrorKind;
use crate::wire::can::MAX_KIND;
use crate::wire::message::kind;
use crate::wire::transport::{Dropped, Transport, MAX_MESSAGE};
use core::hash::Hasher;
use siphasher::sip::SipHasher24;

/// Bytes of the freshness value on the wire: its low 16 bits.
pub const FRESHNESS_SIZE: usize = 2;
/// Bytes of the truncated MAC.
pub const MAC_SIZE: usize = 4;
/// Bytes added to each message: freshness, then MAC.
pub const TRAILER: usize = FRESHNESS_SIZE + MAC_SIZE;
/// The kind byte of the first half of a split message, which carries its trailer only.
pub const SPLIT: u8 = MAX_KIND;

// The split kind must be no message's kind, and must fit a CAN identifier's kind field.
const _: () = {
    let mut k = 0;
    while k < kind::ALL.len() {
        assert!(kind::ALL[k] != SPLIT, "a message kind is the split kind");
        k += 1;
    }
};

/// The 128-bit key both ends share.
pub type Key = [u8; 16];

/// Freshness values are 64 bits: at a million frames a second they last half a million years.
type Fresh = u64;

/// The two freshness counters of one end, which a board keeps across restarts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Freshness {
    /// The last value sent.
    pub sent: u64,
    /// The last value taken from the peer.
    pub accepted: u64,
}

/// What the authentication dropped.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AuthCounters {
    /// Messages taken, their MAC and freshness right.
    pub authentic: u32,
    /// Frames whose MAC was wrong for any fresh value: forged, damaged, or missing a half.
    pub forged: u32,
    /// Frames with a right MAC but a freshness already taken: replays.
    pub replayed: u32,
}

/// Messages over `T`, each with a freshness value and a MAC; see the [module docs](self).
pub struct Authenticated<T> {
    inner: T,
    key: Key,
    /// This end's id and its peer's, in the MAC: a frame is bound to its sender.
    me: u8,
    peer: u8,
    fresh: Freshness,
    /// The session key the MAC of the session's messages covers ([`Transport::bind`]): a
    /// message recorded in an earlier session, before a reset that lost the freshness
    /// counters, fails it in the next.
    session: u16,
    /// Whether the message last taken was MACed under the session key.
    bound: bool,
    /// The trailer of a split message, waiting for its message.
    half: Option<[u8; TRAILER]>,
    /// The last message taken, its trailer stripped.
    rx: [u8; MAX_MESSAGE + TRAILER],
    counters: AuthCounters,
}

/// The truncated MAC of `message` sent by `sender` with freshness `fresh`; `None` for a message
/// longer than any of the protocol.
fn mac(
    key: &Key,
    sender: u8,
    fresh: Fresh,
    session: u16,
    message: &[u8],
) -> Option<[u8; MAC_SIZE]> {
    // Sender, freshness and session have fixed sizes, so the message's bytes cannot be shifted
    // into them. One buffer, one write: the hasher's tail handling is inlined once.
    let mut input = [0u8; MAC_INPUT];
    input[0] = sender;
    input[1..9].copy_from_slice(&fresh.to_le_bytes());
    input[9..11].copy_from_slice(&session.to_le_bytes());
    let n = 11 + message.len();
    input.get_mut(11..n)?.copy_from_slice(message);
    let mut h = SipHasher24::new_with_key(key);
    h.write(&input[..n]);
    let tag = h.finish().to_le_bytes();
    Some([tag[0], tag[1], tag[2], tag[3]])
}

/// The most bytes a MAC is computed over: sender, freshness, session key, the longest message.
const MAC_INPUT: usize = 1 + 8 + 2 + MAX_MESSAGE + TRAILER;

/// Whether a computed tag is `b`, in time independent of where they differ.
fn same(a: Option<[u8; MAC_SIZE]>, b: &[u8]) -> bool {
    a.is_some_and(|a| a.len() == b.len() && a.iter().zip(b).fold(0u8, |d, (x, y)| d | (x ^ y)) == 0)
}

/// What checking a message against a trailer found.
enum Verdict {
    /// Right MAC, fresh: the full freshness value.
    Fresh(Fresh),
    /// Right MAC for a freshness already taken.
    Replay,
    /// No freshness value makes the MAC right.
    Forged,
}

impl<T: Transport> Authenticated<T> {
    /// Messages over `inner` under `key`, sent as `me` to `peer` (two distinct ids, e.g. the
    /// engine 0 and its platform 1, or their CAN node numbers), the counters resumed at `fresh`.
    pub fn new(inner: T, key: Key, me: u8, peer: u8, fresh: Freshness) -> Self {
        const {
            assert!(
                TRAILER < T::MAX_MESSAGE,
                "the transport's frames cannot carry a split half: its kind and a trailer"
            )
        };
        Authenticated {
            inner,
            key,
            me,
            peer,
            fresh,
            session: 0,
            bound: true,
            half: None,
            rx: [0; MAX_MESSAGE + TRAILER],
            counters: AuthCounters::default(),
        }
    }

    /// The counters to keep across a restart.
    pub fn freshness(&self) -> Freshness {
        self.fresh
    }

    /// What was taken and dropped so far.
    pub fn counters(&self) -> AuthCounters {
        self.counters
    }

    /// The transport inside.
    pub fn inner(&mut self) -> &mut T {
        &mut self.inner
    }

    /// Checks `message` against `trailer`, sent by the peer, under the session key and, that
    /// failing, under none (a hello, a heartbeat); also whether the session key took.
    fn verify(&self, message: &[u8], trailer: &[u8]) -> (Verdict, bool) {
        let bound = self.verify_under(self.session, message, trailer);
        if self.session == 0 || !matches!(bound, Verdict::Forged) {
            return (bound, true);
        }
        (self.verify_under(0, message, trailer), false)
    }

    /// Checks `message` against `trailer` with the MAC over `session`.
    fn verify_under(&self, session: u16, message: &[u8], trailer: &[u8]) -> Verdict {
        let (low, tag) = trailer.split_at(FRESHNESS_SIZE.min(trailer.len()));
        let (Ok(low), true) = (<[u8; FRESHNESS_SIZE]>::try_from(low), tag.len() == MAC_SIZE) else {
            return Verdict::Forged;
        };
        let last = self.fresh.accepted;
        let low = u16::from_le_bytes(low) as Fresh;
        // The smallest value above the last taken whose low bits are these; the value below it
        // with the same low bits, to tell a replay from a forgery.
        let mut fresh = (last & !0xFFFF) | low;
        if fresh <= last {
            fresh = match fresh.checked_add(0x1_0000) {
                Some(f) => f,
                None => return Verdict::Forged,
            };
        }
        if same(mac(&self.key, self.peer, fresh, session, message), tag) {
            return Verdict::Fresh(fresh);
        }
        match fresh.checked_sub(0x1_0000) {
            Some(old) if same(mac(&self.key, self.peer, old, session, message), tag) => {
                Verdict::Replay
            }
            _ => Verdict::Forged,
        }
    }

    /// Checks the `n` bytes in `rx`: against the waiting half's trailer, else as message and
    /// trailer.
    /// Returns the message's length.
    fn take(&mut self, n: usize) -> Result<usize, Dropped> {
        let frame = self.rx.get(..n).ok_or(Dropped::Oversize)?;
        let mut verdict = Verdict::Forged;
        let mut bound = true;
        let mut len = n;
        if let Some(trailer) = self.half {
            (verdict, bound) = self.verify(frame, &trailer);
            // Kept until its own message comes: a frame slipped in between does not lose it.
            if let Verdict::Fresh(_) = verdict {
                self.half = None;
            }
        }
        if matches!(verdict, Verdict::Forged) && n > TRAILER {
            len = n - TRAILER;
            let (message, trailer) = frame.split_at(len);
            (verdict, bound) = self.verify(message, trailer);
        }
        match verdict {
            Verdict::Fresh(fresh) => {
                self.fresh.accepted = fresh;
                self.bound = bound;
                self.counters.authentic = self.counters.authentic.saturating_add(1);
                Ok(len)
            }
            Verdict::Replay => {
                self.counters.replayed = self.counters.replayed.saturating_add(1);
                Err(Dropped::Corrupt)
            }
            Verdict::Forged => {
                self.counters.forged = self.counters.forged.saturating_add(1);
                Err(Dropped::Corrupt)
            }
        }
    }
}

impl<T: Transport> Transport for Authenticated<T> {
    const MAX_MESSAGE: usize = if T::MAX_MESSAGE < MAX_MESSAGE {
        T::MAX_MESSAGE
    } else {
        MAX_MESSAGE
    };

    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.seal(message, 0)
    }

    fn bind(&mut self, key: u16) {
        self.session = key;
    }

    fn send_bound(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.seal(message, self.session)
    }

    fn bound(&self) -> bool {
        self.bound
    }

    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        self.open()
    }
}

impl<T: Transport> Authenticated<T> {
    /// Sends `message` with its freshness and its MAC over `session`.
    fn seal(&mut self, message: &[u8], session: u16) -> Result<(), ErrorKind> {
        // A value is spent even if the send fails: none is ever used twice.
        let fresh = self.fresh.sent.checked_add(1).ok_or(ErrorKind::Other)?;
        self.fresh.sent = fresh;
        let mut trailer = [0u8; TRAILER];
        trailer[..FRESHNESS_SIZE].copy_from_slice(&(fresh as u16).to_le_bytes());
        let tag = mac(&self.key, self.me, fresh, session, message).ok_or(ErrorKind::Other)?;
        trailer[FRESHNESS_SIZE..].copy_from_slice(&tag);
        let n = message.len() + TRAILER;
        if n <= T::MAX_MESSAGE {
            let mut out = [0u8; MAX_MESSAGE + TRAILER];
            let (head, tail) = out
                .get_mut(..n)
                .ok_or(ErrorKind::Other)?
                .split_at_mut(message.len());
            head.copy_from_slice(message);
            tail.copy_from_slice(&trailer);
            self.inner.send(&out[..n])
        } else {
            let mut half = [SPLIT; 1 + TRAILER];
            half[1..].copy_from_slice(&trailer);
            self.inner.send(&half)?;
            self.inner.send(message)
        }
    }

    /// The next message received whose MAC and freshness are right.
    fn open(&mut self) -> Option<Result<&[u8], Dropped>> {
        let mut halves = 0;
        let n = loop {
            let frame = match self.inner.receive()? {
                Ok(frame) => frame,
                Err(e) => return Some(Err(e)),
            };
            if let [SPLIT, trailer @ ..] = frame {
                // A half is kept and its message read in the same call; a second half in a row
                // replaces it and ends the call, so a flood of halves is bounded as any frames.
                self.half = <[u8; TRAILER]>::try_from(trailer).ok();
                halves += 1;
                if self.half.is_none() || halves > 1 {
                    self.counters.forged = self.counters.forged.saturating_add(1);
                    return Some(Err(Dropped::Corrupt));
                }
                continue;
            }
            match self.rx.get_mut(..frame.len()) {
                Some(slot) => slot.copy_from_slice(frame),
                None => return Some(Err(Dropped::Oversize)),
            }
            break frame.len();
        };
        Some(self.take(n).map(|len| &self.rx[..len]))
    }
}
