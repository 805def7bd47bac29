//! Checking: names resolved against the model, expressions typed against their ranges.

use super::*;
use crate::analyse::{Callable, Const, ParamInfo, Ty};
use proc_macro2::Span;
use syn::spanned::Spanned;
use syn::{Expr, Ident, Pat};

impl Lower<'_> {
    pub(super) fn lookup(&self, name: &str) -> Option<(Binding, Ty)> {
        for scope in self.scopes.iter().rev() {
            if let Some((_, b, t)) = scope.iter().rev().find(|(n, _, _)| n == name) {
                return Some((b.clone(), t.clone()));
            }
        }
        self.params
            .iter()
            .position(|p| p.name == name)
            .map(|j| (Binding::Param(j), self.params[j].ty.clone()))
    }

    /// The names in scope: locals, quantified variables and parameters, innermost first.
    pub(super) fn names_in_scope(&self) -> Vec<String> {
        let mut out: Vec<String> = self
            .scopes
            .iter()
            .rev()
            .flat_map(|s| s.iter().rev().map(|(n, _, _)| n.clone()))
            .collect();
        out.extend(self.params.iter().map(|p| p.name.to_string()));
        out
    }

    /// "Did you mean" for a name used as a value: what is in scope, the objects and `nil`.
    fn value_hint(&self, name: &str) -> String {
        let scope = self.names_in_scope();
        let objects = self.m.object_names.keys().map(String::as_str);
        let all = scope
            .iter()
            .map(String::as_str)
            .chain(objects)
            .chain(["nil"]);
        crate::suggest::hint(name, all)
    }

    pub(super) fn bool_expr(&mut self, e: &Expr) -> R<TExpr> {
        let t = self.expr(e)?;
        if t.ty != Ty::Bool {
            self.err(
                e.span(),
                format!("expected a test (bool), found {}", self.m.describe(&t.ty)),
            );
            return Err(Reported);
        }
        Ok(t)
    }

    /// Checks that `value` can go where `to` is expected: statically inside, or checked at run
    /// time where the ranges overlap; an error where they cannot meet.
    pub(super) fn coerce(&mut self, value: TExpr, to: &Ty, span: Span, what: &str) -> R<TExpr> {
        if self.m.subset(&value.ty, to) {
            return Ok(value);
        }
        if !self.m.overlap(&value.ty, to) {
            let shown = match &value.kind {
                EKind::Const(Const::Int(v)) => format!(
                    "`{v}` is outside the range of {what} ({})",
                    self.m.describe(to)
                ),
                _ => format!(
                    "{what} takes {}, found {}",
                    self.m.describe(to),
                    self.m.describe(&value.ty)
                ),
            };
            self.err(span, shown);
            return Err(Reported);
        }
        Ok(TExpr {
            ty: to.clone(),
            kind: EKind::Narrow {
                inner: Box::new(value),
                to: to.clone(),
                what: what.to_string(),
            },
        })
    }

    pub(super) fn args(
        &mut self,
        name: &Ident,
        params: &[ParamInfo],
        args: &syn::punctuated::Punctuated<Expr, syn::Token![,]>,
        span: Span,
        kind: &str,
        narrow: bool,
    ) -> R<Vec<TExpr>> {
        if args.len() != params.len() {
            let p = params.len();
            self.err(
                span,
                format!(
                    "{kind} `{name}` takes {p} argument{}, found {}",
                    if p == 1 { "" } else { "s" },
                    args.len()
                ),
            );
            return Err(Reported);
        }
        let mut out = Vec::new();
        let mut failed = false;
        for (a, p) in args.iter().zip(params) {
            let Ok(mut v) = self.expr(a) else {
                failed = true;
                continue;
            };
            let what = format!("parameter `{}` of {kind} `{name}`", p.name);
            if !narrow {
                if let Some(t) = self.assumed(a) {
                    v.ty = t;
                }
                if let Some((extra, value)) = self
                    .outside(&v.ty, &p.ty)
                    .filter(|_| self.m.overlap(&v.ty, &p.ty))
                {
                    let text = spin::text(quote::quote!(#a));
                    let test = match value {
                        Some(value) => format!(
                            "`if {text} != {value} {{ ... }}` or `{text} != {value} && ...`"
                        ),
                        None => format!("`if {text} == ... {{ ... }}` with a value it must be"),
                    };
                    let again = if self.forgotten.contains(&text) {
                        " (a test made before a step no longer holds after it: the step may have changed it; test again after the step)"
                    } else {
                        ""
                    };
                    self.err(a.span(), format!("`{text}` may be {extra}, which {what} does not take ({}): a read with it would fail; test it first, e.g. {test}{again}", self.m.describe(&p.ty)));
                    failed = true;
                    continue;
                }
            }
            if narrow {
                match self.coerce(v, &p.ty, a.span(), &what) {
                    Ok(v) => out.push(v),
                    Err(Reported) => failed = true,
                }
            } else if self.m.overlap(&v.ty, &p.ty) {
                out.push(v);
            } else {
                self.err(
                    a.span(),
                    format!(
                        "{what} takes {}, found {}",
                        self.m.describe(&p.ty),
                        self.m.describe(&v.ty)
                    ),
                );
                failed = true;
            }
        }
        if failed {
            Err(Reported)
        } else {
            Ok(out)
        }
    }

    pub(super) fn quantifier(
        &mut self,
        exists: bool,
        call: &syn::ExprCall,
    ) -> R<(Ident, usize, Box<Expr>)> {
        let word = if exists { "exists" } else { "forall" };
        let closure = match (call.args.len(), call.args.first()) {
            (1, Some(Expr::Closure(c))) if c.inputs.len() == 1 => c,
            _ => {
                self.err(
                    call.span(),
                    format!("write a quantifier as `{word}(|x: Type| test)`"),
                );
                return Err(Reported);
            }
        };
        let Pat::Type(pt) = &closure.inputs[0] else {
            self.err(
                closure.inputs[0].span(),
                format!("the variable of `{word}` needs its type: `|x: Type|`"),
            );
            return Err(Reported);
        };
        let Pat::Ident(pi) = &*pt.pat else {
            self.err(pt.pat.span(), "expected a variable name");
            return Err(Reported);
        };
        let ty = match &*pt.ty {
            syn::Type::Path(p) => p
                .path
                .get_ident()
                .and_then(|i| self.m.type_names.get(&i.to_string()).copied()),
            _ => None,
        };
        let Some(ty) = ty else {
            let written = match &*pt.ty {
                syn::Type::Path(p) => p.path.get_ident().map(ToString::to_string),
                _ => None,
            };
            let types = self.m.type_names.keys().map(String::as_str);
            let hint = crate::suggest::hint(written.as_deref().unwrap_or(""), types);
            self.err(
                pt.ty.span(),
                format!("`{word}` ranges over an object type declared in `state!`{hint}"),
            );
            return Err(Reported);
        };
        if self
            .lookup(&pi.ident.to_string())
            .is_some_and(|(b, _)| matches!(b, Binding::Param(_)))
        {
            self.err(
                pi.ident.span(),
                format!("`{}` shadows a parameter; rename it", pi.ident),
            );
            return Err(Reported);
        }
        if self.m.object_names.contains_key(&pi.ident.to_string()) {
            self.err(
                pi.ident.span(),
                format!(
                    "`{}` would hide the object `{}`; rename the bound variable",
                    pi.ident, pi.ident
                ),
            );
            return Err(Reported);
        }
        Ok((pi.ident.clone(), ty, closure.body.clone()))
    }

    pub(super) fn obj_ty(&self, t: usize) -> Ty {
        let mut set = crate::analyse::ObjSet::default();
        set.types.insert(t);
        Ty::Obj(set)
    }

    pub(super) fn expr(&mut self, e: &Expr) -> R<TExpr> {
        match e {
            Expr::Paren(p) => self.expr(&p.expr),
            Expr::Group(g) => self.expr(&g.expr),
            Expr::Lit(l) => self.literal(l),
            Expr::Path(p) => self.path_expr(p),
            Expr::Call(call) => self.call_expr(call),
            Expr::Unary(u) => self.unary(u),
            Expr::Binary(b) => self.binary(b),
            Expr::Assign(a) => {
                let msg = if self.in_pre {
                    "a precondition cannot assign; a test only reads the state"
                } else {
                    "an assignment is a step: write it on its own line"
                };
                self.err(a.eq_token.span(), msg);
                Err(Reported)
            }
            Expr::Macro(m) => {
                self.err(m.span(), "macros are not part of a test");
                Err(Reported)
            }
            other => {
                self.err(
                    other.span(),
                    "this expression is not part of the domain language",
                );
                Err(Reported)
            }
        }
    }

    /// A literal: `true`, `false` or an integer.
    fn literal(&mut self, l: &syn::ExprLit) -> R<TExpr> {
        match &l.lit {
            syn::Lit::Bool(b) => Ok(TExpr {
                kind: EKind::Const(Const::Bool(b.value)),
                ty: Ty::Bool,
            }),
            syn::Lit::Int(i) => {
                let v: i64 = i.base10_parse().map_err(|e| {
                    self.errors.push(e);
                    Reported
                })?;
                if v > i32::MAX as i64 {
                    self.err(i.span(), "integer literal does not fit in i32");
                    return Err(Reported);
                }
                Ok(TExpr {
                    kind: EKind::Const(Const::Int(v)),
                    ty: Ty::Int { lo: v, hi: v },
                })
            }
            other => {
                self.err(
                    other.span(),
                    "only integers and `true`/`false` are literals in a domain",
                );
                Err(Reported)
            }
        }
    }

    /// A name: a parameter, a local, a bound variable, an object or `nil`.
    fn path_expr(&mut self, p: &syn::ExprPath) -> R<TExpr> {
        let Some(ident) = p.path.get_ident() else {
            self.err(p.span(), "expected a name");
            return Err(Reported);
        };
        let name = ident.to_string();
        if let Some((b, ty)) = self.lookup(&name) {
            let kind = match b {
                Binding::Param(j) => EKind::Param(j),
                Binding::Local(k) => EKind::Local(k),
                Binding::Bound(q) => EKind::Bound(q),
                Binding::Value(v) => v.kind,
            };
            return Ok(TExpr { kind, ty });
        }
        if name == "nil" {
            let set = crate::analyse::ObjSet {
                nil: true,
                ..Default::default()
            };
            return Ok(TExpr {
                kind: EKind::Const(Const::Obj(0)),
                ty: Ty::Obj(set),
            });
        }
        if let Some(&id) = self.m.object_names.get(&name) {
            let obj = &self.m.objects[id as usize - 1];
            let ty = match obj.ty {
                Some(t) => self.obj_ty(t),
                None => {
                    let mut set = crate::analyse::ObjSet::default();
                    set.syms.insert(id);
                    Ty::Obj(set)
                }
            };
            return Ok(TExpr {
                kind: EKind::Const(Const::Obj(id)),
                ty,
            });
        }
        if name == "fail" {
            self.err(ident.span(), "`fail` is a step of a body, not a value");
        } else if let Some(c) = self.m.callables.get(&name) {
            let what = match c {
                Callable::Var(_) => "state variable",
                Callable::Rigid(_) => "relation",
                Callable::Command(_) => "command",
                Callable::Task(_) => "task",
                Callable::Function(_) => "derived function",
            };
            self.err(
                ident.span(),
                format!("{what} `{name}` needs its arguments: `{name}(...)`"),
            );
        } else if self.locals.iter().any(|l| l.name == name) {
            self.err(
                ident.span(),
                format!("local `{name}` is out of scope here: it was declared in a block that has ended; declare it before that block"),
            );
        } else {
            self.err(
                ident.span(),
                format!(
                    "unknown name `{name}`: not a parameter, local or object{}",
                    self.value_hint(&name)
                ),
            );
        }
        Err(Reported)
    }

    /// A call in an expression: a state variable, a rigid relation or a quantifier.
    fn call_expr(&mut self, call: &syn::ExprCall) -> R<TExpr> {
        let Expr::Path(fp) = &*call.func else {
            self.err(
                call.func.span(),
                "expected the name of a state variable or relation",
            );
            return Err(Reported);
        };
        let Some(fname) = fp.path.get_ident() else {
            self.err(
                call.func.span(),
                "expected the name of a state variable or relation",
            );
            return Err(Reported);
        };
        let name = fname.to_string();
        if name == "exists" || name == "forall" {
            let exists = name == "exists";
            let (var, ty, body) = self.quantifier(exists, call)?;
            let q = self.quants;
            self.quants += 1;
            let vty = self.obj_ty(ty);
            self.scopes
                .push(vec![(var.to_string(), Binding::Bound(q), vty)]);
            let body = self.bool_expr(&body);
            self.scopes.pop();
            return Ok(TExpr {
                kind: EKind::Quant {
                    exists,
                    bound: q,
                    ty,
                    body: Box::new(body?),
                },
                ty: Ty::Bool,
            });
        }
        match self.m.callables.get(&name).copied() {
            Some(Callable::Var(v)) => self.read_var(call, fname, v),
            Some(Callable::Rigid(r)) => {
                let rel = &self.m.rigids[r];
                let args = self.args(
                    fname,
                    &rel.params,
                    &call.args,
                    call.span(),
                    "relation",
                    false,
                )?;
                Ok(TExpr {
                    kind: EKind::Rigid { rel: r, args },
                    ty: Ty::Bool,
                })
            }
            Some(Callable::Function(f)) => self.call_function(call, fname, f),
            Some(Callable::Command(_)) => self.step_as_value(fname, "trigger command"),
            Some(Callable::Task(_)) => self.step_as_value(fname, "refine task"),
            None => {
                let readable = self.m.names(|c| {
                    matches!(
                        c,
                        Callable::Var(_) | Callable::Rigid(_) | Callable::Function(_)
                    )
                });
                let hint =
                    crate::suggest::hint(&name, readable.into_iter().chain(["exists", "forall"]));
                self.err(
                    fname.span(),
                    format!("unknown state variable or relation `{name}`{hint}"),
                );
                Err(Reported)
            }
        }
    }

    /// A read of state variable `v`, its arguments checked.
    fn read_var(&mut self, call: &syn::ExprCall, fname: &Ident, v: usize) -> R<TExpr> {
        let var = &self.m.vars[v];
        let args = self.args(
            fname,
            &var.params,
            &call.args,
            call.span(),
            "state variable",
            false,
        )?;
        Ok(TExpr {
            kind: EKind::Read { var: v, args },
            ty: var.ty.clone(),
        })
    }

    /// A command or task called where a value is expected.
    fn step_as_value(&mut self, fname: &Ident, does: &str) -> R<TExpr> {
        let what = if !self.expanding.is_empty() {
            Some("a derived function")
        } else if self.in_pre {
            Some("a precondition")
        } else {
            None
        };
        let msg = match what {
            Some(what) => format!("{what} cannot {does} `{fname}`; a test only reads the state"),
            None => {
                let kind = does.split(' ').nth(1).unwrap_or("step");
                format!("{kind} `{fname}` is a step, not a value; call it on its own line")
            }
        };
        self.err(fname.span(), msg);
        Err(Reported)
    }
}
