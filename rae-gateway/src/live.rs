//! `rae-gateway live ROBOT`: a controller's refinement trees drawn from its Zenoh trace, on any
//! machine that reaches the gateway, by rae-host's own [`LiveView`] (rae-host knows nothing of
//! Zenoh: this side takes the samples and hands the view the wire's messages).
//!
//! Each sample on `rae/<robot>/trace` is the event's line (a JSON string) with, as its
//! attachment, the same event as the live trace's messages (`rae_core::wire::live`), each behind
//! its length byte: the bytes a board with the `live` feature sends over its link. The view
//! rebuilds the trees from them as `rae-host monitor --live` does from a board's link.

use crate::cli::{config, scenario};
use clap::Args;
use rae_core::acting::sim::World;
use rae_core::wire::{Message, WireDomain};
use rae_core::Domain;
use rae_host::live::LiveView;
use rae_host::render::Recorder;
use rae_host::scenario::Scenario;
use std::io::Write as _;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// What `live` is told.
#[derive(Args, Clone, Debug)]
pub struct Watch {
    /// The robot whose trees to draw (`robot0`, or a `--controller`'s name).
    pub robot: String,
    /// The gateway's Zenoh endpoint.
    #[arg(long, default_value = "tcp/127.0.0.1:7447")]
    pub connect: String,
    /// The scenario the gateway serves (`serve --scenario`): what its controllers know at the
    /// start, which the view must know to rebuild the methods chosen.
    #[arg(long)]
    pub scenario: Option<String>,
    /// How long to watch.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// Redraw the trees in the terminal as events come (every 100 ms at most).
    #[arg(long)]
    pub draw: bool,
    /// Write the trees as an HTML page when the watch ends.
    #[arg(long, value_name = "PATH")]
    pub html: Option<PathBuf>,
    /// A Zenoh configuration file (JSON5): a user and password where the gateway asks.
    #[arg(long)]
    pub config: Option<PathBuf>,
}

/// Hands `view` each live trace message of one sample's attachment; a message cut short or not
/// of the domain is told the view as damaged. Returns the trace events taken.
pub fn feed<D: WireDomain>(view: &mut LiveView<D>, attachment: &[u8]) -> u32 {
    let (mut rest, mut taken) = (attachment, 0);
    while let Some((&len, tail)) = rest.split_first() {
        let Some(bytes) = tail.get(..usize::from(len)) else {
            view.damaged();
            break;
        };
        match Message::<D>::decode(bytes) {
            Ok(m) => taken += u32::from(view.message(&m)),
            Err(_) => view.damaged(),
        }
        rest = &tail[usize::from(len)..];
    }
    taken
}

/// The state a controller of `s` is in once told what `s` knows: the view's ξ at the start.
pub fn start_state<D: Domain, W>(s: &Scenario<D, W>) -> D::State {
    let mut xi = D::State::default();
    for f in s.known {
        let _ = D::swap(&mut xi, f);
    }
    xi
}

/// `live`: watches `w.robot`'s trace for `w.seconds`, then prints its trees (and writes the
/// page); the last line counts the events.
pub fn run<D: WireDomain, W: World<D>>(
    scenarios: &[Scenario<D, W>],
    w: &Watch,
) -> Result<(), String> {
    let s = scenario(scenarios, w.scenario.as_deref())?;
    let mut view = LiveView::<D>::with(
        Recorder::new().with_code_names(W::code_name),
        start_state(s),
    );
    let heading = format!("live: {} over Zenoh ({})", w.robot, w.connect);
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .map_err(|e| e.to_string())?;
    runtime.block_on(async {
        let c = config(w.config.as_deref(), "client", None, Some(&w.connect))?;
        let session = zenoh::open(c).await.map_err(|e| e.to_string())?;
        let key = format!("{}/{}/trace", crate::bridge::ROOT, w.robot);
        let sub = session
            .declare_subscriber(&key)
            .await
            .map_err(|e| e.to_string())?;
        println!("live: watching {key}");
        let _ = std::io::stdout().flush();
        let end = Instant::now() + Duration::from_secs_f64(w.seconds);
        let mut drawn = Instant::now();
        loop {
            let left = end.saturating_duration_since(Instant::now());
            if left.is_zero() {
                break;
            }
            let Ok(Ok(sample)) = tokio::time::timeout(left, sub.recv_async()).await else {
                break;
            };
            if let Some(a) = sample.attachment() {
                feed(&mut view, &a.to_bytes());
            }
            if w.draw && drawn.elapsed() >= Duration::from_millis(100) {
                drawn = Instant::now();
                print!("{}", view.screen(&heading, 8));
                let _ = std::io::stdout().flush();
            }
        }
        let _ = session.close().await;
        Ok::<_, String>(())
    })?;
    print!("{}", view.text(&heading, 8));
    if let Some(path) = &w.html {
        std::fs::write(path, view.page(&heading))
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let c = view.counts();
    println!(
        "live: {}: {} trace events, lost {}, damaged {}, unplaced {}",
        w.robot, c.events, c.lost, c.damaged, c.unplaced
    );
    Ok(())
}
