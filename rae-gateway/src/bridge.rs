//! The Zenoh side: one session, and for each controller (a robot) the key expressions
//!
//! | key | what | how |
//! | --- | --- | --- |
//! | `rae/<robot>/tasks` | a task in | a query (its reply is the outcome) or a put |
//! | `rae/<robot>/outcomes` | every task's outcome, once | put by the gateway |
//! | `rae/<robot>/commands` | the engine's triggers and cancellations | put, while someone listens |
//! | `rae/<robot>/statuses` | commands' statuses | put, while someone listens |
//! | `rae/<robot>/facts` | facts told the engine | put, while someone listens |
//! | `rae/<robot>/trace` | the engine's trace, in the log's words | put, while someone listens |
//!
//! in the encoding of [`crate::json`]. A task that cannot be read, or names no robot of the
//! gateway, is answered with an error reply (a query) or dropped and counted (a put), and
//! reaches no controller. A task for a robot that has as many tasks open and waiting as the
//! gateway lets wait is refused with the outcome `busy` (on `outcomes`, and as a query's reply),
//! and reaches no controller either. The [`Ledger`] keeps every task taken until it ends (in a
//! journal, with `--journal`), so a task sent again with its id is not run twice.
//!
//! **Nobody who stops reading holds the bridge back.** The loop that takes tasks and
//! outcomes never waits on Zenoh's sending: outcomes and the streams are put by a task of each
//! their own (`Putter`, a thread), each behind a bounded queue, and each reply by a task of its own. An
//! outcome waits for room on every link that follows it (Zenoh's blocking congestion control:
//! never dropped while a follower is slow), so a follower that stops reading delays the
//! outcomes' publishing, up to Zenoh's `wait_before_close` (5 s) after which Zenoh closes its
//! link, but not the tasks, the replies or the other robots' engines; past [`OUTBOX`] outcomes
//! waiting, one more is not published and is counted (it is in the ledger: asked for by its
//! id, it is answered). The streams are lossy anyway (Zenoh's default, dropping): past
//! [`STREAMS`] samples waiting, one more is dropped and counted.

use crate::fleet::{Fleet, Out, Refused, Stream, Task, Ticket, Wants};
use crate::json;
use crate::ledger::{Known, Ledger, Pending};
use rae_core::wire::WireDomain;
use rae_host::scenario::file::Lexicon;
use serde_json::Value;
use std::collections::HashMap;
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tokio::sync::mpsc::UnboundedReceiver;
use zenoh::handlers::FifoChannelHandler;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::query::{Query, Queryable};
use zenoh::sample::Sample;
use zenoh::Session;

/// The first part of every key expression.
pub const ROOT: &str = "rae";

/// The most outcomes waiting to be published (as many as the ledger keeps ended, so each
/// one not published can still be asked for by its id).
pub const OUTBOX: usize = crate::ledger::KEPT;

/// The most stream samples (commands, statuses, facts, trace) waiting to be published.
pub const STREAMS: usize = 4096;

/// How long the bridge, stopping, waits for what it has yet to publish.
const FLUSH: Duration = Duration::from_secs(6);

/// A sample for one publisher.
struct Put {
    to: Arc<Publisher<'static>>,
    payload: String,
    attachment: Option<Vec<u8>>,
}

/// A thread that puts what it is given, in order, behind a queue of a bound; what finds the
/// queue full is not put, and counted. A thread, not a task: Zenoh's put waits for room on a
/// congested link by blocking the thread it runs on, which on the runtime's workers would stop
/// the bridge's loop and the replies with it (measured: `tests/stall.rs`).
struct Putter {
    tx: Option<std::sync::mpsc::SyncSender<Put>>,
    thread: Option<std::thread::JoinHandle<()>>,
    dropped: u64,
}

impl Putter {
    fn spawn(name: &str, bound: usize) -> Self {
        use zenoh::Wait as _;
        let (tx, rx) = std::sync::mpsc::sync_channel::<Put>(bound);
        let thread = std::thread::Builder::new()
            .name(name.into())
            .spawn(move || {
                while let Ok(p) = rx.recv() {
                    let put = p.to.put(p.payload);
                    let _ = match p.attachment {
                        Some(a) => put.attachment(a).wait(),
                        None => put.wait(),
                    };
                }
            })
            .expect("a thread for the bridge's publishers");
        Putter {
            tx: Some(tx),
            thread: Some(thread),
            dropped: 0,
        }
    }

    fn put(&mut self, to: &Arc<Publisher<'static>>, payload: String, attachment: Option<Vec<u8>>) {
        let p = Put {
            to: to.clone(),
            payload,
            attachment,
        };
        if self.tx.as_ref().is_none_or(|tx| tx.try_send(p).is_err()) {
            self.dropped += 1;
        }
    }

    /// Puts what waits, for at most `wait`.
    async fn close(&mut self, wait: Duration) {
        self.tx = None;
        let deadline = tokio::time::Instant::now() + wait;
        while self.thread.as_ref().is_some_and(|t| !t.is_finished())
            && tokio::time::Instant::now() < deadline
        {
            tokio::time::sleep(Duration::from_millis(5)).await;
        }
        if let Some(t) = self.thread.take().filter(|t| t.is_finished()) {
            let _ = t.join();
        }
    }
}

/// What the bridge counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Tasks taken (queries and puts) and given to a controller.
    pub tasks: u64,
    /// Outcomes published.
    pub outcomes: u64,
    /// Tasks refused: unreadable, for no robot of this gateway, or for a busy one.
    pub refused: u64,
    /// Of those, refused because the robot was busy.
    pub busy: u64,
    /// Outcomes not published: [`OUTBOX`] were waiting (a follower stopped reading). Each is
    /// in the ledger, and its query, if it came as one, was answered.
    pub unpublished: u64,
    /// Stream samples dropped: [`STREAMS`] were waiting.
    pub dropped: u64,
}

/// A robot's publishers, one per key expression it writes.
struct Robot {
    name: String,
    outcomes: Arc<Publisher<'static>>,
    /// Whether anyone follows its outcomes (Zenoh's matching status): if not, an outcome is
    /// not handed to the publishing thread, a wake-up and a put to no one saved per task (it
    /// is in the ledger all the same, and its query answered).
    followed: Arc<std::sync::atomic::AtomicBool>,
    streams: Vec<Arc<Publisher<'static>>>,
}

/// A task taken, waiting for its outcome.
struct Waiting {
    /// The queries to answer: the one it came as, and any that sent it again by its id.
    queries: Vec<Query>,
    /// The client's id for it.
    id: Value,
}

/// What became of a task sent that was read and is not refused outright.
enum Taken {
    /// Given to its controller, or joined to its open twin (same robot and id).
    Given,
    /// Refused as `busy`: this is its one outcome, published and replied.
    Busy(Value, Option<Query>),
    /// Sent again after it ended: its recorded outcome, replied (a query) or published again
    /// (a put).
    Ended(Value, Option<Query>),
}

/// The bridge between `session` and the controllers: robots `names` (controller `k` is
/// `names[k]`), tasks read with `lexicon` in the words of domain `domain`.
pub struct Bridge<D: WireDomain> {
    /// Kept open: the session closes with its last handle.
    _session: Session,
    queries: Queryable<FifoChannelHandler<Query>>,
    puts: Subscriber<FifoChannelHandler<Sample>>,
    core: Core<D>,
}

/// The bridge's state apart from what it listens on.
struct Core<D: WireDomain> {
    domain: &'static str,
    lexicon: Lexicon<D>,
    robots: Vec<Robot>,
    index: HashMap<String, usize>,
    waiting: HashMap<Ticket, Waiting>,
    next: Ticket,
    counts: Counts,
    ledger: Ledger,
    /// Whether replies go out express (not batched).
    express: bool,
    /// The robots whose platform is on another machine: their statuses and facts are its.
    outside: Vec<usize>,
    /// What puts the outcomes, and the streams.
    outbox: Putter,
    streams: Putter,
    /// Replies and outcomes that follow from journal records not yet on the disk: they go
    /// out at [`Core::settle`], after [`Ledger::sync`].
    held: Vec<Held>,
}

/// Something held until the journal's records are on the disk.
enum Held {
    /// A reply to a query.
    Reply(Query, String),
    /// An outcome for robot `.0`'s followers.
    Outcome(usize, String),
}

/// The most tasks, or outcomes, a round of the bridge's loop takes together when it has a
/// journal: their records put on the disk by one `fdatasync`.
const ROUND: usize = 64;

/// A Zenoh failure as a string.
fn z(e: zenoh::Error) -> String {
    e.to_string()
}

impl<D: WireDomain> Bridge<D> {
    /// Declares every robot's publishers on `session` and the tasks' queryable and subscriber,
    /// and keeps `wants` up to date with who
    /// listens to each stream.
    pub async fn new(
        session: Session,
        domain: &'static str,
        names: &[String],
        wants: Arc<Wants>,
    ) -> Result<Self, String> {
        let mut robots = Vec::new();
        for (k, name) in names.iter().enumerate() {
            // Never dropped when the link is congested (Zenoh's default for a put): it waits.
            let outcomes = session
                .declare_publisher(format!("{ROOT}/{name}/outcomes"))
                .congestion_control(zenoh::qos::CongestionControl::Block)
                .await
                .map_err(z)?;
            let mut streams = Vec::new();
            for s in Stream::ALL {
                let p = session
                    .declare_publisher(format!("{ROOT}/{name}/{}", s.key()))
                    .await
                    .map_err(z)?;
                let w = wants.clone();
                p.matching_listener()
                    .callback(move |m| w.set(k, s, m.matching()))
                    .background()
                    .await
                    .map_err(z)?;
                streams.push(Arc::new(p));
            }
            let followed = Arc::new(std::sync::atomic::AtomicBool::new(false));
            let f = followed.clone();
            outcomes
                .matching_listener()
                .callback(move |m| f.store(m.matching(), Ordering::Relaxed))
                .background()
                .await
                .map_err(z)?;
            // Those who followed before the listener was declared.
            let now = outcomes.matching_status().await.map_err(z)?.matching();
            followed.fetch_or(now, Ordering::Relaxed);
            robots.push(Robot {
                name: name.clone(),
                outcomes: Arc::new(outcomes),
                followed,
                streams,
            });
        }
        let index = names.iter().cloned().zip(0..).collect();
        // Declared before the gateway says it serves: a task sent then finds them.
        let tasks = format!("{ROOT}/*/tasks");
        let queries = session.declare_queryable(&tasks).await.map_err(z)?;
        let puts = session.declare_subscriber(&tasks).await.map_err(z)?;
        Ok(Bridge {
            _session: session,
            queries,
            puts,
            core: Core {
                domain,
                lexicon: Lexicon::new(),
                robots,
                index,
                waiting: HashMap::new(),
                next: 0,
                counts: Counts::default(),
                ledger: Ledger::in_memory(),
                express: false,
                outside: Vec::new(),
                outbox: Putter::spawn("outcomes", OUTBOX),
                streams: Putter::spawn("streams", STREAMS),
                held: Vec::new(),
            },
        })
    }

    /// Keeps its tasks in `ledger` from now on, and gives the controllers again the tasks
    /// `pending` that a gateway before this one took and did not end (under their tickets:
    /// their outcomes are published as any other's). Before [`Bridge::serve`].
    ///
    /// It first waits, at most `wait`, for someone to follow the outcomes of each robot
    /// concerned: clients reconnect after a restart in their own time, and an outcome published
    /// before they follow again would reach them only when they ask for it by its id.
    pub async fn replay(
        &mut self,
        ledger: Ledger,
        pending: Vec<Pending>,
        fleet: &Fleet<D>,
        wait: std::time::Duration,
    ) {
        let deadline = std::time::Instant::now() + wait;
        while !pending.is_empty() && std::time::Instant::now() < deadline {
            let mut followed = true;
            for p in &pending {
                let r = self
                    .core
                    .index
                    .get(&p.robot)
                    .and_then(|&k| self.core.robots.get(k));
                if let Some(r) = r {
                    followed &= r
                        .outcomes
                        .matching_status()
                        .await
                        .is_ok_and(|m| m.matching());
                }
            }
            if followed {
                break;
            }
            tokio::time::sleep(std::time::Duration::from_millis(50)).await;
        }
        let core = &mut self.core;
        core.next = core.next.max(ledger.next_ticket());
        core.ledger = ledger;
        for p in pending {
            let task = core
                .index
                .get(&p.robot)
                .copied()
                .ok_or_else(|| format!("no robot `{}` here", p.robot));
            let task = task.and_then(|k| Ok((k, core.lexicon.task(core.domain, &p.task)?)));
            let given = task.and_then(|(robot, task)| {
                fleet
                    .give(Task {
                        robot,
                        ticket: p.ticket,
                        task,
                    })
                    .map_err(|r| format!("{r:?}"))
            });
            match given {
                Ok(()) => {
                    core.counts.tasks += 1;
                    let w = Waiting {
                        queries: Vec::new(),
                        id: p.id,
                    };
                    core.waiting.insert(p.ticket, w);
                }
                // Ended for good, so that it is not tried at every start.
                Err(why) => {
                    eprintln!("rae-gateway: journal task {} `{}`: {why}", p.ticket, p.task);
                    let o = serde_json::json!({ "robot": p.robot, "error": why });
                    core.ledger.ended(p.ticket, &p.robot, &p.id, &o);
                }
            }
        }
    }

    /// Sends replies express (Zenoh's QoS: each at once, never held for a batch), or not.
    pub fn set_express(&mut self, express: bool) {
        self.core.express = express;
    }

    /// Takes robot `robot`'s statuses and facts from a platform on another machine, which puts
    /// them on `rae/<robot>/statuses` and `rae/<robot>/facts`, into `inbox` for its engine;
    /// the gateway then publishes none of its own there (`crate::platform`).
    pub async fn outside(
        &mut self,
        robot: usize,
        inbox: crate::platform::Inbox<D>,
    ) -> Result<(), String>
    where
        D::Task: Send,
        D::Command: Send,
        D::Fact: Send,
    {
        let name = self
            .core
            .robots
            .get(robot)
            .ok_or("no such robot")?
            .name
            .clone();
        self.core.outside.push(robot);
        let domain = self.core.domain;
        for stream in ["statuses", "facts"] {
            let lexicon = Mutex::new(Lexicon::<D>::new());
            let (inbox, who) = (inbox.clone(), name.clone());
            self._session
                .declare_subscriber(format!("{ROOT}/{name}/{stream}"))
                .callback(move |sample| {
                    let Ok(lexicon) = lexicon.lock() else { return };
                    let bytes = sample.payload().to_bytes();
                    match crate::platform::take(&lexicon, domain, stream, &bytes) {
                        Ok(input) => {
                            if let Ok(mut q) = inbox.lock() {
                                q.push_back(input);
                            }
                        }
                        Err(why) => eprintln!("gateway: {who}'s {stream}: {why}"),
                    }
                })
                // Its own puts on these keys (none for such a robot) are not an input.
                .allowed_origin(zenoh::sample::Locality::Remote)
                .background()
                .await
                .map_err(z)?;
        }
        Ok(())
    }

    /// What was counted so far.
    pub fn counts(&self) -> Counts {
        Counts {
            unpublished: self.core.outbox.dropped,
            dropped: self.core.streams.dropped,
            ..self.core.counts
        }
    }

    /// Publishes what waits to be, giving it a few seconds: before the gateway stops.
    pub async fn flush(&mut self) {
        self.core.settle();
        self.core.outbox.close(FLUSH).await;
        self.core.streams.close(FLUSH).await;
    }

    /// Serves tasks to `fleet` and publishes what comes from `out`, until `out` closes.
    /// A fleet with no threads ([`Fleet::turn`]) is turned here, between the tasks and
    /// outcomes: while a controller has work, once a round; while none has, every
    /// [`crate::fleet::IDLE`] (a controller over a link gets work from its own thread).
    ///
    /// With a journal, a round takes what else is ready of the same kind (up to `ROUND`, 64,
    /// tasks or outcomes), then puts the round's records on the disk at once before its
    /// replies and outcomes go out (`Core::settle`).
    pub async fn serve(&mut self, fleet: &Fleet<D>, out: &mut UnboundedReceiver<Out<D>>) {
        let inline = fleet.is_inline();
        loop {
            self.core.settle();
            let busy = fleet.turn();
            let more = if self.core.ledger.is_journaled() {
                ROUND
            } else {
                0
            };
            tokio::select! {
                () = std::future::ready(()), if busy => {}
                () = tokio::time::sleep(crate::fleet::IDLE), if inline && !busy => {}
                q = self.queries.recv_async() => match q {
                    Ok(q) => {
                        self.core.query(q, fleet).await;
                        for _ in 0..more {
                            let Ok(Some(q)) = self.queries.try_recv() else { break };
                            self.core.query(q, fleet).await;
                        }
                    }
                    Err(_) => return,
                },
                s = self.puts.recv_async() => match s {
                    Ok(s) => {
                        let robot = robot_of(s.key_expr().as_str()).map(str::to_string);
                        let bytes = s.payload().to_bytes();
                        self.core.task(robot.as_deref(), &bytes, None, fleet).await;
                    }
                    Err(_) => return,
                },
                o = out.recv() => match o {
                    Some(o) => {
                        self.core.publish(o).await;
                        for _ in 0..more {
                            let Ok(o) = out.try_recv() else { break };
                            self.core.publish(o).await;
                        }
                    }
                    None => {
                        self.core.settle();
                        return;
                    }
                },
            }
        }
    }
}

impl<D: WireDomain> Core<D> {
    /// Puts the journal's records on the disk, then sends what was held for them.
    fn settle(&mut self) {
        if self.held.is_empty() {
            return;
        }
        self.ledger.sync();
        for h in std::mem::take(&mut self.held) {
            match h {
                Held::Reply(q, text) => reply(q, text, self.express),
                Held::Outcome(k, text) => {
                    if let Some(r) = self.robots.get(k) {
                        if r.followed.load(Ordering::Relaxed) {
                            self.outbox.put(&r.outcomes, text, None);
                        }
                    }
                }
            }
        }
    }

    /// A task that came as a query.
    async fn query(&mut self, q: Query, fleet: &Fleet<D>) {
        let robot = robot_of(q.key_expr().as_str()).map(str::to_string);
        let bytes = q
            .payload()
            .map(|p| p.to_bytes().into_owned())
            .unwrap_or_default();
        self.task(robot.as_deref(), &bytes, Some(q), fleet).await;
    }

    /// A task that came as a query (`query`) or a put: given to its controller, or refused
    /// (an error reply to a query, counted for a put), or answered at once (`busy`, or sent
    /// again after it ended).
    async fn task(
        &mut self,
        robot: Option<&str>,
        bytes: &[u8],
        query: Option<Query>,
        fleet: &Fleet<D>,
    ) {
        let (value, query, publish) = match self.take(robot, bytes, query, fleet) {
            Ok(Taken::Given) => return,
            Ok(Taken::Busy(v, q)) => (v, q, true),
            Ok(Taken::Ended(v, q)) => {
                let put = q.is_none();
                (v, q, put)
            }
            Err((why, q)) => {
                self.counts.refused += 1;
                if let Some(q) = q {
                    let why = serde_json::json!({ "error": why }).to_string();
                    tokio::spawn(async move {
                        let _ = q.reply_err(why).await;
                    });
                }
                return;
            }
        };
        let text = value.to_string();
        if let Some(q) = query {
            self.held.push(Held::Reply(q, text.clone()));
        }
        let r = robot.and_then(|r| self.index.get(r)).copied();
        if let Some(k) = r.filter(|_| publish) {
            self.held.push(Held::Outcome(k, text));
        }
    }

    /// Reads a task for `robot` and gives it to its controller, keeping `query` to answer.
    // The query goes back with the refusal, to be answered with it: an error that is large.
    #[allow(clippy::result_large_err)]
    fn take(
        &mut self,
        robot: Option<&str>,
        bytes: &[u8],
        query: Option<Query>,
        fleet: &Fleet<D>,
    ) -> Result<Taken, (String, Option<Query>)> {
        let (Some(name), Some(&k)) = (robot, robot.and_then(|r| self.index.get(r))) else {
            let why = format!("no robot `{}` here", robot.unwrap_or(""));
            return Err((why, query));
        };
        let asked = match json::read_task(&self.lexicon, self.domain, bytes) {
            Ok(a) => a,
            Err(why) => return Err((why, query)),
        };
        // Sent before with the same id: not run twice.
        match self.ledger.known(name, &asked.id) {
            Some(Known::Open(t)) => {
                if let Some(w) = self.waiting.get_mut(t) {
                    w.queries.extend(query);
                }
                return Ok(Taken::Given);
            }
            Some(Known::Ended(v)) => return Ok(Taken::Ended(v.clone(), query)),
            None => {}
        }
        let ticket = self.next;
        let busy = |waiting| json::busy::<D>(name, &asked.task, waiting, &asked.id);
        match fleet.give(Task {
            robot: k,
            ticket,
            task: asked.task.clone(),
        }) {
            Ok(()) => {}
            Err(Refused::Busy { waiting }) => {
                self.counts.refused += 1;
                self.counts.busy += 1;
                return Ok(Taken::Busy(busy(waiting), query));
            }
            Err(Refused::Stopped) => {
                return Err(("the controllers have stopped".into(), query));
            }
        }
        self.next += 1;
        self.counts.tasks += 1;
        // Journaled before the loop reads anything more, so before its outcome can come.
        self.ledger.taken(ticket, name, &asked.task, &asked.id);
        self.waiting.insert(
            ticket,
            Waiting {
                queries: query.into_iter().collect(),
                id: asked.id,
            },
        );
        Ok(Taken::Given)
    }

    /// Publishes what a controller did; an outcome answers its query too.
    async fn publish(&mut self, o: Out<D>) {
        let (robot, stream, value) = match o {
            Out::Outcome {
                robot,
                ticket,
                task,
                outcome,
                why,
            } => {
                let Some(r) = self.robots.get(robot) else {
                    return;
                };
                let w = self.waiting.remove(&ticket);
                let id = w.as_ref().map_or(Value::Null, |w| w.id.clone());
                let value = json::outcome::<D>(&r.name, &task, outcome, why, &id);
                // Journaled before it goes out: once ended, never run again.
                self.ledger.ended(ticket, &r.name, &id, &value);
                let text = value.to_string();
                self.counts.outcomes += 1;
                for q in w.map(|w| w.queries).unwrap_or_default() {
                    self.held.push(Held::Reply(q, text.clone()));
                }
                self.held.push(Held::Outcome(robot, text));
                return;
            }
            Out::Command { robot, id, command } => {
                (robot, Stream::Commands, json::command::<D>(id.0, &command))
            }
            Out::Cancel { robot, id } => (robot, Stream::Commands, json::cancel(id.0)),
            Out::Status { robot, .. } | Out::Fact { robot, .. }
                if self.outside.contains(&robot) =>
            {
                return;
            }
            Out::Status { robot, id, status } => {
                (robot, Stream::Statuses, json::status(id.0, status))
            }
            Out::Fact { robot, fact } => (robot, Stream::Facts, json::fact::<D>(&fact)),
            Out::Trace { robot, line, live } => {
                // The live trace's messages ride as the sample's attachment: a client that
                // reads the line alone sees only the line.
                if let Some(p) = self
                    .robots
                    .get(robot)
                    .and_then(|r| r.streams.get(Stream::Trace as usize))
                {
                    self.streams
                        .put(p, Value::String(line).to_string(), Some(live));
                }
                return;
            }
        };
        if let Some(p) = self
            .robots
            .get(robot)
            .and_then(|r| r.streams.get(stream as usize))
        {
            self.streams.put(p, value.to_string(), None);
        }
    }
}

/// Answers `q` with `text` on a task of its own: a querier that stops reading holds up only
/// its own reply (a reply waits for room on its link, as its query's congestion control says).
fn reply(q: Query, text: String, express: bool) {
    tokio::spawn(async move {
        let key = q.key_expr().clone();
        let _ = q.reply(key, text).express(express).await;
    });
}

/// The robot a key expression `rae/<robot>/...` names.
pub fn robot_of(key: &str) -> Option<&str> {
    let mut parts = key.split('/');
    (parts.next() == Some(ROOT)).then_some(())?;
    parts.next().filter(|r| !r.is_empty())
}
