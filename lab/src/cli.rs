//! The lab's command line: its subcommands and options, parsed by `clap`. What each command
//! does is in `main.rs` and `firmware.rs`.

use clap::builder::PossibleValuesParser;
use clap::{Args, Parser, Subcommand};
pub use rae_host::tools::args::Faults;
use std::path::PathBuf;

/// The project's own measurements: its firmware under QEMU, its figure tables, its evaluation
/// of the choosers and its campaign tables. The tools for a domain (acting, pictures, the
/// platform over a wire, and the campaigns for any domain: `rae_host::Cli`) are `rae-host`'s:
/// `cargo run -- --help`.
#[derive(Debug, Parser)]
#[command(
    name = "lab",
    version,
    after_help = "Exit status: 0 when every run passed its check, 1 when one failed it \
                  (e.g. the firmware's wire differs from the in-process run), 2 on a usage \
                  error or when a tool it needs (QEMU) is missing."
)]
pub struct Cli {
    /// What to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The firmware under QEMU: build it, boot it and play the fetch scenarios for it over its
    /// UART (`run`), through a faulty byte stream (`faults`), with the board reset mid-run
    /// (`resets`), or drawing its trees from its live trace (`live`).
    #[command(subcommand)]
    Qemu(Qemu),
    /// Per domain: the work per resume, per Instances call and per Progress and step, and the
    /// bytes of its state, frames, engine and planners.
    Bounds,
    /// The authors' metrics (success ratio, retry ratio, efficiency) and the time per decision
    /// of first-applicable, SeRPE lookahead and UPOM on seeded random problems; with
    /// `--authors`, of plain RAE and UPOM (their semantics) on their chargeable-robot problems.
    Upom(Upom),
    /// The engine's and the planner's memory figures.
    Sizes,
    /// The bytes each kind of message takes on the wire.
    WireSizes,
    /// Writes `docs/figures.md` (the figures the code determines: bytes, counts, work bounds)
    /// and the README's figures marked `<!--fig KEY-->`; with `--check`, writes nothing and
    /// exits 1 naming each that drifted from the code.
    Figures {
        /// Compare only.
        #[arg(long)]
        check: bool,
    },
    /// Takes the README's picture (`docs/fetch-sensor-failure.png`) again from the page as
    /// the code draws it now, in headless Chromium.
    Screenshot,
    /// The fault campaign: seeded free-running runs of the fetch and door scenarios over a
    /// wire that drops, flips, duplicates, delays or cuts, or restarts the platform's end;
    /// a row per transport × fault × probability, each run classified against the in-process
    /// run.
    Faults(Faults),
    /// The bounded exhaustive search: every placement of up to K faults (a frame lost,
    /// duplicated or delayed past its retransmission, a stale frame of an earlier session, a
    /// restart of either end, the engine's under the same number too) on each fetch and door
    /// scenario's run of the real link, endpoint and session code; a line per scenario, the violating schedules, and a last line
    /// `explored: scenarios N, faults up to K, states S, violations V`. Exits 1 on any.
    Explore(Explore),
    /// The hostile-platform campaign: seeded runs of the engine in process against a platform
    /// that sends random tasks, statuses (for commands it got and ids it never got, twice),
    /// facts in and out of range, cancels, suspends, resumes and deadlines, refuses triggers
    /// and jumps its clock, then turns quiet; a row per domain and engine of the violations
    /// found (panics, doubled commands, capacities exceeded, second outcomes, actions after an
    /// outcome, statuses crossed between stacks, hangs, lost outcomes, leaked commands).
    /// Exits 1 on any.
    Hostile(Hostile),
    /// How often a frame recorded in an earlier session passes for one of the current
    /// session after either end restarted (under a random other number, or the next), per
    /// transport: `stale: WIRE DRAW tries N, accepted A`.
    Stale(Stale),
}

/// How many stale frames to try.
#[derive(Debug, Args)]
pub struct Stale {
    /// Tries per transport and draw.
    #[arg(long, default_value_t = 1_000_000)]
    pub tries: u64,
    /// The seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// The firmware under QEMU, one mode per subcommand.
#[derive(Debug, Subcommand)]
pub enum Qemu {
    /// Build the firmware, boot it under QEMU and play the fetch scenarios for its
    /// free-running engine over its UART; fails when the commands and outcomes differ from the
    /// in-process run's.
    Run {
        /// The scenarios to play (all by default).
        #[arg(value_name = "SCENARIO", value_parser = scenario_names())]
        scenarios: Vec<String>,
        /// The board to boot: `microbit` (Cortex-M0) plays the fetch scenarios and, when none
        /// is named, the door scenarios too.
        #[arg(long, default_value = "mps2-an386", value_parser = board_names())]
        board: String,
    },
    /// Play each fetch scenario `--runs` times for the firmware (mps2-an386) through a byte
    /// stream that drops and flips each byte with probability `--p`; a verdict per run and a
    /// last line `firmware faults: runs N, same S, reported R, silent-wrong W, hangs H`.
    Faults {
        /// The scenarios to play (all by default).
        #[arg(value_name = "SCENARIO", value_parser = scenario_names())]
        scenarios: Vec<String>,
        /// The probability each byte is dropped, and each flipped.
        #[arg(long, value_name = "P", default_value_t = 0.01)]
        p: f64,
        /// Runs per scenario, each with its own seed.
        #[arg(long, default_value_t = 2)]
        runs: u32,
    },
    /// Reset the board through QEMU's monitor at a random (seeded) tick of each run, play each
    /// scenario `--runs` times on `--board`; a verdict per run and a last line `firmware
    /// resets: runs N, same S, reported R, silent-wrong W, lost L, doubled D, hangs H`.
    Resets {
        /// The scenarios to play (all by default).
        #[arg(value_name = "SCENARIO", value_parser = scenario_names())]
        scenarios: Vec<String>,
        /// Runs per scenario, each with its own seed.
        #[arg(long, default_value_t = 2)]
        runs: u32,
        /// The board to boot.
        #[arg(long, default_value = "mps2-an386", value_parser = board_names())]
        board: String,
    },
    /// Boot the image built with the firmware's `live` feature (mps2-an386) and draw the
    /// engine's refinement trees in the terminal as its trace events arrive; fails when the
    /// trees, commands or outcomes differ from the in-process run's.
    Live {
        /// The scenarios to play (all by default).
        #[arg(value_name = "SCENARIO", value_parser = scenario_names())]
        scenarios: Vec<String>,
        /// Write the trees rebuilt from the firmware's events as an HTML page, a run per
        /// scenario, when the scenarios are played.
        #[arg(long, value_name = "PATH")]
        html: Option<PathBuf>,
    },
}

/// What `upom` measures.
#[derive(Debug, Args)]
pub struct Upom {
    /// Problems per domain.
    #[arg(long, default_value_t = 50)]
    pub problems: u32,
    /// The seed of the problems, the worlds and UPOM.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The authors' chargeable-robot problems as they are (`domains::cr`).
    #[arg(long)]
    pub authors: bool,
    /// With `--authors`: seeds (runs) per problem and chooser.
    #[arg(long, default_value_t = 50, requires = "authors")]
    pub seeds: u32,
    /// With `--authors`: their problems by number (3,35,50,100,110,120 by default; `all` for
    /// their 123).
    #[arg(long, value_delimiter = ',', requires = "authors")]
    pub only: Vec<String>,
    /// With `--authors`, a part of their RAE's timing: within a tick a stack refines on to
    /// its next command (ours: one step per stack and tick).
    #[arg(long, requires = "authors")]
    pub refine: bool,
    /// With `--authors`, a part of their timing: a command lasts as many ticks as it costs
    /// (ours: one tick).
    #[arg(long, requires = "authors")]
    pub durations: bool,
    /// With `--authors`, a part of their timing: a robot's command waits while another of
    /// the robot's runs, as their commands hold the robot's locks.
    #[arg(long, requires = "authors")]
    pub locks: bool,
    /// With `--authors`: `--refine --durations --locks`.
    #[arg(long, requires = "authors")]
    pub their_timing: bool,
}

/// What the exhaustive search explores.
#[derive(Debug, Args)]
pub struct Explore {
    /// The most faults in a schedule.
    #[arg(long, default_value_t = 2)]
    pub k: usize,
    /// Only these scenarios (fetch and door, by name; all by default).
    #[arg(long, value_name = "SCENARIO", value_delimiter = ',', num_args = 1..,
          value_parser = all_scenario_names())]
    pub scenarios: Vec<String>,
    /// The transport.
    #[arg(long, default_value = "serial", value_parser = ["serial", "can", "slcan"])]
    pub transport: String,
    /// Worker threads (the scenarios are shared out).
    #[arg(long, default_value_t = 2)]
    pub threads: usize,
}

/// What slice of the hostile-platform campaign to run.
#[derive(Debug, Args)]
pub struct Hostile {
    /// Runs per domain.
    #[arg(long, default_value_t = 1000)]
    pub runs: u32,
    /// The campaign's seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Only these domains.
    #[arg(long, value_name = "NAME", value_delimiter = ',',
          value_parser = PossibleValuesParser::new(lab::campaigns::DOMAINS))]
    pub domain: Vec<String>,
    /// Only these engines: `small` (STACKS 4, DEPTH 8, TRIED 4, COMMANDS 3) or `tight`
    /// (2, 8, 1, 1).
    #[arg(long, value_name = "SHAPE", value_delimiter = ',', value_parser = ["small", "tight"])]
    pub engine: Vec<String>,
    /// The most steps of a run's hostile phase.
    #[arg(long, value_name = "STEPS", default_value_t = rae_host::hostile::Config::default().hostile)]
    pub steps: u32,
    /// The most inputs the platform sends in one step of the hostile phase.
    #[arg(long, value_name = "N", default_value_t = rae_host::hostile::Config::default().inputs)]
    pub inputs: u32,
}

/// The fetch and the door scenarios' names.
fn all_scenario_names() -> PossibleValuesParser {
    let fetch = domains::fetch::sim::SCENARIOS.iter().map(|s| s.name);
    PossibleValuesParser::new(fetch.chain(domains::door::sim::SCENARIOS.iter().map(|s| s.name)))
}

/// The boards' names, so a typo is answered with the nearest one.
fn board_names() -> PossibleValuesParser {
    PossibleValuesParser::new(lab::board::Board::ALL.map(|b| b.name()))
}

/// The fetch scenarios' names.
fn scenario_names() -> PossibleValuesParser {
    PossibleValuesParser::new(domains::fetch::sim::SCENARIOS.iter().map(|s| s.name))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_command_line_is_consistent() {
        Cli::command().debug_assert();
    }
}
