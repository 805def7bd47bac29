//! The firmware's boards under QEMU: which machine emulates each, where its crate and images
//! are, and playing a fetch or door scenario for the image's free-running engine over its UART,
//! which QEMU connects to a local TCP port. [`crate::qemu`] is the mps2-an386 fetch image alone,
//! as before there were boards; this module adds the others beside it.

use crate::qemu::{UartPort, QEMU};
use domains::door::sim::{DoorWorld, Scenario as DoorScenario};
use domains::door::Domain as Door;
use domains::fetch::sim::Scenario as FetchScenario;
use rae_core::acting::sim::Sim;
use rae_core::wire::endpoint::Endpoint;
use rae_core::wire::serial::Serial;
use rae_core::wire::Transport;
use rae_host::remote::{self, fresh_session, serve_free, Paced, StdIo, WireReport};
use std::io;
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A board the firmware is built for, as QEMU emulates it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Board {
    /// Arm's MPS2 FPGA image with a Cortex-M4 (`firmware/boards/mps2-an386`).
    Mps2An386,
    /// The BBC micro:bit, an nRF51822 with a Cortex-M0 (`firmware/boards/microbit`).
    Microbit,
}

/// A domain a board's image acts in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Acting {
    /// The fetch domain.
    Fetch,
    /// The door domain.
    Door,
}

impl Board {
    /// Every board, in the order the host plays them.
    pub const ALL: [Board; 2] = [Board::Mps2An386, Board::Microbit];

    /// The board's name: its crate's folder and QEMU's machine.
    pub fn name(self) -> &'static str {
        match self {
            Board::Mps2An386 => "mps2-an386",
            Board::Microbit => "microbit",
        }
    }

    /// The board named `name`, if there is one.
    pub fn named(name: &str) -> Option<Board> {
        Board::ALL.into_iter().find(|b| b.name() == name)
    }

    /// The board's crate, in the firmware workspace.
    pub fn crate_dir(self) -> PathBuf {
        crate::qemu::firmware_dir().join("boards").join(self.name())
    }

    /// The board's Rust target.
    pub fn target(self) -> &'static str {
        match self {
            Board::Mps2An386 => "thumbv7em-none-eabihf",
            Board::Microbit => "thumbv6m-none-eabi",
        }
    }

    /// The domains the board's images act in.
    pub fn domains(self) -> &'static [Acting] {
        match self {
            Board::Mps2An386 => &[Acting::Fetch],
            Board::Microbit => &[Acting::Fetch, Acting::Door],
        }
    }

    /// The path of the board's release image named `bin`.
    pub fn binary(self, bin: &str) -> PathBuf {
        crate::qemu::firmware_dir()
            .join("target")
            .join(self.target())
            .join("release")
            .join(bin)
    }

    /// The path of the release image acting in `domain`.
    pub fn image(self, domain: Acting) -> PathBuf {
        self.binary(match (self, domain) {
            (Board::Mps2An386, _) => "rae-firmware",
            (Board::Microbit, Acting::Fetch) => "microbit-fetch",
            (Board::Microbit, Acting::Door) => "microbit-door",
        })
    }

    /// Builds the board's images (release, in its crate, for its target).
    pub fn build(self) -> io::Result<()> {
        let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
            .args(["build", "--release", "--quiet"])
            .current_dir(self.crate_dir())
            .env_remove("RUSTFLAGS")
            .env_remove("CARGO_TARGET_DIR")
            .status()?;
        if !status.success() {
            return Err(io::Error::other(format!(
                "building the {} firmware failed",
                self.name()
            )));
        }
        Ok(())
    }

    /// Boots `image` under QEMU, its UART connected to a local TCP port that the host holds
    /// from before QEMU starts (so that no other QEMU can be given it); returns QEMU and the
    /// socket, connected, non-blocking.
    pub fn boot(self, image: &Path) -> io::Result<(Child, TcpStream)> {
        let port = UartPort::new()?;
        let mut child = Command::new(QEMU)
            .args(["-M", self.name(), "-display", "none", "-monitor", "none"])
            .args(["-semihosting-config", "enable=on,target=native"])
            .args(["-serial", &port.serial_arg()?])
            .arg("-kernel")
            .arg(image)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .spawn()?;
        let stream = port.accept(&mut child)?;
        Ok((child, stream))
    }
}

/// What a run under QEMU left: the wire, QEMU's exit code (the firmware's semihosting exit
/// status) and what the firmware printed (its stack's high-water mark).
#[derive(Debug)]
pub struct BoardRun {
    /// What crossed the wire.
    pub report: WireReport,
    /// QEMU's exit code, -1 if it had to be killed.
    pub code: i32,
    /// The firmware's lines on semihosting's standard output.
    pub said: String,
}

impl BoardRun {
    /// The stack's high-water mark the firmware reported, in bytes.
    pub fn stack_high_water(&self) -> Option<u32> {
        let rest = self.said.split("stack high-water ").nth(1)?;
        rest.split(' ').next()?.parse().ok()
    }
}

/// Waits for QEMU to exit, killing it past 20 s; its code and what it printed.
fn finish(mut child: Child) -> io::Result<(i32, String)> {
    let deadline = Instant::now() + Duration::from_secs(20);
    let code = loop {
        if let Some(status) = child.try_wait()? {
            break status.code().unwrap_or(-1);
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            break -1;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let said = match child.stdout.take() {
        Some(out) => io::read_to_string(out)?,
        None => String::new(),
    };
    Ok((code, said))
}

/// Boots `image` on `board` and plays the fetch `scenario` for it.
pub fn run_fetch(board: Board, image: &Path, scenario: &FetchScenario) -> io::Result<BoardRun> {
    let (child, stream) = board.boot(image)?;
    let transport: Serial<StdIo<TcpStream>, 64> = Serial::new(StdIo::new(stream));
    let report = serve_free(transport, scenario, 1000);
    let (code, said) = finish(child)?;
    Ok(BoardRun {
        report: report?,
        code,
        said,
    })
}

/// Boots `image` on `board` and plays the door `scenario` for it.
pub fn run_door(board: Board, image: &Path, scenario: &DoorScenario) -> io::Result<BoardRun> {
    let (child, stream) = board.boot(image)?;
    let transport: Serial<StdIo<TcpStream>, 64> = Serial::new(StdIo::new(stream));
    let report = serve_free_door(transport, scenario, 1000);
    let (code, said) = finish(child)?;
    Ok(BoardRun {
        report: report?,
        code,
        said,
    })
}

/// Builds `board`'s images, plays the fetch scenarios named in `names` (all when it is empty)
/// and, when it is empty, every door scenario the board acts in, printing each run's wire, its
/// verdict against the in-process run and the stack's high-water mark. Whether every run was
/// the same as in process and exited 0.
pub fn play(board: Board, names: &[String]) -> io::Result<bool> {
    board.build()?;
    let mut ok = true;
    let mut verdict = |run: &BoardRun, same: bool| {
        for (t, l) in &run.report.lines {
            println!("[t={t:>2}] {l}");
        }
        print!("{}", run.said);
        println!(
            "-- {} host ticks, QEMU exit {}; {}\n",
            run.report.steps,
            run.code,
            if same {
                "same commands and outcomes as the in-process run"
            } else {
                "DIFFERS from the in-process run"
            }
        );
        ok &= same && run.code == 0;
    };
    let image = board.image(Acting::Fetch);
    for s in domains::fetch::sim::SCENARIOS
        .iter()
        .filter(|s| names.is_empty() || names.iter().any(|n| n == s.name))
    {
        println!(
            "== {} under QEMU / fetch / {}: {}",
            board.name(),
            s.name,
            s.about
        );
        let run = run_fetch(board, &image, s)?;
        let local = rae_host::remote::wire_lines(rae_host::run::fetch(s, 200).recorder.stamped());
        let same = rae_host::remote::same_commands_and_outcomes(&run.report.lines, &local, s);
        verdict(&run, same);
    }
    if names.is_empty() && board.domains().contains(&Acting::Door) {
        let image = board.image(Acting::Door);
        for s in domains::door::sim::SCENARIOS {
            println!(
                "== {} under QEMU / door / {}: {}",
                board.name(),
                s.name,
                s.about
            );
            let run = run_door(board, &image, s)?;
            let local = rae_host::remote::wire_lines(rae_host::run::door(s).recorder.stamped());
            let same = same_door_commands_and_outcomes(&run.report.lines, &local, s);
            verdict(&run, same);
        }
    }
    Ok(ok)
}

/// Plays the door `scenario` for a free-running engine at the other end of `transport`, one
/// simulator tick every [`remote::FREE_TICK`], for at most `max_ticks`, as [`serve_free`] does for fetch:
/// the session opened (hellos until the engine's comes), the inputs due sent as they come, the
/// engine's triggers answered when they arrive, nothing said again within [`remote::PACE`],
/// and the end said until the engine answers it.
pub fn serve_free_door<T: Transport>(
    transport: T,
    scenario: &DoorScenario,
    max_ticks: u32,
) -> io::Result<WireReport> {
    let sim: Sim<'_, Door, DoorWorld> = Sim::new(scenario.world(), scenario.script())
        .map_err(|e| io::Error::other(format!("{e:?}")))?;
    let mut end: Endpoint<Door, Paced<T>, _> =
        Endpoint::new(Paced::new(transport), sim).with_session(fresh_session());
    remote::open(&mut end, Duration::from_secs(20))?;
    remote::sent(end.hello())?;
    // A door scenario is one task.
    remote::play_free(end, 1, max_ticks)
}

/// Whether a free-running door run did what the in-process run did, timing aside: the same
/// outcome, and the same commands in the same order unless a fact was told at a tick (then
/// what the engine had done by that tick differs, and the outcome alone is compared); a
/// cancellation that crossed its command's end on the wire ([`remote::CROSSED`]) may stand for
/// one the in-process run gave or for none ([`remote::same_commands_in_order`]).
pub fn same_door_commands_and_outcomes(
    remote: &[(u32, String)],
    local: &[(u32, String)],
    scenario: &DoorScenario,
) -> bool {
    let part = |l: &[(u32, String)], commands: bool| {
        l.iter()
            .filter(|(_, s)| remote::is_command(s) == commands)
            .map(|(_, s)| s.clone())
            .collect::<Vec<_>>()
    };
    part(remote, false) == part(local, false)
        && (!scenario.told.is_empty()
            || remote::same_commands_in_order(&part(remote, true), &part(local, true)))
}
