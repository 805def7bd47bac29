//! `lab`: the project's own measurements. `cargo run -p lab -- --help` lists them: the firmware
//! under QEMU (`qemu run`, `qemu faults`, `qemu resets`, `qemu live`), the figure tables
//! (`bounds`, `sizes`, `wire-sizes`), the choosers' evaluation (`upom`) and the campaign
//! tables over the project's scenarios and domains (`faults`, `explore`, `hostile`).

// No function over 80 lines (clippy.toml's threshold): a long one is split along its parts.
#![warn(clippy::too_many_lines)]

mod campaign;
mod cli;
mod firmware;

use clap::Parser as _;
use cli::{Cli, Command, Qemu, Upom};
use std::process::ExitCode;

fn main() -> ExitCode {
    // A usage error exits 2 with clap's message (and the nearest name on a typo); `--help` 0.
    match Cli::parse().command {
        Command::Qemu(mode) => qemu(mode),
        Command::Bounds => lab::tables::print(),
        Command::Upom(upom) => self::upom(&upom),
        Command::Sizes => {
            print!("{}", lab::figures::sizes());
            ExitCode::SUCCESS
        }
        Command::Figures { check } => figures(check),
        Command::Screenshot => {
            let png = lab::figures_file::root().join("docs/fetch-sensor-failure.png");
            match lab::screenshot::take(&png) {
                Ok(()) => {
                    println!("wrote {}", png.display());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("lab screenshot: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Command::WireSizes => {
            print!("{}", lab::figures::wire_sizes());
            ExitCode::SUCCESS
        }
        Command::Faults(slice) => campaign::faults(&slice),
        Command::Explore(what) => campaign::explore(&what),
        Command::Hostile(slice) => campaign::hostile(&slice),
        Command::Stale(s) => {
            print!("{}", lab::stale::report(s.tries, s.seed));
            ExitCode::SUCCESS
        }
    }
}

/// The firmware under QEMU, in the mode asked for.
fn qemu(mode: Qemu) -> ExitCode {
    match mode {
        Qemu::Run { scenarios, board } if board == "mps2-an386" => firmware::run(&scenarios),
        Qemu::Run { scenarios, board } => firmware::board(&board, &scenarios),
        Qemu::Faults { scenarios, p, runs } => firmware::faults(&scenarios, p, runs),
        Qemu::Resets {
            scenarios,
            runs,
            board,
        } => firmware::resets(&board, &scenarios, runs),
        Qemu::Live { scenarios, html } => firmware::live(&scenarios, html.as_deref()),
    }
}

/// `lab upom`: the choosers' table on seeded problems, or on the authors' own with
/// `--authors`.
fn upom(upom: &Upom) -> ExitCode {
    use lab::upom::authors;
    if !upom.authors {
        print!("{}", lab::upom::table(upom.problems, upom.seed));
        return ExitCode::SUCCESS;
    }
    let problems: Vec<u32> = if upom.only.is_empty() {
        authors::PROBLEMS.to_vec()
    } else if upom.only.iter().any(|w| w == "all") {
        domains::cr::problems::all()
            .iter()
            .map(|p| p.number)
            .collect()
    } else {
        let Ok(ns) = upom.only.iter().map(|w| w.parse()).collect() else {
            eprintln!("--only takes problem numbers, such as 3,35, or `all`");
            return ExitCode::from(2);
        };
        ns
    };
    let all = upom.their_timing;
    let timing = authors::Timing {
        refine: upom.refine || all,
        durations: upom.durations || all,
        locks: upom.locks || all,
    };
    print!(
        "{}",
        authors::table(&problems, upom.seeds, upom.seed, timing)
    );
    ExitCode::SUCCESS
}

/// `lab figures [--check]`.
fn figures(check: bool) -> ExitCode {
    if check {
        let drift = lab::figures_file::drift();
        for line in &drift {
            eprintln!("drift: {line}");
        }
        if drift.is_empty() {
            println!(
                "figures: docs/figures.md and the README's quoted figures agree with the code"
            );
            ExitCode::SUCCESS
        } else {
            eprintln!("run `cargo run -p lab -- figures` to write them again");
            ExitCode::FAILURE
        }
    } else {
        match lab::figures_file::write() {
            Ok(()) => {
                println!("wrote docs/figures.md and the README's quoted figures");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("lab figures: {e}");
                ExitCode::FAILURE
            }
        }
    }
}
