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
//! reaches no controller.

use crate::fleet::{Fleet, Out, Stream, Task, Ticket, Wants};
use crate::json;
use rae_core::wire::WireDomain;
use rae_host::scenario::file::Lexicon;
use serde_json::Value;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use tokio::sync::mpsc::UnboundedReceiver;
use zenoh::handlers::FifoChannelHandler;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::query::{Query, Queryable};
use zenoh::sample::Sample;
use zenoh::Session;

/// The first part of every key expression.
pub const ROOT: &str = "rae";

/// What the bridge counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Tasks taken (queries and puts) and given to a controller.
    pub tasks: u64,
    /// Outcomes published.
    pub outcomes: u64,
    /// Tasks refused: unreadable, or for no robot of this gateway.
    pub refused: u64,
}

/// A robot's publishers, one per key expression it writes.
struct Robot {
    name: String,
    outcomes: Publisher<'static>,
    streams: Vec<Publisher<'static>>,
}

/// A task taken, waiting for its outcome.
struct Waiting {
    /// The query to answer, for a task that came as one.
    query: Option<Query>,
    /// The client's id for it.
    id: Value,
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
    /// The robots whose platform is on another machine: their statuses and facts are its.
    outside: Vec<usize>,
}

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
            let outcomes = session
                .declare_publisher(format!("{ROOT}/{name}/outcomes"))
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
                streams.push(p);
            }
            robots.push(Robot {
                name: name.clone(),
                outcomes,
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
                outside: Vec::new(),
            },
        })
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
        self.core.counts
    }

    /// Serves tasks to `fleet` and publishes what comes from `out`, until `out` closes.
    pub async fn serve(&mut self, fleet: &Fleet<D>, out: &mut UnboundedReceiver<Out<D>>) {
        loop {
            tokio::select! {
                q = self.queries.recv_async() => match q {
                    Ok(q) => self.core.query(q, fleet).await,
                    Err(_) => return,
                },
                s = self.puts.recv_async() => match s {
                    Ok(s) => {
                        let robot = robot_of(s.key_expr().as_str()).map(str::to_string);
                        let bytes = s.payload().to_bytes();
                        if self.core.take(robot.as_deref(), &bytes, None, fleet).is_err() {
                            self.core.counts.refused += 1;
                        }
                    }
                    Err(_) => return,
                },
                o = out.recv() => match o {
                    Some(o) => self.core.publish(o).await,
                    None => return,
                },
            }
        }
    }
}

impl<D: WireDomain> Core<D> {
    /// A task that came as a query: given to its controller, or refused with an error reply.
    async fn query(&mut self, q: Query, fleet: &Fleet<D>) {
        let robot = robot_of(q.key_expr().as_str()).map(str::to_string);
        let bytes = q
            .payload()
            .map(|p| p.to_bytes().into_owned())
            .unwrap_or_default();
        if let Err((why, q)) = self.take(robot.as_deref(), &bytes, Some(q), fleet) {
            self.counts.refused += 1;
            if let Some(q) = q {
                let _ = q
                    .reply_err(serde_json::json!({ "error": why }).to_string())
                    .await;
            }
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
    ) -> Result<(), (String, Option<Query>)> {
        let Some(&k) = robot.and_then(|r| self.index.get(r)) else {
            let why = format!("no robot `{}` here", robot.unwrap_or(""));
            return Err((why, query));
        };
        let asked = match json::read_task(&self.lexicon, self.domain, bytes) {
            Ok(a) => a,
            Err(why) => return Err((why, query)),
        };
        let ticket = self.next;
        self.next += 1;
        if !fleet.give(Task {
            robot: k,
            ticket,
            task: asked.task,
        }) {
            return Err(("the controllers have stopped".into(), query));
        }
        self.counts.tasks += 1;
        self.waiting.insert(
            ticket,
            Waiting {
                query,
                id: asked.id,
            },
        );
        Ok(())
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
                let text = json::outcome::<D>(&r.name, &task, outcome, why, &id).to_string();
                self.counts.outcomes += 1;
                if let Some(q) = w.and_then(|w| w.query) {
                    let key = q.key_expr().clone();
                    let _ = q.reply(key, text.clone()).await;
                }
                let _ = r.outcomes.put(text).await;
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
                    let _ = p
                        .put(Value::String(line).to_string())
                        .attachment(live)
                        .await;
                }
                return;
            }
        };
        if let Some(p) = self
            .robots
            .get(robot)
            .and_then(|r| r.streams.get(stream as usize))
        {
            let _ = p.put(value.to_string()).await;
        }
    }
}

/// The robot a key expression `rae/<robot>/...` names.
pub fn robot_of(key: &str) -> Option<&str> {
    let mut parts = key.split('/');
    (parts.next() == Some(ROOT)).then_some(())?;
    parts.next().filter(|r| !r.is_empty())
}
