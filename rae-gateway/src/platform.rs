//! The platform's side served over Zenoh: a simulator or a robot driver on another machine
//! answers the engine's `commands` with `statuses` and `facts`.
//!
//! - At the gateway (`serve --outside`), each controller in process acts through an
//!   [`Outside`] platform: the commands go out on `rae/<robot>/commands` as ever, and what the
//!   platform puts on `rae/<robot>/statuses` and `rae/<robot>/facts` comes in (the bridge's
//!   subscribers, `Bridge::outside`). Such an engine runs on a thread of its own at a board's
//!   tick, its link to the gateway's endpoint in memory, because the platform answers in wall
//!   time: an engine turned as fast as the gateway can would time its commands out (50 of its
//!   ticks) before any answer could cross the network.
//! - `rae-gateway platform ROBOT` is such a platform: the scenario's world ([`Served`]) on
//!   another process, a tick every 10 ms, which takes the triggers and cancellations from
//!   `commands` and puts each command's facts, then its status, and at the start the facts the
//!   scenario knows.

use crate::cli::{config, scenario};
use crate::fleet::{wire, Mem};
use crate::json;
use crate::remote::{start, Redial, Remote, Serving};
use crate::served::Served;
use clap::Args;
use rae_core::acting::sim::World;
use rae_core::wire::link::Link;
use rae_core::wire::WireDomain;
use rae_core::{CommandId, Domain, ErrorKind, Input, Platform};
use rae_host::remote::{WallClock, COMMAND_TIMEOUT, FREE_TICK};
use rae_host::run::HostRae;
use rae_host::scenario::file::Lexicon;
use rae_host::scenario::Scenario;
use serde_json::Value;
use std::collections::VecDeque;
use std::io::Write as _;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// What a platform outside has said and the engine has not taken yet.
pub type Inbox<D> = Arc<Mutex<VecDeque<Input<D>>>>;

/// A platform on another machine, as the gateway's endpoint serves it: the triggers reach it
/// through `commands`; its statuses and facts arrive in the [`Inbox`].
pub struct Outside<D: Domain> {
    inbox: Inbox<D>,
    now: u32,
}

impl<D: Domain> Platform<D> for Outside<D> {
    type Error = ErrorKind;

    fn trigger(&mut self, _id: CommandId, _command: &D::Command) -> Result<(), ErrorKind> {
        Ok(())
    }

    fn poll(&mut self) -> Option<Input<D>> {
        self.inbox.lock().ok()?.pop_front()
    }

    fn now(&self) -> Option<u32> {
        Some(self.now)
    }
}

impl<D: Domain> Serving<D> for Outside<D>
where
    D::Task: Send,
    D::Command: Send,
    D::Fact: Send,
{
    fn give(&mut self, task: D::Task) {
        if let Ok(mut q) = self.inbox.lock() {
            q.push_back(Input::Task(task));
        }
    }

    fn tick(&mut self) {
        self.now = self.now.wrapping_add(1);
    }
}

/// `n` engines in process, each free-running on a thread of its own over an in-memory link, and
/// the gateway's ends of their links, their platform outside: the controllers and their inboxes.
/// Each engine's thread ends when its link's end says the run is over (the controller dropped).
pub fn outside<D>(n: usize) -> (Vec<Remote<D>>, Vec<Inbox<D>>)
where
    D: WireDomain + 'static,
    D::Task: Send,
    D::State: Send,
    D::Method: Send,
    D::Command: Send,
    D::Fact: Send,
{
    let mut links = Vec::new();
    let mut inboxes = Vec::new();
    for _ in 0..n {
        let (engine_end, platform_end): (Mem, Mem) = wire();
        std::thread::Builder::new()
            .name("engine".into())
            .spawn(move || {
                let mut link: Link<D, Mem, 32> = Link::new(engine_end);
                let mut engine =
                    HostRae::<D>::with_default_timeout(D::State::default(), COMMAND_TIMEOUT);
                link.run_free(&mut engine, &mut (), &mut WallClock::new());
            })
            .expect("a thread for the engine");
        let inbox: Inbox<D> = Arc::default();
        let platform = Outside {
            inbox: inbox.clone(),
            now: 0,
        };
        links.push((Redial::fixed(platform_end), platform));
        inboxes.push(inbox);
    }
    (start(links), inboxes)
}

/// Takes a status or fact a platform put, for the engine: `stream` is `statuses` or `facts`.
pub fn take<D: WireDomain>(
    lexicon: &Lexicon<D>,
    domain: &str,
    stream: &str,
    bytes: &[u8],
) -> Result<Input<D>, String> {
    let v: Value = serde_json::from_slice(bytes).map_err(|e| format!("not JSON: {e}"))?;
    match stream {
        "statuses" => json::read_status(&v).map(|(id, s)| Input::Status(CommandId(id), s)),
        _ => json::read_fact(lexicon, domain, &v).map(Input::Fact),
    }
}

/// What `platform` is told.
#[derive(Args, Clone, Debug)]
pub struct Simulate {
    /// The robot whose platform this is.
    pub robot: String,
    /// The gateway's Zenoh endpoint.
    #[arg(long, default_value = "tcp/127.0.0.1:7447")]
    pub connect: String,
    /// The scenario whose world answers the commands (the first by default).
    #[arg(long)]
    pub scenario: Option<String>,
    /// How long to serve.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// A Zenoh configuration file (JSON5): a user and password where the gateway asks.
    #[arg(long)]
    pub config: Option<PathBuf>,
}

/// `platform`: the scenario's world answering `p.robot`'s commands over Zenoh for `p.seconds`;
/// the last line counts what it did.
pub fn run<D: WireDomain, W: World<D> + Clone>(
    name: &'static str,
    scenarios: &[Scenario<D, W>],
    p: &Simulate,
) -> Result<(), String> {
    let s = scenario(scenarios, p.scenario.as_deref())?;
    let mut world: Served<D, W> = Served::new(s.world.clone(), s.known);
    let lexicon = Lexicon::<D>::new();
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .map_err(|e| e.to_string())?;
    let z = |e: zenoh::Error| e.to_string();
    let (mut commands, mut statuses, mut facts) = (0u32, 0u32, 0u32);
    runtime.block_on(async {
        let c = config(p.config.as_deref(), "client", None, Some(&p.connect))?;
        let session = zenoh::open(c).await.map_err(z)?;
        let key = |k: &str| format!("{}/{}/{k}", crate::bridge::ROOT, p.robot);
        let sub = session
            .declare_subscriber(key("commands"))
            .await
            .map_err(z)?;
        let status_out = session
            .declare_publisher(key("statuses"))
            .await
            .map_err(z)?;
        let fact_out = session.declare_publisher(key("facts")).await.map_err(z)?;
        // The gateway hears of this client's subscription, and so sends the commands, a
        // moment after it opens.
        tokio::time::sleep(Duration::from_millis(300)).await;
        println!("platform: serving {}'s commands with {}", p.robot, s.name);
        let _ = std::io::stdout().flush();
        let end = Instant::now() + Duration::from_secs_f64(p.seconds);
        while Instant::now() < end {
            while let Ok(Some(sample)) = sub.try_recv() {
                let v: Value = serde_json::from_slice(&sample.payload().to_bytes())
                    .map_err(|e| e.to_string())?;
                match json::read_command(&lexicon, name, &v)? {
                    (id, Some(command)) => {
                        commands += 1;
                        let _ = world.trigger(CommandId(id), &command);
                    }
                    (id, None) => world.cancel(CommandId(id)),
                }
            }
            while let Some(input) = world.poll() {
                match input {
                    Input::Status(id, st) => {
                        statuses += 1;
                        let v = json::platform_status(id.0, st);
                        status_out.put(v.to_string()).await.map_err(z)?;
                    }
                    Input::Fact(f) => {
                        facts += 1;
                        fact_out
                            .put(json::fact::<D>(&f).to_string())
                            .await
                            .map_err(z)?;
                    }
                    _ => {}
                }
            }
            world.tick();
            tokio::time::sleep(FREE_TICK).await;
        }
        let _ = session.close().await;
        Ok::<_, String>(())
    })?;
    println!(
        "platform: {}: commands {commands}, statuses {statuses}, facts {facts}",
        p.robot
    );
    Ok(())
}
