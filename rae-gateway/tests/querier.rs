//! A querier that stops reading mid-run: a Zenoh client in a process of its own (this test's
//! binary run again as it, `RAE_QUERIER` set), its socket's receive buffer small, keeping
//! [`WAYS`] task queries in flight, each with an id of [`ID`] bytes (it comes back in the
//! reply, so its replies fill the sockets' buffers and Zenoh's queue to it at once), stopped
//! with SIGSTOP while four other clients' queries go round, and let go again before Zenoh's
//! `wait_before_close` (5 s) would close its link. The others' round trips must go on (none
//! waits a second, every half second of the stall has round trips ended); when it resumes,
//! each of its queries has exactly one reply, and the gateway ended every task it took once.

use std::io::BufRead;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use zenoh::query::ConsolidationMode;

mod common;

/// The stopped querier's queries in flight at once.
const WAYS: usize = 32;
/// The bytes of each of its tasks' ids.
const ID: usize = 32 * 1024;
/// The other clients, each with one query in flight at a time.
const CLIENTS: usize = 4;
const BEFORE: Duration = Duration::from_millis(1500);
const STALLED: Duration = Duration::from_secs(3);
const AFTER: Duration = Duration::from_millis(1500);

fn signal(pid: u32, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &pid.to_string()])
        .status()
        .is_ok_and(|s| s.success());
    assert!(ok, "kill {sig} {pid}");
}

/// Round trips through `session` to `robot`'s tasks, one at a time, until `end`, each task's
/// id `name-N-pad` of `pad` bytes: (when each was sent, how long it took, its replies).
async fn trips(
    session: zenoh::Session,
    robot: String,
    name: String,
    pad: usize,
    end: Instant,
    start: Instant,
) -> Vec<(Duration, Duration, usize)> {
    let pad = "x".repeat(pad);
    let mut trips = Vec::new();
    while Instant::now() < end {
        let id = format!("{name}-{}-{pad}", trips.len());
        let task = serde_json::json!({"task": "fetch", "args": ["r1", "c1"], "id": id});
        let sent = Instant::now();
        let replies = session
            .get(format!("rae/{robot}/tasks"))
            .payload(task.to_string())
            .consolidation(ConsolidationMode::None)
            .timeout(Duration::from_secs(15))
            .await
            .unwrap();
        let mut n = 0;
        while let Ok(r) = replies.recv_async().await {
            n += usize::from(r.result().is_ok());
        }
        trips.push((sent - start, sent.elapsed(), n));
    }
    trips
}

/// The querier's process: its queries until its clock (which runs on while it is stopped)
/// passes the whole run, then a line `querier: trips T, one reply O`.
async fn querier(connect: &str) {
    let c = rae_gateway::cli::config(None, "client", None, Some(connect)).unwrap();
    let session = zenoh::open(c).await.unwrap();
    let start = Instant::now();
    let end = start + BEFORE + STALLED + AFTER;
    let ways: Vec<_> = (0..WAYS)
        .map(|w| {
            let robot = format!("robot{}", w % 4);
            tokio::spawn(trips(
                session.clone(),
                robot,
                format!("q{w}"),
                ID,
                end,
                start,
            ))
        })
        .collect();
    println!("querier: asking");
    let mut all = Vec::new();
    for w in ways {
        all.extend(w.await.unwrap());
    }
    let one = all.iter().filter(|t| t.2 == 1).count();
    // Its queries in flight at the stop, their replies read only after it.
    let held = all.iter().filter(|t| t.1 > STALLED / 2).count();
    println!("querier: trips {}, one reply {one}, held {held}", all.len());
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_querier_that_stops_reading_holds_no_other_clients_round_trips_back() {
    if let Ok(connect) = std::env::var("RAE_QUERIER") {
        return querier(&connect).await;
    }
    let listen = "tcp/127.0.0.1:7561";
    let seconds = "12";
    let args = [
        "serve",
        "--controllers",
        "4",
        "--listen",
        listen,
        "--seconds",
        seconds,
    ];
    let (mut gateway, out) = common::start(&args, "gateway: serving 4 controllers");
    let lines = std::thread::spawn(move || out.lines().map_while(Result::ok).collect::<Vec<_>>());

    let c = rae_gateway::cli::config(None, "client", None, Some(listen)).unwrap();
    let session = zenoh::open(c).await.unwrap();
    let mut q = common::Process(
        Command::new(std::env::current_exe().unwrap())
            .args(["--exact", "--nocapture"])
            .arg("a_querier_that_stops_reading_holds_no_other_clients_round_trips_back")
            .env("RAE_QUERIER", format!("{listen}#so_rcvbuf=4096"))
            .stdout(Stdio::piped())
            .spawn()
            .unwrap(),
    );
    let mut said = std::io::BufReader::new(q.0.stdout.take().unwrap()).lines();
    let asking = said
        .by_ref()
        .map_while(Result::ok)
        .any(|l| l == "querier: asking");
    assert!(asking, "the querier started");
    let start = Instant::now();
    let end = start + BEFORE + STALLED + AFTER;
    let clients: Vec<_> = (0..CLIENTS)
        .map(|k| {
            let robot = format!("robot{}", k % 4);
            tokio::spawn(trips(
                session.clone(),
                robot,
                format!("c{k}"),
                16,
                end,
                start,
            ))
        })
        .collect();
    tokio::time::sleep(BEFORE).await;
    signal(q.0.id(), "-STOP");
    tokio::time::sleep(STALLED).await;
    signal(q.0.id(), "-CONT");
    let mut trips = Vec::new();
    for c in clients {
        trips.extend(c.await.unwrap());
    }
    // Read to its end (its test harness's lines too, so that none meets a closed pipe).
    let said: Vec<String> = said.map_while(Result::ok).collect();
    let last = said
        .iter()
        .find(|l| l.starts_with("querier: trips"))
        .expect("the querier's count")
        .clone();
    let _ = q.0.wait();
    let _ = gateway.0.wait();
    let lines = lines.join().unwrap();

    let ms = |d: Duration| d.as_secs_f64() * 1000.0;
    type Trip = (Duration, Duration, usize);
    let during = |t: &&Trip| t.0 >= BEFORE && t.0 < BEFORE + STALLED;
    let stalled: Vec<&Trip> = trips.iter().filter(during).collect();
    let worst = stalled.iter().map(|t| t.1).max().unwrap();
    eprintln!(
        "querier: {} round trips of the others, {} sent during the stall, worst of those {:.1} ms; \
         {last}",
        trips.len(),
        stalled.len(),
        ms(worst)
    );
    for l in &lines {
        eprintln!("{l}");
    }
    let mut by_half = vec![(0usize, Duration::ZERO); 12];
    for t in &trips {
        let h = &mut by_half[(t.0.as_millis() as usize / 500).min(11)];
        h.0 += 1;
        h.1 = h.1.max(t.1);
    }
    eprintln!("querier: the others' round trips sent each half second (count, worst): {by_half:?}");
    assert!(
        trips.iter().all(|t| t.2 == 1),
        "a query with no reply, or two"
    );
    assert!(
        worst < Duration::from_secs(1),
        "a round trip waited for the stopped querier: {:.1} ms",
        ms(worst)
    );
    let halves = (STALLED.as_millis() / 500) as usize;
    let mut ended = vec![0; halves];
    let ending = |t: &&Trip| t.0 + t.1 > BEFORE && t.0 < BEFORE + STALLED;
    for t in trips.iter().filter(ending) {
        let at = (t.0 + t.1).saturating_sub(BEFORE).as_millis() as usize / 500;
        if let Some(e) = ended.get_mut(at) {
            *e += 1;
        }
    }
    assert!(
        ended.iter().all(|&n| n > 0),
        "half seconds of the stall with no round trip ended: {ended:?}"
    );
    // The querier's every query answered once, after it resumed.
    let n: Vec<usize> = last
        .split(|c: char| !c.is_ascii_digit())
        .filter_map(|w| w.parse().ok())
        .collect();
    assert!(n[0] > WAYS && n[0] == n[1], "{last}");
    assert!(n[2] > 0, "none of its replies waited for it: {last}");
    // Every task the gateway took ended once.
    let counts = lines
        .iter()
        .find(|l| l.starts_with("gateway: tasks "))
        .unwrap_or_else(|| panic!("{lines:?}"));
    let c: Vec<u64> = counts
        .split(|c: char| !c.is_ascii_digit())
        .filter_map(|w| w.parse().ok())
        .collect();
    assert_eq!(c[0], c[1], "tasks taken and outcomes: {counts}");
    assert!(c[0] as usize >= trips.len() + n[0], "{counts}");
}
