//! Each controller's link under its own MAC key (issue 23, item 6): `serve --controller
//! NAME=PLACE,key=FILE`. Three boards over TCP, each an engine free-running on a thread of this
//! test over an authenticated serial link (rae-core's `wire::auth`, as the firmware built with
//! `secoc`): `b1` holds the key the gateway has for it, and its task is accomplished; `b2` holds
//! `b1`'s key, not its own, and `b3` holds none (its frames carry no MAC: forgeries). Neither's
//! frames reach the gateway's endpoint, nor the gateway's reach `b2`'s engine; each link counts
//! what it dropped; their tasks end with a named failure, once, and no command of theirs is
//! published.

use domains::fetch::Domain as Fetch;
use rae_core::wire::auth::{AuthCounters, Authenticated, Freshness, Key};
use rae_core::wire::link::Link;
use rae_core::wire::serial::Serial;
use rae_core::wire::Transport;
use rae_host::remote::{StdIo, WallClock};
use rae_host::run::HostRae;
use std::io::BufRead;
use std::net::{TcpListener, TcpStream};
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

mod common;

const K1: Key = *b"b1's own key 16B";
const K2: Key = *b"b2's own key 16B";
const K3: Key = *b"b3's own key 16B";

/// A board's engine over its socket, with `key` or none, until `stop`; what its link's
/// authentication counted, at the end.
fn board(
    listener: TcpListener,
    key: Option<Key>,
    stop: Arc<AtomicBool>,
) -> JoinHandle<Option<AuthCounters>> {
    std::thread::spawn(move || {
        let stream = loop {
            match listener.accept() {
                Ok((stream, _)) => break stream,
                Err(_) if stop.load(Ordering::Relaxed) => return None,
                Err(_) => std::thread::sleep(Duration::from_millis(5)),
            }
        };
        stream.set_nonblocking(true).unwrap();
        stream.set_nodelay(true).unwrap();
        let serial: Serial<StdIo<TcpStream>, 64> = Serial::new(StdIo::new(stream));
        match key {
            // The engine 0, its platform 1: the ids the gateway's serial links use.
            Some(key) => {
                let auth = Authenticated::new(serial, key, 0, 1, Freshness::default());
                let mut link = run(Link::new(auth), &stop);
                Some(link.transport().counters())
            }
            None => {
                run(Link::new(serial), &stop);
                None
            }
        }
    })
}

/// The fetch engine stepped every 10 ms over `link`, as the firmware.
fn run<T: Transport>(link: Link<Fetch, T, 32>, stop: &AtomicBool) -> Link<Fetch, T, 32> {
    let mut link = link.with_session(41).with_silence(100);
    let mut engine = HostRae::<Fetch>::with_default_timeout(Default::default(), 50);
    let mut clock = WallClock::new();
    let _ = link.hello();
    while !stop.load(Ordering::Relaxed) {
        link.pump();
        if rae_core::wire::free::Clock::tick(&mut clock) {
            engine.step(&mut link, &mut ());
            link.tick();
        } else {
            std::thread::sleep(Duration::from_micros(300));
        }
    }
    link
}

fn listener() -> (TcpListener, u16) {
    let l = TcpListener::bind("127.0.0.1:0").unwrap();
    l.set_nonblocking(true).unwrap();
    let port = l.local_addr().unwrap().port();
    (l, port)
}

/// Writes `key` as a key file, readable by its owner only.
fn key_file(dir: &std::path::Path, name: &str, key: &Key) -> String {
    use std::os::unix::fs::PermissionsExt;
    let path = dir.join(name);
    let hex: String = key.iter().map(|b| format!("{b:02x}")).collect();
    std::fs::write(&path, format!("{hex}\n")).unwrap();
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o600)).unwrap();
    path.display().to_string()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn each_link_takes_only_frames_under_its_own_key_and_counts_the_rest() {
    let dir = std::env::temp_dir().join(format!("rae-gateway-keys-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let (l1, p1) = listener();
    let (l2, p2) = listener();
    let (l3, p3) = listener();
    let b1 = board(l1, Some(K1), stop.clone());
    let b2 = board(l2, Some(K1), stop.clone());
    let b3 = board(l3, None, stop.clone());
    let specs = [
        format!(
            "b1=tcp:127.0.0.1:{p1},key={}",
            key_file(&dir, "b1.key", &K1)
        ),
        format!(
            "b2=tcp:127.0.0.1:{p2},key={}",
            key_file(&dir, "b2.key", &K2)
        ),
        format!(
            "b3=tcp:127.0.0.1:{p3},key={}",
            key_file(&dir, "b3.key", &K3)
        ),
    ];
    let listen = "tcp/127.0.0.1:7491";
    let mut args = vec![
        "serve",
        "--controllers",
        "0",
        "--scenario",
        "known-position",
        "--seconds",
        "9",
        // The links turned on the bridge's own loop (`Fleet::turn`), as `bench --threads 0`.
        "--threads",
        "0",
        "--listen",
        listen,
    ];
    for s in &specs {
        args.extend(["--controller", s]);
    }
    let (mut gateway, out) = common::start(&args, "gateway: serving 3 controllers");

    let c = rae_gateway::cli::config(None, "client", None, Some(listen)).unwrap();
    let session = zenoh::open(c).await.unwrap();
    let commands: Arc<Mutex<Vec<String>>> = Arc::default();
    let seen = commands.clone();
    let _sub = session
        .declare_subscriber("rae/*/commands")
        .callback(move |s| seen.lock().unwrap().push(s.key_expr().to_string()))
        .await
        .unwrap();
    tokio::time::sleep(Duration::from_millis(300)).await;
    let asks: Vec<_> = ["b1", "b2", "b3"]
        .into_iter()
        .map(|r| {
            let session = session.clone();
            tokio::spawn(async move {
                common::ask(&session, r, "fetch(r1, c1)", Duration::from_secs(8)).await
            })
        })
        .collect();
    let mut replies = Vec::new();
    for a in asks {
        replies.push(a.await.unwrap());
    }
    // b1, under its own key: accomplished, once, its commands published.
    assert_eq!(replies[0].len(), 1, "b1: {:?}", replies[0]);
    assert_eq!(replies[0][0]["outcome"], "accomplished", "{:?}", replies[0]);
    // b2 under another controller's key, b3 under none: the gateway never heard them, so
    // their tasks end as a link's that never came up, once.
    for (robot, r) in ["b2", "b3"].iter().zip(&replies[1..]) {
        assert_eq!(r.len(), 1, "{robot}: {r:?}");
        // The endpoint's give-up after three liveness bounds with no session.
        assert_eq!(r[0]["outcome"], "failed to accomplish", "{robot}: {r:?}");
        assert_eq!(r[0]["why"], "engine restarted", "{robot}: {r:?}");
    }
    let commands = commands.lock().unwrap().clone();
    assert!(commands.iter().any(|k| k == "rae/b1/commands"));
    assert!(
        commands.iter().all(|k| k == "rae/b1/commands"),
        "a command from a link without its key: {commands:?}"
    );

    // What each link counted, on the gateway's lines at its end.
    let lines: Vec<String> = out.lines().map(Result::unwrap).collect();
    let _ = gateway.0.wait();
    for l in &lines {
        eprintln!("{l}");
    }
    let link = |name: &str| -> Vec<u64> {
        let line = lines
            .iter()
            .find(|l| l.starts_with(&format!("gateway: link {name}: ")))
            .unwrap_or_else(|| panic!("no line for {name}: {lines:?}"));
        let tail = line.split("frames ").nth(1).expect("counted frames");
        tail.split(", ")
            .map(|f| f.rsplit(' ').next().unwrap().parse().unwrap())
            .collect()
    };
    let (l1, l2, l3) = (link("b1"), link("b2"), link("b3"));
    assert!(l1[0] > 0 && l1[1] == 0 && l1[2] == 0, "b1: {l1:?}");
    for (name, l) in [("b2", &l2), ("b3", &l3)] {
        assert!(l[0] == 0 && l[1] > 0, "{name}'s frames taken: {l:?}");
    }
    stop.store(true, Ordering::Relaxed);
    let b1 = b1.join().unwrap().unwrap();
    let b2 = b2.join().unwrap().unwrap();
    b3.join().unwrap();
    // b1's engine took the gateway's frames; b2's took none: what the gateway sent under b2's
    // key reached no engine.
    assert!(b1.authentic > 0 && b1.forged == 0, "b1's engine: {b1:?}");
    assert!(b2.authentic == 0 && b2.forged > 0, "b2's engine: {b2:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The firmware (mps2-an386) built with `secoc`: its serial link under its fixed measuring key.
const FIRMWARE_KEY: Key = *b"measurement only";

/// The firmware built with `secoc` (`cd firmware && cargo build --release --features secoc
/// --target-dir target/secoc`) under QEMU, behind `serve --controller board=tcp:...,key=FILE`
/// with the board's key: its task is accomplished, once, every frame of the board's taken and
/// none dropped. Skipped, saying so, where QEMU or that image is missing (CI builds the image
/// without `secoc` only).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_firmware_under_qemu_answers_through_the_gateway_under_its_key() {
    let image = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../firmware/target/secoc/thumbv7em-none-eabihf/release/rae-firmware");
    let qemu = Command::new("qemu-system-arm")
        .arg("--version")
        .stdout(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !qemu || !image.exists() {
        eprintln!(
            "skipped: no qemu-system-arm, or no image at {}",
            image.display()
        );
        return;
    }
    let dir = std::env::temp_dir().join(format!("rae-gateway-fwkey-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (uart, listen) = (7541, "tcp/127.0.0.1:7542");
    let _qemu = common::Process(
        Command::new("qemu-system-arm")
            .args(["-M", "mps2-an386", "-display", "none", "-monitor", "none"])
            .args(["-semihosting-config", "enable=on,target=native"])
            .arg("-serial")
            .arg(format!(
                "tcp:127.0.0.1:{uart},server=on,wait=off,nodelay=on"
            ))
            .arg("-kernel")
            .arg(&image)
            .stdout(std::process::Stdio::null())
            .spawn()
            .expect("QEMU starts"),
    );
    std::thread::sleep(Duration::from_millis(300));
    let board = format!(
        "board=tcp:127.0.0.1:{uart},key={}",
        key_file(&dir, "board.key", &FIRMWARE_KEY)
    );
    let args = [
        "serve",
        "--controllers",
        "0",
        "--controller",
        &board,
        "--scenario",
        "known-position",
        "--seconds",
        "8",
        "--listen",
        listen,
    ];
    let (mut gateway, out) = common::start(&args, "gateway: serving 1 controllers");
    let c = rae_gateway::cli::config(None, "client", None, Some(listen)).unwrap();
    let session = zenoh::open(c).await.unwrap();
    tokio::time::sleep(Duration::from_millis(300)).await;
    let replies = common::ask(&session, "board", "fetch(r1, c1)", Duration::from_secs(8)).await;
    assert_eq!(replies.len(), 1, "{replies:?}");
    assert_eq!(replies[0]["outcome"], "accomplished", "{replies:?}");
    let lines: Vec<String> = out.lines().map(Result::unwrap).collect();
    let _ = gateway.0.wait();
    let line = lines
        .iter()
        .find(|l| l.starts_with("gateway: link board: "))
        .unwrap_or_else(|| panic!("{lines:?}"));
    eprintln!("{line}");
    assert!(
        line.ends_with(", forged 0, replayed 0") && !line.contains("authentic 0,"),
        "{line}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
