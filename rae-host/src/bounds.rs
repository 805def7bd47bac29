//! `rae-host bounds`: each domain's work and memory figures, as its generated constants and
//! `size_of` give them, and the engine's worst case computed from them
//! (`rae_core::acting::engine::bounds`).

use rae_core::plan::Serpe;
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

/// Per domain of [`rows`], its tasks' instance figures.
pub fn tasks() -> Vec<(&'static str, &'static [(&'static str, u32)])> {
    use domains::{blocks, docks, door, fetch};
    vec![
        ("fetch", task_instances::<fetch::Domain>()),
        ("docks slides", task_instances::<docks::slides::Domain>()),
        ("docks large", task_instances::<docks::large::Domain>()),
        ("door", task_instances::<door::Domain>()),
        ("blocks b10", task_instances::<blocks::b10::Domain>()),
        ("blocks b100", task_instances::<blocks::b100::Domain>()),
        ("blocks b400", task_instances::<blocks::b400::Domain>()),
    ]
}

/// Every domain of the `domains` crate.
pub fn rows() -> Vec<Row> {
    use domains::{blocks, docks, door, fetch};
    vec![
        row::<fetch::Domain>("fetch"),
        row::<docks::slides::Domain>("docks slides"),
        row::<docks::large::Domain>("docks large"),
        row::<door::Domain>("door"),
        row::<blocks::b10::Domain>("blocks b10"),
        row::<blocks::b100::Domain>("blocks b100"),
        row::<blocks::b400::Domain>("blocks b400"),
    ]
}

/// The planners at the sizes the host and the benchmarks build them, and their bytes.
pub fn planners() -> Vec<(&'static str, usize)> {
    use domains::{blocks, docks};
    use std::mem::size_of;
    vec![
        (
            "Serpe<docks slides, depth 16, len 32>",
            size_of::<Serpe<docks::slides::Domain, 16, 32>>(),
        ),
        (
            "Serpe<docks large, depth 16, len 256>",
            size_of::<Serpe<docks::large::Domain, 16, 256>>(),
        ),
        (
            "Serpe<blocks b10, depth 4, len 256>",
            size_of::<Serpe<blocks::b10::Domain, 4, 256>>(),
        ),
        (
            "Serpe<blocks b100, depth 4, len 1024>",
            size_of::<Serpe<blocks::b100::Domain, 4, 1024>>(),
        ),
        (
            "Serpe<blocks b400, depth 4, len 4096>",
            size_of::<Serpe<blocks::b400::Domain, 4, 4096>>(),
        ),
    ]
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

/// Prints the whole report; it cannot fail.
pub fn print() -> std::process::ExitCode {
    println!(
        "== work and memory per domain: engine Rae<D, {STACKS} stacks, depth {DEPTH}, tried 4, \
         4 commands> (the host's and the firmware's)"
    );
    print!("{}", table(&rows()));
    println!(
        "-- resume ops: the most basic operations one resume runs (Domain::MAX_RESUME_OPS); \
         instances: the most ground instances one Instances call tests, over the tasks \
         (MAX_INSTANCES: the values of the parameters its scans loop over; one a precondition \
         fixes, `p == e`, is read from the state); test ops: the costliest precondition, stop \
         or goal test (MAX_TEST_OPS); scan ops: the most one walk over a task's instances \
         runs (MAX_SCAN_OPS); restart ops: the most a walk started past an instance runs to \
         get back to it (MAX_RESTART_OPS); Progress ops and step ops: the engine's worst case in the same \
         operations (rae_core::acting::engine::bounds); a step that drains n inputs: \
         step ops + n × per input (the firmware's link hands at most {FIRMWARE_INPUTS})"
    );
    println!("\n== ground instances one Instances call tests, per task (Domain::TASK_INSTANCES)");
    for (domain, tasks) in tasks() {
        let shown: Vec<String> = tasks.iter().map(|(t, n)| format!("{t} {n}")).collect();
        println!("{domain}: {}", shown.join(", "));
    }
    println!("\n== planners");
    for (name, bytes) in planners() {
        println!("{name}: {bytes} bytes");
    }
    std::process::ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The printed table read back: one list of cells per domain.
    fn cells(text: &str) -> Vec<Vec<String>> {
        text.lines()
            .skip(1)
            .map(|l| l.split(" | ").map(str::to_owned).collect())
            .collect()
    }

    /// What the table must say of domain `D`, straight from its constants and the engine.
    fn expected<D: Domain>(name: &str) -> Vec<String> {
        type E<D> = Rae<D, 4, 16>;
        let f = E::<D>::FIGURES;
        [
            name.to_owned(),
            D::MAX_RESUME_OPS.to_string(),
            D::MAX_INSTANCES.to_string(),
            D::MAX_TEST_OPS.to_string(),
            D::MAX_SCAN_OPS.to_string(),
            D::MAX_RESTART_OPS.to_string(),
            std::mem::size_of::<D::State>().to_string(),
            std::mem::size_of::<D::Method>().to_string(),
            D::MIN_DEPTH.to_string(),
            std::mem::size_of::<E<D>>().to_string(),
            f.progress().to_string(),
            f.step(0).to_string(),
            (f.step(1) - f.step(0)).to_string(),
        ]
        .into()
    }

    #[test]
    fn the_printed_figures_are_the_constants() {
        use domains::{blocks, docks, door, fetch};
        let printed = cells(&table(&rows()));
        let want = vec![
            expected::<fetch::Domain>("fetch"),
            expected::<docks::slides::Domain>("docks slides"),
            expected::<docks::large::Domain>("docks large"),
            expected::<door::Domain>("door"),
            expected::<blocks::b10::Domain>("blocks b10"),
            expected::<blocks::b100::Domain>("blocks b100"),
            expected::<blocks::b400::Domain>("blocks b400"),
        ];
        assert_eq!(printed, want);
        assert!(printed.iter().all(|r| r.len() == COLUMNS.len()));
    }

    #[test]
    fn every_task_has_its_instance_figure_and_the_largest_is_the_domains() {
        use domains::{docks, fetch};
        let fetch_tasks = task_instances::<fetch::Domain>();
        // fetch, search, fetch_by_goal, emergency, known: every method binds all it needs.
        assert_eq!(fetch_tasks.len(), 5);
        assert!(fetch_tasks.iter().all(|(_, n)| *n == 1), "{fetch_tasks:?}");
        // docks: put_in_pile loops only over the robot of m2 (2) and nothing else, besides
        // m1 and m3 (1 each); navigate over m3's `via` (3 docks), besides m1 and m2.
        let docks_tasks = task_instances::<docks::slides::Domain>();
        assert_eq!(docks_tasks.first(), Some(&("put_in_pile", 4)));
        assert!(docks_tasks.contains(&("navigate", 5)), "{docks_tasks:?}");
        for (domain, tasks) in tasks() {
            let row = rows().into_iter().find(|r| r.name == domain).unwrap();
            let most = tasks.iter().map(|(_, n)| *n).max().unwrap_or(0);
            assert_eq!(most, row.instances, "{domain}");
        }
    }

    #[test]
    fn every_generated_domain_has_a_bound() {
        for r in rows() {
            assert!(r.progress_ops < u32::MAX, "{} has no bound", r.name);
            assert!(r.test_ops > 0 && r.resume_ops > 0, "{r:?}");
        }
    }
}
