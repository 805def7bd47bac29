//! The command line's shape: its subcommands and options, parsed by `clap`. What each command
//! does is in `main.rs`.

use clap::builder::PossibleValuesParser;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Acts in the chapter's domains against their simulators and shows what the engine did: its
/// log, refinement trees and metrics. With no command, runs the main job: the fetch scenarios,
/// then the docks, then the doors.
#[derive(Debug, Parser)]
#[command(
    name = "rae-host",
    version,
    after_help = "Exit status: 0 when every run passed its check, 1 when one failed it \
                  (e.g. the firmware's wire differs from the in-process run), 2 on a usage \
                  error or when a tool it needs is missing."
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
    /// Build the firmware, boot it under QEMU and play the fetch scenarios for it over its
    /// UART; fails when the wire differs from the in-process run.
    Qemu {
        /// The scenarios to play (all by default).
        #[arg(value_name = "SCENARIO", value_parser = scenario_names())]
        scenarios: Vec<String>,
    },
    /// Play a fetch scenario as the platform of an engine reached over TCP, such as the
    /// firmware under a QEMU started with `-serial tcp:127.0.0.1:4444,server=on`; fails when
    /// the wire differs from the in-process run.
    Platform {
        /// Where the engine is.
        #[command(flatten)]
        peer: Peer,
        /// The scenario to play.
        #[arg(value_name = "SCENARIO", value_parser = scenario_names())]
        scenario: String,
    },
    /// Print every message an engine reached over TCP sends, in the fetch domain's words,
    /// until it closes the connection or time is up. Sends nothing.
    Monitor {
        /// Where the engine is.
        #[command(flatten)]
        peer: Peer,
        /// How long to watch.
        #[arg(long, value_name = "SECONDS", default_value_t = 10.0)]
        seconds: f64,
    },
    /// The authors' metrics (success ratio, retry ratio, efficiency) and the time per decision
    /// of first-applicable, SeRPE lookahead and UPOM on seeded random problems.
    Upom {
        /// Problems per domain.
        #[arg(long, default_value_t = 50)]
        problems: u32,
        /// The seed of the problems, the worlds and UPOM.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// The engine's and the planner's memory figures.
    Sizes,
    /// The bytes each kind of message takes on the wire.
    WireSizes,
    /// Name the fetch scenarios.
    List,
}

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
    /// Its TCP address, HOST:PORT.
    #[arg(long, value_name = "HOST:PORT")]
    pub tcp: String,
    /// How long to keep trying to connect, for a peer that is still starting.
    #[arg(long, value_name = "SECONDS", default_value_t = 20.0)]
    pub wait: f64,
}

impl Peer {
    /// How long to keep trying to connect.
    pub fn patience(&self) -> std::time::Duration {
        std::time::Duration::from_secs_f64(self.wait.max(0.0))
    }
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
