//! The options the commands share, for the project's CLI and for a user's ([`super::Cli`]):
//! where an engine is, the pictures a run writes, the slice of the fault campaign.

use crate::connect::place::{self, Stream, Where};
use crate::connect::port::{Options, BITRATES};
use clap::builder::PossibleValuesParser;
use clap::Args;
use std::path::PathBuf;

/// The pictures a run command can also write.
#[derive(Debug, Default, Args)]
pub struct Pictures {
    /// Write one self-contained HTML page: a timeline to step through the ticks, each stack,
    /// the refinement trees as they grow, the log.
    #[arg(long, value_name = "PATH")]
    pub html: Option<PathBuf>,
    /// Write the final refinement trees as SVG.
    #[arg(long, value_name = "PATH")]
    pub svg: Option<PathBuf>,
    /// Write the agenda over time (each stack's entries, tick by tick) as SVG.
    #[arg(long, value_name = "PATH")]
    pub agenda_svg: Option<PathBuf>,
}

impl Pictures {
    /// Whether any picture was asked for, so runs are kept for drawing.
    pub fn wanted(&self) -> bool {
        self.html.is_some() || self.svg.is_some() || self.agenda_svg.is_some()
    }
}

/// How to reach an engine that runs elsewhere.
#[derive(Debug, Args)]
pub struct Peer {
    /// Where it is: one of `--serial`, `--tcp`, `--can`.
    #[command(flatten)]
    pub place: Place,
    /// The serial device's baud rate (`--serial`, and `--can slcan:DEVICE`).
    #[arg(long, value_name = "BAUD", default_value_t = 115_200)]
    pub baud: u32,
    /// The CAN bit rate an SLCAN adapter is opened at (`--can slcan:...`; a SocketCAN
    /// interface has its own, from `ip link`).
    #[arg(long, value_name = "BITS", default_value_t = 500_000, value_parser = bitrate)]
    pub bitrate: u32,
    /// How long to keep trying to connect, for a peer that is still starting; past it, a
    /// refused port, an unreachable host or a missing device exits 3.
    #[arg(long, value_name = "SECONDS", default_value_t = 1.5)]
    pub wait: f64,
}

/// Where the engine is: exactly one of a serial device, a TCP address, a CAN bus.
#[derive(Debug, Args)]
#[group(required = true, multiple = false)]
pub struct Place {
    /// A serial device, e.g. /dev/ttyUSB0, opened at `--baud`: the engine's serial frames.
    #[arg(long, value_name = "DEVICE")]
    pub serial: Option<String>,
    /// A TCP address with the engine's serial frames, e.g. QEMU's `-serial tcp:...` socket.
    #[arg(long, value_name = "HOST:PORT", value_parser = place::tcp)]
    pub tcp: Option<String>,
    /// A CAN bus: `slcan:/dev/ttyACM0` (an SLCAN adapter on a serial device, opened at
    /// `--bitrate`), `slcan:tcp:HOST:PORT` (SLCAN lines over TCP), or `socketcan:can0` (Linux,
    /// a rae-host built with `--features socketcan`). This host is node 65 and takes only node
    /// 1's frames.
    #[arg(long, value_name = "SPEC", value_parser = place::can)]
    pub can: Option<Where>,
}

impl Peer {
    /// Where the engine is.
    pub fn place(&self) -> Where {
        let p = &self.place;
        match (&p.serial, &p.tcp, &p.can) {
            (Some(path), _, _) => Where::Frames(Stream::Serial(path.clone())),
            (_, Some(addr), _) => Where::Frames(Stream::Tcp(addr.clone())),
            (_, _, Some(can)) => can.clone(),
            // clap requires one of the three.
            (None, None, None) => unreachable!("a place is required"),
        }
    }

    /// What opening the place needs.
    pub fn options(&self) -> Options {
        Options {
            baud: self.baud,
            bitrate: self.bitrate,
            patience: std::time::Duration::from_secs_f64(self.wait.max(0.0)),
        }
    }
}

/// How `platform` plays: in lockstep or free-running, and whether it draws the live view too.
#[derive(Debug, Default, Args)]
pub struct Play {
    /// The engine runs free on its own clock: play in real time, and compare the commands
    /// and outcomes, not their ticks.
    #[arg(long)]
    pub free: bool,
    /// Draw the engine's refinement trees as they grow, from the live trace it sends on the
    /// same connection (an image built with rae's `live` feature), while the scenario is
    /// played: redrawn on a terminal, printed at the end otherwise, then compared with the
    /// in-process run's trees (the exit status stays the wire's).
    #[arg(long)]
    pub live: bool,
    /// With `--live`: write the trees as an HTML page too, again every second while events
    /// come and when the run ends.
    #[arg(long, value_name = "PATH", requires = "live")]
    pub html: Option<PathBuf>,
}

/// An SLCAN bit rate: one of those the protocol has a code for.
fn bitrate(text: &str) -> Result<u32, String> {
    let accepted = || {
        let all: Vec<String> = BITRATES.iter().map(u32::to_string).collect();
        all.join(", ")
    };
    match text.parse::<u32>() {
        Ok(b) if BITRATES.contains(&b) => Ok(b),
        _ => Err(format!("SLCAN's bit rates are {}", accepted())),
    }
}

/// What slice of the fault campaign to run; every transport, fault and probability when
/// left out.
#[derive(Debug, Args)]
#[group(id = "fault-slice")]
pub struct Faults {
    /// Runs per row.
    #[arg(long, default_value_t = 1000)]
    pub runs: u32,
    /// The campaign's seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Only these transports.
    #[arg(long, value_name = "WIRE", value_delimiter = ',', value_parser = ["serial", "can", "slcan"])]
    pub transport: Vec<String>,
    /// Only these faults.
    #[arg(long, value_name = "FAULT", value_delimiter = ',',
          value_parser = PossibleValuesParser::new(crate::faults::Fault::ALL.map(|f| f.name())))]
    pub fault: Vec<String>,
    /// Only these probabilities (0.01 is 1%).
    #[arg(long, value_name = "P", value_delimiter = ',')]
    pub p: Vec<f64>,
    /// Ticks a run may take before it counts as a hang.
    #[arg(long, value_name = "TICKS", default_value_t = crate::faults::harness::HANG_LIMIT)]
    pub budget: u32,
    /// Worker threads.
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
    /// Only run `K` of each row (its seed as in the whole campaign), its verdict printed.
    #[arg(long, value_name = "K")]
    pub run: Option<u32>,
    /// With `--run`, prints that run's events at both ends, tick by tick, and its outcomes
    /// against the in-process ones.
    #[arg(long, requires = "run")]
    pub trace: bool,
    /// Prints each run that hung: its row, its number and its scenario (runs on one thread).
    #[arg(long)]
    pub hangs: bool,
}

/// What slice of the hostile-platform campaign to run, over a user's domains.
#[derive(Debug, Args)]
pub struct Hostile {
    /// Runs per domain and engine.
    #[arg(long, default_value_t = 1000)]
    pub runs: u32,
    /// The campaign's seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Only these domains.
    #[arg(long, value_name = "NAME", value_delimiter = ',')]
    pub domain: Vec<String>,
    /// Only these engines: `small` (STACKS 4, DEPTH 8, TRIED 4, COMMANDS 3) or `tight`
    /// (2, 8, 1, 1).
    #[arg(long, value_name = "SHAPE", value_delimiter = ',', value_parser = ["small", "tight"])]
    pub engine: Vec<String>,
    /// The most steps of a run's hostile phase.
    #[arg(long, value_name = "STEPS", default_value_t = crate::hostile::Config::default().hostile)]
    pub steps: u32,
    /// The most inputs the platform sends in one step of the hostile phase.
    #[arg(long, value_name = "N", default_value_t = crate::hostile::Config::default().inputs)]
    pub inputs: u32,
    /// Replay only run K of each domain and engine (as `first violation: ... run K` names
    /// it): its log, how it ended, and each stack still open with what it waits for.
    #[arg(long, value_name = "K")]
    pub run: Option<u32>,
}
