//! The engine's end of a wire: a [`Platform`] over any [`Transport`].
//!
//! [`Link`] turns triggers and outcomes into [`Message`]s, encodes them once and hands the bytes
//! to the transport, which frames them; and it decodes the peer's messages into the engine's
//! [`Input`]s. It keeps the promises a wire needs, whatever carries the messages (a
//! serial line, [`crate::wire::serial::Serial`]; a CAN bus, [`crate::wire::can::CanBus`]): a command whose
//! status does not come back within `timeout` ticks fails; an outcome is repeated until the peer
//! acknowledges it, so a link that drops and comes back loses none; a peer built from another
//! domain (its `Hello` hash differs) is refused; everything received damaged, oversize or not a
//! message of the domain is counted and dropped.

use crate::acting::domain::Domain;
use crate::acting::platform::{CommandId, ErrorKind, Input, Outcome, Platform, Reason, Status};
use crate::wire::message::{Message, WireDomain};
use heapless::{Deque, Vec};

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
}

/// Encodes `message` once and sends it over `transport`.
pub fn send<D: WireDomain, T: Transport>(
    transport: &mut T,
    message: &Message<D>,
) -> Result<(), ErrorKind> {
    let mut buf = [0u8; MAX_MESSAGE];
    let n = message.encode(&mut buf).map_err(|_| ErrorKind::Other)?;
    transport.send(buf.get(..n).ok_or(ErrorKind::Other)?)
}

/// The next message `transport` received, decoded; `None` when nothing more is waiting.
pub fn receive<D: WireDomain, T: Transport>(
    transport: &mut T,
) -> Option<Result<Message<D>, Dropped>> {
    Some(match transport.receive()? {
        Ok(bytes) => Message::decode(bytes).map_err(|_| Dropped::Unknown),
        Err(e) => Err(e),
    })
}

/// Fails to compile unless every message of `D` fits both a link's buffer and one frame of `T`.
pub const fn check_fits<D: WireDomain, T: Transport>() {
    assert!(
        Message::<D>::MAX_SIZE <= MAX_MESSAGE,
        "a message of this domain is longer than a link's buffer"
    );
    assert!(
        Message::<D>::MAX_SIZE <= T::MAX_MESSAGE,
        "a message of this domain does not fit one frame of this transport"
    );
}

/// What the link has seen go wrong, for health monitoring.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinkCounters {
    /// Messages received whole and valid.
    pub frames: u32,
    /// Frames dropped as damaged.
    pub corrupt: u32,
    /// Frames dropped for being longer than the transport holds.
    pub oversize: u32,
    /// Intact frames that were not a message of this domain.
    pub unknown: u32,
    /// Messages refused because the peer's domain hash differs, or that it should not send.
    pub refused: u32,
    /// Inputs dropped because the inbox was full.
    pub dropped: u32,
    /// Commands failed by timeout.
    pub timeouts: u32,
    /// Sends that failed.
    pub write_errors: u32,
    /// Statuses dropped because their command had already finished (a repeat, or a `failed`
    /// after `done`).
    pub stale: u32,
    /// Times the peer fell silent for longer than allowed and was taken as lost.
    pub silences: u32,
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

/// The engine's platform over the transport `T`. `INBOX`: inputs waiting for the engine;
/// `FLIGHT`: commands awaiting their final status; `OUTCOMES`: outcomes awaiting acknowledgement.
pub struct Link<
    D: Domain,
    T,
    const INBOX: usize = 16,
    const FLIGHT: usize = 8,
    const OUTCOMES: usize = 4,
> {
    transport: T,
    inbox: Deque<Input<D>, INBOX>,
    /// Commands awaiting their final status, with the tick they were triggered at.
    flight: Vec<(CommandId, u32), FLIGHT, u8>,
    /// The latest commands whose final status reached the engine: a later status for one of
    /// them cannot overwrite it.
    finished: [Option<CommandId>; FLIGHT],
    /// Where the next finished command is written in `finished`, round.
    next_finished: usize,
    outcomes: Vec<(u16, D::Task, Outcome), OUTCOMES, u8>,
    next_seq: u16,
    now: u32,
    timeout: u32,
    /// Ticks without a valid frame after which the peer is taken as lost; `None`: never.
    silence: Option<u32>,
    /// The tick of the last valid frame.
    heard: u32,
    peer: Peer,
    /// A message not for the engine that came before anyone took it (a `Sync` read while the
    /// engine polls), kept for the next [`Link::pump_with`].
    aside: Option<Message<D>>,
    counters: LinkCounters,
}

impl<
        D: WireDomain,
        T: Transport,
        const INBOX: usize,
        const FLIGHT: usize,
        const OUTCOMES: usize,
    > Link<D, T, INBOX, FLIGHT, OUTCOMES>
{
    /// The most frames one pump takes: enough to fill the inbox from empty and reach the
    /// message behind it, so a flood of frames cannot keep the engine from its step.
    pub const PUMP_FRAMES: usize = INBOX + 1;

    /// A link over `transport`; a command not finished `timeout` ticks after its trigger fails.
    pub fn new(transport: T, timeout: u32) -> Self {
        const { check_fits::<D, T>() };
        Link {
            transport,
            inbox: Deque::new(),
            flight: Vec::new(),
            finished: [None; FLIGHT],
            next_finished: 0,
            outcomes: Vec::new(),
            next_seq: 0,
            now: 0,
            timeout,
            silence: None,
            heard: 0,
            peer: Peer::Unknown,
            aside: None,
            counters: LinkCounters::default(),
        }
    }

    /// The link with its clock at `now`: a board's timer that has run a while.
    pub fn at(mut self, now: u32) -> Self {
        self.now = now;
        self.heard = now;
        self
    }

    /// The link taking its peer as lost after `ticks` without a valid frame (its heartbeats
    /// count): every command in flight then fails with [`Reason::LinkLost`], and the peer must
    /// say hello again before new triggers go out.
    pub fn with_silence(mut self, ticks: u32) -> Self {
        self.silence = Some(ticks);
        self
    }

    /// What went wrong so far.
    pub fn counters(&self) -> LinkCounters {
        self.counters
    }

    /// The peer's state.
    pub fn peer(&self) -> Peer {
        self.peer
    }

    /// The transport.
    pub fn transport(&mut self) -> &mut T {
        &mut self.transport
    }

    /// Sends one message.
    pub fn send(&mut self, message: &Message<D>) -> Result<(), ErrorKind> {
        send(&mut self.transport, message).inspect_err(|_| self.counters.write_errors += 1)
    }

    /// Says hello with the domain's hash.
    pub fn hello(&mut self) -> Result<(), ErrorKind> {
        self.send(&Message::Hello { hash: D::HASH })
    }

    /// Moves time on by one tick: a peer silent too long is lost, commands past their deadline
    /// fail, unacknowledged outcomes are sent again, and a heartbeat goes out.
    pub fn tick(&mut self) {
        self.now = self.now.wrapping_add(1);
        let quiet = self.now.wrapping_sub(self.heard);
        if self.peer == Peer::Accepted && self.silence.is_some_and(|s| quiet >= s) {
            self.counters.silences += 1;
            self.peer = Peer::Unknown;
            for k in 0..self.flight.len() {
                let (id, _) = self.flight[k];
                self.push(Input::Status(id, Status::Failed(Reason::LinkLost)));
            }
            self.flight.clear();
        }
        let mut k = 0;
        while k < self.flight.len() {
            let (id, sent) = self.flight[k];
            // The age, not the deadline, is compared: it stays right when the clock wraps.
            if self.now.wrapping_sub(sent) >= self.timeout {
                self.flight.swap_remove(k);
                self.counters.timeouts += 1;
                self.push(Input::Status(id, Status::Failed(Reason::Timeout)));
            } else {
                k += 1;
            }
        }
        for k in 0..self.outcomes.len() {
            let (seq, task, outcome) = self.outcomes[k].clone();
            let _ = self.send(&Message::Outcome { seq, task, outcome });
        }
        let _ = self.send(&Message::Heartbeat {
            seq: self.now as u16,
        });
    }

    /// Takes the messages waiting on the transport, at most [`Self::PUMP_FRAMES`] a call. An
    /// input that finds the inbox full is dropped and counted, so the link never stops reading
    /// (a `Sync` or an acknowledgement behind a flood of inputs still arrives).
    pub fn pump(&mut self) {
        self.pump_with(|_| false);
    }

    /// As [`pump`](Self::pump), offering each message from an accepted peer that is not for the
    /// engine (a `Sync`) to `other`, which says whether it took it; the pump ends at one taken, and
    /// the latest one not taken is kept for the next call.
    pub fn pump_with(&mut self, mut other: impl FnMut(&Message<D>) -> bool) {
        if let Some(m) = self.aside.take() {
            if other(&m) {
                return;
            }
            self.aside = Some(m);
        }
        for _ in 0..Self::PUMP_FRAMES {
            match receive(&mut self.transport) {
                None => break,
                Some(Ok(m)) => {
                    self.counters.frames += 1;
                    self.heard = self.now;
                    if let Some(m) = self.receive(m) {
                        if other(&m) {
                            // The taker sees one at a time: a later one waits for the next pump.
                            return;
                        }
                        // Kept for a later taker; only the latest is, an older one is refused.
                        if self.aside.replace(m).is_some() {
                            self.counters.refused += 1;
                        }
                    }
                }
                Some(Err(Dropped::Oversize)) => self.counters.oversize += 1,
                Some(Err(Dropped::Corrupt)) => self.counters.corrupt += 1,
                Some(Err(Dropped::Unknown)) => self.counters.unknown += 1,
            }
        }
    }

    fn push(&mut self, input: Input<D>) {
        if self.inbox.push_back(input).is_err() {
            self.counters.dropped += 1;
        }
    }

    /// Handles one message; hands back one from an accepted peer that is not for the engine.
    fn receive(&mut self, m: Message<D>) -> Option<Message<D>> {
        if let Message::Hello { hash } = m {
            self.peer = if hash == D::HASH {
                Peer::Accepted
            } else {
                Peer::Foreign(hash)
            };
            if self.peer == Peer::Accepted {
                let _ = self.hello();
            }
            return None;
        }
        if self.peer != Peer::Accepted {
            self.counters.refused += 1;
            return None;
        }
        match m {
            Message::Status { id, .. } if self.finished.contains(&Some(id)) => {
                self.counters.stale += 1;
            }
            Message::Status { id, status } if status != Status::Running => {
                if let Some(k) = self.flight.iter().position(|(i, _)| *i == id) {
                    self.flight.swap_remove(k);
                    let k = self.next_finished;
                    if let Some(slot) = self.finished.get_mut(k) {
                        *slot = Some(id);
                    }
                    self.next_finished = if k + 1 >= FLIGHT { 0 } else { k + 1 };
                }
                self.push(Input::Status(id, status));
            }
            Message::OutcomeAck { seq } => self.outcomes.retain(|(s, _, _)| *s != seq),
            Message::Heartbeat { .. } => {}
            Message::Sync { .. } => return Some(m),
            m => match m.into_input() {
                Some(input) => self.push(input),
                None => self.counters.refused += 1,
            },
        }
        None
    }
}

impl<
        D: WireDomain,
        T: Transport,
        const INBOX: usize,
        const FLIGHT: usize,
        const OUTCOMES: usize,
    > Platform<D> for Link<D, T, INBOX, FLIGHT, OUTCOMES>
{
    type Error = ErrorKind;

    fn trigger(&mut self, id: CommandId, command: &D::Command) -> Result<(), ErrorKind> {
        if self.peer != Peer::Accepted {
            return Err(ErrorKind::Link);
        }
        self.flight
            .push((id, self.now))
            .map_err(|_| ErrorKind::Busy)?;
        // An id used again is a new command: its statuses count again.
        for f in self.finished.iter_mut().filter(|f| **f == Some(id)) {
            *f = None;
        }
        self.send(&Message::Trigger {
            id,
            command: command.clone(),
        })
    }

    fn poll(&mut self) -> Option<Input<D>> {
        self.pump();
        self.inbox.pop_front()
    }

    /// The link's clock: its ticks, which deadlines are read against.
    fn now(&self) -> Option<u32> {
        Some(self.now)
    }

    fn cancel(&mut self, id: CommandId) {
        if let Some(k) = self.flight.iter().position(|(i, _)| *i == id) {
            self.flight.swap_remove(k);
        }
        let _ = self.send(&Message::Cancel { id });
    }

    fn report(&mut self, task: &D::Task, outcome: Outcome) {
        let seq = self.next_seq;
        self.next_seq = self.next_seq.wrapping_add(1);
        if self.outcomes.is_full() {
            // The oldest unacknowledged outcome gives way; it was sent at least once.
            self.outcomes.remove(0);
            self.counters.dropped += 1;
        }
        let _ = self.outcomes.push((seq, task.clone(), outcome));
        let _ = self.send(&Message::Outcome {
            seq,
            task: task.clone(),
            outcome,
        });
    }
}
