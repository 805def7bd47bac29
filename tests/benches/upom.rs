//! A UPOM decision on the UPOM authors' chargeable robot (`domains::cr`, their problem 3, its
//! first task `fetch(r1, o1)` from the problem's start), at 5, 25 and 100 rollouts, under their
//! semantics and ours. The time is per decision; medians are what to report, nothing here
//! asserts a time.

use criterion::{BenchmarkId, Criterion};
use domains::cr::{self, problems};
use rae_core::plan::{Semantics, Upom, Utility};
use rae_core::Choose;
use std::hint::black_box;

fn upom(c: &mut Criterion) {
    let problem = problems::get(3).expect("their problem 3");
    let s = problem.state();
    let task = cr::Task::Fetch {
        r: cr::R1,
        o: cr::O1,
    };
    let mut g = c.benchmark_group("upom cr3");
    for (name, semantics) in [("theirs", Semantics::AUTHORS), ("ours", Semantics::OURS)] {
        for n in [5, 25, 100] {
            let mut u = Box::new(Upom::<cr::Domain, 32, 4096>::new(n, Utility::Efficiency, 1));
            u.sense = cr::sense;
            u.semantics = semantics;
            if n == 100 {
                eprintln!(
                    "Upom<cr, 32, 4096>: {} bytes, the state {} bytes",
                    std::mem::size_of_val(&*u),
                    std::mem::size_of_val(&s)
                );
            }
            g.bench_with_input(BenchmarkId::new(name, n), &s, |b, s| {
                b.iter(|| u.choose(black_box(&task), black_box(s), &[]))
            });
        }
    }
    g.finish();
}

/// `UPOM_DECISIONS=k UPOM_CASE=c`: `k` decisions at 100 rollouts of case `c` and nothing
/// else, for counting instructions (`valgrind --tool=cachegrind` at two `k`, the difference
/// over theirs), which the machine's load does not move. `cr`: the decision above, their
/// semantics; `blocks`, `blocks-trail`: `move_blocks` on a 10-block problem of the
/// capacity-400 blocks world (a state of some 2 KB), each rollout put back by a copy, or undone
/// by a trail of 256 facts.
fn decisions(k: u32, case: &str) {
    macro_rules! run {
        ($u:expr, $task:expr, $s:expr) => {{
            let mut u = Box::new($u);
            for _ in 0..k {
                black_box(u.choose(black_box(&$task), black_box(&$s), &[]));
            }
        }};
    }
    use domains::blocks::upto400;
    let blocks = || upto400::problem::<10>(1).expect("10 of 400 blocks");
    match case {
        "blocks" => run!(
            Upom::<upto400::Domain, 32, 512>::new(100, Utility::Success, 1),
            upto400::Task::MoveBlocks {},
            blocks()
        ),
        "blocks-trail" => run!(
            Upom::<upto400::Domain, 32, 512, 256>::new(100, Utility::Success, 1),
            upto400::Task::MoveBlocks {},
            blocks()
        ),
        _ => {
            let s = problems::get(3).expect("their problem 3").state();
            let mut u = Upom::<cr::Domain, 32, 4096>::new(100, Utility::Efficiency, 1);
            u.sense = cr::sense;
            u.semantics = Semantics::AUTHORS;
            let task = cr::Task::Fetch {
                r: cr::R1,
                o: cr::O1,
            };
            run!(u, task, s)
        }
    }
}

fn main() {
    if let Ok(k) = std::env::var("UPOM_DECISIONS") {
        let case = std::env::var("UPOM_CASE").unwrap_or_default();
        decisions(k.parse().expect("UPOM_DECISIONS is a number"), &case);
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    upom(&mut c);
    c.final_summary();
}
