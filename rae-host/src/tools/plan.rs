//! `plan`: SeRPE's plan for a task, in words; when there is none, why not (the search's
//! deepest failure, [`Serpe::dead_end`]) and the commands it had planned marked as partial; a
//! `concurrent!` SeRPE cannot plan planned with IRT instead.

use rae_core::plan::{Bound, DeadEnd, PlanOutcome, Serpe, Why};
use rae_core::Domain;
use std::fmt::{Debug, Write};

/// Frames on a planned refinement stack.
const DEPTH: usize = 16;
/// Entries of a plan, tree and choice points.
const LEN: usize = 64;
/// IRT's lines of refinement: the body and three branches, or a branch nested in one of two.
const THREADS: usize = 4;
/// Nodes a search may expand.
const NODES: u32 = 10_000;

/// What planning `task` printed and whether a plan was found. SeRPE first, unless `irt`;
/// when SeRPE meets a `concurrent!` it cannot plan, IRT plans the task too.
pub fn plan<D: Domain + Debug>(
    heading: &str,
    task: &D::Task,
    state: &D::State,
    irt: bool,
) -> (String, bool) {
    let mut out = String::new();
    if !irt {
        let mut serpe: Box<Serpe<D, DEPTH, LEN>> = Box::new(Serpe::new());
        let outcome = serpe.run(task, state, &[], NODES);
        tell(&mut out, heading, "SeRPE", task, &outcome, &serpe);
        if !matches!(outcome, PlanOutcome::Concurrent) {
            return (out, matches!(outcome, PlanOutcome::Found));
        }
        let _ = writeln!(
            out,
            "   SeRPE plans sequential bodies only: planned with IRT instead (`plan --irt` plans \
             with IRT from the start)"
        );
    }
    let mut irt: Box<Serpe<D, DEPTH, LEN, THREADS>> = Box::new(Serpe::new());
    let outcome = irt.run_interleaved(task, state, true, NODES);
    tell(&mut out, heading, "IRT", task, &outcome, &irt);
    (out, matches!(outcome, PlanOutcome::Found))
}

/// The outcome of `planner`'s search for `task`, its plan (or partial plan) and, when it
/// found none, why.
fn tell<D: Domain + Debug, const DP: usize, const L: usize, const T: usize, const TR: usize>(
    out: &mut String,
    heading: &str,
    name: &str,
    task: &D::Task,
    outcome: &PlanOutcome<D>,
    planner: &Serpe<D, DP, L, T, TR>,
) {
    let _ = writeln!(
        out,
        "== {heading}: {name}({task}): {outcome:?}, {} nodes",
        planner.nodes()
    );
    let found = matches!(outcome, PlanOutcome::Found);
    if !found {
        let _ = writeln!(out, "   no plan: {}", reason(outcome, planner.dead_end()));
    }
    let plan = planner.plan();
    if !found && !plan.is_empty() {
        let _ = writeln!(
            out,
            "   partial plan, where the search stopped (not a plan: it does not accomplish the task):"
        );
    }
    for (k, command) in plan.iter().enumerate() {
        let _ = writeln!(out, "{:>2}. {command}", k + 1);
    }
}

/// Why a search found no plan, in words.
fn reason<D: Domain + Debug>(outcome: &PlanOutcome<D>, dead_end: Option<&DeadEnd<D>>) -> String {
    let closest = || match dead_end {
        Some(d) => {
            let at = match &d.method {
                Some(m) => format!("{m} (depth {})", d.depth),
                None => "the task itself".into(),
            };
            format!(
                "every refinement failed; the deepest failed in {at}: {}",
                why(&d.why)
            )
        }
        None => "every refinement failed".into(),
    };
    match outcome {
        PlanOutcome::Found => "a plan was found".into(),
        PlanOutcome::NoPlan => closest(),
        PlanOutcome::Bound(b) => format!("the search stopped at a bound: {}", bound(*b)),
        PlanOutcome::NoModel(c) => {
            format!("command {c} has no descriptive model: a planner cannot predict it")
        }
        PlanOutcome::Concurrent => {
            "a method's body reached a concurrent!, which SeRPE does not plan (IRT does)".into()
        }
    }
}

/// A failing step, in words.
fn why<D: Domain>(why: &Why<D>) -> String {
    match why {
        Why::Body(f) => format!("its body failed: {f}"),
        Why::Assign(fact) => format!("its assignment {fact:?} is out of range"),
        Why::Command(c, e) => format!("command {c}: {e}"),
        Why::NoCandidate(t) => format!("subtask {t} has no applicable method left"),
        Why::Depth(t) => format!("subtask {t} would go deeper than {DEPTH} frames"),
        Why::Wait => "a wait_until whose test does not hold, which a plan cannot wait out (only \
                      the platform's facts would end it; nothing changes a simulated state \
                      but the plan's own commands)"
            .into(),
    }
}

/// A bound, in words.
fn bound(b: Bound) -> String {
    match b {
        Bound::Nodes => format!("more than {NODES} nodes expanded"),
        Bound::Depth => format!("the refinement stack reached {DEPTH} frames"),
        Bound::Length => format!("the plan, tree or choice points reached {LEN} entries"),
        Bound::Threads => {
            format!("a concurrent! opened more branches than {THREADS} lines of refinement hold")
        }
        other => format!("{other:?}"),
    }
}
