//! What the gateway's tests share: its processes, ended with the test.

// Each test binary uses a part of it.
#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::process::{Child, ChildStdout, Command, Stdio};

/// A child process, ended when the test ends.
pub struct Process(pub Child);

impl Drop for Process {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Starts `rae-gateway ARGS` and reads its first line, which must start with `first`; the
/// process, and the rest of its output.
pub fn start(args: &[&str], first: &str) -> (Process, BufReader<ChildStdout>) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rae-gateway"))
        .args(args)
        .stdout(Stdio::piped())
        .spawn()
        .expect("rae-gateway starts");
    let mut out = BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    out.read_line(&mut line).unwrap();
    assert!(line.starts_with(first), "{line}");
    (Process(child), out)
}

/// The replies to `task` sent as a query to `robot` within `wait`, each an outcome (a reply
/// that is an error fails the test).
pub async fn ask(
    session: &zenoh::Session,
    robot: &str,
    task: &str,
    wait: std::time::Duration,
) -> Vec<serde_json::Value> {
    let replies = session
        .get(format!("rae/{robot}/tasks"))
        .payload(task)
        .consolidation(zenoh::query::ConsolidationMode::None)
        .timeout(wait)
        .await
        .unwrap();
    let mut got = Vec::new();
    while let Ok(r) = replies.recv_async().await {
        let s = r.result().expect("an outcome, not an error");
        got.push(serde_json::from_str(&s.payload().try_to_string().unwrap()).unwrap());
    }
    got
}
