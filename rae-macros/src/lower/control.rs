//! Lowering of control flow: `if`, `while`, `loop`, `break` and their conditions; each loop
//! is checked to pass a step on every round.

use super::*;
use crate::analyse::Ty;
use proc_macro2::Span;
use syn::spanned::Spanned;
use syn::Expr;

impl Lower<'_> {
    /// `if / else if / else`, the branches joining after.
    pub(super) fn if_step(&mut self, i: &syn::ExprIf, cur: usize) -> Option<usize> {
        let then = self.new_block();
        let els = self.new_block();
        let bound = self.condition(&i.cond, cur, then, els);
        if let Some((name, k, ty)) = bound.clone() {
            self.scopes.push(vec![(name, Binding::Local(k), ty)]);
        }
        let (then_facts, else_facts) =
            (self.facts_of(&i.cond, true), self.facts_of(&i.cond, false));
        let outer = self.facts.clone();
        let forgets = self.forgets;
        self.assume(then_facts.clone());
        let t_end = self.stmts(&i.then_branch.stmts, then);
        let then_kept = self.forgets == forgets;
        if bound.is_some() {
            self.scopes.pop();
        }
        // The else-branch starts where the test was made, whatever the then-branch did.
        self.facts = outer.clone();
        let forgets = self.forgets;
        self.assume(else_facts.clone());
        let e_end = match i.else_branch.as_ref().map(|(_, e)| &**e) {
            Some(Expr::Block(b)) => self.stmts(&b.block.stmts, els),
            Some(e) => self.step(e, els),
            None => Some(els),
        };
        let else_kept = self.forgets == forgets;
        // After the `if`, what the branches that go on kept: a branch that ends the method
        // (`if x == nil { fail }`) leaves the other's test behind it.
        let kept = |facts: Vec<(String, Ty)>| {
            let mut all = outer.clone();
            all.extend(facts);
            all
        };
        self.facts = match (t_end.is_some(), e_end.is_some()) {
            (false, true) if else_kept => kept(else_facts),
            (true, false) if then_kept => kept(then_facts),
            (true, true) if then_kept && else_kept => outer,
            _ => Vec::new(),
        };
        self.join(&[t_end, e_end])
    }

    /// `while test { ... }`, the test binding its `exists` variable in the body.
    pub(super) fn while_step(&mut self, w: &syn::ExprWhile, cur: usize) -> Option<usize> {
        let before = self.errors.len();
        // A later round starts after the body's steps: nothing from before the loop holds.
        self.forget();
        let head = self.new_block();
        self.end(cur, Term::Goto(head));
        let body = self.new_block();
        let exit = self.new_block();
        let bound = self.condition(&w.cond, head, body, exit);
        if let Some((name, k, ty)) = bound.clone() {
            self.scopes.push(vec![(name, Binding::Local(k), ty)]);
        }
        self.loops.push((exit, true));
        self.assume(self.facts_of(&w.cond, true));
        if let Some(end) = self.stmts(&w.body.stmts, body) {
            self.end(end, Term::Goto(head));
        }
        self.forget();
        self.loops.pop();
        if bound.is_some() {
            self.scopes.pop();
        }
        self.check_rounds(head, w.while_token.span, before);
        Some(exit)
    }

    /// `loop { ... }`: its exit is reachable only through a `break`.
    pub(super) fn loop_step(&mut self, l: &syn::ExprLoop, cur: usize) -> Option<usize> {
        let before = self.errors.len();
        self.forget();
        let head = self.new_block();
        self.end(cur, Term::Goto(head));
        let exit = self.new_block();
        self.loops.push((exit, false));
        if let Some(end) = self.stmts(&l.body.stmts, head) {
            self.end(end, Term::Goto(head));
        }
        let (_, broke) = self.loops.pop().unwrap_or((exit, false));
        self.check_rounds(head, l.loop_token.span, before);
        if broke {
            Some(exit)
        } else {
            self.end(exit, Term::Done);
            None
        }
    }

    /// `break`: a jump to the innermost loop's exit.
    pub(super) fn break_step(&mut self, b: &syn::ExprBreak, cur: usize) -> Option<usize> {
        if b.expr.is_some() || b.label.is_some() {
            self.err(b.span(), "`break` takes no label or value here");
        }
        match self.loops.last_mut() {
            Some((exit, broke)) => {
                *broke = true;
                let exit = *exit;
                self.end(cur, Term::Goto(exit));
                None
            }
            None if self.in_branch => {
                self.err(
                    b.span(),
                    "`break` cannot leave a `concurrent!` branch: a branch is a boundary; put the loop inside the branch, or let the branch end",
                );
                Some(cur)
            }
            None => {
                self.err(b.span(), "`break` outside of a loop");
                Some(cur)
            }
        }
    }

    /// Ends `cur` with the test of `cond`; an `exists(|x: T| ...)` condition binds `x` as a
    /// local of the then-branch, which is returned.
    pub(super) fn condition(
        &mut self,
        cond: &Expr,
        cur: usize,
        then: usize,
        els: usize,
    ) -> Option<(String, usize, Ty)> {
        self.tests.insert(cur, spin::text(quote::quote!(#cond)));
        if let Expr::Call(call) = cond {
            if matches!(&*call.func, Expr::Path(p) if p.path.is_ident("exists")) {
                let Ok((var, ty, body)) = self.quantifier(true, call) else {
                    self.end(cur, Term::Goto(els));
                    return None;
                };
                let vty = self.obj_ty(ty);
                let k = self.new_local(&var, vty.clone());
                self.scopes
                    .push(vec![(var.to_string(), Binding::Local(k), vty.clone())]);
                let c = self.bool_expr(&body);
                self.scopes.pop();
                match c {
                    Ok(c) => self.end(
                        cur,
                        Term::IfExists {
                            local: k,
                            ty,
                            cond: c,
                            then,
                            els,
                        },
                    ),
                    Err(Reported) => self.end(cur, Term::Goto(els)),
                }
                return Some((var.to_string(), k, vty));
            }
        }
        match self.test(cond, "test") {
            Ok(c) => self.end(cur, Term::If { cond: c, then, els }),
            Err(Reported) => self.end(cur, Term::Goto(els)),
        }
        None
    }

    /// Rejects the loop starting at `head` (keyword at `keyword`) if a round can pass no
    /// step. Skipped when its body already has errors (`errors_before`): a test that did not
    /// check is lowered as a jump, and the loop would look empty.
    pub(super) fn check_rounds(&mut self, head: usize, keyword: Span, errors_before: usize) {
        if self.errors.len() != errors_before {
            return;
        }
        if let Some(path) = spin::round_without_step(&self.blocks, &self.tests, head) {
            self.err(keyword, spin::message(&path));
        }
    }

    pub(super) fn join(&mut self, ends: &[Option<usize>]) -> Option<usize> {
        if ends.iter().all(Option::is_none) {
            return None;
        }
        let join = self.new_block();
        for e in ends.iter().flatten() {
            self.end(*e, Term::Goto(join));
        }
        Some(join)
    }
}
