//! The engine's end of a wire: a [`Platform`] over any [`Transport`].
//!
//! [`Link`] turns triggers and outcomes into [`Message`]s, and the peer's messages into the
//! engine's [`Input`]s. It keeps the promises a wire needs, whatever carries the messages (a
//! serial line, [`crate::wire::serial::Serial`]; a CAN bus, [`crate::wire::can::CanBus`]): a command whose
//! status does not come back within `timeout` ticks fails; an outcome is repeated until the peer
//! acknowledges it, so a link that drops and comes back loses none; a peer built from another
//! domain (its `Hello` hash differs) is refused; everything received damaged, oversize or not a
//! message of the domain is counted and dropped.

use crate::acting::domain::Domain;
use crate::acting::engine::Rae;
use crate::acting::platform::{CommandId, ErrorKind, Input, Outcome, Platform, Reason, Status};
use crate::acting::trace::Trace;
use crate::wire::{Control, Message};
use heapless::{Deque, Vec};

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

/// What carries messages between the engine and its platform.
pub trait Transport<D: Domain> {
    /// Sends one message.
    fn send(&mut self, message: &Message<D>) -> Result<(), ErrorKind>;
    /// The next message received, if one is complete; `Err` says what was dropped instead.
    /// `None` when nothing more is waiting.
    fn receive(&mut self) -> Option<Result<Message<D>, Dropped>>;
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
    flight: Vec<(CommandId, u32), FLIGHT, u8>,
    outcomes: Vec<(u16, D::Task, Outcome), OUTCOMES, u8>,
    next_seq: u16,
    now: u32,
    timeout: u32,
    peer: Peer,
    sync: Option<u32>,
    counters: LinkCounters,
}

impl<
        D: Domain,
        T: Transport<D>,
        const INBOX: usize,
        const FLIGHT: usize,
        const OUTCOMES: usize,
    > Link<D, T, INBOX, FLIGHT, OUTCOMES>
{
    /// A link over `transport`; a command not finished `timeout` ticks after its trigger fails.
    pub fn new(transport: T, timeout: u32) -> Self {
        Link {
            transport,
            inbox: Deque::new(),
            flight: Vec::new(),
            outcomes: Vec::new(),
            next_seq: 0,
            now: 0,
            timeout,
            peer: Peer::Unknown,
            sync: None,
            counters: LinkCounters::default(),
        }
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
        self.transport
            .send(message)
            .inspect_err(|_| self.counters.write_errors += 1)
    }

    /// Says hello with the domain's hash.
    pub fn hello(&mut self) -> Result<(), ErrorKind> {
        self.send(&Message::Hello { hash: D::HASH })
    }

    /// Moves time on by one tick: commands past their deadline fail, unacknowledged outcomes
    /// are sent again, and a heartbeat goes out.
    pub fn tick(&mut self) {
        self.now = self.now.wrapping_add(1);
        let mut k = 0;
        while k < self.flight.len() {
            let (id, deadline) = self.flight[k];
            if deadline <= self.now {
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

    /// The step number of the last `Sync` the peer sent, taken.
    pub fn take_sync(&mut self) -> Option<u32> {
        self.sync.take()
    }

    /// Takes every message waiting on the transport, while the inbox has room.
    pub fn pump(&mut self) {
        while !self.inbox.is_full() {
            match self.transport.receive() {
                None => break,
                Some(Ok(m)) => {
                    self.counters.frames += 1;
                    self.receive(m);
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

    fn receive(&mut self, m: Message<D>) {
        if let Message::Hello { hash } = m {
            self.peer = if hash == D::HASH {
                Peer::Accepted
            } else {
                Peer::Foreign(hash)
            };
            if self.peer == Peer::Accepted {
                let _ = self.hello();
            }
            return;
        }
        if self.peer != Peer::Accepted {
            self.counters.refused += 1;
            return;
        }
        match m {
            Message::Status { id, status } => {
                if status != Status::Running {
                    if let Some(k) = self.flight.iter().position(|(i, _)| *i == id) {
                        self.flight.swap_remove(k);
                    }
                }
                self.push(Input::Status(id, status));
            }
            Message::Fact(f) => self.push(Input::Fact(f)),
            Message::Task(t) => self.push(Input::Task(t)),
            Message::OutcomeAck { seq } => self.outcomes.retain(|(s, _, _)| *s != seq),
            Message::Sync { step } => self.sync = Some(step),
            Message::Control { control, task } => self.push(match control {
                Control::Cancel => Input::Cancel(task),
                Control::Suspend => Input::Suspend(task),
                Control::Resume => Input::Resume(task),
                Control::Deadline(at) => Input::Deadline(task, at),
            }),
            Message::Heartbeat { .. } => {}
            _ => self.counters.refused += 1,
        }
    }
}

impl<
        D: Domain,
        T: Transport<D>,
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
            .push((id, self.now.wrapping_add(self.timeout)))
            .map_err(|_| ErrorKind::Busy)?;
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

/// The `Sync` step that tells the engine the run is over.
pub const END: u32 = u32::MAX;

/// Runs `rae` in lockstep with a simulating peer: wait for the peer's `Sync { step }`, take one
/// engine step, tick the link, answer `Sync { step }`; until the peer sends [`END`]. Returns the
/// steps taken. The firmware and the host's tests run the engine through this one loop.
pub fn lockstep<
    D: Domain,
    X: Transport<D>,
    T: Trace<D>,
    const STACKS: usize,
    const DEPTH: usize,
    const TRIED: usize,
    const COMMANDS: usize,
    const INBOX: usize,
    const FLIGHT: usize,
    const OUTCOMES: usize,
>(
    rae: &mut Rae<D, STACKS, DEPTH, TRIED, COMMANDS>,
    link: &mut Link<D, X, INBOX, FLIGHT, OUTCOMES>,
    trace: &mut T,
) -> u32 {
    let _ = link.hello();
    let mut steps = 0;
    loop {
        let step = loop {
            link.pump();
            if let Some(step) = link.take_sync() {
                break step;
            }
        };
        if step == END {
            return steps;
        }
        rae.step(link, trace);
        link.tick();
        steps += 1;
        let _ = link.send(&Message::Sync { step });
    }
}
