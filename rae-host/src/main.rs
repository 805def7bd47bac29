//! `rae-host`: act in a domain against its simulated platform and show what happened.
//!
//! ```text
//! rae-host [fetch [SCENARIO...]]   run the fetch scenarios (all by default), log and trees
//! rae-host sizes                   print the engine's memory figures
//! rae-host list                    list the scenarios
//! ```

use domains::fetch::sim::SCENARIOS;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        None | Some("fetch") => fetch(args.get(1..).unwrap_or(&[])),
        Some("sizes") => {
            sizes();
            ExitCode::SUCCESS
        }
        Some("list") => {
            for s in SCENARIOS {
                println!("{:<16} {}", s.name, s.about);
            }
            ExitCode::SUCCESS
        }
        Some(other) => {
            eprintln!(
                "rae-host: unknown command `{other}`; use `fetch [SCENARIO...]`, `sizes` or `list`"
            );
            ExitCode::from(2)
        }
    }
}

fn fetch(names: &[String]) -> ExitCode {
    for n in names {
        if !SCENARIOS.iter().any(|s| s.name == n) {
            eprintln!("rae-host: unknown scenario `{n}`; `rae-host list` shows them");
            return ExitCode::from(2);
        }
    }
    for s in SCENARIOS
        .iter()
        .filter(|s| names.is_empty() || names.iter().any(|n| n == s.name))
    {
        let report = rae_host::run::fetch(s, 200);
        println!("== fetch / {}: {}", s.name, s.about);
        print!("{}", report.recorder.log());
        println!("-- refinement trees");
        print!("{}", report.recorder.tree());
        let (ok, failed) = report.outcomes;
        println!(
            "-- {} ticks, {ok} accomplished, {failed} failed\n",
            report.ticks
        );
    }
    ExitCode::SUCCESS
}

fn sizes() {
    use domains::fetch::{Domain, Method, State};
    println!(
        "engine Rae<fetch, 4 stacks, depth 16, tried 4, 4 commands>: {} bytes",
        std::mem::size_of::<rae_host::run::FetchRae>()
    );
    println!("state ξ: {} bytes", std::mem::size_of::<State>());
    println!(
        "method instance (frame): {} bytes",
        std::mem::size_of::<Method>()
    );
    println!("domain hash: {:#010x}", <Domain as rae_core::Domain>::HASH);
    println!(
        "least stack depth (task hierarchy): {}",
        <Domain as rae_core::Domain>::MIN_DEPTH
    );
}
