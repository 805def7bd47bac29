//! What the models say a body does: each method's body is followed over its commands'
//! descriptive models, the way SeRPE would run it, keeping for every state variable read
//! what it holds at each step (a value the method's `pre:`, an assignment, an effect or a
//! subtask gave it, or what it held when the method began) and what the tests passed on the
//! way say. Two things follow:
//!
//! - a command whose model's `pre:` cannot hold where the body triggers it (`lift` needs
//!   `load(r) == nil` after a `pre:` that asked `load(r) == s`): in the models the method always
//!   fails there, so a planner never goes past it;
//! - a method for a goal that cannot end with its goal holding (`put`'s model forgets
//!   `shelf(s) = p`, or the goal is written `shelf(s) != p`): its end always fails with
//!   `GoalNotReached` in the models.
//!
//! What a step changes: an assignment and a command's effects their targets (and make every
//! other cell of the same variable unknown: two arguments may name one object); a subtask
//! whatever its methods can change, through every task they refine, and, where every method of
//! the task ends with a variable holding the same value of the task's arguments (`goto(r, p)`
//! ends with `at(r) == p`), that value; a `wait_until` what its test reads (it waits for
//! another stack or the platform to change it); a command's model its effects and every cell of
//! each variable its `senses:` names (the platform's facts bring what it finds: see `senses`),
//! and nothing else (a `pre:` alone is a test); a command without a model and `suspend`
//! anything, a `concurrent!` what its branches' steps may change. A value unknown is a fresh
//! atom: tried at every value of its range. A loop's head stands for every round: what the
//! steps on its way round may change is unknown there, the rest keeps what held on entry
//! (the fixed point of "what may change", reached in one pass). Facts from the platform and
//! other stacks are not in the models, so both findings are warnings.
//!
//! Integers are bounded by the tests known to hold and their arithmetic (`intervals`), and a
//! loop, subtask or `concurrent!` whose writes only lower (raise, keep) an integer leaves it no
//! higher (lower, other) than before. While the stack waits (a `wait_until`, a subtask whose
//! methods may wait) other stacks run: what any step may change is forgotten, except the cells
//! keyed by an object the method reserves (see `meanwhile`). A conflict is reported at the step
//! that cannot apply, naming the step that set the value; a command needing `x == e` that only a
//! later, independent step makes hold is `steps_in_the_wrong_order`.

use super::intervals;
use super::truth;
use super::*;
use crate::analyse::{Reserve, SigKind};
use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet};

/// What the finding at a command that cannot apply says, as written.
struct Conflict<'a> {
    call: &'a str,
    model: &'a str,
    held: &'a str,
    advice: &'a str,
    call_line: &'a str,
    written_pre: &'a TExpr,
    call_span: proc_macro2::Span,
}

/// Fresh atoms are numbered from here, far past any quantifier's bound variable.
const FRESH: usize = 1 << 24;

/// Where a cell's value came from.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum From {
    /// A conjunct `x(..) == v` of the method's `pre:`.
    Pre,
    /// The step ending this block.
    Step(usize),
    /// Joined paths, a local's assignment.
    Other,
}

#[derive(Clone)]
struct Cell {
    /// The state variable, or `None` for a local.
    var: Option<usize>,
    target: TExpr,
    value: TExpr,
    from: From,
}

/// What is known at a point of the body.
#[derive(Clone)]
struct St {
    vals: BTreeMap<String, Cell>,
    /// Variables every cell of which changed to something unknown, by generation.
    var_gen: BTreeMap<usize, u32>,
    /// Everything changed to something unknown, at this generation.
    all_gen: Option<u32>,
    /// Tests known to hold (conjuncts), and whether each comes from the method's `pre:`.
    facts: Vec<(TExpr, bool)>,
    /// The block whose step came last on every way here.
    last: Option<usize>,
    /// Cells kept through a command whose model has neither effects nor `senses:`: the
    /// command, the cell's key and its value's key then (for the advice to add `senses:`).
    kept: Vec<(usize, String, String)>,
}

impl St {
    fn havoc_all(&mut self, g: u32) {
        self.vals.clear();
        self.var_gen.clear();
        self.all_gen = Some(g);
    }

    fn havoc_var(&mut self, var: usize, g: u32) {
        self.vals.retain(|_, c| c.var != Some(var));
        self.var_gen.insert(var, g);
    }

    fn fact(&mut self, e: TExpr, pre: bool) {
        match e.kind {
            EKind::And(a, b) => {
                self.fact(*a, pre);
                self.fact(*b, pre);
            }
            _ => self.facts.push((e, pre)),
        }
    }
}

/// What a task's methods can change: the variables, or `None` for anything.
type Writes = Option<BTreeSet<usize>>;

fn key(e: &TExpr) -> String {
    format!("{:?}", e.kind)
}

fn local_key(k: usize) -> String {
    format!("local {k}")
}

fn and(a: TExpr, b: TExpr) -> TExpr {
    TExpr {
        kind: EKind::And(Box::new(a), Box::new(b)),
        ty: Ty::Bool,
    }
}

fn not(a: TExpr) -> TExpr {
    TExpr {
        kind: EKind::Not(Box::new(a)),
        ty: Ty::Bool,
    }
}

fn truth_const(b: bool) -> TExpr {
    TExpr {
        kind: EKind::Const(crate::analyse::Const::Bool(b)),
        ty: Ty::Bool,
    }
}

/// `e` with the parameters of what it was written for read as `args`.
fn with_args(e: &TExpr, args: &[TExpr]) -> TExpr {
    truth::rewrite(e, &|x| match x.kind {
        EKind::Param(k) => args.get(k).cloned(),
        _ => None,
    })
}

/// Whether `e` is made of parameters and constants only.
fn plain(e: &TExpr) -> bool {
    match &e.kind {
        EKind::Const(_) | EKind::Param(_) => true,
        EKind::Read { .. } => false,
        _ => false,
    }
}

/// A command triggered: its arguments as read at the step, and as written.
struct Call<'a> {
    cmd: usize,
    args: &'a [TExpr],
    written: &'a [TExpr],
}

struct Exec<'a> {
    m: &'a Model,
    lowered: &'a [Lowered],
    models: &'a [Option<LoweredModel>],
    goals: &'a [Option<TExpr>],
    writes: Vec<Writes>,
    /// By task: the commands whose model changes nothing that its methods reach.
    quiet: Vec<BTreeSet<usize>>,
    /// By task: (target, value) in the task's parameters that every method ends with.
    summaries: Vec<Vec<(TExpr, TExpr)>>,
    /// By task: which way its methods move each variable they write (`None`: anything).
    dirs: Vec<Option<Dirs>>,
    /// What other stacks may change while one waits (`None`: anything), and of it what a
    /// reservation does not protect (see [`others`]).
    others: (Writes, Writes),
    /// By task: whether its methods may wait (`wait_until`, `suspend`), through every task
    /// they refine.
    waits: Vec<bool>,
    /// By task and parameter: whether every call passes an object its caller holds (see
    /// [`held_params`]).
    held: Vec<Vec<bool>>,
    /// By task: what each of its methods needs on entry (see [`entry_needs`]).
    needs: Vec<Option<Vec<Need>>>,
    /// By method: the states at its ends, for what its callers' next steps need (see
    /// [`Exec::after_call`]); empty until the summaries are settled.
    ends: Vec<Vec<St>>,
    /// Calls (method, block) after which a goal's method ends and every method of the called
    /// task that can start leaves the goal false: the note naming them (see [`Exec::after_call`]).
    stuck_calls: RefCell<BTreeMap<(usize, usize), String>>,
    /// Goal methods at every end of which the goal is false: `None` where the method's own
    /// ends say so, the note of a stuck call where it ends after one.
    stuck_goals: RefCell<BTreeMap<usize, Option<String>>>,
    fresh: RefCell<BTreeMap<String, usize>>,
    gens: std::cell::Cell<u32>,
    /// Goal methods whose last step's model changes nothing the goal reads: warned at by
    /// `last_step`, so not again at their ends.
    last_step: BTreeSet<usize>,
}

/// What one method's run found: the states at its ends, its findings.
struct Run {
    ends: Vec<St>,
    warnings: Vec<Warning>,
}

impl Exec<'_> {
    /// The domain as the advice to add `senses:` reads it.
    fn domain(&self) -> (&Model, &[Lowered], &[Option<LoweredModel>]) {
        (self.m, self.lowered, self.models)
    }

    fn gen(&self) -> u32 {
        let g = self.gens.get() + 1;
        self.gens.set(g);
        g
    }

    fn atom(&self, name: String, ty: &Ty) -> TExpr {
        let mut f = self.fresh.borrow_mut();
        let n = f.len();
        let id = *f.entry(name).or_insert(n);
        TExpr {
            kind: EKind::Bound(FRESH + id),
            ty: ty.clone(),
        }
    }

    /// A value no other is known to equal.
    fn unknown(&self, ty: &Ty) -> TExpr {
        let g = self.gen();
        self.atom(format!("unknown {g}"), ty)
    }

    fn is_fresh(e: &TExpr) -> bool {
        let found = std::cell::Cell::new(false);
        truth::rewrite(e, &|x| {
            if matches!(x.kind, EKind::Bound(b) if b >= FRESH) {
                found.set(true);
            }
            None
        });
        found.get()
    }

    /// `e` read in state `st`: each read replaced by what the cell holds there; the cells
    /// used go to `used`.
    fn cur(&self, st: &St, e: &TExpr, used: &RefCell<Vec<String>>) -> TExpr {
        truth::rewrite(e, &|x| match &x.kind {
            EKind::Read { var, args } => {
                let args: Vec<TExpr> = args.iter().map(|a| self.cur(st, a, used)).collect();
                let t = TExpr {
                    kind: EKind::Read {
                        var: *var,
                        args: args.clone(),
                    },
                    ty: x.ty.clone(),
                };
                let k = key(&t);
                if let Some(c) = st.vals.get(&k) {
                    used.borrow_mut().push(k);
                    return Some(c.value.clone());
                }
                if self.m.vars[*var].rigid.is_some() {
                    return Some(t);
                }
                if args
                    .iter()
                    .any(|a| matches!(a.kind, EKind::Bound(b) if b < FRESH))
                {
                    // A cell that a quantifier picks: unknown once the variable changed.
                    let changed = st.all_gen.is_some()
                        || st.var_gen.contains_key(var)
                        || st.vals.values().any(|c| c.var == Some(*var));
                    return Some(if changed { self.unknown(&x.ty) } else { t });
                }
                match st.var_gen.get(var).copied().or(st.all_gen) {
                    Some(g) => Some(self.atom(format!("{g} {k}"), &x.ty)),
                    None => Some(t),
                }
            }
            EKind::Local(k) => {
                let lk = local_key(*k);
                if let Some(c) = st.vals.get(&lk) {
                    return Some(c.value.clone());
                }
                st.all_gen
                    .map(|g| self.atom(format!("{g} {lk}"), &x.ty))
                    .or_else(|| Some(x.clone()))
            }
            // A recursive function's loop reads the state as a whole.
            EKind::Call { .. }
                if st.all_gen.is_some() || !st.var_gen.is_empty() || !st.vals.is_empty() =>
            {
                Some(self.unknown(&x.ty))
            }
            _ => None,
        })
    }

    /// Whether the facts of `st` that share atoms with `q` (through each other), with `q`, can
    /// hold together; `None` when they cannot be tried.
    fn can_hold(&self, st: &St, q: &TExpr, without_pre: bool) -> Option<bool> {
        let mut keys = truth::atom_keys(self.m, q);
        let facts: Vec<(BTreeSet<String>, &TExpr)> = st
            .facts
            .iter()
            .filter(|(_, pre)| !(without_pre && *pre))
            .map(|(f, _)| (truth::atom_keys(self.m, f), f))
            .collect();
        let mut taken = vec![false; facts.len()];
        loop {
            let mut grew = false;
            for (i, (k, _)) in facts.iter().enumerate() {
                if !taken[i] && !k.is_disjoint(&keys) {
                    taken[i] = true;
                    keys.extend(k.iter().cloned());
                    grew = true;
                }
            }
            if !grew {
                break;
            }
        }
        let rel = facts
            .iter()
            .zip(&taken)
            .filter(|(_, t)| **t)
            .fold(truth_const(true), |acc, ((_, f), _)| and(acc, (*f).clone()));
        // Facts that cannot hold together mean a way the models cannot take: not judged.
        if truth::value_of(self.m, &rel) == Some(false) {
            return Some(true);
        }
        if truth::value_of(self.m, &and(q.clone(), rel)) == Some(false) {
            return Some(false);
        }
        // The integers' bounds, from every fact (bounds are sound whatever facts they use).
        let all: Vec<&TExpr> = st
            .facts
            .iter()
            .filter(|(_, pre)| !(without_pre && *pre))
            .map(|(f, _)| f)
            .collect();
        if !intervals::contradict(&all) && intervals::ruled_out(q, &all) {
            return Some(false);
        }
        Some(true)
    }

    /// Whether the facts alone can hold: a way the models cannot take is not judged.
    fn feasible(&self, st: &St) -> bool {
        let all = st
            .facts
            .iter()
            .fold(truth_const(true), |acc, (f, _)| and(acc, f.clone()));
        let facts: Vec<&TExpr> = st.facts.iter().map(|(f, _)| f).collect();
        truth::value_of(self.m, &all) != Some(false) && !intervals::contradict(&facts)
    }

    fn write(&self, st: &mut St, writes: Vec<(usize, TExpr, TExpr)>, from: From) {
        let vars: BTreeSet<usize> = writes.iter().map(|w| w.0).collect();
        for v in vars {
            let g = self.gen();
            st.havoc_var(v, g);
        }
        for (var, target, value) in writes {
            st.vals.insert(
                key(&target),
                Cell {
                    var: Some(var),
                    target,
                    value,
                    from,
                },
            );
        }
    }

    /// The state a method starts in: its `pre:` holds, and for a goal's method the goal does
    /// not (a goal is refined only while it does not hold).
    fn start(&self, k: usize) -> St {
        let mi = &self.m.methods[k];
        let l = &self.lowered[k];
        let mut st = St {
            vals: BTreeMap::new(),
            var_gen: BTreeMap::new(),
            all_gen: None,
            facts: Vec::new(),
            last: None,
            kept: Vec::new(),
        };
        if let Some(pre) = &l.pre {
            st.fact(pre.clone(), true);
            let mut conj = Vec::new();
            conjuncts(pre, &mut conj);
            for c in conj {
                let EKind::Cmp {
                    op: CmpOp::Eq,
                    a,
                    b,
                } = &c.kind
                else {
                    continue;
                };
                for (x, v) in [(a, b), (b, a)] {
                    if let EKind::Read { var, args } = &x.kind {
                        if plain(v) && args.iter().all(plain) && self.m.vars[*var].rigid.is_none() {
                            st.vals.insert(
                                key(x),
                                Cell {
                                    var: Some(*var),
                                    target: (**x).clone(),
                                    value: (**v).clone(),
                                    from: From::Pre,
                                },
                            );
                        }
                    }
                }
            }
        }
        if self.m.tasks[mi.target].kind == SigKind::Goal {
            if let Some(Some(cond)) = self.goals.get(mi.target) {
                st.fact(not(truth::rename_params(cond, &mi.bound)), false);
            }
        }
        st
    }

    /// Joins the states of the ways into a block.
    fn join(&self, a: St, b: &St) -> St {
        let mut out = a.clone();
        out.last = if a.last == b.last { a.last } else { None };
        for k in &b.kept {
            if !out.kept.contains(k) {
                out.kept.push(k.clone());
            }
        }
        let fb: BTreeSet<String> = b.facts.iter().map(|(f, _)| key(f)).collect();
        out.facts.retain(|(f, _)| fb.contains(&key(f)));
        if a.all_gen != b.all_gen {
            let g = self.gen();
            out.havoc_all(g);
            return out;
        }
        let mut vars: BTreeSet<usize> = a.var_gen.keys().copied().collect();
        vars.extend(b.var_gen.keys().copied());
        let differ: Vec<usize> = vars
            .into_iter()
            .filter(|v| a.var_gen.get(v) != b.var_gen.get(v))
            .collect();
        for v in &differ {
            let g = self.gen();
            out.havoc_var(*v, g);
        }
        let mut keys: BTreeSet<String> = a.vals.keys().cloned().collect();
        keys.extend(b.vals.keys().cloned());
        for k in keys {
            let (x, y) = (a.vals.get(&k), b.vals.get(&k));
            let c = match (x, y) {
                // The same value on both ways holds after the join, even where the variable's
                // other cells differ (both branches call the same subtask, which ends so): the
                // first way's cell, with its step, is kept.
                (Some(x), Some(y)) if key(&x.value) == key(&y.value) => {
                    if x.var.is_some_and(|v| differ.contains(&v)) {
                        out.vals.insert(k, x.clone());
                    }
                    continue;
                }
                (Some(c), _) | (None, Some(c)) => c.clone(),
                (None, None) => continue,
            };
            if c.var.is_some_and(|v| differ.contains(&v)) {
                continue;
            }
            let value = self.unknown(&c.target.ty);
            out.vals.insert(
                k,
                Cell {
                    value,
                    from: From::Other,
                    ..c
                },
            );
        }
        out
    }

    /// The state in the then-branch of `if exists(|x| cond)`: local `local` is an object of
    /// type `ty` for which `cond` holds.
    fn bind_exists(&self, st: &St, local: usize, ty: usize, cond: &TExpr) -> St {
        let mut t = st.clone();
        let ty = cond_local_ty(cond, local).or_else(|| {
            Some(Ty::Obj(crate::analyse::ObjSet {
                types: [ty].into(),
                ..Default::default()
            }))
        });
        if let Some(ty) = ty {
            let v = self.unknown(&ty);
            t.vals.insert(
                local_key(local),
                Cell {
                    var: None,
                    target: v.clone(),
                    value: v,
                    from: From::Other,
                },
            );
            let c = self.cur(&t, cond, &RefCell::new(Vec::new()));
            t.fact(c, false);
        } else {
            let g = self.gen();
            t.havoc_all(g);
        }
        t
    }

    /// A command triggered in block `b` of method `k`: its model's `pre:` judged when `check`,
    /// its effects applied and what it senses unknown (anything may change after a command
    /// without a model).
    fn command(
        &self,
        k: usize,
        b: usize,
        st: &mut St,
        (cmd, written): (usize, &[TExpr]),
        check: bool,
        warnings: &mut Vec<Warning>,
    ) {
        let used = RefCell::new(Vec::new());
        let args: Vec<TExpr> = written.iter().map(|a| self.cur(st, a, &used)).collect();
        let pre = self.models.get(cmd).and_then(|x| x.as_ref()?.pre.as_ref());
        if let (true, Some(pre)) = (check, pre) {
            let call = Call {
                cmd,
                args: &args,
                written,
            };
            let mut found = self.check_command(k, b, st, &call, pre);
            if let Some(w) = found.first_mut() {
                w.note.push_str(&self.later_note(k, b, st, &call, pre));
            } else {
                warnings.extend(self.wrong_order(k, b, st, &call, pre));
            }
            warnings.extend(found);
        }
        match described(self.models, cmd) {
            Some(model) => {
                let writes = model
                    .effects
                    .iter()
                    .map(|(var, eargs, value)| {
                        let target = TExpr {
                            kind: EKind::Read {
                                var: *var,
                                args: eargs
                                    .iter()
                                    .map(|a| self.cur(st, &with_args(a, &args), &used))
                                    .collect(),
                            },
                            ty: self.m.vars[*var].ty.clone(),
                        };
                        let v = self.cur(st, &with_args(value, &args), &used);
                        (*var, target, v)
                    })
                    .collect();
                self.write(st, writes, From::Step(b));
                for v in &model.senses {
                    let g = self.gen();
                    st.havoc_var(*v, g);
                }
                if senses::quiet(self.m, self.models, cmd) {
                    Self::keep_through(st, cmd);
                }
            }
            None => {
                let g = self.gen();
                st.havoc_all(g);
            }
        }
    }

    /// Records that the cells of `st` kept their values through quiet command `cmd`: the
    /// command itself, then each cell.
    fn keep_through(st: &mut St, cmd: usize) {
        st.kept.push((cmd, String::new(), String::new()));
        let kept: Vec<_> = st
            .vals
            .iter()
            .filter(|(_, c)| c.var.is_some())
            .map(|(k, c)| (cmd, k.clone(), key(&c.value)))
            .collect();
        st.kept.extend(kept);
    }

    /// The advice to add `senses:` for the first of `vars` that only the platform changes,
    /// where the ways to `sts` pass commands whose model changes nothing.
    fn quiet_advice(&self, vars: &BTreeSet<usize>, sts: &[St]) -> String {
        let quiet: Vec<usize> = sts
            .iter()
            .flat_map(|e| e.kept.iter().map(|k| k.0))
            .collect();
        vars.iter()
            .map(|v| senses::advice(self.domain(), *v, &quiet))
            .find(|a| !a.is_empty())
            .unwrap_or_default()
    }

    /// The advice to add `senses:` where `cell`, read at `st`, kept its value through commands
    /// whose model changes nothing.
    fn kept_advice(&self, st: &St, ck: &str, cell: &Cell) -> String {
        let v = key(&cell.value);
        let cmds: Vec<usize> = st
            .kept
            .iter()
            .filter(|(_, k, x)| k == ck && *x == v)
            .map(|(c, _, _)| *c)
            .collect();
        cell.var.map_or(String::new(), |var| {
            senses::advice(self.domain(), var, &cmds)
        })
    }

    /// The integer cells of `st` that steps moving variables by `dirs` only lower, raise or
    /// keep: each cell, its value now, and the way.
    fn monotone(&self, st: &St, dirs: &Dirs) -> Vec<(TExpr, TExpr, Dir)> {
        let moved = |v: usize| {
            dirs.get(&v)
                .copied()
                .filter(|d| *d != Dir::Any && matches!(self.m.vars[v].ty, Ty::Int { .. }))
        };
        let mut targets: BTreeMap<String, (TExpr, Dir)> = BTreeMap::new();
        for c in st.vals.values() {
            if let Some(d) = c.var.and_then(moved) {
                targets.insert(key(&c.target), (c.target.clone(), d));
            }
        }
        for (f, _) in &st.facts {
            let mut found = Vec::new();
            reads_of(f, &mut found);
            for x in found {
                let EKind::Read { var, args } = &x.kind else {
                    continue;
                };
                let cell = args
                    .iter()
                    .all(|a| !matches!(a.kind, EKind::Bound(b) if b < FRESH));
                if let (Some(d), true) = (moved(*var), cell) {
                    targets.entry(key(&x)).or_insert((x.clone(), d));
                }
            }
        }
        let used = RefCell::new(Vec::new());
        targets
            .into_values()
            .map(|(t, d)| {
                let now = self.cur(st, &t, &used);
                (t, now, d)
            })
            .collect()
    }

    /// After `st` forgot what some steps may change: what `kept` (from [`Exec::monotone`])
    /// says of the cells' new values against their old ones.
    fn restore(&self, st: &mut St, kept: Vec<(TExpr, TExpr, Dir)>) {
        let used = RefCell::new(Vec::new());
        for (t, old, d) in kept {
            let new = self.cur(st, &t, &used);
            if key(&new) == key(&old) {
                continue;
            }
            let op = match d {
                Dir::Down => CmpOp::Le,
                Dir::Up => CmpOp::Ge,
                Dir::Keep => CmpOp::Eq,
                Dir::Any => continue,
            };
            let f = TExpr {
                kind: EKind::Cmp {
                    op,
                    a: Box::new(new),
                    b: Box::new(old),
                },
                ty: Ty::Bool,
            };
            st.fact(f, false);
        }
    }

    /// What method `k`'s stack forgets while it waits: what other stacks may change, except
    /// the cells keyed by an object the method reserves (another stack could change them only
    /// by a method holding that object, which the reservation forbids), unless the platform
    /// reports the variable or a method no reservation binds writes it (see [`others`]).
    fn meanwhile(&self, k: usize, st: &mut St) {
        let (Some(others), unguarded) = &self.others else {
            let g = self.gen();
            st.havoc_all(g);
            return;
        };
        let mi = &self.m.methods[k];
        let held = &self.held[mi.target];
        let reserved = |a: &TExpr| match a.kind {
            EKind::Param(p) => {
                mi.reserves.contains(&Reserve::Param(p))
                    || mi.bound.iter().zip(held).any(|(b, h)| *b == p && *h)
            }
            EKind::Const(crate::analyse::Const::Obj(id)) => {
                mi.reserves.contains(&Reserve::Object(id))
            }
            _ => false,
        };
        let guarded = |var: usize, t: &TExpr| {
            unguarded.as_ref().is_some_and(|u| !u.contains(&var))
                && matches!(&t.kind, EKind::Read { args, .. } if args.iter().any(reserved))
        };
        // The cells kept: those the state holds, and those of the start the tests read.
        let mut keep: Vec<(String, Cell)> = st
            .vals
            .iter()
            .filter(|(_, c)| {
                c.var
                    .is_some_and(|v| others.contains(&v) && guarded(v, &c.target))
            })
            .map(|(k, c)| (k.clone(), c.clone()))
            .collect();
        let used = RefCell::new(Vec::new());
        for (f, _) in &st.facts {
            let mut found = Vec::new();
            reads_of(f, &mut found);
            for x in found {
                let EKind::Read { var, .. } = x.kind else {
                    continue;
                };
                let kx = key(&x);
                if others.contains(&var)
                    && guarded(var, &x)
                    && !keep.iter().any(|(k2, _)| *k2 == kx)
                {
                    let value = self.cur(st, &x, &used);
                    keep.push((
                        kx,
                        Cell {
                            var: Some(var),
                            target: x.clone(),
                            value,
                            from: From::Other,
                        },
                    ));
                }
            }
        }
        for v in others {
            let g = self.gen();
            st.havoc_var(*v, g);
        }
        st.vals.extend(keep);
    }

    /// A subtask refined in block `b`: what its methods may change is unknown, except what
    /// every one of them ends with; a goal holds after it.
    fn subtask(&self, b: usize, st: &mut St, task: usize, args: &[TExpr]) {
        let used = RefCell::new(Vec::new());
        let args: Vec<TExpr> = args.iter().map(|a| self.cur(st, a, &used)).collect();
        match &self.writes[task] {
            None => {
                let g = self.gen();
                st.havoc_all(g);
            }
            Some(vars) => {
                let kept = match &self.dirs[task] {
                    Some(d) => self.monotone(st, d),
                    None => Vec::new(),
                };
                for v in vars {
                    let g = self.gen();
                    st.havoc_var(*v, g);
                }
                self.restore(st, kept);
                for cmd in &self.quiet[task] {
                    Self::keep_through(st, *cmd);
                }
            }
        }
        if self.m.tasks[task].kind == SigKind::Goal {
            if let Some(Some(cond)) = self.goals.get(task) {
                let c = self.cur(st, &with_args(cond, &args), &used);
                st.fact(c, false);
            }
        } else {
            let writes = self.summaries[task]
                .iter()
                .map(|(t, v)| {
                    let EKind::Read { var, .. } = t.kind else {
                        unreachable!("a summary's target is a read")
                    };
                    (var, with_args(t, &args), with_args(v, &args))
                })
                .collect::<Vec<_>>();
            for (var, target, value) in writes {
                st.vals.insert(
                    key(&target),
                    Cell {
                        var: Some(var),
                        target,
                        value,
                        from: From::Step(b),
                    },
                );
            }
        }
    }

    /// An assignment in block `b`.
    fn assign(&self, b: usize, st: &mut St, var: usize, args: &[TExpr], value: &TExpr) {
        let used = RefCell::new(Vec::new());
        let target = TExpr {
            kind: EKind::Read {
                var,
                args: args.iter().map(|a| self.cur(st, a, &used)).collect(),
            },
            ty: self.m.vars[var].ty.clone(),
        };
        let v = self.cur(st, value, &used);
        self.write(st, vec![(var, target, v)], From::Step(b));
    }

    /// What block `b` of method `k` passes on to each block it goes to, from `st` (a `Fail`
    /// or `Done` passes on nothing); findings into `warnings` when `check`.
    fn transfer(
        &self,
        k: usize,
        b: usize,
        mut st: St,
        check: bool,
        warnings: &mut Vec<Warning>,
    ) -> Vec<(usize, St)> {
        let l = &self.lowered[k];
        let used = RefCell::new(Vec::new());
        for (local, e) in &l.blocks[b].ops {
            let v = self.cur(&st, e, &used);
            st.vals.insert(
                local_key(*local),
                Cell {
                    var: None,
                    target: e.clone(),
                    value: v,
                    from: From::Other,
                },
            );
        }
        let mut out = Vec::new();
        match &l.blocks[b].term {
            Term::Goto(to) => out.push((*to, st)),
            Term::If { cond, then, els } => {
                let c = self.cur(&st, cond, &used);
                let mut t = st.clone();
                t.fact(c.clone(), false);
                let mut e = st;
                e.fact(not(c), false);
                out.push((*then, t));
                out.push((*els, e));
            }
            Term::IfExists {
                local,
                ty,
                cond,
                then,
                els,
            } => {
                let t = self.bind_exists(&st, *local, *ty, cond);
                out.push((*then, t));
                out.push((*els, st));
            }
            Term::Assign {
                var,
                args,
                value,
                next,
            } => {
                self.assign(b, &mut st, *var, args, value);
                st.last = Some(b);
                out.push((*next, st));
            }
            Term::Command { cmd, args, next } => {
                self.command(k, b, &mut st, (*cmd, args), check, warnings);
                st.last = Some(b);
                out.push((*next, st));
            }
            Term::Task { task, args, next } => {
                self.task_step(k, b, &mut st, (*task, args, *next), check, warnings);
                out.push((*next, st));
            }
            Term::WaitUntil { cond, next } => {
                self.wait(k, &mut st, cond);
                out.push((*next, st));
            }
            Term::Suspend { next } => {
                let g = self.gen();
                st.havoc_all(g);
                out.push((*next, st));
            }
            Term::Concurrent { branches, next } => {
                self.concurrent(k, &mut st, branches);
                out.push((*next, st));
            }
            Term::Fail | Term::Done => {}
        }
        out
    }

    /// Subtask `task` refined with `args` in block `b` of method `k`, going on to `next`: its
    /// findings when `check`, then what it leaves.
    fn task_step(
        &self,
        k: usize,
        b: usize,
        st: &mut St,
        (task, args, next): (usize, &[TExpr], usize),
        check: bool,
        warnings: &mut Vec<Warning>,
    ) {
        let before = check.then(|| st.clone());
        if check {
            warnings.extend(self.check_subtask(k, b, st, task, args));
        }
        if self.waits[task] {
            self.meanwhile(k, st);
        }
        self.subtask(b, st, task, args);
        if let Some(before) = &before {
            warnings.extend(self.after_call(k, (b, next), (before, st), task, args));
            warnings.extend(self.goal_held_at_start(k, next, st, task));
        }
        st.last = Some(b);
    }

    /// A `wait_until(cond)` of method `k`: what the test reads changes (it waits for another
    /// stack or the platform to change it), as may what other stacks write meanwhile; then the
    /// test holds.
    fn wait(&self, k: usize, st: &mut St, cond: &TExpr) {
        let mut vars = BTreeSet::new();
        reads(cond, &mut vars);
        for v in vars {
            let g = self.gen();
            st.havoc_var(v, g);
        }
        self.meanwhile(k, st);
        let c = self.cur(st, cond, &RefCell::new(Vec::new()));
        st.fact(c, false);
    }

    /// A `concurrent!` of method `k`: the branches are not followed one by one; what their
    /// steps may change is unknown at the join, and what other stacks may change where a
    /// branch may wait.
    fn concurrent(&self, k: usize, st: &mut St, branches: &[usize]) {
        let l = &self.lowered[k];
        let blocks = closure(l, branches);
        if blocks.iter().any(|x| match &l.blocks[*x].term {
            Term::WaitUntil { .. } => true,
            Term::Task { task, .. } => self.waits[*task],
            _ => false,
        }) {
            self.meanwhile(k, st);
        }
        let dirs = dirs_of(self.models, &self.dirs, l, &blocks);
        self.forget(st, self.writes_of(l, &blocks), dirs, false);
    }

    /// What the steps of `blocks` (and of the branches of any `concurrent!` among them) may
    /// change: state variables, and locals with their types; `None` for anything (a command
    /// without a model, a subtask whose methods may change anything, `suspend`, a local of a
    /// type not known here).
    fn writes_of(&self, l: &Lowered, blocks: &BTreeSet<usize>) -> Option<LoopWrites> {
        let mut vars = BTreeSet::new();
        let mut locals = BTreeMap::new();
        for &b in blocks {
            let block = l.blocks.get(b)?;
            for (k, e) in &block.ops {
                locals.insert(*k, e.ty.clone());
            }
            match &block.term {
                Term::Assign { var, .. } => {
                    vars.insert(*var);
                }
                Term::Command { cmd, .. } => {
                    let model = described(self.models, *cmd)?;
                    vars.extend(model.effects.iter().map(|(v, _, _)| *v));
                    vars.extend(model.senses.iter().copied());
                }
                Term::Task { task, .. } => vars.extend(self.writes.get(*task)?.as_ref()?),
                Term::WaitUntil { cond, .. } => reads(cond, &mut vars),
                Term::IfExists {
                    local, ty, cond, ..
                } => {
                    let ty = cond_local_ty(cond, *local).unwrap_or_else(|| {
                        Ty::Obj(crate::analyse::ObjSet {
                            types: [*ty].into(),
                            ..Default::default()
                        })
                    });
                    locals.insert(*local, ty);
                }
                Term::Suspend { .. } => return None,
                Term::Concurrent { branches, .. } => {
                    let (v, k) = self.writes_of(l, &closure(l, branches))?;
                    vars.extend(v);
                    locals.extend(k);
                }
                Term::Goto(_) | Term::If { .. } | Term::Fail | Term::Done => {}
            }
        }
        Some((vars, locals))
    }

    /// Makes what `writes` names unknown in `st` (everything, and with `clear` every fact,
    /// when it is `None`); the last step is no longer one.
    fn forget(&self, st: &mut St, writes: Option<LoopWrites>, dirs: Option<Dirs>, clear: bool) {
        st.last = None;
        let kept = dirs.map_or(Vec::new(), |d| self.monotone(st, &d));
        let Some((vars, locals)) = writes else {
            let g = self.gen();
            st.havoc_all(g);
            if clear {
                st.facts.clear();
            }
            return;
        };
        for v in vars {
            let g = self.gen();
            st.havoc_var(v, g);
        }
        for (k, ty) in locals {
            let v = self.unknown(&ty);
            let cell = Cell {
                var: None,
                target: v.clone(),
                value: v,
                from: From::Other,
            };
            st.vals.insert(local_key(k), cell);
        }
        self.restore(st, kept);
    }

    /// What the loop whose head is `h` may change round after round: the writes of the
    /// blocks on a way from `h` back to it.
    fn loop_writes(&self, l: &Lowered, h: usize) -> (Option<LoopWrites>, Option<Dirs>) {
        let n = l.blocks.len();
        let from_h = closure(l, &next_blocks(&l.blocks[h].term));
        let body: BTreeSet<usize> = from_h
            .into_iter()
            .filter(|&x| {
                x < n && closure(l, &next_blocks(&l.blocks[x].term)).contains(&h) || x == h
            })
            .collect();
        (
            self.writes_of(l, &body),
            dirs_of(self.models, &self.dirs, l, &body),
        )
    }

    /// Runs method `k`: its states at each end, and its findings when `check`.
    fn run(&self, k: usize, check: bool) -> Run {
        let l = &self.lowered[k];
        let n = l.blocks.len();
        let mut run = Run {
            ends: Vec::new(),
            warnings: Vec::new(),
        };
        if n == 0 {
            return run;
        }
        let order = rpo(l);
        let heads = loop_heads(l);
        let mut at: Vec<Option<St>> = vec![None; n];
        at[0] = Some(self.start(k));
        let mut goal_can_hold = false;
        let mut goal_ends: Vec<St> = Vec::new();
        // The states of the ways into a command (an `if` before it), kept apart: the join
        // forgets what one way alone leaves (`if at(r) != depot { drive(r, dock) } unload(r)`).
        let mut ways: Vec<Vec<St>> = vec![Vec::new(); n];
        let mut via_call: Vec<String> = Vec::new();
        for b in order {
            let Some(mut st) = at[b].take() else { continue };
            if heads[b] {
                // The head stands for every round: what the loop's steps may change is
                // unknown there, and what they cannot change keeps what held on entry.
                let (writes, dirs) = self.loop_writes(l, b);
                self.forget(&mut st, writes, dirs, true);
            }
            let term = &l.blocks[b].term;
            if !matches!(term, Term::Done) {
                let before = run.warnings.len();
                let way_states = std::mem::take(&mut ways[b]);
                for (to, s) in self.transfer(k, b, st, check, &mut run.warnings) {
                    if to < n {
                        let command = matches!(l.blocks[to].term, Term::Command { .. });
                        if check && command && !heads[to] && ways[to].len() < 4 {
                            ways[to].push(s.clone());
                        }
                        at[to] = Some(match at[to].take() {
                            None => s,
                            Some(prev) => self.join(prev, &s),
                        });
                    }
                }
                if run.warnings.len() == before && way_states.len() > 1 {
                    run.warnings.extend(self.one_way(k, b, way_states));
                }
                continue;
            }
            if !self.feasible(&st) {
                continue;
            }
            if check {
                if let Some(g) = self.goal_at(k, &st) {
                    let stuck = st
                        .last
                        .and_then(|b| self.stuck_calls.borrow().get(&(k, b)).cloned());
                    if self.can_hold(&st, &g, false) == Some(false) {
                        goal_ends.push(st.clone());
                    } else if let Some(note) = stuck {
                        via_call.push(note);
                    } else {
                        goal_can_hold = true;
                    }
                }
            }
            run.ends.push(st);
        }
        if check
            && !goal_can_hold
            && !goal_ends.is_empty()
            && via_call.is_empty()
            && !self.last_step.contains(&k)
        {
            run.warnings.extend(self.goal_warning(k, &goal_ends));
        }
        if check && !goal_can_hold && (!goal_ends.is_empty() || !via_call.is_empty()) {
            self.stuck_goals
                .borrow_mut()
                .insert(k, via_call.into_iter().next());
        }
        run
    }

    /// The finding at command block `b` of method `k` on one of the ways into it
    /// (`ways`, the states the blocks before it leave) where the join of them gives none: the
    /// command cannot apply after that way alone (a branch that drives to the wrong place).
    fn one_way(&self, k: usize, b: usize, ways: Vec<St>) -> Vec<Warning> {
        let Term::Command { cmd, args, .. } = &self.lowered[k].blocks[b].term else {
            return Vec::new();
        };
        let Some(pre) = self.models.get(*cmd).and_then(|x| x.as_ref()?.pre.as_ref()) else {
            return Vec::new();
        };
        for st in ways {
            let used = RefCell::new(Vec::new());
            let at_way: Vec<TExpr> = args.iter().map(|a| self.cur(&st, a, &used)).collect();
            let call = Call {
                cmd: *cmd,
                args: &at_way,
                written: args,
            };
            let mut found = self.check_command(k, b, &st, &call, pre);
            if !found.is_empty() {
                for w in &mut found {
                    w.note.push_str("; this is so on one of the ways into this step (after an `if` before it), not on every one");
                }
                return found;
            }
        }
        Vec::new()
    }

    /// The condition of method `k`'s goal read at `st`, if it serves a goal.
    fn goal_at(&self, k: usize, st: &St) -> Option<TExpr> {
        let mi = &self.m.methods[k];
        if self.m.tasks[mi.target].kind != SigKind::Goal {
            return None;
        }
        let cond = self.goals.get(mi.target)?.as_ref()?;
        let used = RefCell::new(Vec::new());
        Some(self.cur(st, &truth::rename_params(cond, &mi.bound), &used))
    }

    /// The finding at a command whose model's `pre:` cannot hold where it is triggered.
    fn check_command(&self, k: usize, b: usize, st: &St, call: &Call, pre: &TExpr) -> Vec<Warning> {
        let (cmd, args) = (call.cmd, call.args);
        if !self.feasible(st) {
            return Vec::new();
        }
        let used = RefCell::new(Vec::new());
        let q = self.cur(st, &with_args(pre, args), &used);
        if self.can_hold(st, &q, false) != Some(false) {
            return Vec::new();
        }
        // A model's `pre:` that never holds is reported by the check of fixed tests.
        if truth::value_of(self.m, pre) == Some(false) {
            return Vec::new();
        }
        let mi = &self.m.methods[k];
        let l = &self.lowered[k];
        let c = &self.m.commands[cmd];
        let mparams: Vec<String> = mi.params.iter().map(|p| p.name.to_string()).collect();
        let locals: Vec<String> = l.locals.iter().map(|x| x.name.to_string()).collect();
        let show = |e: &TExpr| truth::show(self.m, &mparams, &locals, e);
        let pre_text = show(&with_args(pre, call.written));
        let call_span = l.steps.get(&b).copied();
        // Which cell's value the contradiction needs: forgetting it lets the `pre:` hold.
        let mut cells: Vec<String> = used.into_inner();
        cells.dedup();
        let culprit = self.culprit(st, &cells, &with_args(pre, args));
        let written_pre = with_args(pre, call.written);
        let bounds = self.bounds_note(st, &written_pre, &show);
        let call_line = line_of(call_span);
        let call = format!("{}({})", c.name, args_text(call.written, &show));
        let model = format!("the model of `{}` needs `{pre_text}`", c.name);
        match culprit {
            Some((ck, cell)) if !Self::is_fresh(&cell.value) => {
                let t = show(&cell.target);
                let v = show(&cell.value);
                let held = match self.cell_bounds(st, &cell) {
                    Some((lo, hi)) if !plain(&cell.value) => format!("within {lo}..={hi}"),
                    _ => format!("= `{v}`"),
                };
                let advice = self.kept_advice(st, ck, &cell);
                match cell.from {
                    From::Step(s) => {
                        let Some(call_span) = call_span else {
                            return Vec::new();
                        };
                        let texts = Conflict {
                            call: &call,
                            model: &model,
                            held: &held,
                            advice: &advice,
                            call_line: &call_line,
                            written_pre: &written_pre,
                            call_span,
                        };
                        self.step_conflict(k, (s, b), &cell, &texts, &show)
                    }
                    From::Pre => vec![Warning {
                        span: mi.pre.as_ref().map_or(mi.name.span(), |p| p.span()),
                        item: "command_that_cannot_apply_here",
                        note: format!("this `pre:` requires `{t} == {v}`, but `{call}`{call_line}, which method `{}` triggers with nothing before it changing `{t}`{advice}, cannot apply then: {model}; in the models the method always fails there, so a planner (and RAE, unless another stack or the platform changes `{t}` first) never gets past it: test in `pre:` what the body's commands need", mi.name),
                    }],
                    From::Other => Vec::new(),
                }
            }
            _ => {
                let mut vars = BTreeSet::new();
                reads(pre, &mut vars);
                let advice = self.quiet_advice(&vars, std::slice::from_ref(st));
                let span = if cells.is_empty() && bounds.is_empty() {
                    mi.pre.as_ref().map(|p| p.span()).or(call_span)
                } else {
                    call_span
                };
                span.map(|span| Warning {
                    span,
                    item: "command_that_cannot_apply_here",
                    note: format!("`{call}` cannot apply where method `{}` triggers it: {model}, which cannot hold with what the method's `pre:`, its goal not holding yet and the tests and steps before it say{bounds}{advice}; in the models the method always fails there and a planner finds no plan through it", mi.name),
                })
                .into_iter()
                .collect()
            }
        }
    }

    /// The finding at subtask `task` called with `written` in block `b` of method `k`, where
    /// every method of the task needs on entry what cannot hold with what is known there.
    fn check_subtask(
        &self,
        k: usize,
        b: usize,
        st: &St,
        task: usize,
        written: &[TExpr],
    ) -> Option<Warning> {
        let needs = self.needs.get(task)?.as_ref()?;
        if needs.is_empty() || !self.feasible(st) {
            return None;
        }
        let used = RefCell::new(Vec::new());
        let args: Vec<TExpr> = written.iter().map(|a| self.cur(st, a, &used)).collect();
        for n in needs {
            let q = self.cur(st, &with_args(&n.cond, &args), &used);
            if self.can_hold(st, &q, false) != Some(false) {
                return None;
            }
        }
        let mi = &self.m.methods[k];
        let l = &self.lowered[k];
        let mparams: Vec<String> = mi.params.iter().map(|p| p.name.to_string()).collect();
        let locals: Vec<String> = l.locals.iter().map(|x| x.name.to_string()).collect();
        let show = |e: &TExpr| truth::show(self.m, &mparams, &locals, e);
        let span = l.steps.get(&b).copied()?;
        let tname = &self.m.tasks[task].name;
        let call = format!("{tname}({})", args_text(written, &show));
        // Of each need, the conjuncts that cannot hold alone (all of it where none does).
        let failing = |cond: &TExpr| -> String {
            let (at_args, as_written) = (with_args(cond, &args), with_args(cond, written));
            let (mut c, mut w) = (Vec::new(), Vec::new());
            conjuncts(&at_args, &mut c);
            conjuncts(&as_written, &mut w);
            let mut shown: Vec<String> = Vec::new();
            for (x, xw) in c.iter().zip(&w) {
                let q = self.cur(st, x, &RefCell::new(Vec::new()));
                let text = show(xw);
                if self.can_hold(st, &q, false) == Some(false) && !shown.contains(&text) {
                    shown.push(text);
                }
            }
            if shown.is_empty() {
                show(&as_written)
            } else {
                shown.join(" && ")
            }
        };
        let each: Vec<String> = needs
            .iter()
            .map(|n| {
                format!(
                    "`{}` needs `{}` ({})",
                    self.m.methods[n.method].name,
                    failing(&n.cond),
                    n.why
                )
            })
            .collect();
        let mut cells: Vec<String> = used.into_inner();
        cells.dedup();
        let first = with_args(&needs[0].cond, &args);
        let why = match self.culprit(st, &cells, &first) {
            Some((_, cell)) if !Self::is_fresh(&cell.value) => {
                let (t, v) = (show(&cell.target), show(&cell.value));
                match cell.from {
                    From::Step(s) => format!(
                        "; `{}`{} set `{t}` to `{v}` before it",
                        self.step_text(k, s, &show),
                        line_of(l.steps.get(&s).copied())
                    ),
                    From::Pre => format!("; the method's `pre:` requires `{t} == {v}`"),
                    From::Other => String::new(),
                }
            }
            _ => String::new(),
        };
        Some(Warning {
            span,
            item: "command_that_cannot_apply_here",
            note: format!(
                "`{call}` cannot be refined where method `{}` calls it: every method of `{tname}` needs on entry what cannot hold there ({}){why}; in the models the subtask always fails there and a planner finds no plan through it",
                mi.name,
                each.join("; ")
            ),
        })
    }

    /// The finding at a command whose model needs `x == e` where nothing before it makes that
    /// hold (nothing wrote `x` since the method began, and its `pre:` and tests do not settle
    /// it) while a later step of the method, which does not read what this command changes,
    /// makes exactly `x == e` hold: the two may be in the wrong order. Not where the command, or
    /// another needing the same, comes again after that step (a try, a repair, a retry).
    fn wrong_order(
        &self,
        k: usize,
        b: usize,
        st: &St,
        call: &Call,
        pre: &TExpr,
    ) -> Option<Warning> {
        if !self.feasible(st) || st.all_gen.is_some() {
            return None;
        }
        let l = &self.lowered[k];
        let model = described(self.models, call.cmd)?;
        let mine: BTreeSet<usize> = model.effects.iter().map(|e| e.0).collect();
        let written_pre = with_args(pre, call.written);
        let mut conj = Vec::new();
        conjuncts(&written_pre, &mut conj);
        for c in conj {
            let EKind::Cmp {
                op: CmpOp::Eq,
                a,
                b: y,
            } = &c.kind
            else {
                continue;
            };
            for (x, e) in [(a, y), (y, a)] {
                let EKind::Read { var, args } = &x.kind else {
                    continue;
                };
                // An earlier step may have written `x` (a subtask on one way, behind an `if`):
                // what matters is that nothing before settles `x == e`, which the test of its
                // negation below says, and that no earlier step makes exactly it hold.
                let made_before = l.blocks.iter().enumerate().any(|(s, _)| {
                    s != b
                        && closure(l, &next_blocks(&l.blocks[s].term)).contains(&b)
                        && self.makes(l, s, x, e, &BTreeSet::new())
                });
                if self.m.vars[*var].rigid.is_some()
                    || made_before
                    || !matches!(e.kind, EKind::Const(_) | EKind::Param(_) | EKind::Local(_))
                    || !args.iter().all(|a| {
                        matches!(a.kind, EKind::Const(_) | EKind::Param(_) | EKind::Local(_))
                    })
                {
                    continue;
                }
                let used = RefCell::new(Vec::new());
                let q = self.cur(st, c, &used);
                if self.can_hold(st, &not(q.clone()), false) == Some(false) {
                    continue;
                }
                let Some(x_at) = self.maker_after(l, (b, call.cmd), (x, e), &mine) else {
                    continue;
                };
                let mi = &self.m.methods[k];
                let mparams: Vec<String> = mi.params.iter().map(|p| p.name.to_string()).collect();
                let locals: Vec<String> = l.locals.iter().map(|x| x.name.to_string()).collect();
                let show = |e: &TExpr| truth::show(self.m, &mparams, &locals, e);
                let cname = &self.m.commands[call.cmd].name;
                let callt = format!("{cname}({})", args_text(call.written, &show));
                let step = self.step_text(k, x_at, &show);
                let at = line_of(l.steps.get(&x_at).copied());
                let need = format!("{} == {}", show(x), show(e));
                return Some(Warning {
                    span: l.steps.get(&b).copied()?,
                    item: "steps_in_the_wrong_order",
                    note: format!("the model of `{cname}` needs `{need}`, which nothing before `{callt}` in method `{}` makes hold (nor does its `pre:` say it), and step `{step}`{at}, after it, makes exactly `{need}` hold: are the two steps in the wrong order? (if this step only tries, and a later one repairs, silence this here)", mi.name),
                });
            }
        }
        None
    }

    /// The first step after block `b` (triggering command `cmd`) of `l` that makes `x == e`
    /// hold and does not need what the command changes (`mine`), unless the command comes again
    /// after it (tried again after a repair: not a swap).
    fn maker_after(
        &self,
        l: &Lowered,
        (b, cmd): (usize, usize),
        (x, e): (&TExpr, &TExpr),
        mine: &BTreeSet<usize>,
    ) -> Option<usize> {
        let x_at = closure(l, &next_blocks(&l.blocks[b].term))
            .into_iter()
            .find(|&s| s != b && self.makes(l, s, x, e, mine))?;
        let again = closure(l, &next_blocks(&l.blocks[x_at].term))
            .into_iter()
            .any(|s2| matches!(&l.blocks[s2].term, Term::Command { cmd: c, .. } if *c == cmd));
        (!again).then_some(x_at)
    }

    /// For a command that cannot apply: where a conjunct `x == e` of its model's `pre:` that
    /// cannot hold there is made to hold by a later, independent step, the note naming it.
    fn later_note(&self, k: usize, b: usize, st: &St, call: &Call, pre: &TExpr) -> String {
        let l = &self.lowered[k];
        let Some(model) = described(self.models, call.cmd) else {
            return String::new();
        };
        let mine: BTreeSet<usize> = model.effects.iter().map(|e| e.0).collect();
        let written_pre = with_args(pre, call.written);
        let mut conj = Vec::new();
        conjuncts(&written_pre, &mut conj);
        let mi = &self.m.methods[k];
        let mparams: Vec<String> = mi.params.iter().map(|p| p.name.to_string()).collect();
        let locals: Vec<String> = l.locals.iter().map(|x| x.name.to_string()).collect();
        let show = |e: &TExpr| truth::show(self.m, &mparams, &locals, e);
        for c in conj {
            let EKind::Cmp {
                op: CmpOp::Eq,
                a,
                b: y,
            } = &c.kind
            else {
                continue;
            };
            let q = self.cur(st, c, &RefCell::new(Vec::new()));
            if self.can_hold(st, &q, false) != Some(false) {
                continue;
            }
            for (x, e) in [(a, y), (y, a)] {
                if !matches!(x.kind, EKind::Read { .. }) {
                    continue;
                }
                if let Some(x_at) = self.maker_after(l, (b, call.cmd), (x, e), &mine) {
                    let step = self.step_text(k, x_at, &show);
                    let at = line_of(l.steps.get(&x_at).copied());
                    return format!(" (step `{step}`{at}, after it, makes `{} == {}` hold: are the two in the wrong order?)", show(x), show(e));
                }
            }
        }
        String::new()
    }

    /// Whether step `s` of `l` makes `x == e` hold (both as written in the method), reading
    /// nothing of `mine` (what the command before it changes) in its model's `pre:`.
    fn makes(&self, l: &Lowered, s: usize, x: &TExpr, e: &TExpr, mine: &BTreeSet<usize>) -> bool {
        let EKind::Read { var, .. } = &x.kind else {
            return false;
        };
        match &l.blocks[s].term {
            Term::Command { cmd, args, .. } => {
                let Some(md) = described(self.models, *cmd) else {
                    return false;
                };
                let mut needs = BTreeSet::new();
                if let Some(p) = &md.pre {
                    reads(p, &mut needs);
                }
                needs.is_disjoint(mine)
                    && md.effects.iter().any(|(v, eargs, value)| {
                        let t = TExpr {
                            kind: EKind::Read {
                                var: *v,
                                args: eargs.iter().map(|a| with_args(a, args)).collect(),
                            },
                            ty: x.ty.clone(),
                        };
                        v == var && key(&t) == key(x) && key(&with_args(value, args)) == key(e)
                    })
            }
            Term::Assign {
                var: v,
                args,
                value,
                ..
            } => {
                let t = TExpr {
                    kind: EKind::Read {
                        var: *v,
                        args: args.clone(),
                    },
                    ty: x.ty.clone(),
                };
                v == var && key(&t) == key(x) && key(value) == key(e)
            }
            // A subtask every method of which ends with `x == e` (its end summary, read with
            // the call's arguments), none of which needs on entry what the command changes.
            Term::Task { task, args, .. } => {
                let independent =
                    self.needs
                        .get(*task)
                        .and_then(Option::as_ref)
                        .is_some_and(|ns| {
                            ns.iter().all(|n| {
                                let mut r = BTreeSet::new();
                                reads(&n.cond, &mut r);
                                r.is_disjoint(mine)
                            })
                        });
                independent
                    && self.summaries[*task].iter().any(|(t, v)| {
                        key(&with_args(t, args)) == key(x) && key(&with_args(v, args)) == key(e)
                    })
            }
            _ => false,
        }
    }

    /// The cell of `cells` (the last first) whose value `pre` (read with the call's arguments)
    /// cannot hold with at `st`: forgetting it lets the `pre:` hold. A cell a step set comes
    /// before one the method's `pre:` set: the `pre:` states what the author meant to hold,
    /// a step is what changed it, and forgetting any cell may leave the contradiction
    /// undecided (the other conjunct's proof needed the forgotten one), not only resolved.
    fn culprit<'c>(&self, st: &St, cells: &'c [String], pre: &TExpr) -> Option<(&'c String, Cell)> {
        let lets_hold = |ck: &'c String| {
            let cell = st.vals.get(ck)?;
            let mut forgot = st.clone();
            let u = self.unknown(&cell.target.ty);
            forgot.vals.get_mut(ck)?.value = u;
            let q2 = self.cur(&forgot, pre, &RefCell::new(Vec::new()));
            (self.can_hold(&forgot, &q2, false) != Some(false)).then(|| (ck, cell.clone()))
        };
        let by_step = cells
            .iter()
            .rev()
            .filter(|ck| {
                st.vals
                    .get(*ck)
                    .is_some_and(|c| matches!(c.from, From::Step(_)))
            })
            .find_map(lets_hold);
        by_step.or_else(|| cells.iter().rev().find_map(lets_hold))
    }

    /// The findings where the command in block `b` of method `k` cannot apply because of the
    /// value step `s` gave `cell`: at the command, naming the step; and at the step too, where
    /// nothing after it reads what it set but the command and another argument was meant.
    fn step_conflict(
        &self,
        k: usize,
        (s, b): (usize, usize),
        cell: &Cell,
        x: &Conflict,
        show: &dyn Fn(&TExpr) -> String,
    ) -> Vec<Warning> {
        let (t, v) = (show(&cell.target), show(&cell.value));
        let (call, model, held, advice) = (x.call, x.model, x.held, x.advice);
        let l = &self.lowered[k];
        let earlier = self.step_text(k, s, show);
        let earlier_span = l.steps.get(&s).copied();
        let at = line_of(earlier_span);
        let meant = self.meant(k, s, cell, x.written_pre, show);
        let question = match &meant {
            Some((fixed, w)) => format!("was `{fixed}` meant (`{w}` for `{v}`)?"),
            None if held.starts_with("within") => {
                format!("is a step that changes `{t}` missing, or should the `pre:` test it?")
            }
            None => "was another argument meant in one of the two steps?".to_string(),
        };
        let mut out = vec![Warning {
            span: x.call_span,
            item: "command_that_cannot_apply_here",
            note: format!("`{call}` cannot apply here: {model}, which cannot hold with `{t}` {held}, as step `{earlier}`{at} left it{advice}, and what the tests before say; in the models method `{}` always fails here and a planner finds no plan through it: {question}", self.m.methods[k].name),
        }];
        // Where another argument of the earlier step would settle the conflict, either step
        // may be the mistake (`goto(r, p)` for `goto(r, from)`, or `unload(r, i, from)` for
        // `unload(r, i, p)`): the macro cannot tell which, so the earlier step is warned too,
        // each warning naming the other. Where nothing after it reads what it set but the
        // step that cannot apply, it is the likelier mistake, and says so.
        if let (Some((fixed, w)), Some(span), Some(var)) = (&meant, earlier_span, cell.var) {
            let note = if self.read_later(k, s, b, var) {
                format!("this step leaves `{t}` = `{v}`, so `{call}`{}, a later step, cannot apply: it needs `{t} == {w}`; was `{fixed}` meant, or is the later step's argument the mistake?", x.call_line)
            } else {
                format!("this step leaves `{t}` = `{v}`, which no step after it reads but `{call}`{}, and that cannot apply: it needs `{t} == {w}`; was `{fixed}` meant?", x.call_line)
            };
            out.push(Warning {
                span,
                item: "command_that_cannot_apply_here",
                note,
            });
        }
        out
    }

    /// The bounds of cell `cell`'s value at `st`, where it is an integer.
    fn cell_bounds(&self, st: &St, cell: &Cell) -> Option<intervals::Iv> {
        let facts: Vec<&TExpr> = st.facts.iter().map(|(f, _)| f).collect();
        let (lo, hi) = intervals::bounds(&cell.value, &facts)?;
        // The value was stored: it lies in the cell's range.
        Some(match cell.target.ty {
            Ty::Int { lo: a, hi: b } => (lo.max(a), hi.min(b)),
            _ => (lo, hi),
        })
    }

    /// What the bounds say of the integer variables `pre` (as written) reads at `st`, where they
    /// are narrower than their ranges: ` (there `battery(r)` is within 0..=24)`, or nothing.
    fn bounds_note(&self, st: &St, pre: &TExpr, show: &dyn Fn(&TExpr) -> String) -> String {
        let facts: Vec<&TExpr> = st.facts.iter().map(|(f, _)| f).collect();
        let mut found = Vec::new();
        reads_of(pre, &mut found);
        let mut parts: Vec<String> = Vec::new();
        for r in found {
            let Ty::Int { lo, hi } = r.ty else { continue };
            let now = self.cur(st, &r, &RefCell::new(Vec::new()));
            let Some((a, b)) = intervals::bounds(&now, &facts) else {
                continue;
            };
            let p = format!("`{}` is within {a}..={b}", show(&r));
            if (a, b) != (lo, hi) && a <= b && !parts.contains(&p) {
                parts.push(p);
            }
        }
        if parts.is_empty() {
            String::new()
        } else {
            format!(" (there {})", parts.join(", "))
        }
    }

    /// Step `s` of method `k` as written.
    fn step_text(&self, k: usize, s: usize, show: &dyn Fn(&TExpr) -> String) -> String {
        match &self.lowered[k].blocks[s].term {
            Term::Command { cmd, args, .. } => {
                format!("{}({})", self.m.commands[*cmd].name, args_text(args, show))
            }
            Term::Task { task, args, .. } => {
                format!("{}({})", self.m.tasks[*task].name, args_text(args, show))
            }
            Term::Assign {
                var, args, value, ..
            } => format!(
                "{}({}) = {}",
                self.m.vars[*var].name,
                args_text(args, show),
                show(value)
            ),
            _ => "the step".to_string(),
        }
    }

    /// Where step `s` of method `k` set `cell` from one of its arguments (a parameter or a
    /// local), and `pre` (a model's, as written) compares the cell with another value of that
    /// argument's type: the step with that value instead, and the value.
    fn meant(
        &self,
        k: usize,
        s: usize,
        cell: &Cell,
        pre: &TExpr,
        show: &dyn Fn(&TExpr) -> String,
    ) -> Option<(String, String)> {
        let (name, args) = match &self.lowered[k].blocks[s].term {
            Term::Command { cmd, args, .. } => (self.m.commands[*cmd].name.to_string(), args),
            Term::Task { task, args, .. } => (self.m.tasks[*task].name.to_string(), args),
            _ => return None,
        };
        // A variable or an object written as an argument: another of the same type may be meant
        // (`goto(r, from)` for `goto(r, p)`, `drive(r, dock)` for `drive(r, depot)`).
        let named = |e: &TExpr| {
            matches!(
                e.kind,
                EKind::Param(_) | EKind::Local(_) | EKind::Const(crate::analyse::Const::Obj(_))
            )
        };
        if !named(&cell.value) {
            return None;
        }
        let v = show(&cell.value);
        let i = args.iter().position(|a| show(a) == v)?;
        let t = show(&cell.target);
        let mut conj = Vec::new();
        conjuncts(pre, &mut conj);
        let w = conj.iter().find_map(|c| {
            let EKind::Cmp {
                op: CmpOp::Eq,
                a,
                b,
            } = &c.kind
            else {
                return None;
            };
            let other = if show(a) == t {
                b
            } else if show(b) == t {
                a
            } else {
                return None;
            };
            let ok = named(other) && show(other) != v && self.m.subset(&other.ty, &args[i].ty);
            ok.then(|| (**other).clone())
        })?;
        let fixed: Vec<String> = args
            .iter()
            .enumerate()
            .map(|(j, a)| if j == i { show(&w) } else { show(a) })
            .collect();
        Some((format!("{name}({})", fixed.join(", ")), show(&w)))
    }

    /// What method `j` ends with at `end`, in its task's parameters, each with where it comes
    /// from: a cell the `pre:` or a step left at a parameter or a constant (`tool(a) == k`),
    /// and a test known there that reads only cells no step changed (`tool(a) != k` of its
    /// `pre:`, still true at the end).
    fn end_facts(&self, j: usize, end: &St) -> Vec<(TExpr, From)> {
        let mi = &self.m.methods[j];
        let mut out = Vec::new();
        for c in end.vals.values() {
            let plain_target =
                matches!(&c.target.kind, EKind::Read { args, .. } if args.iter().all(plain));
            if c.var.is_none() || !plain_target || !plain(&c.value) {
                continue;
            }
            let eq = TExpr {
                kind: EKind::Cmp {
                    op: CmpOp::Eq,
                    a: Box::new(c.target.clone()),
                    b: Box::new(c.value.clone()),
                },
                ty: Ty::Bool,
            };
            if let Some(e) = in_task_params(mi, &eq) {
                out.push((e, c.from));
            }
        }
        for (f, pre) in &end.facts {
            if Self::is_fresh(f) || has_local(f) {
                continue;
            }
            // Every cell it reads still holds what it held when the method began.
            if key(&self.cur(end, f, &RefCell::new(Vec::new()))) != key(f) {
                continue;
            }
            if let Some(e) = in_task_params(mi, f) {
                out.push((e, if *pre { From::Pre } else { From::Other }));
            }
        }
        out
    }

    /// The findings after subtask `task`, called with `written` in method `k` (`before` and
    /// `after` the states around the call), where the step right after the call (in block
    /// `next`, through jumps) can go on with what the join over the task's methods leaves, but
    /// not after one of them: that method can start at the call, and at each of its ends what
    /// it leaves (see [`Exec::end_facts`]) contradicts what the step needs (a command's model
    /// `pre:`, a subtask's entry needs). Reported at that method (see [`Exec::stuck_warning`]).
    fn after_call(
        &self,
        k: usize,
        (b, next): (usize, usize),
        (before, after): (&St, &St),
        task: usize,
        written: &[TExpr],
    ) -> Vec<Warning> {
        let l = &self.lowered[k];
        if self.ends.is_empty() || !self.feasible(before) || !self.feasible(after) {
            return Vec::new();
        }
        let mi = &self.m.methods[k];
        let mparams: Vec<String> = mi.params.iter().map(|p| p.name.to_string()).collect();
        let locals: Vec<String> = l.locals.iter().map(|x| x.name.to_string()).collect();
        let show = |e: &TExpr| truth::show(self.m, &mparams, &locals, e);
        let Some((at, needs, what)) = self.next_needs(k, next, after, &show) else {
            return Vec::new();
        };
        let waits = matches!(l.blocks[at].term, Term::WaitUntil { .. });
        let blocked = |st: &St| self.stopped(k, st, &needs, waits);
        if blocked(after) {
            return Vec::new();
        }
        let used = RefCell::new(Vec::new());
        let args: Vec<TExpr> = written.iter().map(|a| self.cur(before, a, &used)).collect();
        let with = |facts: &[&TExpr]| {
            let mut st = after.clone();
            for f in facts {
                let c = self.cur(after, &with_args(f, &args), &RefCell::new(Vec::new()));
                st.fact(c, false);
            }
            st
        };
        let call = format!("{}({})", self.m.tasks[task].name, args_text(written, &show));
        let (step, step_at) = match &l.blocks[at].term {
            Term::WaitUntil { cond, .. } => (
                format!("wait_until({})", show(cond)),
                line_of(l.waits.iter().find(|w| w.0 == at).map(|w| w.1)),
            ),
            _ => (
                self.step_text(k, at, &show),
                line_of(l.steps.get(&at).copied()),
            ),
        };
        let mut out = Vec::new();
        let goal_end = matches!(l.blocks[at].term, Term::Done);
        let mut left_by: Vec<String> = Vec::new();
        let mut startable = 0;
        for j in (0..self.m.methods.len()).filter(|&j| self.m.methods[j].target == task) {
            if !self.can_start(j, before, &args) || self.ends[j].is_empty() {
                continue;
            }
            startable += 1;
            let facts: Vec<Vec<(TExpr, From)>> =
                self.ends[j].iter().map(|e| self.end_facts(j, e)).collect();
            let all_blocked = facts
                .iter()
                .all(|fs| blocked(&with(&fs.iter().map(|f| &f.0).collect::<Vec<_>>())));
            // The fact that alone stops the step.
            let Some(fact) = facts[0]
                .iter()
                .find(|(f, _)| all_blocked && blocked(&with(&[f])))
            else {
                continue;
            };
            let left = show(&with_args(&fact.0, written));
            if goal_end {
                left_by.push(format!("`{}` leaves `{left}`", self.m.methods[j].name));
                continue;
            }
            let tail = format!("then `{step}`{step_at}, the step after `{call}` in method `{}`, cannot go on: {what}; in the models `{}` fails there whenever `{}` takes method `{}`", mi.name, mi.name, self.m.tasks[task].name, self.m.methods[j].name);
            let said = format!("`{left}` (as method `{}` calls `{call}`)", mi.name);
            out.push(self.stuck_warning(j, fact, &said, &tail));
        }
        if goal_end && startable > 0 && left_by.len() == startable {
            let note = format!(
                "method `{}` ends with `{call}`, and each method of `{}` that can start there leaves what the goal cannot hold with ({})",
                mi.name,
                self.m.tasks[task].name,
                left_by.join("; ")
            );
            self.stuck_calls.borrow_mut().insert((k, b), note);
        }
        out
    }

    /// The finding at goal `task`, achieved in method `k` right before the block `next`, where
    /// the goal's condition holds in the declared start state and the step after the call (the
    /// goal holding) cannot go on: `achieve` does nothing there, and the caller then needs the
    /// goal's opposite.
    fn goal_held_at_start(
        &self,
        k: usize,
        next: usize,
        after: &St,
        task: usize,
    ) -> Option<Warning> {
        let goal = &self.m.tasks[task];
        if goal.kind != SigKind::Goal || !self.feasible(after) {
            return None;
        }
        let cond = self.goals.get(task)?.as_ref()?;
        let at_start = truth::rewrite(cond, &|x| match &x.kind {
            EKind::Read { var, .. } if self.m.vars[*var].rigid.is_none() => Some(TExpr {
                kind: EKind::Const(self.m.vars[*var].default),
                ty: x.ty.clone(),
            }),
            _ => None,
        });
        if truth::value_of(self.m, &at_start) != Some(true) {
            return None;
        }
        let mi = &self.m.methods[k];
        let l = &self.lowered[k];
        let mparams: Vec<String> = mi.params.iter().map(|p| p.name.to_string()).collect();
        let locals: Vec<String> = l.locals.iter().map(|x| x.name.to_string()).collect();
        let show = |e: &TExpr| truth::show(self.m, &mparams, &locals, e);
        let (at, needs, what) = self.next_needs(k, next, after, &show)?;
        if matches!(l.blocks[at].term, Term::Done) {
            return None;
        }
        let blocked = needs.iter().all(|n| {
            let q = self.cur(after, n, &RefCell::new(Vec::new()));
            self.can_hold(after, &q, false) == Some(false)
        });
        if !blocked {
            return None;
        }
        let gparams: Vec<String> = goal.params.iter().map(|p| p.name.to_string()).collect();
        let text = truth::show(self.m, &gparams, &[], cond);
        let step = self.step_text(k, at, &show);
        Some(Warning {
            span: goal.pre.as_ref().map_or(goal.name.span(), |p| p.span()),
            item: "goal_whose_callers_need_its_opposite",
            note: format!("goal `{}` (`{text}`) holds in the declared start state, so `achieve` there does nothing, and where it holds `{step}`{}, the step after it in method `{}`, cannot go on: {what}; is the condition the opposite of what is meant?", goal.name, line_of(l.steps.get(&at).copied()), mi.name),
        })
    }

    /// The step right after the call whose next block is `next` in method `k` (through jumps),
    /// what it needs at `after` (one of them must hold) and that in words.
    fn next_needs(
        &self,
        k: usize,
        next: usize,
        after: &St,
        show: &dyn Fn(&TExpr) -> String,
    ) -> Option<(usize, Vec<TExpr>, String)> {
        let l = &self.lowered[k];
        let mut at = next;
        let mut seen = BTreeSet::new();
        while let Some(Term::Goto(n)) = l.blocks.get(at).map(|x| &x.term) {
            if !seen.insert(at) {
                return None;
            }
            at = *n;
        }
        let block = l.blocks.get(at).filter(|x| x.ops.is_empty())?;
        let used = RefCell::new(Vec::new());
        match &block.term {
            Term::Command { cmd, args, .. } => {
                let pre = self.models.get(*cmd)?.as_ref()?.pre.as_ref()?;
                let a2: Vec<TExpr> = args.iter().map(|a| self.cur(after, a, &used)).collect();
                let text = show(&with_args(pre, args));
                let name = &self.m.commands[*cmd].name;
                let what = format!("the model of `{name}` needs `{text}`");
                Some((at, vec![with_args(pre, &a2)], what))
            }
            Term::WaitUntil { cond, .. } => {
                let what = format!("it waits for `{}`, which no other stack can make hold there (what it reads is kept by a reservation), so it waits for ever", show(cond));
                Some((at, vec![cond.clone()], what))
            }
            Term::Done if self.ends_the_method(k, at) => {
                let mi = &self.m.methods[k];
                let goal = &self.m.tasks[mi.target];
                if goal.kind != SigKind::Goal {
                    return None;
                }
                let cond = truth::rename_params(self.goals.get(mi.target)?.as_ref()?, &mi.bound);
                let what = format!("goal `{}` needs `{}` at the end", goal.name, show(&cond));
                Some((at, vec![cond], what))
            }
            Term::Task { task, args, .. } => {
                let ns = self.needs.get(*task)?.as_ref()?;
                if ns.is_empty() {
                    return None;
                }
                let a2: Vec<TExpr> = args.iter().map(|a| self.cur(after, a, &used)).collect();
                let name = &self.m.tasks[*task].name;
                let what = format!("every method of `{name}` needs on entry what cannot hold then");
                Some((
                    at,
                    ns.iter().map(|n| with_args(&n.cond, &a2)).collect(),
                    what,
                ))
            }
            _ => None,
        }
    }

    /// Whether none of `needs` can hold at `st` of method `k` (a feasible state); for a wait
    /// (`waits`), once other stacks have run: a wait goes on when another stack changes what it
    /// reads, so only the cells a reservation protects keep their values.
    fn stopped(&self, k: usize, st: &St, needs: &[TExpr], waits: bool) -> bool {
        let kept;
        let st = if waits {
            kept = self.others_run(k, st, needs);
            &kept
        } else {
            st
        };
        self.feasible(st)
            && needs.iter().all(|n| {
                let q = self.cur(st, n, &RefCell::new(Vec::new()));
                self.can_hold(st, &q, false) == Some(false)
            })
    }

    /// `st` of method `k` once other stacks have run (see [`Exec::meanwhile`]), where the cells
    /// `tests` read keep what they hold at `st` if a reservation protects them.
    fn others_run(&self, k: usize, st: &St, tests: &[TExpr]) -> St {
        let mut s = st.clone();
        let used = RefCell::new(Vec::new());
        for t in tests {
            let mut found = Vec::new();
            reads_of(t, &mut found);
            for x in found {
                let EKind::Read { var, args } = &x.kind else {
                    continue;
                };
                let target = TExpr {
                    kind: EKind::Read {
                        var: *var,
                        args: args.iter().map(|a| self.cur(st, a, &used)).collect(),
                    },
                    ty: x.ty.clone(),
                };
                if self.m.vars[*var].rigid.is_some() || s.vals.contains_key(&key(&target)) {
                    continue;
                }
                let value = self.cur(st, &target, &used);
                let cell = Cell {
                    var: Some(*var),
                    target: target.clone(),
                    value,
                    from: From::Other,
                };
                s.vals.insert(key(&target), cell);
            }
        }
        self.meanwhile(k, &mut s);
        s
    }

    /// Whether block `at` of method `k`, a `Done`, ends the method (not a `concurrent!` branch).
    fn ends_the_method(&self, k: usize, at: usize) -> bool {
        let l = &self.lowered[k];
        !l.blocks.iter().any(|x| match &x.term {
            Term::Concurrent { branches, .. } => closure(l, branches).contains(&at),
            _ => false,
        })
    }

    /// Whether method `j` may be chosen at `st` for its task's arguments `args`: the part of its
    /// `pre:` in the task's parameters can hold there.
    fn can_start(&self, j: usize, st: &St, args: &[TExpr]) -> bool {
        let Some(pre) = &self.lowered[j].pre else {
            return true;
        };
        let mut c = Vec::new();
        conjuncts(pre, &mut c);
        let entry = c
            .into_iter()
            .filter_map(|e| in_task_params(&self.m.methods[j], e))
            .reduce(and);
        entry.is_none_or(|e| {
            let q = self.cur(st, &with_args(&e, args), &RefCell::new(Vec::new()));
            self.can_hold(st, &q, false) != Some(false)
        })
    }

    /// The warning at method `j`, which ends with `fact` (`said` in the caller's words) where
    /// the caller cannot go on (`tail`): at a command of it whose model's effects write nothing
    /// to what `fact` reads while its sibling methods' commands write it (a command copied from
    /// another, its effect forgotten), else at its `pre:` or the step that left the value, else
    /// at its name.
    fn stuck_warning(
        &self,
        j: usize,
        (fact, from): &(TExpr, From),
        said: &str,
        tail: &str,
    ) -> Warning {
        let mj = &self.m.methods[j];
        let lj = &self.lowered[j];
        let item = "method_after_which_its_caller_cannot_go_on";
        let mut vars = BTreeSet::new();
        reads(fact, &mut vars);
        let forgot = vars.iter().find_map(|v| {
            if self.steps_write(lj, *v) {
                return None;
            }
            let others: Vec<String> = (0..self.m.methods.len())
                .filter(|&s| s != j && self.m.methods[s].target == mj.target)
                .flat_map(|s| self.commands_writing(&self.lowered[s], *v))
                .collect();
            let cmd = lj.blocks.iter().rev().find_map(|x| match &x.term {
                Term::Command { cmd, .. }
                    if described(self.models, *cmd).is_some_and(|d| !d.effects.is_empty()) =>
                {
                    Some(*cmd)
                }
                _ => None,
            })?;
            (!others.is_empty()).then_some((cmd, *v, others))
        });
        if let Some((cmd, v, others)) = forgot {
            let c = &self.m.commands[cmd];
            let span = c
                .eff
                .as_ref()
                .and_then(|e| e.first())
                .map_or(c.name.span(), |s| s.span());
            return Warning {
                span,
                item,
                note: format!("the effects of `{}` write nothing to `{}`, which the other methods of `{}` set with their commands (`{}`), so method `{}` ends with {said}, and {tail}: do `{}`'s effects miss an assignment (a command copied from another)?", c.name, self.m.vars[v].name, self.m.tasks[mj.target].name, others.join("`, `"), mj.name, c.name),
            };
        }
        match from {
            From::Pre => Warning {
                span: mj.pre.as_ref().map_or(mj.name.span(), |p| p.span()),
                item,
                note: format!("this `pre:` chooses method `{}` where {said}, and the method ends with it still so: {tail}; is the test the opposite of what was meant?", mj.name),
            },
            From::Step(s) => Warning {
                span: lj.steps.get(s).copied().unwrap_or(mj.name.span()),
                item,
                note: format!("this step leaves {said} at the end of method `{}`, and {tail}; is another value meant here?", mj.name),
            },
            From::Other => Warning {
                span: mj.name.span(),
                item,
                note: format!("method `{}` ends with {said}, and {tail}", mj.name),
            },
        }
    }

    /// Whether a step of body `l` may write variable `var`: an assignment, a command's model,
    /// a subtask (or a command without a model, `suspend`: anything).
    fn steps_write(&self, l: &Lowered, var: usize) -> bool {
        l.blocks.iter().any(|x| match &x.term {
            Term::Assign { var: v, .. } => *v == var,
            Term::Command { cmd, .. } => described(self.models, *cmd)
                .is_none_or(|d| d.effects.iter().any(|e| e.0 == var) || d.senses.contains(&var)),
            Term::Task { task, .. } => self.writes[*task].as_ref().is_none_or(|w| w.contains(&var)),
            Term::Suspend { .. } | Term::Concurrent { .. } => true,
            _ => false,
        })
    }

    /// The commands of body `l` whose model's effects write `var`, by name.
    fn commands_writing(&self, l: &Lowered, var: usize) -> Vec<String> {
        l.blocks
            .iter()
            .filter_map(|x| match &x.term {
                Term::Command { cmd, .. }
                    if described(self.models, *cmd)
                        .is_some_and(|d| d.effects.iter().any(|e| e.0 == var)) =>
                {
                    Some(self.m.commands[*cmd].name.to_string())
                }
                _ => None,
            })
            .collect()
    }

    /// Whether a test or step after step `s` of method `k`, other than the command in block
    /// `b`, may read variable `var`: a command's model, a condition, a wait, a subtask, the goal.
    fn read_later(&self, k: usize, s: usize, b: usize, var: usize) -> bool {
        let l = &self.lowered[k];
        let mi = &self.m.methods[k];
        let reads_var = |e: &TExpr| {
            let mut v = BTreeSet::new();
            reads(e, &mut v);
            v.contains(&var)
        };
        let goal = self.m.tasks[mi.target].kind == SigKind::Goal
            && self
                .goals
                .get(mi.target)
                .and_then(|g| g.as_ref())
                .is_some_and(reads_var);
        goal || closure(l, &next_blocks(&l.blocks[s].term))
            .into_iter()
            .any(|x| {
                x != b
                    && match &l.blocks[x].term {
                        Term::Command { cmd, .. } => described(self.models, *cmd)
                            .is_none_or(|md| md.pre.as_ref().is_some_and(reads_var)),
                        Term::Task { .. } | Term::Concurrent { .. } | Term::Suspend { .. } => true,
                        Term::If { cond, .. }
                        | Term::IfExists { cond, .. }
                        | Term::WaitUntil { cond, .. } => reads_var(cond),
                        Term::Assign { value, args, .. } => {
                            reads_var(value) || args.iter().any(reads_var)
                        }
                        Term::Goto(_) | Term::Fail | Term::Done => false,
                    }
            })
    }

    /// Whether no step on any way to the ends changed what `cond` (of variables `vars`) reads.
    fn untouched(&self, ends: &[St], cond: &TExpr, vars: &BTreeSet<usize>) -> bool {
        ends.iter().all(|st| {
            let used = RefCell::new(Vec::new());
            self.cur(st, cond, &used);
            used.into_inner().is_empty()
                && st.all_gen.is_none()
                && vars.iter().all(|v| !st.var_gen.contains_key(v))
        })
    }

    /// The finding at a method for a goal that cannot end with the goal holding.
    fn goal_warning(&self, k: usize, ends: &[St]) -> Option<Warning> {
        let mi = &self.m.methods[k];
        let l = &self.lowered[k];
        let goal = &self.m.tasks[mi.target];
        let cond = self.goals.get(mi.target)?.as_ref()?;
        let mut goal_vars = BTreeSet::new();
        reads(cond, &mut goal_vars);
        let mparams: Vec<String> = mi.params.iter().map(|p| p.name.to_string()).collect();
        let locals: Vec<String> = l.locals.iter().map(|x| x.name.to_string()).collect();
        let show = |e: &TExpr| truth::show(self.m, &mparams, &locals, e);
        let renamed = truth::rename_params(cond, &mi.bound);
        let cond_text = show(&renamed);
        // What the goal reads at the end, where a step set it.
        let st = &ends[0];
        let used = RefCell::new(Vec::new());
        self.cur(st, &renamed, &used);
        let mut held: Vec<String> = used
            .into_inner()
            .iter()
            .filter_map(|ck| st.vals.get(ck))
            .filter(|c| !Self::is_fresh(&c.value))
            .map(|c| format!("`{}` is `{}`", show(&c.target), show(&c.value)))
            .collect();
        held.dedup();
        let there = if held.is_empty() {
            String::new()
        } else {
            format!(" (there {})", held.join(", "))
        };
        let consequence = "in the models every way to its end fails with `GoalNotReached`, so a planner finds no plan through its end (the method can succeed only where the goal comes to hold before it ends)";
        // Nothing the goal reads changed on any way to the end: the goal stays as it was, false.
        if self.untouched(ends, &renamed, &goal_vars) {
            let read: Vec<String> = goal_vars
                .iter()
                .map(|v| format!("`{}`", self.m.vars[*v].name))
                .collect();
            let advice = self.quiet_advice(&goal_vars, ends);
            return Some(Warning {
                span: mi.name.span(),
                item: "goal_method_that_cannot_end_with_its_goal",
                note: format!("method `{}` for goal `{}` changes nothing the goal reads ({}) in the models{advice}, so the goal stays false to its end (a goal is refined only while it does not hold): {consequence}; give it the steps that make `{cond_text}` hold", mi.name, goal.name, read.join(", ")),
            });
        }
        let last = ends
            .iter()
            .map(|s| s.last)
            .reduce(|a, b| if a == b { a } else { None })?;
        let last_cmd = last.and_then(|b| match &l.blocks[b].term {
            Term::Command { cmd, .. } => Some(*cmd),
            _ => None,
        });
        if let Some(cmd) = last_cmd {
            let c = &self.m.commands[cmd];
            let model = self.models.get(cmd)?.as_ref()?;
            let writes_goal = model.effects.iter().any(|(v, _, _)| goal_vars.contains(v));
            if !writes_goal {
                let span = c
                    .eff
                    .as_ref()
                    .and_then(|e| e.first())
                    .map_or(c.name.span(), |s| s.span());
                let read: Vec<String> = goal_vars
                    .iter()
                    .map(|v| format!("`{}`", self.m.vars[*v].name))
                    .collect();
                return Some(Warning {
                    span,
                    item: "goal_method_that_cannot_end_with_its_goal",
                    note: format!("method `{}` for goal `{}` ends with `{}`, whose effects write nothing the goal reads ({}), and `{cond_text}` cannot hold at the end{there}: {consequence}; do `{}`'s effects miss an assignment?", mi.name, goal.name, c.name, read.join(", "), c.name),
                });
            }
        }
        let span = goal.pre.as_ref().map_or(goal.name.span(), |p| p.span());
        Some(Warning {
            span,
            item: "goal_method_that_cannot_end_with_its_goal",
            note: format!("goal `{}` cannot hold at the end of its method `{}`: `{cond_text}` is false whatever the state there{there}; {consequence}; is the condition the opposite of what the method does?", goal.name, mi.name),
        })
    }
}

/// ` on line N` for the statement at `span`, inside a macro expansion; nothing outside one.
fn line_of(span: Option<proc_macro2::Span>) -> String {
    span.and_then(crate::suggest::line)
        .map_or(String::new(), |n| format!(" on line {n}"))
}

fn args_text(args: &[TExpr], show: &dyn Fn(&TExpr) -> String) -> String {
    args.iter().map(show).collect::<Vec<_>>().join(", ")
}

/// Whether `e` reads a local.
fn has_local(e: &TExpr) -> bool {
    let found = std::cell::Cell::new(false);
    truth::rewrite(e, &|x| {
        if matches!(x.kind, EKind::Local(_)) {
            found.set(true);
        }
        None
    });
    found.get()
}

/// The range of local `k` as `cond` reads it.
fn cond_local_ty(cond: &TExpr, k: usize) -> Option<Ty> {
    let found = RefCell::new(None);
    truth::rewrite(cond, &|x| {
        if matches!(x.kind, EKind::Local(j) if j == k) {
            *found.borrow_mut() = Some(x.ty.clone());
        }
        None
    });
    found.into_inner()
}

/// The top-level conjuncts of `e`.
fn conjuncts<'e>(e: &'e TExpr, out: &mut Vec<&'e TExpr>) {
    match &e.kind {
        EKind::And(a, b) => {
            conjuncts(a, out);
            conjuncts(b, out);
        }
        _ => out.push(e),
    }
}

/// The state variables `e` reads.
fn reads(e: &TExpr, out: &mut BTreeSet<usize>) {
    let found = RefCell::new(BTreeSet::new());
    truth::rewrite(e, &|x| {
        if let EKind::Read { var, .. } = x.kind {
            found.borrow_mut().insert(var);
        }
        None
    });
    out.extend(found.into_inner());
}

/// The reads of state variables in `e`, outermost first.
pub(super) fn reads_of(e: &TExpr, out: &mut Vec<TExpr>) {
    let found = RefCell::new(Vec::new());
    truth::rewrite(e, &|x| {
        if matches!(x.kind, EKind::Read { .. }) {
            found.borrow_mut().push(x.clone());
        }
        None
    });
    out.extend(found.into_inner());
}

/// The blocks in reverse postorder from the entry.
fn rpo(l: &Lowered) -> Vec<usize> {
    let n = l.blocks.len();
    let mut seen = vec![false; n];
    let mut post = Vec::new();
    let mut stack = vec![(0usize, 0usize)];
    seen[0] = true;
    while let Some((b, i)) = stack.pop() {
        let succ = next_blocks(&l.blocks[b].term);
        if let Some(&s) = succ.get(i) {
            stack.push((b, i + 1));
            if s < n && !seen[s] {
                seen[s] = true;
                stack.push((s, 0));
            }
        } else {
            post.push(b);
        }
    }
    post.reverse();
    post
}

/// The blocks a block goes on to, as this run follows them: a `concurrent!`'s branches are not
/// followed (their steps make everything unknown at its join).
fn next_blocks(t: &Term) -> Vec<usize> {
    match t {
        Term::Concurrent { next, .. } => vec![*next],
        Term::Goto(n) => vec![*n],
        Term::If { then, els, .. } | Term::IfExists { then, els, .. } => vec![*then, *els],
        Term::Assign { next, .. }
        | Term::Command { next, .. }
        | Term::Task { next, .. }
        | Term::Suspend { next }
        | Term::WaitUntil { next, .. } => vec![*next],
        Term::Fail | Term::Done => Vec::new(),
    }
}

/// What a loop's or a `concurrent!`'s steps may change: state variables, and locals with
/// their types.
type LoopWrites = (BTreeSet<usize>, BTreeMap<usize, Ty>);

/// The blocks reachable from `start` (themselves included) in the body's main flow.
fn closure(l: &Lowered, start: &[usize]) -> BTreeSet<usize> {
    let n = l.blocks.len();
    let mut seen = BTreeSet::new();
    let mut todo: Vec<usize> = start.to_vec();
    while let Some(x) = todo.pop() {
        if x < n && seen.insert(x) {
            todo.extend(next_blocks(&l.blocks[x].term));
        }
    }
    seen
}

/// The blocks that are on a cycle: a loop's way round comes back to them.
fn loop_heads(l: &Lowered) -> Vec<bool> {
    let n = l.blocks.len();
    (0..n)
        .map(|b| {
            let mut seen = vec![false; n];
            let mut todo = next_blocks(&l.blocks[b].term);
            while let Some(x) = todo.pop() {
                if x == b {
                    return true;
                }
                if x < n && !std::mem::replace(&mut seen[x], true) {
                    todo.extend(next_blocks(&l.blocks[x].term));
                }
            }
            false
        })
        .collect()
}

/// The model of command `cmd`, which says all it changes: its effects and what it senses (a
/// model of a `pre:` alone changes nothing); without one, the command may change anything.
fn described(models: &[Option<LoweredModel>], cmd: usize) -> Option<&LoweredModel> {
    models.get(cmd)?.as_ref()
}

/// A fixed point over the calls: runs `round` on `v` (a round may read what it has already
/// changed) until a round leaves `v` the same by `same`, or `cap` rounds have run; whether it
/// settled. Every computation by task here is one (what tasks write, which way they move
/// integers, whether they wait, held parameters, end summaries, entry needs; and `holds`').
pub(super) fn fixed_point<T: Clone>(
    v: &mut T,
    cap: usize,
    same: impl Fn(&T, &T) -> bool,
    mut round: impl FnMut(&mut T),
) -> bool {
    for _ in 0..cap {
        let before = v.clone();
        round(v);
        if same(v, &before) {
            return true;
        }
    }
    false
}

/// What each task's methods can change, through every task they refine.
/// A fixed point over the call graph: a task refined by its own methods (`goto` calling `goto`)
/// grows until nothing more is added.
fn task_writes(m: &Model, lowered: &[Lowered], models: &[Option<LoweredModel>]) -> Vec<Writes> {
    let mut w: Vec<Writes> = vec![Some(BTreeSet::new()); m.tasks.len()];
    // The lattice is finite and each round only climbs it: no cap needed.
    fixed_point(
        &mut w,
        usize::MAX,
        |a, b| a == b,
        |w| {
            for (mi, l) in m.methods.iter().zip(lowered) {
                let mut mine: Writes = w[mi.target].clone();
                for b in &l.blocks {
                    let add: Writes = match &b.term {
                        Term::Assign { var, .. } => Some([*var].into()),
                        Term::Command { cmd, .. } => described(models, *cmd).map(|md| {
                            let eff = md.effects.iter().map(|e| e.0);
                            eff.chain(md.senses.iter().copied()).collect()
                        }),
                        Term::Task { task, .. } => w[*task].clone(),
                        Term::Suspend { .. } => None,
                        _ => Some(BTreeSet::new()),
                    };
                    mine = match (mine, add) {
                        (Some(mut a), Some(b)) => {
                            a.extend(b);
                            Some(a)
                        }
                        _ => None,
                    };
                }
                w[mi.target] = mine;
            }
        },
    );
    w
}

/// Which way the writes of a step move an integer variable's cells: each write keeps the
/// cell (`= x`), lowers it (`= x - d`, `d >= 0`), raises it, or sets it to anything else.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Dir {
    Keep,
    Down,
    Up,
    Any,
}

impl Dir {
    fn join(self, o: Dir) -> Dir {
        match (self, o) {
            (a, b) if a == b => a,
            (Dir::Keep, x) | (x, Dir::Keep) => x,
            _ => Dir::Any,
        }
    }
}

/// By variable: which way some writes move it (a variable not named is not written).
type Dirs = BTreeMap<usize, Dir>;

fn add_dir(d: &mut Dirs, var: usize, dir: Dir) {
    let e = d.entry(var).or_insert(Dir::Keep);
    *e = e.join(dir);
}

/// Which way writing `value` to `var(args)` moves the cell.
fn write_dir(var: usize, args: &[TExpr], value: &TExpr) -> Dir {
    let same = |x: &TExpr| match &x.kind {
        EKind::Read { var: v, args: a } => {
            *v == var && a.len() == args.len() && a.iter().zip(args).all(|(p, q)| key(p) == key(q))
        }
        _ => false,
    };
    if same(value) {
        return Dir::Keep;
    }
    let EKind::Arith { op, a, b } = &value.kind else {
        return Dir::Any;
    };
    if !same(a) {
        return Dir::Any;
    }
    let Some((lo, hi)) = intervals::bounds(b, &[]) else {
        return Dir::Any;
    };
    match op {
        ArithOp::Sub if lo >= 0 => Dir::Down,
        ArithOp::Sub if hi <= 0 => Dir::Up,
        ArithOp::Add if lo >= 0 => Dir::Up,
        ArithOp::Add if hi <= 0 => Dir::Down,
        _ => Dir::Any,
    }
}

/// Which way the steps of `blocks` of `l` move each integer variable, the subtasks' by
/// `tasks`; `None` where a step may change anything.
fn dirs_of(
    models: &[Option<LoweredModel>],
    tasks: &[Option<Dirs>],
    l: &Lowered,
    blocks: &BTreeSet<usize>,
) -> Option<Dirs> {
    let mut d = Dirs::new();
    for &b in blocks {
        match &l.blocks.get(b)?.term {
            Term::Assign {
                var, args, value, ..
            } => add_dir(&mut d, *var, write_dir(*var, args, value)),
            Term::Command { cmd, .. } => {
                let md = described(models, *cmd)?;
                for (var, args, value) in &md.effects {
                    add_dir(&mut d, *var, write_dir(*var, args, value));
                }
                for v in &md.senses {
                    add_dir(&mut d, *v, Dir::Any);
                }
            }
            Term::Task { task, .. } => {
                for (v, x) in tasks.get(*task)?.as_ref()? {
                    add_dir(&mut d, *v, *x);
                }
            }
            Term::WaitUntil { cond, .. } => {
                let mut vars = BTreeSet::new();
                reads(cond, &mut vars);
                for v in vars {
                    add_dir(&mut d, v, Dir::Any);
                }
            }
            Term::Suspend { .. } => return None,
            Term::Concurrent { branches, .. } => {
                for (v, x) in dirs_of(models, tasks, l, &closure(l, branches))? {
                    add_dir(&mut d, v, x);
                }
            }
            _ => {}
        }
    }
    Some(d)
}

/// Which way each task's methods move each variable, through every task they refine (a
/// fixed point over the calls: the lattice is finite and each round only climbs it).
fn task_dirs(m: &Model, lowered: &[Lowered], models: &[Option<LoweredModel>]) -> Vec<Option<Dirs>> {
    let mut out: Vec<Option<Dirs>> = vec![Some(Dirs::new()); m.tasks.len()];
    fixed_point(
        &mut out,
        usize::MAX,
        |a, b| a == b,
        |out| {
            for (mi, l) in m.methods.iter().zip(lowered) {
                let all: BTreeSet<usize> = (0..l.blocks.len()).collect();
                let mine = match (out[mi.target].clone(), dirs_of(models, out, l, &all)) {
                    (Some(mut a), Some(b)) => {
                        for (v, x) in b {
                            add_dir(&mut a, v, x);
                        }
                        Some(a)
                    }
                    _ => None,
                };
                out[mi.target] = mine;
            }
        },
    );
    out
}

/// What other stacks may change while a stack waits, and of it what a reservation does not
/// protect (`None`: anything). Other stacks change what any step of any method may change
/// (`writes`, by task). A reservation protects a cell keyed by the reserved object from every
/// stack whose methods take that object, so not a variable the platform reports (a command's
/// `senses:`), nor one written by a method for an event or an `#[external]` task that reserves
/// nothing (what arrives from outside binds no reservation).
fn others(
    m: &Model,
    lowered: &[Lowered],
    models: &[Option<LoweredModel>],
    writes: &[Writes],
) -> (Writes, Writes) {
    let mut all = BTreeSet::new();
    let mut unguarded = BTreeSet::new();
    for md in models.iter().flatten() {
        unguarded.extend(md.senses.iter().copied());
    }
    for w in writes {
        all.extend(
            w.as_ref()
                .map_or_else(|| (0..m.vars.len()).collect(), Clone::clone),
        );
    }
    if writes.iter().any(Option::is_none) {
        return (None, None);
    }
    for (mi, l) in m.methods.iter().zip(lowered) {
        let t = &m.tasks[mi.target];
        if !(t.kind == SigKind::Event || t.external) || !mi.reserves.is_empty() {
            continue;
        }
        for b in &l.blocks {
            match &b.term {
                Term::Assign { var, .. } => {
                    unguarded.insert(*var);
                }
                Term::Command { cmd, .. } => match described(models, *cmd) {
                    Some(md) => unguarded.extend(md.effects.iter().map(|e| e.0)),
                    None => return (Some(all), None),
                },
                Term::Task { task, .. } => match &writes[*task] {
                    Some(w) => unguarded.extend(w.iter().copied()),
                    None => return (Some(all), None),
                },
                _ => {}
            }
        }
    }
    all.extend(unguarded.iter().copied());
    (Some(all), Some(unguarded))
}

/// By task: whether its methods may wait (`wait_until`, `suspend`), through every task they
/// refine (a fixed point over the calls).
fn task_waits(m: &Model, lowered: &[Lowered]) -> Vec<bool> {
    let mut out = vec![false; m.tasks.len()];
    fixed_point(
        &mut out,
        usize::MAX,
        |a, b| a == b,
        |out| {
            for (mi, l) in m.methods.iter().zip(lowered) {
                let waits = l.blocks.iter().any(|b| match &b.term {
                    Term::WaitUntil { .. } | Term::Suspend { .. } => true,
                    Term::Task { task, .. } => out[*task],
                    _ => false,
                });
                out[mi.target] |= waits;
            }
        },
    );
    out
}

/// By task and parameter: whether the parameter is *held at every call*: the task is called
/// somewhere, arrives neither from the wire (`#[external]`) nor as an event, and every call
/// passes there an object the calling method reserves, or a parameter of the caller's task
/// that is itself held at every call (a greatest fixed point over the calls). A helper task's
/// method that reserves nothing then still knows that no other stack changes the cells keyed
/// by such a parameter while it waits: only a method holding the object could.
fn held_params(m: &Model, lowered: &[Lowered]) -> Vec<Vec<bool>> {
    let mut called = vec![false; m.tasks.len()];
    for l in lowered {
        for b in &l.blocks {
            if let Term::Task { task, .. } = &b.term {
                called[*task] = true;
            }
        }
    }
    let mut held: Vec<Vec<bool>> = m
        .tasks
        .iter()
        .zip(&called)
        .map(|(t, c)| vec![*c && !t.external && t.kind != SigKind::Event; t.params.len()])
        .collect();
    fixed_point(
        &mut held,
        usize::MAX,
        |a, b| a == b,
        |held| {
            for (mi, l) in m.methods.iter().zip(lowered) {
                let passes = |a: &TExpr, held: &[Vec<bool>]| match a.kind {
                    EKind::Param(p) => {
                        mi.reserves.contains(&Reserve::Param(p))
                            || mi
                                .bound
                                .iter()
                                .zip(&held[mi.target])
                                .any(|(b, h)| *b == p && *h)
                    }
                    EKind::Const(crate::analyse::Const::Obj(id)) => {
                        mi.reserves.contains(&Reserve::Object(id))
                    }
                    _ => false,
                };
                for b in &l.blocks {
                    let Term::Task { task, args, .. } = &b.term else {
                        continue;
                    };
                    for (i, a) in args.iter().enumerate() {
                        if held[*task].get(i).copied().unwrap_or(false) && !passes(a, held) {
                            held[*task][i] = false;
                        }
                    }
                }
            }
        },
    );
    held
}

/// What one method needs on entry, in its task's parameters: its `pre:` and its first step's
/// need, where they read only the task's parameters.
#[derive(Clone)]
struct Need {
    method: usize,
    cond: TExpr,
    /// Where it comes from, for the note: "its `pre:`", "the model of `grasp`".
    why: String,
}

/// Rounds of [`entry_needs`] through subtasks that come first.
const NEED_ROUNDS: usize = 4;

/// By task: what each of its methods needs of the state before it writes any (`None`: not
/// known for some method, or a goal): the conjuncts of its `pre:` and of its first step's need
/// (a command's model `pre:`, or a subtask's needs, one of which must hold), kept where they
/// read only parameters the task binds. A fixed point over the calls, from "needs nothing".
fn entry_needs(
    m: &Model,
    lowered: &[Lowered],
    models: &[Option<LoweredModel>],
) -> Vec<Option<Vec<Need>>> {
    let mut out: Vec<Option<Vec<Need>>> = vec![None; m.tasks.len()];
    let same = |a: &Vec<Option<Vec<Need>>>, b: &Vec<Option<Vec<Need>>>| {
        let keys = |v: &Vec<Option<Vec<Need>>>| -> Vec<Option<Vec<(usize, String)>>> {
            v.iter()
                .map(|t| {
                    t.as_ref()
                        .map(|ns| ns.iter().map(|n| (n.method, key(&n.cond))).collect())
                })
                .collect()
        };
        keys(a) == keys(b)
    };
    // Past the cap (a task whose first step refines it again unfolds for ever), the last
    // round's needs: each round's are needed, one unfolding deeper.
    fixed_point(&mut out, NEED_ROUNDS, same, |out| {
        let mut next: Vec<Option<Vec<Need>>> = (0..m.tasks.len())
            .map(|t| (m.tasks[t].kind != SigKind::Goal).then(Vec::new))
            .collect();
        let mut any = vec![false; m.tasks.len()];
        for (k, (mi, l)) in m.methods.iter().zip(lowered).enumerate() {
            let t = mi.target;
            any[t] = true;
            if next[t].is_none() {
                continue;
            }
            match method_need(m, (k, l), models, out) {
                Some(n) => next[t].get_or_insert_with(Vec::new).push(n),
                // This method needs nothing known: the task's need is not judged.
                None => next[t] = None,
            }
        }
        for (t, a) in any.iter().enumerate() {
            if !a {
                next[t] = None;
            }
        }
        *out = next;
    });
    out
}

/// `e`, in method `mi`'s parameters, in its task's (`None`: it reads another, or a local).
fn in_task_params(mi: &crate::analyse::MethodInfo, e: &TExpr) -> Option<TExpr> {
    let ok = std::cell::Cell::new(true);
    let r = truth::rewrite(e, &|x| match x.kind {
        EKind::Param(j) => match mi.bound.iter().position(|b| *b == j) {
            Some(i) => Some(TExpr {
                kind: EKind::Param(i),
                ty: x.ty.clone(),
            }),
            None => {
                ok.set(false);
                None
            }
        },
        EKind::Bound(_) => {
            ok.set(false);
            None
        }
        _ => None,
    });
    ok.get().then_some(r)
}

/// What method `k` (body `l`) needs on entry, the subtasks read with `subs` (`None`: nothing
/// known).
fn method_need(
    m: &Model,
    (k, l): (usize, &Lowered),
    models: &[Option<LoweredModel>],
    subs: &[Option<Vec<Need>>],
) -> Option<Need> {
    let mi = &m.methods[k];
    let to_task = |e: &TExpr| in_task_params(mi, e);
    let mut parts: Vec<(TExpr, String)> = Vec::new();
    let mut whys: Vec<String> = Vec::new();
    if let Some(pre) = &l.pre {
        let mut c = Vec::new();
        conjuncts(pre, &mut c);
        let kept: Vec<TExpr> = c.into_iter().filter_map(to_task).collect();
        if !kept.is_empty() {
            whys.push("its `pre:`".to_string());
        }
        parts.extend(kept.into_iter().map(|e| (e, String::new())));
    }
    // The first step, through jumps; a block that binds locals first is left alone.
    let mut at = 0;
    let mut seen = BTreeSet::new();
    while let Term::Goto(n) = l.blocks.get(at).map(|x| &x.term).unwrap_or(&Term::Done) {
        if !seen.insert(at) {
            break;
        }
        at = *n;
    }
    match l.blocks.get(at).map(|x| &x.term) {
        Some(Term::Command { cmd, args, .. }) if l.blocks[at].ops.is_empty() => {
            if let Some(pre) = models.get(*cmd).and_then(|x| x.as_ref()?.pre.as_ref()) {
                let mut c = Vec::new();
                let p = with_args(pre, args);
                conjuncts(&p, &mut c);
                let kept: Vec<TExpr> = c.into_iter().filter_map(to_task).collect();
                if !kept.is_empty() {
                    whys.push(format!(
                        "the model of `{}`, its first step",
                        m.commands[*cmd].name
                    ));
                }
                parts.extend(kept.into_iter().map(|e| (e, String::new())));
            }
        }
        Some(Term::Task { task, args, .. }) if l.blocks[at].ops.is_empty() => {
            if let Some(Some(sub)) = subs.get(*task) {
                if !sub.is_empty() {
                    let either =
                        sub.iter()
                            .map(|n| with_args(&n.cond, args))
                            .reduce(|a, b| TExpr {
                                kind: EKind::Or(Box::new(a), Box::new(b)),
                                ty: Ty::Bool,
                            });
                    if let Some(e) = either.as_ref().and_then(to_task) {
                        whys.push(format!(
                            "what every method of `{}`, its first step, needs",
                            m.tasks[*task].name
                        ));
                        parts.push((e, String::new()));
                    }
                }
            }
        }
        _ => {}
    }
    if parts.is_empty() {
        return None;
    }
    let cond = parts
        .into_iter()
        .map(|(e, _)| e)
        .reduce(and)
        .unwrap_or_else(|| truth_const(true));
    Some(Need {
        method: k,
        cond,
        why: whys.join(" and "),
    })
}

/// By task: (target, value) in the task's parameters that every method ends with.
type Summaries = Vec<Vec<(TExpr, TExpr)>>;

/// Rounds of [`end_summaries`] before the summaries are taken as unknown.
const SUMMARY_ROUNDS: usize = 16;

/// Whether method body `l` refines a task anywhere.
fn refines_a_task(l: &Lowered) -> bool {
    l.blocks.iter().any(|b| matches!(b.term, Term::Task { .. }))
}

/// What each task's methods all end with (only those that refine no task when `base_only`),
/// in the task's parameters, the subtasks of a body read with `exec`'s summaries.
fn end_summaries(exec: &Exec<'_>, base_only: bool) -> Summaries {
    let m = exec.m;
    let mut summaries = vec![None::<Vec<(String, TExpr, TExpr)>>; m.tasks.len()];
    let mut ended = vec![true; m.tasks.len()];
    for (k, mi) in m.methods.iter().enumerate() {
        if m.tasks[mi.target].kind == SigKind::Goal {
            continue;
        }
        if base_only && refines_a_task(&exec.lowered[k]) {
            continue;
        }
        let run = exec.run(k, false);
        let to_task = |e: &TExpr| -> Option<TExpr> {
            let ok = RefCell::new(true);
            let r = truth::rewrite(e, &|x| match x.kind {
                EKind::Param(j) => match mi.bound.iter().position(|b| *b == j) {
                    Some(i) => Some(TExpr {
                        kind: EKind::Param(i),
                        ty: x.ty.clone(),
                    }),
                    None => {
                        *ok.borrow_mut() = false;
                        None
                    }
                },
                _ => None,
            });
            ok.into_inner().then_some(r)
        };
        if run.ends.is_empty() {
            continue;
        }
        for st in &run.ends {
            let here: Vec<(String, TExpr, TExpr)> = st
                .vals
                .values()
                .filter(|c| c.var.is_some() && plain(&c.value))
                .filter(|c| matches!(&c.target.kind, EKind::Read { args, .. } if args.iter().all(plain)))
                .filter_map(|c| {
                    let t = to_task(&c.target)?;
                    let v = to_task(&c.value)?;
                    Some((key(&t), t, v))
                })
                .collect();
            let t = mi.target;
            summaries[t] = Some(match summaries[t].take() {
                None if ended[t] => here,
                None => Vec::new(),
                Some(prev) => prev
                    .into_iter()
                    .filter(|(k, _, v)| here.iter().any(|(k2, _, v2)| k == k2 && key(v) == key(v2)))
                    .collect(),
            });
        }
        ended[mi.target] = false;
    }
    // A task some method of which never ends keeps no summary from the others alone: it is
    // the methods that do end that say what holds after it.
    summaries
        .into_iter()
        .map(|s| {
            s.unwrap_or_default()
                .into_iter()
                .map(|(_, t, v)| (t, v))
                .collect()
        })
        .collect()
}

/// Findings of following every method over the commands' models (see the module's docs).
pub fn symbolic(
    m: &Model,
    lowered: &[Lowered],
    goals: &[Option<TExpr>],
    models: &[Option<LoweredModel>],
) -> Vec<Warning> {
    if lowered.len() != m.methods.len() {
        return Vec::new();
    }
    let (last, last_step) = super::last_step::last_steps(m, lowered, goals, models);
    let mut exec = Exec {
        m,
        lowered,
        models,
        goals,
        writes: task_writes(m, lowered, models),
        quiet: senses::quiet_reached(m, lowered, models),
        summaries: vec![Vec::new(); m.tasks.len()],
        dirs: task_dirs(m, lowered, models),
        others: (None, None),
        waits: task_waits(m, lowered),
        held: held_params(m, lowered),
        needs: Vec::new(),
        ends: Vec::new(),
        stuck_calls: RefCell::new(BTreeMap::new()),
        stuck_goals: RefCell::new(BTreeMap::new()),
        fresh: RefCell::new(BTreeMap::new()),
        gens: std::cell::Cell::new(0),
        last_step,
    };
    // What each task's methods all end with, in the task's parameters: a greatest fixed point,
    // so a method that ends with its own task again (`goto` ending with `goto(r, p)`) keeps
    // what the others end with. The first round takes only the methods that refine no task;
    // each round after takes every method, the subtasks read with the round before's
    // summaries, and can only drop what it cannot show again (true of every refinement that
    // ends, by induction on its depth). Rounds are few; past the cap, nothing is assumed.
    exec.others = others(m, lowered, models, &exec.writes);
    let mut summaries = end_summaries(&exec, true);
    let same = |a: &Summaries, b: &Summaries| {
        a.len() == b.len()
            && a.iter().zip(b).all(|(a, b)| {
                a.len() == b.len()
                    && a.iter()
                        .zip(b)
                        .all(|(x, y)| key(&x.0) == key(&y.0) && key(&x.1) == key(&y.1))
            })
    };
    let settled = fixed_point(&mut summaries, SUMMARY_ROUNDS, same, |s| {
        exec.summaries = std::mem::take(s);
        *s = end_summaries(&exec, false);
    });
    exec.summaries = if settled {
        summaries
    } else {
        vec![Vec::new(); m.tasks.len()]
    };
    exec.needs = entry_needs(m, lowered, models);
    exec.ends = (0..m.methods.len())
        .map(|k| exec.run(k, false).ends)
        .collect();
    let mut out = last;
    for k in 0..m.methods.len() {
        out.extend(exec.run(k, true).warnings);
    }
    out.extend(unreachable_goals(&exec));
    // A declaration's finding once, whatever the number of callers that lead to it.
    let mut seen = BTreeSet::new();
    out.retain(|w| seen.insert((w.item, format!("{:?}", w.span), w.note.clone())));
    out
}

/// Goals no method of which can end with the goal holding, where some method ends after a
/// call each of whose called methods leaves the goal false (see [`Exec::after_call`]; a
/// method whose own ends say so is warned at by [`Exec::goal_warning`]).
fn unreachable_goals(exec: &Exec<'_>) -> Vec<Warning> {
    let m = exec.m;
    let stuck = exec.stuck_goals.borrow();
    let mut out = Vec::new();
    for (t, goal) in m.tasks.iter().enumerate() {
        let methods: Vec<usize> = (0..m.methods.len())
            .filter(|&k| m.methods[k].target == t)
            .collect();
        if goal.kind != SigKind::Goal || methods.is_empty() {
            continue;
        }
        if !methods.iter().all(|k| stuck.contains_key(k)) {
            continue;
        }
        let notes: Vec<String> = methods
            .iter()
            .filter_map(|k| stuck.get(k).cloned().flatten())
            .collect();
        if notes.is_empty() {
            continue;
        }
        let Some(Some(cond)) = exec.goals.get(t) else {
            continue;
        };
        let gparams: Vec<String> = goal.params.iter().map(|p| p.name.to_string()).collect();
        let text = truth::show(m, &gparams, &[], cond);
        out.push(Warning {
            span: goal.pre.as_ref().map_or(goal.name.span(), |p| p.span()),
            item: "goal_that_nothing_can_make_hold",
            note: format!("no method of goal `{}` can end with `{text}` holding in the models: {}; `achieve` then fails with `GoalNotReached` wherever the goal does not hold already: is the condition the opposite of what its methods do?", goal.name, notes.join("; ")),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    /// The items of the warnings `symbolic` gives for `methods` and `models` over a shelf domain.
    fn findings(
        models: proc_macro2::TokenStream,
        methods: proc_macro2::TokenStream,
    ) -> Vec<String> {
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1, r2 };
                type Shelf = { s1 };
                type Place = { home, aisle, packing };
                at(r: Robot) -> Place = home;
                shelf(s: Shelf) -> Place | Robot = aisle;
                load(r: Robot) -> Shelf | nil = nil;
                open() -> bool = false;
                battery(r: Robot) -> u8 in 0..=100 = 100;
            }
            action! {
                drive(r: Robot, p: Place) pre: at(r) != p eff { at(r) = p; }
                lift(r: Robot, s: Shelf, p: Place)
                pre: at(r) == p && shelf(s) == p && load(r) == nil
                eff { load(r) = s; shelf(s) = r; }
                pass(r: Robot) pre: open() eff { at(r) = packing; }
                #models
            }
            task! { goto(r: Robot, p: Place); fetch(s: Shelf); tour(r: Robot); }
            goal! { placed(s: Shelf, p: Place) = shelf(s) == p; }
            method! {
                m_here(r: Robot, p: Place) for goto(r, p) pre: at(r) == p { }
                m_drive(r: Robot, p: Place) for goto(r, p) pre: at(r) != p { drive(r, p) }
                #methods
            }
        } };
        let b = crate::lower::built::build(tokens).clean();
        symbolic(&b.m, &b.lowered, &b.goals, &b.models)
            .into_iter()
            .map(|w| format!("{}: {}", w.item, w.note))
            .collect()
    }

    #[test]
    fn a_command_that_cannot_apply_after_one_way_into_it_is_reported() {
        let with = |then: proc_macro2::TokenStream| {
            findings(
                quote!(drop(r: Robot, s: Shelf) pre: at(r) == packing && load(r) == s eff { load(r) = nil; }),
                quote! {
                    m(s: Shelf, r: Robot) for fetch(s) pre: load(r) == s {
                        if at(r) != packing { #then }
                        drop(r, s)
                    }
                },
            )
        };
        // The branch drives to the wrong place: the join alone does not know where it is.
        let out = with(quote!(drive(r, aisle)));
        assert!(!out.is_empty(), "{out:?}");
        assert!(
            out.iter().any(|w| w.ends_with(
                "on one of the ways into this step (after an `if` before it), not on every one"
            )),
            "{out:?}"
        );
        // As meant: either way the robot is at packing.
        assert!(with(quote!(drive(r, packing))).is_empty());
    }

    #[test]
    fn a_command_whose_model_cannot_apply_is_reported_at_what_decided_it() {
        // The `pre:` asks for a load that `lift` cannot start from.
        let out = findings(
            quote!(),
            quote! {
                m(s: Shelf, r: Robot) for fetch(s) pre: load(r) == s && at(r) == aisle {
                    lift(r, s, aisle)
                }
            },
        );
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(
            out[0].contains("this `pre:` requires `load(r) == s`"),
            "{}",
            out[0]
        );
        // The subtask's end: every method of `goto(r, p)` ends with `at(r) == p`.
        let out = findings(
            quote!(),
            quote! {
                m(s: Shelf, r: Robot) for fetch(s) pre: load(r) == nil && shelf(s) == aisle {
                    goto(r, packing);
                    lift(r, s, aisle)
                }
            },
        );
        assert_eq!(out.len(), 2, "{out:?}");
        assert!(
            out[0].contains("with `at(r)` = `packing`, as step `goto(r, packing)` left it"),
            "{}",
            out[0]
        );
        // The other object of the type that settles it, at the earlier step too.
        assert!(
            out[1].ends_with("was `goto(r, aisle)` meant?"),
            "{}",
            out[1]
        );
        // The subtask's argument that was meant: a second warning at it, since nothing after
        // it reads where the robot is.
        let out = findings(
            quote!(put(r: Robot, s: Shelf, p: Place) eff { shelf(s) = p; }),
            quote! {
                m(s: Shelf, p: Place, r: Robot) for placed(s, p) pre: load(r) == nil {
                    if exists(|l: Place| shelf(s) == l) { goto(r, p); lift(r, s, l); } else { fail }
                    put(r, s, p)
                }
            },
        );
        assert_eq!(out.len(), 2, "{out:?}");
        assert!(
            out[0].contains("was `goto(r, l)` meant (`l` for `p`)?"),
            "{}",
            out[0]
        );
        assert!(
            out[1].starts_with("command_that_cannot_apply_here: this step leaves `at(r)` = `p`"),
            "{}",
            out[1]
        );
    }

    #[test]
    fn a_loop_keeps_what_its_rounds_cannot_change() {
        // The loop only drives: `load(r)` keeps the `pre:`'s value through it.
        let out = findings(
            quote!(),
            quote! {
                m(s: Shelf, r: Robot) for fetch(s) pre: load(r) == s && at(r) == aisle {
                    while at(r) != aisle { drive(r, aisle) }
                    lift(r, s, aisle)
                }
            },
        );
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(
            out[0].contains("this `pre:` requires `load(r) == s`"),
            "{}",
            out[0]
        );
        // Near misses: the loop's round changes what the command needs (its `lift`), and a
        // `concurrent!` branch lifts before the command after it.
        let out = findings(
            quote!(drop(r: Robot) eff { load(r) = nil; }),
            quote! {
                m1(s: Shelf, r: Robot) for fetch(s) pre: load(r) == s && at(r) == aisle {
                    while load(r) != nil { drop(r) }
                    lift(r, s, aisle)
                }
                m2(s: Shelf, r: Robot) for fetch(s) pre: load(r) == s && at(r) == aisle {
                    concurrent! { { drop(r) } { goto(r, aisle) } }
                    lift(r, s, aisle)
                }
            },
        );
        assert!(out.is_empty(), "{out:?}");
        // What a branch cannot change keeps its value past the `concurrent!`.
        let out = findings(
            quote!(),
            quote! {
                m(s: Shelf, r: Robot) for fetch(s) pre: load(r) == s && at(r) == aisle {
                    concurrent! { { drive(r, home) } { drive(r, aisle) } }
                    lift(r, s, aisle)
                }
            },
        );
        assert_eq!(out.len(), 1, "{out:?}");
    }

    #[test]
    fn what_can_hold_is_not_reported() {
        let out = findings(
            quote!(),
            quote! {
                m(s: Shelf, r: Robot) for fetch(s) pre: load(r) == nil && shelf(s) == aisle {
                    goto(r, aisle);
                    lift(r, s, aisle)
                }
                // The wait is for another stack to open the door.
                m_in(r: Robot, p: Place) for goto(r, p) pre: p == packing && !open() {
                wait_until(open());
                pass(r)
            }
            },
        );
        assert!(out.is_empty(), "{out:?}");
    }

    #[test]
    fn a_goal_method_that_cannot_end_with_its_goal_is_reported() {
        // The last command writes nothing the goal reads: at its effects.
        let out = findings(
            quote!(put(r: Robot, s: Shelf, p: Place) eff { load(r) = nil; }),
            quote! {
                m(s: Shelf, p: Place, r: Robot) for placed(s, p) pre: at(r) == aisle && shelf(s) == aisle && load(r) == nil {
                    lift(r, s, aisle); put(r, s, p)
                }
            },
        );
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(out[0].starts_with("goal_method_that_cannot_end_with_its_goal: method `m` for goal `placed` ends with `put`"), "{}", out[0]);
        // Nothing it does writes what the goal reads: at the method.
        let out = findings(
            quote!(),
            quote!(m(s: Shelf, p: Place, r: Robot) for placed(s, p) { goto(r, p) }),
        );
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(
            out[0]
                .contains("method `m` for goal `placed` changes nothing the goal reads (`shelf`)"),
            "{}",
            out[0]
        );
        // Near misses: the goal holds at the end; the method ends with `achieve` of it.
        let out = findings(
            quote!(put(r: Robot, s: Shelf, p: Place) eff { load(r) = nil; shelf(s) = p; }),
            quote! {
                m(s: Shelf, p: Place, r: Robot) for placed(s, p) pre: at(r) == aisle && shelf(s) == aisle && load(r) == nil {
                    lift(r, s, aisle); put(r, s, p)
                }
                m_later(s: Shelf, p: Place) for placed(s, p) { wait_until(open()); achieve(placed(s, p)) }
            },
        );
        assert!(out.is_empty(), "{out:?}");
    }

    #[test]
    fn a_model_without_effects_changes_only_what_it_senses() {
        // `page` is a test only: `goto`'s methods, one of which pages and one of which calls
        // `goto` again, change `at` alone, so `shelf(s)` is still `packing` at `lift`.
        let methods = quote! {
            m_page(r: Robot, p: Place) for goto(r, p) pre: at(r) != p && open() { page(r); drive(r, p) }
            m_hop(r: Robot, p: Place) for goto(r, p) pre: at(r) != p && !open() { drive(r, home); goto(r, p) }
            m(s: Shelf, r: Robot) for fetch(s) pre: load(r) == nil && shelf(s) == packing {
                goto(r, aisle);
                lift(r, s, aisle)
            }
        };
        let out = findings(quote!(page(r: Robot) pre: open();), methods.clone());
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(
            out[0].contains("this `pre:` requires `shelf(s) == packing`")
                && !out[0].contains("senses:"),
            "{}",
            out[0]
        );
        // What it senses may change; without a model, anything may.
        for model in [
            quote!(page(r: Robot) pre: open() senses: at, shelf;),
            quote!(page(r: Robot);),
        ] {
            let out = findings(model, methods.clone());
            assert!(out.is_empty(), "{out:?}");
        }
        // Sensing another variable leaves `shelf` as it was.
        let out = findings(quote!(page(r: Robot) senses: at;), methods);
        assert_eq!(out.len(), 1, "{out:?}");
        // What only the platform changes (no model writes `open`), kept through a page: the
        // finding says which clause would let it change.
        let methods = quote! {
            m_in(r: Robot, p: Place) for goto(r, p) pre: p == packing && !open() { page(r); pass(r) }
        };
        let out = findings(quote!(page(r: Robot) pre: !open();), methods.clone());
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(
            out[0].contains(
                "if the platform reports `open` after `page`, add `senses: open` to its model"
            ),
            "{}",
            out[0]
        );
        let out = findings(quote!(page(r: Robot) pre: !open() senses: open;), methods);
        assert!(out.is_empty(), "{out:?}");
    }

    #[test]
    fn integers_are_followed_as_intervals() {
        let models = quote! {
            roll(r: Robot, p: Place) pre: at(r) != p && battery(r) >= 5
                eff { at(r) = p; battery(r) = battery(r) - 5; }
            sprint(r: Robot) pre: battery(r) == 100 eff { at(r) = packing; }
            charge(r: Robot) eff { battery(r) = 100; }
        };
        // A low battery lowered again cannot be full; nor after a loop or a subtask that only
        // lowers it.
        let out = findings(
            models.clone(),
            quote! {
                m1(s: Shelf, r: Robot) for fetch(s) pre: battery(r) < 30 && at(r) == home {
                    roll(r, aisle); sprint(r)
                }
                m2(s: Shelf, r: Robot) for fetch(s) pre: battery(r) < 30 {
                    while at(r) != aisle { roll(r, aisle) }
                    sprint(r)
                }
                m3(s: Shelf, r: Robot) for fetch(s) pre: battery(r) < 30 {
                    tour(r); sprint(r)
                }
                m_tour(r: Robot) for tour(r) pre: at(r) != home { roll(r, home) }
                m_tour2(r: Robot) for tour(r) pre: at(r) == home { }
            },
        );
        assert_eq!(out.len(), 3, "{out:?}");
        assert!(
            out.iter()
                .all(|o| o.starts_with("command_that_cannot_apply_here")),
            "{out:?}"
        );
        // Near misses: a charge between, a bound the test allows, a loop that may charge.
        let out = findings(
            models,
            quote! {
                m1(s: Shelf, r: Robot) for fetch(s) pre: battery(r) < 30 && at(r) == home {
                    roll(r, aisle); charge(r); sprint(r)
                }
                m2(s: Shelf, r: Robot) for fetch(s) pre: battery(r) > 90 {
                    sprint(r)
                }
                m3(s: Shelf, r: Robot) for fetch(s) pre: battery(r) < 30 {
                    while at(r) != aisle { roll(r, aisle); charge(r) }
                    sprint(r)
                }
            },
        );
        assert!(out.is_empty(), "{out:?}");
    }

    #[test]
    fn steps_in_the_wrong_order_are_reported() {
        let out = findings(
            quote!(),
            quote! {
                m(s: Shelf, r: Robot) for fetch(s) pre: shelf(s) == aisle && load(r) == nil {
                    lift(r, s, aisle); drive(r, aisle)
                }
            },
        );
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(
            out[0].starts_with(
                "steps_in_the_wrong_order: the model of `lift` needs `at(r) == aisle`"
            ),
            "{}",
            out[0]
        );
        // Near misses: the order the model wants; a pick and a drop (the drop needs what the
        // pick did); the command tried again after the repair.
        let out = findings(
            quote!(drop(r: Robot) pre: load(r) != nil eff { load(r) = nil; } try_lift(r: Robot, s: Shelf) pre: at(r) == aisle;),
            quote! {
                m1(s: Shelf, r: Robot) for fetch(s) pre: shelf(s) == aisle && load(r) == nil {
                    drive(r, aisle); lift(r, s, aisle)
                }
                m2(s: Shelf, r: Robot) for fetch(s) pre: at(r) == aisle && shelf(s) == aisle {
                    lift(r, s, aisle); drop(r)
                }
                m3(s: Shelf, r: Robot) for fetch(s) pre: shelf(s) == aisle && load(r) == nil {
                    try_lift(r, s); drive(r, aisle); try_lift(r, s)
                }
            },
        );
        assert!(out.is_empty(), "{out:?}");
    }

    #[test]
    fn steps_in_the_wrong_order_are_reported_after_an_if_and_before_a_subtask() {
        // A subtask behind an `if` may have moved the robot; a later subtask makes the need.
        let out = findings(
            quote!(),
            quote! {
                m1(s: Shelf, r: Robot) for fetch(s) pre: shelf(s) == aisle && load(r) == nil {
                    if open() { goto(r, home) }
                    lift(r, s, aisle);
                    drive(r, aisle)
                }
                m2(s: Shelf, r: Robot) for fetch(s) pre: shelf(s) == aisle && load(r) == nil {
                    lift(r, s, aisle);
                    goto(r, aisle)
                }
            },
        );
        assert_eq!(out.len(), 2, "{out:?}");
        assert!(
            out[0].contains("method `m1`") && out[0].contains("step `drive(r, aisle)`"),
            "{}",
            out[0]
        );
        assert!(
            out[1].contains("method `m2`") && out[1].contains("step `goto(r, aisle)`"),
            "{}",
            out[1]
        );
        // Near misses: the step behind the `if` makes the need; a later subtask needs the load.
        let out = findings(
            quote!(),
            quote! {
                m1(s: Shelf, r: Robot) for fetch(s) pre: shelf(s) == aisle && load(r) == nil {
                    if at(r) != aisle { drive(r, aisle) }
                    lift(r, s, aisle);
                    drive(r, home);
                    drive(r, aisle)
                }
                m2(s: Shelf, r: Robot) for fetch(s) pre: shelf(s) == aisle && load(r) == nil {
                    lift(r, s, aisle);
                    tour(r)
                }
                m_tour(r: Robot) for tour(r) pre: load(r) != nil { drive(r, home); drive(r, aisle) }
            },
        );
        assert!(out.is_empty(), "{out:?}");
    }

    #[test]
    fn a_goal_method_whose_last_step_writes_nothing_the_goal_reads_is_reported() {
        // A wait lets other stacks run before `put`: the state there is not known, and the
        // finding needs none of it.
        let out = findings(
            quote!(put(r: Robot, s: Shelf, p: Place) pre: load(r) == s eff { load(r) = nil; }),
            quote! {
                m(s: Shelf, p: Place, r: Robot) for placed(s, p) {
                    lift(r, s, aisle); wait_until(open()); put(r, s, p)
                }
            },
        );
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(out[0].starts_with("goal_method_that_cannot_end_with_its_goal: method `m` for goal `placed` ends with `put`, whose effects write nothing the goal reads (`shelf`)"), "{}", out[0]);
        // Near misses: the last command writes the goal's variable; it senses it; the command
        // before it makes the goal hold (the last never runs: another finding's).
        let out = findings(
            quote!(
                put(r: Robot, s: Shelf, p: Place) pre: load(r) == s eff { shelf(s) = p; load(r) = nil; }
                look(r: Robot) senses: shelf;
            ),
            quote! {
                m1(s: Shelf, p: Place, r: Robot) for placed(s, p) {
                    lift(r, s, aisle); wait_until(open()); put(r, s, p)
                }
                m2(s: Shelf, p: Place, r: Robot) for placed(s, p) { look(r) }
                m3(s: Shelf, p: Place, r: Robot) for placed(s, p) {
                    lift(r, s, aisle); put(r, s, p); drive(r, home)
                }
            },
        );
        assert!(out.is_empty(), "{out:?}");
    }

    #[test]
    fn a_command_that_cannot_apply_names_the_later_step_that_would_make_it() {
        let out = findings(
            quote!(drop(r: Robot) eff { load(r) = nil; }),
            quote! {
                m(s: Shelf, r: Robot) for fetch(s) pre: load(r) == s && at(r) == aisle && shelf(s) == aisle {
                    lift(r, s, aisle); drop(r)
                }
            },
        );
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(out[0].ends_with("(step `drop(r)`, after it, makes `load(r) == nil` hold: are the two in the wrong order?)"), "{}", out[0]);
    }

    #[test]
    fn a_subtask_none_of_whose_methods_can_start_is_reported() {
        let models = quote!();
        let out = findings(
            models.clone(),
            quote! {
                m_tour(r: Robot) for tour(r) { pass(r) }
                m_fetch(s: Shelf, r: Robot) for fetch(s) pre: !open() { tour(r) }
            },
        );
        assert!(
            out.iter().any(|w| w
                .contains("`tour(r)` cannot be refined where method `m_fetch` calls it")
                && w.contains("`m_tour` needs `open()` (the model of `pass`, its first step)")),
            "{out:?}"
        );
        // Another method of `tour`, whose need can hold there: not reported.
        let out = findings(
            models,
            quote! {
                m_tour(r: Robot) for tour(r) { pass(r) }
                m_tour_home(r: Robot) for tour(r) { drive(r, home) }
                m_fetch(s: Shelf, r: Robot) for fetch(s) pre: !open() { tour(r) }
            },
        );
        assert!(
            !out.iter().any(|w| w.contains("cannot be refined")),
            "{out:?}"
        );
    }

    #[test]
    fn a_method_after_which_the_caller_cannot_go_on_is_reported() {
        let caller = quote! {
            m(s: Shelf, r: Robot) for fetch(s) pre: shelf(s) == aisle && load(r) == nil {
                goto(r, aisle);
                lift(r, s, aisle)
            }
        };
        // Every method of `goto` ends at `p`: the caller goes on.
        assert!(findings(quote!(), caller.clone()).is_empty());
        // One more, chosen away from `p`, that does nothing: its inverted `pre:` is reported.
        let out = findings(
            quote!(),
            quote! {
                m_stay(r: Robot, p: Place) for goto(r, p) pre: at(r) != p { }
                #caller
            },
        );
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(
            out[0].starts_with("method_after_which_its_caller_cannot_go_on: this `pre:` chooses method `m_stay` where `at(r) != aisle`"),
            "{}",
            out[0]
        );
    }

    #[test]
    fn a_fixed_point_settles_or_says_it_did_not() {
        // Reachability along 0 -> 1 -> 2, a round reading what it has already changed.
        let mut v = vec![true, false, false];
        let settled = fixed_point(
            &mut v,
            usize::MAX,
            |a, b| a == b,
            |v| {
                for i in 1..v.len() {
                    v[i] |= v[i - 1];
                }
            },
        );
        assert!(settled);
        assert_eq!(v, [true, true, true]);
        // A count that always grows does not settle within its cap.
        let mut n = 0;
        assert!(!fixed_point(&mut n, 4, |a, b| a == b, |n| *n += 1));
        assert_eq!(n, 4);
    }
}
