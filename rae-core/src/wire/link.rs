//! The engine's end of a wire: a [`Platform`] over any [`Transport`].
//!
//! [`Link`] turns triggers and outcomes into [`Message`]s, encodes them once and hands the bytes
//! to the transport, which frames them; and it decodes the peer's messages into the engine's
//! [`Input`]s. It keeps the promises a wire needs, whatever carries the messages (a
//! serial line, [`crate::wire::serial::Serial`]; a CAN bus, [`crate::wire::can::CanBus`]): a
//! session with the peer, and every message that matters delivered once and in order
//! ([`crate::wire::session`]); the commands in flight fail when the peer restarts, falls silent
//! or stops acknowledging for the liveness bound ([`Reason::LinkLost`]); a peer built from
//! another domain (its `Hello` hash differs) is refused; everything received damaged, oversize
//! or not a message of the domain is counted and dropped.
//!
//! The link has no command timeout of its own: a command the platform never finishes is the
//! engine's to time out (the domain's `timeout N`, or [`crate::Rae::with_default_timeout`]),
//! with any platform, wired or not; what the wire itself can lose is the liveness bound's.

use crate::acting::domain::Domain;
use crate::acting::platform::{CommandId, ErrorKind, Input, Outcome, Platform, Reason, Status};
use crate::wire::message::{Header, Incarnation, Message, WireDomain};
use crate::wire::session::{Arrival, Peer, Session, LIVENESS};
use crate::wire::transport::{check_fits, receive_with, send_with, Dropped, Transport};
use heapless::{Deque, Vec};

/// Ticks without a frame from the peer after which the link counts the wire as silent: the
/// engine's clock stops until it hears the peer again, so a command's timeout is not charged
/// for a partition the command's statuses wait behind (the peer acknowledges every tick, so
/// a line that only loses a frame now and then stops the clock for no tick).
pub const QUIET: u32 = 2;

/// The most external tasks the link remembers as open (handed to the engine, no outcome yet):
/// the stacks of the firmware's engine. One past them still runs, unguarded: asked again
/// after a loss, it could run twice (counted in [`LinkCounters::dropped`]).
pub const OPEN: usize = 4;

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
    /// Sequenced inputs not taken while the inbox was full (not acknowledged either, so the
    /// peer sends them again), and outcomes dropped for a full window.
    pub dropped: u32,
    /// Sends that failed.
    pub write_errors: u32,
    /// Statuses dropped because their command had already finished (a repeat, or a `failed`
    /// after `done`), and sequenced messages of another session.
    pub stale: u32,
    /// Times the peer was taken as lost: silent, or not acknowledging, for the liveness bound,
    /// or out of step with this end ([`crate::wire::session::Session::astray`]).
    pub silences: u32,
    /// Sequenced messages received again (or after a gap), dropped.
    pub repeats: u32,
    /// Times the peer started a new session (restarted).
    pub restarts: u32,
}

/// The engine's platform over the transport `T`. `INBOX`: inputs waiting for the engine;
/// `FLIGHT`: commands awaiting their final status; `WINDOW`: sequenced messages (triggers,
/// cancellations, outcomes) awaiting the peer's acknowledgement.
// In this order (`repr(C)`): what the pump and the platform's calls read most (the commands in
// flight, the clock, the counters, the session's bytes) nearest the start, where a Cortex-M0
// reaches them at the short offsets of its loads and stores; the inbox and the transport, large,
// last.
#[repr(C)]
pub struct Link<
    D: Domain,
    T,
    const INBOX: usize = 16,
    const FLIGHT: usize = 8,
    const WINDOW: usize = 8,
> {
    /// Commands awaiting their final status: they fail if the link is lost.
    flight: Vec<CommandId, FLIGHT, u8>,
    /// The latest commands whose final status reached the engine: a later status for one of
    /// them cannot overwrite it.
    finished: [Option<CommandId>; FLIGHT],
    now: u32,
    /// Ticks the peer was silent past [`QUIET`]: the engine's clock ([`Platform::now`]) stands
    /// still for them.
    quiet: u32,
    /// Ticks a sequenced message waits for its acknowledgement before the window is sent again.
    retransmit: u32,
    /// The liveness bound: ticks without a valid frame, or with the window not moving on,
    /// after which the peer is taken as lost.
    silence: u32,
    /// Where the next finished command is written in `finished`, round.
    next_finished: usize,
    counters: LinkCounters,
    session: Session<D, WINDOW>,
    /// The external tasks handed to the engine whose outcome it has not reported yet: a task
    /// asked again ([`Message::TaskAgain`]) that is still open is not taken twice.
    open: Vec<D::Task, OPEN, u8>,
    /// A message not for the engine that came before anyone took it (a `Sync` read while the
    /// engine polls, or one whose messages before it have not all arrived), kept for the next
    /// [`Link::pump_with`].
    aside: Option<Message<D>>,
    inbox: Deque<Input<D>, INBOX>,
    transport: T,
}

impl<D: WireDomain, T: Transport, const INBOX: usize, const FLIGHT: usize, const WINDOW: usize>
    Link<D, T, INBOX, FLIGHT, WINDOW>
{
    /// The most frames one pump takes: enough to fill the inbox from empty and reach the
    /// message behind it, so a flood of frames cannot keep the engine from its step.
    pub const PUMP_FRAMES: usize = INBOX + 1;

    /// A link over `transport`, its liveness bound [`LIVENESS`] ticks until
    /// [`Link::with_silence`]. Its session number is 1 until [`Link::with_session`] gives a fresh
    /// one.
    pub fn new(transport: T) -> Self {
        const { check_fits::<D, T>() };
        Link {
            transport,
            inbox: Deque::new(),
            open: Vec::new(),
            flight: Vec::new(),
            finished: [None; FLIGHT],
            next_finished: 0,
            session: Session::new(1).until_named(),
            now: 0,
            quiet: 0,
            retransmit: 1,
            silence: LIVENESS,
            aside: None,
            counters: LinkCounters::default(),
        }
    }

    /// The link with its clock at `now`: a board's timer that has run a while.
    pub fn at(mut self, now: u32) -> Self {
        self.now = now;
        self.session.wait_from(now);
        self
    }

    /// The link with session number `session`, which must differ from the one before the
    /// last restart (a boot counter, a timer's value); 0 is taken as 1.
    pub fn with_session(mut self, session: Incarnation) -> Self {
        // A board's number may repeat (no boot counter, no RNG): see `Session::until_named`.
        self.session = Session::new(session).until_named();
        self.session.wait_from(self.now);
        self.transport.bind(self.session.key());
        self
    }

    /// The link sending its unacknowledged window again after `ticks` (at least 1) without
    /// an acknowledgement; 1 unless set.
    pub fn with_retransmit(mut self, ticks: u32) -> Self {
        self.retransmit = ticks.max(1);
        self
    }

    /// The link with liveness bound `ticks` (at least 1; [`LIVENESS`] unless set): it takes its
    /// peer as lost after `ticks` without a valid frame from it (its heartbeats count), or with
    /// its oldest sequenced message unacknowledged that long. Every command in flight then
    /// fails with [`Reason::LinkLost`], and the peer must say hello again before new triggers
    /// go out (until then they fail with [`ErrorKind::Link`]). Configure the platform's end with
    /// the same bound ([`crate::wire::endpoint::Endpoint::with_silence`]).
    pub fn with_silence(mut self, ticks: u32) -> Self {
        self.silence = ticks.max(1);
        self
    }

    /// The liveness bound, in ticks.
    pub fn silence(&self) -> u32 {
        self.silence
    }

    /// What went wrong so far.
    pub fn counters(&self) -> LinkCounters {
        self.counters
    }

    /// The peer's state.
    pub fn peer(&self) -> Peer {
        self.session.peer()
    }

    /// The session: numbers, and what awaits acknowledgement.
    pub fn session(&self) -> &Session<D, WINDOW> {
        &self.session
    }

    /// The transport.
    pub fn transport(&mut self) -> &mut T {
        &mut self.transport
    }

    /// Sends one message; a sequenced one is numbered and kept until acknowledged
    /// ([`ErrorKind::Busy`] if the window is full).
    pub fn send(&mut self, message: &Message<D>) -> Result<(), ErrorKind> {
        self.post(message.clone())
    }

    /// [`Link::send`] of a message the link built itself: a sequenced one moves into the
    /// window and is encoded from there, so no copy of it is made (a message's clone, every
    /// variant's, took some 250 bytes of the micro:bit's flash).
    fn post(&mut self, message: Message<D>) -> Result<(), ErrorKind> {
        let sent = if message.is_sequenced() {
            let paired = self.session.paired();
            let (header, queued) = self
                .session
                .queue_latest(message, self.now)
                .ok_or(ErrorKind::Busy)?;
            if !paired {
                // It waits in the window for the peer's number ([`Session::paired`]).
                return Ok(());
            }
            send_with(&mut self.transport, header, queued)
        } else {
            send_with(&mut self.transport, Header::default(), &message)
        };
        sent.inspect_err(|_| self.counters.write_errors += 1)
    }

    /// Says hello: the domain's hash and the session numbers.
    pub fn hello(&mut self) -> Result<(), ErrorKind> {
        let m = self.session.hello();
        self.post(m)
    }

    /// Says step `step` is over (lockstep), after the sequenced messages sent so far.
    pub fn sync(&mut self, step: u32) -> Result<(), ErrorKind> {
        let next = self.session.next_tx();
        self.post(Message::Sync { step, next })
    }

    /// Says the run is over ([`Message::End`]): the answer to the peer's.
    pub fn end(&mut self) -> Result<(), ErrorKind> {
        let key = self.session.key();
        self.post(Message::End { key })
    }

    /// Sends every unacknowledged message again, oldest first.
    fn resend(&mut self) {
        if !self.session.paired() {
            return;
        }
        for (header, m) in self.session.window() {
            if send_with(&mut self.transport, header, m).is_err() {
                self.counters.write_errors += 1;
            }
        }
    }

    /// Fails every command in flight with `reason`, as far as the inbox has room; one that
    /// finds it full stays in flight, and fails at the next loss or the engine's timeout.
    fn fail_flight(&mut self, reason: Reason) {
        while let Some(&id) = self.flight.last() {
            if self
                .inbox
                .push_back(Input::Status(id, Status::Failed(reason)))
                .is_err()
            {
                break;
            }
            self.flight.pop();
            // A status the lost peer still sends for it comes too late to count.
            self.finish(id);
        }
    }

    /// Moves time on by one tick: a peer past the liveness bound is lost (its commands in
    /// flight fail), unacknowledged messages are sent again when their wait is over, a hello
    /// goes out while the session is not open, and a heartbeat (an acknowledgement, once the
    /// peer is accepted).
    pub fn tick(&mut self) {
        self.now = self.now.wrapping_add(1);
        if self.session.silent_for(self.now) > QUIET {
            self.quiet = self.quiet.wrapping_add(1);
        }
        if self.peer() == Peer::Accepted && self.session.lapsed(self.now, self.silence) {
            self.counters.silences += 1;
            self.session.lose(self.now);
            self.transport.bind(self.session.key());
        }
        if self.peer() != Peer::Accepted {
            // Also those the inbox had no room for at the loss itself.
            self.fail_flight(Reason::LinkLost);
        }
        if self.session.resend_due(self.now, self.retransmit) {
            self.resend();
        }
        if self.session.hello_due(self.now) {
            let _ = self.hello();
        }
        // The heartbeat: an acknowledgement of what arrived so far while the peer is accepted
        // (the same three bytes, and a lost acknowledgement is repeated within a tick).
        let beat = if self.session.paired() {
            self.session.nudge()
        } else {
            Message::Heartbeat {
                seq: self.now as u16,
            }
        };
        let _ = self.post(beat);
    }

    /// Takes the messages waiting on the transport, at most [`Self::PUMP_FRAMES`] a call. An
    /// input that finds the inbox full is not taken nor acknowledged: the peer sends it again
    /// later, and the link never stops reading (a `Sync` or an acknowledgement behind a flood
    /// of inputs still arrives).
    pub fn pump(&mut self) {
        self.pump_with(|_| false);
    }

    /// As [`pump`](Self::pump), offering each message from an accepted peer that is not for the
    /// engine (a `Sync`, once every sequenced message before it was taken or the inbox is full;
    /// an `End`)
    /// to `other`, which says whether it took it; the pump ends at one taken, and the latest
    /// one not taken is kept for the next call.
    pub fn pump_with(&mut self, mut other: impl FnMut(&Message<D>) -> bool) {
        self.pump_dyn(&mut other);
    }

    /// The pump, one copy for every taker: `pump` (the engine's `poll`) and a free-running
    /// board's `pump_with` would each instantiate their own, some 270 bytes of the
    /// micro:bit's flash apiece.
    #[inline(never)]
    fn pump_dyn(&mut self, other: &mut dyn FnMut(&Message<D>) -> bool) {
        self.pump_frames(other);
        if let Some(ack) = self.session.ack() {
            let _ = self.post(ack);
        }
    }

    /// Whether `m`, a message for someone other than the engine, may be offered now: a `Sync`
    /// waits for the sequenced messages sent before it, unless the inbox cannot take more.
    fn ready(&self, m: &Message<D>) -> bool {
        match m {
            Message::Sync { next, .. } => *next == self.session.next_rx() || self.inbox.is_full(),
            _ => true,
        }
    }

    fn pump_frames(&mut self, other: &mut dyn FnMut(&Message<D>) -> bool) {
        if let Some(m) = self.aside.take() {
            if self.ready(&m) && other(&m) {
                return;
            }
            self.aside = Some(m);
        }
        for _ in 0..Self::PUMP_FRAMES {
            match receive_with(&mut self.transport) {
                None => break,
                Some(Ok((header, m))) => {
                    self.counters.frames += 1;
                    if self.session.is_life(header, &m, self.transport.bound()) {
                        self.session.hear(self.now);
                    }
                    if let Some(m) = self.receive(header, m) {
                        if self.ready(&m) && other(&m) {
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

    /// Handles one message; hands back one from an accepted peer that is not for the engine.
    fn receive(&mut self, header: Option<Header>, m: Message<D>) -> Option<Message<D>> {
        if let Message::Hello {
            hash,
            session,
            peer,
        } = m
        {
            let greeting = self.session.on_hello(hash, session, peer, self.now);
            if greeting.restarted {
                self.counters.restarts += 1;
            }
            if greeting.stale {
                self.counters.stale += 1;
            }
            if greeting.foreign {
                self.counters.refused += 1;
            }
            if greeting.restarted || greeting.lost {
                // Renumbered: the platform's end cancels what this end had in flight.
                self.fail_flight(Reason::LinkLost);
            }
            self.transport.bind(self.session.key());
            if greeting.answer {
                let _ = self.hello();
            }
            return None;
        }
        if m.is_session() && !self.transport.bound() {
            // Checked under no key or another: of another session, or of none.
            self.counters.stale += 1;
            return None;
        }
        if self.peer() != Peer::Accepted {
            self.counters.refused += 1;
            return None;
        }
        match header.map(|h| self.session.arrival(h)) {
            None => {}
            Some(Arrival::Next) => {
                if self.inbox.is_full() {
                    // Not taken, so not acknowledged: it comes again.
                    self.counters.dropped += 1;
                } else {
                    self.session.took();
                    self.take(m);
                }
                return None;
            }
            Some(Arrival::Repeat) if self.inbox.is_full() => {
                // Most likely behind one the inbox could not take: not taken either.
                self.counters.dropped += 1;
                return None;
            }
            Some(Arrival::Repeat) => {
                self.counters.repeats += 1;
                return None;
            }
            Some(Arrival::Stale) => {
                self.counters.stale += 1;
                return None;
            }
        }
        match m {
            Message::Ack { tag, next } => {
                if self.session.on_ack(tag, next, self.now) {
                    self.resend();
                }
            }
            Message::Heartbeat { .. } => {}
            Message::End { key } if key != self.session.key() => self.counters.stale += 1,
            Message::Sync { .. } | Message::End { .. } => return Some(m),
            _ => self.counters.refused += 1,
        }
        None
    }

    /// Takes a sequenced message the inbox has room for.
    fn take(&mut self, m: Message<D>) {
        match m {
            Message::Status { id, .. } if self.finished.contains(&Some(id)) => {
                self.counters.stale += 1;
            }
            Message::Status { id, status } if status != Status::Running => {
                let before = self.flight.len();
                self.flight.retain(|i| *i != id);
                if self.flight.len() != before {
                    self.finish(id);
                }
                self.push(Input::Status(id, status));
            }
            // Only what the domain declares external may be started or controlled from the wire.
            Message::Task(ref t)
            | Message::TaskAgain(ref t)
            | Message::Control { task: ref t, .. }
                if !D::external(t) =>
            {
                self.counters.refused += 1
            }
            // Asked again after a loss: taken only if this end no longer has it (it restarted,
            // or the task was never read).
            Message::TaskAgain(ref t) if self.has(t) => self.counters.repeats += 1,
            Message::Task(t) | Message::TaskAgain(t) => {
                if self.open.push(t.clone()).is_err() {
                    // More open than the inbox holds: it runs, but is not guarded.
                    self.counters.dropped += 1;
                }
                self.push(Input::Task(t));
            }
            m => match m.into_input() {
                Some(input) => self.push(input),
                None => self.counters.refused += 1,
            },
        }
    }

    /// Whether the engine has task `t` open, or its outcome still waits to be acknowledged.
    fn has(&self, t: &D::Task) -> bool {
        self.open.contains(t)
            || self
                .session
                .pending()
                .any(|m| matches!(m, Message::Outcome { task, .. } if task == t))
    }

    /// Remembers `id` as finished: a later status for it cannot overwrite the final one.
    fn finish(&mut self, id: CommandId) {
        let k = self.next_finished;
        if let Some(slot) = self.finished.get_mut(k) {
            *slot = Some(id);
        }
        self.next_finished = if k + 1 >= FLIGHT { 0 } else { k + 1 };
    }

    fn push(&mut self, input: Input<D>) {
        if self.inbox.push_back(input).is_err() {
            self.counters.dropped += 1;
        }
    }
}

impl<D: WireDomain, T: Transport, const INBOX: usize, const FLIGHT: usize, const WINDOW: usize>
    Platform<D> for Link<D, T, INBOX, FLIGHT, WINDOW>
{
    type Error = ErrorKind;

    fn trigger(&mut self, id: CommandId, command: &D::Command) -> Result<(), ErrorKind> {
        if self.peer() != Peer::Accepted {
            return Err(ErrorKind::Link);
        }
        if self.flight.is_full() || self.session.is_full() {
            return Err(ErrorKind::Busy);
        }
        self.post(Message::Trigger {
            id,
            command: command.clone(),
        })?;
        let _ = self.flight.push(id);
        // An id used again is a new command: its statuses count again.
        for f in self.finished.iter_mut().filter(|f| **f == Some(id)) {
            *f = None;
        }
        Ok(())
    }

    fn poll(&mut self) -> Option<Input<D>> {
        self.pump();
        self.inbox.pop_front()
    }

    /// The engine's clock, which timeouts and deadlines are read against: the link's ticks
    /// but those the peer was silent for ([`QUIET`]). A partition shorter than the liveness
    /// bound so costs a command no time; a longer one loses the peer, and its commands fail
    /// ([`Reason::LinkLost`]).
    fn now(&self) -> Option<u32> {
        Some(self.now.wrapping_sub(self.quiet))
    }

    fn cancel(&mut self, id: CommandId) {
        self.flight.retain(|i| *i != id);
        let _ = self.post(Message::Cancel { id });
    }

    fn report(&mut self, task: &D::Task, outcome: Outcome) {
        self.report_why(task, outcome, None);
    }

    /// The outcome goes to the peer with why the task's latest command failed.
    fn report_why(&mut self, task: &D::Task, outcome: Outcome, why: Option<Reason>) {
        if let Some(k) = self.open.iter().position(|t| t == task) {
            self.open.swap_remove(k);
        }
        let m = Message::Outcome {
            task: task.clone(),
            outcome,
            why,
        };
        if self.post(m) == Err(ErrorKind::Busy) {
            // A window full of unacknowledged messages: the peer has been gone a while.
            self.counters.dropped += 1;
        }
    }
}
