//! One free-running run over a faulty wire: the engine steps each tick with a [`Link`] as its
//! platform; at the other end of the channel an [`Endpoint`] serves the scenario's simulated
//! world and answers when its messages arrive. Both ends share the simulated clock, nothing
//! else: no `Sync`, no lockstep.
//!
//! Each tick: the wire moves on (held-back frames arrive, a cut or a restart may begin); the
//! platform's end, unless it is booting, reads what came and sends what its world has ready; the
//! engine steps and its link ticks; the platform's end reads again (so a trigger starts in the
//! tick it was sent, as in-process). Over a clean wire the run is the in-process run, tick for
//! tick.
//!
//! Both ends wait for each other within the same liveness bound, [`SILENCE`]: when the
//! platform's end loses the engine (silent, not acknowledging, or no session opened in time),
//! the host gives the run up and reports the link lost, so every run ends, as in-process or
//! with a reported failure, long before [`HANG_LIMIT`]. With feature `secoc` every transport is
//! authenticated (`Secured`).

use super::channel::{ByteEnd, CanEnd, Channel, Fault, Shared, Side, Unit};
use rae_core::acting::sim::{Script, Sim, World};
use rae_core::acting::trace::{Event as TraceEvent, Trace};
use rae_core::wire::can::{CanBus, CanFrame};
use rae_core::wire::endpoint::Endpoint;
use rae_core::wire::serial::Serial;
use rae_core::wire::slcan::Slcan;
use rae_core::wire::transport::{Seen as Passed, Watch as Watches};
use rae_core::wire::{link::Link, Peer};
use rae_core::wire::{Message, Transport, Watched, WireDomain};
use rae_core::{CommandId, Domain, ErrorKind, Input, Outcome, Platform, Rae, Reason, Status};
use std::cell::{Cell, RefCell};
use std::collections::HashSet;
use std::rc::Rc;

/// Ticks a command whose domain declares no timeout may run before the engine fails it (the
/// engine's own timeout, [`Rae::with_default_timeout`], as the host configures it).
pub const COMMAND_TIMEOUT: u32 = crate::remote::COMMAND_TIMEOUT;

/// The liveness bound of both ends, in ticks: a peer silent this long, or one that leaves the
/// other's oldest message unacknowledged this long, is lost (the engine's commands in flight
/// fail with `LinkLost`; the platform's end ends the run, reporting it). Ten of the longest
/// cuts, so a cut alone never costs the session.
pub const SILENCE: u32 = 10 * super::channel::MAX_CUT;

/// Ticks the platform's end may go without a session open before the host gives the run up,
/// reporting the link lost (and the tasks still open: asked, not lost): three liveness bounds.
/// A session lost once open ends the run sooner ([`GIVE_UP_LOSSES`]); this bounds one that
/// never opens (a line that carries nothing).
pub const GIVE_UP: u32 = 3 * SILENCE;

/// Losses of the engine (the platform's end heard nothing of the session for the liveness
/// bound) after which the host gives the run up, reporting the link lost and the tasks still
/// open (asked, not lost): past the bound, a reported failure. The session itself recovers
/// (both ends renumber), which is what an engine's restart, with a new number or its old one,
/// needs; but a line that went quiet that long is the host's to report, and one that loses
/// the session again and again (at 20% byte loss with the MAC's longer frames) would keep a
/// run waiting past any budget.
pub const GIVE_UP_LOSSES: u32 = 1;

/// Ticks a run may take before it counts as a hang: every run ends well before it, by its own
/// end or by a loss under the liveness bound, so a hang is a defect, not a slow line.
pub const HANG_LIMIT: u32 = 10 * SILENCE;

/// What carries the messages, built over one end of a channel.
pub trait Medium {
    /// What one send puts on the wire.
    type Unit: Unit;
    /// The transport of one end.
    type Transport: Transport;
    /// The transport of `side` over `channel`.
    fn end(channel: &Shared<Self::Unit>, side: Side) -> Self::Transport;
    /// The transport of `side` over `channel` after a restart of its end, whose transport was
    /// `old`: what a board keeps across a restart carries over (the freshness counters of an
    /// authenticated one); nothing else does.
    fn reboot(
        channel: &Shared<Self::Unit>,
        side: Side,
        old: &mut Self::Transport,
    ) -> Self::Transport {
        let _ = old;
        Self::end(channel, side)
    }
}

/// The key both ends of an authenticated campaign share.
#[cfg(feature = "secoc")]
const KEY: rae_core::wire::auth::Key = *b"rae fault key 16";

/// `M` with every message authenticated (MAC and freshness), as with feature `secoc` the
/// campaign runs every transport: a damaged frame that slipped past a transport's check must
/// also forge a MAC to be taken.
#[cfg(feature = "secoc")]
pub struct Secured<M>(core::marker::PhantomData<M>);

#[cfg(feature = "secoc")]
impl<M: Medium> Secured<M> {
    fn secured(
        channel: &Shared<M::Unit>,
        side: Side,
        fresh: rae_core::wire::auth::Freshness,
    ) -> rae_core::wire::auth::Authenticated<M::Transport> {
        let peer = match side {
            Side::Engine => Side::Platform,
            Side::Platform => Side::Engine,
        };
        rae_core::wire::auth::Authenticated::new(
            M::end(channel, side),
            KEY,
            node(side),
            node(peer),
            fresh,
        )
    }
}

#[cfg(feature = "secoc")]
impl<M: Medium> Medium for Secured<M> {
    type Unit = M::Unit;
    type Transport = rae_core::wire::auth::Authenticated<M::Transport>;
    fn end(channel: &Shared<M::Unit>, side: Side) -> Self::Transport {
        Self::secured(channel, side, Default::default())
    }
    /// The platform's end keeps its counters across its restart, as a board stores them.
    fn reboot(channel: &Shared<M::Unit>, side: Side, old: &mut Self::Transport) -> Self::Transport {
        Self::secured(channel, side, old.freshness())
    }
}

/// The CAN node of each end.
fn node(side: Side) -> u8 {
    match side {
        Side::Engine => 1,
        Side::Platform => rae_core::wire::can::host_node(1),
    }
}

/// COBS + CRC frames over a byte stream.
pub struct SerialWire;

impl Medium for SerialWire {
    type Unit = Vec<u8>;
    type Transport = Serial<ByteEnd, 32>;
    fn end(channel: &Shared<Vec<u8>>, side: Side) -> Self::Transport {
        Serial::new(ByteEnd::new(channel, side))
    }
}

/// Classic CAN frames on an in-process loopback bus.
pub struct CanWire;

impl Medium for CanWire {
    type Unit = CanFrame;
    type Transport = CanBus<CanEnd>;
    fn end(channel: &Shared<CanFrame>, side: Side) -> Self::Transport {
        CanBus::new(CanEnd::new(channel, side), node(side))
    }
}

/// CAN frames as checked SLCAN lines over a byte stream.
pub struct SlcanWire;

impl Medium for SlcanWire {
    type Unit = Vec<u8>;
    type Transport = CanBus<Slcan<ByteEnd>>;
    fn end(channel: &Shared<Vec<u8>>, side: Side) -> Self::Transport {
        CanBus::new(Slcan::new(ByteEnd::new(channel, side)), node(side))
    }
}

/// Every message each end sent, and how many messages an end accepted that the other never
/// sent.
#[derive(Default)]
struct Taps {
    sent: [RefCell<HashSet<Vec<u8>>>; 2],
    forged: Cell<u32>,
}

/// A transport that records what its end sends and checks what it receives against what the
/// other end sent: a message that decodes but was never sent got through damaged or forged.
type Tapped<D, T> = Watched<T, Tapping<D>>;

/// The watch of a [`Tapped`] transport: its end, and what both ends sent.
struct Tapping<D> {
    side: Side,
    taps: Rc<Taps>,
    _domain: core::marker::PhantomData<D>,
}

/// `inner`, its end `side` sending into `taps` and checked against the other end's.
fn tapped<D, T>(inner: T, side: Side, taps: &Rc<Taps>) -> Tapped<D, T> {
    Watched::new(
        inner,
        Tapping {
            side,
            taps: Rc::clone(taps),
            _domain: core::marker::PhantomData,
        },
    )
}

/// Where `side`'s messages are kept in [`Taps::sent`].
fn index(side: Side) -> usize {
    match side {
        Side::Engine => 0,
        Side::Platform => 1,
    }
}

impl<D: WireDomain> Watches for Tapping<D> {
    fn see(&mut self, seen: Passed<'_>) {
        match seen {
            Passed::Sent { bytes, .. } => {
                self.taps.sent[index(self.side)]
                    .borrow_mut()
                    .insert(bytes.to_vec());
                shown::<D>(self.side, "sends", bytes);
            }
            Passed::Received(Ok(bytes)) => {
                shown::<D>(self.side, "takes", bytes);
                let other = 1 - index(self.side);
                let never_sent = !self.taps.sent[other].borrow().contains(bytes);
                if never_sent && Message::<D>::decode(bytes).is_ok() {
                    self.taps.forged.set(self.taps.forged.get() + 1);
                }
            }
            Passed::Received(Err(_)) => {}
        }
    }
}

/// Traces a message `side` sends or takes.
fn shown<D: WireDomain>(side: Side, verb: &str, message: &[u8]) {
    say(|| {
        let who = match side {
            Side::Engine => "engine  ",
            Side::Platform => "platform",
        };
        format!("{who} {verb} {}", describe::<D>(message))
    });
}

/// A message's bytes in words, for a trace: its kind, its header and the fields that say
/// what it is about.
fn describe<D: WireDomain>(bytes: &[u8]) -> String {
    let (header, m) = match Message::<D>::decode_with(bytes) {
        Ok(got) => got,
        Err(e) => return format!("undecodable {e:?}"),
    };
    let header = header.map_or(String::new(), |h| format!(" [tag {} seq {}]", h.tag, h.seq));
    let what = match &m {
        Message::Hello { session, peer, .. } => format!("Hello {session:?} peer {peer:?}"),
        Message::Trigger { id, command } => format!("Trigger {id:?} {command:?}"),
        Message::Status { id, status } => format!("Status {id:?} {status:?}"),
        Message::Fact(fact) => format!("Fact {fact:?}"),
        Message::Task(task) => format!("Task {task:?}"),
        Message::TaskAgain(task) => format!("TaskAgain {task:?}"),
        Message::Outcome { outcome, task, why } => format!("Outcome {task:?} {outcome:?} {why:?}"),
        Message::Ack { tag, next } => format!("Ack tag {tag} next {next}"),
        Message::Cancel { id } => format!("Cancel {id:?}"),
        Message::Heartbeat { seq } => format!("Heartbeat {seq}"),
        Message::Control { control, task } => format!("Control {control:?} {task:?}"),
        Message::Deadline { at, task } => format!("Deadline {at} {task:?}"),
        _ => format!("kind {}", m.kind()),
    };
    what + &header
}

/// The platform's simulated world, with what the harness needs to know of it: the commands it
/// runs (lost when it restarts) and the outcomes it was told.
struct Served<D: Domain, W> {
    sim: Sim<'static, D, W>,
    running: Vec<CommandId>,
    outcomes: Vec<(D::Task, Outcome)>,
    /// Triggers of a command it was still running.
    doubled: u32,
    /// What the world gave its end to send (inputs for the engine) and what it was asked to
    /// do (triggers, cancels), in order: held against what the engine took and asked.
    crossed: Crossed,
}

/// What crossed between the engine and the platform's world at one side of the wire, in
/// order, each item in words: inputs for the engine (tasks, statuses, facts, controls), and
/// the engine's requests (triggers, cancels).
#[derive(Default, PartialEq, Eq)]
struct Crossed {
    inputs: Vec<String>,
    requests: Vec<String>,
}

/// An input in words, to compare what one end gave with what the other took.
fn input_words<D: Domain>(input: &Input<D>) -> String {
    match input {
        Input::Task(t) => format!("task {t:?}"),
        Input::Status(id, status) => format!("status {id:?} {status:?}"),
        Input::Fact(f) => format!("fact {f:?}"),
        Input::Cancel(t) => format!("cancel {t:?}"),
        Input::Suspend(t) => format!("suspend {t:?}"),
        Input::Resume(t) => format!("resume {t:?}"),
        Input::Deadline(t, at) => format!("deadline {at} {t:?}"),
    }
}

/// The engine's platform (its link) as the engine sees it: what it takes and asks for is
/// written down, to hold against what the world gave and was asked.
struct Seen<'a, P> {
    link: &'a mut P,
    crossed: &'a mut Crossed,
}

impl<D: Domain, P: Platform<D>> Platform<D> for Seen<'_, P> {
    type Error = P::Error;

    fn trigger(&mut self, id: CommandId, command: &D::Command) -> Result<(), P::Error> {
        let sent = self.link.trigger(id, command);
        if sent.is_ok() {
            self.crossed
                .requests
                .push(format!("trigger {id:?} {command:?}"));
        }
        sent
    }

    fn poll(&mut self) -> Option<Input<D>> {
        let input = self.link.poll();
        if let Some(i) = &input {
            self.crossed.inputs.push(input_words(i));
        }
        input
    }

    fn now(&self) -> Option<u32> {
        self.link.now()
    }

    fn cancel(&mut self, id: CommandId) {
        self.crossed.requests.push(format!("cancel {id:?}"));
        self.link.cancel(id);
    }

    fn report(&mut self, task: &D::Task, outcome: Outcome) {
        self.link.report(task, outcome);
    }

    fn report_why(&mut self, task: &D::Task, outcome: Outcome, why: Option<Reason>) {
        self.link.report_why(task, outcome, why);
    }
}

/// A handle on the served world, so the platform's end can be rebuilt around it.
struct Handle<D: Domain, W>(Rc<RefCell<Served<D, W>>>);

impl<D: Domain, W: World<D>> Platform<D> for Handle<D, W> {
    type Error = ErrorKind;

    fn trigger(&mut self, id: CommandId, command: &D::Command) -> Result<(), ErrorKind> {
        let mut s = self.0.borrow_mut();
        say(|| format!("platform trigger {id:?} {command:?}"));
        if s.running.contains(&id) {
            s.doubled += 1;
        }
        s.running.push(id);
        s.crossed
            .requests
            .push(format!("trigger {id:?} {command:?}"));
        s.sim.trigger(id, command)
    }

    fn poll(&mut self) -> Option<Input<D>> {
        let mut s = self.0.borrow_mut();
        let input = s.sim.poll();
        if let Some(input) = &input {
            s.crossed.inputs.push(input_words(input));
            let what = match input {
                Input::Status(id, status) => format!("status {id:?} {status:?}"),
                Input::Fact(fact) => format!("fact {fact:?}"),
                Input::Task(task) => format!("task {task:?}"),
                _ => "other".to_string(),
            };
            say(|| format!("platform world gives {what}"));
        }
        if let Some(Input::Status(id, status)) = &input {
            if *status != Status::Running {
                s.running.retain(|i| i != id);
            }
        }
        input
    }

    fn now(&self) -> Option<u32> {
        Some(self.0.borrow().sim.now())
    }

    fn cancel(&mut self, id: CommandId) {
        say(|| format!("platform cancel {id:?}"));
        let mut s = self.0.borrow_mut();
        s.running.retain(|i| *i != id);
        s.crossed.requests.push(format!("cancel {id:?}"));
        s.sim.cancel(id);
    }

    fn report(&mut self, task: &D::Task, outcome: Outcome) {
        say(|| format!("platform report {task:?} {outcome:?}"));
        let mut s = self.0.borrow_mut();
        s.outcomes.push((task.clone(), outcome));
        s.sim.report(task, outcome);
    }
}

thread_local! {
    /// Set while one run is traced: each end's events are printed as they happen.
    static TRACING: Cell<bool> = const { Cell::new(false) };
    /// The tick the traced run is at.
    static NOW: Cell<u32> = const { Cell::new(0) };
}

/// Prints `what` at the traced run's tick, when a run is traced on this thread.
fn say(what: impl FnOnce() -> String) {
    if TRACING.with(Cell::get) {
        println!("{:>5} {}", NOW.with(Cell::get), what());
    }
}

/// Runs `f` with every run it plays on this thread traced: each tick's events at both ends
/// (what each end sends and takes, the engine's trace, what the platform's world is asked and
/// answers, the wire's cuts and restarts) and, at the end, the outcomes against the
/// in-process ones, printed on stdout.
pub fn traced<R>(f: impl FnOnce() -> R) -> R {
    TRACING.with(|t| t.set(true));
    let r = f();
    TRACING.with(|t| t.set(false));
    r
}

/// What the engine's trace showed: the outcomes it reached, and whether the link told it of a
/// failure (a command failed by timeout or a lost link, or could not be sent for a link down).
pub struct Watch<D: Domain> {
    /// External tasks and their outcomes, in order.
    pub outcomes: Vec<(D::Task, Outcome)>,
    /// Whether a link failure was reported.
    pub link_failure: bool,
}

impl<D: Domain> Default for Watch<D> {
    fn default() -> Self {
        Watch {
            outcomes: Vec::new(),
            link_failure: false,
        }
    }
}

impl<D: Domain> Trace<D> for Watch<D> {
    fn record(&mut self, event: &TraceEvent<'_, D>) {
        say(|| format!("engine   {}", crate::render::describe(event)));
        match event {
            TraceEvent::Outcome { task, outcome, .. } => {
                self.outcomes.push(((*task).clone(), *outcome))
            }
            TraceEvent::Status {
                status: Status::Failed(Reason::Timeout | Reason::LinkLost),
                ..
            }
            | TraceEvent::TriggerFailed {
                error: ErrorKind::Link,
                ..
            } => self.link_failure = true,
            _ => {}
        }
    }
}

/// A scenario to play over the wire, with what the same scenario gives in-process.
pub struct Case<D: Domain, W> {
    /// Its name.
    pub name: &'static str,
    /// The engine's ξ at the start.
    pub initial: D::State,
    /// The true world at the start.
    pub world: W,
    /// What happens when.
    pub script: Script<'static, D>,
    /// The outcomes of the in-process run, in order.
    pub reference: Vec<(D::Task, Outcome)>,
    /// The ticks of the in-process run.
    pub ticks: u32,
}

impl<D: Domain, W: World<D> + Clone> Case<D, W> {
    /// The case, its reference taken from an in-process run of at most 200 ticks.
    pub fn new(
        name: &'static str,
        initial: D::State,
        world: W,
        script: Script<'static, D>,
    ) -> Self {
        let mut rae: Rae<D, 4, 16> = Rae::new(initial.clone());
        // Past `MAX_FAULTS` a scenario is refused by the tools before it runs
        // (`Scenario::misfits`); here the first ones are played, at both ends alike.
        let (mut sim, _): (Sim<'static, D, W>, _) = Sim::fitting(world.clone(), copy(&script));
        let mut watch = Watch::default();
        let ticks = sim.run(&mut rae, &mut watch, 200);
        Case {
            name,
            initial,
            world,
            script,
            reference: watch.outcomes,
            ticks,
        }
    }
}

/// The script again: its lists are borrowed, so this is a copy of four references (a derived
/// `Clone` would ask it of the domain marker).
fn copy<D: Domain>(script: &Script<'static, D>) -> Script<'static, D> {
    Script {
        tasks: script.tasks,
        faults: script.faults,
        facts: script.facts,
        controls: script.controls,
    }
}

/// How a run ended, against the in-process run of its scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The platform was told the in-process outcomes, no more, no fewer.
    Same,
    /// Ended by a reported link failure: the platform's end lost the engine under the liveness
    /// bound and gave the run up (whatever outcomes it had by then); or other outcomes than
    /// in-process, and the engine was told of a link failure (a command failed by timeout or a
    /// lost link, or a trigger found the link down) or the platform asked a task again after
    /// its restart (it may have run twice).
    Reported,
    /// Other outcomes, nothing reported, and every input and request carried exactly once and
    /// in order: the engine acted on what the world said, only later than in-process. The
    /// scenario's outcomes depend on when its messages arrive (two tasks that overlap when
    /// the first is delayed and contend for a reserved object), not a fault of the link.
    Retimed,
    /// Other outcomes, nothing reported, and the wire did not carry exactly what each end
    /// gave (an input lost, doubled, reordered or never given; a request likewise).
    SilentWrong,
    /// Not over within the tick budget: the engine still busy, or an outcome never told.
    Hang,
    /// Something panicked.
    Panic,
}

/// Where a run that hung was stuck at the end of its budget.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stuck {
    /// The engine's link had no peer: it lost it (silence) or never accepted its hello.
    Peerless,
    /// The engine still had stacks on its agenda.
    Busy,
    /// The engine was idle, but the platform was never told some outcome (a task never read,
    /// or its outcome never acknowledged).
    Untold,
}

/// One run's result.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Run {
    /// How it ended.
    pub verdict: Verdict,
    /// For a hang, where it was stuck.
    pub stuck: Option<Stuck>,
    /// Messages accepted by either end that the other end never sent.
    pub forged: u32,
    /// Ticks it took.
    pub ticks: u32,
    /// Tasks the platform asked that never got an outcome (counted at the platform).
    pub lost: u32,
    /// Outcomes beyond one a task, and triggers the platform carried out for a command it
    /// was still running (counted at the platform).
    pub doubled: u32,
    /// Whether the host gave the run up, the platform's end without a session for
    /// [`GIVE_UP`] ticks (its verdict is then `Reported`).
    pub gave_up: bool,
}

/// Whether `got` holds the same outcomes as `want`, in any order.
fn same_outcomes<T: PartialEq>(want: &[(T, Outcome)], got: &[(T, Outcome)]) -> bool {
    let mut left: Vec<&(T, Outcome)> = got.iter().collect();
    want.len() == got.len()
        && want
            .iter()
            .all(|w| match left.iter().position(|g| *g == w) {
                Some(k) => {
                    left.swap_remove(k);
                    true
                }
                None => false,
            })
}

/// The verdict of a run that ended: the outcomes the platform was told against the in-process
/// ones, whether a failure was reported, and whether the wire carried every input and request
/// exactly once and in order (`faithful`).
fn verdict<T: PartialEq>(
    want: &[(T, Outcome)],
    got: &[(T, Outcome)],
    reported: bool,
    faithful: bool,
) -> Verdict {
    match (same_outcomes(want, got), reported, faithful) {
        (true, _, _) => Verdict::Same,
        (false, true, _) => Verdict::Reported,
        (false, false, true) => Verdict::Retimed,
        (false, false, false) => Verdict::SilentWrong,
    }
}

/// Ticks a sequenced message waits for its acknowledgement before it is sent again, at both
/// ends: the link's default. Every tick, because on a lossy line each send is one more chance
/// (at 20% byte loss over serial, 300 seeded runs: 214 end as in-process at 1 tick, 115 at 2),
/// and a tick's window is a few short frames.
pub const RETRANSMIT: u32 = 1;

/// The engine's session number; the platform's are [`platform_session`].
const ENGINE_SESSION: u16 = 1;

/// The session number of the platform's end after `boots` restarts: a boot counter, never the
/// engine's, never 0, never the one before.
fn platform_session(boots: u32) -> u16 {
    (2 + boots % 65_534) as u16
}

/// The platform's end of the wire: its endpoint, configured as a host's platform is (a session
/// number fresh at each boot, the liveness bound [`SILENCE`]; the session answers hellos,
/// retransmits and acknowledges).
struct PlatformEnd<D: WireDomain, T, W> {
    end: Endpoint<D, Tapped<D, T>, Handle<D, W>>,
}

impl<D: WireDomain, T: Transport, W: World<D>> PlatformEnd<D, T, W> {
    /// A platform's end that has just booted for the `boots`-th time after the first, and
    /// says hello.
    fn boot(transport: Tapped<D, T>, served: &Rc<RefCell<Served<D, W>>>, boots: u32) -> Self {
        let mut end = Endpoint::new(transport, Handle(Rc::clone(served)))
            .with_session(platform_session(boots))
            .with_silence(SILENCE);
        let _ = end.hello();
        PlatformEnd { end }
    }

    /// The platform's end booted again after a restart: it takes over the ledger of tasks
    /// the old one had open (a platform keeps the tasks it asks for until their outcome comes,
    /// as a host keeps its work list; what its world ran is lost) and asks each again, which
    /// the engine takes only if it no longer has it. With `ledger` false it forgets them (a
    /// broken platform, for the explorer to catch).
    fn reboot(&mut self, transport: Tapped<D, T>, boots: u32, ledger: bool) {
        let served = self.end_served();
        let old = std::mem::replace(self, Self::boot(transport, &served, boots));
        let kept = old.end.open_tasks().filter(|_| ledger).cloned();
        let left = self.end.reopen(kept);
        assert!(
            left.is_none(),
            "a scenario has fewer open tasks than the ledger holds"
        );
    }

    fn end_served(&mut self) -> Rc<RefCell<Served<D, W>>> {
        Rc::clone(&self.end.platform().0)
    }

    /// Reads everything that came.
    fn read(&mut self) {
        while self.end.receive().is_some() {}
    }

    /// What it does each tick, as the host's free-running platform does: sends what its world
    /// has ready, then moves its session's time on (retransmission, hello, acknowledgement).
    fn say(&mut self) {
        let _ = self.end.forward();
        let _ = self.end.tick(RETRANSMIT);
    }
}

/// Plays `case` over `M` with `fault` at probability `p`, seeded by `seed`, for at most
/// `budget` ticks (and the ticks the wire spent partitioned).
pub fn run<D: WireDomain, W: World<D> + Clone, M: Medium>(
    case: &Case<D, W>,
    fault: Fault,
    p: f64,
    seed: u64,
    budget: u32,
) -> Run {
    let channel: Shared<M::Unit> = Rc::new(RefCell::new(Channel::new(fault, p, seed)));
    run_over::<D, W, M>(case, &channel, budget, &mut Rig::default())
}

/// What a caller of [`run_over`] asks of the run beside it: a look at each tick's state, and
/// a broken platform to try the checks on.
pub struct Rig<'a> {
    /// Called at the end of each tick with a fingerprint of the state of the whole run.
    pub states: Option<&'a mut dyn FnMut(u64)>,
    /// Whether the platform's end keeps its ledger of open tasks across its restart (true
    /// but to show the explorer catches a platform that forgets them).
    pub ledger: bool,
}

impl Default for Rig<'_> {
    fn default() -> Self {
        Rig {
            states: None,
            ledger: true,
        }
    }
}

/// Plays `case` over `M` through `channel` (seeded or scripted), for at most `budget` ticks
/// (and the ticks the wire spent partitioned), as `rig` asks.
pub fn run_over<D: WireDomain, W: World<D> + Clone, M: Medium>(
    case: &Case<D, W>,
    channel: &Shared<M::Unit>,
    budget: u32,
    rig: &mut Rig<'_>,
) -> Run {
    let mut trial = Trial::<D, W, M>::new(case, channel);
    let mut tick = 0;
    // The last tick the platform's end had a session open with the engine.
    let mut opened = 0;
    let end = loop {
        if tick >= budget + trial.channel.borrow().parted() {
            break None;
        }
        let platform = &trial.platform.end;
        if platform.session().is_open() {
            opened = tick;
        }
        if tick - opened > GIVE_UP || platform.losses() >= GIVE_UP_LOSSES {
            // The host gives the run up, reporting the link lost and the tasks still open.
            return trial.given_up(tick);
        }
        NOW.with(|n| n.set(tick));
        let up = trial.restarts(tick, rig.ledger);
        trial.step(tick, up);
        let s = trial.served.borrow();
        let open = trial.platform.end.open_tasks().count();
        let over = trial.engine.rae.is_idle() && s.sim.is_finished() && open == 0;
        if let Some(states) = rig.states.as_mut() {
            states(fingerprint(
                tick,
                &trial.channel,
                &trial.engine,
                &trial.platform,
                &s,
            ));
        }
        if over && !trial.channel.borrow().holding() && !trial.down.contains(&true) {
            break Some(tick);
        }
        drop(s);
        trial.served.borrow_mut().sim.tick();
        tick += 1;
    };
    trial.finish(end, tick)
}

/// One run in progress: both ends, the world the platform's end serves, and the wire
/// between them with what it has done to them.
struct Trial<'c, D: WireDomain, W, M: Medium> {
    case: &'c Case<D, W>,
    channel: Shared<M::Unit>,
    taps: Rc<Taps>,
    served: Rc<RefCell<Served<D, W>>>,
    engine: EngineEnd<D, M>,
    platform: PlatformEnd<D, M::Transport, W>,
    watch: Watch<D>,
    /// Each end (engine, platform) restarted and not yet booted again.
    down: [bool; 2],
    /// Whether an end that has restarted since had noticed a failure.
    noticed: bool,
    /// The platform's restarts so far.
    boots: u32,
    /// What the engine took from its link and asked of it, in order.
    seen: Crossed,
}

impl<'c, D: WireDomain, W: World<D> + Clone, M: Medium> Trial<'c, D, W, M> {
    /// Both ends booted over `channel` for `case`.
    fn new(case: &'c Case<D, W>, channel: &Shared<M::Unit>) -> Self {
        let channel = Rc::clone(channel);
        let taps = Rc::new(Taps::default());
        let (sim, _) = Sim::fitting(case.world.clone(), copy(&case.script));
        let served = Rc::new(RefCell::new(Served {
            sim,
            running: Vec::new(),
            outcomes: Vec::new(),
            doubled: 0,
            crossed: Crossed::default(),
        }));
        let engine = EngineEnd::<D, M>::boot(case, &channel, &taps, ENGINE_SESSION);
        let end = tapped(M::end(&channel, Side::Platform), Side::Platform, &taps);
        let platform = PlatformEnd::boot(end, &served, 0);
        Trial {
            case,
            channel,
            taps,
            served,
            engine,
            platform,
            watch: Watch::default(),
            down: [false; 2],
            noticed: false,
            boots: 0,
            seen: Crossed::default(),
        }
    }

    /// The wire's faults of `tick` (restarts, strangers), and each end that restarted booted
    /// again once it is up; which ends are up (engine, platform). With `ledger` false a
    /// restarted platform forgets its open tasks.
    fn restarts(&mut self, tick: u32, ledger: bool) -> [bool; 2] {
        let was_cut = self.channel.borrow().cut_until();
        let restarting = self.channel.borrow_mut().advance(tick);
        let cut = self.channel.borrow().cut_until();
        if cut.is_some() && cut != was_cut {
            say(|| format!("wire     cut until tick {}", cut.unwrap_or(tick)));
        }
        if let Some(side) = restarting {
            say(|| format!("wire     {side:?} restarts"));
        }
        match restarting {
            Some(Side::Platform) => {
                restart(&self.served);
                self.down[1] = true;
            }
            Some(Side::Engine) => self.down[0] = true,
            None => {}
        }
        strangers::<D, M>(&self.channel, &self.taps);
        // A restarted end comes back as new once it has booted.
        let up = [
            !self.channel.borrow().booting(Side::Engine),
            !self.channel.borrow().booting(Side::Platform),
        ];
        if up[1] && self.down[1] {
            let end = &mut self.platform.end;
            // What the old end noticed, or that it hands tasks to ask again, is not forgotten
            // with it: the host keeps it as it keeps its ledger.
            self.noticed |=
                end.losses() > 0 || end.restarts() > 0 || end.open_tasks().next().is_some();
            self.boots += 1;
            let kept = M::reboot(&self.channel, Side::Platform, &mut end.transport().inner);
            let transport = tapped(kept, Side::Platform, &self.taps);
            self.platform.reboot(transport, self.boots, ledger);
            self.down[1] = false;
        }
        if up[0] && self.down[0] {
            self.noticed |= self.engine.link.counters().silences > 0;
            let number = self.engine.link.session().number();
            let number = match self.channel.borrow().keeps_number() {
                true => number,
                false => number.wrapping_add(1).max(1),
            };
            self.engine = EngineEnd::boot(self.case, &self.channel, &self.taps, number);
            self.down[0] = false;
        }
        up
    }

    /// One tick of the ends that are `up`: the platform's end reads and speaks, the engine
    /// steps, the platform's end reads what it said.
    fn step(&mut self, tick: u32, up: [bool; 2]) {
        if up[1] {
            self.platform.read();
            self.platform.say();
        }
        self.watch.tick(tick);
        if up[0] {
            let mut seen = Seen {
                link: &mut self.engine.link,
                crossed: &mut self.seen,
            };
            self.engine.rae.step(&mut seen, &mut self.watch);
            self.engine.link.tick();
        }
        if up[1] {
            self.platform.read();
        }
    }

    /// The run given up at `tick` by the host.
    fn given_up(&self, tick: u32) -> Run {
        Run {
            verdict: Verdict::Reported,
            stuck: None,
            forged: self.taps.forged.get(),
            ticks: tick,
            lost: 0,
            doubled: self.served.borrow().doubled,
            gave_up: true,
        }
    }

    /// The run's result: ended at tick `end`, or hung when it did not end by `tick`.
    fn finish(&self, end: Option<u32>, tick: u32) -> Run {
        let s = self.served.borrow();
        let (lost, doubled) = tally_outcomes(
            &self
                .case
                .script
                .tasks
                .iter()
                .map(|t| &t.1)
                .collect::<Vec<_>>(),
            &s.outcomes,
        );
        let (engine, platform) = (&self.engine, &self.platform.end);
        let mut run = Run {
            verdict: Verdict::Hang,
            stuck: None,
            forged: self.taps.forged.get(),
            ticks: tick,
            lost,
            doubled: doubled + s.doubled,
            gave_up: false,
        };
        let Some(ticks) = end else {
            run.stuck = Some(if engine.link.peer() != Peer::Accepted {
                Stuck::Peerless
            } else if !engine.rae.is_idle() {
                Stuck::Busy
            } else {
                Stuck::Untold
            });
            return run;
        };
        // Told of: a command failed for the link or a timeout, a loss at either end, a
        // restart of the engine that the platform's end noticed, a task the platform asked
        // again after its own restart; by the ends of now or by those before a restart.
        let reported = self.noticed
            || self.watch.link_failure
            || engine.link.counters().silences > 0
            || platform.losses() > 0
            || platform.restarts() > 0;
        // Whether the wire carried everything exactly once and in order: the engine took
        // what the world gave, the world was asked what the engine asked, and the platform
        // was told the outcomes the engine reached.
        let faithful = self.seen == s.crossed && same_outcomes(&self.watch.outcomes, &s.outcomes);
        run.verdict = verdict(&self.case.reference, &s.outcomes, reported, faithful);
        say(|| {
            format!(
                "end      in-process {:?}\n{:>5} end      told {:?}, reported {reported}, \
                 carried faithfully {faithful}",
                self.case.reference, "", s.outcomes
            )
        });
        run.ticks = ticks;
        run
    }
}

/// A fingerprint of a run's state at the end of `tick`: the tick; every byte in flight and
/// held back; each end's session (its number, the peer's, its next sequence numbers both
/// ways, its window's length, its peer's standing); the engine's agenda and commands in
/// flight; the platform's open tasks, the commands its world runs and the outcomes it was
/// told. Not all of the state (not the engine's stacks nor the sessions' clocks): two states
/// with one fingerprint may still differ, so the explorer counts fingerprints, and prunes
/// nothing by them.
fn fingerprint<D: WireDomain, M: Medium, T: Transport, W: World<D>>(
    tick: u32,
    channel: &Shared<M::Unit>,
    engine: &EngineEnd<D, M>,
    platform: &PlatformEnd<D, T, W>,
    served: &Served<D, W>,
) -> u64 {
    use std::hash::Hasher;
    // A task by its bytes on the wire: the domain's tasks need not be `Hash`.
    let task = |h: &mut dyn Hasher, t: &D::Task| {
        let mut buf = [0u8; rae_core::wire::transport::MAX_MESSAGE];
        if let Ok(n) = Message::<D>::Task(t.clone()).encode(&mut buf) {
            h.write(&buf[..n]);
        }
    };
    let mut h = std::collections::hash_map::DefaultHasher::new();
    h.write_u32(tick);
    channel.borrow().fingerprint(&mut h);
    let session =
        |h: &mut dyn Hasher, number: u16, next_tx: u8, next_rx: u8, window: usize, peer: Peer| {
            h.write_u16(number);
            h.write_u8(next_tx);
            h.write_u8(next_rx);
            h.write_usize(window);
            match peer {
                Peer::Unknown => h.write_u8(0),
                Peer::Accepted => h.write_u8(1),
                Peer::Foreign(x) => h.write_u32(x),
            }
        };
    let e = engine.link.session();
    session(
        &mut h,
        e.number(),
        e.next_tx(),
        e.next_rx(),
        e.window().count(),
        e.peer(),
    );
    let p = platform.end.session();
    session(
        &mut h,
        p.number(),
        p.next_tx(),
        p.next_rx(),
        p.window().count(),
        p.peer(),
    );
    h.write_usize(engine.rae.agenda_len());
    h.write_usize(engine.rae.commands_in_flight());
    for t in platform.end.open_tasks() {
        task(&mut h, t);
    }
    for id in &served.running {
        h.write_u32(id.0 as u32);
    }
    for (t, o) in &served.outcomes {
        task(&mut h, t);
        h.write_u8(*o as u8);
    }
    h.finish()
}

/// The engine's end: its engine and its link, as a board holds them; a restart builds both
/// anew.
struct EngineEnd<D: WireDomain, M: Medium> {
    rae: Rae<D, 4, 16>,
    link: Link<D, Tapped<D, M::Transport>, 32>,
}

impl<D: WireDomain, M: Medium> EngineEnd<D, M> {
    /// The engine booted with session number `number`, its initial state, saying hello.
    fn boot<W>(case: &Case<D, W>, channel: &Shared<M::Unit>, taps: &Rc<Taps>, number: u16) -> Self {
        let rae = Rae::with_default_timeout(case.initial.clone(), COMMAND_TIMEOUT);
        let end = tapped::<D, _>(M::end(channel, Side::Engine), Side::Engine, taps);
        let mut link = Link::new(end)
            .with_session(number)
            .with_retransmit(RETRANSMIT)
            .with_silence(SILENCE);
        let _ = link.hello();
        EngineEnd { rae, link }
    }
}

/// The strangers of [`Fault::ForeignHello`] and [`Fault::Flood`], when they come this tick.
fn strangers<D: WireDomain, M: Medium>(channel: &Shared<M::Unit>, taps: &Taps) {
    let fault = channel.borrow().fault();
    if !channel.borrow_mut().strangers() {
        return;
    }
    let draw = |n| channel.borrow_mut().draw(n);
    // Each written by a transport of its own at the other end (these faults damage nothing).
    let say = |to: Side, m: &Message<D>| {
        let from = match to {
            Side::Engine => Side::Platform,
            Side::Platform => Side::Engine,
        };
        let mut buf = [0u8; rae_core::wire::transport::MAX_MESSAGE];
        if let Ok(n) = m.encode(&mut buf) {
            // Sent by a stranger, not forged on the way.
            taps.sent[index(from)]
                .borrow_mut()
                .insert(buf[..n].to_vec());
        }
        let _ = rae_core::wire::transport::send(&mut M::end(channel, from), m);
    };
    match fault {
        Fault::ForeignHello => {
            for to in [Side::Engine, Side::Platform] {
                let hello = Message::<D>::Hello {
                    hash: D::HASH ^ (1 + draw(u32::MAX)),
                    session: 1 + draw(65_535) as u16,
                    peer: 0,
                };
                say(to, &hello);
            }
        }
        _ => {
            for k in 0..super::channel::FLOOD {
                match k % 3 {
                    0 => say(
                        Side::Engine,
                        &Message::Heartbeat {
                            seq: draw(65_536) as u16,
                        },
                    ),
                    1 => say(
                        Side::Engine,
                        &Message::Ack {
                            tag: draw(8) as u8,
                            next: draw(32) as u8,
                        },
                    ),
                    _ => channel.borrow_mut().junk(Side::Engine),
                }
            }
        }
    }
}

/// Counts, against the tasks the platform asked (`asked`), those with no outcome and the
/// outcomes beyond one a task.
fn tally_outcomes<T: PartialEq>(asked: &[&T], got: &[(T, Outcome)]) -> (u32, u32) {
    let mut lost = 0;
    let mut doubled = 0;
    let mut seen: Vec<&T> = Vec::new();
    for t in asked {
        if seen.contains(t) {
            continue;
        }
        seen.push(t);
        let want = asked.iter().filter(|a| *a == t).count();
        let have = got.iter().filter(|(g, _)| g == *t).count();
        lost += want.saturating_sub(have) as u32;
        doubled += have.saturating_sub(want) as u32;
    }
    (lost, doubled)
}

/// The platform restarts: the commands it ran are gone, and no status will come for them.
fn restart<D: Domain, W: World<D>>(served: &Rc<RefCell<Served<D, W>>>) {
    let mut s = served.borrow_mut();
    let running = std::mem::take(&mut s.running);
    for id in running {
        s.sim.cancel(id);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(feature = "domains")]
    #[test]
    fn a_message_its_peer_never_sent_counts_as_forged() {
        use domains::fetch::Domain as Fetch;
        let channel: Shared<Vec<u8>> = Rc::new(RefCell::new(Channel::new(Fault::Drop, 0.0, 1)));
        let taps = Rc::new(Taps::default());
        let mut platform = tapped::<Fetch, _>(
            SerialWire::end(&channel, Side::Platform),
            Side::Platform,
            &taps,
        );
        let mut engine =
            tapped::<Fetch, _>(SerialWire::end(&channel, Side::Engine), Side::Engine, &taps);
        let beat = |seq| Message::<Fetch>::Heartbeat { seq };
        rae_core::wire::transport::send(&mut platform, &beat(1)).unwrap();
        assert!(matches!(
            rae_core::wire::transport::receive::<Fetch, _>(&mut engine),
            Some(Ok(_))
        ));
        assert_eq!(taps.forged.get(), 0, "sent through the platform's tap");
        // The same wire, past the tap: bytes the platform's end never sent.
        rae_core::wire::transport::send(&mut SerialWire::end(&channel, Side::Platform), &beat(2))
            .unwrap();
        assert!(matches!(
            rae_core::wire::transport::receive::<Fetch, _>(&mut engine),
            Some(Ok(_))
        ));
        assert_eq!(taps.forged.get(), 1);
    }

    #[test]
    fn outcomes_compare_in_any_order_and_a_repeat_differs() {
        let (a, f) = (Outcome::Accomplished, Outcome::FailedToAccomplish);
        let want = [(1, a), (2, f)];
        assert_eq!(
            verdict(&want, &[(2, f), (1, a)], false, false),
            Verdict::Same
        );
        assert_eq!(verdict(&want, &[(1, a)], true, false), Verdict::Reported);
        let twice = [(1, a), (2, f), (2, f)];
        assert_eq!(verdict(&want, &twice, false, false), Verdict::SilentWrong);
        assert_eq!(
            verdict(&want, &[(1, a), (2, a)], false, false),
            Verdict::SilentWrong
        );
        // Carried faithfully, only later: the timing's, not the wire's.
        assert_eq!(
            verdict(&want, &[(1, a), (2, a)], false, true),
            Verdict::Retimed
        );
    }
}
