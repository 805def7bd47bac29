//! Booting the firmware under QEMU (`mps2-an386`, a Cortex-M4) and playing a scenario for its
//! free-running engine over its UART0, which QEMU connects to a local TCP port.

use domains::fetch::sim::Scenario;
use domains::fetch::Domain as Fetch;
use rae_core::wire::serial::Serial;
use rae_core::{Outcome, Reason};
use rae_host::faults::stream::FaultyStream;
use rae_host::live::LiveView;
use rae_host::remote::{serve_free, wire_lines, StdIo, WireReport};
use std::fmt;
use std::io;
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The QEMU binary.
pub const QEMU: &str = "qemu-system-arm";

/// Whether QEMU can be run here.
pub fn available() -> bool {
    Command::new(QEMU)
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// The firmware crate's directory, beside this one in the repository.
pub fn firmware_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware")
}

/// Builds the firmware (release) and returns the image's path.
pub fn build_firmware() -> io::Result<PathBuf> {
    build(&[], "target")
}

/// Builds the firmware with its `live` feature (the engine's events sent as trace messages)
/// and returns the image's path. It has its own target directory, `firmware/target/live`, so
/// that it and the default image do not rebuild each other.
pub fn build_live_firmware() -> io::Result<PathBuf> {
    build(
        &["--features", "live", "--target-dir", "target/live"],
        "target/live",
    )
}

/// `cargo build --release` in the firmware's directory with `args`; the image under `target`.
fn build(args: &[&str], target: &str) -> io::Result<PathBuf> {
    let dir = firmware_dir();
    let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(["build", "--release", "--quiet"])
        .args(args)
        .current_dir(&dir)
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_TARGET_DIR")
        .status()?;
    if !status.success() {
        return Err(io::Error::other("building the firmware failed"));
    }
    Ok(dir
        .join(target)
        .join("thumbv7em-none-eabihf/release/rae-firmware"))
}

/// Boots `image`, plays `scenario` for it, and waits for QEMU to exit. Returns what crossed the
/// wire and QEMU's exit code (the firmware's semihosting exit status).
pub fn run(image: &Path, scenario: &Scenario) -> io::Result<(WireReport, i32)> {
    run_with(image, scenario, None)
}

/// As [`run`], the wire between the host and QEMU dropping and flipping each byte with
/// probability `p` when `faults` is `Some((p, seed))`.
pub fn run_with(
    image: &Path,
    scenario: &Scenario,
    faults: Option<(f64, u64)>,
) -> io::Result<(WireReport, i32)> {
    boot(image, |stream| match faults {
        None => {
            let transport: Serial<StdIo<TcpStream>, 64> = Serial::new(StdIo::new(stream));
            serve_free(transport, scenario, 1000)
        }
        Some((p, seed)) => {
            let faulty = FaultyStream::new(stream, p, seed);
            let transport: Serial<StdIo<FaultyStream<TcpStream>>, 64> =
                Serial::new(StdIo::new(faulty));
            serve_free(transport, scenario, 1000)
        }
    })
}

/// As [`run`], for an image built with the `live` feature ([`build_live_firmware`]): every
/// trace message the firmware sends is handed to `view` as it arrives (a damaged frame is
/// told it too), and `draw` is called with the view at most every `every` while new events
/// come, and once at the end ([`rae_host::live::play`], what `platform --live` runs).
pub fn run_live(
    image: &Path,
    scenario: &Scenario,
    view: &mut LiveView<Fetch>,
    every: Duration,
    draw: &mut dyn FnMut(&LiveView<Fetch>),
) -> io::Result<(WireReport, i32)> {
    boot(image, |stream| {
        let serial: Serial<StdIo<TcpStream>, 64> = Serial::new(StdIo::new(stream));
        let scenario = rae_host::scenario::fetch(scenario);
        rae_host::live::play(serial, &scenario, true, view, every, draw)
    })
}

/// A local port for QEMU's UART to connect to, bound and listening before QEMU starts and for
/// as long as it takes QEMU to connect. A port found free by binding one and letting it go, for
/// QEMU to listen on, could be found again meanwhile by another test booting another QEMU: that
/// one then failed to listen ("Address already in use") and its host connected to the first
/// QEMU, whose UART had its own host already ("send: link down").
pub(crate) struct UartPort(TcpListener);

impl UartPort {
    /// A port on the loopback interface, listening.
    pub(crate) fn new() -> io::Result<Self> {
        let listener = TcpListener::bind("127.0.0.1:0")?;
        listener.set_nonblocking(true)?;
        Ok(UartPort(listener))
    }

    /// QEMU's `-serial` argument: its UART connects to this port (QEMU waits for that before
    /// the guest starts, and fails to start if nothing listens).
    pub(crate) fn serial_arg(&self) -> io::Result<String> {
        Ok(format!(
            "tcp:127.0.0.1:{},nodelay=on",
            self.0.local_addr()?.port()
        ))
    }

    /// The connection from `child`'s UART, non-blocking and without Nagle's delay; `child` is
    /// killed if it does not connect within 20 s, and an error returned if it exits first.
    pub(crate) fn accept(&self, child: &mut Child) -> io::Result<TcpStream> {
        let start = Instant::now();
        loop {
            match self.0.accept() {
                Ok((stream, _)) => {
                    stream.set_nonblocking(true)?;
                    stream.set_nodelay(true)?;
                    return Ok(stream);
                }
                Err(e) if e.kind() == io::ErrorKind::WouldBlock => {}
                Err(e) => {
                    let _ = child.kill();
                    return Err(e);
                }
            }
            if let Some(status) = child.try_wait()? {
                return Err(io::Error::other(format!(
                    "QEMU exited ({status}) before its UART connected"
                )));
            }
            if start.elapsed() > Duration::from_secs(20) {
                let _ = child.kill();
                return Err(io::Error::new(
                    io::ErrorKind::TimedOut,
                    "QEMU's UART did not connect",
                ));
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}

/// Boots `image` with its UART0 connected to a local TCP port, hands the connection to
/// `serve`, and waits for QEMU to exit. Returns what `serve` reported and QEMU's exit code.
fn boot(
    image: &Path,
    serve: impl FnOnce(TcpStream) -> io::Result<WireReport>,
) -> io::Result<(WireReport, i32)> {
    let port = UartPort::new()?;
    let mut child = Command::new(QEMU)
        .args(["-M", "mps2-an386", "-display", "none", "-monitor", "none"])
        .args(["-semihosting-config", "enable=on,target=native"])
        .args(["-serial", &port.serial_arg()?])
        .arg("-kernel")
        .arg(image)
        .stdin(Stdio::null())
        .spawn()?;
    let stream = port.accept(&mut child)?;
    let report = serve(stream);
    let deadline = Instant::now() + Duration::from_secs(20);
    let code = loop {
        if let Some(status) = child.try_wait()? {
            break status.code().unwrap_or(-1);
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            break -1;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    Ok((report?, code))
}

/// What became of one run through a faulty wire, against the in-process run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The platform was told the in-process outcomes.
    Same,
    /// Told other outcomes, each a failure of a task that the engine put down to the wire
    /// ([`is_wire_failure`]) where the in-process run had another outcome: those lines.
    Reported(Vec<String>),
    /// Told other outcomes, not all of them failures put down to the wire.
    SilentWrong {
        /// The outcome lines told, sorted.
        got: Vec<String>,
        /// The in-process run's, sorted.
        want: Vec<String>,
    },
    /// The run did not end (the scenario unfinished in time, the engine gone quiet): why.
    Hang(String),
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Verdict::Same => f.write_str("same"),
            Verdict::Reported(lines) => write!(f, "reported: {lines:?}"),
            Verdict::SilentWrong { got, want } => {
                write!(f, "SILENT-WRONG: {got:?}, in-process {want:?}")
            }
            Verdict::Hang(why) => write!(f, "hang ({why})"),
        }
    }
}

/// Whether a command failure's reason is the wire's: the link lost (silence, a restart, a
/// trigger with no peer), a status that did not come back in time, or a task the platform's end
/// gave up after asking a restarted engine for it too often.
pub fn is_wire_failure(why: Reason) -> bool {
    matches!(why, Reason::LinkLost | Reason::Timeout | Reason::Restarted)
}

/// The outcome lines of a wire log, sorted: what the platform was told, timing aside.
pub fn outcome_lines(lines: &[(u32, String)]) -> Vec<String> {
    let mut v: Vec<String> = lines
        .iter()
        .map(|(_, l)| l.clone())
        .filter(|l| !l.starts_with("trigger ") && !l.starts_with("cancel "))
        .collect();
    v.sort_unstable();
    v
}

/// The task an outcome line is about.
pub(crate) fn task_of(line: &str) -> &str {
    [
        Outcome::Accomplished,
        Outcome::FailedToAddress,
        Outcome::FailedToAccomplish,
        Outcome::Cancelled,
        Outcome::DeadlineMissed,
    ]
    .iter()
    .find_map(|o| line.strip_prefix(&format!("{o} ")))
    .unwrap_or(line)
}

/// The verdict on a run that ended with `report`, against the in-process run's wire lines
/// `local`: *same* when the outcomes are; *reported* when every outcome that differs is a
/// failure the engine said the wire caused, of a task the in-process run ended otherwise;
/// *silent-wrong* else.
pub fn verdict(report: &WireReport, local: &[(u32, String)]) -> Verdict {
    let (got, want) = (outcome_lines(&report.lines), outcome_lines(local));
    if got == want {
        return Verdict::Same;
    }
    let mut missing = want.clone();
    let mut extra = Vec::new();
    for line in &got {
        match missing.iter().position(|m| m == line) {
            Some(k) => {
                missing.remove(k);
            }
            None => extra.push(line.clone()),
        }
    }
    let mut why = report.why.clone();
    let explained = extra.len() == missing.len()
        && extra.iter().all(|e| {
            let wire = why
                .iter()
                .position(|(l, r)| l == e && is_wire_failure(*r))
                .map(|k| why.remove(k));
            wire.is_some()
                && missing
                    .iter()
                    .position(|m| task_of(m) == task_of(e))
                    .map(|k| missing.remove(k))
                    .is_some()
        });
    if explained {
        Verdict::Reported(
            extra
                .iter()
                .map(|e| {
                    let r = report.why.iter().find(|(l, _)| l == e).map(|(_, r)| *r);
                    format!("{e} ({})", r.map_or("?".into(), |r| r.to_string()))
                })
                .collect(),
        )
    } else {
        Verdict::SilentWrong { got, want }
    }
}

/// Boots `image` and plays `scenario` for it through a wire that drops and flips each byte
/// with probability `p` (seeded with `seed`), and judges the run against the in-process one.
pub fn fault_run(image: &Path, scenario: &Scenario, p: f64, seed: u64) -> Verdict {
    match run_with(image, scenario, Some((p, seed))) {
        Err(e) => Verdict::Hang(e.to_string()),
        Ok((report, _)) => {
            let local = wire_lines(rae_host::run::fetch(scenario, 200).recorder.stamped());
            verdict(&report, &local)
        }
    }
}

/// Verdicts counted, written as the last line of `lab qemu faults`.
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
    /// [`Verdict::Hang`].
    pub hangs: u32,
}

impl Tally {
    /// Counts one more run.
    pub fn add(&mut self, v: &Verdict) {
        self.runs += 1;
        match v {
            Verdict::Same => self.same += 1,
            Verdict::Reported(_) => self.reported += 1,
            Verdict::SilentWrong { .. } => self.silent_wrong += 1,
            Verdict::Hang(_) => self.hangs += 1,
        }
    }
}

impl fmt::Display for Tally {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "firmware faults: runs {}, same {}, reported {}, silent-wrong {}, hangs {}",
            self.runs, self.same, self.reported, self.silent_wrong, self.hangs
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(v: &[&str]) -> Vec<(u32, String)> {
        v.iter().map(|l| (0, l.to_string())).collect()
    }

    fn report(v: &[&str], why: &[(&str, Reason)]) -> WireReport {
        WireReport {
            lines: lines(v),
            steps: 0,
            why: why.iter().map(|(l, r)| (l.to_string(), *r)).collect(),
            restarts: Vec::new(),
        }
    }

    const OK: &str = "accomplished fetch(r1, c2)";
    const FAILED: &str = "failed to accomplish fetch(r1, c2)";

    #[test]
    fn the_same_outcomes_in_another_order_and_with_other_commands_are_same() {
        let local = lines(&["trigger a #0", OK, "accomplished emergency(loc1, 9)"]);
        let r = report(
            &["accomplished emergency(loc1, 9)", "trigger b #4", OK],
            &[],
        );
        assert_eq!(verdict(&r, &local), Verdict::Same);
    }

    #[test]
    fn a_failure_the_engine_put_down_to_the_wire_is_reported_and_any_other_is_silent_wrong() {
        let local = lines(&[OK]);
        for why in [Reason::LinkLost, Reason::Timeout, Reason::Restarted] {
            assert_eq!(
                verdict(&report(&[FAILED], &[(FAILED, why)]), &local),
                Verdict::Reported(vec![format!("{FAILED} ({why})")])
            );
        }
        for why in [
            &[][..],
            &[(FAILED, Reason::Platform(1))],
            &[(FAILED, Reason::Refused)],
        ] {
            assert!(matches!(
                verdict(&report(&[FAILED], why), &local),
                Verdict::SilentWrong { .. }
            ));
        }
    }

    #[test]
    fn an_outcome_missing_or_added_or_of_another_task_is_silent_wrong() {
        let local = lines(&[OK]);
        let other = "failed to accomplish fetch(r1, c3)";
        let lost = [(other, Reason::LinkLost)];
        assert!(matches!(
            verdict(&report(&[other], &lost), &local),
            Verdict::SilentWrong { .. }
        ));
        assert!(matches!(
            verdict(&report(&[], &[]), &local),
            Verdict::SilentWrong { .. }
        ));
        let twice = [(FAILED, Reason::LinkLost)];
        assert!(matches!(
            verdict(&report(&[OK, FAILED], &twice), &local),
            Verdict::SilentWrong { .. }
        ));
    }

    #[test]
    fn the_tally_counts_each_verdict_and_writes_the_last_line() {
        let mut t = Tally::default();
        for v in [
            Verdict::Same,
            Verdict::Same,
            Verdict::Reported(vec![]),
            Verdict::Hang("quiet".into()),
        ] {
            t.add(&v);
        }
        assert_eq!(
            t.to_string(),
            "firmware faults: runs 4, same 2, reported 1, silent-wrong 0, hangs 1"
        );
    }
}
