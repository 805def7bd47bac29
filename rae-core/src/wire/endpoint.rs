//! The platform's end of a wire, for any domain: [`Endpoint`] wraps any [`Platform`] (a real
//! execution platform, or a simulated world) and serves the engine at the other end of a
//! [`Transport`]. Triggers and cancellations go to the platform, the platform's inputs go to the
//! engine, outcomes are handed to the platform; each sequenced message once, in the engine's
//! order ([`crate::wire::session`]), and acknowledged. It waits for the engine within the same
//! liveness bound as the engine's end ([`Endpoint::with_silence`]): an engine silent that long,
//! one that leaves this end's messages unacknowledged that long, or a session that cannot be
//! opened in that time, is a loss, counted in [`Endpoint::losses`] for the host to end its run
//! on and report.
//!
//! **What survives a restart.** The platform's end is the durable side. It keeps a ledger of
//! the external tasks it handed the engine until each one's outcome comes, and the commands the
//! engine triggered in the current session. When the session is renumbered (the engine
//! restarted, with a new number or its old one, or either end lost the other), it cancels those
//! commands on the platform and drops their later statuses, and asks every open task again
//! ([`Message::TaskAgain`]), which an engine that still has the task does not take twice. An
//! outcome closes its task; a second one for a task no longer open is dropped. So, across
//! restarts of either end: **at most once per command trigger** (a trigger is never sent again
//! in a new session, and a command's id is known only in the session that triggered it) and
//! **exactly one outcome per task** reaching the platform.

use crate::acting::domain::Domain;
use crate::acting::platform::{CommandId, ErrorKind, Input, Outcome, Platform, Reason};
use crate::wire::message::{Header, Incarnation, Message, WireDomain};
use crate::wire::session::{Arrival, Peer, Session, LIVENESS};
use crate::wire::transport::{self, Dropped, Transport};
use heapless::Vec;

/// The most open tasks the platform's end keeps in its ledger: while it is full, the platform's
/// further inputs wait in the platform.
pub const LEDGER: usize = 16;

/// The most commands of the current session the platform's end tracks at once; a trigger past
/// them is refused ([`Reason::Refused`]).
pub const TRACKED: usize = 16;

/// How often a task is asked again after a renumbered session, unless
/// [`Endpoint::with_asks`] says otherwise: past it, the task is given up
/// ([`Reason::Restarted`]), so an engine that keeps restarting before it is done cannot keep
/// a task for ever.
pub const ASKS: u8 = 3;

/// The most facts the platform's end remembers having told (the latest of each state variable),
/// to tell a restarted engine again; past them the oldest is forgotten
/// ([`Endpoint::forgotten`]).
pub const TOLD: usize = 32;

/// A fact told, its variable, and whether it is to be told again.
#[derive(Clone, Debug)]
struct Told<D: Domain> {
    fact: D::Fact,
    /// Its undo from the default state, which names its variable and arguments (computed once).
    var: Option<D::Fact>,
    again: bool,
}

/// A task of the ledger.
#[derive(Clone, Debug)]
struct Open<D: Domain> {
    task: D::Task,
    /// To be asked again.
    again: bool,
    /// Times asked again so far.
    asked: u8,
}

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
    /// It reported an outcome; the platform was told and the outcome acknowledged.
    Outcome {
        /// The external task or event.
        task: D::Task,
        /// What became of it.
        outcome: Outcome,
        /// Why its latest command failed, if one did.
        why: Option<Reason>,
    },
    /// It says the run is over ([`Message::End`]): the answer to this end's.
    End,
    /// It finished step `step` (lockstep).
    Sync {
        /// The step.
        step: u32,
    },
    /// Another message, valid but not for the platform.
    Other(Message<D>),
}

/// The platform's end of a wire: platform `P` served over transport `T`, with at most `WINDOW`
/// sequenced messages (statuses, facts, tasks, controls) awaiting the engine's acknowledgement;
/// what the platform has beyond them waits in the platform.
pub struct Endpoint<D: Domain, T, P, const WINDOW: usize = 16> {
    transport: T,
    platform: P,
    session: Session<D, WINDOW>,
    /// This end's ticks, moved on by [`Endpoint::tick`].
    now: u32,
    /// A `Sync` whose sequenced messages before it have not all arrived yet: step and number.
    aside: Option<(u32, u8)>,
    /// The liveness bound, in ticks.
    silence: u32,
    /// Tasks handed to the engine with no outcome yet, each with whether it is to be asked
    /// again and how often it was.
    open: Vec<Open<D>, LEDGER, u8>,
    /// How often a task is asked again before it is given up.
    asks: u8,
    /// The facts told, the latest of each state variable.
    told: Vec<Told<D>, TOLD, u8>,
    forgotten: u32,
    /// Commands the engine triggered in this session that have not finished.
    running: Vec<CommandId, TRACKED, u8>,
    dropped: u32,
    restarts: u32,
    losses: u32,
    repeats: u32,
}

impl<D: WireDomain, T: Transport, P: Platform<D>, const WINDOW: usize> Endpoint<D, T, P, WINDOW> {
    /// Serves `platform` over `transport`, as session 1 until [`Endpoint::with_session`].
    pub fn new(transport: T, platform: P) -> Self {
        const { transport::check_fits::<D, T>() };
        Endpoint {
            transport,
            platform,
            session: Session::new(1),
            now: 0,
            aside: None,
            silence: LIVENESS,
            open: Vec::new(),
            asks: ASKS,
            told: Vec::new(),
            forgotten: 0,
            running: Vec::new(),
            dropped: 0,
            restarts: 0,
            losses: 0,
            repeats: 0,
        }
    }

    /// The endpoint with liveness bound `ticks` (at least 1; [`LIVENESS`] unless set): the
    /// engine is taken as lost after `ticks` without a valid frame from it, or with this end's
    /// oldest sequenced message unacknowledged that long, counting from the start while the
    /// session is not open. Each loss is counted ([`Endpoint::losses`]) and the engine must say
    /// hello again. Configure the engine's end with the same bound
    /// ([`crate::wire::link::Link::with_silence`]).
    pub fn with_silence(mut self, ticks: u32) -> Self {
        self.silence = ticks.max(1);
        self
    }

    /// The endpoint asking an open task again at most `asks` times after the session was
    /// renumbered ([`ASKS`] unless set); the next time, it gives the task up: the platform is
    /// told it failed, with [`Reason::Restarted`].
    pub fn with_asks(mut self, asks: u8) -> Self {
        self.asks = asks;
        self
    }

    /// The endpoint with session number `session` (fresh at each start; 0 is taken as 1).
    pub fn with_session(mut self, session: Incarnation) -> Self {
        self.session = Session::new(session);
        self.transport.bind(self.session.key());
        self
    }

    /// The platform.
    pub fn platform(&mut self) -> &mut P {
        &mut self.platform
    }

    /// The transport.
    pub fn transport(&mut self) -> &mut T {
        &mut self.transport
    }

    /// The engine's state, as its hello said.
    pub fn peer(&self) -> Peer {
        self.session.peer()
    }

    /// The session: numbers, and what awaits acknowledgement.
    pub fn session(&self) -> &Session<D, WINDOW> {
        &self.session
    }

    /// Frames dropped as damaged, oversize or not a message of the domain.
    pub fn dropped(&self) -> u32 {
        self.dropped
    }

    /// Times the engine started a new session (restarted), or was found out of step with this
    /// end ([`Session::astray`]: it restarted under its old number unnoticed).
    pub fn restarts(&self) -> u32 {
        self.restarts
    }

    /// Times the engine was taken as lost under the liveness bound, or said it lost this end
    /// ([`crate::wire::session::Greeting::lost`]): a host ends its run at the first, reporting
    /// a link failure.
    pub fn losses(&self) -> u32 {
        self.losses
    }

    /// Outcomes dropped because their task was no longer open (sent again after a loss, when
    /// the first had come), statuses of commands not of this session, and session messages
    /// not bound to this session's key.
    pub fn repeats(&self) -> u32 {
        self.repeats
    }

    /// The tasks handed to the engine whose outcome has not come yet.
    pub fn open_tasks(&self) -> impl Iterator<Item = &D::Task> {
        self.open.iter().map(|o| &o.task)
    }

    /// Takes over the open tasks of this end's previous run (a platform restarted, its ledger
    /// read back from where it kept it): each is asked again once the engine is heard, and an
    /// engine that still has it does not take it twice. Those past [`LEDGER`] are handed back.
    pub fn reopen<I: IntoIterator<Item = D::Task>>(&mut self, tasks: I) -> Option<D::Task> {
        for task in tasks {
            let open = Open {
                task,
                again: true,
                asked: 0,
            };
            if let Err(o) = self.open.push(open) {
                return Some(o.task);
            }
        }
        None
    }

    /// Facts told that were forgotten, the ledger of facts being full ([`TOLD`]).
    pub fn forgotten(&self) -> u32 {
        self.forgotten
    }

    /// Notes `fact` as told: it takes the place of the fact told before of the same variable
    /// (the one whose undo from the default state is the same: the variable, its arguments).
    fn note(&mut self, fact: &D::Fact) {
        let var = D::swap(&mut D::State::default(), fact).ok();
        self.told.retain(|t| var.is_none() || t.var != var);
        if self.told.is_full() {
            self.told.remove(0);
            self.forgotten = self.forgotten.saturating_add(1);
        }
        let _ = self.told.push(Told {
            fact: fact.clone(),
            var,
            again: false,
        });
    }

    /// The session was renumbered: the commands of the old one are cancelled on the platform
    /// (the engine failed or forgot them) and every open task is to be asked again.
    fn resync(&mut self) {
        for id in core::mem::take(&mut self.running) {
            self.platform.cancel(id);
        }
        let mut k = 0;
        while let Some(o) = self.open.get_mut(k) {
            if o.asked >= self.asks {
                let o = self.open.remove(k);
                let why = Some(Reason::Restarted);
                self.platform
                    .report_why(&o.task, Outcome::FailedToAccomplish, why);
                continue;
            }
            o.again = true;
            o.asked += 1;
            k += 1;
        }
        // A restarted engine starts from its initial state: what it was told, it is told again.
        for t in self.told.iter_mut() {
            t.again = true;
        }
        self.aside = None;
    }

    /// Sends one message; a sequenced one is numbered and kept until acknowledged
    /// ([`ErrorKind::Busy`] if the window is full).
    pub fn send(&mut self, message: &Message<D>) -> Result<(), ErrorKind> {
        if let Message::Fact(f) = message {
            self.note(f);
        }
        let header = if message.is_sequenced() {
            let paired = self.session.paired();
            let header = self
                .session
                .queue(message.clone(), self.now)
                .map_err(|_| ErrorKind::Busy)?;
            if !paired {
                // It waits in the window for the engine's number ([`Session::paired`]).
                return Ok(());
            }
            header
        } else {
            Header::default()
        };
        transport::send_with(&mut self.transport, header, message)
    }

    /// Says hello: the domain's hash and the session numbers.
    pub fn hello(&mut self) -> Result<(), ErrorKind> {
        let m = self.session.hello();
        self.send(&m)
    }

    /// Says step `step` is over (lockstep), after the sequenced messages sent so far.
    pub fn sync(&mut self, step: u32) -> Result<(), ErrorKind> {
        let next = self.session.next_tx();
        self.send(&Message::Sync { step, next })
    }

    /// Tells the engine the run is over ([`Message::End`]); it answers with the same.
    pub fn end(&mut self) -> Result<(), ErrorKind> {
        let key = self.session.key();
        self.send(&Message::End { key })
    }

    /// Tells the engine this end is alive (a link with a silence limit needs one in time).
    pub fn heartbeat(&mut self, seq: u16) -> Result<(), ErrorKind> {
        self.send(&Message::Heartbeat { seq })
    }

    /// Moves this end's time on by one tick: an engine past the liveness bound is lost (one out
    /// of step opens a new session the same way, not counted as a loss), the
    /// window is sent again if it waited `retransmit` ticks, a hello goes out while the session
    /// is not open, and an acknowledgement of what arrived so far (it doubles as a heartbeat,
    /// and asks the engine for what is missing).
    pub fn tick(&mut self, retransmit: u32) -> Result<(), ErrorKind> {
        self.now = self.now.wrapping_add(1);
        if self.session.lapsed(self.now, self.silence) {
            if self.session.astray(self.silence) {
                // Out of step, not lost: the engine restarted unnoticed ([`Session::astray`]).
                self.restarts = self.restarts.saturating_add(1);
            } else {
                self.losses = self.losses.saturating_add(1);
            }
            self.session.lose(self.now);
            self.transport.bind(self.session.key());
            self.resync();
        }
        if self.session.resend_due(self.now, retransmit) {
            self.resend()?;
        }
        if self.session.hello_due(self.now) {
            self.hello()?;
        }
        if self.session.peer() == Peer::Accepted {
            let ack = self.session.nudge();
            self.send(&ack)?;
        }
        Ok(())
    }

    fn resend(&mut self) -> Result<(), ErrorKind> {
        if !self.session.paired() {
            return Ok(());
        }
        for (header, m) in self.session.window() {
            transport::send_with(&mut self.transport, header, m)?;
        }
        Ok(())
    }

    /// Sends the engine the inputs the platform has ready, as many as the window has room for.
    pub fn forward(&mut self) -> Result<(), ErrorKind> {
        self.forward_with(|_| {})
    }

    /// [`Endpoint::forward`], showing `seen` each input before it is sent (a host that keeps
    /// track of which commands it has told the end of).
    pub fn forward_with(&mut self, mut seen: impl FnMut(&Input<D>)) -> Result<(), ErrorKind> {
        // The facts to tell again, then the open tasks to ask again, first: once the engine can
        // take them.
        if self.session.peer() == Peer::Accepted {
            while let Some(t) = self.told.iter_mut().find(|t| t.again) {
                if self.session.is_full() {
                    return Ok(());
                }
                t.again = false;
                let fact = Message::Fact(t.fact.clone());
                self.send(&fact)?;
            }
            while let Some(o) = self.open.iter_mut().find(|o| o.again) {
                if self.session.is_full() {
                    return Ok(());
                }
                o.again = false;
                let again = Message::TaskAgain(o.task.clone());
                self.send(&again)?;
            }
        }
        // A task polled must find room in the ledger, so polling waits while it is full.
        while !self.session.is_full() && !self.open.is_full() {
            let Some(input) = self.platform.poll() else {
                break;
            };
            match &input {
                Input::Task(t) => {
                    let _ = self.open.push(Open {
                        task: t.clone(),
                        again: false,
                        asked: 0,
                    });
                }
                Input::Status(id, status) => {
                    let Some(k) = self.running.iter().position(|r| r == id) else {
                        // A command of an earlier session, or none the engine triggered.
                        self.repeats = self.repeats.saturating_add(1);
                        continue;
                    };
                    if *status != crate::acting::platform::Status::Running {
                        self.running.swap_remove(k);
                    }
                }
                _ => {}
            }
            seen(&input);
            self.send(&Message::from_input(input))?;
        }
        Ok(())
    }

    /// Handles the messages waiting on the transport up to the next event for the caller;
    /// `None` when nothing more is waiting. Damaged frames, repeats and messages of another
    /// session are skipped; every sequenced message taken is acknowledged.
    pub fn receive(&mut self) -> Option<Event<D>> {
        let event = self.next_event();
        if let Some(ack) = self.session.ack() {
            let _ = self.send(&ack);
        }
        event
    }

    fn next_event(&mut self) -> Option<Event<D>> {
        if let Some((step, next)) = self.aside {
            if next == self.session.next_rx() {
                self.aside = None;
                return Some(Event::Sync { step });
            }
        }
        loop {
            match transport::receive_with::<D, T>(&mut self.transport)? {
                Ok((header, m)) => {
                    if self.session.is_life(header, &m, self.transport.bound()) {
                        self.session.hear(self.now);
                    }
                    let event = self.handle(header, m);
                    if event.is_some() {
                        return event;
                    }
                }
                Err(Dropped::Corrupt | Dropped::Oversize | Dropped::Unknown) => {
                    self.dropped = self.dropped.saturating_add(1);
                }
            }
        }
    }

    fn handle(&mut self, header: Option<Header>, m: Message<D>) -> Option<Event<D>> {
        if m.is_session() && !self.transport.bound() {
            // Checked under no key or another: of another session, or of none.
            self.repeats = self.repeats.saturating_add(1);
            return None;
        }
        if let Some(h) = header {
            if self.session.arrival(h) != Arrival::Next {
                return None;
            }
            self.session.took();
        }
        Some(match m {
            Message::Hello {
                hash,
                session,
                peer,
            } => {
                let greeting = self.session.on_hello(hash, session, peer, self.now);
                self.transport.bind(self.session.key());
                if greeting.restarted {
                    self.restarts += 1;
                }
                if greeting.restarted || greeting.lost {
                    self.resync();
                }
                if greeting.lost {
                    // The engine restarted under its old number, or lost this end (and so
                    // this end, most likely, lost it too, counted then): it starts again.
                    self.restarts = self.restarts.saturating_add(1);
                }
                if greeting.answer {
                    let _ = self.hello();
                }
                Event::Hello(hash)
            }
            Message::Trigger { id, command } => {
                if self.running.contains(&id) || self.running.push(id).is_err() {
                    // Past what this end tracks (or an id still running): not carried out.
                    let refused = Message::Status {
                        id,
                        status: crate::acting::platform::Status::Failed(Reason::Refused),
                    };
                    let _ = self.send(&refused);
                } else {
                    let _ = self.platform.trigger(id, &command);
                }
                Event::Trigger { id, command }
            }
            Message::Cancel { id } => {
                self.running.retain(|r| *r != id);
                self.platform.cancel(id);
                Event::Cancel { id }
            }
            Message::Outcome { outcome, task, why } => {
                let Some(k) = self.open.iter().position(|o| o.task == task) else {
                    // Its task had its outcome already: sent again across a loss.
                    self.repeats = self.repeats.saturating_add(1);
                    return None;
                };
                self.open.remove(k);
                self.platform.report_why(&task, outcome, why);
                Event::Outcome { task, outcome, why }
            }
            Message::Ack { tag, next } => {
                if self.session.on_ack(tag, next, self.now) {
                    let _ = self.resend();
                }
                return None;
            }
            Message::Sync { step, next } if next != self.session.next_rx() => {
                // Something sent before it is missing: it comes again, then this Sync counts.
                self.aside = Some((step, next));
                let ack = self.session.nudge();
                let _ = self.send(&ack);
                return None;
            }
            Message::Sync { step, .. } => Event::Sync { step },
            // Of another session, or a stranger's: no end of this run.
            Message::End { key } if key != self.session.key() => return None,
            Message::End { .. } => Event::End,
            other => Event::Other(other),
        })
    }
}
