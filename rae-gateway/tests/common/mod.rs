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
