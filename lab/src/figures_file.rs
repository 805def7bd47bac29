//! `docs/figures.md`, the figures the code determines (bytes, counts, work bounds), written by
//! `lab figures` and checked by `lab figures --check` (and `lab/tests/figures.rs`, so that
//! `cargo test` fails when the code and the file drift apart).
//!
//! The README quotes some of them in its prose. A quoted figure is marked where it stands,
//! `<!--fig KEY-->VALUE<!--/fig-->` (the markers do not show on the rendered page), and its
//! value must be the one [`quoted`] gives for `KEY`: `lab figures` rewrites the marked values,
//! `--check` names each that differs. Figures that depend on the machine or take minutes
//! (timings, campaigns, instruction counts under QEMU) are not here: the README gives each
//! with the command that measures it.

use crate::{figures, tables};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The repository's root (the lab crate's parent directory).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// `n` with a comma between thousands, as the README writes numbers.
fn grouped(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (k, c) in digits.chars().enumerate() {
        if k > 0 && (digits.len() - k).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The trybuild cases: those that must fail to compile, and those that must compile.
fn ui_cases() -> (usize, usize) {
    let count = |dir: PathBuf| {
        std::fs::read_dir(dir).map_or(0, |entries| {
            entries
                .filter_map(Result::ok)
                .filter(|e| e.path().extension().is_some_and(|x| x == "rs"))
                .count()
        })
    };
    let ui = root().join("tests/ui");
    (count(ui.clone()), count(ui.join("pass")))
}

/// The figures the README may quote, by key.
pub fn quoted() -> BTreeMap<&'static str, String> {
    use domains::fetch::{Domain, Method};
    use std::mem::size_of;
    let (fail, pass) = ui_cases();
    let (events, mean) = figures::live_totals();
    let mut q = BTreeMap::new();
    q.insert(
        "engine.fetch",
        grouped(size_of::<rae_host::run::FetchRae>()),
    );
    q.insert("frame.fetch", grouped(size_of::<Method>()));
    q.insert(
        "message.largest",
        grouped(rae_core::wire::Message::<Domain>::MAX_SIZE),
    );
    q.insert(
        "frame.largest",
        grouped(rae_core::wire::frame::max_frame::<Domain>()),
    );
    q.insert("live.events", grouped(events));
    q.insert("live.mean", format!("{mean:.2}"));
    q.insert("ui.all", grouped(fail + pass));
    q.insert("ui.fail", grouped(fail));
    q.insert("ui.pass", grouped(pass));
    for (name, bytes) in tables::planners() {
        if name == "Serpe<blocks upto400, depth 4, len 256>" {
            q.insert("planner.upto400.256", grouped(bytes));
        }
    }
    q
}

/// The whole of `docs/figures.md`.
pub fn document() -> String {
    let (fail, pass) = ui_cases();
    let mut out = String::from(
        "# Figures the code determines\n\n\
         Written by `cargo run -p lab -- figures` from the code as it is; `cargo test -p lab \
         --test figures` (part of `cargo test --workspace`) fails when this file, or a figure \
         the README quotes from it, drifts from the code. Timings, campaigns and instruction \
         counts are not here: the README gives each with the command that measures it.\n",
    );
    let mut section = |title: &str, command: &str, body: &str| {
        let _ = write!(
            out,
            "\n## {title}\n\n`{command}`\n\n```text\n{}\n```\n",
            body.trim_end()
        );
    };
    section(
        "Bytes on the wire, fetch",
        "cargo run -p lab -- wire-sizes",
        &figures::wire_sizes(),
    );
    section("Memory", "cargo run -p lab -- sizes", &figures::sizes());
    section(
        "Work and memory per domain",
        "cargo run -p lab -- bounds",
        &tables::report(),
    );
    section(
        "The compiler's checks",
        "ls tests/ui/*.rs tests/ui/pass/*.rs",
        &format!(
            "trybuild cases: {} ({fail} that must fail to compile, {pass} that must compile)",
            fail + pass
        ),
    );
    out += "\n## Quoted in the README\n\n| key | value |\n|---|---|\n";
    for (key, value) in quoted() {
        let _ = writeln!(out, "| `{key}` | {value} |");
    }
    out
}

/// The README with each marked figure set to its value; the keys it marks that [`quoted`]
/// does not know.
pub fn requote(readme: &str) -> (String, Vec<String>) {
    let q = quoted();
    let (mut out, mut unknown) = (String::new(), Vec::new());
    let mut rest = readme;
    while let Some(at) = rest.find("<!--fig ") {
        let Some(close) = rest[at..].find("-->").map(|c| at + c) else {
            break;
        };
        let key = rest[at + 8..close].trim();
        let Some(end) = rest[close..].find("<!--/fig-->").map(|e| close + e) else {
            break;
        };
        out += &rest[..close + 3];
        match q.get(key) {
            Some(value) => out += value,
            None => {
                unknown.push(key.to_string());
                out += &rest[close + 3..end];
            }
        }
        rest = &rest[end..];
        out += "<!--/fig-->";
        rest = &rest["<!--/fig-->".len()..];
    }
    out += rest;
    (out, unknown)
}

/// What drifted: the file against [`document`], each README figure against [`quoted`].
pub fn drift() -> Vec<String> {
    let mut found = Vec::new();
    let path = root().join("docs/figures.md");
    let written = std::fs::read_to_string(&path).unwrap_or_default();
    if written != document() {
        found.push(format!("{} is not what the code gives now", path.display()));
    }
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap_or_default();
    let (requoted, unknown) = requote(&readme);
    for key in unknown {
        found.push(format!(
            "README.md marks `{key}`, a figure lab does not know"
        ));
    }
    if requoted != readme {
        for (old, new) in readme.lines().zip(requoted.lines()) {
            if old != new {
                found.push(format!("README.md quotes a figure that changed: {old}"));
            }
        }
    }
    found
}

/// Writes `docs/figures.md` and the README's marked figures.
pub fn write() -> std::io::Result<()> {
    std::fs::write(root().join("docs/figures.md"), document())?;
    let path = root().join("README.md");
    let (requoted, _) = requote(&std::fs::read_to_string(&path)?);
    std::fs::write(path, requoted)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_grouped_by_thousands() {
        assert_eq!(grouped(7), "7");
        assert_eq!(grouped(2028), "2,028");
        assert_eq!(grouped(524_288), "524,288");
        assert_eq!(grouped(1_000_000), "1,000,000");
    }

    #[test]
    fn a_marked_figure_takes_its_value_and_an_unknown_key_is_named() {
        let q = quoted();
        let text = "engine <!--fig engine.fetch-->1<!--/fig--> bytes, <!--fig nope-->3<!--/fig-->.";
        let (out, unknown) = requote(text);
        assert_eq!(
            out,
            format!(
                "engine <!--fig engine.fetch-->{}<!--/fig--> bytes, <!--fig nope-->3<!--/fig-->.",
                q["engine.fetch"]
            )
        );
        assert_eq!(unknown, ["nope"]);
    }
}
