//! Derived functions: each is checked once on its own, then inlined at every call, its
//! parameters bound to the arguments. Inlining keeps them pure (a body is one expression, so
//! it has no steps) and counts their work in the caller's `MAX_RESUME_OPS`.
//!
//! A function that calls itself is not inlined: it is generated once as a loop, and each call
//! runs it. It may call itself only as its result (a tail call: the whole body, or the right
//! of an `&&` or `||` in tail position), so a call is the loop going round again with new
//! arguments and nothing waits on a stack. Its bound is checkable: the state does not change
//! while it runs, so a call that repeats its arguments repeats for ever; there are as many
//! argument tuples as the parameters' ranges hold, and past that many rounds the loop has
//! cycled and the call fails the way a read outside its range does. Calls through other
//! functions (`a` calls `b` calls `a`) are refused: the cycle would have no single loop.

use super::*;
use crate::analyse::Ty;
use syn::spanned::Spanned;
use syn::Ident;

impl Lower<'_> {
    /// A call `f(args)` of derived function `f`: inlined, or a call of its loop.
    pub(super) fn call_function(
        &mut self,
        call: &syn::ExprCall,
        fname: &Ident,
        f: usize,
    ) -> R<TExpr> {
        let m = self.m;
        let func = &m.functions[f];
        let again = self.expanding.last() == Some(&f) && func.recursive;
        // A recursive function is not inlined, so a cycle through it is found by the names
        // its body calls, not by expanding it.
        let through = match func.recursive && !again {
            true => self.expanding.iter().position(|&g| m.reaches(f, g)),
            false => self
                .expanding
                .iter()
                .position(|&g| g == f)
                .filter(|_| !again),
        };
        if let Some(k) = through {
            // The function that comes back to itself, and the others on the way.
            let start = self.expanding[k];
            let mut cycle = self.expanding[k..].to_vec();
            if f != start {
                cycle.push(f);
            }
            let others: Vec<String> = cycle[1..]
                .iter()
                .map(|&g| format!("`{}`", m.functions[g].name))
                .collect();
            let msg = format!(
                "derived function `{}` calls itself through {}; a derived function may call only itself, as its result: unfold the others into it, or make the recursion a task",
                m.functions[start].name,
                others.join(" -> ")
            );
            self.recursion
                .push((cycle, syn::Error::new(fname.span(), msg)));
            return Err(Reported);
        }
        let args = self.args(
            fname,
            &func.params,
            &call.args,
            call.span(),
            "derived function",
            false,
        )?;
        if func.recursive {
            if again && !self.tail.contains(&narrow::node_id(call)) {
                self.recursion.push((vec![f], syn::Error::new(
                    fname.span(),
                    format!("derived function `{}` calls itself here before its result is known; a derived function may call itself only as its result (the whole body, or the right of `&&` or `||`), so that the call is a loop bounded by its arguments' values: move the call last, or make the recursion a task", func.name),
                )));
                return Err(Reported);
            }
            return Ok(TExpr {
                kind: EKind::Call { f, args, again },
                ty: func.ty.clone(),
            });
        }
        // The body sees its parameters alone, with their declared ranges: it checks here as
        // it did on its own, so its errors were already reported there.
        let scope = func
            .params
            .iter()
            .zip(args)
            .map(|(p, a)| {
                (
                    p.name.to_string(),
                    Binding::Value(Box::new(a)),
                    p.ty.clone(),
                )
            })
            .collect();
        let before = self.errors.len();
        let body = self.expand(f, scope);
        self.errors.truncate(before);
        Ok(TExpr {
            kind: body?.kind,
            ty: func.ty.clone(),
        })
    }

    /// The body of `f` lowered in a scope of its own.
    pub(super) fn expand(&mut self, f: usize, scope: Vec<(String, Binding, Ty)>) -> R<TExpr> {
        let m = self.m;
        let scopes = std::mem::replace(&mut self.scopes, vec![scope]);
        let params = std::mem::take(&mut self.params);
        let facts = std::mem::take(&mut self.facts);
        let in_pre = std::mem::replace(&mut self.in_pre, true);
        self.expanding.push(f);
        let body = self.expr(&m.functions[f].body);
        self.expanding.pop();
        self.scopes = scopes;
        self.params = params;
        self.facts = facts;
        self.in_pre = in_pre;
        body
    }
}

/// The calls in tail position of `e`, by node: `e` itself, and the right of an `&&` or `||`
/// in tail position, through parentheses.
fn tail_calls(e: &syn::Expr, out: &mut Vec<usize>) {
    match e {
        syn::Expr::Paren(p) => tail_calls(&p.expr, out),
        syn::Expr::Binary(b) if matches!(b.op, syn::BinOp::And(_) | syn::BinOp::Or(_)) => {
            tail_calls(&b.right, out)
        }
        syn::Expr::Call(c) => out.push(narrow::node_id(c)),
        _ => {}
    }
}

/// Checks derived function `k` on its own: its body, its range, its recursion. Returns the
/// body lowered.
pub fn check_function(m: &Model, k: usize, errors: &mut Vec<syn::Error>) -> Option<TExpr> {
    let func = &m.functions[k];
    let mut l = Lower::new(m, &func.params);
    tail_calls(&func.body, &mut l.tail);
    l.expanding.push(k);
    let body = l.expr(&func.body);
    if let Ok(body) = &body {
        if !m.subset(&body.ty, &func.ty) {
            l.err(
                func.body.span(),
                format!(
                    "the body of derived function `{}` may be {}, outside its range {}; widen the range or narrow the body",
                    func.name,
                    m.describe(&body.ty),
                    m.describe(&func.ty)
                ),
            );
        }
    }
    let failed = !l.errors.is_empty() || !l.recursion.is_empty();
    errors.append(&mut l.errors);
    // The same recursion is found from every function on its cycle: report it once, from the
    // first of them.
    let first = l
        .recursion
        .into_iter()
        .find(|(cycle, _)| cycle.first() == Some(&k) && cycle.iter().all(|&g| g >= k));
    errors.extend(first.map(|(_, e)| e));
    body.ok().filter(|_| !failed)
}

/// How many rounds the loop of recursive function `f` may go: the number of its argument
/// tuples (a round more repeats one), at least 1.
pub fn rounds(m: &Model, f: usize) -> u64 {
    m.functions[f]
        .params
        .iter()
        .map(|p| values(m, &p.ty))
        .fold(1u64, u64::saturating_mul)
        .clamp(1, u64::from(u32::MAX))
}

/// How many values a range holds (a capacity type counted at its capacity).
fn values(m: &Model, ty: &Ty) -> u64 {
    match ty {
        Ty::Bool => 2,
        Ty::Int { lo, hi } => u64::try_from(hi - lo + 1).unwrap_or(0),
        Ty::Obj(set) => {
            let objects: u64 = set
                .types
                .iter()
                .map(|&t| m.types.get(t).map_or(0, |t| u64::from(t.count)))
                .sum();
            objects + set.syms.len() as u64 + u64::from(set.nil)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    /// The model of a domain of three blocks with `functions`, each checked; and the errors.
    fn checked(functions: proc_macro2::TokenStream) -> (Model, Vec<String>) {
        let tokens = quote! { mod d {
            state! {
                type Block = { b1, b2, b3 };
                pos(b: Block) -> Block | table = table;
                level(b: Block) -> u8 in 0..=4 = 0;
            }
            function! { #functions }
        } };
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let mut m = crate::analyse::analyse(&d.decls, &mut errors);
        for k in 0..m.functions.len() {
            m.functions[k].lowered = check_function(&m, k, &mut errors);
        }
        (m, errors.into_iter().map(|e| e.to_string()).collect())
    }

    #[test]
    fn a_tail_call_goes_round_again_within_as_many_rounds_as_argument_tuples() {
        let (m, errors) = checked(quote! {
            low(b: Block, n: u8 in 0..=4) -> bool =
                pos(b) == table || (pos(b) != table && low(pos(b), n));
        });
        assert!(errors.is_empty(), "{errors:?}");
        assert!(m.functions[0].recursive);
        let Some(TExpr {
            kind: EKind::Or(_, right),
            ..
        }) = &m.functions[0].lowered
        else {
            panic!("an `||`")
        };
        let EKind::And(_, call) = &right.kind else {
            panic!("an `&&`")
        };
        assert!(matches!(
            call.kind,
            EKind::Call {
                f: 0,
                again: true,
                ..
            }
        ));
        // Three blocks, five levels.
        assert_eq!(rounds(&m, 0), 15);
    }

    #[test]
    fn a_call_of_itself_before_the_result_or_through_another_is_refused() {
        let (_, errors) = checked(quote! {
            low(b: Block) -> bool = !(pos(b) != table && low(b));
        });
        assert_eq!(errors.len(), 1);
        assert!(
            errors[0].contains("before its result is known"),
            "{errors:?}"
        );
        let (m, errors) = checked(quote! {
            a(b: Block) -> bool = level(b) == 0 || c(b) || a(b);
            c(b: Block) -> bool = level(b) == 1 || a(b) || c(b);
        });
        assert_eq!(errors, ["derived function `a` calls itself through `c`; a derived function may call only itself, as its result: unfold the others into it, or make the recursion a task"]);
        assert!(m.functions.iter().all(|f| f.lowered.is_none()));
    }
}
