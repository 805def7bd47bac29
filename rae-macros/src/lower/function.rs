//! Derived functions: each is checked once on its own, then inlined at every call, its
//! parameters bound to the arguments. Inlining keeps them pure (a body is one expression, so
//! it has no steps) and bounded (a call of a function being expanded is refused, so there is
//! no recursion), and counts their work in the caller's `MAX_RESUME_OPS`.

use super::*;
use crate::analyse::Ty;
use syn::spanned::Spanned;
use syn::Ident;

impl Lower<'_> {
    /// A call `f(args)` of derived function `f`, inlined.
    pub(super) fn call_function(
        &mut self,
        call: &syn::ExprCall,
        fname: &Ident,
        f: usize,
    ) -> R<TExpr> {
        let m = self.m;
        let func = &m.functions[f];
        if let Some(k) = self.expanding.iter().position(|&g| g == f) {
            let chain: Vec<String> = self.expanding[k..]
                .iter()
                .map(|&g| format!("`{}`", m.functions[g].name))
                .collect();
            let cycle = self.expanding[k..].to_vec();
            self.recursion.push((cycle, syn::Error::new(
                fname.span(),
                format!("derived function `{}` calls itself (through {}); a derived function may not recurse: unfold it, or make the recursion a task", func.name, chain.join(" -> ")),
            )));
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

/// Checks derived function `k` on its own: its body, its range, no recursion.
pub fn check_function(m: &Model, k: usize, errors: &mut Vec<syn::Error>) {
    let func = &m.functions[k];
    let mut l = Lower::new(m, &func.params);
    l.expanding.push(k);
    let body = l.expr(&func.body);
    if let Ok(body) = body {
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
    errors.append(&mut l.errors);
    // The same recursion is found from every function on its cycle: report it once, from the
    // first of them.
    let first = l
        .recursion
        .into_iter()
        .find(|(cycle, _)| cycle.first() == Some(&k) && cycle.iter().all(|&g| g >= k));
    errors.extend(first.map(|(_, e)| e));
}
