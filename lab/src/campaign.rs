//! `lab faults`, `lab explore`, `lab hostile`: the project's own campaign tables, the
//! campaigns of `rae-host` played over the project's scenarios and domains
//! ([`lab::campaigns`]).

use crate::cli;
use std::process::ExitCode;

/// The fault campaign over the fetch and door scenarios, or the slice of it asked for.
pub fn faults(slice: &cli::Faults) -> ExitCode {
    ExitCode::from(rae_host::tools::faults(&lab::campaigns::cases(), slice))
}

/// The exhaustive search: a line per scenario, the violating schedules, the time, and the
/// summary as the last line. Exits 1 on any violation.
pub fn explore(what: &cli::Explore) -> ExitCode {
    use rae_host::faults::explore::{describe, explore, line, summary, Options};
    use rae_host::faults::Wire;
    let cases = lab::campaigns::cases();
    let scenarios = (0..cases.len())
        .filter(|k| what.scenarios.is_empty() || what.scenarios.iter().any(|n| n == cases.name(*k)))
        .collect();
    let wire = Wire::ALL
        .into_iter()
        .find(|w| w.name() == what.transport)
        .unwrap_or(Wire::Serial);
    let options = Options {
        k: what.k,
        wire,
        scenarios,
        ledger: true,
        threads: what.threads,
    };
    let start = std::time::Instant::now();
    let searched = explore(&cases, &options);
    for s in &searched {
        println!("{}", line(s));
    }
    for v in searched.iter().flat_map(|s| &s.first) {
        println!("{}", describe(v));
    }
    println!(
        "{} schedules over {}, {:.1} s",
        searched.iter().map(|s| s.schedules).sum::<u64>(),
        wire.name(),
        start.elapsed().as_secs_f64()
    );
    println!("{}", summary(what.k, &searched));
    if searched.iter().all(|s| s.violations == 0) {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// The hostile-platform campaign, or the domains asked for: a row per domain, the first
/// violating run of each, then the totals and the wall time. Exits 1 on any violation.
pub fn hostile(slice: &cli::Hostile) -> ExitCode {
    use lab::campaigns::{campaign, DOMAINS};
    use rae_host::hostile::{heading, line, Config, Shape, Violations};
    let config = Config {
        hostile: slice.steps,
        inputs: slice.inputs,
        ..Config::default()
    };
    let start = std::time::Instant::now();
    println!("{}", heading());
    let (mut total, mut runs, mut firsts) = (Violations::default(), 0, Vec::new());
    for name in DOMAINS {
        if !slice.domain.is_empty() && !slice.domain.iter().any(|d| d == name) {
            continue;
        }
        let shapes: Vec<Shape> = Shape::ALL
            .into_iter()
            .filter(|s| slice.engine.is_empty() || slice.engine.iter().any(|e| e == s.name()))
            .collect();
        let Some(tallies) = campaign(name, &config, &shapes, slice.seed, slice.runs) else {
            continue;
        };
        for (&shape, t) in shapes.iter().zip(&tallies) {
            println!("{}", line(name, shape, t));
            total.merge(&t.violations);
            runs += t.runs;
            if let Some((k, seed)) = t.first {
                firsts.push(format!("{name} {}: run {k}, seed {seed:#x}", shape.name()));
            }
        }
    }
    for f in &firsts {
        println!("first violation: {f}");
    }
    println!(
        "hostile: runs {runs}, seed {}, violations: {total} ({:.1} s)",
        slice.seed,
        start.elapsed().as_secs_f64()
    );
    if total.total() == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
