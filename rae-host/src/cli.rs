//! The command line's shape: its subcommands and options, parsed by `clap`. What each command
//! does is in `main.rs`.

use clap::builder::PossibleValuesParser;
use clap::{Parser, Subcommand};
pub use rae_host::tools::args::{Peer, Pictures};
use std::path::PathBuf;

/// Acts in the chapter's domains against their simulators and shows what the engine did: its
/// log, refinement trees and metrics. With no command, runs the main job: the fetch scenarios,
/// then the docks, then the doors. The project's own measurements (its firmware under QEMU,
/// the figure tables, the fault, exhaustive and hostile campaign tables) are the lab's:
/// `cargo run -p lab -- --help`.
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
    /// Name the fetch scenarios.
    List,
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
