//! A subscriber that stops reading mid-run: `rae-gateway follow` of every robot's outcomes in
//! a process of its own, its socket's receive buffer small, stopped with SIGSTOP while eight
//! other clients' queries go round, each task with an id of 8 KiB (it comes back in the
//! outcome: so the gateway's queue to the follower, 2 batches of 64 KiB, and the sockets'
//! buffers fill within a second even in a debug build). Its outcomes back up in
//! the gateway's link to it; the other clients' round trips must go on as before: none waits
//! a second, and every half second of the stall has round trips ended.

use std::io::BufRead;
use std::process::Command;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use zenoh::query::ConsolidationMode;

mod common;

/// Clients, each with one query in flight at a time.
const CLIENTS: usize = 8;
/// How long the clients run before the follower is stopped, and after.
const BEFORE: Duration = Duration::from_secs(2);
const STALLED: Duration = Duration::from_secs(8);
/// The bytes of each task's id.
const ID: usize = 8192;

fn signal(pid: u32, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &pid.to_string()])
        .status()
        .is_ok_and(|s| s.success());
    assert!(ok, "kill {sig} {pid}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_follower_that_stops_reading_holds_no_other_clients_round_trips_back() {
    let listen = "tcp/127.0.0.1:7501";
    let args = ["serve", "--controllers", "4", "--listen", listen];
    let (_gateway, _out) = common::start(&args, "gateway: serving 4 controllers");
    let small = format!("{listen}#so_rcvbuf=4096");
    let args = ["follow", "rae/*/outcomes", "--connect", &small];
    let (follower, out) = common::start(&args, "follow: rae/*/outcomes");
    // Its lines are read here until it stops: a full pipe would stop it before its time.
    let followed = Arc::new(AtomicU64::new(0));
    let f = followed.clone();
    std::thread::spawn(move || {
        for _ in out.lines().map_while(Result::ok) {
            f.fetch_add(1, Ordering::Relaxed);
        }
    });

    let c = rae_gateway::cli::config(None, "client", None, Some(listen)).unwrap();
    let session = zenoh::open(c).await.unwrap();
    tokio::time::sleep(Duration::from_millis(300)).await;
    let start = Instant::now();
    let end = start + BEFORE + STALLED;
    let clients: Vec<_> = (0..CLIENTS)
        .map(|k| {
            let session = session.clone();
            tokio::spawn(async move {
                // (when it was sent, how long it took, how many replies)
                let mut trips = Vec::new();
                let pad = "x".repeat(ID);
                while Instant::now() < end {
                    let id = format!("{k}-{}-{pad}", trips.len());
                    let task = serde_json::json!({"task": "fetch", "args": ["r1", "c1"], "id": id});
                    let sent = Instant::now();
                    let replies = session
                        .get(format!("rae/robot{}/tasks", k % 4))
                        .payload(task.to_string())
                        .consolidation(ConsolidationMode::None)
                        .timeout(Duration::from_secs(10))
                        .await
                        .unwrap();
                    let mut n = 0;
                    while replies.recv_async().await.is_ok() {
                        n += 1;
                    }
                    trips.push((sent - start, sent.elapsed(), n));
                }
                trips
            })
        })
        .collect();
    tokio::time::sleep(BEFORE).await;
    let before = followed.load(Ordering::Relaxed);
    signal(follower.0.id(), "-STOP");
    let mut trips = Vec::new();
    for c in clients {
        trips.extend(c.await.unwrap());
    }
    signal(follower.0.id(), "-CONT");

    let ms = |d: Duration| d.as_secs_f64() * 1000.0;
    type Trip = (Duration, Duration, usize);
    let (early, stalled): (Vec<&Trip>, Vec<&Trip>) = trips.iter().partition(|t| t.0 < BEFORE);
    let worst = |v: &[&Trip]| v.iter().map(|t| t.1).max().unwrap();
    let mut late: Vec<Duration> = stalled.iter().map(|t| t.1).collect();
    late.sort();
    let p99 = late[late.len() * 99 / 100];
    eprintln!(
        "stall: before, {} round trips in {BEFORE:?} (worst {:.1} ms), the follower read {before}; \
         follower stopped, {} in {STALLED:?}, p99 {:.1} ms, worst {:.1} ms",
        early.len(),
        ms(worst(&early)),
        stalled.len(),
        ms(p99),
        ms(worst(&stalled)),
    );
    assert!(before > 0, "the follower followed before it was stopped");
    assert!(
        trips.iter().all(|t| t.2 == 1),
        "a query with no reply, or two"
    );
    assert!(
        worst(&stalled) < Duration::from_secs(1),
        "a round trip waited for the stopped follower: {:.1} ms",
        ms(worst(&stalled))
    );
    // Every half second of the stall saw round trips end.
    let halves = (STALLED.as_millis() / 500) as usize;
    let mut ended = vec![0; halves];
    for t in &stalled {
        let at = (t.0 + t.1).saturating_sub(BEFORE).as_millis() as usize / 500;
        if let Some(e) = ended.get_mut(at) {
            *e += 1;
        }
    }
    assert!(
        ended.iter().all(|&n| n > 0),
        "half seconds of the stall with no round trip ended: {ended:?}"
    );
}
