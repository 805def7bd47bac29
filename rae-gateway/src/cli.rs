//! The command line, for any domain: `serve` runs controllers behind one Zenoh session;
//! `bench` starts a `serve` of many and drives it from a Zenoh client over loopback.

use crate::bridge::Bridge;
use crate::fleet::{self, Controller, Local, Wants};
use clap::{Parser, Subcommand};
use rae_core::acting::sim::World;
use rae_core::wire::WireDomain;
use rae_host::scenario::Scenario;
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Duration;

#[derive(Parser)]
#[command(about = "Controllers' links bridged to Eclipse Zenoh (docs/gateway.md)")]
struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Serves controllers (engines in process) on Zenoh: tasks on `rae/<robot>/tasks`, as a
    /// query whose reply is the outcome or as a put; outcomes, commands, statuses, facts and
    /// trace on `rae/<robot>/...`.
    Serve(Serve),
    /// Starts `serve` with many controllers and sends it tasks from a Zenoh client over
    /// loopback; the last line counts round trips, latency, lost and doubled outcomes.
    Bench(crate::bench::Bench),
    /// Draws a controller's refinement trees from its trace on Zenoh (`rae/<robot>/trace`),
    /// as `rae-host monitor --live` draws a board's from its link.
    Live(crate::live::Watch),
    /// Serves a controller's platform over Zenoh, the scenario's world on this process:
    /// answers `rae/<robot>/commands` with `statuses` and `facts`, for a `serve --outside`.
    Platform(crate::platform::Simulate),
    /// Prints each sample put on a key expression (every robot's outcomes unless told), a
    /// line `KEY PAYLOAD` each, as a Zenoh client.
    Follow(Follow),
}

/// What `follow` is told.
#[derive(clap::Args, Clone, Debug)]
pub struct Follow {
    /// The key expression followed.
    #[arg(default_value = "rae/*/outcomes")]
    pub key: String,
    /// The gateway's endpoint.
    #[arg(long, default_value = "tcp/127.0.0.1:7447")]
    pub connect: String,
    /// A Zenoh configuration file (JSON5): credentials, TLS.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Stops after this many seconds (by default it follows until killed).
    #[arg(long)]
    pub seconds: Option<f64>,
}

/// `follow`: prints `KEY PAYLOAD` for each sample on `f.key`, after a first line
/// `follow: KEY` once subscribed.
fn follow(f: &Follow) -> Result<(), String> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .map_err(|e| e.to_string())?;
    runtime.block_on(async {
        let c = config(f.config.as_deref(), "client", None, Some(&f.connect))?;
        let session = zenoh::open(c).await.map_err(|e| e.to_string())?;
        let samples = session
            .declare_subscriber(&f.key)
            .await
            .map_err(|e| e.to_string())?;
        println!("follow: {}", f.key);
        let _ = std::io::stdout().flush();
        let follow = async {
            while let Ok(s) = samples.recv_async().await {
                let text = s.payload().try_to_string().unwrap_or_default().into_owned();
                // Whoever started it may have stopped reading: then it stops too.
                let mut out = std::io::stdout();
                if writeln!(out, "{} {text}", s.key_expr())
                    .and_then(|()| out.flush())
                    .is_err()
                {
                    return;
                }
            }
        };
        match f.seconds {
            Some(secs) => {
                let _ = tokio::time::timeout(Duration::from_secs_f64(secs), follow).await;
            }
            None => follow.await,
        }
        Ok(())
    })
}

/// How long a restarted gateway waits for clients to follow the outcomes of the tasks its
/// journal gives again (Zenoh clients retry their connection within a few seconds).
const REPLAY_WAIT: Duration = Duration::from_secs(5);

/// What `serve` is told.
#[derive(clap::Args, Clone, Debug)]
pub struct Serve {
    /// How many controllers, named `robot0`, `robot1`, ...
    #[arg(long, default_value_t = 4)]
    pub controllers: usize,
    /// The Zenoh endpoint to listen on.
    #[arg(long, default_value = "tcp/127.0.0.1:7447")]
    pub listen: String,
    /// The scenario whose world and known facts each controller starts from (its tasks are
    /// not played); the first by default.
    #[arg(long)]
    pub scenario: Option<String>,
    /// Threads turning the controllers; 0: none, the bridge's own loop turns them.
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
    /// A Zenoh configuration file (JSON5): users and passwords, access control. `--listen`
    /// and the gateway's mode are set on top of it; multicast scouting is off.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Stops after this many seconds (by default it serves until killed).
    #[arg(long)]
    pub seconds: Option<f64>,
    /// The most tasks waiting for one controller beyond its open ones; one more is refused
    /// as `busy`.
    #[arg(long, default_value_t = fleet::QUEUE)]
    pub queue: usize,
    /// The task ledger's journal (created if absent): the tasks taken and not ended in it are
    /// given to the controllers again when the gateway starts, and none is run twice.
    #[arg(long)]
    pub journal: Option<PathBuf>,
    /// Replies go out express (Zenoh's QoS: not batched).
    #[arg(long)]
    pub express: bool,
    /// A controller reached over a link, as `NAME=PLACE` with rae-host's places:
    /// `arm=tcp:127.0.0.1:4444` (a board under QEMU), `base=serial:/dev/ttyUSB0`, and for node
    /// N of a CAN bus `gripper=slcan:/dev/ttyACM0#N`; again for more. `,key=FILE` after it:
    /// the link's frames are authenticated under the MAC key in FILE (32 hex digits, the file
    /// readable by its owner only). Served beside the `--controllers` in process.
    #[arg(long = "controller", value_name = "NAME=PLACE[,key=FILE]")]
    pub remote: Vec<crate::remote::Spec>,
    /// The `--controllers`' platform is on another machine (`rae-gateway platform ROBOT`):
    /// it answers `rae/<robot>/commands` with `statuses` and `facts`, and the gateway serves
    /// no world of its own for them.
    #[arg(long)]
    pub outside: bool,
}

/// A Zenoh configuration: `file` if given, in `mode`, listening on or connecting to
/// `endpoint`, with multicast scouting off (only the endpoints given are reached).
pub fn config(
    file: Option<&std::path::Path>,
    mode: &str,
    listen: Option<&str>,
    connect: Option<&str>,
) -> Result<zenoh::Config, String> {
    let mut c = match file {
        Some(p) => zenoh::Config::from_file(p).map_err(|e| format!("{}: {e}", p.display()))?,
        None => zenoh::Config::default(),
    };
    let mut set = |key: &str, value: String| {
        c.insert_json5(key, &value)
            .map_err(|e| format!("zenoh config `{key}`: {e}"))
    };
    set("mode", format!("{mode:?}"))?;
    set("scouting/multicast/enabled", "false".into())?;
    if let Some(l) = listen {
        set("listen/endpoints", format!("[{l:?}]"))?;
    }
    if let Some(e) = connect {
        set("connect/endpoints", format!("[{e:?}]"))?;
    }
    Ok(c)
}

/// The whole command line for domain `D`, called `name`, whose controllers start from one of
/// `scenarios` (a world and what the engine knows).
pub fn main<D, W>(name: &'static str, scenarios: Vec<Scenario<D, W>>) -> ExitCode
where
    D: WireDomain + 'static,
    W: World<D> + Clone + Send + 'static,
    D::Task: Send,
    D::State: Send,
    D::Method: Send,
    D::Command: Send,
    D::Fact: Send,
{
    zenoh_threads();
    let args = Args::parse();
    let result = match args.command {
        Command::Serve(s) => serve(name, &scenarios, &s),
        Command::Bench(b) => crate::bench::run(name, &scenarios, &b),
        Command::Live(w) => crate::live::run(&scenarios, &w),
        Command::Platform(p) => crate::platform::run(name, &scenarios, &p),
        Command::Follow(f) => follow(&f),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("rae-gateway: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Zenoh's runtimes as the gateway runs them, unless `ZENOH_RUNTIME` says otherwise: one pool
/// of two threads for all of Zenoh's work (its receiving, sending, accepting and network tasks
/// handed over to the application's), not six threads in five pools. On two cores, under a
/// gateway and its clients, a sample's hops from one pool to the next waited in the run queue
/// behind the other pools' threads (docs/gateway.md, "The tail": the bench's 64 controllers,
/// p99 median 31 to 22 ms at load 9, 13 to 7 ms at load 5).
pub const ZENOH_THREADS: &str = "(rx: (handover: app), acc: (handover: app), \
     tx: (handover: app), net: (handover: app), app: (worker_threads: 2))";

/// Sets [`ZENOH_THREADS`] for this process and those it starts, where `ZENOH_RUNTIME` is not
/// set. Called first in [`main`], before any thread (the environment is read once, when Zenoh
/// first runs something).
fn zenoh_threads() {
    if std::env::var_os("ZENOH_RUNTIME").is_none() {
        std::env::set_var("ZENOH_RUNTIME", ZENOH_THREADS);
    }
}

/// The scenario called `wanted`, or the first.
pub fn scenario<'a, D: rae_core::Domain, W>(
    scenarios: &'a [Scenario<D, W>],
    wanted: Option<&str>,
) -> Result<&'a Scenario<D, W>, String> {
    match wanted {
        None => scenarios
            .first()
            .ok_or_else(|| "the domain has no scenario".into()),
        Some(n) => scenarios.iter().find(|s| s.name == n).ok_or_else(|| {
            let names: Vec<_> = scenarios.iter().map(|s| s.name).collect();
            format!("no scenario `{n}`; there are {}", names.join(", "))
        }),
    }
}

/// The robots' keys as `serve` names them: the first `local` as a range
/// (`rae/robot0 .. rae/robot3`), then each over a link.
fn robots(names: &[String], local: usize) -> String {
    let mut parts = Vec::new();
    if local > 0 {
        parts.push(format!("rae/robot0 .. rae/robot{}", local - 1));
    }
    parts.extend(names[local..].iter().map(|n| format!("rae/{n}")));
    parts.join(", ")
}

/// What `serve` counted, on its last lines: each link's, then the bridge's.
fn report(links: &[(String, impl Fn() -> crate::remote::LinkCounts)], c: crate::bridge::Counts) {
    // Whoever started it may have stopped reading: no panic on a closed stdout.
    let mut out = std::io::stdout();
    for (name, counts) in links {
        let _ = writeln!(out, "gateway: link {name}: {}", counts());
    }
    let _ = writeln!(
        out,
        "gateway: outcomes not published {} (their queue full), stream samples dropped {}",
        c.unpublished, c.dropped
    );
    let _ = writeln!(
        out,
        "gateway: tasks {}, outcomes {}, refused {}, busy {}",
        c.tasks, c.outcomes, c.refused, c.busy
    );
}

/// `serve`: the controllers and the bridge, until killed or `--seconds` pass.
pub fn serve<D, W>(
    name: &'static str,
    scenarios: &[Scenario<D, W>],
    s: &Serve,
) -> Result<(), String>
where
    D: WireDomain + 'static,
    W: World<D> + Clone + Send + 'static,
    D::Task: Send,
    D::State: Send,
    D::Method: Send,
    D::Command: Send,
    D::Fact: Send,
{
    let start = scenario(scenarios, s.scenario.as_deref())?;
    let mut names: Vec<String> = (0..s.controllers).map(|k| format!("robot{k}")).collect();
    let mut inboxes = Vec::new();
    let mut controllers: Vec<Box<dyn Controller<D>>> = if s.outside {
        let (engines, boxes) = crate::platform::outside::<D>(s.controllers);
        inboxes = boxes;
        engines.into_iter().map(|r| Box::new(r) as _).collect()
    } else {
        (0..s.controllers)
            .map(|_| Box::new(Local::new(start.world.clone(), start.known)) as _)
            .collect()
    };
    let (remotes, notes) =
        crate::remote::open(&s.remote, &start.world, start.known, Default::default())?;
    for note in notes {
        eprintln!("gateway: {note}");
    }
    let mut links = Vec::new();
    for (spec, r) in s.remote.iter().zip(remotes) {
        if names.contains(&spec.name) {
            return Err(format!("two controllers are named `{}`", spec.name));
        }
        names.push(spec.name.clone());
        links.push((spec.name.clone(), r.watch()));
        controllers.push(Box::new(r));
    }
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .map_err(|e| e.to_string())?;
    runtime.block_on(async {
        let c = config(s.config.as_deref(), "router", Some(&s.listen), None)?;
        let session = zenoh::open(c).await.map_err(|e| e.to_string())?;
        let wants = Arc::new(Wants::new(names.len()));
        let (tx, mut rx) = tokio::sync::mpsc::unbounded_channel();
        let fleet = fleet::spawn(controllers, s.threads, wants.clone(), tx).with_queue(s.queue);
        let mut bridge = Bridge::<D>::new(session, name, &names, wants).await?;
        bridge.set_express(s.express);
        for (k, inbox) in inboxes.into_iter().enumerate() {
            bridge.outside(k, inbox).await?;
        }
        let mut again = String::new();
        if let Some(path) = &s.journal {
            let (ledger, pending) = crate::ledger::Ledger::open(path)?;
            again = format!(", {} tasks again from the journal", pending.len());
            bridge.replay(ledger, pending, &fleet, REPLAY_WAIT).await;
        }
        println!(
            "gateway: serving {} controllers of {name} ({}) on {}, scenario {}{again}",
            names.len(),
            robots(&names, s.controllers),
            s.listen,
            start.name
        );
        let _ = std::io::stdout().flush();
        let serving = bridge.serve(&fleet, &mut rx);
        match s.seconds {
            Some(secs) => {
                let _ = tokio::time::timeout(Duration::from_secs_f64(secs), serving).await;
            }
            None => serving.await,
        }
        bridge.flush().await;
        report(&links, bridge.counts());
        Ok(())
    })
}
