//! The platform's side served over Zenoh: `serve --outside` with two controllers whose platform
//! is on another process, and `rae-gateway platform robot0` as robot0's (the scenario's world,
//! answering `rae/robot0/commands` with `statuses` and `facts`). robot0's task is accomplished
//! through it, every command it triggered answered with one status; robot1, whose platform
//! nobody serves, ends its task with a named failure, once.

use std::io::Read;
use std::time::Duration;
use zenoh::query::ConsolidationMode;

mod common;
use common::start;

async fn ask(session: &zenoh::Session, robot: &str) -> Vec<serde_json::Value> {
    let replies = session
        .get(format!("rae/{robot}/tasks"))
        .payload("fetch(r1, c1)")
        .consolidation(ConsolidationMode::None)
        .timeout(Duration::from_secs(20))
        .await
        .unwrap();
    let mut got = Vec::new();
    while let Ok(r) = replies.recv_async().await {
        let s = r.result().expect("an outcome");
        got.push(serde_json::from_str(&s.payload().try_to_string().unwrap()).unwrap());
    }
    got
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_platform_on_another_process_answers_the_commands_over_zenoh() {
    let listen = "tcp/127.0.0.1:7511";
    let scenario = "known-position";
    let _gateway = start(
        &[
            "serve",
            "--controllers",
            "2",
            "--outside",
            "--scenario",
            scenario,
            "--listen",
            listen,
        ],
        "gateway: serving 2 controllers",
    );
    let (mut platform, mut out) = start(
        &[
            "platform",
            "robot0",
            "--connect",
            listen,
            "--scenario",
            scenario,
            "--seconds",
            "4",
        ],
        "platform: serving robot0's commands",
    );
    let c = rae_gateway::cli::config(None, "client", None, Some(listen)).unwrap();
    let session = zenoh::open(c).await.unwrap();
    let served = ask(&session, "robot0").await;
    assert_eq!(served.len(), 1, "{served:?}");
    assert_eq!(served[0]["outcome"], "accomplished", "{}", served[0]);
    let unserved = ask(&session, "robot1").await;
    assert_eq!(unserved.len(), 1, "{unserved:?}");
    assert_eq!(
        unserved[0]["outcome"], "failed to accomplish",
        "{}",
        unserved[0]
    );
    assert!(
        unserved[0]["why"].is_string(),
        "a named failure: {}",
        unserved[0]
    );

    platform.0.wait().unwrap();
    let mut text = String::new();
    out.read_to_string(&mut text).unwrap();
    let last = text.lines().last().unwrap();
    // `platform: robot0: commands C, statuses S, facts F`: each command answered once.
    let n: Vec<u32> = last
        .split(|c: char| !c.is_ascii_digit())
        .filter_map(|w| w.parse().ok())
        .collect();
    assert!(last.starts_with("platform: robot0: commands"), "{last}");
    let (commands, statuses, facts) = (n[1], n[2], n[3]);
    assert!(commands > 0 && statuses == commands && facts > 0, "{last}");
}
