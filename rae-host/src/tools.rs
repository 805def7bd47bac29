//! Every host tool for a user's domain, in one call: [`main`] for one domain, or [`Cli`] for
//! several. A user's `main.rs` is
//!
//! ```ignore
//! fn main() -> std::process::ExitCode {
//!     rae::host::main::<Domain, Garden>("garden", scenarios(), Garden::believing)
//! }
//! ```
//!
//! and `cargo run -- --help` lists the commands: `run` (the scenarios acted in process: log,
//! refinement trees, metrics; `--html`, `--svg`, `--agenda-svg`), `plan` (SeRPE), `list`,
//! `bounds`, `hostile`, `faults`, `platform` (over `--serial`, `--tcp` or `--can`, lockstep or
//! `--free`; with `--live`, the trees drawn from the live trace on the same connection),
//! `monitor` and `live` (`monitor --live`: the trees from a live trace). With no command it
//! runs every scenario, as `run` does. The exit statuses are the project CLI's: 0 passed, 1 a
//! run failed its check, 2 a usage error, 3 the engine could not be reached.
//!
//! Each domain comes with its scenarios ([`Scenario`], Rust values) and a function that makes
//! its world from the state the engine believes (the hostile campaign's quiet phase hands the
//! engine's world over to it).

pub mod args;
pub mod plan;

use crate::faults::harness::Case;
use crate::faults::{Cases, Fault, Plan, Tally, Wire, PROBABILITIES};
use crate::hostile::{self, Config, Pool, Shape};
use crate::picture::Run;
use crate::scenario::Scenario;
use args::{Peer, Pictures};
use clap::builder::PossibleValuesParser;
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use rae_core::acting::sim::World;
use rae_core::wire::WireDomain;
use rae_core::{Domain, FirstApplicable};
use std::fmt::Debug;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The whole CLI for one domain named `name`, with its `scenarios` and the world made from
/// the engine's belief (`believed`, for the hostile campaign); parses the process's arguments
/// and runs the command. What [`Cli`] does with one domain.
pub fn main<D, W>(
    name: &'static str,
    scenarios: Vec<Scenario<D, W>>,
    believed: fn(&D::State) -> W,
) -> ExitCode
where
    D: WireDomain + Debug + 'static,
    W: World<D> + Clone + 'static,
    Case<D, W>: Sync,
{
    Cli::new(name).domain(name, scenarios, believed).run()
}

/// A user's CLI: a program name and the domains it knows, each with its scenarios.
pub struct Cli {
    name: &'static str,
    domains: Vec<Box<dyn Tools>>,
    /// What the scenarios hold that the engine cannot take ([`Scenario::misfits`]): any
    /// makes every command a usage error, each named.
    misfits: Vec<String>,
}

impl Cli {
    /// A CLI called `name` (in `--help` and its messages), with no domain yet.
    pub fn new(name: &'static str) -> Self {
        Cli {
            name,
            domains: Vec::new(),
            misfits: Vec::new(),
        }
    }

    /// Adds domain `D` as `name`, with its `scenarios` and the world made from the engine's
    /// belief (`believed`, for the hostile campaign's quiet phase). A command with no
    /// `--domain` takes every domain (`run`, `plan`, `bounds`, `hostile`, `faults`) or the
    /// first (`monitor`; `platform` finds its scenario by name).
    pub fn domain<D, W>(
        mut self,
        name: &'static str,
        scenarios: Vec<Scenario<D, W>>,
        believed: fn(&D::State) -> W,
    ) -> Self
    where
        D: WireDomain + Debug + 'static,
        W: World<D> + Clone + 'static,
        Case<D, W>: Sync,
    {
        self.misfits
            .extend(scenarios.iter().flat_map(|s| s.misfits()));
        self.domains.push(Box::new(Registered {
            name,
            scenarios,
            believed,
        }));
        self
    }

    /// Parses the process's arguments and runs the command.
    pub fn run(self) -> ExitCode {
        self.run_from(std::env::args_os())
    }

    /// Parses `args` (the program's name first) and runs the command; a usage error prints
    /// clap's message and exits 2, `--help` prints the commands and exits 0.
    pub fn run_from<I, T>(self, args: I) -> ExitCode
    where
        I: IntoIterator<Item = T>,
        T: Into<std::ffi::OsString> + Clone,
    {
        ExitCode::from(self.status_from(args))
    }

    /// [`Cli::run_from`], the exit status as a number (for a test to look at).
    pub fn status_from<I, T>(&self, args: I) -> u8
    where
        I: IntoIterator<Item = T>,
        T: Into<std::ffi::OsString> + Clone,
    {
        let parsed = self
            .command()
            .try_get_matches_from(args)
            .and_then(|m| Args::from_arg_matches(&m));
        match parsed {
            Ok(_) if !self.misfits.is_empty() => {
                for m in &self.misfits {
                    eprintln!("error: {m}");
                }
                2
            }
            Ok(args) => self.dispatch(args.command),
            Err(e) => {
                let _ = e.print();
                e.exit_code() as u8
            }
        }
    }

    /// The command line, its scenario and domain names the registered ones, so a typo is
    /// answered with the nearest.
    pub fn command(&self) -> clap::Command {
        let scenarios: Vec<&'static str> = self
            .domains
            .iter()
            .flat_map(|d| d.scenarios())
            .map(|(n, _)| n)
            .collect();
        let domains: Vec<&'static str> = self.domains.iter().map(|d| d.name()).collect();
        let names = || PossibleValuesParser::new(scenarios.clone());
        let domain = |c: clap::Command| {
            c.mut_arg("domain", |a| {
                a.value_parser(PossibleValuesParser::new(domains.clone()))
            })
        };
        Args::command()
            .name(self.name)
            .bin_name(self.name)
            .about(format!(
                "Acts in the {} domain{} against {} simulated world and shows what the engine \
                 did; plans; talks to an engine elsewhere; campaigns. With no command, acts \
                 every scenario.",
                domains.join(", "),
                if domains.len() == 1 { "" } else { "s" },
                if domains.len() == 1 { "its" } else { "their" },
            ))
            .mut_subcommand("run", |c| {
                c.mut_arg("scenarios", |a| a.value_parser(names()))
            })
            .mut_subcommand("plan", |c| {
                c.mut_arg("scenarios", |a| a.value_parser(names()))
            })
            .mut_subcommand("platform", |c| {
                c.mut_arg("scenario", |a| a.value_parser(names()))
            })
            .mut_subcommand("monitor", domain)
            .mut_subcommand("live", domain)
            .mut_subcommand("bounds", domain)
            .mut_subcommand("hostile", domain)
            .mut_subcommand("faults", domain)
    }

    /// The domains `chosen` names, or every one when it is empty.
    fn chosen<'a>(&'a self, chosen: &'a [String]) -> impl Iterator<Item = &'a dyn Tools> + 'a {
        let all = chosen.is_empty();
        self.domains
            .iter()
            .map(|d| &**d)
            .filter(move |d| all || chosen.iter().any(|c| c == d.name()))
    }

    /// The commands that print a table of the domains: `list`, `bounds`, `upom`.
    fn tables(&self, tool: Tool) -> u8 {
        match tool {
            Tool::List => {
                for d in &self.domains {
                    for (name, about) in d.scenarios() {
                        println!("{:<8} {name:<16} {about}", d.name());
                    }
                }
            }
            Tool::Bounds { domain } => {
                let rows: Vec<_> = self.chosen(&domain).map(|d| d.bounds()).collect();
                print!("{}", crate::bounds::table(&rows));
            }
            Tool::Upom { seeds, domain } => {
                for d in self.chosen(&domain) {
                    println!("{}", d.upom(seeds));
                }
            }
            _ => {}
        }
        0
    }

    fn dispatch(&self, tool: Option<Tool>) -> u8 {
        match tool {
            None => {
                self.unfit(&[], MAX_TICKS, false, false);
                self.act(&[], &Pictures::default(), MAX_TICKS, false).0
            }
            Some(Tool::Run {
                scenarios,
                pictures,
                ticks,
                strict,
                beliefs_may_part,
            }) => {
                let beliefs = strict && !beliefs_may_part;
                if self.unfit(&scenarios, ticks, strict, beliefs) {
                    return 2;
                }
                let (drawn, failed) = self.act(&scenarios, &pictures, ticks, beliefs);
                drawn.max(if strict { checked(&failed) } else { 0 })
            }
            Some(Tool::Plan { scenarios, irt }) => {
                let mut found = true;
                for d in &self.domains {
                    found &= d.plan(&scenarios, irt);
                }
                ok(found)
            }
            Some(tool @ (Tool::List | Tool::Bounds { .. } | Tool::Upom { .. })) => {
                self.tables(tool)
            }
            Some(Tool::Hostile(slice)) => self.hostile(&slice),
            Some(Tool::Faults { slice, domain }) => {
                let mut cases = Cases::new();
                for d in self.chosen(&domain) {
                    d.cases(&mut cases);
                }
                faults(&cases, &slice)
            }
            Some(Tool::Platform {
                peer,
                how,
                scenario,
            }) => self
                .domains
                .iter()
                .find_map(|d| d.platform(&peer, &scenario, &how))
                .unwrap_or(2),
            Some(Tool::Live {
                peer,
                seconds,
                html,
                domain,
            }) => self.dispatch(Some(Tool::Monitor {
                peer,
                seconds,
                live: true,
                html,
                domain,
            })),
            Some(Tool::Monitor {
                peer,
                seconds,
                live,
                html,
                domain,
            }) => {
                let known: Vec<(&str, u32)> =
                    self.domains.iter().map(|d| (d.name(), d.hash())).collect();
                let Some(d) = self.chosen(domain.as_slice()).next() else {
                    return 2;
                };
                let watch = Watch {
                    peer: &peer,
                    seconds,
                    live,
                    html: html.as_deref(),
                    known: &known,
                };
                d.monitor(&watch)
            }
        }
    }

    /// What keeps the scenarios named (every one when none is) from running as written
    /// ([`Tools::unfit`]), a line each on stderr: errors when `strict` (then `true`: nothing
    /// may run), else warnings before the runs (a run cut short by `--ticks` on purpose).
    fn unfit(&self, names: &[String], ticks: u32, strict: bool, beliefs: bool) -> bool {
        let unfit = self
            .domains
            .iter()
            .flat_map(|d| d.unfit(names, ticks, beliefs));
        let mut any = false;
        for line in unfit {
            eprintln!("{}: {line}", if strict { "error" } else { "warning" });
            any = true;
        }
        strict && any
    }

    /// The scenarios named (every one when none is), acted in process and printed; the
    /// pictures asked for drawn; each run stops at `ticks`. The status of the drawing, and a
    /// line for each run in which a task did not end accomplished (or, with `beliefs`, in which
    /// the engine's beliefs and the world parted).
    fn act(
        &self,
        names: &[String],
        pictures: &Pictures,
        ticks: u32,
        beliefs: bool,
    ) -> (u8, Vec<String>) {
        let mut runs = Vec::new();
        let mut failed = Vec::new();
        for d in &self.domains {
            d.act(
                names,
                ticks,
                pictures.wanted().then_some(&mut runs),
                &mut failed,
                beliefs,
            );
        }
        (draw(pictures, self.name, &runs), failed)
    }

    fn hostile(&self, slice: &args::Hostile) -> u8 {
        let config = Config {
            hostile: slice.steps,
            inputs: slice.inputs,
            ..Config::default()
        };
        let shapes: Vec<Shape> = Shape::ALL
            .into_iter()
            .filter(|s| slice.engine.is_empty() || slice.engine.iter().any(|e| e == s.name()))
            .collect();
        if let Some(k) = slice.run {
            for d in self.chosen(&slice.domain) {
                for &shape in &shapes {
                    let seed = hostile::run_seed(slice.seed, d.name(), shape, k);
                    println!(
                        "== hostile {} {}: run {k}, seed {seed:#x}",
                        d.name(),
                        shape.name()
                    );
                    print!("{}", d.hostile_replay(&config, shape, seed));
                }
            }
            return 0;
        }
        let start = std::time::Instant::now();
        println!("{}", hostile::heading());
        let mut total = hostile::Violations::default();
        let (mut runs, mut waiting) = (0, 0);
        for d in self.chosen(&slice.domain) {
            let tallies = d.hostile(&config, &shapes, slice.seed, slice.runs);
            for (&shape, t) in shapes.iter().zip(&tallies) {
                println!("{}", hostile::line(d.name(), shape, t));
                if let Some((k, seed)) = t.first {
                    println!(
                        "first violation: {} {}: run {k}, seed {seed:#x} (replay: hostile \
                         --domain {} --engine {} --seed {} --run {k})",
                        d.name(),
                        shape.name(),
                        d.name(),
                        shape.name(),
                        slice.seed
                    );
                }
                total.merge(&t.violations);
                runs += t.runs;
                waiting += t.waiting;
            }
        }
        println!(
            "hostile: runs {runs}, seed {}, waiting {waiting} (every open stack at a \
             wait_until whose test does not hold: not a violation), violations: {total} \
             ({:.1} s)",
            slice.seed,
            start.elapsed().as_secs_f64()
        );
        ok(total.total() == 0)
    }
}

/// 0 when `passed`, else 1.
fn ok(passed: bool) -> u8 {
    u8::from(!passed)
}

/// The command line of a user's CLI; its name, about and the names it accepts are set from
/// the domains ([`Cli::command`]).
#[derive(Debug, Parser)]
#[command(
    after_help = "Exit status: 0 when every run passed its check, 1 when one failed it \
                        (a platform run whose wire differs from the in-process run, a violation \
                        of the hostile campaign, a plan not found), 2 on a usage error, 3 when \
                        the engine could not be reached (`platform`, `monitor`: a refused port, \
                        an unreachable host or a missing device, tried for `--wait` seconds)."
)]
struct Args {
    /// What to run; every scenario acted when left out.
    #[command(subcommand)]
    command: Option<Tool>,
}

/// The commands of a user's CLI.
#[derive(Debug, Subcommand)]
enum Tool {
    /// Act scenarios in process (all by default): log, refinement trees and metrics.
    Run {
        /// The scenarios, by name (`list` names them).
        #[arg(value_name = "SCENARIO")]
        scenarios: Vec<String>,
        /// Where to draw the runs.
        #[command(flatten)]
        pictures: Pictures,
        /// The most ticks a run may take; one that reaches it with stacks still open says
        /// what each waits for.
        #[arg(long, value_name = "N", default_value_t = MAX_TICKS)]
        ticks: u32,
        /// Exit 1 when a task of a run does not end accomplished (it failed, or was still
        /// open at the tick limit), when a part of its script never came to pass (a
        /// scripted failure never reached), or when the engine's beliefs and the simulated
        /// world parted (the `note:` lines: what the scenario did not tell the engine, a
        /// command whose report left its model unmet, a told fact the world did not take),
        /// with a line per such run: a check for a script or CI. A scenario that cannot
        /// pass it as written is refused before anything runs (status 2): a task or fact
        /// timed at or after `--ticks`, an engine not told what its world starts with.
        #[arg(long)]
        strict: bool,
        /// With `--strict`, notes of the engine's beliefs and the world parting do not fail
        /// a run (a world that misreports on purpose).
        #[arg(long, requires = "strict")]
        beliefs_may_part: bool,
    },
    /// SeRPE's plan for each task of the scenarios (all by default), each alone from the
    /// scenario's initial state (IRT's where a `concurrent!` is met); when none is found, why,
    /// and the partial plan marked so; exits 1 when one is not found.
    Plan {
        /// The scenarios, by name.
        #[arg(value_name = "SCENARIO")]
        scenarios: Vec<String>,
        /// Plan with IRT (concurrent branches, their steps interleaved) from the start.
        #[arg(long)]
        irt: bool,
    },
    /// Name the scenarios, with their domain.
    List,
    /// Per domain: the work per resume, per Instances call, per Progress and step, and the
    /// bytes of its state, frames and engine.
    Bounds {
        /// Only these domains.
        #[arg(long, value_name = "NAME", value_delimiter = ',')]
        domain: Vec<String>,
    },
    /// The choosers compared on the scenarios: first-applicable, SeRPE lookahead and UPOM
    /// (5, 25 and 100 rollouts, by efficiency and by success), each scenario acted once per
    /// seed; the UPOM authors' metrics (success ratio, retry ratio, efficiency) and the median
    /// time per decision.
    Upom {
        /// Seeds per scenario (the choosers draw from them; the world is the scenario's).
        #[arg(long, value_name = "N", default_value_t = 5)]
        seeds: u32,
        /// Only these domains.
        #[arg(long, value_name = "NAME", value_delimiter = ',')]
        domain: Vec<String>,
    },
    /// The hostile-platform campaign: seeded runs of the engine in process against a platform
    /// that sends anything the wire can carry, then turns quiet; a row per domain and engine of
    /// the violations found. Exits 1 on any.
    Hostile(args::Hostile),
    /// The fault campaign: seeded free-running runs of the scenarios over a wire that drops,
    /// flips, duplicates, delays or cuts, or restarts the platform's end; a row per transport
    /// × fault × probability, each run classified against the in-process run.
    Faults {
        /// The slice to run.
        #[command(flatten)]
        slice: args::Faults,
        /// Only these domains' scenarios.
        #[arg(long, value_name = "NAME", value_delimiter = ',')]
        domain: Vec<String>,
    },
    /// Play a scenario as the platform of an engine reached over a serial device, TCP or CAN,
    /// in lockstep, or in real time with `--free` for a free-running engine such as a board's
    /// firmware; fails when the wire differs from the in-process run. With `--live`, the same
    /// connection's live trace (an image built with rae's `live` feature) draws the engine's
    /// trees as they grow, as `live` does, while the scenario is played.
    Platform {
        /// Where the engine is.
        #[command(flatten)]
        peer: Peer,
        /// How to play: lockstep or free, with the live view or without.
        #[command(flatten)]
        how: args::Play,
        /// The scenario to play.
        #[arg(value_name = "SCENARIO")]
        scenario: String,
    },
    /// Print every message an engine reached over a serial device, TCP or CAN sends, in the
    /// domain's words (a hello of another domain says so), until it closes the connection or
    /// time is up. Sends nothing.
    Monitor {
        /// Where the engine is.
        #[command(flatten)]
        peer: Peer,
        /// How long to watch.
        #[arg(long, value_name = "SECONDS", default_value_t = 10.0)]
        seconds: f64,
        /// Draw the engine's refinement trees as they grow, from its live trace, redrawing the
        /// terminal; the messages themselves are not printed.
        #[arg(long)]
        live: bool,
        /// Write the trees rebuilt from the live trace as an HTML page, again every second
        /// while events come and when the watch ends.
        #[arg(long, value_name = "PATH")]
        html: Option<PathBuf>,
        /// The domain the engine runs (the first one when left out).
        #[arg(long, value_name = "NAME")]
        domain: Option<String>,
    },
    /// `monitor --live`: draw the trees of an engine reached over a serial device, TCP or CAN
    /// as they grow, from its live trace (a firmware built with rae's `live` feature),
    /// redrawing the terminal. It only listens: for an engine whose one link is also its
    /// platform's (a board's UART, QEMU's socket), `platform --live` plays and draws at once.
    Live {
        /// Where the engine is.
        #[command(flatten)]
        peer: Peer,
        /// How long to watch.
        #[arg(long, value_name = "SECONDS", default_value_t = 10.0)]
        seconds: f64,
        /// Write the trees as an HTML page too, again every second while events come.
        #[arg(long, value_name = "PATH")]
        html: Option<PathBuf>,
        /// The domain the engine runs (the first one when left out).
        #[arg(long, value_name = "NAME")]
        domain: Option<String>,
    },
}

/// What a monitor is asked.
struct Watch<'a> {
    peer: &'a Peer,
    seconds: f64,
    live: bool,
    html: Option<&'a Path>,
    /// Every domain the CLI knows, by hash, to name the one a hello is of.
    known: &'a [(&'a str, u32)],
}

/// One domain's tools, its types hidden, so a CLI holds domains of any type.
trait Tools {
    /// The domain's name on the command line.
    fn name(&self) -> &'static str;
    /// Its hash, as its hello says it.
    fn hash(&self) -> u32;
    /// Its scenarios: name and what each shows.
    fn scenarios(&self) -> Vec<(&'static str, &'static str)>;
    /// Acts the scenarios named (all when none is), each for at most `ticks`, and prints
    /// each; keeps their runs for pictures when asked.
    /// Each run in which a task did not end accomplished adds a line to `failed`; with
    /// `beliefs`, so does each run with notes of the engine's beliefs and the world parting.
    fn act(
        &self,
        names: &[String],
        ticks: u32,
        runs: Option<&mut Vec<Run>>,
        failed: &mut Vec<String>,
        beliefs: bool,
    );
    /// What keeps the scenarios named (all when none is) from running as written, one line
    /// each: what they time where a run of `ticks` stops ([`Scenario::too_late`]) and, with
    /// `beliefs`, what the engine would start believing other than its world
    /// ([`Scenario::untold`]).
    fn unfit(&self, names: &[String], ticks: u32, beliefs: bool) -> Vec<String>;
    /// Plans each task of the scenarios named (with IRT when `irt`); whether every plan was
    /// found.
    fn plan(&self, names: &[String], irt: bool) -> bool;
    /// The domain's work and memory figures.
    fn bounds(&self) -> crate::bounds::Row;
    /// The hostile campaign, a tally per shape.
    fn hostile(
        &self,
        config: &Config,
        shapes: &[Shape],
        seed: u64,
        runs: u32,
    ) -> Vec<hostile::Tally>;
    /// Run `seed` of the hostile campaign on `shape`, told in words ([`hostile::replay`]).
    fn hostile_replay(&self, config: &Config, shape: Shape, seed: u64) -> String;
    /// Adds the scenarios to the fault campaign's.
    fn cases(&self, cases: &mut Cases);
    /// Every chooser's metrics over the scenarios, `seeds` times each ([`crate::upom::scenario_table`]).
    fn upom(&self, seeds: u32) -> String;
    /// Plays scenario `name` for the engine at `peer`, as `how` says, if it is one of this
    /// domain's.
    fn platform(&self, peer: &Peer, name: &str, how: &args::Play) -> Option<u8>;
    /// Watches an engine of this domain.
    fn monitor(&self, watch: &Watch<'_>) -> u8;
}

/// A domain as a CLI holds it.
struct Registered<D: Domain, W> {
    name: &'static str,
    scenarios: Vec<Scenario<D, W>>,
    believed: fn(&D::State) -> W,
}

impl<D: WireDomain, W> Registered<D, W> {
    /// The domain as the hostile campaign plays it.
    fn hostile_case(&self) -> hostile::Case<D, W> {
        hostile::Case {
            name: self.name,
            xi: D::State::default(),
            world: self.believed,
            pool: Pool::new(),
        }
    }

    /// The scenarios `names` names, or every one.
    fn named<'a>(&'a self, names: &'a [String]) -> impl Iterator<Item = &'a Scenario<D, W>> {
        self.scenarios
            .iter()
            .filter(move |s| names.is_empty() || names.iter().any(|n| n == s.name))
    }
}

/// Ticks an in-process run may take unless `run --ticks` says otherwise.
pub const MAX_TICKS: u32 = 200;

impl<D, W> Tools for Registered<D, W>
where
    D: WireDomain + Debug + 'static,
    W: World<D> + Clone + 'static,
    Case<D, W>: Sync,
{
    fn name(&self) -> &'static str {
        self.name
    }

    fn hash(&self) -> u32 {
        D::HASH
    }

    fn scenarios(&self) -> Vec<(&'static str, &'static str)> {
        self.scenarios.iter().map(|s| (s.name, s.about)).collect()
    }

    fn act(
        &self,
        names: &[String],
        ticks: u32,
        mut runs: Option<&mut Vec<Run>>,
        failed: &mut Vec<String>,
        beliefs: bool,
    ) {
        for s in self.named(names) {
            let report = s.act(&mut FirstApplicable, ticks);
            let title = format!("{} / {}: {}", self.name, s.name, s.about);
            print!("{}", report.text(&title));
            print!("{}", report.limit_reached(ticks, s.name));
            print!("{}", report.unfired());
            println!();
            let (done, lost) = report.outcomes;
            let open = (s.script.tasks.len() as u32).saturating_sub(done + lost);
            if lost > 0 || open > 0 {
                failed.push(format!(
                    "{} / {}: {done} accomplished, {lost} failed, {open} without an outcome",
                    self.name, s.name
                ));
            }
            if !report.unfired.is_empty() {
                failed.push(format!(
                    "{} / {}: {} part(s) of the script never came to pass (the `--` lines above)",
                    self.name,
                    s.name,
                    report.unfired.len()
                ));
            }
            if beliefs && report.divergences > 0 {
                failed.push(format!(
                    "{} / {}: {} note(s) of the engine's beliefs and the world parting",
                    self.name, s.name, report.divergences
                ));
            }
            if let Some(runs) = runs.as_deref_mut() {
                runs.push(report.picture(title));
            }
        }
    }

    fn unfit(&self, names: &[String], ticks: u32, beliefs: bool) -> Vec<String> {
        let untold = move |s: &Scenario<D, W>| if beliefs { s.untold() } else { Vec::new() };
        self.named(names)
            .flat_map(|s| [s.too_late(ticks), untold(s)].concat())
            .collect()
    }

    fn plan(&self, names: &[String], irt: bool) -> bool {
        let mut found = true;
        for s in self.named(names) {
            let heading = format!("{} / {}", self.name, s.name);
            for (_, task) in s.script.tasks {
                let (text, ok) = plan::plan::<D>(&heading, task, &s.initial_state(), irt);
                print!("{text}");
                found &= ok;
            }
        }
        found
    }

    fn bounds(&self) -> crate::bounds::Row {
        crate::bounds::row::<D>(self.name)
    }

    fn upom(&self, seeds: u32) -> String {
        crate::upom::scenario_table(self.name, &self.scenarios, seeds)
    }

    fn hostile(
        &self,
        config: &Config,
        shapes: &[Shape],
        seed: u64,
        runs: u32,
    ) -> Vec<hostile::Tally> {
        let case = self.hostile_case();
        shapes
            .iter()
            .map(|&shape| hostile::tally(&case, config, shape, seed, runs))
            .collect()
    }

    fn hostile_replay(&self, config: &Config, shape: Shape, seed: u64) -> String {
        hostile::replay(&self.hostile_case(), config, shape, seed)
    }

    fn cases(&self, cases: &mut Cases) {
        for s in &self.scenarios {
            cases.add(s);
        }
    }

    fn platform(&self, peer: &Peer, name: &str, how: &args::Play) -> Option<u8> {
        let s = self.scenarios.iter().find(|s| s.name == name)?;
        let place = peer.place();
        println!("== platform for {place} / {}: {}", s.name, s.about);
        let local = s.act(&mut FirstApplicable, MAX_TICKS);
        let played = if how.live {
            let heading = format!("live: {} engine at {place} / {}", self.name, s.name);
            play_live(&place, s, &peer.options(), how, &heading).map(|(r, v)| (r, Some(v)))
        } else {
            crate::connect::platform_for(&place, s, &peer.options(), how.free).map(|r| (r, None))
        };
        let (report, view) = match played {
            Ok(r) => r,
            Err(e) => return Some(unreachable_or_failed(&e)),
        };
        for (t, l) in &report.lines {
            println!("[t={t:>2}] {l}");
        }
        let wire = crate::remote::wire_lines(local.recorder.stamped());
        let same = if how.free {
            crate::remote::same_actions(&report.lines, &wire, &s.script)
        } else {
            report.lines == wire
        };
        println!(
            "-- {} steps; {}",
            report.steps,
            if same {
                "same as the in-process run"
            } else {
                "DIFFERS from the in-process run"
            }
        );
        if let Some(view) = view {
            println!("{}", live_verdict(&view, &local.recorder));
        }
        Some(ok(same))
    }

    fn monitor(&self, watch: &Watch<'_>) -> u8 {
        let duration = std::time::Duration::from_secs_f64(watch.seconds.max(0.0));
        let (place, options) = (watch.peer.place(), watch.peer.options());
        let mut out = std::io::stdout().lock();
        if watch.live || watch.html.is_some() {
            let watched = crate::live::monitor_for::<D>(
                &place, duration, &options, &mut out, watch.live, watch.html,
            );
            match watched {
                Ok(w) => {
                    let c = w.counts;
                    println!(
                        "-- {} messages, {} trace events; dropped: {} by the engine, {} frames \
                         damaged",
                        w.messages, c.events, c.lost, c.damaged
                    );
                    0
                }
                Err(e) => unreachable_or_failed(&e),
            }
        } else {
            match crate::connect::monitor::<D>(&place, duration, &options, &mut out, watch.known) {
                Ok(w) => {
                    println!("-- {} messages, {} frames dropped", w.messages, w.dropped);
                    0
                }
                Err(e) => unreachable_or_failed(&e),
            }
        }
    }
}

/// `run --strict`'s check: 1, with a line per run that `failed` it (a task of the run did not
/// end accomplished: it failed, or was still open at the tick limit; or a part of its script
/// never came to pass); 0 when none did.
fn checked(failed: &[String]) -> u8 {
    if failed.is_empty() {
        return 0;
    }
    println!("-- run --strict: {} run(s) failed the check:", failed.len());
    for line in failed {
        println!("   {line}");
    }
    1
}

/// Writes the pictures asked for; the exit status: 1 when one could not be written, else 0.
pub fn draw(pictures: &Pictures, heading: &str, runs: &[Run]) -> u8 {
    use crate::picture;
    let files = [
        (&pictures.html, picture::page::html(heading, runs)),
        (&pictures.svg, picture::trees_file(runs)),
        (&pictures.agenda_svg, picture::agenda_file(runs)),
    ];
    for (path, text) in files {
        let Some(path) = path else { continue };
        if let Err(e) = std::fs::write(path, text) {
            eprintln!("cannot write {}: {e}", path.display());
            return 1;
        }
        eprintln!("wrote {}", path.display());
    }
    0
}

/// A run with an engine elsewhere that ended in `e`: said on stderr; the exit status, 3 when
/// the engine could not be reached (with how to wait longer), else 1.
pub fn unreachable_or_failed(e: &std::io::Error) -> u8 {
    if let Some(u) = crate::connect::Unreached::of(e) {
        eprintln!("{u}; `--wait SECONDS` tries longer, for a peer still starting");
        3
    } else {
        eprintln!("{e}");
        1
    }
}

/// `platform --live`: plays `s` for the engine at `place` while its live trace builds the view,
/// redrawn on a terminal (printed once at the end otherwise) and written as a page to
/// `--html` every second while events come and at the end.
fn play_live<D: WireDomain, W: World<D> + Clone>(
    place: &crate::connect::place::Where,
    s: &Scenario<D, W>,
    options: &crate::connect::port::Options,
    how: &args::Play,
    heading: &str,
) -> std::io::Result<(crate::remote::WireReport, crate::live::LiveView<D>)> {
    use crate::live::LiveView;
    use std::io::{IsTerminal, Write};
    use std::time::{Duration, Instant};
    let terminal = std::io::stdout().is_terminal();
    // The engine starts from its declared defaults and is told the scenario's known facts.
    let mut view = LiveView::with(
        crate::render::Recorder::new().with_code_names(W::code_name),
        D::State::default(),
    );
    let mut written: Option<Instant> = None;
    let mut draw = |v: &LiveView<D>| {
        if terminal {
            let mut out = std::io::stdout().lock();
            let _ = out.write_all(v.screen(heading, 8).as_bytes());
            let _ = out.flush();
        }
        if let Some(path) = &how.html {
            if written.is_none_or(|w| w.elapsed() >= Duration::from_secs(1)) {
                let _ = std::fs::write(path, v.page(heading));
                written = Some(Instant::now());
            }
        }
    };
    let every = Duration::from_millis(100);
    let report =
        crate::live::platform_live_for(place, s, options, how.free, &mut view, every, &mut draw)?;
    if !terminal {
        print!("{}", view.text(heading, 0));
    }
    if let Some(path) = &how.html {
        std::fs::write(path, view.page(heading))?;
        eprintln!("wrote {}", path.display());
    }
    Ok((report, view))
}

/// The live view's last line: what came, and whether the trees rebuilt from the engine's events
/// are the in-process run's (`local`). A free run's may differ where the timing changes what the
/// engine heard when; the verdict of `platform` is the wire's.
fn live_verdict<D: WireDomain>(
    view: &crate::live::LiveView<D>,
    local: &crate::render::Recorder,
) -> String {
    let c = view.counts();
    if c.events == 0 {
        return "-- live: no trace event came (an image built without rae's `live` feature?)"
            .to_string();
    }
    format!(
        "-- live: {} trace events; dropped: {} by the engine, {} frames damaged; trees {}",
        c.events,
        c.lost,
        c.damaged,
        if view.recorder().tree() == local.tree() {
            "the in-process run's"
        } else {
            "DIFFER from the in-process run's"
        }
    )
}

/// The fault campaign over `cases`, or the slice of it asked for: a row per transport × fault
/// × p, then the totals and the wall time; the exit status (2 when there are no cases, else 0:
/// the table is the verdict).
pub fn faults(cases: &Cases, slice: &args::Faults) -> u8 {
    let named = |all: &[&'static str], chosen: &[String]| -> Vec<usize> {
        (0..all.len())
            .filter(|k| chosen.is_empty() || chosen.iter().any(|c| c == all[*k]))
            .collect()
    };
    let wires: Vec<Wire> = named(&Wire::ALL.map(Wire::name), &slice.transport)
        .into_iter()
        .map(|k| Wire::ALL[k])
        .collect();
    let kinds: Vec<Fault> = named(&Fault::ALL.map(Fault::name), &slice.fault)
        .into_iter()
        .map(|k| Fault::ALL[k])
        .collect();
    let ps = if slice.p.is_empty() {
        PROBABILITIES.to_vec()
    } else {
        slice.p.clone()
    };
    let plan = Plan {
        rows: Plan::rows(&wires, &kinds, &ps),
        runs: slice.runs,
        seed: slice.seed,
        budget: slice.budget,
        threads: slice.threads,
    };
    if cases.is_empty() {
        eprintln!("no scenarios to play");
        return 2;
    }
    if slice.run.is_some() || slice.hangs {
        return faults_one_by_one(cases, &plan, slice.run, slice.trace);
    }
    let start = std::time::Instant::now();
    let tallies = crate::faults::campaign(cases, &plan);
    println!("{}", crate::faults::campaign::heading());
    let mut total = Tally::default();
    for (row, t) in plan.rows.iter().zip(&tallies) {
        println!("{}", crate::faults::campaign::line(row, t));
        total.merge(t);
    }
    println!(
        "{} scenarios, seed {}, budget {} ticks, {} threads: {:.1} s",
        cases.len(),
        plan.seed,
        plan.budget,
        plan.threads,
        start.elapsed().as_secs_f64()
    );
    println!(
        "hangs stuck: link without a peer {}, engine busy {}, an outcome never told {}",
        total.stuck[0], total.stuck[1], total.stuck[2]
    );
    println!("{}", total.retimed_line());
    println!("faults: {total}");
    0
}

/// The runs of `plan` one by one: run `only` of each row, its verdict printed, or every run,
/// the hung ones printed.
fn faults_one_by_one(cases: &Cases, plan: &Plan, only: Option<u32>, trace: bool) -> u8 {
    use crate::faults::campaign::{guarded, line, run_seed};
    use crate::faults::harness::Verdict;
    let mut total = Tally::default();
    for row in &plan.rows {
        let mut t = Tally::default();
        let ks = match only {
            Some(k) => k..k + 1,
            None => 0..plan.runs,
        };
        for k in ks {
            let seed = run_seed(plan.seed, row, k);
            let play = || guarded(cases, *row, k, seed, plan.budget);
            let run = match trace {
                true => crate::faults::harness::traced(play),
                false => play(),
            };
            if only.is_some() || run.verdict == Verdict::Hang {
                println!(
                    "{} {} {}%: run {k}, scenario {}, seed {seed:#x}: {:?}, stuck {:?}, {} ticks",
                    row.wire.name(),
                    row.fault.name(),
                    row.p * 100.0,
                    cases.name(k as usize),
                    run.verdict,
                    run.stuck,
                    run.ticks
                );
            }
            t.add(run);
        }
        println!("{}", line(row, &t));
        total.merge(&t);
    }
    println!("{}", total.retimed_line());
    println!("faults: {total}");
    0
}
