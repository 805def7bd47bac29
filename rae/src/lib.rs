//! The one crate a domain depends on.
//!
//! Everything of the engine's core ([`rae_core`], `#![no_std]`, no allocation) is re-exported
//! at this crate's root, so `rae::Rae`, `rae::acting::sim` and `rae::plan::serpe` are the
//! core's; [`domain`] is the DSL's attribute (see `docs/dsl.md`), whose generated code finds the
//! core through this crate when the user's crate depends on `rae` alone; and with the `host`
//! feature, [`host`] is the host library (std): running a domain in process with its log and
//! refinement trees, pictures, and a platform over the wire.
//!
//! ```toml
//! [dependencies]
//! rae = { path = "../rae" }                    # the domain, no_std: builds for any target
//!
//! [target.'cfg(not(target_os = "none"))'.dependencies]
//! rae = { path = "../rae", features = ["host"] } # the host tools, on the PC only
//! ```
//!
//! `docs/guide.md` goes from `cargo new` to a domain acting, planned and on the wire;
//! `templates/robot/` is a crate written that way.
#![cfg_attr(not(test), no_std)]

pub use rae_core::*;
pub use rae_macros::domain;

/// The host tools (std): the engine run in process against a simulated world, its log in the
/// slides' words and its refinement trees, pictures, and a platform over serial, TCP or CAN.
#[cfg(feature = "host")]
pub use rae_host as host;

#[cfg(test)]
mod tests {
    use std::path::{Path, PathBuf};

    fn repo() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
    }

    fn read(path: &str) -> String {
        std::fs::read_to_string(repo().join(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
    }

    /// The blocks of `markdown` fenced as `lang`, each without its fences.
    fn blocks(markdown: &str, lang: &str) -> Vec<String> {
        let open = format!("```{lang}");
        let mut out = Vec::new();
        let mut block: Option<String> = None;
        for line in markdown.lines() {
            match &mut block {
                None if line.trim_end() == open => block = Some(String::new()),
                Some(b) if line.trim_end() == "```" => {
                    out.push(std::mem::take(b));
                    block = None;
                }
                Some(b) => {
                    b.push_str(line);
                    b.push('\n');
                }
                None => {}
            }
        }
        out
    }

    /// docs/guide.md shows the template's files, not text of its own: every Rust block is a
    /// piece of one of them, word for word, so the guide's code is the code CI builds; every
    /// output block a piece of the run CI diffs; TOML the template's manifest (but the path)
    /// or its scenario file.
    #[test]
    fn the_guide_shows_the_templates_files() {
        let guide = read("docs/guide.md");
        let sources: Vec<String> = [
            "src/lib.rs",
            "src/world.rs",
            "src/main.rs",
            "board/src/main.rs",
            "board-m4/src/main.rs",
        ]
        .iter()
        .map(|f| read(&format!("templates/robot/{f}")))
        .collect();
        let rust = blocks(&guide, "rust");
        assert!(rust.len() >= 8, "{} Rust blocks", rust.len());
        for b in &rust {
            assert!(
                sources.iter().any(|s| s.contains(b.as_str())),
                "not in the template's sources:\n{b}"
            );
        }
        let run = read("templates/robot/expected.run");
        for b in blocks(&guide, "text") {
            assert!(run.contains(&b), "not in expected.run:\n{b}");
        }
        // TOML is a manifest's or a board's cargo configuration (but the paths to the
        // repository, `../rae/` from beside it, `../../` from the template inside it), or the
        // scenario file.
        let toml: Vec<String> = [
            "Cargo.toml",
            "scenarios.toml",
            "board/Cargo.toml",
            "board/.cargo/config.toml",
            "board-m4/Cargo.toml",
            "board-m4/.cargo/config.toml",
        ]
        .iter()
        .map(|f| read(&format!("templates/robot/{f}")))
        .collect();
        let toml_blocks = blocks(&guide, "toml");
        assert!(toml_blocks.len() >= 5, "{} TOML blocks", toml_blocks.len());
        for b in &toml_blocks {
            let inside = b.replace("../rae/", "../../");
            assert!(
                toml.iter().any(|t| t.contains(&inside)),
                "not in the template's manifests, scenarios.toml nor its boards' .cargo/config.toml:\n{b}"
            );
        }
    }
}
