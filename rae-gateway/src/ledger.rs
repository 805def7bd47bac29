//! The gateway's task ledger: which tasks it took and which have ended, in memory and, with
//! `--journal FILE`, in an append-only journal replayed when the gateway starts again.
//!
//! The journal is JSON lines, one record a line, each written whole to the file before what it
//! records takes effect outside:
//!
//! ```json
//! {"take": 7, "robot": "robot0", "task": "fetch(r1, c2)", "id": "a"}
//! {"end": 7, "robot": "robot0", "id": "a", "outcome": {"robot": "robot0", ...}}
//! ```
//!
//! A `take` is written once the task is given to its controller (and before the bridge reads
//! anything else, so before its outcome can come); an `end` before its outcome is published or
//! replied. So a gateway killed at any point and started again on the same journal finds every
//! task it took and did not end, and gives each to its controller again under its own ticket:
//! its one outcome is published after the restart. A task that ended is never run again.
//!
//! **Task ids.** A task sent with an `id` is known by its robot and that id: sent again (a
//! client that saw no outcome, say across a restart), it is not run twice. If it is still open,
//! a query for it is answered by its one outcome; if it has ended, by the outcome recorded.
//!
//! The journal is compacted when opened (the takes of ended tasks dropped, at most [`KEPT`] ends
//! kept for their ids). It survives the gateway's process ending however it ends: each record is
//! one `write` to the file, which the kernel keeps. It survives a power loss too for what went
//! out: [`Ledger::sync`] puts the records written on the disk (`fdatasync`), and the bridge
//! calls it before any reply or outcome that follows from them goes out, once for all the
//! records of a round of its loop (docs/gateway.md has the cost). A torn last line (the
//! process killed in the middle of a write) is skipped.

use crate::fleet::Ticket;
use serde_json::{json, Value};
use std::collections::{BTreeMap, HashMap, VecDeque};
use std::fmt;
use std::fs::{File, OpenOptions};
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// How many ended tasks' outcomes are kept for their ids (in memory and through compaction).
pub const KEPT: usize = 65_536;

/// A task the journal says was taken and not ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Pending {
    /// Its ticket.
    pub ticket: Ticket,
    /// Its robot's name.
    pub robot: String,
    /// The task, as the log writes it.
    pub task: String,
    /// The client's id, or `null`.
    pub id: Value,
}

/// What the ledger knows of a task sent with an id.
#[derive(Clone, Debug, PartialEq)]
pub enum Known {
    /// Taken, not ended: its ticket.
    Open(Ticket),
    /// Ended: its outcome as published.
    Ended(Value),
}

/// The ledger.
#[derive(Default)]
pub struct Ledger {
    /// The journal, if there is one.
    file: Option<(PathBuf, File)>,
    /// Tasks sent with an id, by robot and id.
    known: HashMap<(String, String), Known>,
    /// The ended ones in the order they ended, to forget the oldest past [`KEPT`].
    ended: VecDeque<(String, String)>,
    /// The ticket after every one the journal holds.
    next: Ticket,
    /// Records written since the last [`Ledger::sync`].
    unsynced: bool,
}

/// A task's key in the ledger: its robot and its id as JSON text; none without an id.
fn key(robot: &str, id: &Value) -> Option<(String, String)> {
    (!id.is_null()).then(|| (robot.to_string(), id.to_string()))
}

impl Ledger {
    /// A ledger in memory only: ids are kept, nothing outlives the process.
    pub fn in_memory() -> Self {
        Ledger::default()
    }

    /// The ledger of journal `path` (created if absent), compacted, and the tasks it took and
    /// did not end, in ticket order: to be given to their controllers again.
    pub fn open(path: &Path) -> Result<(Self, Vec<Pending>), String> {
        let err = |e: std::io::Error| format!("{}: {e}", path.display());
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
            Err(e) => return Err(err(e)),
        };
        let mut ledger = Ledger::default();
        let mut open: BTreeMap<Ticket, Pending> = BTreeMap::new();
        let mut ends = Vec::new();
        for line in text.lines() {
            // A torn line (killed mid-write) or anything else unreadable: skipped.
            let Ok(Value::Object(r)) = serde_json::from_str::<Value>(line) else {
                continue;
            };
            let robot = r.get("robot").and_then(Value::as_str).unwrap_or("");
            let id = r.get("id").cloned().unwrap_or(Value::Null);
            if let Some(t) = r.get("take").and_then(Value::as_u64) {
                let task = r.get("task").and_then(Value::as_str).unwrap_or("");
                ledger.next = ledger.next.max(t + 1);
                open.insert(
                    t,
                    Pending {
                        ticket: t,
                        robot: robot.into(),
                        task: task.into(),
                        id,
                    },
                );
            } else if let Some(t) = r.get("end").and_then(Value::as_u64) {
                ledger.next = ledger.next.max(t + 1);
                open.remove(&t);
                let outcome = r.get("outcome").cloned().unwrap_or(Value::Null);
                ends.push((t, robot.to_string(), id, outcome));
            }
        }
        // The compacted journal: the kept ends, then the open takes; written aside and renamed
        // over the old one, so a kill during it leaves one or the other whole.
        let skip = ends.len().saturating_sub(KEPT);
        let mut fresh = String::new();
        for (t, robot, id, outcome) in ends.into_iter().skip(skip) {
            fresh.push_str(&end_record(t, &robot, &id, &outcome));
            ledger.remember(&robot, &id, Known::Ended(outcome));
        }
        for p in open.values() {
            fresh.push_str(&take_record(p.ticket, &p.robot, &p.task, &p.id));
            ledger.remember(&p.robot, &p.id, Known::Open(p.ticket));
        }
        let aside = path.with_extension("compacting");
        durable_replace(&aside, path, fresh.as_bytes()).map_err(err)?;
        let file = OpenOptions::new().append(true).open(path).map_err(err)?;
        ledger.file = Some((path.to_path_buf(), file));
        Ok((ledger, open.into_values().collect()))
    }

    /// Whether it writes a journal.
    pub fn is_journaled(&self) -> bool {
        self.file.is_some()
    }

    /// The first ticket not in the journal.
    pub fn next_ticket(&self) -> Ticket {
        self.next
    }

    /// What is known of the task `id` of `robot` (nothing for a task without an id).
    pub fn known(&self, robot: &str, id: &Value) -> Option<&Known> {
        self.known.get(&key(robot, id)?)
    }

    /// Records task `ticket` taken for `robot`, written `task`, with the client's `id`.
    pub fn taken(&mut self, ticket: Ticket, robot: &str, task: impl fmt::Display, id: &Value) {
        self.next = self.next.max(ticket + 1);
        self.remember(robot, id, Known::Open(ticket));
        // The record is made only for a journal: a round trip's work without one.
        if self.file.is_some() {
            let record = take_record(ticket, robot, &task.to_string(), id);
            self.write(&record);
        }
    }

    /// Records task `ticket` of `robot` ended with `outcome`, before it is published.
    pub fn ended(&mut self, ticket: Ticket, robot: &str, id: &Value, outcome: &Value) {
        if self.file.is_some() {
            let record = end_record(ticket, robot, id, outcome);
            self.write(&record);
        }
        self.remember(robot, id, Known::Ended(outcome.clone()));
    }

    fn remember(&mut self, robot: &str, id: &Value, what: Known) {
        let Some(k) = key(robot, id) else { return };
        if matches!(what, Known::Ended(_)) {
            self.ended.push_back(k.clone());
            if self.ended.len() > KEPT {
                if let Some(old) = self.ended.pop_front() {
                    self.known.remove(&old);
                }
            }
        }
        self.known.insert(k, what);
    }

    /// Appends `record` (one line) to the journal in one write; a failure is said once a
    /// record, and the gateway serves on from memory.
    fn write(&mut self, record: &str) {
        if let Some((path, f)) = &mut self.file {
            if let Err(e) = f.write_all(record.as_bytes()) {
                eprintln!("rae-gateway: journal {}: {e}", path.display());
            }
            self.unsynced = true;
        }
    }

    /// Puts the records written since the last call on the disk (`fdatasync`): after it, a
    /// power loss loses none of them. Nothing to do without a journal or a record.
    pub fn sync(&mut self) {
        if !std::mem::take(&mut self.unsynced) {
            return;
        }
        if let Some((path, f)) = &self.file {
            if let Err(e) = f.sync_data() {
                eprintln!("rae-gateway: journal {}: {e}", path.display());
            }
        }
    }
}

/// Writes `bytes` to `aside`, puts it on the disk and renames it over `path`, the directory's
/// entry put on the disk too: after a kill or a power loss at any point, `path` is the old text
/// or the new, whole.
pub fn durable_replace(aside: &Path, path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut f = File::create(aside)?;
    f.write_all(bytes)?;
    f.sync_all()?;
    drop(f);
    std::fs::rename(aside, path)?;
    File::open(directory(path))?.sync_all()
}

/// The directory whose entry names `path` (`.` for a bare name).
fn directory(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

fn take_record(ticket: Ticket, robot: &str, task: &str, id: &Value) -> String {
    let r = json!({ "take": ticket, "robot": robot, "task": task, "id": id });
    format!("{r}\n")
}

fn end_record(ticket: Ticket, robot: &str, id: &Value, outcome: &Value) -> String {
    let r = json!({ "end": ticket, "robot": robot, "id": id, "outcome": outcome });
    format!("{r}\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_journal_replays_what_was_taken_and_not_ended_and_knows_the_ends_by_id() {
        let dir = std::env::temp_dir().join(format!("rae-ledger-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("journal");
        let _ = std::fs::remove_file(&path);
        let (mut l, pending) = Ledger::open(&path).unwrap();
        assert!(pending.is_empty());
        l.taken(0, "robot0", "fetch(r1, c1)", &json!("a"));
        l.taken(1, "robot1", "fetch(r1, c2)", &Value::Null);
        l.taken(2, "robot0", "fetch(r1, c3)", &json!("b"));
        l.ended(
            0,
            "robot0",
            &json!("a"),
            &json!({"outcome": "accomplished"}),
        );
        drop(l);
        // A kill in the middle of a write: a torn last line.
        let mut f = OpenOptions::new().append(true).open(&path).unwrap();
        f.write_all(b"{\"end\": 2, \"rob").unwrap();
        drop(f);
        let (l, pending) = Ledger::open(&path).unwrap();
        assert_eq!(pending.iter().map(|p| p.ticket).collect::<Vec<_>>(), [1, 2]);
        assert_eq!(pending[1].task, "fetch(r1, c3)");
        assert_eq!(l.next_ticket(), 3);
        assert_eq!(
            l.known("robot0", &json!("a")),
            Some(&Known::Ended(json!({"outcome": "accomplished"})))
        );
        assert_eq!(l.known("robot0", &json!("b")), Some(&Known::Open(2)));
        assert_eq!(l.known("robot1", &json!("a")), None);
        assert_eq!(l.known("robot1", &Value::Null), None);
        // Compacted: the ended task's take is gone, the torn line too; reopening is the same.
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text.lines().count(), 3, "{text}");
        drop(l);
        let (_, again) = Ledger::open(&path).unwrap();
        assert_eq!(again, pending);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_durable_replace_leaves_the_new_text_alone_and_syncs_the_directory_that_names_it() {
        let dir = std::env::temp_dir().join(format!("rae-replace-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (path, aside) = (dir.join("f"), dir.join("f.new"));
        std::fs::write(&path, "old\n").unwrap();
        durable_replace(&aside, &path, b"new\n").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new\n");
        assert!(!aside.exists());
        // A bare name's parent is "": its directory is the current one, synced as such.
        assert_eq!(directory(Path::new("journal")), Path::new("."));
        assert_eq!(directory(&path), dir.as_path());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
