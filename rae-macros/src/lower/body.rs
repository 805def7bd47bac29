//! Lowering: statements of a body to blocks ending in terminators (steps, tests, jumps).

use super::*;
use crate::analyse::{Callable, IntKind, SigKind, Storage, Ty};
use syn::spanned::Spanned;
use syn::{Expr, Ident, Pat, Stmt};

impl Lower<'_> {
    pub(super) fn new_block(&mut self) -> usize {
        self.blocks.push(None);
        self.open.push(Vec::new());
        self.blocks.len() - 1
    }

    pub(super) fn end(&mut self, b: usize, term: Term) {
        if !matches!(
            term,
            Term::Goto(_) | Term::If { .. } | Term::IfExists { .. } | Term::Fail | Term::Done
        ) {
            // A step may change what any expression reads.
            self.forget();
        }
        let ops = std::mem::take(&mut self.open[b]);
        self.blocks[b] = Some(Block { ops, term });
    }

    pub(super) fn new_local(&mut self, name: &Ident, ty: Ty) -> usize {
        let storage = match &ty {
            Ty::Obj(_) => Storage::Obj,
            Ty::Bool => Storage::Bool,
            Ty::Int { .. } => Storage::Int(IntKind::I32),
        };
        self.locals.push(Local {
            name: name.clone(),
            storage,
        });
        self.locals.len() - 1
    }

    /// Lowers `stmts` from block `cur`; returns the block control continues in, or `None` if
    /// every path ended (`fail`, `break`).
    pub(super) fn stmts(&mut self, stmts: &[Stmt], cur: usize) -> Option<usize> {
        let mut cur = Some(cur);
        self.scopes.push(Vec::new());
        // The block the statement before started in, to see whether it was a command.
        let mut before: Option<usize> = None;
        for (k, s) in stmts.iter().enumerate() {
            let Some(c) = cur else {
                let before = k.checked_sub(1).map(|p| &stmts[p]);
                self.err(s.span(), unreachable_message(before));
                break;
            };
            if let Some(Some(Block {
                term: Term::Command { cmd, args, next },
                ..
            })) = before.map(|b| &self.blocks[b])
            {
                if *next == c {
                    self.after_command.push((*cmd, args.clone(), s.span()));
                }
            }
            before = Some(c);
            cur = self.stmt(s, c);
            if let Some(Some(Block {
                term: Term::Assign { .. } | Term::Command { .. } | Term::Task { .. },
                ..
            })) = self.blocks.get(c)
            {
                self.steps.insert(c, s.span());
            }
        }
        self.scopes.pop();
        cur
    }

    pub(super) fn stmt(&mut self, s: &Stmt, cur: usize) -> Option<usize> {
        match s {
            Stmt::Local(l) => {
                let (ident, annot) = match &l.pat {
                    Pat::Ident(pi) => (pi.ident.clone(), None),
                    Pat::Type(pt) => match &*pt.pat {
                        Pat::Ident(pi) => (pi.ident.clone(), Some(&*pt.ty)),
                        other => {
                            self.err(other.span(), "expected a local's name");
                            return Some(cur);
                        }
                    },
                    other => {
                        self.err(other.span(), "expected a local's name");
                        return Some(cur);
                    }
                };
                if matches!(
                    self.lookup(&ident.to_string()),
                    Some((Binding::Param(_), _))
                ) {
                    self.err(
                        ident.span(),
                        format!("local `{ident}` shadows a parameter; rename it"),
                    );
                    return Some(cur);
                }
                if self.m.object_names.contains_key(&ident.to_string()) {
                    self.err(
                        ident.span(),
                        format!(
                            "local `{ident}` would hide the object `{ident}`; rename the local"
                        ),
                    );
                    return Some(cur);
                }
                let Some(init) = &l.init else {
                    self.err(
                        ident.span(),
                        format!("local `{ident}` needs a value: `let {ident} = ...;`"),
                    );
                    return Some(cur);
                };
                let Ok(value) = self.expr(&init.expr) else {
                    return Some(cur);
                };
                // An annotation that did not check is reported; the local is still declared,
                // with its value's range, so later uses give no second error.
                let ty = match annot.and_then(|t| self.local_ty(t)) {
                    Some(ty) => ty,
                    None => match value.ty {
                        Ty::Int { .. } => Ty::Int {
                            lo: i32::MIN as i64,
                            hi: i32::MAX as i64,
                        },
                        ref t => t.clone(),
                    },
                };
                let what = format!("local `{ident}`");
                let Ok(value) = self.coerce(value, &ty, init.expr.span(), &what) else {
                    return Some(cur);
                };
                // A new local may take the name an assumed expression used.
                self.forget();
                let k = self.new_local(&ident, ty.clone());
                self.open[cur].push((k, value));
                if let Some(scope) = self.scopes.last_mut() {
                    scope.push((ident.to_string(), Binding::Local(k), ty));
                }
                Some(cur)
            }
            Stmt::Expr(e, _) => self.step(e, cur),
            Stmt::Item(i) => {
                self.err(i.span(), "items cannot be declared inside a method body");
                Some(cur)
            }
            Stmt::Macro(m) => self.macro_step(&m.mac, cur),
        }
    }

    /// A subtask (or goal) step: `call` refines task `t`; control goes on in a new block.
    pub(super) fn task_step(
        &mut self,
        cur: usize,
        t: usize,
        name: &Ident,
        call: &syn::ExprCall,
        kind: &str,
    ) -> Option<usize> {
        let params = &self.m.tasks[t].params;
        let Ok(args) = self.args(name, params, &call.args, call.span(), kind, true) else {
            return Some(cur);
        };
        let next = self.new_block();
        self.end(
            cur,
            Term::Task {
                task: t,
                args,
                next,
            },
        );
        Some(next)
    }

    /// `concurrent! { { ... } { ... } ... }`: branches of the body progressed side by side.
    pub(super) fn macro_step(&mut self, mac: &syn::Macro, cur: usize) -> Option<usize> {
        let name = mac
            .path
            .get_ident()
            .map(|i| i.to_string())
            .unwrap_or_default();
        self.forget();
        if name != "concurrent" {
            self.err(mac.span(), format!("`{name}!` is not a step; the body's one macro is `concurrent! {{ {{...}} {{...}} }}`"));
            return Some(cur);
        }
        if self.in_branch {
            self.err(
                mac.span(),
                "concurrent branches cannot nest; put the inner branches in a method of their own",
            );
            return Some(cur);
        }
        let parsed = mac.parse_body_with(|input: syn::parse::ParseStream| {
            let mut blocks = Vec::new();
            while !input.is_empty() {
                blocks.push(input.parse::<syn::Block>()?);
            }
            Ok(blocks)
        });
        let blocks = match parsed {
            Ok(b) if b.len() >= 2 => b,
            Ok(_) => {
                self.err(
                    mac.span(),
                    "`concurrent!` takes two or more branches: `concurrent! { { ... } { ... } }`",
                );
                return Some(cur);
            }
            Err(e) => {
                self.errors.push(e);
                return Some(cur);
            }
        };
        if blocks.len() > 8 {
            self.err(mac.span(), "`concurrent!` takes at most 8 branches");
            return Some(cur);
        }
        self.same_branches(&blocks);
        if let Some(last) = blocks.last() {
            self.concurrents.push((blocks.len(), last.span()));
        }
        let entries: Vec<usize> = blocks.iter().map(|_| self.new_block()).collect();
        let next = self.new_block();
        self.end(
            cur,
            Term::Concurrent {
                branches: entries.clone(),
                next,
            },
        );
        let loops = std::mem::take(&mut self.loops);
        self.in_branch = true;
        for (b, entry) in blocks.iter().zip(entries) {
            if let Some(end) = self.stmts(&b.stmts, entry) {
                self.end(end, Term::Done);
            }
        }
        self.in_branch = false;
        self.loops = loops;
        Some(next)
    }

    /// Two branches written the same do the same twice side by side: most often a copied
    /// branch whose argument was not changed. Warned at the copy.
    fn same_branches(&mut self, blocks: &[syn::Block]) {
        use quote::ToTokens;
        let texts: Vec<String> = blocks
            .iter()
            .map(|b| b.to_token_stream().to_string())
            .collect();
        for (k, text) in texts.iter().enumerate() {
            if let Some(first) = texts[..k].iter().position(|t| t == text) {
                self.warnings.push(Warning {
                    span: blocks[k].span(),
                    item: "concurrent_branches_that_are_the_same",
                    note: format!("branch {} of this `concurrent!` is the same as branch {} ({}), so both do the same side by side; change the argument that was meant to differ, or remove the copy", k + 1, first + 1, crate::suggest::first_at(blocks[first].span())),
                });
            }
        }
    }

    pub(super) fn step(&mut self, e: &Expr, cur: usize) -> Option<usize> {
        match e {
            Expr::Path(p) if p.path.is_ident("fail") => {
                self.end(cur, Term::Fail);
                None
            }
            Expr::Path(p) if p.path.is_ident("suspend") => {
                let next = self.new_block();
                self.end(cur, Term::Suspend { next });
                Some(next)
            }
            Expr::Block(b) => {
                let inner = self.new_block();
                self.end(cur, Term::Goto(inner));
                self.stmts(&b.block.stmts, inner)
            }
            Expr::Call(call) => self.call_step(call, cur),
            Expr::Assign(a) => self.assign(a, cur),
            Expr::If(i) => self.if_step(i, cur),
            Expr::While(w) => self.while_step(w, cur),
            Expr::Loop(l) => self.loop_step(l, cur),
            Expr::Break(b) => self.break_step(b, cur),
            Expr::Macro(m) => self.macro_step(&m.mac, cur),
            other => {
                self.err(other.span(), "not a step of a method body: expected an assignment, a command, a task, `achieve`, `wait_until`, `suspend`, `concurrent!`, `let`, `if`, `while`, `loop`, `break` or `fail`");
                Some(cur)
            }
        }
    }

    /// A call as a step: a command, a task, `achieve` or `wait_until`.
    fn call_step(&mut self, call: &syn::ExprCall, cur: usize) -> Option<usize> {
        let name = match &*call.func {
            Expr::Path(p) => p.path.get_ident().cloned(),
            _ => None,
        };
        let Some(name) = name else {
            self.err(call.func.span(), "expected a command or task name");
            return Some(cur);
        };
        match self.m.callables.get(&name.to_string()).copied() {
            Some(Callable::Command(c)) => {
                let sig = &self.m.commands[c];
                let Ok(args) =
                    self.args(&name, &sig.params, &call.args, call.span(), "command", true)
                else {
                    return Some(cur);
                };
                let next = self.new_block();
                self.end(cur, Term::Command { cmd: c, args, next });
                Some(next)
            }
            None if name == "wait_until" => self.wait_until_step(call, cur),
            None if name == "achieve" => self.achieve_step(call, cur),
            Some(Callable::Task(t)) if self.m.tasks[t].kind == SigKind::Goal => {
                self.err(
                    name.span(),
                    format!("`{name}` is a goal: write `achieve({name}(...))`"),
                );
                Some(cur)
            }
            Some(Callable::Task(t)) => {
                let sig = &self.m.tasks[t];
                if sig.kind == SigKind::Event {
                    self.err(name.span(), format!("`{name}` is an event: events come from the platform, a body cannot raise one"));
                    return Some(cur);
                }
                self.task_step(cur, t, &name, call, "task")
            }
            Some(Callable::Var(_)) | Some(Callable::Rigid(_)) | Some(Callable::Function(_)) => {
                self.err(name.span(), format!("reading `{name}(...)` on its own does nothing; use it in a test or an assignment"));
                Some(cur)
            }
            None if name == "exists" || name == "forall" => {
                self.err(
                    name.span(),
                    format!("`{name}` is a test; use it in `if` or `while`"),
                );
                Some(cur)
            }
            None => {
                let steps = self.m.names(|c| match c {
                    Callable::Command(_) => true,
                    Callable::Task(t) => self.m.tasks[t].kind == SigKind::Task,
                    _ => false,
                });
                let hint = crate::suggest::hint(
                    &name.to_string(),
                    steps.into_iter().chain(["wait_until", "achieve"]),
                );
                self.err(
                    name.span(),
                    format!("unknown command or task `{name}`{hint}"),
                );
                Some(cur)
            }
        }
    }

    /// `wait_until(test)`: a block of its own, tested again at each `Progress`.
    fn wait_until_step(&mut self, call: &syn::ExprCall, cur: usize) -> Option<usize> {
        let Some(test) = call.args.first().filter(|_| call.args.len() == 1) else {
            self.err(call.span(), "write `wait_until(test)`");
            return Some(cur);
        };
        // The test is evaluated again while other stacks and the platform act: what a test
        // before the wait found (`if ripeness(s) == green`) no longer holds when it passes.
        self.forget();
        let Ok(cond) = self.test(test, "`wait_until` test") else {
            return Some(cur);
        };
        let reads = super::writers::Reads::of(self.m, &cond);
        if reads.fixed_only() {
            let what = reads.describe(self.m, "the method's parameters");
            self.err(call.span(), format!("this `wait_until` reads only {what}, so its test never changes while it waits: it goes on at once or waits for ever; test it with `if` instead"));
        }
        let next = self.new_block();
        let wait = self.new_block();
        self.tests.insert(wait, spin::text(quote::quote!(#test)));
        self.end(cur, Term::Goto(wait));
        self.end(wait, Term::WaitUntil { cond, next });
        self.waits.push((wait, test.span()));
        Some(next)
    }

    /// `achieve(goal(args))`: the goal refined as a subtask.
    fn achieve_step(&mut self, call: &syn::ExprCall, cur: usize) -> Option<usize> {
        let goal = match (call.args.len(), call.args.first()) {
            (1, Some(Expr::Call(g))) => g,
            _ => {
                self.err(
                    call.span(),
                    "write `achieve(goal(args))` with a goal declared in `goal!`",
                );
                return Some(cur);
            }
        };
        let gname = match &*goal.func {
            Expr::Path(p) => p.path.get_ident().cloned(),
            _ => None,
        };
        let Some(gname) = gname else {
            self.err(goal.func.span(), "expected the name of a goal");
            return Some(cur);
        };
        match self.m.callables.get(&gname.to_string()).copied() {
            Some(Callable::Task(t)) if self.m.tasks[t].kind == SigKind::Goal => {
                self.task_step(cur, t, &gname, goal, "goal")
            }
            _ => {
                let goals = self.m.names(
                    |c| matches!(c, Callable::Task(t) if self.m.tasks[t].kind == SigKind::Goal),
                );
                let hint = crate::suggest::hint_or(
                    &gname.to_string(),
                    goals,
                    "; `achieve` takes a goal declared in `goal!`",
                );
                self.err(gname.span(), format!("`{gname}` is not a goal{hint}"));
                Some(cur)
            }
        }
    }

    /// `x(args) = value` with `x` a state variable: checked, and its parts typed.
    pub(super) fn var_assignment(
        &mut self,
        call: &syn::ExprCall,
        right: &Expr,
    ) -> Option<(usize, Vec<TExpr>, TExpr)> {
        let name = match &*call.func {
            Expr::Path(p) => p.path.get_ident().cloned(),
            _ => None,
        };
        let Some(name) = name else {
            self.err(call.func.span(), "expected a state variable");
            return None;
        };
        match self.m.callables.get(&name.to_string()).copied() {
            Some(Callable::Var(v)) if self.m.vars[v].rigid.is_some() => {
                self.err(
                    name.span(),
                    format!("`{name}` is rigid: it is given when the state is built (`State::build`) and cannot be assigned; declare it without `rigid` to change it"),
                );
                None
            }
            Some(Callable::Var(v)) => {
                let var = &self.m.vars[v];
                let args = self
                    .args(
                        &name,
                        &var.params,
                        &call.args,
                        call.span(),
                        "state variable",
                        true,
                    )
                    .ok()?;
                let value = self.expr(right).ok()?;
                let ty = var.ty.clone();
                if !self.m.overlap(&value.ty, &ty) {
                    let _ = self.coerce(
                        value,
                        &ty,
                        right.span(),
                        &format!("state variable `{name}`"),
                    );
                    return None;
                }
                Some((v, args, value))
            }
            Some(Callable::Rigid(_)) => {
                self.err(
                    name.span(),
                    format!("`{name}` is a rigid relation; it cannot be assigned"),
                );
                None
            }
            Some(_) => {
                self.err(name.span(), format!("`{name}` is not a state variable; only state variables and locals can be assigned"));
                None
            }
            None => {
                let vars = self
                    .m
                    .names(|c| matches!(c, Callable::Var(v) if self.m.vars[v].rigid.is_none()));
                let hint = crate::suggest::hint(&name.to_string(), vars);
                self.err(
                    name.span(),
                    format!("unknown state variable `{name}`{hint}"),
                );
                None
            }
        }
    }

    pub(super) fn assign(&mut self, a: &syn::ExprAssign, cur: usize) -> Option<usize> {
        match &*a.left {
            Expr::Path(p) => {
                let Some(ident) = p.path.get_ident() else {
                    self.err(p.span(), "expected a local or a state variable");
                    return Some(cur);
                };
                match self.lookup(&ident.to_string()) {
                    Some((Binding::Local(k), ty)) => {
                        let Ok(v) = self.expr(&a.right) else { return Some(cur) };
                        self.forget();
                        let Ok(v) = self.coerce(v, &ty, a.right.span(), &format!("local `{ident}`")) else { return Some(cur) };
                        self.open[cur].push((k, v));
                    }
                    Some((Binding::Param(_), _)) => self.err(ident.span(), format!("cannot assign to parameter `{ident}`; parameters are fixed when the method instance is chosen")),
                    Some((Binding::Value(_), _)) => self.err(ident.span(), format!("cannot assign to `{ident}`, a derived function's parameter")),
                    Some((Binding::Bound(_), _)) => self.err(ident.span(), format!("cannot assign to `{ident}`, the variable of a quantifier")),
                    None => {
                        let scope = self.names_in_scope();
                        let hint = crate::suggest::hint_or(&ident.to_string(), scope.iter().map(String::as_str), &format!("; declare it with `let {ident} = ...;`"));
                        self.err(ident.span(), format!("unknown local `{ident}`{hint}"))
                    }
                }
                Some(cur)
            }
            Expr::Call(call) => {
                let Some((var, args, value)) = self.var_assignment(call, &a.right) else {
                    return Some(cur);
                };
                let next = self.new_block();
                self.end(
                    cur,
                    Term::Assign {
                        var,
                        args,
                        value,
                        next,
                    },
                );
                Some(next)
            }
            other => {
                self.err(
                    other.span(),
                    "expected a local or a state variable `x(args)` on the left of `=`",
                );
                Some(cur)
            }
        }
    }
}

/// Why a statement after `before` can never run: what ended every path.
fn unreachable_message(before: Option<&Stmt>) -> String {
    match before {
        Some(Stmt::Expr(Expr::Break(_), _)) => {
            "unreachable: this comes after `break`; remove it".into()
        }
        Some(Stmt::Expr(Expr::Loop(_), _)) => "unreachable: the `loop` before this never ends, since no `break` leaves it; add a `break` where the loop is done, or remove this".into(),
        Some(Stmt::Expr(Expr::If(_), _)) => "unreachable: every branch of the `if` before this ends the method (`fail`, or a `loop` with no `break`); remove this, or let a branch go on".into(),
        _ => "unreachable: this comes after `fail`; remove it".into(),
    }
}
