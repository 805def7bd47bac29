//! Sessions and reliable delivery, the same at both ends of a wire.
//!
//! **Session.** Each end has a session number, its [`Incarnation`]: fresh at every start (a
//! boot counter, a hardware RNG, a timer's value). Its `Hello` says the domain's hash, its own
//! number and the peer's as it knows it; an end answers every hello that does not know its
//! number yet, and says hello again, with a backoff, until the peer's hello (or a sequenced
//! message of the session) shows it knows both. A hello with another number than the peer's
//! known one is a restart ([`Greeting::restarted`]); a hello of the known number naming no peer,
//! from a peer that knew this end, is a loss or a restart that kept its number
//! ([`Greeting::lost`]). Either way the session is **renumbered** ([`Session::renumber`]):
//! numbering starts again from 0 at both ends (an end that loses its peer renumbers at once,
//! and its hello, naming none, makes the peer renumber too), and of what was unacknowledged
//! only what stays true ([`Message::survives`]) is sent again. Commands do not survive: the
//! engine fails those in flight ([`crate::Reason::LinkLost`]) and the platform's end cancels
//! them; tasks do, through the platform's ledger ([`crate::wire::endpoint`]).
//!
//! **Delivery.** Every sequenced message carries the session's tag (both numbers XORed: any
//! restart changes it, so a late frame of an old session is dropped) and a sequence number per
//! direction. The receiver takes only the number it expects next (go-back-N): duplicates and
//! anything after a gap are dropped and acknowledged with the number still expected, which the
//! sender reads as a request to send its window again; it also does so when the oldest message
//! waits longer than its timeout. Go-back-N rather than a reorder buffer: the receiver keeps no
//! out-of-order messages at all, which is what the firmware's RAM prefers, and over a serial
//! line or one CAN sender frames come in order anyway, so a gap means a loss.
//! A receiver that cannot take a message (its inbox is full) does not advance: the message is
//! not acknowledged, and comes again. A sequenced message goes out only once the ends are
//! paired ([`Session::paired`]: the peer accepted, its number known); before, it waits in the
//! window, since a tag of one number alone could be the tag of another session.
//!
//! **Liveness.** Each end bounds how long it waits for its peer, in ticks of its own clock (the
//! same bound at both ends, [`LIVENESS`] unless configured): it takes the peer as lost when no
//! valid frame came from it for that long, or when its oldest unacknowledged message waited that
//! long with no acknowledgement moving the window on ([`Session::lapsed`]). The second bound
//! catches a peer that keeps talking but no longer takes this end's messages (it restarted and
//! its hello was lost, or only this end's longer frames fail to reach it). Such a peer is taken
//! back only by its hello, answering this end's, which names no peer: the peer learns of the
//! loss ([`Greeting::lost`]) and renumbers too. An open session is kept alive only by frames
//! of the session (tagged ones, hellos), not by a peer's bare heartbeats. The engine's end then
//! fails the commands in flight with a named failure ([`crate::Reason::LinkLost`]) and says
//! hello again; the platform's end counts the loss
//! ([`crate::wire::endpoint::Endpoint::losses`]), and a host ends its run on it, reporting it. A
//! session that cannot be opened is lost the same way at the platform's end: what it has to
//! send waits unacknowledged. Nothing waits for ever.

use crate::acting::domain::Domain;
pub use crate::wire::message::Incarnation;
use crate::wire::message::{Header, Message, WireDomain, SEQ_MASK, TAG_BITS};
use heapless::Deque;

/// The longest gap between two hellos of an end waiting for its peer, in ticks.
pub const MAX_HELLO_GAP: u32 = 16;

/// The default liveness bound, in ticks: an end takes its peer as lost after this long without
/// a valid frame from it, or with its oldest message unacknowledged this long. Above
/// the longest hello gap several times over, so a handshake over a lossy line has a few hellos
/// to get through before it counts as failed.
pub const LIVENESS: u32 = 100;

/// The tag of the session between ends numbered `a` and `b`: both XORed, folded into
/// [`TAG_BITS`].
pub fn tag(a: Incarnation, b: Incarnation) -> u8 {
    let x = a ^ b;
    let x = (x ^ (x >> 8)) as u8;
    (x ^ (x >> TAG_BITS) ^ (x >> (2 * TAG_BITS))) & ((1 << TAG_BITS) - 1)
}

/// The key of the session between ends numbered `a` and `b` (in either order; see
/// [`Session::key`]).
pub fn key(a: Incarnation, b: Incarnation) -> u16 {
    // Two ends of the same number would XOR to 0, which means "none".
    (mix(a) ^ mix(b)).max(1)
}

/// A bijection of the 16-bit numbers that spreads neighbours apart: an odd multiplier and a
/// shift, each invertible.
fn mix(n: Incarnation) -> u16 {
    let n = n.wrapping_mul(0x9E37);
    let n = n ^ (n >> 7);
    n.wrapping_mul(0x2C1B)
}

/// The number after `n`, never 0: the session an end opens after losing its peer.
fn next(n: Incarnation) -> Incarnation {
    n.wrapping_add(1).max(1)
}

/// Whether number `a` comes after `b` (serial-number arithmetic: within half the numbers
/// ahead). An end's numbers only grow: a boot counter, [`Session::lose`]'s next number, a
/// host's clock. A hello whose number is behind the peer's known one is of an earlier session,
/// so it is ignored while the peer is accepted; once the peer is lost, any number is taken
/// (a board whose fresh number came out behind waits at most the liveness bound).
pub fn newer(a: Incarnation, b: Incarnation) -> bool {
    (a.wrapping_sub(b) as i16) > 0
}

/// Whether the peer said hello with our domain's hash.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Peer {
    /// No hello yet.
    Unknown,
    /// Same domain.
    Accepted,
    /// Another domain: everything but a new hello is refused.
    Foreign(u32),
}

/// What a hello changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Greeting {
    /// The peer started again: what was in flight in the old session is lost.
    pub restarted: bool,
    /// The peer does not know this end's session yet: say hello to it.
    pub answer: bool,
    /// The peer, in the same session and confirmed, says it no longer knows this end (its
    /// hello names none): it lost this end under its liveness bound (this end silent to it,
    /// or its messages unacknowledged), or it restarted and came back with the same number.
    /// The session was renumbered.
    pub lost: bool,
    /// A hello of an earlier session (its number behind the peer's), ignored.
    pub stale: bool,
    /// A hello of another domain while the peer is accepted, ignored.
    pub foreign: bool,
}

/// What a sequenced message received is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arrival {
    /// The next one expected: take it, and [`Session::took`] it if it was taken.
    Next,
    /// A repeat, or one after a gap (one before it was lost or not taken): dropped, and
    /// acknowledged with what is expected, so what is missing comes again.
    Repeat,
    /// Of another session, or from a peer with no session: dropped.
    Stale,
}

/// One end's session and its sequenced messages awaiting acknowledgement (at most `WINDOW`,
/// at most 31 so numbers of 5 bits stay comparable).
// In this order (`repr(C)`): the bytes within the 32 a Cortex-M0 loads or stores a byte at in
// one instruction, the ticks within its 128 for a word, the window last.
#[repr(C)]
pub struct Session<D: Domain, const WINDOW: usize> {
    mine: Incarnation,
    /// The peer's session number; 0 while none is known.
    theirs: Incarnation,
    /// Whether the peer has shown it knows this end's session.
    confirmed: bool,
    /// Whether a sequenced message out of step (not the one expected next) arrived since the
    /// last one in step: see [`Session::astray`].
    astray: bool,
    /// Whether this end waits for a hello of the peer's that names it before it takes itself
    /// as known ([`Session::until_named`]).
    unnamed: bool,
    next_tx: u8,
    next_rx: u8,
    ack_due: bool,
    peer: Peer,
    /// The tick the window was last sent at.
    sent: u32,
    hello_at: u32,
    hello_gap: u32,
    /// The tick the peer was last heard within the session, or the wait for it began.
    heard: u32,
    /// The tick the window last moved on (or had nothing waiting), or the wait began.
    progress: u32,
    /// The tick the run of messages out of step began (the first of them, or the end of a
    /// silence within it).
    astray_at: u32,
    /// The tick the last message out of step arrived: a run lasts while they keep coming.
    repeat_at: u32,
    window: Deque<(u8, Message<D>), WINDOW>,
}

impl<D: WireDomain, const WINDOW: usize> Session<D, WINDOW> {
    /// A session numbered `mine` (0 is taken as 1: it means "none").
    pub fn new(mine: Incarnation) -> Self {
        const {
            assert!(
                WINDOW > 0 && WINDOW <= SEQ_MASK as usize,
                "a window holds 1 to 31 messages"
            )
        };
        Session {
            mine: if mine == 0 { 1 } else { mine },
            theirs: 0,
            peer: Peer::Unknown,
            confirmed: false,
            astray: false,
            unnamed: false,
            astray_at: 0,
            repeat_at: 0,
            next_tx: 0,
            window: Deque::new(),
            sent: 0,
            next_rx: 0,
            ack_due: false,
            hello_at: 0,
            hello_gap: 0,
            heard: 0,
            progress: 0,
        }
    }

    /// The session of an end whose number may repeat across its restarts (a board with no
    /// boot counter nor RNG to draw one from: the engine's end), in its first session: until
    /// a hello of the peer's names it, its hellos name no peer and only such a hello confirms
    /// it. A peer that still holds the session of its previous incarnation (the same two
    /// numbers) so always hears from it that it knows no peer ([`Greeting::lost`]) and
    /// renumbers, however the new incarnation came to know the peer's number (from the old
    /// session's hello, come late), and no numbered frame or acknowledgement of the old
    /// session, which the new one's look like, confirms it. Found by `lab explore --k 3`: an
    /// engine restarted under its number just after it took a task, the platform's old hello
    /// reached it and its own was lost; the platform's acknowledgement then confirmed it, and
    /// the task, acknowledged by the old incarnation, was never told to the new one.
    pub fn until_named(mut self) -> Self {
        self.unnamed = true;
        self
    }

    /// Starts the liveness clocks at `now`: the peer has [`Session::lapsed`]'s bound from here to
    /// be heard, and the window to move on.
    pub fn wait_from(&mut self, now: u32) {
        self.heard = now;
        self.progress = now;
    }

    /// A valid frame came from the peer at `now`. While the session is not open this also
    /// makes the next hello due at once: the backoff spares a line nobody answers on, not a
    /// peer that is talking (over a lossy line, each hello is one more chance to get through).
    pub fn hear(&mut self, now: u32) {
        if now.wrapping_sub(self.heard) > 2 {
            // A silence (the peer beats every tick) ends a run of messages out of step: only
            // a peer heard all along while none of its messages fits counts as astray.
            self.astray_at = now;
            self.repeat_at = now;
        }
        self.heard = now;
        if !self.confirmed {
            self.hello_gap = 0;
        }
    }

    /// Whether the peer is overdue at `now` under the liveness bound `bound`: nothing heard
    /// from it for `bound` ticks, or messages waiting unacknowledged that long
    /// with the window not moving on, or the ends out of step ([`Session::astray`]). Ages, not deadlines, are compared: right when the clock
    /// wraps.
    pub fn lapsed(&self, now: u32, bound: u32) -> bool {
        now.wrapping_sub(self.heard) >= bound
            || (!self.window.is_empty() && now.wrapping_sub(self.progress) >= bound)
            || self.astray(bound)
    }

    /// Whether the two ends' numbering of the session disagree, under the liveness bound
    /// `bound`: for a quarter of it the peer was heard and sent sequenced messages of the
    /// session, and none was the one expected next. Both ends then hold the same numbers but
    /// not the same session: one restarted under its old number and was taken for itself by a
    /// frame of the earlier session (the old hello, the old numbered messages), so it told the
    /// other nothing, and go-back-N never meets again (each end drops what the other sends, and
    /// its acknowledgements fall outside the other's window). Found by `lab explore --k 3`: an
    /// engine restarted under its number, the platform's old hello reaching it, its own lost.
    /// The end that notices it first opens a new session ([`Session::lose`]), which the other
    /// takes as a restart; a quarter, so the engine's end notices it (and the platform
    /// renumbers) before the platform's window waits the whole bound and it loses the engine.
    /// Over a line that loses frames, a run of messages out of step ends at the next one sent
    /// again, a tick or two later.
    pub fn astray(&self, bound: u32) -> bool {
        // From the run's first message out of step to its last, not to now: a partition within
        // the run (its end restarts the run, see [`Session::hear`]) is no sign of being astray,
        // and neither is one frame repeated (a retransmission the wire doubled) followed by a
        // peer that acknowledges and beats but has nothing new to send.
        self.astray && self.repeat_at.wrapping_sub(self.astray_at) >= bound / 4
    }

    /// Ticks since the peer was last heard within the session, at `now`.
    pub fn silent_for(&self, now: u32) -> u32 {
        now.wrapping_sub(self.heard)
    }

    /// Whether `m`, received with `header` and checked `bound` to the session's key or not,
    /// is a sign of the peer's life: its hello, or a message of the session (bound to its key
    /// and tagged with its tag); while no session is open, anything valid. Frames of an earlier
    /// session, another domain's hellos and bare heartbeats (what an end says that has no
    /// session) do not keep an open session alive.
    pub fn is_life(&self, header: Option<Header>, m: &Message<D>, bound: bool) -> bool {
        if !self.is_open() {
            return true;
        }
        let tag = match (header, m) {
            // Not one behind the peer's number: of an earlier session, or of a peer restarted
            // under a number behind (its boot counter behind the numbers its last session
            // opened after losses); either way not the session's peer, which must be heard to
            // keep the session, so that it is lost within the bound and any number taken.
            (_, Message::Hello { hash, session, .. }) => {
                return *hash == D::HASH && !self.behind(*session)
            }
            (Some(h), _) => h.tag,
            (None, Message::Ack { tag, .. }) => *tag,
            _ => return false,
        };
        tag == self.tag() && bound
    }

    /// Whether the peer's hello of number `session` is behind the number known for it.
    fn behind(&self, session: Incarnation) -> bool {
        self.theirs != 0 && session != self.theirs && !newer(session, self.theirs)
    }

    /// This end's session number.
    pub fn number(&self) -> Incarnation {
        self.mine
    }

    /// The peer's state.
    pub fn peer(&self) -> Peer {
        self.peer
    }

    /// Takes the peer as gone at `now` (silent, or not acknowledging): it must say hello
    /// again, and the session is renumbered ([`Session::renumber`]): this end's hello, naming
    /// no peer, tells the peer of the loss ([`Greeting::lost`]), and it renumbers too, so both
    /// start again from 0 whatever each had taken before. The liveness clocks start again.
    pub fn lose(&mut self, now: u32) {
        self.peer = Peer::Unknown;
        self.hello_gap = 0;
        self.reopen();
        self.wait_from(now);
    }

    /// Whether this end is paired with its peer: the peer accepted and its number known, so
    /// what it sends carries the tag (and, where the transport binds, the key) of both numbers.
    /// Until then sequenced messages wait in the window, unsent: under a tag of this end's
    /// number alone (or of a peer since lost), one would pass for a message of any session
    /// whose two numbers fold to the same tag, one in eight, where no frame check binds the
    /// key (CAN, SLCAN). Found by `rae-host explore`: a platform restarted as 3 sent a task
    /// under tag(3, 0), which an engine still in session (1, 2) with its previous incarnation
    /// took, and took again when the session was renumbered.
    pub fn paired(&self) -> bool {
        // An end waiting to be named sends nothing of the session either: the peer then cannot
        // take it as confirmed while its hellos still name no peer (which would read as a loss).
        self.peer == Peer::Accepted && self.theirs != 0 && !self.unnamed
    }

    /// Whether both ends know each other's session.
    pub fn is_open(&self) -> bool {
        self.peer == Peer::Accepted && self.confirmed
    }

    /// The tag sequenced messages of this session carry: both numbers XORed, folded into
    /// [`TAG_BITS`]. Successive session numbers of one end (a boot counter) give different
    /// tags for 7 restarts in a row.
    pub fn tag(&self) -> u8 {
        tag(self.mine, self.theirs)
    }

    /// The session's key, which frames of the session are bound to where the transport has a
    /// check to fold it into ([`crate::wire::Transport::bind`]): both numbers, each mixed by
    /// a bijection, XORed, so both ends compute the same key and a change of either number
    /// always changes it (a frame of an earlier session then fails the check); 0 while no peer
    /// is known.
    pub fn key(&self) -> u16 {
        if self.theirs == 0 {
            return 0;
        }
        key(self.mine, self.theirs)
    }

    /// This end's hello. While the peer is not accepted (never heard, or lost to silence), or
    /// has not named this end yet where it must ([`Session::until_named`]), it names no peer
    /// session, so the peer answers even if it still takes this end as known.
    pub fn hello(&self) -> Message<D> {
        Message::Hello {
            hash: D::HASH,
            session: self.mine,
            peer: if self.peer == Peer::Accepted && !self.unnamed {
                self.theirs
            } else {
                0
            },
        }
    }

    /// Whether a hello is due at `now` (none yet confirmed), spacing them 1, 2, 4 … up to
    /// [`MAX_HELLO_GAP`] ticks apart while nothing is heard from the peer.
    pub fn hello_due(&mut self, now: u32) -> bool {
        if self.confirmed || now.wrapping_sub(self.hello_at) < self.hello_gap {
            return false;
        }
        self.hello_at = now;
        self.hello_gap = (self.hello_gap * 2).clamp(1, MAX_HELLO_GAP);
        true
    }

    /// Handles the peer's hello, received at `now`.
    pub fn on_hello(
        &mut self,
        hash: u32,
        session: Incarnation,
        peer: Incarnation,
        now: u32,
    ) -> Greeting {
        if (hash != D::HASH || session == 0) && self.peer == Peer::Accepted {
            // Another controller's or program's, while the peer is here: it cuts nothing.
            return Greeting {
                foreign: true,
                ..Greeting::default()
            };
        }
        if hash != D::HASH || session == 0 {
            self.peer = Peer::Foreign(hash);
            self.confirmed = false;
            return Greeting::default();
        }
        if self.peer == Peer::Accepted && self.behind(session) {
            // A hello of an earlier session of the peer's (numbers only grow), come late.
            return Greeting {
                stale: true,
                ..Greeting::default()
            };
        }
        let restarted = self.theirs != 0 && session != self.theirs;
        // The same peer, which knew this end, now names none: it lost this end, or it
        // restarted with the same number. Either way it numbers from 0 again.
        let lost = !restarted && self.theirs != 0 && self.confirmed && peer == 0;
        if self.theirs == 0 {
            // The first peer: what this end queued before it is for it, all of it.
            self.theirs = session;
            self.confirmed = false;
            self.next_rx = 0;
        } else if restarted {
            self.theirs = session;
            self.renumber();
        } else if lost {
            self.reopen();
        }
        if self.peer != Peer::Accepted {
            // Found (again): the window has the whole bound from here to move on.
            self.wait_from(now);
        }
        self.peer = Peer::Accepted;
        if peer == self.mine {
            self.confirmed = true;
            self.unnamed = false;
        } else if self.confirmed {
            // The peer no longer knows this end (it lost it to silence): hello again, from
            // the shortest gap, until it shows it does.
            self.confirmed = false;
            self.hello_gap = 0;
        }
        Greeting {
            restarted,
            answer: peer != self.mine,
            lost,
            stale: false,
            foreign: false,
        }
    }

    /// A new session under this end's next number, renumbered: the tag and the key change, so
    /// no frame of the old one passes for the new (an acknowledgement of old numbers least of
    /// all), and the peer takes the new number as a restart and renumbers too.
    fn reopen(&mut self) {
        self.renumber();
        self.mine = next(self.mine);
    }

    /// Numbering starts again at both ends (a new session, or the same one after a loss):
    /// nothing sent before is taken any more, and of the window only what survives a loss or
    /// a restart ([`Message::survives`]) is kept, to be sent again under new numbers. What does
    /// not survive is the other end's to recover: the commands in flight failed
    /// ([`crate::Reason::LinkLost`]) or cancelled, the open tasks asked again.
    pub fn renumber(&mut self) {
        self.confirmed = false;
        self.astray = false;
        self.next_rx = 0;
        self.next_tx = 0;
        for _ in 0..self.window.len() {
            if let Some((_, m)) = self.window.pop_front() {
                if m.survives() {
                    let _ = self.window.push_back((self.next_tx, m));
                    self.next_tx = (self.next_tx + 1) & SEQ_MASK;
                }
            }
        }
    }

    /// Whether the window has no room for another message.
    pub fn is_full(&self) -> bool {
        self.window.is_full()
    }

    /// Whether every message sent was acknowledged.
    pub fn is_settled(&self) -> bool {
        self.window.is_empty()
    }

    /// The number the next message sent will carry.
    pub fn next_tx(&self) -> u8 {
        self.next_tx
    }

    /// The number expected next from the peer.
    pub fn next_rx(&self) -> u8 {
        self.next_rx
    }

    /// Queues `message` to be sent at `now`; its header, or the message back if the window is
    /// full.
    pub fn queue(&mut self, message: Message<D>, now: u32) -> Result<Header, Message<D>> {
        let seq = self.next_tx;
        if self.window.is_empty() {
            self.sent = now;
            self.progress = now;
        }
        self.window.push_back((seq, message)).map_err(|(_, m)| m)?;
        self.next_tx = (seq + 1) & SEQ_MASK;
        Ok(Header {
            tag: self.tag(),
            seq,
        })
    }

    /// [`Session::queue`], handing back the message as queued, to be encoded from the window:
    /// `None` (the message dropped) if the window is full.
    pub fn queue_latest(&mut self, message: Message<D>, now: u32) -> Option<(Header, &Message<D>)> {
        let header = self.queue(message, now).ok()?;
        self.window.back().map(|(_, m)| (header, m))
    }

    /// Sorts a sequenced message received with `header`.
    pub fn arrival(&mut self, header: Header) -> Arrival {
        if self.peer != Peer::Accepted || self.theirs == 0 || header.tag != self.tag() {
            return Arrival::Stale;
        }
        // Only a peer that knows both numbers computes this tag (or its previous incarnation,
        // of the same number: see [`Session::until_named`]).
        self.confirmed |= !self.unnamed;
        // Nor does an end waiting to be named acknowledge: the peer would take it as confirmed.
        self.ack_due = !self.unnamed;
        if header.seq == self.next_rx {
            self.astray = false;
            Arrival::Next
        } else {
            if !self.astray {
                self.astray = true;
                // Heard just now ([`Session::hear`] comes first).
                self.astray_at = self.heard;
            }
            self.repeat_at = self.heard;
            Arrival::Repeat
        }
    }

    /// The message expected next was taken.
    pub fn took(&mut self) {
        self.next_rx = (self.next_rx + 1) & SEQ_MASK;
    }

    /// The acknowledgement to send, if one is due.
    pub fn ack(&mut self) -> Option<Message<D>> {
        core::mem::take(&mut self.ack_due).then(|| self.nudge())
    }

    /// An acknowledgement of what arrived so far, due or not (it asks the peer for what is
    /// missing).
    pub fn nudge(&self) -> Message<D> {
        Message::Ack {
            tag: self.tag(),
            next: self.next_rx,
        }
    }

    /// Handles the peer's acknowledgement, received at `now`; `true` if the window should be
    /// sent again (the peer still expects its oldest message).
    pub fn on_ack(&mut self, tag: u8, next: u8, now: u32) -> bool {
        if tag != self.tag() || self.theirs == 0 {
            return false;
        }
        // Only a peer that knows both numbers computes this tag.
        if self.peer == Peer::Accepted && !self.unnamed {
            self.confirmed = true;
        }
        let Some(&(oldest, _)) = self.window.front() else {
            return false;
        };
        let acked = (next.wrapping_sub(oldest) & SEQ_MASK) as usize;
        if acked == 0 {
            self.sent = now;
            return true;
        }
        // An acknowledgement past what was sent is not one of ours.
        if acked <= self.window.len() {
            for _ in 0..acked {
                self.window.pop_front();
            }
            self.sent = now;
            self.progress = now;
        }
        false
    }

    /// Whether the window waited `timeout` ticks or more unacknowledged at `now`, so it should
    /// be sent again; the wait starts over.
    pub fn resend_due(&mut self, now: u32, timeout: u32) -> bool {
        if self.window.is_empty() || now.wrapping_sub(self.sent) < timeout {
            return false;
        }
        self.sent = now;
        true
    }

    /// The messages awaiting acknowledgement, oldest first, each with its header.
    pub fn window(&self) -> impl Iterator<Item = (Header, &Message<D>)> {
        let tag = self.tag();
        self.window
            .iter()
            .map(move |(seq, m)| (Header { tag, seq: *seq }, m))
    }

    /// The messages awaiting acknowledgement, oldest first.
    pub fn pending(&self) -> impl Iterator<Item = &Message<D>> {
        self.window.iter().map(|(_, m)| m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mixer is a bijection (exhaustively), so a change of either end's number always
    /// changes the session's key.
    #[test]
    fn the_key_changes_with_either_number() {
        let mut seen = std::vec![false; 1 << 16];
        for n in 0..=u16::MAX {
            let m = mix(n) as usize;
            assert!(!seen[m], "{n:#x}");
            seen[m] = true;
        }
    }

    #[test]
    fn numbers_compare_as_serial_numbers() {
        assert!(newer(2, 1));
        assert!(!newer(1, 2));
        assert!(newer(1, u16::MAX), "past the wrap");
        assert!(!newer(5, 5));
    }
}
