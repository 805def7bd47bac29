//! The garden on the PC: the morning round acted in process against the simulated garden,
//! printed as the log and the refinement trees; then one bed planned by SeRPE, and the domain's
//! work and memory per step (what a controller must budget for), and the hostile-platform
//! campaign: a platform that sends the engine anything the wire can carry. With a path
//! argument (`cargo run -- garden.html`), the run is drawn as a page too.

use rae::host::hostile::{self, Case, Config, Pool, Shape};
use rae::host::{bounds, picture, run};
use rae::plan::Serpe;
use rae::FirstApplicable;
use robot::world::{self, Garden};
use robot::{Domain, State, Task, HERBS, NORTH_TAP, ROVER};
use std::process::ExitCode;

fn main() -> ExitCode {
    // Acting: RAE, one step a tick, choosing the first applicable method instance.
    let report = run::act(
        State::default(),
        Garden::new(Some(NORTH_TAP)),
        world::morning(),
        &mut FirstApplicable,
        100,
    );
    let title = "garden / morning: the north tap is jammed";
    print!("{}", report.text(title));
    let (accomplished, failed) = report.outcomes;

    // Planning: SeRPE refines the same methods against the commands' models.
    let mut serpe: Serpe<Domain, 16, 32> = Serpe::new();
    let task = Task::Water { r: ROVER, b: HERBS };
    let outcome = serpe.run(&task, &State::default(), &[], 10_000);
    println!("\n== SeRPE({task}): {outcome:?}, {} nodes", serpe.nodes());
    for (k, command) in serpe.plan().iter().enumerate() {
        println!("{:>2}. {command}", k + 1);
    }

    // Work and memory: the generated constants, and the engine's worst case from them.
    println!("\n== work and memory per step");
    print!("{}", bounds::table(&[bounds::row::<Domain>("garden")]));

    // The hostile campaign: seeded runs against a platform that lies, repeats and floods, then
    // turns quiet and lets the garden answer; any broken promise of the engine is counted.
    let case = Case {
        name: "garden",
        xi: State::default(),
        world: |xi: &State| Garden {
            truth: xi.clone(),
            jammed: None,
        },
        pool: Pool::new(),
    };
    let tally = hostile::tally(&case, &Config::default(), Shape::Small, 1, 200);
    println!("\n== the hostile platform\n{}", hostile::heading());
    println!("{}", hostile::line(case.name, Shape::Small, &tally));

    if let Some(path) = std::env::args().nth(1) {
        let runs = [report.picture("garden / morning".into())];
        if let Err(e) = std::fs::write(&path, picture::page::html("garden", &runs)) {
            eprintln!("robot: cannot write {path}: {e}");
            return ExitCode::FAILURE;
        }
        eprintln!("robot: wrote {path}");
    }
    let violations = tally.violations.total();
    if accomplished == 2 && failed == 0 && serpe.plan().len() == 4 && violations == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
