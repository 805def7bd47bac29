//! The controllers behind the gateway, each over a link of its own, and the threads that
//! drive them.
//!
//! A controller here is an engine in process: the engine's end of a link ([`Link`]) and the
//! platform's end ([`Endpoint`], serving a [`Served`] world) joined by an in-memory transport
//! ([`Mem`]), so everything the gateway sees crosses the same wire protocol a board's link
//! carries (sessions, acknowledgements, each outcome once). One thread turns many controllers:
//! a turn is one tick of both ends and one step of the engine, and only a controller with work
//! (a task queued or open, a command running, a message unacknowledged) is turned; an idle one
//! stands still on both ends at once, so no liveness bound lapses while it waits.
//!
//! **Exactly one outcome per task.** Each task carries the gateway's [`Ticket`]. A controller
//! holds at most [`OPEN`] open at once (its engine's stacks) and never two equal tasks at once,
//! so an outcome, which names its task, closes exactly one ticket; the rest wait in order.
//!
//! **A bounded wait.** At most [`QUEUE`] tasks (or the number [`Fleet::with_queue`] sets) wait
//! for a controller beyond its open ones: [`Fleet::give`] refuses one more with
//! [`Refused::Busy`] at once, so a client that sends faster than a robot ends tasks is told so
//! instead of growing the gateway's memory, and the refused task reaches no controller.

use crate::served::Served;
use rae_core::acting::sim::World;
use rae_core::wire::endpoint::{Endpoint, Event as End};
use rae_core::wire::link::Link;
use rae_core::wire::live::{Budget, LiveTrace};
use rae_core::wire::session::Peer;
use rae_core::wire::{Dropped, Transport, WireDomain};
use rae_core::{CommandId, Domain, ErrorKind, Event, Input, Outcome, Reason, Status, Trace};
use rae_host::run::HostRae;
use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tokio::sync::mpsc::UnboundedSender;

/// The gateway's number for one task it was given, unique in its run.
pub type Ticket = u64;

/// The most tasks open on one controller at once: its engine's stacks (`HostRae`).
pub const OPEN: usize = 4;

/// The most tasks waiting for one controller beyond its [`OPEN`] ones, by default.
pub const QUEUE: usize = 64;

/// Ticks a command may run before the engine fails it, when the domain declares no timeout.
const COMMAND_TIMEOUT: u32 = rae_host::remote::COMMAND_TIMEOUT;

/// One direction of an in-memory wire: whole messages, in order.
type Queue = Arc<Mutex<VecDeque<Vec<u8>>>>;

/// One end of an in-memory wire between two ends of a link in process.
pub struct Mem {
    tx: Queue,
    rx: Queue,
    /// The message last received, lent out by [`Transport::receive`].
    current: Vec<u8>,
}

/// Both ends of a fresh in-memory wire.
pub fn wire() -> (Mem, Mem) {
    let (a, b) = (Queue::default(), Queue::default());
    let end = |tx: &Queue, rx: &Queue| Mem {
        tx: tx.clone(),
        rx: rx.clone(),
        current: Vec::new(),
    };
    (end(&a, &b), end(&b, &a))
}

impl Transport for Mem {
    const MAX_MESSAGE: usize = 64;

    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        let mut q = self.tx.lock().map_err(|_| ErrorKind::Link)?;
        q.push_back(message.to_vec());
        Ok(())
    }

    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        let next = self.rx.lock().ok()?.pop_front()?;
        self.current = next;
        Some(Ok(&self.current))
    }
}

/// What a controller did, for Zenoh.
#[derive(Debug)]
pub enum Out<D: Domain> {
    /// A task's outcome.
    Outcome {
        /// The controller.
        robot: usize,
        /// The task's ticket.
        ticket: Ticket,
        /// The task.
        task: D::Task,
        /// What became of it.
        outcome: Outcome,
        /// Why its latest command failed, if one did.
        why: Option<Reason>,
    },
    /// The engine triggered a command.
    Command {
        /// The controller.
        robot: usize,
        /// Its id.
        id: CommandId,
        /// The command.
        command: D::Command,
    },
    /// The engine cancelled a command.
    Cancel {
        /// The controller.
        robot: usize,
        /// Its id.
        id: CommandId,
    },
    /// The platform told the engine a command's status.
    Status {
        /// The controller.
        robot: usize,
        /// The command's id.
        id: CommandId,
        /// Its status.
        status: Status,
    },
    /// The platform told the engine a fact.
    Fact {
        /// The controller.
        robot: usize,
        /// The fact.
        fact: D::Fact,
    },
    /// A trace event of the engine, in the log's words.
    Trace {
        /// The controller.
        robot: usize,
        /// The event.
        line: String,
        /// The same event as the wire's live trace messages (`rae_core::wire::live`), each
        /// behind its length byte: what `rae-gateway live` rebuilds the trees from.
        live: Vec<u8>,
    },
}

/// The streams besides outcomes that a controller reports, each only while someone listens.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stream {
    /// `commands`.
    Commands = 0,
    /// `statuses`.
    Statuses = 1,
    /// `facts`.
    Facts = 2,
    /// `trace`.
    Trace = 3,
}

impl Stream {
    /// All of them, in order.
    pub const ALL: [Stream; 4] = [
        Stream::Commands,
        Stream::Statuses,
        Stream::Facts,
        Stream::Trace,
    ];

    /// The last part of its key expression.
    pub fn key(self) -> &'static str {
        match self {
            Stream::Commands => "commands",
            Stream::Statuses => "statuses",
            Stream::Facts => "facts",
            Stream::Trace => "trace",
        }
    }
}

/// For each controller and [`Stream`], whether someone listens (Zenoh's matching status): a
/// stream nobody reads is not even formatted.
pub struct Wants(Vec<[AtomicBool; 4]>);

impl Wants {
    /// Nothing wanted yet, for `robots` controllers.
    pub fn new(robots: usize) -> Self {
        Wants((0..robots).map(|_| Default::default()).collect())
    }

    /// Whether `stream` of `robot` is wanted.
    pub fn get(&self, robot: usize, stream: Stream) -> bool {
        self.0
            .get(robot)
            .is_some_and(|w| w[stream as usize].load(Ordering::Relaxed))
    }

    /// Says whether `stream` of `robot` is wanted.
    pub fn set(&self, robot: usize, stream: Stream, on: bool) {
        if let Some(w) = self.0.get(robot) {
            w[stream as usize].store(on, Ordering::Relaxed);
        }
    }
}

/// The engine's trace events as lines and as live trace messages, while they are wanted.
struct Lines<D: WireDomain> {
    on: bool,
    lines: Vec<(String, Vec<u8>)>,
    live: LiveTrace<D, 256>,
}

/// What a live trace sends, kept: each message behind its length byte.
#[derive(Default)]
struct Kept(Vec<u8>);

impl Transport for Kept {
    const MAX_MESSAGE: usize = rae_core::wire::transport::MAX_MESSAGE;

    fn send(&mut self, message: &[u8]) -> Result<(), ErrorKind> {
        self.0.push(message.len() as u8);
        self.0.extend_from_slice(message);
        Ok(())
    }

    fn receive(&mut self) -> Option<Result<&[u8], Dropped>> {
        None
    }
}

impl<D: WireDomain> Trace<D> for Lines<D> {
    fn record(&mut self, event: &Event<'_, D>) {
        if self.on {
            self.live.record(event);
            let mut kept = Kept::default();
            self.live.flush(&mut kept);
            self.lines.push((rae_host::render::describe(event), kept.0));
        }
    }

    fn tick(&mut self, now: u32) {
        Trace::<D>::tick(&mut self.live, now);
    }
}

/// An engine in process and the platform's end of its link, joined by [`Mem`].
pub struct Local<D: WireDomain, W> {
    engine: HostRae<D>,
    link: Link<D, Mem, 32>,
    trace: Lines<D>,
    end: Endpoint<D, Mem, Served<D, W>>,
}

impl<D: WireDomain, W: World<D>> Local<D, W> {
    /// An engine that knows the declared defaults, its platform serving `world` and telling it
    /// `known` once the session is open (as a board's platform does).
    pub fn new(world: W, known: &[D::Fact]) -> Self {
        let (engine_end, platform_end) = wire();
        let mut link = Link::new(engine_end);
        let _ = link.hello();
        let mut end = Endpoint::new(platform_end, Served::new(world, known));
        let _ = end.hello();
        Local {
            engine: HostRae::with_default_timeout(D::State::default(), COMMAND_TIMEOUT),
            link,
            trace: Lines {
                on: false,
                lines: Vec::new(),
                live: LiveTrace::new(Budget::UNLIMITED),
            },
            end,
        }
    }
}

/// A request to a controller's thread.
pub struct Task<D: Domain> {
    /// The controller, by index.
    pub robot: usize,
    /// The ticket.
    pub ticket: Ticket,
    /// The task.
    pub task: D::Task,
}

/// One controller as its thread keeps it.
struct Slot<D: Domain> {
    robot: usize,
    c: Box<dyn Controller<D>>,
    /// Tasks not yet handed to the engine, in arrival order.
    queue: VecDeque<(Ticket, D::Task)>,
    /// Tasks handed to the engine with no outcome yet.
    open: Vec<(Ticket, D::Task)>,
}

impl<D: Domain> Slot<D> {
    /// Whether the controller has work: a turn would move something on.
    fn busy(&mut self) -> bool {
        !self.queue.is_empty() || self.c.busy(!self.open.is_empty())
    }

    /// Hands the engine the queued tasks it has room for, none equal to an open one.
    fn hand(&mut self) {
        let mut k = 0;
        while self.open.len() < OPEN && k < self.queue.len() {
            if self.open.iter().any(|(_, t)| *t == self.queue[k].1) {
                k += 1;
                continue;
            }
            let Some((ticket, task)) = self.queue.remove(k) else {
                break;
            };
            self.c.give(task.clone());
            self.open.push((ticket, task));
        }
    }

    /// One turn of the controller; each outcome closes the ticket of its task (and, through
    /// [`Ends`], one of its controller's tasks not ended).
    fn turn(&mut self, wants: &Wants, out: &Ends<D>) {
        let robot = self.robot;
        self.hand();
        let open = &mut self.open;
        self.c
            .turn(robot, wants, &out.out, &mut |task, outcome, why| {
                if let Some(k) = open.iter().position(|(_, t)| *t == task) {
                    let (ticket, _) = open.remove(k);
                    let _ = out.send(Out::Outcome {
                        robot,
                        ticket,
                        task,
                        outcome,
                        why,
                    });
                }
            });
    }
}

/// A controller behind the gateway, whatever carries its link: an engine in process
/// ([`Local`]) or one reached over a serial line, TCP or a CAN bus (`crate::remote`). The
/// gateway's thread keeps its tickets (which task is open, which waits) and asks the
/// controller only to take a task, to say whether it has work, and to take a turn.
pub trait Controller<D: Domain>: Send {
    /// Hands the engine a new external task.
    fn give(&mut self, task: D::Task);
    /// Whether a turn would move something on, `open` saying whether a task of it is open.
    fn busy(&mut self, open: bool) -> bool;
    /// One turn: what `robot` did goes to `out` (each stream only while [`Wants`] says so),
    /// and each task's end to `ended`, once.
    fn turn(
        &mut self,
        robot: usize,
        wants: &Wants,
        out: &UnboundedSender<Out<D>>,
        ended: &mut dyn FnMut(D::Task, Outcome, Option<Reason>),
    );
}

impl<D, W> Controller<D> for Local<D, W>
where
    D: WireDomain,
    W: World<D> + Send,
    D::Task: Send,
    D::State: Send,
    D::Method: Send,
    D::Command: Send,
    D::Fact: Send,
{
    fn give(&mut self, task: D::Task) {
        self.end.platform().give(task);
    }

    fn busy(&mut self, open: bool) -> bool {
        open || self.end.peer() != Peer::Accepted
            || self.link.peer() != Peer::Accepted
            || !self.end.session().is_settled()
            || !self.link.session().is_settled()
            || self.end.platform().busy()
    }

    /// One tick of both ends and one engine step.
    fn turn(
        &mut self,
        robot: usize,
        wants: &Wants,
        out: &UnboundedSender<Out<D>>,
        ended: &mut dyn FnMut(D::Task, Outcome, Option<Reason>),
    ) {
        let c = self;
        if c.end.peer() == Peer::Accepted {
            let (statuses, facts) = (
                wants.get(robot, Stream::Statuses),
                wants.get(robot, Stream::Facts),
            );
            let _ = c.end.forward_with(|input| {
                let _ = match input {
                    Input::Status(id, status) if statuses => out.send(Out::Status {
                        robot,
                        id: *id,
                        status: *status,
                    }),
                    Input::Fact(fact) if facts => out.send(Out::Fact {
                        robot,
                        fact: fact.clone(),
                    }),
                    _ => Ok(()),
                };
            });
        }
        c.trace.on = wants.get(robot, Stream::Trace);
        c.link.pump();
        c.engine.step(&mut c.link, &mut c.trace);
        c.link.tick();
        for (line, live) in c.trace.lines.drain(..) {
            let _ = out.send(Out::Trace { robot, line, live });
        }
        let commands = wants.get(robot, Stream::Commands);
        while let Some(event) = c.end.receive() {
            match event {
                End::Outcome { task, outcome, why } => ended(task, outcome, why),
                End::Trigger { id, command } if commands => {
                    let _ = out.send(Out::Command { robot, id, command });
                }
                End::Cancel { id } if commands => {
                    let _ = out.send(Out::Cancel { robot, id });
                }
                _ => {}
            }
        }
        let _ = c.end.tick(2);
        c.end.platform().tick();
    }
}

/// How long an idle controller thread waits for a task before it looks again.
pub const IDLE: Duration = Duration::from_millis(20);

/// Why [`Fleet::give`] did not take a task.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Refused {
    /// The controller has as many tasks not ended (open or waiting) as its bound allows.
    Busy {
        /// Its tasks not ended: the bound.
        waiting: usize,
    },
    /// No such controller, or its thread has ended.
    Stopped,
}

/// The controllers' threads: where a task for a controller goes.
pub struct Fleet<D: Domain> {
    shards: Vec<mpsc::Sender<Task<D>>>,
    /// With no thread of their own: the controllers, turned by the bridge's loop
    /// ([`Fleet::turn`]).
    inline: Option<Mutex<Inline<D>>>,
    /// Each controller's tasks given and not ended (open or waiting), kept by its thread.
    pending: Arc<[AtomicUsize]>,
    /// The most a controller may have: [`OPEN`] and the waiting bound.
    limit: usize,
}

impl<D: Domain> Fleet<D> {
    /// Lets at most `queue` tasks wait for each controller beyond its open ones (by default
    /// [`QUEUE`]).
    #[must_use]
    pub fn with_queue(mut self, queue: usize) -> Self {
        self.limit = OPEN.saturating_add(queue);
        self
    }

    /// Gives `task` to its controller, or refuses it: [`Refused::Busy`] when the controller
    /// has its bound of tasks not ended, [`Refused::Stopped`] when its thread has ended.
    pub fn give(&self, task: Task<D>) -> Result<(), Refused> {
        let pending = self.pending.get(task.robot).ok_or(Refused::Stopped)?;
        // Only the bridge's one loop gives, so the count read here only falls before the add.
        let waiting = pending.load(Ordering::Acquire);
        if waiting >= self.limit {
            return Err(Refused::Busy { waiting });
        }
        pending.fetch_add(1, Ordering::AcqRel);
        if let Some(inline) = &self.inline {
            let mut i = inline.lock().unwrap_or_else(|e| e.into_inner());
            if let Some(slot) = i.slots.get_mut(task.robot) {
                slot.queue.push_back((task.ticket, task.task));
                return Ok(());
            }
            pending.fetch_sub(1, Ordering::AcqRel);
            return Err(Refused::Stopped);
        }
        let shard = task.robot % self.shards.len().max(1);
        if self.shards.get(shard).is_some_and(|s| s.send(task).is_ok()) {
            Ok(())
        } else {
            pending.fetch_sub(1, Ordering::AcqRel);
            Err(Refused::Stopped)
        }
    }
}

/// The controllers a [`Fleet`] with no thread keeps, for its [`Fleet::turn`].
struct Inline<D: Domain> {
    slots: Vec<Slot<D>>,
    wants: Arc<Wants>,
    ends: Ends<D>,
}

impl<D: Domain> Fleet<D> {
    /// Whether its controllers are turned by the caller's [`Fleet::turn`], not by threads.
    pub fn is_inline(&self) -> bool {
        self.inline.is_some()
    }

    /// With no thread of its own ([`spawn`] with `threads` 0): turns each controller that has
    /// work once, and says whether any had (so is likely to have more). A fleet with threads
    /// turns its own: nothing to do, `false`.
    pub fn turn(&self) -> bool {
        let Some(inline) = &self.inline else {
            return false;
        };
        let mut i = inline.lock().unwrap_or_else(|e| e.into_inner());
        let Inline { slots, wants, ends } = &mut *i;
        let mut any = false;
        for slot in slots.iter_mut() {
            if slot.busy() {
                slot.turn(wants, ends);
                any = true;
            }
        }
        any
    }
}

/// Starts `threads` threads turning `controllers` (controller `k` on thread `k % threads`),
/// reporting to `out`; each ends once the [`Fleet`] is dropped and its controllers are idle.
/// With `threads` 0 it starts none: whoever gives the tasks turns the controllers too
/// ([`Fleet::turn`]), so a task that ends at once crosses no thread.
pub fn spawn<D>(
    controllers: Vec<Box<dyn Controller<D>>>,
    threads: usize,
    wants: Arc<Wants>,
    out: UnboundedSender<Out<D>>,
) -> Fleet<D>
where
    D: Domain + 'static,
    D::Task: Send,
    D::Fact: Send,
    D::Command: Send,
{
    if threads == 0 {
        let slots: Vec<Slot<D>> = controllers
            .into_iter()
            .enumerate()
            .map(|(robot, c)| Slot {
                robot,
                c,
                queue: VecDeque::new(),
                open: Vec::new(),
            })
            .collect();
        let pending: Arc<[AtomicUsize]> = slots.iter().map(|_| AtomicUsize::new(0)).collect();
        let ends = Ends {
            out,
            pending: pending.clone(),
        };
        return Fleet {
            shards: Vec::new(),
            inline: Some(Mutex::new(Inline { slots, wants, ends })),
            pending,
            limit: OPEN + QUEUE,
        };
    }
    let mut groups: Vec<Vec<Slot<D>>> = (0..threads).map(|_| Vec::new()).collect();
    for (robot, c) in controllers.into_iter().enumerate() {
        groups[robot % threads].push(Slot {
            robot,
            c,
            queue: VecDeque::new(),
            open: Vec::new(),
        });
    }
    let pending: Arc<[AtomicUsize]> = groups
        .iter()
        .flatten()
        .map(|_| AtomicUsize::new(0))
        .collect();
    let mut shards = Vec::new();
    for (k, mut slots) in groups.into_iter().enumerate() {
        let (tx, rx) = mpsc::channel::<Task<D>>();
        shards.push(tx);
        let (wants, out, pending) = (wants.clone(), out.clone(), pending.clone());
        let ends = Ends { out, pending };
        std::thread::Builder::new()
            .name(format!("controllers-{k}"))
            .spawn(move || run(&mut slots, threads, &rx, &wants, &ends))
            .expect("a thread for the controllers");
    }
    Fleet {
        shards,
        inline: None,
        pending,
        limit: OPEN + QUEUE,
    }
}

/// Where a controller thread reports, and the counts of tasks not ended it keeps.
struct Ends<D: Domain> {
    out: UnboundedSender<Out<D>>,
    pending: Arc<[AtomicUsize]>,
}

impl<D: Domain> Ends<D> {
    /// Reports `o`; an outcome ends one of its controller's tasks.
    fn send(&self, o: Out<D>) -> Result<(), ()> {
        if let Out::Outcome { robot, .. } = o {
            if let Some(p) = self.pending.get(robot) {
                p.fetch_sub(1, Ordering::AcqRel);
            }
        }
        self.out.send(o).map_err(|_| ())
    }
}

/// A controller thread's loop: take the tasks that came, turn every busy controller, and wait
/// for a task while none is busy.
fn run<D: Domain>(
    slots: &mut [Slot<D>],
    threads: usize,
    rx: &mpsc::Receiver<Task<D>>,
    wants: &Wants,
    out: &Ends<D>,
) {
    let mut gone = false;
    loop {
        let busy = slots.iter_mut().any(|s| s.busy());
        if !busy {
            if gone {
                return;
            }
            match rx.recv_timeout(IDLE) {
                Ok(t) => take(slots, threads, t),
                Err(RecvTimeoutError::Timeout) => continue,
                Err(RecvTimeoutError::Disconnected) => return,
            }
        }
        loop {
            match rx.try_recv() {
                Ok(t) => take(slots, threads, t),
                Err(mpsc::TryRecvError::Empty) => break,
                Err(mpsc::TryRecvError::Disconnected) => {
                    gone = true;
                    break;
                }
            }
        }
        for slot in slots.iter_mut() {
            if slot.busy() {
                slot.turn(wants, out);
            }
        }
    }
}

/// Queues task `t` on its controller (the `robot / threads`-th of this thread's).
fn take<D: Domain>(slots: &mut [Slot<D>], threads: usize, t: Task<D>) {
    if let Some(slot) = slots.get_mut(t.robot / threads) {
        slot.queue.push_back((t.ticket, t.task));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use domains::fetch::sim::SCENARIOS;
    use domains::fetch::Domain as Fetch;
    use rae_host::scenario::file::Lexicon;

    /// `n` fetch engines in process, each in the world of scenario `known-position`.
    fn known_position(n: usize) -> Vec<Box<dyn Controller<Fetch>>> {
        let s = SCENARIOS
            .iter()
            .find(|s| s.name == "known-position")
            .expect("fetch has the scenario");
        (0..n)
            .map(|_| Box::new(Local::new(s.world(), s.known)) as _)
            .collect()
    }

    #[test]
    fn four_controllers_give_each_task_exactly_one_outcome() {
        let controllers = known_position(4);
        let (tx, mut rx) = tokio::sync::mpsc::unbounded_channel();
        let wants = Arc::new(Wants::new(4));
        wants.set(1, Stream::Commands, true);
        let fleet = spawn::<Fetch>(controllers, 2, wants, tx);
        let lexicon = Lexicon::<Fetch>::new();
        let tasks = ["fetch(r1, c1)", "fetch(r1, c2)", "fetch(r1, c3)"];
        let mut ticket = 0;
        for robot in 0..4 {
            for t in tasks {
                let task = lexicon.task("fetch", t).unwrap();
                assert!(fleet
                    .give(Task {
                        robot,
                        ticket,
                        task
                    })
                    .is_ok());
                ticket += 1;
            }
        }
        drop(fleet);
        let mut seen = vec![0u32; ticket as usize];
        let mut commands = [0u32; 4];
        while let Some(o) = rx.blocking_recv() {
            match o {
                Out::Outcome { robot, ticket, .. } => {
                    assert_eq!(ticket as usize / tasks.len(), robot);
                    seen[ticket as usize] += 1;
                }
                Out::Command { robot, .. } => commands[robot] += 1,
                _ => {}
            }
        }
        assert!(
            seen.iter().all(|&n| n == 1),
            "outcomes per ticket: {seen:?}"
        );
        // Commands only of the controller whose commands are wanted.
        assert!(commands[1] > 0 && commands[0] + commands[2] + commands[3] == 0);
    }

    #[test]
    fn controllers_with_no_thread_are_turned_by_the_caller_and_end_each_task_once() {
        let (tx, mut rx) = tokio::sync::mpsc::unbounded_channel();
        let fleet = spawn::<Fetch>(known_position(3), 0, Arc::new(Wants::new(3)), tx);
        assert!(fleet.is_inline());
        let lexicon = Lexicon::<Fetch>::new();
        let tasks = ["fetch(r1, c1)", "fetch(r1, c2)", "fetch(r1, c3)"];
        for ticket in 0..9 {
            let task = lexicon.task("fetch", tasks[ticket as usize % 3]).unwrap();
            let robot = ticket as usize / 3;
            assert!(fleet
                .give(Task {
                    robot,
                    ticket,
                    task
                })
                .is_ok());
        }
        // Nothing moves until the caller turns them.
        assert!(rx.try_recv().is_err());
        let mut seen = [0u32; 9];
        let mut turns = 0;
        while fleet.turn() && turns < 100_000 {
            turns += 1;
            while let Ok(o) = rx.try_recv() {
                if let Out::Outcome { robot, ticket, .. } = o {
                    assert_eq!(ticket as usize / 3, robot);
                    seen[ticket as usize] += 1;
                }
            }
        }
        assert!(seen.iter().all(|&n| n == 1), "{seen:?} after {turns} turns");
    }

    #[test]
    fn a_flooded_controller_refuses_past_its_bound_and_ends_every_task_it_took_once() {
        let controllers = known_position(2);
        let (tx, mut rx) = tokio::sync::mpsc::unbounded_channel();
        let fleet = spawn(controllers, 1, Arc::new(Wants::new(2)), tx).with_queue(8);
        let lexicon = Lexicon::<Fetch>::new();
        let tasks = ["fetch(r1, c1)", "fetch(r1, c2)", "fetch(r1, c3)"];
        let (mut taken, mut busy) = (Vec::new(), 0);
        for ticket in 0..300 {
            let task = lexicon.task("fetch", tasks[ticket as usize % 3]).unwrap();
            match fleet.give(Task {
                robot: 1,
                ticket,
                task,
            }) {
                Ok(()) => taken.push(ticket),
                Err(Refused::Busy { waiting }) => {
                    assert_eq!(waiting, OPEN + 8);
                    busy += 1;
                }
                Err(Refused::Stopped) => panic!("the controller stopped"),
            }
        }
        drop(fleet);
        let mut seen = std::collections::HashMap::new();
        while let Some(o) = rx.blocking_recv() {
            if let Out::Outcome { robot, ticket, .. } = o {
                assert_eq!(robot, 1);
                *seen.entry(ticket).or_insert(0u32) += 1;
            }
        }
        // 300 given at once to a controller that ends a task in a few turns: most refused.
        assert!(busy > 0 && taken.len() >= OPEN + 8, "{busy} busy");
        assert_eq!(taken.len() + busy, 300);
        assert_eq!(seen.len(), taken.len(), "an outcome for each task taken");
        assert!(taken.iter().all(|t| seen.get(t) == Some(&1)), "{seen:?}");
    }
}
