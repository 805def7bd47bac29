//! The garden on the PC: the morning round acted in process against the simulated garden,
//! printed as the log and the refinement trees; then one bed planned by SeRPE, and the domain's
//! work and memory per step (what a controller must budget for). With a path
//! argument (`cargo run -- garden.html`), the run is drawn as a page too.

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

    if let Some(path) = std::env::args().nth(1) {
        let runs = [report.picture("garden / morning".into())];
        if let Err(e) = std::fs::write(&path, picture::page::html("garden", &runs)) {
            eprintln!("robot: cannot write {path}: {e}");
            return ExitCode::FAILURE;
        }
        eprintln!("robot: wrote {path}");
    }
    if accomplished == 2 && failed == 0 && serpe.plan().len() == 4 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
