//! Four controllers on one CAN bus behind the gateway: the bus is rae-host's in-process
//! `VirtualBus`, reached by the gateway through an SLCAN adapter over TCP
//! (`--controller arm=slcan:tcp:127.0.0.1:PORT#1`, `#2` ...: one adapter shared by four links,
//! `connect::bus`), each controller a fetch engine free-running on a thread of this test at its
//! own node. A Zenoh client sends each a task at once: each ends once, accomplished. Then node 2
//! restarts mid-task (a new incarnation on the bus): its task is asked again and ends once, and
//! the other nodes' sessions go on untouched.

use domains::fetch::Domain as Fetch;
use embedded_can::nb::Can;
use rae_core::wire::link::Link;
use rae_core::wire::slcan::Slcan;
use rae_host::connect::bus::{controller_end, VirtualBus};
use rae_host::connect::port::Port;
use rae_host::remote::WallClock;
use rae_host::run::HostRae;
use serde_json::json;
use std::io::{BufRead, BufReader};
use std::net::TcpListener;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

mod common;
/// The gateway's process, ended when the test ends.
use common::Process as Gateway;

const NAMES: [&str; 4] = ["arm", "base", "grip", "lift"];

/// An SLCAN adapter on `bus`, served to the next connection to a local port until `stop`.
fn adapter(bus: &VirtualBus, stop: Arc<AtomicBool>) -> u16 {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    let mut node = bus.attach_all();
    std::thread::spawn(move || {
        let (stream, _) = listener.accept().unwrap();
        // Reads that wait a moment, buffered, as rae-host reads an adapter.
        stream
            .set_read_timeout(Some(Duration::from_millis(1)))
            .unwrap();
        stream.set_nodelay(true).unwrap();
        let mut slcan = Slcan::plain(Port::new(stream));
        while !stop.load(Ordering::Relaxed) {
            let mut quiet = true;
            while let Ok(f) = slcan.receive() {
                let _ = node.transmit(&f);
                quiet = false;
            }
            while let Ok(f) = node.receive() {
                let _ = slcan.transmit(&f);
                quiet = false;
            }
            if quiet {
                std::thread::sleep(Duration::from_micros(300));
            }
        }
    });
    port
}

/// Controller `node`'s engine on `bus`, free-running until stopped.
struct Engine {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Engine {
    fn boot(bus: &VirtualBus, node: u8, incarnation: u16) -> Engine {
        let stop = Arc::new(AtomicBool::new(false));
        let s = stop.clone();
        let end = controller_end(bus, node);
        let thread = std::thread::spawn(move || {
            let mut link: Link<Fetch, _, 32> =
                Link::new(end).with_session(incarnation).with_silence(100);
            let mut engine = HostRae::<Fetch>::with_default_timeout(Default::default(), 50);
            let mut clock = WallClock::new();
            let _ = link.hello();
            while !s.load(Ordering::Relaxed) {
                link.pump();
                if rae_core::wire::free::Clock::tick(&mut clock) {
                    engine.step(&mut link, &mut ());
                    link.tick();
                } else {
                    std::thread::sleep(Duration::from_micros(300));
                }
            }
        });
        Engine {
            stop,
            thread: Some(thread),
        }
    }

    /// Stops the engine at once; its node leaves the bus with what it had.
    fn halt(mut self) {
        self.stop.store(true, Ordering::Relaxed);
        self.thread.take().unwrap().join().unwrap();
    }
}

impl Drop for Engine {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn four_controllers_on_one_can_bus_each_end_their_tasks_once_across_a_nodes_restart() {
    let bus = VirtualBus::new();
    let stop = Arc::new(AtomicBool::new(false));
    let port = adapter(&bus, stop.clone());
    let mut engines: Vec<Option<Engine>> = (1..=4)
        .map(|n| Some(Engine::boot(&bus, n, 40 + u16::from(n))))
        .collect();
    let listen = "tcp/127.0.0.1:7501";
    let mut args: Vec<String> = [
        "serve",
        "--controllers",
        "0",
        "--scenario",
        "known-position",
    ]
    .map(String::from)
    .into();
    args.extend(["--listen".into(), listen.into()]);
    for (k, name) in NAMES.iter().enumerate() {
        args.push("--controller".into());
        args.push(format!("{name}=slcan:tcp:127.0.0.1:{port}#{}", k + 1));
    }
    let mut child = Command::new(env!("CARGO_BIN_EXE_rae-gateway"))
        .args(&args)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let _gateway = Gateway(child);
    assert!(line.starts_with("gateway: serving 4 controllers"), "{line}");
    let c = rae_gateway::cli::config(None, "client", None, Some(listen)).unwrap();
    let session = zenoh::open(c).await.unwrap();
    let commands: Arc<Mutex<u32>> = Arc::default();
    let n = commands.clone();
    let _sub = session
        .declare_subscriber("rae/base/commands")
        .callback(move |_| *n.lock().unwrap() += 1)
        .await
        .unwrap();
    tokio::time::sleep(Duration::from_millis(500)).await;

    let asks: Vec<_> = NAMES
        .iter()
        .map(|r| {
            let s = session.clone();
            tokio::spawn(async move {
                (
                    r,
                    common::ask(&s, r, "fetch(r1, c1)", Duration::from_secs(30)).await,
                )
            })
        })
        .collect();
    for a in asks {
        let (robot, replies) = a.await.unwrap();
        assert_eq!(replies.len(), 1, "{robot}: {replies:?}");
        assert_eq!(replies[0]["robot"], json!(robot));
        assert_eq!(
            replies[0]["outcome"],
            json!("accomplished"),
            "{robot}: {}",
            replies[0]
        );
    }

    // Node 2 (`base`) restarts at its next task's first command.
    let before = *commands.lock().unwrap();
    let s = session.clone();
    let asked = tokio::spawn(async move {
        common::ask(&s, "base", "fetch(r1, c2)", Duration::from_secs(30)).await
    });
    let deadline = Instant::now() + Duration::from_secs(10);
    while *commands.lock().unwrap() == before && Instant::now() < deadline {
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    assert!(*commands.lock().unwrap() > before, "base acts");
    engines[1].take().unwrap().halt();
    engines[1] = Some(Engine::boot(&bus, 2, 99));
    // Meanwhile another node's task goes on as before.
    let other = common::ask(&session, "lift", "fetch(r1, c2)", Duration::from_secs(30)).await;
    let replies = asked.await.unwrap();
    assert_eq!(replies.len(), 1, "base across its restart: {replies:?}");
    assert_eq!(
        replies[0]["task"],
        json!({"task": "fetch", "args": ["r1", "c2"]})
    );
    assert_eq!(other.len(), 1, "lift: {other:?}");
    assert!(other[0]["outcome"].is_string());
    assert_eq!(bus.stats().lost + bus.stats().overrun, 0);
    stop.store(true, Ordering::Relaxed);
}
