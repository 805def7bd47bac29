//! Checking: names resolved against the model, expressions typed against their ranges.

use super::*;
use crate::analyse::{Callable, Const, ParamInfo, Ty};
use proc_macro2::Span;
use syn::spanned::Spanned;
use syn::{BinOp, Expr, Ident, Pat, UnOp};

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
            let Ok(v) = self.expr(a) else {
                failed = true;
                continue;
            };
            let what = format!("parameter `{}` of {kind} `{name}`", p.name);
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
            self.err(
                pt.ty.span(),
                format!("`{word}` ranges over an object type declared in `state!`"),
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
                format!("unknown name `{name}`: not a parameter, local or object"),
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
            Some(Callable::Command(_)) => {
                let msg = if self.in_pre {
                    format!("a precondition cannot trigger command `{name}`; a test only reads the state")
                } else {
                    format!("command `{name}` is a step, not a value; call it on its own line")
                };
                self.err(fname.span(), msg);
                Err(Reported)
            }
            Some(Callable::Task(_)) => {
                let msg = if self.in_pre {
                    format!(
                        "a precondition cannot refine task `{name}`; a test only reads the state"
                    )
                } else {
                    format!("task `{name}` is a step, not a value; call it on its own line")
                };
                self.err(fname.span(), msg);
                Err(Reported)
            }
            None => {
                self.err(
                    fname.span(),
                    format!("unknown state variable or relation `{name}`"),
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

    /// `!test` and `-value`.
    fn unary(&mut self, u: &syn::ExprUnary) -> R<TExpr> {
        match u.op {
            UnOp::Not(_) => {
                let a = self.bool_expr(&u.expr)?;
                Ok(TExpr {
                    kind: EKind::Not(Box::new(a)),
                    ty: Ty::Bool,
                })
            }
            UnOp::Neg(_) => {
                let a = self.expr(&u.expr)?;
                let Ty::Int { lo, hi } = a.ty else {
                    self.err(u.span(), "only integers can be negated");
                    return Err(Reported);
                };
                let zero = TExpr {
                    kind: EKind::Const(Const::Int(0)),
                    ty: Ty::Int { lo: 0, hi: 0 },
                };
                if let EKind::Const(Const::Int(v)) = a.kind {
                    return Ok(TExpr {
                        kind: EKind::Const(Const::Int(-v)),
                        ty: Ty::Int { lo: -v, hi: -v },
                    });
                }
                Ok(TExpr {
                    kind: EKind::Arith {
                        op: ArithOp::Sub,
                        a: Box::new(zero),
                        b: Box::new(a),
                    },
                    ty: Ty::Int { lo: -hi, hi: -lo },
                })
            }
            _ => {
                self.err(u.span(), "this operator is not part of the domain language");
                Err(Reported)
            }
        }
    }

    pub(super) fn binary(&mut self, b: &syn::ExprBinary) -> R<TExpr> {
        let op_span = b.op.span();
        let cmp = match b.op {
            BinOp::Eq(_) => Some(CmpOp::Eq),
            BinOp::Ne(_) => Some(CmpOp::Ne),
            BinOp::Lt(_) => Some(CmpOp::Lt),
            BinOp::Le(_) => Some(CmpOp::Le),
            BinOp::Gt(_) => Some(CmpOp::Gt),
            BinOp::Ge(_) => Some(CmpOp::Ge),
            _ => None,
        };
        match b.op {
            BinOp::And(_) | BinOp::Or(_) => {
                let l = self.bool_expr(&b.left);
                let r = self.bool_expr(&b.right);
                let (l, r) = (Box::new(l?), Box::new(r?));
                let kind = if matches!(b.op, BinOp::And(_)) {
                    EKind::And(l, r)
                } else {
                    EKind::Or(l, r)
                };
                Ok(TExpr { kind, ty: Ty::Bool })
            }
            BinOp::Add(_) | BinOp::Sub(_) => self.arith(b, op_span),
            _ if cmp.is_some() => self.comparison(b, op_span, cmp),
            _ => {
                self.err(op_span, "this operator is not part of the domain language");
                Err(Reported)
            }
        }
    }

    /// `+` and `-`: the result's range from the operands' ranges.
    fn arith(&mut self, b: &syn::ExprBinary, op_span: Span) -> R<TExpr> {
        let l = self.expr(&b.left);
        let r = self.expr(&b.right);
        let (l, r) = (l?, r?);
        let (Ty::Int { lo: a0, hi: a1 }, Ty::Int { lo: b0, hi: b1 }) = (&l.ty, &r.ty) else {
            self.err(
                op_span,
                format!(
                    "arithmetic takes integers, found {} and {}",
                    self.m.describe(&l.ty),
                    self.m.describe(&r.ty)
                ),
            );
            return Err(Reported);
        };
        let (op, ty) = if matches!(b.op, BinOp::Add(_)) {
            (
                ArithOp::Add,
                Ty::Int {
                    lo: a0 + b0,
                    hi: a1 + b1,
                },
            )
        } else {
            (
                ArithOp::Sub,
                Ty::Int {
                    lo: a0 - b1,
                    hi: a1 - b0,
                },
            )
        };
        Ok(TExpr {
            kind: EKind::Arith {
                op,
                a: Box::new(l),
                b: Box::new(r),
            },
            ty,
        })
    }

    /// A comparison; `<` and the like only between integers, `==` between values that can meet.
    fn comparison(&mut self, b: &syn::ExprBinary, op_span: Span, cmp: Option<CmpOp>) -> R<TExpr> {
        let op = cmp.unwrap_or(CmpOp::Eq);
        let l = self.expr(&b.left);
        let r = self.expr(&b.right);
        let (l, r) = (l?, r?);
        let ordered = !matches!(op, CmpOp::Eq | CmpOp::Ne);
        let ok = match (&l.ty, &r.ty) {
            (Ty::Int { .. }, Ty::Int { .. }) => true,
            (Ty::Bool, Ty::Bool) | (Ty::Obj(_), Ty::Obj(_)) if !ordered => true,
            _ => false,
        };
        if !ok {
            let msg = if !ordered
                || matches!((&l.ty, &r.ty), (Ty::Int { .. }, _) | (_, Ty::Int { .. }))
            {
                format!(
                    "cannot compare {} with {}",
                    self.m.describe(&l.ty),
                    self.m.describe(&r.ty)
                )
            } else {
                format!(
                    "`<`, `>`, `<=` and `>=` compare integers, found {} and {}",
                    self.m.describe(&l.ty),
                    self.m.describe(&r.ty)
                )
            };
            self.err(op_span, msg);
            return Err(Reported);
        }
        if let Some(msg) = self.constant_comparison(op, &l, &r) {
            self.err(op_span, msg);
            return Err(Reported);
        }
        if matches!((&l.ty, &r.ty), (Ty::Obj(_), Ty::Obj(_))) && !self.m.overlap(&l.ty, &r.ty) {
            self.err(
                op_span,
                format!(
                    "cannot compare {} with {}: no value is both",
                    self.m.describe(&l.ty),
                    self.m.describe(&r.ty)
                ),
            );
            return Err(Reported);
        }
        Ok(TExpr {
            kind: EKind::Cmp {
                op,
                a: Box::new(l),
                b: Box::new(r),
            },
            ty: Ty::Bool,
        })
    }

    /// Why an integer comparison always has the same outcome, if it does: ranges that cannot
    /// meet under `==` and `!=`, or an ordering against a constant outside the other side's
    /// range.
    fn constant_comparison(&self, op: CmpOp, l: &TExpr, r: &TExpr) -> Option<String> {
        let (Ty::Int { lo: a0, hi: a1 }, Ty::Int { lo: b0, hi: b1 }) = (&l.ty, &r.ty) else {
            return None;
        };
        let (a0, a1, b0, b1) = (*a0, *a1, *b0, *b1);
        if matches!(op, CmpOp::Eq | CmpOp::Ne) {
            if a1 >= b0 && b1 >= a0 {
                return None;
            }
            let outcome = if op == CmpOp::Eq { "false" } else { "true" };
            return Some(format!(
                "cannot compare {} with {}: no value is both, so the test is always {outcome}",
                self.m.describe(&l.ty),
                self.m.describe(&r.ty)
            ));
        }
        let constant = |e: &TExpr| match e.kind {
            EKind::Const(Const::Int(v)) => Some(v),
            _ => None,
        };
        let (value, other, range) = match (constant(l), constant(r)) {
            (None, Some(v)) => (v, &l.ty, (a0, a1)),
            (Some(v), None) => (v, &r.ty, (b0, b1)),
            _ => return None,
        };
        if value >= range.0 && value <= range.1 {
            return None;
        }
        let holds = match op {
            CmpOp::Lt => a1 < b0,
            CmpOp::Le => a1 <= b0,
            CmpOp::Gt => a0 > b1,
            CmpOp::Ge => a0 >= b1,
            CmpOp::Eq | CmpOp::Ne => false,
        };
        Some(format!(
            "`{value}` is outside {}, so this test is always {holds}; compare with a value in the range",
            self.m.describe(other)
        ))
    }
}
