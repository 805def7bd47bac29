//! `lab bounds`: the figures of [`rae_host::bounds`] for each domain of the `domains`
//! crate, the instances per task, and the planners' sizes.

use rae_core::plan::Serpe;
use rae_host::bounds::{row, table, task_instances, Row, DEPTH, FIRMWARE_INPUTS, STACKS};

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
        (
            "Serpe<blocks upto400, depth 4, len 256>",
            size_of::<Serpe<blocks::upto400::Domain, 4, 256>>(),
        ),
        (
            "Serpe<blocks upto400, depth 4, len 4096>",
            size_of::<Serpe<blocks::upto400::Domain, 4, 4096>>(),
        ),
    ]
}

/// The whole report of `lab bounds`, as text.
pub fn report() -> String {
    use std::fmt::Write as _;
    let mut out = format!(
        "== work and memory per domain: engine Rae<D, {STACKS} stacks, depth {DEPTH}, tried 4, \
         4 commands> (the host's and the firmware's)\n"
    );
    out += &table(&rows());
    let _ = writeln!(
        out,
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
    out += "\n== ground instances one Instances call tests, per task (Domain::TASK_INSTANCES)\n";
    for (domain, tasks) in tasks() {
        let shown: Vec<String> = tasks.iter().map(|(t, n)| format!("{t} {n}")).collect();
        let _ = writeln!(out, "{domain}: {}", shown.join(", "));
    }
    out += "\n== planners\n";
    for (name, bytes) in planners() {
        let _ = writeln!(out, "{name}: {bytes} bytes");
    }
    out
}

/// Prints the whole report; it cannot fail.
pub fn print() -> std::process::ExitCode {
    print!("{}", report());
    std::process::ExitCode::SUCCESS
}
