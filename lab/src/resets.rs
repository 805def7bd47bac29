//! The board reset for real (`lab qemu resets`): a fetch scenario played for the
//! free-running firmware under QEMU, and the board reset through QEMU's monitor
//! (`system_reset`) at a seeded host tick mid-run. QEMU keeps the UART's TCP connection across
//! the reset, so the host serves the same connection on: its [`Endpoint`] sees the engine's
//! hello of the next incarnation (the firmware's boot counter, kept in RAM across the reset),
//! cancels the old session's commands and asks its open tasks again; the run goes on until the
//! outcomes are in.
//!
//! Counted on the host's side, from what crossed the wire: a task of the scenario that got no
//! outcome is *lost*; a task with two outcomes, or a command id triggered twice in one engine
//! session, is *doubled*.
//!
//! [`Endpoint`]: rae_core::wire::endpoint::Endpoint

use crate::board::{Acting, Board};
use crate::qemu::{verdict, UartPort, Verdict, QEMU};
use domains::fetch::sim::Scenario;
use domains::fetch::Domain as Fetch;
use rae_core::wire::serial::Serial;
use rae_core::wire::session::Incarnation;
use rae_core::wire::transport::{Seen, Watched};
use rae_core::wire::Message;
use rae_host::faults::channel::Rng;
use rae_host::remote::{play_free_with, start, wire_lines, Paced, StdIo, WireReport};
use std::cell::RefCell;
use std::collections::HashMap;
use std::fmt;
use std::io::{self, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Child, ChildStdin, Command, Stdio};
use std::rc::Rc;
use std::time::{Duration, Instant};

/// The host's tick limit for one run: ten seconds of [`rae_host::remote::FREE_TICK`]s, ten times
/// the longest scenario with a reset and the liveness bound in it.
pub const MAX_TICKS: u32 = 1000;

/// What one run with a reset showed.
#[derive(Debug)]
pub struct ResetRun {
    /// The outcomes against the in-process run's ([`verdict`]).
    pub verdict: Verdict,
    /// The host tick the reset was asked for at.
    pub at: u32,
    /// Whether the reset was sent (a run over before its tick has none).
    pub reset: bool,
    /// The engine's session numbers, in the order its hellos said them.
    pub sessions: Vec<Incarnation>,
    /// Tasks of the scenario that got no outcome.
    pub lost: u32,
    /// Outcomes past a task's first, and commands triggered again under an id already used in
    /// the same engine session.
    pub doubled: u32,
    /// What crossed the wire (empty for a hang), and where the engine's sessions began.
    pub report: WireReport,
}

impl fmt::Display for ResetRun {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.reset {
            write!(f, "reset at tick {}", self.at)?;
        } else {
            write!(f, "over before tick {}", self.at)?;
        }
        write!(f, ", sessions {:?}: {}", self.sessions, self.verdict)?;
        if self.lost > 0 {
            write!(f, ", LOST {}", self.lost)?;
        }
        if self.doubled > 0 {
            write!(f, ", DOUBLED {}", self.doubled)?;
        }
        Ok(())
    }
}

/// Boots `image` on `board` with QEMU's monitor on its standard input (to send it
/// `system_reset`), its UART connected to a local TCP port; QEMU, its monitor and the UART's
/// socket.
fn boot(board: Board, image: &Path) -> io::Result<(Child, ChildStdin, TcpStream)> {
    let port = UartPort::new()?;
    let mut child = Command::new(QEMU)
        .args(["-M", board.name(), "-display", "none", "-monitor", "stdio"])
        .args(["-semihosting-config", "enable=on,target=native"])
        .args(["-serial", &port.serial_arg()?])
        .arg("-kernel")
        .arg(image)
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()?;
    let monitor = child
        .stdin
        .take()
        .ok_or_else(|| io::Error::other("QEMU's monitor has no pipe"))?;
    let stream = port.accept(&mut child)?;
    Ok((child, monitor, stream))
}

/// Waits for QEMU to exit (the firmware exits when told the run is over), killing it past 20 s.
fn finish(mut child: Child) -> io::Result<()> {
    let deadline = Instant::now() + Duration::from_secs(20);
    while child.try_wait()?.is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    Ok(())
}

/// The host tick a run seeded with `seed` resets the board at: 0 (as soon as the session is
/// open) to `last`, the tick of the in-process run's last outcome, so that the reset falls
/// mid-run.
pub fn reset_tick(seed: u64, last: u32) -> u32 {
    Rng::new(seed).below(last.saturating_add(1))
}

/// Boots `image` on `board`, plays `scenario` for it, resets the board at the tick
/// [`reset_tick`] gives for `seed`, and judges the run against the in-process one.
pub fn reset_run(board: Board, image: &Path, scenario: &Scenario, seed: u64) -> ResetRun {
    let local = wire_lines(rae_host::run::fetch(scenario, 200).recorder.stamped());
    let last = local.iter().map(|(t, _)| *t).max().unwrap_or(1);
    let at = reset_tick(seed, last);
    let tasks: Vec<String> = scenario
        .script()
        .tasks
        .iter()
        .map(|(_, t)| t.to_string())
        .collect();
    let seen = Rc::new(RefCell::new(Vec::new()));
    let mut reset = false;
    let played = boot(board, image).and_then(|(child, mut monitor, stream)| {
        // Notes the session number of every hello the engine says, once per number in a row.
        let hellos = seen.clone();
        let transport = Watched::new(
            Serial::<_, 64>::new(StdIo::new(stream)),
            move |got: Seen<'_>| {
                if let Seen::Received(Ok(bytes)) = got {
                    if let Ok((_, Message::<Fetch>::Hello { session, .. })) =
                        Message::decode_with(bytes)
                    {
                        let mut seen = hellos.borrow_mut();
                        if seen.last() != Some(&session) {
                            seen.push(session);
                        }
                    }
                }
            },
        );
        let fetch = rae_host::scenario::fetch(scenario);
        let report =
            start(Paced::new(transport), &fetch, Duration::from_secs(20)).and_then(|end| {
                play_free_with(end, tasks.len(), MAX_TICKS, &mut |tick| {
                    if tick == at {
                        writeln!(monitor, "system_reset")?;
                        monitor.flush()?;
                        reset = true;
                    }
                    Ok(())
                })
            });
        drop(monitor);
        finish(child)?;
        report
    });
    let sessions = seen.borrow().clone();
    match played {
        Err(e) => ResetRun {
            verdict: Verdict::Hang(e.to_string()),
            at,
            reset,
            sessions,
            lost: 0,
            doubled: 0,
            report: WireReport::default(),
        },
        Ok(report) => {
            let (lost, doubled) = lost_and_doubled(&report, &tasks);
            ResetRun {
                verdict: after_restart(verdict(&report, &local), &report),
                at,
                reset,
                sessions,
                lost,
                doubled,
                report,
            }
        }
    }
}

/// `v`, a [`verdict`] on `report`, with a run whose outcomes differ *reported* when each
/// outcome that differs came after the host saw the engine restart ([`WireReport::restarts`]),
/// and the in-process run has an outcome of the same task in its place: the platform was told the
/// engine restarted, which is the campaign's rule too (`lab faults`). A restarted engine
/// starts from its initial state and learns again only the facts the platform told; what it
/// did itself before the reset (a box it took) it must find out again, and may not.
pub fn after_restart(v: Verdict, report: &WireReport) -> Verdict {
    let Verdict::SilentWrong { got, want } = &v else {
        return v;
    };
    let Some(&first) = report.restarts.first() else {
        return v;
    };
    let mut missing = want.clone();
    let mut extra = Vec::new();
    for line in got {
        match missing.iter().position(|m| m == line) {
            Some(k) => {
                missing.remove(k);
            }
            None => extra.push(line.clone()),
        }
    }
    let late = |e: &String| {
        report
            .lines
            .iter()
            .enumerate()
            .any(|(k, (_, l))| l == e && k >= first)
    };
    let explained = extra.len() == missing.len()
        && extra.iter().all(|e| {
            late(e)
                && missing
                    .iter()
                    .position(|m| crate::qemu::task_of(m) == crate::qemu::task_of(e))
                    .map(|k| missing.remove(k))
                    .is_some()
        });
    if explained {
        Verdict::Reported(
            extra
                .iter()
                .map(|e| format!("{e} (the engine restarted)"))
                .collect(),
        )
    } else {
        v
    }
}

/// The tasks of `tasks` (each as its outcome line names it) that got no outcome in `report`,
/// and what was doubled: outcomes past a task's first, and triggers of an id already triggered
/// in the same engine session ([`WireReport::restarts`] splits the lines into sessions).
pub fn lost_and_doubled(report: &WireReport, tasks: &[String]) -> (u32, u32) {
    let mut want: HashMap<&str, i64> = HashMap::new();
    for t in tasks {
        *want.entry(t.as_str()).or_default() += 1;
    }
    let mut got: HashMap<&str, i64> = HashMap::new();
    let mut triggered: Vec<(usize, &str)> = Vec::new();
    let (mut lost, mut doubled) = (0, 0);
    for (k, (_, line)) in report.lines.iter().enumerate() {
        let session = report.restarts.iter().filter(|&&r| r <= k).count();
        if line.starts_with("trigger ") {
            let id = line.rsplit(' ').next().unwrap_or("");
            if triggered.contains(&(session, id)) {
                doubled += 1;
            }
            triggered.push((session, id));
        } else if !line.starts_with("cancel ") {
            *got.entry(crate::qemu::task_of(line)).or_default() += 1;
        }
    }
    for (task, n) in &want {
        let g = got.get(task).copied().unwrap_or(0);
        lost += (n - g).max(0) as u32;
        doubled += (g - n).max(0) as u32;
    }
    (lost, doubled)
}

/// Runs counted, written as the last line of `lab qemu resets`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Runs.
    pub runs: u32,
    /// [`Verdict::Same`].
    pub same: u32,
    /// [`Verdict::Reported`].
    pub reported: u32,
    /// [`Verdict::SilentWrong`].
    pub silent_wrong: u32,
    /// Runs with a lost task.
    pub lost: u32,
    /// Runs with something doubled.
    pub doubled: u32,
    /// [`Verdict::Hang`].
    pub hangs: u32,
}

impl Tally {
    /// Counts one more run.
    pub fn add(&mut self, run: &ResetRun) {
        self.runs += 1;
        match run.verdict {
            Verdict::Same => self.same += 1,
            Verdict::Reported(_) => self.reported += 1,
            Verdict::SilentWrong { .. } => self.silent_wrong += 1,
            Verdict::Hang(_) => self.hangs += 1,
        }
        self.lost += u32::from(run.lost > 0);
        self.doubled += u32::from(run.doubled > 0);
    }

    /// Whether no run lost, doubled, hung or ended silently wrong.
    pub fn clean(&self) -> bool {
        self.silent_wrong == 0 && self.lost == 0 && self.doubled == 0 && self.hangs == 0
    }
}

impl fmt::Display for Tally {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "firmware resets: runs {}, same {}, reported {}, silent-wrong {}, lost {}, doubled {}, hangs {}",
            self.runs, self.same, self.reported, self.silent_wrong, self.lost, self.doubled, self.hangs
        )
    }
}

/// Builds `board`'s images and plays every fetch scenario named in `names` (all when it is
/// empty) `runs` times with a reset, seeds 1 to `runs`, printing each run; the tally.
pub fn campaign(board: Board, names: &[String], runs: u32) -> io::Result<Tally> {
    board.build()?;
    let image = board.image(Acting::Fetch);
    let mut tally = Tally::default();
    for s in domains::fetch::sim::SCENARIOS
        .iter()
        .filter(|s| names.is_empty() || names.iter().any(|n| n == s.name))
    {
        for seed in 1..=u64::from(runs) {
            let run = reset_run(board, &image, s, seed);
            println!("{} {} seed {seed}: {run}", board.name(), s.name);
            if !matches!(run.verdict, Verdict::Same) {
                // The wire of a run that differs, to see why.
                for (k, (t, l)) in run.report.lines.iter().enumerate() {
                    let new = if run.report.restarts.contains(&k) {
                        "| "
                    } else {
                        ""
                    };
                    println!("    {new}[t={t:>2}] {l}");
                }
                for (l, why) in &run.report.why {
                    println!("    why: {l}: {why}");
                }
            }
            tally.add(&run);
        }
    }
    Ok(tally)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(lines: &[&str], restarts: &[usize]) -> WireReport {
        WireReport {
            lines: lines.iter().map(|l| (0, l.to_string())).collect(),
            steps: 0,
            why: Vec::new(),
            restarts: restarts.to_vec(),
        }
    }

    const TASK: &str = "fetch(r1, c2)";

    #[test]
    fn a_task_without_an_outcome_is_lost_and_one_with_two_is_doubled() {
        let tasks = vec![TASK.to_string()];
        let ok = "accomplished fetch(r1, c2)";
        assert_eq!(lost_and_doubled(&report(&[ok], &[]), &tasks), (0, 0));
        assert_eq!(lost_and_doubled(&report(&[], &[]), &tasks), (1, 0));
        let failed = "failed to accomplish fetch(r1, c2)";
        assert_eq!(
            lost_and_doubled(&report(&[ok, failed], &[]), &tasks),
            (0, 1)
        );
    }

    #[test]
    fn an_id_triggered_twice_is_doubled_within_a_session_and_not_across_one() {
        let tasks = vec![TASK.to_string()];
        let lines = [
            "trigger move_to(r1, loc1) #0",
            "trigger move_to(r1, loc1) #0",
            "accomplished fetch(r1, c2)",
        ];
        assert_eq!(lost_and_doubled(&report(&lines, &[]), &tasks), (0, 1));
        assert_eq!(lost_and_doubled(&report(&lines, &[1]), &tasks), (0, 0));
    }

    #[test]
    fn another_outcome_after_a_restart_is_reported_and_before_it_silent_wrong() {
        let ok = "accomplished fetch(r1, c2)";
        let failed = "failed to accomplish fetch(r1, c2)";
        let local = vec![(0, ok.to_string())];
        let after = report(&["trigger a #0", failed], &[1]);
        assert_eq!(
            after_restart(verdict(&after, &local), &after),
            Verdict::Reported(vec![format!("{failed} (the engine restarted)")])
        );
        for r in [report(&[failed], &[1]), report(&[failed], &[])] {
            assert!(matches!(
                after_restart(verdict(&r, &local), &r),
                Verdict::SilentWrong { .. }
            ));
        }
        // Nor does a restart excuse an outcome of another task, or a missing one.
        let other = report(
            &["trigger a #0", "failed to accomplish fetch(r1, c3)"],
            &[1],
        );
        let none = report(&["trigger a #0"], &[1]);
        for r in [other, none] {
            assert!(matches!(
                after_restart(verdict(&r, &local), &r),
                Verdict::SilentWrong { .. }
            ));
        }
    }

    #[test]
    fn the_reset_tick_falls_within_the_run() {
        for seed in 0..100 {
            assert!((0..=7).contains(&reset_tick(seed, 7)));
        }
        assert_ne!(reset_tick(1, 1000), reset_tick(2, 1000));
    }

    #[test]
    fn the_tally_counts_runs_and_writes_the_last_line() {
        let run = |verdict, lost, doubled| ResetRun {
            verdict,
            at: 1,
            reset: true,
            sessions: vec![3, 4],
            lost,
            doubled,
            report: WireReport::default(),
        };
        let mut t = Tally::default();
        t.add(&run(Verdict::Same, 0, 0));
        t.add(&run(Verdict::Reported(vec![]), 0, 2));
        t.add(&run(Verdict::Hang("quiet".into()), 1, 0));
        assert_eq!(
            t.to_string(),
            "firmware resets: runs 3, same 1, reported 1, silent-wrong 0, lost 1, doubled 1, hangs 1"
        );
        assert!(!t.clean());
    }
}
