//! A keyed link across a gateway restart (issue 23, items 4 and 6): a board that keeps its
//! freshness counters (as rae-core's `wire::auth` asks of a deployed board) behind `serve
//! --controller b=tcp:...,key=FILE`. The first gateway talks with it, and is killed; a second,
//! started on the same key file, resumes its counters from the link's freshness file
//! (`FILE.fresh`), so the board takes its frames and its task is accomplished, once. The frames
//! the first gateway sent, played to the board again afterwards, are all refused (replayed, or
//! forged under the old session's key), and none reaches its engine.

use domains::fetch::Domain as Fetch;
use rae_core::wire::auth::{AuthCounters, Authenticated, Freshness, Key};
use rae_core::wire::link::Link;
use rae_core::wire::serial::Serial;
use rae_host::remote::{StdIo, WallClock};
use rae_host::run::HostRae;
use std::collections::VecDeque;
use std::io::{BufRead, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

mod common;

const KEY: Key = *b"a board's own 16";

/// The board's serial line: whichever gateway is connected to its socket now (the next one is
/// taken when the last one's connection ends), the bytes the first one sent recorded, and bytes
/// put in by the test read before the line's.
struct Line {
    listener: TcpListener,
    stream: Option<TcpStream>,
    connections: usize,
    record: Arc<Mutex<Vec<u8>>>,
    inject: Arc<Mutex<VecDeque<u8>>>,
}

impl Read for Line {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let blocked = || Err(std::io::ErrorKind::WouldBlock.into());
        {
            let mut inject = self.inject.lock().unwrap();
            if !inject.is_empty() {
                let n = buf.len().min(inject.len());
                for (b, i) in buf.iter_mut().zip(inject.drain(..n)) {
                    *b = i;
                }
                return Ok(n);
            }
        }
        if self.stream.is_none() {
            let Ok((s, _)) = self.listener.accept() else {
                return blocked();
            };
            s.set_nonblocking(true)?;
            s.set_nodelay(true)?;
            self.stream = Some(s);
            self.connections += 1;
        }
        let stream = self.stream.as_mut().unwrap();
        match stream.read(buf) {
            Ok(0) => {
                self.stream = None;
                blocked()
            }
            Ok(n) => {
                if self.connections == 1 {
                    self.record.lock().unwrap().extend_from_slice(&buf[..n]);
                }
                Ok(n)
            }
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => Err(e),
            Err(_) => {
                self.stream = None;
                blocked()
            }
        }
    }
}

impl Write for Line {
    // With no gateway on the line, what the board says is lost, as on a serial line.
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.stream {
            Some(s) => match s.write(buf) {
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => Err(e),
                Err(_) => Ok(buf.len()),
                Ok(n) => Ok(n),
            },
            None => Ok(buf.len()),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn gateway(port: u16, key: &str, listen: &str, seconds: &str) -> common::Process {
    let board = format!("b=tcp:127.0.0.1:{port},key={key}");
    let args = [
        "serve",
        "--controllers",
        "0",
        "--controller",
        &board,
        "--scenario",
        "known-position",
        "--seconds",
        seconds,
        "--threads",
        "0",
        "--listen",
        listen,
    ];
    let (p, out) = common::start(&args, "gateway: serving 1 controllers");
    // Its output read on, so that it never waits on a full pipe.
    std::thread::spawn(move || out.lines().for_each(drop));
    p
}

/// Waits up to 5 s for `ok` of the board's counters.
fn wait_for(counts: &Mutex<AuthCounters>, ok: impl Fn(AuthCounters) -> bool) -> AuthCounters {
    let end = Instant::now() + Duration::from_secs(5);
    loop {
        let c = *counts.lock().unwrap();
        if ok(c) || Instant::now() > end {
            return c;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_restarted_gateway_resumes_a_keyed_links_freshness_and_old_frames_stay_refused() {
    let dir = std::env::temp_dir().join(format!("rae-gateway-fresh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let key = {
        use std::os::unix::fs::PermissionsExt;
        let path = dir.join("b.key");
        let hex: String = KEY.iter().map(|b| format!("{b:02x}")).collect();
        std::fs::write(&path, hex).unwrap();
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o600)).unwrap();
        path.display().to_string()
    };
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    listener.set_nonblocking(true).unwrap();
    let port = listener.local_addr().unwrap().port();
    let record: Arc<Mutex<Vec<u8>>> = Arc::default();
    let inject: Arc<Mutex<VecDeque<u8>>> = Arc::default();
    let counts: Arc<Mutex<AuthCounters>> = Arc::default();
    let stop = Arc::new(AtomicBool::new(false));
    // The board: one engine, one link under the key, its counters kept for its whole run while
    // gateways come and go on its line.
    let board = {
        let line = Line {
            listener,
            stream: None,
            connections: 0,
            record: record.clone(),
            inject: inject.clone(),
        };
        let (counts, stop) = (counts.clone(), stop.clone());
        std::thread::spawn(move || {
            let serial: Serial<StdIo<Line>, 64> = Serial::new(StdIo::new(line));
            let auth = Authenticated::new(serial, KEY, 0, 1, Freshness::default());
            let mut link: Link<Fetch, _, 32> = Link::new(auth).with_session(41).with_silence(100);
            let mut engine = HostRae::<Fetch>::with_default_timeout(Default::default(), 50);
            let mut clock = WallClock::new();
            let _ = link.hello();
            while !stop.load(Ordering::Relaxed) {
                link.pump();
                if rae_core::wire::free::Clock::tick(&mut clock) {
                    engine.step(&mut link, &mut ());
                    link.tick();
                }
                *counts.lock().unwrap() = link.transport().counters();
                std::thread::sleep(Duration::from_micros(300));
            }
        })
    };

    // The first gateway: the link's session opened and frames taken both ways; then killed.
    let first = gateway(port, &key, "tcp/127.0.0.1:7551", "30");
    let before = wait_for(&counts, |c| c.authentic >= 20);
    assert!(
        before.authentic >= 20,
        "the board heard the first gateway: {before:?}"
    );
    drop(first);
    std::thread::sleep(Duration::from_millis(200));
    let fresh = std::fs::read_to_string(format!("{key}.fresh")).unwrap();
    assert!(fresh.starts_with("sent "), "{fresh}");

    // The second, on the same key file: its frames taken, its task accomplished once.
    let listen = "tcp/127.0.0.1:7552";
    let _second = gateway(port, &key, listen, "9");
    let c = rae_gateway::cli::config(None, "client", None, Some(listen)).unwrap();
    let session = zenoh::open(c).await.unwrap();
    let outcomes: Arc<Mutex<Vec<String>>> = Arc::default();
    let seen = outcomes.clone();
    let _sub = session
        .declare_subscriber("rae/b/outcomes")
        .callback(move |s| {
            seen.lock()
                .unwrap()
                .push(s.payload().try_to_string().unwrap().into())
        })
        .await
        .unwrap();
    tokio::time::sleep(Duration::from_millis(300)).await;
    let replies = common::ask(&session, "b", "fetch(r1, c1)", Duration::from_secs(8)).await;
    assert_eq!(replies.len(), 1, "{replies:?}");
    assert_eq!(replies[0]["outcome"], "accomplished", "{replies:?}");
    tokio::time::sleep(Duration::from_millis(300)).await;
    assert_eq!(
        outcomes.lock().unwrap().len(),
        1,
        "{:?}",
        outcomes.lock().unwrap()
    );
    // Every frame the board had then was authentic: the second gateway sent none the board
    // had taken from the first.
    let after = *counts.lock().unwrap();
    assert!(after.authentic > before.authentic, "{after:?}");
    assert_eq!((after.forged, after.replayed), (0, 0), "{after:?}");

    // The first gateway's frames, whole ones, played to the board again (after a delimiter,
    // so that none runs into a frame of the second's): each one refused.
    let mut old = record.lock().unwrap().clone();
    let end = old.iter().rposition(|&b| b == 0).expect("frames recorded");
    old.truncate(end + 1);
    let frames = old.iter().filter(|&&b| b == 0).count() as u32;
    {
        let mut inject = inject.lock().unwrap();
        inject.push_back(0);
        inject.extend(old);
    }
    let refused = wait_for(&counts, |c| c.forged + c.replayed >= frames);
    assert_eq!(
        refused.forged + refused.replayed,
        frames,
        "{frames} frames: {refused:?}"
    );
    assert!(
        refused.replayed > 0,
        "the old hellos are replays: {refused:?}"
    );
    // Every one of them stopped at the MAC, before the board's session: no outcome more.
    tokio::time::sleep(Duration::from_millis(200)).await;
    assert_eq!(
        outcomes.lock().unwrap().len(),
        1,
        "{:?}",
        outcomes.lock().unwrap()
    );
    stop.store(true, Ordering::Relaxed);
    board.join().unwrap();
    let _ = std::fs::remove_dir_all(&dir);
}
