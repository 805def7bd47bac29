//! Who may drive a robot: the gateway's Zenoh router asks every client for a user and a
//! password (Zenoh's `usrpwd` authentication) and applies access-control rules per key
//! expression: the fleet manager may send tasks and read outcomes; a dashboard may read the
//! trace and nothing else; a client without credentials is not let in. The gateway, stopped at
//! the end, counts the tasks it took: only the manager's reached a controller.

use serde_json::json;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::Duration;
use zenoh::query::ConsolidationMode;

const LISTEN: &str = "tcp/127.0.0.1:7481";

/// The gateway's configuration: the users, and what each may do.
fn write_config(dir: &Path) -> std::path::PathBuf {
    let users = dir.join("users.txt");
    std::fs::write(
        &users,
        "manager:manager-secret\ndashboard:dashboard-secret\n",
    )
    .unwrap();
    let config = json!({
        "transport": { "auth": { "usrpwd": {
            "user": "gateway", "password": "gateway-secret",
            "dictionary_file": users.to_str().unwrap(),
        }}},
        "access_control": {
            "enabled": true,
            "default_permission": "deny",
            "rules": [
                { "id": "send-tasks", "messages": ["put", "query"], "flows": ["ingress"],
                  "permission": "allow", "key_exprs": ["rae/*/tasks"] },
                { "id": "task-replies", "messages": ["reply"], "flows": ["egress"],
                  "permission": "allow", "key_exprs": ["rae/*/tasks"] },
                { "id": "follow-outcomes", "messages": ["declare_subscriber"],
                  "flows": ["ingress"], "permission": "allow", "key_exprs": ["rae/*/outcomes"] },
                { "id": "outcomes", "messages": ["put"], "flows": ["egress"],
                  "permission": "allow", "key_exprs": ["rae/*/outcomes"] },
                { "id": "follow-trace", "messages": ["declare_subscriber"],
                  "flows": ["ingress"], "permission": "allow", "key_exprs": ["rae/*/trace"] },
                { "id": "trace", "messages": ["put"], "flows": ["egress"],
                  "permission": "allow", "key_exprs": ["rae/*/trace"] },
            ],
            "subjects": [
                { "id": "manager", "usernames": ["manager"] },
                { "id": "dashboard", "usernames": ["dashboard"] },
            ],
            "policies": [
                { "rules": ["send-tasks", "task-replies", "follow-outcomes", "outcomes"],
                  "subjects": ["manager"] },
                { "rules": ["follow-trace", "trace"], "subjects": ["dashboard"] },
            ],
        },
    });
    let path = dir.join("gateway.json5");
    std::fs::write(&path, config.to_string()).unwrap();
    path
}

async fn client(user: Option<(&str, &str)>) -> zenoh::Result<zenoh::Session> {
    let mut c = rae_gateway::cli::config(None, "client", None, Some(LISTEN)).unwrap();
    if let Some((u, p)) = user {
        c.insert_json5("transport/auth/usrpwd/user", &format!("{u:?}"))
            .unwrap();
        c.insert_json5("transport/auth/usrpwd/password", &format!("{p:?}"))
            .unwrap();
    }
    zenoh::open(c).await
}

/// How many replies a query for `task` on robot0 got that are outcomes.
async fn outcomes_of_query(s: &zenoh::Session, task: &str) -> usize {
    let Ok(replies) = s
        .get("rae/robot0/tasks")
        .payload(task)
        .consolidation(ConsolidationMode::None)
        .timeout(Duration::from_secs(3))
        .await
    else {
        return 0;
    };
    let mut n = 0;
    while let Ok(r) = replies.recv_async().await {
        n += usize::from(r.result().is_ok());
    }
    n
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn only_the_manager_s_tasks_reach_a_controller() {
    let dir = std::env::temp_dir().join(format!("rae-gateway-auth-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let config = write_config(&dir);
    let mut gateway = Command::new(env!("CARGO_BIN_EXE_rae-gateway"))
        .args([
            "serve",
            "--controllers",
            "2",
            "--listen",
            LISTEN,
            "--seconds",
            "8",
        ])
        .arg("--config")
        .arg(&config)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(gateway.stdout.take().unwrap()).lines();
    let first = lines.next().unwrap().unwrap();
    assert!(first.starts_with("gateway: serving 2"), "{first}");

    // No credentials, or wrong ones: not let in.
    assert!(client(None).await.is_err());
    assert!(client(Some(("manager", "guess"))).await.is_err());

    // The dashboard is let in, but its tasks are not: neither a query nor a put gets through.
    let dashboard = client(Some(("dashboard", "dashboard-secret")))
        .await
        .unwrap();
    let trace: Arc<Mutex<u32>> = Arc::default();
    let t = trace.clone();
    let _trace = dashboard
        .declare_subscriber("rae/robot0/trace")
        .callback(move |_| *t.lock().unwrap() += 1)
        .await
        .unwrap();
    assert_eq!(outcomes_of_query(&dashboard, "fetch(r1, c2)").await, 0);
    dashboard
        .put("rae/robot0/tasks", "fetch(r1, c3)")
        .await
        .unwrap();

    // The manager's task is taken and answered; the dashboard reads its trace.
    let manager = client(Some(("manager", "manager-secret"))).await.unwrap();
    tokio::time::sleep(Duration::from_millis(300)).await;
    assert_eq!(outcomes_of_query(&manager, "fetch(r1, c1)").await, 1);
    tokio::time::sleep(Duration::from_millis(300)).await;
    assert!(*trace.lock().unwrap() > 0, "the dashboard reads the trace");

    // The gateway's own count, when it stops: one task taken, none refused (the others never
    // reached it).
    let last = lines.map(Result::unwrap).last().unwrap_or_default();
    let _ = gateway.wait();
    assert_eq!(last, "gateway: tasks 1, outcomes 1, refused 0, busy 0");
    let _ = std::fs::remove_dir_all(&dir);
}
