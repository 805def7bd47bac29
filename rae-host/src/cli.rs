//! The command line's shape: its subcommands and options, parsed by `clap`. What each command
//! does is in `main.rs`.

use clap::builder::PossibleValuesParser;
use clap::{Args, Parser, Subcommand};
pub use rae_host::tools::args::{Faults, Peer, Pictures};
use std::path::PathBuf;

/// Acts in the chapter's domains against their simulators and shows what the engine did: its
/// log, refinement trees and metrics. With no command, runs the main job: the fetch scenarios,
/// then the docks, then the doors. The project's own measurements (its firmware under QEMU,
/// the figure tables) are the lab's: `cargo run -p lab -- --help`.
#[derive(Debug, Parser)]
#[command(
    name = "rae-host",
    version,
    after_help = "Exit status: 0 when every run passed its check, 1 when one failed it \
                  (e.g. the firmware's wire differs from the in-process run), 2 on a usage \
                  error or when a tool it needs is missing, 3 when the engine could not be \
                  reached (`platform`, `monitor`: a refused port, an unreachable host or a \
                  missing device, tried for `--wait` seconds, 1.5 by default)."
)]
pub struct Cli {
    /// What to run; the main job when left out.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run fetch scenarios (all by default): log, refinement trees and metrics.
    Fetch {
        /// The scenarios to run, by name (`rae-host list` names them).
        #[arg(value_name = "SCENARIO", value_parser = scenario_names())]
        scenarios: Vec<String>,
        /// Where to draw the runs.
        #[command(flatten)]
        pictures: Pictures,
    },
    /// SeRPE's plan for the slides' put-in-pile, then acting with and without lookahead.
    Docks {
        /// Where to draw the two acting runs.
        #[command(flatten)]
        pictures: Pictures,
    },
    /// Opening the four kinds of door, and doors that misbehave.
    Door {
        /// Where to draw the runs.
        #[command(flatten)]
        pictures: Pictures,
    },
    /// Play a fetch scenario as the platform of an engine reached over a serial device, TCP
    /// (such as the firmware under a QEMU started with `-serial tcp:127.0.0.1:4444,server=on`)
    /// or CAN, in lockstep, or in real time with `--free` for a free-running engine such as the
    /// firmware; fails when the wire differs from the in-process run.
    Platform {
        /// Where the engine is.
        #[command(flatten)]
        peer: Peer,
        /// The engine runs free on its own clock: play in real time, and compare the commands
        /// and outcomes, not their ticks.
        #[arg(long)]
        free: bool,
        /// The scenario to play.
        #[arg(value_name = "SCENARIO", value_parser = scenario_names())]
        scenario: String,
    },
    /// Print every message an engine reached over a serial device, TCP or CAN sends, in the
    /// fetch domain's words, until it closes the connection or time is up. Sends nothing.
    Monitor {
        /// Where the engine is.
        #[command(flatten)]
        peer: Peer,
        /// How long to watch.
        #[arg(long, value_name = "SECONDS", default_value_t = 10.0)]
        seconds: f64,
        /// Draw the engine's refinement trees as they grow, from the trace events of its live
        /// trace, redrawing the terminal; the messages themselves are not printed.
        #[arg(long)]
        live: bool,
        /// Write the trees rebuilt from the live trace as an HTML page, again every second
        /// while events come and when the watch ends, with the spans where events were
        /// dropped marked.
        #[arg(long, value_name = "PATH")]
        html: Option<PathBuf>,
    },
    /// The fault campaign: seeded free-running runs of the fetch and door scenarios over a
    /// wire that drops, flips, duplicates, delays or cuts, or restarts the platform's end;
    /// a row per transport × fault × probability, each run classified against the in-process
    /// run.
    Faults(Faults),
    /// The bounded exhaustive search: every placement of up to K faults (a frame lost,
    /// duplicated or delayed past its retransmission, a stale frame of an earlier session, a
    /// restart of either end, the engine's under the same number too) on each fetch and door scenario's run of the real link, endpoint
    /// and session code; a line per scenario, the violating schedules, and a last line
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
    /// Name the fetch scenarios.
    List,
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
          value_parser = PossibleValuesParser::new(rae_host::hostile::DOMAINS))]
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

/// The fetch scenarios' names, so a typo is answered with the nearest one.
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
