//! Stage 3: method bodies and preconditions, checked and lowered to a control-flow graph.
//!
//! A body becomes blocks of non-suspending operations (locals, tests, ∃-binding) ending in a
//! terminator. Terminators that are steps of the slides' Progress (an assignment, a command, a
//! subtask) suspend the coroutine; the block they continue in is the next program counter.

use crate::analyse::{Model, ParamInfo, SigKind, Ty};
use crate::error::Reported;
use proc_macro2::Span;
use syn::spanned::Spanned;
use syn::{Expr, Stmt};

mod body;
mod check;
mod claims;
mod contradictions;
mod control;
mod dead;
mod degenerate;
mod depth;
mod detour;
mod function;
mod holds;
mod intervals;
mod ir;
mod last_step;
mod local_ty;
mod narrow;
mod operators;
mod races;
mod rigid_data;
mod senses;
mod spin;
mod symbolic;
mod truth;
mod values;
mod void_effects;
mod waits;
mod writers;

pub use claims::hand_claims;
pub use contradictions::contradictions;
pub use dead::{dead, Warning};
pub use degenerate::degenerate;
pub use detour::detours;
pub use function::{check_function, rounds};
pub use holds::hand_holds;
pub use ir::*;
pub use races::races;
pub use rigid_data::rigid_data;
pub use symbolic::symbolic;
pub use truth::fixed_models;
pub use values::unwritten_values;
pub use void_effects::void_effects;
pub use waits::explain_waits;
pub use writers::{after_goal, fixed_tests, self_deadlock};

#[derive(Clone)]
enum Binding {
    Param(usize),
    Local(usize),
    Bound(usize),
    /// A derived function's parameter, bound to the argument of the call being inlined.
    Value(Box<TExpr>),
}

struct Lower<'m> {
    m: &'m Model,
    params: &'m [ParamInfo],
    scopes: Vec<Vec<(String, Binding, Ty)>>,
    locals: Vec<Local>,
    blocks: Vec<Option<Block>>,
    open: Vec<Vec<(usize, TExpr)>>,
    loops: Vec<(usize, bool)>,
    quants: usize,
    errors: Vec<syn::Error>,
    in_pre: bool,
    in_branch: bool,
    /// The text of the test each `If`, `IfExists` and `WaitUntil` block ends with, by block.
    tests: std::collections::BTreeMap<usize, String>,
    /// Ranges tests have narrowed expressions to, by the expression's text (see `narrow`).
    facts: Vec<(String, Ty)>,
    /// What each `==`/`!=` lowered says, by the comparison's node.
    cmp_facts: std::collections::BTreeMap<usize, narrow::CmpFact>,
    /// How many times `facts` were forgotten: a branch that had a step changes it.
    forgets: usize,
    /// The expressions a step made the checker forget a test about, for the message.
    forgotten: std::collections::BTreeSet<String>,
    /// The derived functions being inlined, outermost first.
    expanding: Vec<usize>,
    /// Recursions among derived functions, kept apart from `errors` (an inlined body's errors
    /// are dropped, having been reported where the function was checked).
    recursion: Vec<(Vec<usize>, syn::Error)>,
    /// The calls in tail position of the derived function being checked, by node: where
    /// it may call itself.
    tail: Vec<usize>,
    /// Tests whose value is fixed (see `degenerate`): warnings, kept with the method.
    warnings: Vec<Warning>,
    /// Statements right after a command (see `Lowered::after_command`).
    after_command: Vec<(usize, Vec<TExpr>, Span)>,
    /// `wait_until` blocks and their tests' spans (see `Lowered::waits`).
    waits: Vec<(usize, Span)>,
    /// The statement each step's block ends with (see `Lowered::steps`).
    steps: std::collections::BTreeMap<usize, Span>,
    /// Each `concurrent!`: its branches and its last branch's span (see `Lowered::concurrents`).
    concurrents: Vec<(usize, Span)>,
}

type R<T> = Result<T, Reported>;

impl<'m> Lower<'m> {
    /// A checker for code whose parameters are `params`, starting in a test (`in_pre`).
    fn new(m: &'m Model, params: &'m [ParamInfo]) -> Self {
        Lower {
            m,
            params,
            scopes: Vec::new(),
            locals: Vec::new(),
            blocks: Vec::new(),
            open: Vec::new(),
            loops: Vec::new(),
            quants: 0,
            errors: Vec::new(),
            in_pre: true,
            in_branch: false,
            tests: std::collections::BTreeMap::new(),
            facts: Vec::new(),
            cmp_facts: std::collections::BTreeMap::new(),
            forgets: 0,
            forgotten: std::collections::BTreeSet::new(),
            expanding: Vec::new(),
            recursion: Vec::new(),
            tail: Vec::new(),
            warnings: Vec::new(),
            after_command: Vec::new(),
            waits: Vec::new(),
            steps: std::collections::BTreeMap::new(),
            concurrents: Vec::new(),
        }
    }

    fn err(&mut self, span: Span, msg: impl std::fmt::Display) {
        self.errors.push(syn::Error::new(span, msg));
    }
}

/// The condition of goal `index` (an index into `Model::tasks`), checked as a test.
pub fn lower_goal(m: &Model, index: usize, errors: &mut Vec<syn::Error>) -> Option<TExpr> {
    let goal = &m.tasks[index];
    if goal.kind != SigKind::Goal {
        return None;
    }
    let mut l = Lower::new(m, &goal.params);
    let cond = goal.pre.as_ref().and_then(|c| l.bool_expr(c).ok());
    errors.append(&mut l.errors);
    cond
}

/// Checks and lowers the model of command `index`, if it has one.
pub fn lower_model(m: &Model, index: usize, errors: &mut Vec<syn::Error>) -> Option<LoweredModel> {
    let cmd = &m.commands[index];
    if cmd.pre.is_none() && cmd.eff.is_none() && cmd.senses.is_none() {
        return None;
    }
    let mut l = Lower::new(m, &cmd.params);
    let pre = cmd.pre.as_ref().and_then(|p| l.bool_expr(p).ok());
    let mut effects = Vec::new();
    // The targets assigned so far, as text: effects are simultaneous, so a second assignment
    // to the same `x(args)` would silently win over the first.
    let mut targets: Vec<(String, Span)> = Vec::new();
    for stmt in cmd.eff.iter().flatten() {
        match stmt {
            Stmt::Expr(Expr::Assign(a), _) => match &*a.left {
                Expr::Call(call) => {
                    let text = quote::quote!(#call).to_string();
                    if let Some((_, first)) = targets.iter().find(|(t, _)| *t == text) {
                        let msg = format!(
                            "`{}` is assigned twice in the effects of `{}`; {}: only one value can hold after the command",
                            spin::text(quote::quote!(#call)),
                            cmd.name,
                            crate::suggest::first_at(*first)
                        );
                        l.err(call.span(), msg);
                    }
                    targets.push((text, call.span()));
                    effects.extend(l.var_assignment(call, &a.right));
                }
                other => l.err(other.span(), "an effect assigns a state variable: `x(args) = value`"),
            },
            other => l.err(other.span(), "an effect is an assignment `x(args) = value;`; commands, tasks and control do not belong in a model"),
        }
    }
    errors.append(&mut l.errors);
    let senses = senses::sensed(m, index, errors);
    Some(LoweredModel {
        pre,
        effects,
        senses,
    })
}

/// Checks and lowers the cost expression of command `index`, if it has one: a whole number
/// read from the command's parameters and rigid functions only, so that a cost is fixed once
/// the problem is given (the platform, the planners and the metrics agree on it).
pub fn lower_cost(m: &Model, index: usize, errors: &mut Vec<syn::Error>) -> Option<TExpr> {
    let cmd = &m.commands[index];
    let e = cmd.cost_expr.as_ref()?;
    let mut l = Lower::new(m, &cmd.params);
    let t = l.expr(e).ok();
    errors.append(&mut l.errors);
    let t = t?;
    if !matches!(t.ty, Ty::Int { .. }) {
        let found = m.describe(&t.ty);
        errors.push(syn::Error::new(
            e.span(),
            format!("a cost is a whole number, found {found}"),
        ));
        return None;
    }
    if let Some(var) = fluent_read(m, &t) {
        // At the variable's name in the expression.
        let name = &m.vars[var].name;
        let span = quote::ToTokens::to_token_stream(e)
            .into_iter()
            .flat_map(flatten)
            .find(|t| matches!(t, proc_macro2::TokenTree::Ident(i) if i == name))
            .map_or(e.span(), |t| t.span());
        errors.push(syn::Error::new(
            span,
            format!(
                "a cost reads only parameters and rigid functions; `{}` is a state variable",
                m.vars[var].name
            ),
        ));
        return None;
    }
    Some(t)
}

/// A token tree's tokens, groups opened.
fn flatten(t: proc_macro2::TokenTree) -> Vec<proc_macro2::TokenTree> {
    match t {
        proc_macro2::TokenTree::Group(g) => g.stream().into_iter().flat_map(flatten).collect(),
        t => vec![t],
    }
}

/// The first state variable that is not rigid read in `e`.
fn fluent_read(m: &Model, e: &TExpr) -> Option<usize> {
    match &e.kind {
        EKind::Read { var, args } => {
            if m.vars[*var].rigid.is_none() {
                return Some(*var);
            }
            args.iter().find_map(|a| fluent_read(m, a))
        }
        EKind::Rigid { args, .. } => args.iter().find_map(|a| fluent_read(m, a)),
        // A call reads what its loop's body reads (the loop going round reads nothing new).
        EKind::Call { f, args, again } => args
            .iter()
            .chain(m.functions[*f].lowered.iter().filter(|_| !again))
            .find_map(|a| fluent_read(m, a)),
        EKind::Cmp { a, b, .. }
        | EKind::Arith { a, b, .. }
        | EKind::And(a, b)
        | EKind::Or(a, b) => fluent_read(m, a).or_else(|| fluent_read(m, b)),
        EKind::Not(a) | EKind::Narrow { inner: a, .. } | EKind::Quant { body: a, .. } => {
            fluent_read(m, a)
        }
        EKind::Const(_) | EKind::Param(_) | EKind::Local(_) | EKind::Bound(_) => None,
    }
}

pub use depth::min_depth;

/// Checks and lowers method `index` of the model.
pub fn lower(m: &Model, index: usize, errors: &mut Vec<syn::Error>) -> Lowered {
    let method = &m.methods[index];
    let mut l = Lower::new(m, &method.params);
    let pre = method
        .pre
        .as_ref()
        .and_then(|p| l.test(p, "`pre:` test").ok());
    let stop = method
        .stop
        .as_ref()
        .and_then(|p| l.test(p, "`stop:` test").ok());
    l.in_pre = false;
    let entry = l.new_block();
    if let Some(end) = l.stmts(&method.body, entry) {
        l.end(end, Term::Done);
    }
    errors.append(&mut l.errors);
    let blocks = l
        .blocks
        .into_iter()
        .map(|b| {
            b.unwrap_or(Block {
                ops: Vec::new(),
                term: Term::Done,
            })
        })
        .collect();
    Lowered {
        pre,
        stop,
        locals: l.locals,
        blocks,
        warnings: l.warnings,
        after_command: l.after_command,
        waits: l.waits,
        steps: l.steps,
        concurrents: l.concurrents,
        wait_texts: Vec::new(),
        wait_facts: Vec::new(),
    }
}

/// A domain lowered for the analyses' unit tests: one place that parses, analyses and lowers.
#[cfg(test)]
pub(crate) mod built {
    use super::{lower, lower_goal, lower_model, Lowered, LoweredModel, TExpr};
    use crate::analyse::Model;

    /// A domain's model, its methods' bodies, its goals and its commands' models, lowered, and
    /// the errors met on the way.
    pub(crate) struct Built {
        pub(crate) m: Model,
        pub(crate) lowered: Vec<Lowered>,
        pub(crate) goals: Vec<Option<TExpr>>,
        pub(crate) models: Vec<Option<LoweredModel>>,
        pub(crate) errors: Vec<syn::Error>,
    }

    /// `tokens` (a `mod` of the DSL) parsed, analysed and lowered.
    pub(crate) fn build(tokens: proc_macro2::TokenStream) -> Built {
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let m = crate::analyse::analyse(&d.decls, &mut errors);
        let lowered = (0..m.methods.len())
            .map(|k| lower(&m, k, &mut errors))
            .collect();
        let goals = (0..m.tasks.len())
            .map(|k| lower_goal(&m, k, &mut errors))
            .collect();
        let models = (0..m.commands.len())
            .map(|k| lower_model(&m, k, &mut errors))
            .collect();
        Built {
            m,
            lowered,
            goals,
            models,
            errors,
        }
    }

    impl Built {
        /// Panics with the errors met, if any: a test's domain must lower cleanly.
        pub(crate) fn clean(self) -> Self {
            let texts: Vec<String> = self.errors.iter().map(ToString::to_string).collect();
            assert!(texts.is_empty(), "{texts:?}");
            self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn lowered(body: proc_macro2::TokenStream) -> (Lowered, Vec<String>) {
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1 };
                type Location = { l1, l2 };
                loc(r: Robot) -> Location = l1;
                view(l: Location) -> bool = false;
                battery(r: Robot) -> u8 in 0..=100 = 100;
            }
            action! { move_to(r: Robot, l: Location); }
            task! { go(r: Robot); }
            method! { m(r: Robot) for go(r) #body }
        } };
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let model = crate::analyse::analyse(&d.decls, &mut errors);
        let l = lower(&model, 0, &mut errors);
        (l, errors.into_iter().map(|e| e.to_string()).collect())
    }

    fn steps(l: &Lowered) -> Vec<&'static str> {
        l.blocks
            .iter()
            .map(|b| match b.term {
                Term::Goto(_) => "goto",
                Term::If { .. } => "if",
                Term::IfExists { .. } => "if-exists",
                Term::Assign { .. } => "assign",
                Term::Command { .. } => "command",
                Term::Task { .. } => "task",
                Term::Concurrent { .. } => "concurrent",
                Term::WaitUntil { .. } => "wait",
                Term::Suspend { .. } => "suspend",
                Term::Fail => "fail",
                Term::Done => "done",
            })
            .collect()
    }

    #[test]
    fn each_step_ends_a_block() {
        let (l, errors) = lowered(quote!({
            move_to(r, l2);
            battery(r) = 50;
            go(r)
        }));
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(steps(&l), ["command", "assign", "task", "done"]);
    }

    #[test]
    fn exists_binds_a_local_of_the_frame() {
        let (l, errors) = lowered(quote!({
            if exists(|x: Location| view(x) == false) {
                move_to(r, x)
            } else {
                fail
            }
        }));
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(l.locals.len(), 1);
        assert_eq!(l.locals[0].name, "x");
        assert_eq!(steps(&l), ["if-exists", "command", "fail", "goto", "done"]);
    }

    #[test]
    fn literal_out_of_range_is_an_error() {
        let (_, errors) = lowered(quote!({
            battery(r) = 150;
        }));
        assert_eq!(
            errors,
            ["`150` is outside the range of state variable `battery` (integer in 0..=100)"]
        );
    }

    #[test]
    fn computed_value_that_may_overflow_is_accepted() {
        let (l, errors) = lowered(quote!({
            battery(r) = battery(r) + 1;
        }));
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(steps(&l), ["assign", "done"]);
    }

    #[test]
    fn code_after_fail_is_an_error() {
        let (_, errors) = lowered(quote!({
            fail;
            move_to(r, l1);
        }));
        assert_eq!(errors, ["unreachable: this comes after `fail`; remove it"]);
    }

    #[test]
    fn a_test_narrows_a_local_until_the_next_step() {
        let (_, errors) = lowered(quote!({
            let at: Location | nil = loc(r);
            if at != nil && view(at) {
                move_to(r, at);
            }
            if at == nil { fail }
            if view(at) { move_to(r, l2) }
            if view(at) { move_to(r, l1) }
        }));
        assert_eq!(errors.len(), 1, "{errors:?}");
        assert!(errors[0].starts_with("`at` may be `nil`"), "{errors:?}");
        assert!(
            errors[0].ends_with("test again after the step)"),
            "{errors:?}"
        );
    }

    #[test]
    fn break_outside_loop_is_an_error() {
        let (_, errors) = lowered(quote!({
            break;
        }));
        assert_eq!(errors, ["`break` outside of a loop"]);
    }

    #[test]
    fn a_loop_round_without_step_is_named() {
        let (_, errors) = lowered(quote!({
            loop {
                if battery(r) > 50 {
                    break;
                }
            }
        }));
        assert_eq!(errors.len(), 1, "{errors:?}");
        assert!(
            errors[0].starts_with(
                "this loop can go round without a step when `battery(r) > 50` is false,"
            ),
            "{errors:?}"
        );
    }

    #[test]
    fn a_loop_with_a_step_on_every_round_is_accepted() {
        let (_, errors) = lowered(quote!({
            while view(l1) == false {
                if battery(r) > 50 {
                    move_to(r, l1)
                } else {
                    view(l1) = true
                }
            }
            loop {
                wait_until(view(l2));
                move_to(r, l2);
                if loc(r) == l2 {
                    break;
                }
            }
        }));
        assert!(errors.is_empty(), "{errors:?}");
    }
}
