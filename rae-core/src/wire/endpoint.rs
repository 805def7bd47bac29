//! The platform's end of a wire, for any domain: [`Endpoint`] wraps any [`Platform`] (a real
//! execution platform, or a simulated world) and serves the engine at the other end of a
//! [`Transport`]. Triggers and cancellations go to the platform, the platform's inputs go to the
//! engine, outcomes are handed to the platform once each and always acknowledged.

use crate::acting::domain::Domain;
use crate::acting::platform::{CommandId, ErrorKind, Outcome, Platform};
use crate::wire::link::{self, Dropped, Peer, Transport};
use crate::wire::message::{Message, WireDomain};
use heapless::Deque;

/// What the engine's end did, as the endpoint saw it.
#[derive(Clone, Debug, PartialEq)]
pub enum Event<D: Domain> {
    /// It said hello with this domain hash.
    Hello(u32),
    /// It triggered a command, which was handed to the platform.
    Trigger {
        /// The command's id.
        id: CommandId,
        /// The command.
        command: D::Command,
    },
    /// It cancelled a command, which the platform was told.
    Cancel {
        /// The command's id.
        id: CommandId,
    },
    /// It reported an outcome for the first time; the platform was told and the outcome
    /// acknowledged.
    Outcome {
        /// The external task or event.
        task: D::Task,
        /// What became of it.
        outcome: Outcome,
    },
    /// It finished step `step` (lockstep).
    Sync {
        /// The step.
        step: u32,
    },
    /// Another message, valid but not for the platform.
    Other(Message<D>),
}

/// The platform's end of a wire: platform `P` served over transport `T`. `SEEN`: how many of
/// the latest outcome numbers and command ids are remembered, so a repeated outcome or a
/// duplicated trigger reaches the platform once (the engine never reuses an id that recently).
pub struct Endpoint<D: Domain, T, P, const SEEN: usize = 16> {
    transport: T,
    platform: P,
    peer: Peer,
    seen: Deque<u16, SEEN>,
    triggered: Deque<CommandId, SEEN>,
    dropped: u32,
    _domain: core::marker::PhantomData<D>,
}

impl<D: WireDomain, T: Transport, P: Platform<D>, const SEEN: usize> Endpoint<D, T, P, SEEN> {
    /// Serves `platform` over `transport`.
    pub fn new(transport: T, platform: P) -> Self {
        const { link::check_fits::<D, T>() };
        Endpoint {
            transport,
            platform,
            peer: Peer::Unknown,
            seen: Deque::new(),
            triggered: Deque::new(),
            dropped: 0,
            _domain: core::marker::PhantomData,
        }
    }

    /// The platform.
    pub fn platform(&mut self) -> &mut P {
        &mut self.platform
    }

    /// The engine's state, as its hello said.
    pub fn peer(&self) -> Peer {
        self.peer
    }

    /// Frames dropped as damaged, oversize or not a message of the domain.
    pub fn dropped(&self) -> u32 {
        self.dropped
    }

    /// Sends one message.
    pub fn send(&mut self, message: &Message<D>) -> Result<(), ErrorKind> {
        link::send(&mut self.transport, message)
    }

    /// Says hello with the domain's hash.
    pub fn hello(&mut self) -> Result<(), ErrorKind> {
        self.send(&Message::Hello { hash: D::HASH })
    }

    /// Tells the engine this end is alive (a link with a silence limit needs one in time).
    pub fn heartbeat(&mut self, seq: u16) -> Result<(), ErrorKind> {
        self.send(&Message::Heartbeat { seq })
    }

    /// Sends the engine every input the platform has ready.
    pub fn forward(&mut self) -> Result<(), ErrorKind> {
        while let Some(input) = self.platform.poll() {
            self.send(&Message::from_input(input))?;
        }
        Ok(())
    }

    /// Handles the next message waiting on the transport; `None` when nothing is waiting.
    /// Damaged frames and repeated outcomes are skipped.
    pub fn receive(&mut self) -> Option<Event<D>> {
        loop {
            match link::receive::<D, T>(&mut self.transport)? {
                Ok(m) => {
                    if let Some(event) = self.handle(m) {
                        return Some(event);
                    }
                }
                Err(Dropped::Corrupt | Dropped::Oversize | Dropped::Unknown) => {
                    self.dropped = self.dropped.saturating_add(1);
                }
            }
        }
    }

    fn handle(&mut self, m: Message<D>) -> Option<Event<D>> {
        Some(match m {
            Message::Hello { hash } => {
                self.peer = if hash == D::HASH {
                    Peer::Accepted
                } else {
                    Peer::Foreign(hash)
                };
                Event::Hello(hash)
            }
            Message::Trigger { id, command } => {
                if self.triggered.iter().any(|t| *t == id) {
                    return None;
                }
                if self.triggered.is_full() {
                    self.triggered.pop_front();
                }
                let _ = self.triggered.push_back(id);
                let _ = self.platform.trigger(id, &command);
                Event::Trigger { id, command }
            }
            Message::Cancel { id } => {
                self.platform.cancel(id);
                Event::Cancel { id }
            }
            Message::Outcome { seq, outcome, task } => {
                let _ = self.send(&Message::OutcomeAck { seq });
                if self.seen.iter().any(|s| *s == seq) {
                    return None;
                }
                if self.seen.is_full() {
                    self.seen.pop_front();
                }
                let _ = self.seen.push_back(seq);
                self.platform.report(&task, outcome);
                Event::Outcome { task, outcome }
            }
            Message::Sync { step } => Event::Sync { step },
            other => Event::Other(other),
        })
    }
}
