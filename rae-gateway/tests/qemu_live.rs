//! The firmware under QEMU behind the gateway, its live trace on Zenoh: the mps2-an386 image
//! built with `live` (`cd firmware && cargo build --release --features live --target-dir
//! target/live`, as CI builds it) booted with its UART on a TCP socket, `serve --controller
//! board=tcp:...`, and `live board` in its own process. The trees it draws from the board's own
//! trace events, relayed through Zenoh, are the in-process run's, none lost. Skipped, saying
//! so, where QEMU or the image is missing, unless `RAE_REQUIRE_QEMU=1`.

use domains::fetch::sim::SCENARIOS;
use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;
use zenoh::query::ConsolidationMode;

mod common;
use common::{start, Process};

/// QEMU and the live image, or why not (a skip unless `RAE_REQUIRE_QEMU=1`).
fn ready(image: &Path) -> Option<String> {
    let qemu = Command::new("qemu-system-arm")
        .arg("--version")
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !qemu {
        Some("qemu-system-arm is not installed".into())
    } else if !image.exists() {
        Some(format!("no live image at {}", image.display()))
    } else {
        None
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_firmwares_trees_drawn_from_its_trace_on_zenoh_are_the_in_process_runs() {
    let image = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../firmware/target/live/thumbv7em-none-eabihf/release/rae-firmware");
    if let Some(why) = ready(&image) {
        assert!(
            std::env::var("RAE_REQUIRE_QEMU").as_deref() != Ok("1"),
            "RAE_REQUIRE_QEMU=1: {why}"
        );
        eprintln!("skipped: {why}");
        return;
    }
    let (uart, listen, scenario) = (7531, "tcp/127.0.0.1:7532", "known-position");
    let _qemu = Process(
        Command::new("qemu-system-arm")
            .args(["-M", "mps2-an386", "-display", "none", "-monitor", "none"])
            .args(["-semihosting-config", "enable=on,target=native"])
            .arg("-serial")
            .arg(format!(
                "tcp:127.0.0.1:{uart},server=on,wait=off,nodelay=on"
            ))
            .arg("-kernel")
            .arg(&image)
            .stdout(Stdio::null())
            .spawn()
            .expect("QEMU starts"),
    );
    std::thread::sleep(Duration::from_millis(300));
    let board = format!("board=tcp:127.0.0.1:{uart}");
    let _gateway = start(
        &[
            "serve",
            "--controllers",
            "0",
            "--controller",
            &board,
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
            "board",
            "--connect",
            listen,
            "--scenario",
            scenario,
            "--seconds",
            "5",
        ],
        "live: watching rae/board/trace",
    );
    tokio::time::sleep(Duration::from_millis(700)).await;
    let c = rae_gateway::cli::config(None, "client", None, Some(listen)).unwrap();
    let session = zenoh::open(c).await.unwrap();
    let replies = session
        .get("rae/board/tasks")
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
