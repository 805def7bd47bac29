//! The live view over Zenoh: `rae-gateway live robot0` in its own process, subscribed to
//! `rae/robot0/trace` of a `serve` in another, draws the trees of the task a client sends; they
//! are the in-process run's trees of the same scenario, and no event was lost or left unplaced.

use domains::fetch::sim::SCENARIOS;
use std::io::Read;
use std::time::Duration;
use zenoh::query::ConsolidationMode;

mod common;
use common::start;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_trees_drawn_from_the_zenoh_trace_are_the_in_process_runs() {
    let listen = "tcp/127.0.0.1:7491";
    let scenario = "known-position";
    let _gateway = start(
        &[
            "serve",
            "--controllers",
            "1",
            "--scenario",
            scenario,
            "--listen",
            listen,
        ],
        "gateway: serving 1 controllers",
    );
    let (mut live, mut out) = start(
        &[
            "live",
            "robot0",
            "--connect",
            listen,
            "--scenario",
            scenario,
            "--seconds",
            "3",
        ],
        "live: watching rae/robot0/trace",
    );
    // The gateway learns someone reads the trace (its publisher's matching status).
    tokio::time::sleep(Duration::from_millis(700)).await;
    let c = rae_gateway::cli::config(None, "client", None, Some(listen)).unwrap();
    let session = zenoh::open(c).await.unwrap();
    let replies = session
        .get("rae/robot0/tasks")
        .payload("fetch(r1, c1)")
        .consolidation(ConsolidationMode::None)
        .timeout(Duration::from_secs(20))
        .await
        .unwrap();
    let mut n = 0;
    while let Ok(r) = replies.recv_async().await {
        assert!(r.result().is_ok());
        n += 1;
    }
    assert_eq!(n, 1);
    live.0.wait().unwrap();
    let mut text = String::new();
    out.read_to_string(&mut text).unwrap();
    let s = SCENARIOS.iter().find(|s| s.name == scenario).unwrap();
    let local = rae_host::run::fetch(s, 200).recorder.tree();
    assert!(!local.is_empty());
    assert!(
        text.contains(&local),
        "the in-process run's trees:\n{local}\nnot in what `live` drew:\n{text}"
    );
    let last = text.lines().last().unwrap();
    assert!(
        last.ends_with("lost 0, damaged 0, unplaced 0") && !last.contains(" 0 trace events"),
        "{last}"
    );
}
