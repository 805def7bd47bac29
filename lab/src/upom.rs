//! The evaluation `lab upom` prints: seeded random problems of the slippery docks, the
//! chargeable robot and fetch with unreliable sensing, acted on with first-applicable, SeRPE
//! lookahead and UPOM ([`rae_host::upom`]'s metrics and choosers); with `--authors`, the UPOM
//! authors' own problems ([`authors`]).

use rae_core::acting::sim::{Script, Sim};
use rae_core::plan::no_sensing;
use rae_core::Rae;
use rae_host::upom::{chooser, row, Expected, Metrics, Row, Timed, CHOOSERS};

pub mod authors;

/// The slippery docks' row for chooser `k` of [`CHOOSERS`], over `problems` problems from
/// `seed`.
pub fn slippery_row(k: usize, problems: u32, seed: u64) -> Row {
    use domains::slippery::{sim, Domain as S};
    row(k, problems, seed, no_sensing::<S>, |p, w| {
        let (s, task) = sim::generate(p);
        (s.clone(), sim::SlipperyWorld::new(s, w), vec![(0, task)])
    })
}

/// The chargeable robot's row for chooser `k` of [`CHOOSERS`], over `problems` problems from
/// `seed` (a problem with an emergency counts its event as a task, as the authors count their
/// stacks); UPOM's rollouts imagine what `perceive` shows with [`domains::charger::sense`].
pub fn charger_row(k: usize, problems: u32, seed: u64) -> Row {
    use domains::charger::{self, sim};
    row(k, problems, seed, charger::sense, |p, w| {
        let (known, truth, tasks) = sim::generate(p);
        (known, sim::ChargerWorld::new(truth, w), tasks)
    })
}

/// Fetch with unreliable sensing's row for chooser `k` of [`CHOOSERS`], over `problems`
/// problems from `seed`; UPOM's rollouts imagine what a look shows with
/// [`domains::sensing::sense`].
pub fn sensing_row(k: usize, problems: u32, seed: u64) -> Row {
    use domains::sensing::{self, sim};
    row(k, problems, seed, sensing::sense, |p, w| {
        let (known, truth, task) = sim::generate(p);
        (known, sim::SensingWorld::new(truth, w), vec![(0, task)])
    })
}

/// The slippery docks' expected metrics for chooser `k` of [`CHOOSERS`] over `problems`
/// problems from `seed`: on each problem, every sequence of slips is acted on (a branch at each
/// move that may slip, weighted by its chance), a fresh chooser drawing from the same seed on
/// each, so that UPOM's choices along a shared prefix are the same. Free of the world's noise,
/// which at 50 problems is larger than the gaps between choosers.
pub fn slippery_expected(k: usize, problems: u32, seed: u64) -> Expected {
    use domains::slippery::{sim, Domain as S};
    let mut e = Expected {
        name: CHOOSERS[k].to_string(),
        tasks: 0,
        accomplished: 0.0,
        retries: 0.0,
        efficiency_sum: 0.0,
    };
    for p in 0..u64::from(problems) {
        let (s, task) = sim::generate(seed.wrapping_add(p));
        let tasks = [(0, task)];
        e.tasks += 1;
        let mut todo = vec![(Vec::<bool>::new(), 1.0f64)];
        while let Some((slips, chance)) = todo.pop() {
            let world = sim::SlipperyWorld::given(s.clone(), slips.clone());
            let mut rae = Rae::<S, 2, 16>::new(s.clone());
            let mut sim: Sim<'_, S, _> = Sim::new(world, Script::tasks(&tasks)).expect("no faults");
            let mut m = Metrics::default();
            let mut c = Timed {
                inner: chooser::<S>(k, seed ^ p, no_sensing::<S>),
                times: Vec::new(),
            };
            sim.run_with(&mut rae, &mut m, &mut c, 400);
            let asked = sim.world().asked();
            // A draw past those given: branch on it (both outcomes), else this is a leaf.
            if let Some(&q) = asked.get(slips.len()) {
                let q = f64::from(q) / 65536.0;
                let mut slipped = slips.clone();
                slipped.push(true);
                let mut held = slips;
                held.push(false);
                todo.push((slipped, chance * q));
                todo.push((held, chance * (1.0 - q)));
            } else {
                let (accomplished, efficiency) = m.accomplished();
                e.accomplished += chance * f64::from(accomplished);
                e.retries += chance * f64::from(m.retries);
                e.efficiency_sum += chance * efficiency;
            }
        }
    }
    e
}

/// A domain's row for chooser `k`, over `problems` problems from `seed`.
type RowOf = fn(usize, u32, u64) -> Row;

/// The table of every chooser on each domain, as printed by `lab upom`.
pub fn table(problems: u32, seed: u64) -> String {
    let mut out = String::new();
    let domains: [(&str, RowOf); 3] = [
        ("slippery docks", slippery_row),
        ("chargeable robot", charger_row),
        ("fetch, unreliable sensing", sensing_row),
    ];
    for (name, f) in domains {
        out += &format!("{name}, {problems} problems, seed {seed}\n");
        out += &rae_host::upom::Row::heading();
        for k in 0..CHOOSERS.len() {
            out += &f(k, problems, seed).line();
        }
        out += "\n";
    }
    out += &format!(
        "slippery docks, expected over every sequence of slips, {problems} problems, seed {seed}\n{:<18} {:>8} {:>8} {:>10}\n",
        "chooser", "success", "retry", "efficiency"
    );
    for k in 0..CHOOSERS.len() {
        let e = slippery_expected(k, problems, seed);
        out += &format!(
            "{:<18} {:>8.3} {:>8.3} {:>10.4}\n",
            e.name,
            e.success_ratio(),
            e.retry_ratio(),
            e.efficiency()
        );
    }
    out
}
