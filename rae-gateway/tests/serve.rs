//! The gateway as a client sees it: `rae-gateway serve` with 4 controllers in its own process,
//! and Zenoh clients over loopback that send tasks as queries and as puts, one of them gone
//! before its task ends. Every task has exactly one outcome, on `outcomes` and (for a query)
//! as its reply; a task the gateway cannot read reaches no controller.

use serde_json::{json, Value};
use std::collections::HashMap;
use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use zenoh::query::ConsolidationMode;

const ROBOTS: usize = 4;

/// The gateway's process, ended when the test ends.
struct Gateway(Child);

impl Drop for Gateway {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn gateway(listen: &str) -> Gateway {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rae-gateway"))
        .args([
            "serve",
            "--controllers",
            &ROBOTS.to_string(),
            "--listen",
            listen,
        ])
        .stdout(Stdio::piped())
        .spawn()
        .expect("the gateway starts");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    assert!(line.starts_with("gateway: serving 4 controllers"), "{line}");
    Gateway(child)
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
