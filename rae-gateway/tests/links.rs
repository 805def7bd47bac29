//! Controllers over real links behind the gateway: `rae-gateway serve` with two engines in
//! process and two boards reached over TCP (`--controller b1=tcp:...`), each board an engine
//! free-running on a thread of this test over a socket of its own, as a board's firmware runs
//! over its UART. A board restarted mid-task (its engine gone, a new incarnation on the same
//! port): its task is asked again and ends, once. Every other controller's task: one
//! outcome each. A board gone for good mid-task: its task ends with the named failure
//! `engine restarted`, once. Five tasks, five outcomes on `outcomes`, none twice.

use domains::fetch::Domain as Fetch;
use rae_core::wire::link::Link;
use rae_core::wire::serial::Serial;
use rae_host::remote::{StdIo, WallClock};
use rae_host::run::HostRae;
use serde_json::{json, Value};
use std::io::{BufRead, BufReader};
use std::net::{TcpListener, TcpStream};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};
use zenoh::query::ConsolidationMode;

mod common;
/// The gateway's process, ended when the test ends.
use common::Process as Gateway;

/// A simulated board: the fetch engine free-running on a thread (a step every 10 ms, as the
/// firmware), its link over the next connection to `listener`, until stopped.
struct Board {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Board {
    fn boot(listener: Arc<TcpListener>, incarnation: u16) -> Board {
        let stop = Arc::new(AtomicBool::new(false));
        let s = stop.clone();
        let thread = std::thread::spawn(move || {
            let stream = loop {
                match listener.accept() {
                    Ok((stream, _)) => break stream,
                    Err(_) if s.load(Ordering::Relaxed) => return,
                    Err(_) => std::thread::sleep(Duration::from_millis(5)),
                }
            };
            run(stream, incarnation, &s);
        });
        Board {
            stop,
            thread: Some(thread),
        }
    }

    /// Stops the engine at once: its socket closes, what it had is gone.
    fn halt(mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            t.join().unwrap();
        }
    }
}

impl Drop for Board {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

fn run(stream: TcpStream, incarnation: u16, stop: &AtomicBool) {
    stream.set_nonblocking(true).unwrap();
    stream.set_nodelay(true).unwrap();
    let serial: Serial<StdIo<TcpStream>, 64> = Serial::new(StdIo::new(stream));
    let mut link: Link<Fetch, _, 32> = Link::new(serial)
        .with_session(incarnation)
        .with_silence(100);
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
}

fn listener() -> (Arc<TcpListener>, u16) {
    let l = TcpListener::bind("127.0.0.1:0").unwrap();
    l.set_nonblocking(true).unwrap();
    let port = l.local_addr().unwrap().port();
    (Arc::new(l), port)
}

fn gateway(listen: &str, boards: &[(&str, u16)]) -> Gateway {
    let mut args = vec![
        "serve".to_string(),
        "--controllers".into(),
        "2".into(),
        "--scenario".into(),
        "known-position".into(),
        "--listen".into(),
        listen.into(),
    ];
    for (name, port) in boards {
        args.push("--controller".into());
        args.push(format!("{name}=tcp:127.0.0.1:{port}"));
    }
    let mut child = Command::new(env!("CARGO_BIN_EXE_rae-gateway"))
        .args(&args)
        .stdout(Stdio::piped())
        .spawn()
        .expect("the gateway starts");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let robots = 2 + boards.len();
    assert!(
        line.starts_with(&format!("gateway: serving {robots} controllers")),
        "{line}"
    );
    Gateway(child)
}

async fn client(listen: &str) -> zenoh::Session {
    let c = rae_gateway::cli::config(None, "client", None, Some(listen)).unwrap();
    zenoh::open(c).await.unwrap()
}

/// The replies to `task` sent as a query to `robot`: each outcome, or the error's text.
async fn ask(session: &zenoh::Session, robot: &str, task: &str) -> Vec<Result<Value, String>> {
    let replies = session
        .get(format!("rae/{robot}/tasks"))
        .payload(task)
        .consolidation(ConsolidationMode::None)
        .timeout(Duration::from_secs(30))
        .await
        .unwrap();
    let mut got = Vec::new();
    while let Ok(r) = replies.recv_async().await {
        got.push(match r.result() {
            Ok(s) => Ok(serde_json::from_str(&s.payload().try_to_string().unwrap()).unwrap()),
            Err(e) => Err(e.payload().try_to_string().unwrap().into_owned()),
        });
    }
    got
}

/// Collects what comes on `key` as JSON.
async fn collect(session: &zenoh::Session, key: &str) -> (Arc<Mutex<Vec<Value>>>, impl Drop) {
    let got: Arc<Mutex<Vec<Value>>> = Arc::default();
    let g = got.clone();
    let sub = session
        .declare_subscriber(key.to_string())
        .callback(move |s| {
            let v = serde_json::from_str(&s.payload().try_to_string().unwrap()).unwrap();
            g.lock().unwrap().push(v);
        })
        .await
        .unwrap();
    (got, sub)
}

/// Waits until `f` holds, for at most `secs`.
async fn until(secs: u64, mut f: impl FnMut() -> bool) -> bool {
    let deadline = Instant::now() + Duration::from_secs(secs);
    while Instant::now() < deadline {
        if f() {
            return true;
        }
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    f()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn boards_over_tcp_and_engines_in_process_each_end_every_task_once_across_a_reset() {
    let listen = "tcp/127.0.0.1:7481";
    let (l1, p1) = listener();
    let (l2, p2) = listener();
    let b1 = Board::boot(l1.clone(), 11);
    let b2 = Board::boot(l2.clone(), 21);
    let _gateway = gateway(listen, &[("b1", p1), ("b2", p2)]);
    let session = client(listen).await;
    let (outcomes, _o) = collect(&session, "rae/*/outcomes").await;
    let (commands, _c) = collect(&session, "rae/b1/commands").await;
    let (commands2, _c2) = collect(&session, "rae/b2/commands").await;
    tokio::time::sleep(Duration::from_millis(500)).await;

    // b1 restarted mid-task: stopped at its first command, booted again (a new incarnation)
    // on the same port. The gateway dials it again, its endpoint asks the open task again,
    // and the new engine accomplishes it: one outcome.
    let reset = session.clone();
    let asked = tokio::spawn(async move { ask(&reset, "b1", "fetch(r1, c1)").await });
    assert!(
        until(10, || !commands.lock().unwrap().is_empty()).await,
        "b1 acts"
    );
    b1.halt();
    let _b1 = Board::boot(l1.clone(), 12);
    let replies = asked.await.unwrap();
    assert_eq!(replies.len(), 1, "b1 after its reset: {replies:?}");
    let r = replies[0].as_ref().unwrap();
    assert_eq!(r["task"], json!({"task": "fetch", "args": ["r1", "c1"]}));
    // What the new engine makes of it depends on how far the old one got (the world moved on:
    // a command done before the halt stays done): an end, once.
    assert!(
        ["accomplished", "failed to accomplish", "failed to address"]
            .contains(&r["outcome"].as_str().unwrap_or("")),
        "b1 across its reset: {r}"
    );
    assert!(
        commands
            .lock()
            .unwrap()
            .iter()
            .any(|c| c["command"] == json!("take")),
        "b1's commands in the domain's names: {:?}",
        commands.lock().unwrap()
    );

    // One task to each of the others, all at once: each answered once, by its own robot.
    const ROBOTS: [&str; 3] = ["robot0", "robot1", "b2"];
    let asks: Vec<_> = ROBOTS
        .iter()
        .map(|r| {
            let s = session.clone();
            tokio::spawn(async move { (r, ask(&s, r, "fetch(r1, c1)").await) })
        })
        .collect();
    for a in asks {
        let (robot, replies) = a.await.unwrap();
        assert_eq!(replies.len(), 1, "{robot}: {replies:?}");
        let r = replies[0].as_ref().unwrap();
        assert_eq!(r["robot"], json!(robot));
        assert_eq!(r["outcome"], json!("accomplished"), "{robot}: {r}");
    }

    // b2 gone for good mid-task (its port closed too): its task ends with a named failure.
    let n = commands2.lock().unwrap().len();
    let gone = session.clone();
    let asked = tokio::spawn(async move { ask(&gone, "b2", "fetch(r1, c3)").await });
    assert!(
        until(10, || commands2.lock().unwrap().len() > n).await,
        "b2 acts"
    );
    b2.halt();
    drop(l2);
    let replies = asked.await.unwrap();
    assert_eq!(replies.len(), 1, "b2 gone: {replies:?}");
    let r = replies[0].as_ref().unwrap();
    assert_eq!(r["outcome"], json!("failed to accomplish"), "{r}");
    assert_eq!(r["why"], json!("engine restarted"), "{r}");

    // Five tasks, five outcomes on `outcomes`, none twice.
    tokio::time::sleep(Duration::from_millis(300)).await;
    let outcomes = outcomes.lock().unwrap();
    let mut seen: Vec<(String, String)> = outcomes
        .iter()
        .map(|o| (o["robot"].to_string(), o["task"].to_string()))
        .collect();
    assert_eq!(seen.len(), 5, "{outcomes:?}");
    seen.sort();
    seen.dedup();
    assert_eq!(seen.len(), 5, "an outcome twice: {outcomes:?}");
}
