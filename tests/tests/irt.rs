//! IRT: planning through concurrent branches. The slides' two-robot example cannot be planned
//! one branch after the other, and can be when the planner interleaves their steps.

use domains::docks::sim::swap_s0;
use domains::docks::slides::{self, *};
use rae_core::plan::{replay, PlanOutcome, Serpe};

const SWAP: Task = Task::Both {
    c: C1,
    p: P2,
    other: C2,
    q: P1,
};

#[test]
fn serpe_refuses_concurrent_branches() {
    let mut serpe: Serpe<slides::Domain, 8, 64> = Serpe::new();
    assert_eq!(
        serpe.run(&SWAP, &swap_s0(), &[], 100_000),
        PlanOutcome::Concurrent
    );
}

#[test]
fn one_branch_after_the_other_finds_no_plan() {
    let mut serpe: Serpe<slides::Domain, 8, 64, 3> = Serpe::new();
    let outcome = serpe.run_interleaved(&SWAP, &swap_s0(), false, 200_000);
    assert!(!matches!(outcome, PlanOutcome::Found), "{outcome:?}");
}

#[test]
fn interleaving_the_branches_finds_a_plan_that_replays() {
    let s0 = swap_s0();
    let mut irt: Box<Serpe<slides::Domain, 8, 128, 3>> = Box::default();
    let outcome = irt.run_interleaved(&SWAP, &s0, true, 200_000);
    assert_eq!(outcome, PlanOutcome::Found, "{} nodes", irt.nodes());
    let plan: Vec<String> = irt.plan().iter().map(|c| c.to_string()).collect();
    let end =
        replay::<slides::Domain>(&s0, irt.plan()).unwrap_or_else(|e| panic!("{plan:?}: {e:?}"));
    assert_eq!(end.pile(C1), Some(P2), "{plan:?}");
    assert_eq!(end.pile(C2), Some(P1), "{plan:?}");
    // The branches' commands alternate: r2's first command comes before r1's last.
    let last_r1 = plan.iter().rposition(|c| c.contains("(r1")).unwrap();
    let first_r2 = plan.iter().position(|c| c.contains("(r2")).unwrap();
    assert!(first_r2 < last_r1, "interleaved: {plan:?}");
}

#[test]
fn too_few_threads_for_the_branches_is_the_threads_bound() {
    use rae_core::plan::Bound;
    // The body's own line counts as one of THREADS: two branches need three.
    let mut irt: Box<Serpe<slides::Domain, 8, 128, 2>> = Box::default();
    assert_eq!(
        irt.run_interleaved(&SWAP, &swap_s0(), true, 200_000),
        PlanOutcome::Bound(Bound::Threads)
    );
    // With room for the branches, the same plan and LEN find it (above).
    let mut irt: Box<Serpe<slides::Domain, 8, 128, 3>> = Box::default();
    assert_eq!(
        irt.run_interleaved(&SWAP, &swap_s0(), true, 200_000),
        PlanOutcome::Found
    );
}

#[test]
fn the_plan_command_plans_a_concurrent_with_irt_and_says_so() {
    let (text, found) =
        rae_host::tools::plan::plan::<slides::Domain>("slides / swap", &SWAP, &swap_s0(), false);
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("== slides / swap: SeRPE("), "{text}");
    assert!(lines[0].contains("): Concurrent,"), "{text}");
    assert!(
        lines[1].contains("a concurrent!, which SeRPE does not plan (IRT does)"),
        "{text}"
    );
    assert!(text.contains("planned with IRT instead"), "{text}");
    let irt = lines
        .iter()
        .position(|l| l.contains(": IRT("))
        .expect("an IRT heading");
    assert!(lines[irt].contains("): Found,"), "{text}");
    assert!(found, "{text}");
    // The IRT plan is printed, numbered, and `--irt` gives the same without SeRPE's try.
    assert!(lines[irt + 1].starts_with(" 1. "), "{text}");
    let (direct, found) =
        rae_host::tools::plan::plan::<slides::Domain>("slides / swap", &SWAP, &swap_s0(), true);
    assert!(found);
    assert_eq!(direct.lines().collect::<Vec<_>>(), lines[irt..], "{direct}");
}
