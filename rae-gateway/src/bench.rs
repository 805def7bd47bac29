//! `bench`: a `serve` of many controllers in a process of its own (this program again), and a
//! Zenoh client in this one that keeps `--window` tasks in flight per controller as queries
//! over loopback until `--tasks` are done (closed loop: latency at the rate the gateway
//! sustains), or with `--rate R` sends R tasks a second in all whatever comes back (open loop:
//! latency at that rate, each task's measured from when it was due, so a late send counts).
//! Each query's replies are counted: none is a lost task, two or more a doubled one. The
//! gateway's memory is its process's peak resident set (`VmHWM`), read before it is stopped.

use crate::cli::{config, scenario};
use rae_core::Domain;
use rae_host::scenario::Scenario;
use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use zenoh::query::ConsolidationMode;

/// What `bench` is told.
#[derive(clap::Args, Clone, Debug)]
pub struct Bench {
    /// Controllers behind the gateway.
    #[arg(long, default_value_t = 64)]
    pub controllers: usize,
    /// Tasks to send in all.
    #[arg(long, default_value_t = 20_000)]
    pub tasks: u64,
    /// Tasks in flight per controller.
    #[arg(long, default_value_t = 2)]
    pub window: usize,
    /// The task to send (as a scenario file writes it), again and again; by default the
    /// scenario's tasks, in turn.
    #[arg(long)]
    pub task: Vec<String>,
    /// The scenario the controllers start from.
    #[arg(long, default_value = "known-position")]
    pub scenario: String,
    /// The loopback endpoint the gateway listens on.
    #[arg(long, default_value = "tcp/127.0.0.1:7448")]
    pub listen: String,
    /// Threads turning the controllers in the gateway; 0: none, the bridge's loop turns them.
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
    /// Sends this many tasks a second in all (round the controllers), not `--window` per
    /// controller waiting for each.
    #[arg(long)]
    pub rate: Option<f64>,
    /// Queries and the gateway's replies go out express (Zenoh's QoS: not batched).
    #[arg(long)]
    pub express: bool,
    /// The gateway keeps its tasks in this journal (`serve --journal`, emptied first): the
    /// cost of its records and their `fdatasync`.
    #[arg(long)]
    pub journal: Option<std::path::PathBuf>,
}

/// What the client saw.
#[derive(Default)]
struct Seen {
    latencies: Vec<Duration>,
    lost: u64,
    doubled: u64,
    accomplished: u64,
    busy: u64,
}

impl Seen {
    /// Counts one query's replies: `n` of them, the first after `first`, the first's text.
    fn count(&mut self, n: u32, first: Option<Duration>, text: &str) {
        match first {
            None => self.lost += 1,
            Some(at) => self.latencies.push(at),
        }
        self.doubled += u64::from(n > 1);
        self.accomplished += u64::from(text.contains("\"outcome\":\"accomplished\""));
        self.busy += u64::from(text.contains("\"outcome\":\"busy\""));
    }
}

/// Sends `task` to `key` as a query (`express` or not), and counts its replies into `seen`,
/// the latency from `due`.
async fn ask(
    session: &zenoh::Session,
    (key, task, express): (&str, &str, bool),
    due: Instant,
    seen: &Mutex<Seen>,
) {
    let replies = session
        .get(key)
        .payload(task)
        .consolidation(ConsolidationMode::None)
        .express(express)
        .timeout(Duration::from_secs(10))
        .await;
    let (mut n, mut first, mut text) = (0u32, None, String::new());
    if let Ok(replies) = replies {
        while let Ok(r) = replies.recv_async().await {
            if let Ok(sample) = r.result() {
                n += 1;
                first.get_or_insert_with(|| due.elapsed());
                if n == 1 {
                    text = sample.payload().try_to_string().unwrap_or_default().into();
                }
            }
        }
    }
    seen.lock()
        .unwrap_or_else(|p| p.into_inner())
        .count(n, first, &text);
}

/// Ends the gateway's process when the bench ends, however it ends.
struct Gateway(Child);

impl Drop for Gateway {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Starts this program's `serve` for the bench and waits for it to say it serves.
fn start(b: &Bench) -> Result<Gateway, String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let mut journal = Vec::new();
    if let Some(path) = &b.journal {
        // The bench's own tasks only: none of a run before given again.
        match std::fs::remove_file(path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(format!("{}: {e}", path.display()));
            }
            _ => journal.extend(["--journal".into(), path.clone().into_os_string()]),
        }
    }
    let mut child = Command::new(exe)
        .args(["serve", "--controllers", &b.controllers.to_string()])
        .args(["--listen", &b.listen, "--scenario", &b.scenario])
        .args(["--threads", &b.threads.to_string()])
        .args(b.express.then_some("--express"))
        .args(journal)
        .stdout(Stdio::piped())
        .spawn()
        .map_err(|e| format!("starting the gateway: {e}"))?;
    let out = child.stdout.take().ok_or("the gateway's output")?;
    let gateway = Gateway(child);
    let mut line = String::new();
    BufReader::new(out)
        .read_line(&mut line)
        .map_err(|e| e.to_string())?;
    if !line.starts_with("gateway: serving") {
        return Err(format!("the gateway did not start: {line:?}"));
    }
    Ok(gateway)
}

/// The peak resident set of process `pid`, in KiB (Linux's `VmHWM`).
fn peak_rss_kib(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// `bench` for domain `D` (called `name`), the controllers starting from one of `scenarios`.
pub fn run<D: Domain, W>(
    name: &str,
    scenarios: &[Scenario<D, W>],
    b: &Bench,
) -> Result<(), String> {
    let s = scenario(scenarios, Some(&b.scenario))?;
    let tasks: Vec<String> = if b.task.is_empty() {
        s.script.tasks.iter().map(|(_, t)| t.to_string()).collect()
    } else {
        b.task.clone()
    };
    if tasks.is_empty() {
        return Err(format!(
            "scenario {} has no task; name one with --task",
            s.name
        ));
    }
    let gateway = start(b)?;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .map_err(|e| e.to_string())?;
    let (seen, took) = runtime.block_on(drive(b, Arc::new(tasks)))?;
    let rss = peak_rss_kib(gateway.0.id());
    drop(gateway);
    report(name, b, &seen, took, rss);
    Ok(())
}

/// The client: `window` workers per controller, each sending its next task once the last one's
/// query has ended.
async fn drive(b: &Bench, tasks: Arc<Vec<String>>) -> Result<(Seen, Duration), String> {
    let c = config(None, "client", None, Some(&b.listen))?;
    let session = zenoh::open(c).await.map_err(|e| e.to_string())?;
    let issued = Arc::new(AtomicU64::new(0));
    let seen = Arc::new(Mutex::new(Seen::default()));
    let began = Instant::now();
    let express = b.express;
    let mut workers = Vec::new();
    if let Some(rate) = b.rate {
        for k in 0..b.tasks {
            let due = began + Duration::from_secs_f64(k as f64 / rate.max(1e-3));
            tokio::time::sleep_until(due.into()).await;
            let key = format!("rae/robot{}/tasks", k as usize % b.controllers.max(1));
            let (session, seen, tasks) = (session.clone(), seen.clone(), tasks.clone());
            workers.push(tokio::spawn(async move {
                let task = &tasks[k as usize % tasks.len()];
                ask(&session, (&key, task, express), due, &seen).await;
            }));
        }
    }
    let closed = if b.rate.is_some() {
        0
    } else {
        b.controllers * b.window.max(1)
    };
    for w in 0..closed {
        let key = format!("rae/robot{}/tasks", w % b.controllers);
        let (session, issued, seen, tasks, total) = (
            session.clone(),
            issued.clone(),
            seen.clone(),
            tasks.clone(),
            b.tasks,
        );
        workers.push(tokio::spawn(async move {
            loop {
                let k = issued.fetch_add(1, Ordering::Relaxed);
                if k >= total {
                    return;
                }
                let task = &tasks[k as usize % tasks.len()];
                ask(&session, (&key, task, express), Instant::now(), &seen).await;
            }
        }));
    }
    for w in workers {
        let _ = w.await;
    }
    let took = began.elapsed();
    let seen = std::mem::take(&mut *seen.lock().unwrap_or_else(|p| p.into_inner()));
    Ok((seen, took))
}

/// The bench's lines; the last one is the figure line.
fn report(name: &str, b: &Bench, seen: &Seen, took: Duration, rss: Option<u64>) {
    let mut l = seen.latencies.clone();
    l.sort();
    let at = |q: f64| {
        l.get(((l.len() as f64 * q) as usize).min(l.len().saturating_sub(1)))
            .map_or(0.0, |d| d.as_secs_f64() * 1e3)
    };
    let done = l.len() as u64;
    let sending = match b.rate {
        Some(r) => format!("{r} a second"),
        None => format!("window {} per controller", b.window),
    };
    println!(
        "bench: domain {name}, scenario {}, {sending}, {} in {:.2} s; accomplished {} of \
         {done}, busy {}",
        b.scenario,
        b.tasks,
        took.as_secs_f64(),
        seen.accomplished,
        seen.busy
    );
    match rss {
        Some(kib) => println!(
            "gateway memory: peak RSS {:.1} MiB ({kib} KiB, VmHWM of the serve process)",
            kib as f64 / 1024.0
        ),
        None => println!("gateway memory: not known (no /proc)"),
    }
    println!(
        "gateway: controllers {}, tasks {}, per second {:.0}, p50 ms {:.2}, p99 ms {:.2}, lost {}, doubled {}",
        b.controllers,
        b.tasks,
        done as f64 / took.as_secs_f64(),
        at(0.5),
        at(0.99),
        seen.lost,
        seen.doubled
    );
}
