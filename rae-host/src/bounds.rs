//! A domain's work and memory figures, as its generated constants and `size_of` give them, and
//! the engine's worst case computed from them (`rae_core::acting::engine::bounds`): [`row`] for
//! any domain, [`table`] to print rows. `lab bounds` prints the project's domains.

use rae_core::{Domain, Rae};
use std::fmt::Write as _;

/// Stacks and depth of the engines the host and the firmware build (`HostRae`, the firmware's
/// `Engine`); `TRIED` and `COMMANDS` at their defaults (4 each).
pub const STACKS: usize = 4;
/// See [`STACKS`].
pub const DEPTH: usize = 16;
/// The inputs one step of the firmware may drain: its link's inbox.
pub const FIRMWARE_INPUTS: u32 = 32;

/// The engine the figures are for.
type Engine<D> = Rae<D, STACKS, DEPTH>;

/// One domain's figures.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Row {
    /// The domain, as the command names it.
    pub name: &'static str,
    /// `Domain::MAX_RESUME_OPS`.
    pub resume_ops: u32,
    /// `Domain::MAX_INSTANCES` (the most over its tasks).
    pub instances: u32,
    /// `Domain::MAX_TEST_OPS`.
    pub test_ops: u32,
    /// `Domain::MAX_SCAN_OPS`.
    pub scan_ops: u32,
    /// `Domain::MAX_RESTART_OPS`.
    pub restart_ops: u32,
    /// `Domain::STATE_BYTES`.
    pub state_bytes: usize,
    /// `size_of` the `Method` enum: one method frame.
    pub frame_bytes: usize,
    /// `Domain::MIN_DEPTH`.
    pub min_depth: usize,
    /// `size_of::<Rae<D, 4, 16>>()`.
    pub engine_bytes: usize,
    /// The most basic operations of one `Progress` of one stack.
    pub progress_ops: u32,
    /// The most basic operations of one `Rae::step` that drains no input.
    pub step_ops: u32,
    /// What each input drained adds to a step, at most.
    pub input_ops: u32,
}

/// The row of domain `D`, named `name`.
pub fn row<D: Domain>(name: &'static str) -> Row {
    let figures = Engine::<D>::FIGURES;
    Row {
        name,
        resume_ops: D::MAX_RESUME_OPS,
        instances: D::MAX_INSTANCES,
        test_ops: D::MAX_TEST_OPS,
        scan_ops: D::MAX_SCAN_OPS,
        restart_ops: D::MAX_RESTART_OPS,
        state_bytes: D::STATE_BYTES,
        frame_bytes: std::mem::size_of::<D::Method>(),
        min_depth: D::MIN_DEPTH,
        engine_bytes: std::mem::size_of::<Engine<D>>(),
        progress_ops: Engine::<D>::PROGRESS_OPS,
        step_ops: Engine::<D>::step_ops(0),
        input_ops: figures.read(),
    }
}

/// Per task of domain `D`: its name and the most ground instances one `Instances` call tests
/// (`Domain::TASK_INSTANCES`).
pub fn task_instances<D: Domain>() -> &'static [(&'static str, u32)] {
    D::TASK_INSTANCES
}

/// The column headings of [`table`], in order.
pub const COLUMNS: [&str; 13] = [
    "domain",
    "resume ops",
    "instances",
    "test ops",
    "scan ops",
    "restart ops",
    "state B",
    "frame B",
    "min depth",
    "engine B",
    "Progress ops",
    "step ops",
    "+ per input",
];

/// The figures as a table, one line per domain, columns separated by ` | `.
pub fn table(rows: &[Row]) -> String {
    let mut out = COLUMNS.join(" | ");
    out.push('\n');
    for r in rows {
        let _ = writeln!(
            out,
            "{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {}",
            r.name,
            r.resume_ops,
            r.instances,
            r.test_ops,
            r.scan_ops,
            r.restart_ops,
            r.state_bytes,
            r.frame_bytes,
            r.min_depth,
            r.engine_bytes,
            r.progress_ops,
            r.step_ops,
            r.input_ops
        );
    }
    out
}
