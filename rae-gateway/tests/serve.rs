//! The gateway as a client sees it: `rae-gateway serve` with 4 controllers in its own process,
//! and Zenoh clients over loopback that send tasks as queries and as puts, one of them gone
//! before its task ends. Every task has exactly one outcome, on `outcomes` and (for a query)
//! as its reply; a task the gateway cannot read reaches no controller. A flooded robot refuses
//! as `busy` past its bound; a journal's tasks end once after a restart; and a campaign of
//! gateway kills and clients gone, at seeded times, loses, doubles and hangs nothing.

use serde_json::{json, Value};
use std::collections::HashMap;
use std::io::{BufRead, BufReader};
use std::process::{ChildStdout, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use zenoh::query::ConsolidationMode;

mod common;
/// The gateway's process, ended when the test ends.
use common::Process as Gateway;

const ROBOTS: usize = 4;

fn gateway(listen: &str) -> Gateway {
    gateway_with(listen, &[]).0
}

/// The gateway with `extra` arguments, once it serves; its first line, and the rest of its
/// output.
fn gateway_with(listen: &str, extra: &[&str]) -> (Gateway, String, BufReader<ChildStdout>) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rae-gateway"))
        .args([
            "serve",
            "--controllers",
            &ROBOTS.to_string(),
            "--listen",
            listen,
        ])
        .args(extra)
        .stdout(Stdio::piped())
        .spawn()
        .expect("the gateway starts");
    let mut line = String::new();
    let mut out = BufReader::new(child.stdout.take().unwrap());
    out.read_line(&mut line).unwrap();
    assert!(line.starts_with("gateway: serving 4 controllers"), "{line}");
    (Gateway(child), line, out)
}

async fn client(listen: &str) -> zenoh::Session {
    let c = rae_gateway::cli::config(None, "client", None, Some(listen)).unwrap();
    zenoh::open(c).await.unwrap()
}

/// The replies to a task sent as a query to `robot`.
async fn ask(session: &zenoh::Session, robot: usize, task: &str) -> Vec<Result<Value, String>> {
    let replies = session
        .get(format!("rae/robot{robot}/tasks"))
        .payload(task)
        .consolidation(ConsolidationMode::None)
        .timeout(Duration::from_secs(20))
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

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn every_task_to_four_controllers_has_exactly_one_outcome() {
    let listen = "tcp/127.0.0.1:7461";
    let _gateway = gateway(listen);
    let session = client(listen).await;
    let outcomes: Arc<Mutex<Vec<Value>>> = Arc::default();
    let o = outcomes.clone();
    let _sub = session
        .declare_subscriber("rae/*/outcomes")
        .callback(move |s| {
            let v = serde_json::from_str(&s.payload().try_to_string().unwrap()).unwrap();
            o.lock().unwrap().push(v);
        })
        .await
        .unwrap();
    let commands: Arc<Mutex<Vec<Value>>> = Arc::default();
    let c = commands.clone();
    let _commands = session
        .declare_subscriber("rae/robot2/commands")
        .callback(move |s| {
            let v = serde_json::from_str(&s.payload().try_to_string().unwrap()).unwrap();
            c.lock().unwrap().push(v);
        })
        .await
        .unwrap();
    // The gateway learns who listens (its publishers' matching status) over the link.
    tokio::time::sleep(Duration::from_millis(500)).await;

    // A client that sends a task and is gone before its outcome.
    let gone = client(listen).await;
    let _ = gone
        .get("rae/robot3/tasks")
        .payload(json!({"task": "fetch", "args": ["r1", "c3"], "id": "gone"}).to_string())
        .await
        .unwrap();
    gone.close().await.unwrap();

    // Puts, each with an id the outcome echoes.
    for robot in 0..ROBOTS {
        for (k, c) in ["c2", "c3"].iter().enumerate() {
            let id = format!("put-{robot}-{k}");
            let task = json!({"task": "fetch", "args": ["r1", c], "id": id});
            session
                .put(format!("rae/robot{robot}/tasks"), task.to_string())
                .await
                .unwrap();
        }
    }
    // Queries, all at once: each reply is the outcome of its own task.
    let asks: Vec<_> = (0..ROBOTS)
        .map(|robot| {
            let s = session.clone();
            tokio::spawn(async move { (robot, ask(&s, robot, "fetch(r1, c1)").await) })
        })
        .collect();
    for a in asks {
        let (robot, replies) = a.await.unwrap();
        assert_eq!(replies.len(), 1, "robot{robot}: {replies:?}");
        let r = replies[0].as_ref().unwrap();
        assert_eq!(r["robot"], json!(format!("robot{robot}")));
        assert_eq!(r["task"], json!({"task": "fetch", "args": ["r1", "c1"]}));
        assert!(r["outcome"].is_string());
    }
    // A task the gateway cannot read, and one for no robot of it: refused, nothing acted.
    let bad = ask(&session, 0, r#"{"task": "fecth", "args": ["r1", "c1"]}"#).await;
    assert!(
        matches!(&bad[..], [Err(e)] if e.contains("did you mean `fetch`")),
        "{bad:?}"
    );
    let none = ask(&session, 9, "fetch(r1, c1)").await;
    assert!(
        matches!(&none[..], [Err(e)] if e.contains("no robot")),
        "{none:?}"
    );

    // 4 queries, 8 puts and the gone client's task: 13 outcomes, each once.
    let deadline = Instant::now() + Duration::from_secs(20);
    while outcomes.lock().unwrap().len() < 13 && Instant::now() < deadline {
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    tokio::time::sleep(Duration::from_millis(300)).await;
    let outcomes = outcomes.lock().unwrap();
    let mut by_id: HashMap<String, u32> = HashMap::new();
    for o in outcomes.iter() {
        *by_id.entry(o["id"].to_string()).or_default() += 1;
    }
    assert_eq!(outcomes.len(), 13, "{outcomes:?}");
    for robot in 0..ROBOTS {
        for k in 0..2 {
            assert_eq!(
                by_id.get(&format!("\"put-{robot}-{k}\"")),
                Some(&1),
                "{by_id:?}"
            );
        }
    }
    assert_eq!(by_id.get("\"gone\""), Some(&1));
    assert!(outcomes.iter().all(|o| !o["task"]["args"][1].is_null()));
    // The commands of the one robot whose commands someone reads, in the domain's names.
    let commands = commands.lock().unwrap();
    assert!(
        commands.iter().any(|c| c["command"] == json!("take")),
        "{commands:?}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_restarted_gateway_answers_again_and_a_task_in_flight_ends_at_most_once() {
    let listen = "tcp/127.0.0.1:7465";
    let first = gateway(listen);
    let session = client(listen).await;
    assert_eq!(ask(&session, 0, "fetch(r1, c1)").await.len(), 1);
    // A task sent as the gateway stops: answered once or not at all, and the query ends (the
    // client sees no reply: its failure, named by its own count) well before its timeout.
    let replies = session
        .get("rae/robot1/tasks")
        .payload("fetch(r1, c2)")
        .consolidation(ConsolidationMode::None)
        .timeout(Duration::from_secs(20))
        .await
        .unwrap();
    let sent = Instant::now();
    drop(first);
    let mut n = 0;
    while let Ok(r) = replies.recv_async().await {
        n += usize::from(r.result().is_ok());
    }
    assert!(n <= 1, "{n} replies");
    assert!(
        sent.elapsed() < Duration::from_secs(10),
        "{:?}",
        sent.elapsed()
    );
    // The gateway again, on the same endpoint: the client's session finds it by itself, and
    // each task is answered once.
    let _again = gateway(listen);
    let deadline = Instant::now() + Duration::from_secs(20);
    let mut answered = Vec::new();
    while Instant::now() < deadline {
        answered = ask(&session, 2, "fetch(r1, c3)").await;
        if !answered.is_empty() {
            break;
        }
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    assert_eq!(answered.len(), 1, "{answered:?}");
    assert!(answered[0].is_ok());
}

/// Collects what arrives on `key`.
async fn follow(session: &zenoh::Session, key: &str) -> (Arc<Mutex<Vec<Value>>>, impl Drop) {
    let seen: Arc<Mutex<Vec<Value>>> = Arc::default();
    let sub = follow_into(session, key, seen.clone()).await;
    (seen, sub)
}

/// Collects what arrives on `key` into `seen`.
async fn follow_into(
    session: &zenoh::Session,
    key: &str,
    seen: Arc<Mutex<Vec<Value>>>,
) -> impl Drop {
    let o = seen;
    let sub = session
        .declare_subscriber(key)
        .callback(move |s| {
            let v = serde_json::from_str(&s.payload().try_to_string().unwrap()).unwrap();
            o.lock().unwrap().push(v);
        })
        .await
        .unwrap();
    sub
}

/// Waits until `seen` holds `n` values or `secs` pass, and a little more for any extra.
async fn until(seen: &Mutex<Vec<Value>>, n: usize, secs: u64) {
    let deadline = Instant::now() + Duration::from_secs(secs);
    while seen.lock().unwrap().len() < n && Instant::now() < deadline {
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    tokio::time::sleep(Duration::from_millis(300)).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_flooded_robot_refuses_as_busy_past_its_bound_and_ends_each_task_it_took_once() {
    let listen = "tcp/127.0.0.1:7467";
    let (_gateway, _, mut out) = gateway_with(listen, &["--queue", "4", "--seconds", "6"]);
    let session = client(listen).await;
    let (outcomes, _sub) = follow(&session, "rae/robot0/outcomes").await;
    tokio::time::sleep(Duration::from_millis(300)).await;
    // Equal tasks, so one is open at a time and the rest wait: the bound is met at once.
    const FLOOD: usize = 200;
    for k in 0..FLOOD {
        let task = json!({"task": "fetch", "args": ["r1", "c1"], "id": k});
        session
            .put("rae/robot0/tasks", task.to_string())
            .congestion_control(zenoh::qos::CongestionControl::Block)
            .await
            .unwrap();
    }
    until(&outcomes, FLOOD, 20).await;
    let outcomes = outcomes.lock().unwrap().clone();
    let mut per_id = vec![0u32; FLOOD];
    for o in &outcomes {
        per_id[o["id"].as_u64().unwrap() as usize] += 1;
    }
    assert!(per_id.iter().all(|&n| n == 1), "{per_id:?}");
    let busy = outcomes.iter().filter(|o| o["outcome"] == "busy").count();
    assert!(busy > 0 && busy < FLOOD, "{busy} busy of {FLOOD}");
    assert!(outcomes
        .iter()
        .filter(|o| o["outcome"] == "busy")
        .all(|o| o["why"].as_str().unwrap().contains("8 tasks")));
    // A query refused the same way, while the flood still waits? Not asserted: it may have
    // drained. The gateway's own count agrees with the client's.
    let mut last = String::new();
    let mut line = String::new();
    while std::io::BufRead::read_line(&mut out, &mut line).unwrap_or(0) > 0 {
        last = std::mem::take(&mut line);
    }
    assert_eq!(
        last.trim(),
        format!(
            "gateway: tasks {}, outcomes {}, refused {busy}, busy {busy}",
            FLOOD - busy,
            FLOOD - busy
        )
    );
}

/// A seeded generator (xorshift64*), so that a campaign's times are the same from run to run.
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: u64) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) % n.max(1)
    }
}

/// An environment variable's number, or `default`.
fn env_or(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// A client session, opened while the gateway may be down: tried again until it connects.
async fn client_when_up(listen: &str) -> zenoh::Session {
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        let c = rae_gateway::cli::config(None, "client", None, Some(listen)).unwrap();
        match zenoh::open(c).await {
            Ok(s) => return s,
            Err(e) if Instant::now() > deadline => panic!("no gateway: {e}"),
            Err(_) => tokio::time::sleep(Duration::from_millis(100)).await,
        }
    }
}

/// What the campaign's clients saw of their queries.
#[derive(Default)]
struct Queries {
    /// Queries that did not end within their timeout and a margin.
    hangs: u32,
    /// Queries answered more than once.
    doubled: u32,
}

/// One client of a round: opens a session, sends `tasks` (a put or a query each, at seeded
/// gaps), and, if `gone_after` is set, closes its session then, whatever is in flight.
async fn campaign_client(
    listen: String,
    tasks: Vec<(String, usize, String, bool)>,
    gaps: Vec<u64>,
    gone_after: Option<u64>,
    queries: Arc<Mutex<Queries>>,
) {
    let session = client_when_up(&listen).await;
    let began = Instant::now();
    let mut asks = Vec::new();
    for ((id, robot, task, as_query), gap) in tasks.into_iter().zip(gaps) {
        tokio::time::sleep(Duration::from_millis(gap)).await;
        if gone_after.is_some_and(|g| began.elapsed() >= Duration::from_millis(g)) {
            break;
        }
        let key = format!("rae/robot{robot}/tasks");
        let body = json!({"task": "fetch", "args": ["r1", task], "id": id}).to_string();
        if !as_query {
            let block = zenoh::qos::CongestionControl::Block;
            let _ = session.put(&key, body).congestion_control(block).await;
            continue;
        }
        let (s, q) = (session.clone(), queries.clone());
        asks.push(tokio::spawn(async move {
            let Ok(replies) = s
                .get(&key)
                .payload(body)
                .consolidation(ConsolidationMode::None)
                .timeout(Duration::from_secs(5))
                .await
            else {
                return;
            };
            let ended = tokio::time::timeout(Duration::from_secs(10), async {
                let mut n = 0;
                while let Ok(r) = replies.recv_async().await {
                    n += u32::from(r.result().is_ok());
                }
                n
            })
            .await;
            let mut q = q.lock().unwrap();
            match ended {
                Err(_) => q.hangs += 1,
                Ok(n) => q.doubled += u32::from(n > 1),
            }
        }));
    }
    if let Some(g) = gone_after {
        tokio::time::sleep_until((began + Duration::from_millis(g)).into()).await;
        // Gone mid-task: its queries end with it, its tasks must still end once.
        let _ = session.close().await;
    }
    for a in asks {
        let _ = a.await;
    }
}

/// Item 4's faults together, at seeded random times: the gateway killed and started again on
/// its journal, clients gone mid-task. Counted at the clients' end: every task sent has exactly
/// one outcome (followed on `outcomes`, or, for one whose outcome went out while its follower
/// was away, answered when asked again by its id), no query answered twice, none hung.
/// `RAE_CAMPAIGN_SEED` and `RAE_CAMPAIGN_ROUNDS` for others.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_campaign_of_gateway_restarts_and_clients_gone_loses_doubles_and_hangs_nothing() {
    let (seed, rounds) = (
        env_or("RAE_CAMPAIGN_SEED", 23),
        env_or("RAE_CAMPAIGN_ROUNDS", 4),
    );
    let mut rng = Rng(seed | 1);
    let listen = "tcp/127.0.0.1:7469";
    let dir = std::env::temp_dir().join(format!("rae-gateway-campaign-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let journal = dir.join("journal");
    let _ = std::fs::remove_file(&journal);
    let journal = journal.to_str().unwrap().to_string();
    let serve = move || gateway_with(listen, &["--journal", &journal]);
    let (mut gateway, _, _) = serve.clone()();
    // The follower: a client that, like any, finds the gateway again after a restart by
    // opening a new session (a Zenoh client's subscription does not outlive its router).
    let outcomes: Arc<Mutex<Vec<Value>>> = Arc::default();
    let mut observer = client(listen).await;
    let mut sub = follow_into(&observer, "rae/*/outcomes", outcomes.clone()).await;
    tokio::time::sleep(Duration::from_millis(300)).await;
    let queries: Arc<Mutex<Queries>> = Arc::default();
    let (mut sent, mut again) = (Vec::new(), 0);
    for round in 0..rounds {
        let mut clients = Vec::new();
        for c in 0..3 {
            let tasks: Vec<_> = (0..8)
                .map(|k| {
                    let id = format!("{round}-{c}-{k}");
                    let robot = rng.below(ROBOTS as u64) as usize;
                    let task = ["c1", "c2", "c3"][rng.below(3) as usize].to_string();
                    (id, robot, task, rng.below(2) == 0)
                })
                .collect();
            sent.extend(
                tasks
                    .iter()
                    .map(|(id, r, t, _)| (id.clone(), *r, t.clone())),
            );
            let gaps = (0..8).map(|_| rng.below(15)).collect();
            let gone = (rng.below(3) == 0).then(|| rng.below(80));
            let args = (listen.to_string(), tasks, gaps, gone, queries.clone());
            clients.push(tokio::spawn(campaign_client(
                args.0, args.1, args.2, args.3, args.4,
            )));
        }
        // The gateway killed (SIGKILL) while the clients send, and started again; the follower
        // back as soon as it is (the gateway waits for it to give its journal's tasks again).
        tokio::time::sleep(Duration::from_millis(20 + rng.below(150))).await;
        drop(gateway);
        drop(sub);
        let _ = observer.close().await;
        tokio::time::sleep(Duration::from_millis(rng.below(200))).await;
        let starting = tokio::task::spawn_blocking(serve.clone());
        observer = client_when_up(listen).await;
        sub = follow_into(&observer, "rae/*/outcomes", outcomes.clone()).await;
        let (g, first, _) = starting.await.unwrap();
        gateway = g;
        again += first
            .split(", ")
            .find_map(|p| p.strip_suffix(" tasks again from the journal\n"))
            .and_then(|n| n.parse::<u32>().ok())
            .unwrap_or(0);
        for c in clients {
            c.await.unwrap();
        }
    }
    // Every task sent: its outcome followed, or asked for again by its id (a task whose put
    // never reached a gateway is taken then).
    until(&outcomes, sent.len(), 20).await;
    let followed = outcomes.lock().unwrap().clone();
    let mut per_id: HashMap<String, u32> = HashMap::new();
    for o in &followed {
        *per_id
            .entry(o["id"].as_str().unwrap().to_string())
            .or_default() += 1;
    }
    let (mut asked, mut lost) = (0, 0);
    for (id, robot, task) in &sent {
        if per_id.contains_key(id) {
            continue;
        }
        asked += 1;
        let body = json!({"task": "fetch", "args": ["r1", task], "id": id}).to_string();
        let replies = ask(&observer, *robot, &body).await;
        let ok: Vec<_> = replies.iter().filter_map(|r| r.as_ref().ok()).collect();
        match ok[..] {
            [o] => assert_eq!(o["id"], json!(id)),
            [] => lost += 1,
            _ => queries.lock().unwrap().doubled += 1,
        }
    }
    let doubled = per_id.values().filter(|&&n| n > 1).count() as u32;
    let q = queries.lock().unwrap();
    let line = format!(
        "campaign: seed {seed}, rounds {rounds}, tasks {}, outcomes followed {}, asked again \
         {asked}, given again from the journal {again}; lost {lost}, doubled {}, hangs {}",
        sent.len(),
        per_id.len(),
        doubled + q.doubled,
        q.hangs
    );
    println!("{line}");
    assert!(
        lost == 0 && doubled + q.doubled == 0 && q.hangs == 0,
        "{line}"
    );
    drop((gateway, sub));
    let _ = std::fs::remove_dir_all(&dir);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_task_a_killed_gateway_left_in_its_journal_ends_once_after_the_restart() {
    let listen = "tcp/127.0.0.1:7471";
    let dir = std::env::temp_dir().join(format!("rae-gateway-journal-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let journal = dir.join("journal");
    // What a gateway killed with a put-task in flight leaves: its take, no end; and a torn line.
    let take = json!({"take": 41, "robot": "robot1", "task": "fetch(r1, c2)", "id": "before"});
    std::fs::write(&journal, format!("{take}\n{{\"end\": 41, \"rob")).unwrap();
    let journal = journal.to_str().unwrap();
    // The gateway waits for a follower of robot1's outcomes before it gives the task again.
    let started = std::thread::spawn({
        let (listen, journal) = (listen.to_string(), journal.to_string());
        move || gateway_with(&listen, &["--journal", &journal])
    });
    let observer = client_when_up(listen).await;
    let (outcomes, _sub) = follow(&observer, "rae/robot1/outcomes").await;
    let (gateway, first, _) = started.join().unwrap();
    assert!(
        first.contains(", 1 tasks again from the journal"),
        "{first}"
    );
    until(&outcomes, 1, 10).await;
    let seen = outcomes.lock().unwrap().clone();
    assert_eq!(seen.len(), 1, "{seen:?}");
    assert_eq!(seen[0]["id"], json!("before"));
    assert_eq!(
        seen[0]["task"],
        json!({"task": "fetch", "args": ["r1", "c2"]})
    );
    // Killed and started again: nothing to give again, and the task asked for by its id is
    // answered with its recorded outcome, not run again (nothing more on `outcomes`).
    drop(gateway);
    let (_gateway, first, _) = gateway_with(listen, &["--journal", journal]);
    assert!(first.contains(", 0 tasks again"), "{first}");
    let body = json!({"task": "fetch", "args": ["r1", "c2"], "id": "before"}).to_string();
    let deadline = Instant::now() + Duration::from_secs(20);
    let mut answered = Vec::new();
    while answered.is_empty() && Instant::now() < deadline {
        answered = ask(&observer, 1, &body).await;
    }
    assert_eq!(answered.len(), 1, "{answered:?}");
    assert_eq!(answered[0].as_ref().unwrap(), &seen[0]);
    tokio::time::sleep(Duration::from_millis(300)).await;
    assert_eq!(outcomes.lock().unwrap().len(), 1);
    let _ = std::fs::remove_dir_all(&dir);
}
