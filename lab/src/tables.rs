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
    use rae_core::{Domain, Rae};
    use rae_host::bounds::COLUMNS;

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
        use domains::{blocks, charger, cr, docks, door, fetch, sensing, slippery};
        // Every domain the `domains` crate generates: the table's and those it leaves out.
        let all = [
            row::<fetch::Domain>("fetch"),
            row::<docks::slides::Domain>("docks slides"),
            row::<docks::large::Domain>("docks large"),
            row::<door::Domain>("door"),
            row::<blocks::b10::Domain>("blocks b10"),
            row::<blocks::b100::Domain>("blocks b100"),
            row::<blocks::b400::Domain>("blocks b400"),
            row::<blocks::upto400::Domain>("blocks upto400"),
            row::<slippery::Domain>("slippery"),
            row::<charger::Domain>("charger"),
            row::<sensing::Domain>("sensing"),
            row::<cr::Domain>("cr"),
        ];
        for r in all {
            assert!(r.progress_ops < u32::MAX, "{} has no bound", r.name);
            // Every domain has a method body; a step is a Progress and more. (The test
            // figure may be 0: `cr`'s methods test no precondition, its actions' models do.)
            assert!(r.resume_ops > 0 && r.step_ops > r.progress_ops, "{r:?}");
        }
    }
}
