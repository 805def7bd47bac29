//! Stage 3: method bodies and preconditions, checked and lowered to a control-flow graph.
//!
//! A body becomes blocks of non-suspending operations (locals, tests, ∃-binding) ending in a
//! terminator. Terminators that are steps of the slides' Progress (an assignment, a command, a
//! subtask) suspend the coroutine; the block they continue in is the next program counter.

use crate::analyse::{Callable, Const, IntKind, Model, ParamInfo, SigKind, Storage, Ty};
use crate::error::Reported;
use proc_macro2::Span;
use syn::spanned::Spanned;
use syn::{BinOp, Expr, Ident, Pat, Stmt, UnOp};

mod spin;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CmpOp {
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArithOp {
    Add,
    Sub,
}

/// A typed expression.
#[derive(Clone, Debug)]
pub struct TExpr {
    pub kind: EKind,
    pub ty: Ty,
}

#[derive(Clone, Debug)]
pub enum EKind {
    Const(Const),
    Param(usize),
    Local(usize),
    /// A quantifier's bound variable, by quantifier number.
    Bound(usize),
    Read {
        var: usize,
        args: Vec<TExpr>,
    },
    Rigid {
        rel: usize,
        args: Vec<TExpr>,
    },
    Cmp {
        op: CmpOp,
        a: Box<TExpr>,
        b: Box<TExpr>,
    },
    And(Box<TExpr>, Box<TExpr>),
    Or(Box<TExpr>, Box<TExpr>),
    Not(Box<TExpr>),
    Arith {
        op: ArithOp,
        a: Box<TExpr>,
        b: Box<TExpr>,
    },
    /// ∃ / ∀ over the objects of a type.
    Quant {
        exists: bool,
        bound: usize,
        ty: usize,
        body: Box<TExpr>,
    },
    /// A value checked at run time to lie in `to`; `what` names the receiver.
    Narrow {
        inner: Box<TExpr>,
        to: Ty,
        what: String,
    },
}

#[derive(Clone, Debug)]
pub enum Term {
    Goto(usize),
    If {
        cond: TExpr,
        then: usize,
        els: usize,
    },
    /// `if ∃ l (cond)`: binds local `local` to the first object of `ty` satisfying `cond`.
    IfExists {
        local: usize,
        ty: usize,
        cond: TExpr,
        then: usize,
        els: usize,
    },
    Assign {
        var: usize,
        args: Vec<TExpr>,
        value: TExpr,
        next: usize,
    },
    Command {
        cmd: usize,
        args: Vec<TExpr>,
        next: usize,
    },
    Task {
        task: usize,
        args: Vec<TExpr>,
        next: usize,
    },
    /// `suspend`: the stack stops until the platform resumes it, then goes on at `next`.
    Suspend {
        next: usize,
    },
    /// `wait_until(test)`: go on to `next` if the test holds, else wait (re-tested at each
    /// `Progress`).
    WaitUntil {
        cond: TExpr,
        next: usize,
    },
    /// `concurrent!`: each branch starts at its block; the method continues at `next` when all
    /// of them have ended (each ends with `Done`).
    Concurrent {
        branches: Vec<usize>,
        next: usize,
    },
    Fail,
    Done,
}

#[derive(Clone, Debug)]
pub struct Block {
    pub ops: Vec<(usize, TExpr)>,
    pub term: Term,
}

#[derive(Clone, Debug)]
pub struct Local {
    pub name: Ident,
    pub storage: Storage,
}

/// A method, lowered.
pub struct Lowered {
    pub pre: Option<TExpr>,
    pub stop: Option<TExpr>,
    pub locals: Vec<Local>,
    pub blocks: Vec<Block>,
}

#[derive(Clone)]
enum Binding {
    Param(usize),
    Local(usize),
    Bound(usize),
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
        }
    }

    fn err(&mut self, span: Span, msg: impl std::fmt::Display) {
        self.errors.push(syn::Error::new(span, msg));
    }

    fn lookup(&self, name: &str) -> Option<(Binding, Ty)> {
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

    fn bool_expr(&mut self, e: &Expr) -> R<TExpr> {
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
    fn coerce(&mut self, value: TExpr, to: &Ty, span: Span, what: &str) -> R<TExpr> {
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

    fn args(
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

    fn quantifier(&mut self, exists: bool, call: &syn::ExprCall) -> R<(Ident, usize, Box<Expr>)> {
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
        Ok((pi.ident.clone(), ty, closure.body.clone()))
    }

    fn obj_ty(&self, t: usize) -> Ty {
        let mut set = crate::analyse::ObjSet::default();
        set.types.insert(t);
        Ty::Obj(set)
    }

    fn expr(&mut self, e: &Expr) -> R<TExpr> {
        match e {
            Expr::Paren(p) => self.expr(&p.expr),
            Expr::Group(g) => self.expr(&g.expr),
            Expr::Lit(l) => match &l.lit {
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
            },
            Expr::Path(p) => {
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
                } else {
                    self.err(
                        ident.span(),
                        format!("unknown name `{name}`: not a parameter, local or object"),
                    );
                }
                Err(Reported)
            }
            Expr::Call(call) => {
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
                    Some(Callable::Var(v)) => {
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
                            format!(
                                "command `{name}` is a step, not a value; call it on its own line"
                            )
                        };
                        self.err(fname.span(), msg);
                        Err(Reported)
                    }
                    Some(Callable::Task(_)) => {
                        let msg = if self.in_pre {
                            format!("a precondition cannot refine task `{name}`; a test only reads the state")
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
            Expr::Unary(u) => match u.op {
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
            },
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

    fn binary(&mut self, b: &syn::ExprBinary) -> R<TExpr> {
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
            BinOp::Add(_) | BinOp::Sub(_) => {
                let l = self.expr(&b.left);
                let r = self.expr(&b.right);
                let (l, r) = (l?, r?);
                let (Ty::Int { lo: a0, hi: a1 }, Ty::Int { lo: b0, hi: b1 }) = (&l.ty, &r.ty)
                else {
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
            _ if cmp.is_some() => {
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
                if matches!((&l.ty, &r.ty), (Ty::Obj(_), Ty::Obj(_)))
                    && !self.m.overlap(&l.ty, &r.ty)
                {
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
            _ => {
                self.err(op_span, "this operator is not part of the domain language");
                Err(Reported)
            }
        }
    }

    // ---- statements ----

    fn new_block(&mut self) -> usize {
        self.blocks.push(None);
        self.open.push(Vec::new());
        self.blocks.len() - 1
    }

    fn end(&mut self, b: usize, term: Term) {
        let ops = std::mem::take(&mut self.open[b]);
        self.blocks[b] = Some(Block { ops, term });
    }

    fn new_local(&mut self, name: &Ident, ty: Ty) -> usize {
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
    fn stmts(&mut self, stmts: &[Stmt], cur: usize) -> Option<usize> {
        let mut cur = Some(cur);
        self.scopes.push(Vec::new());
        for (k, s) in stmts.iter().enumerate() {
            let Some(c) = cur else {
                let after = if let Some(Stmt::Expr(Expr::Break(_), _)) =
                    k.checked_sub(1).map(|p| &stmts[p])
                {
                    "`break`"
                } else {
                    "`fail`"
                };
                self.err(
                    s.span(),
                    format!("unreachable: this comes after {after}; remove it"),
                );
                break;
            };
            cur = self.stmt(s, c);
        }
        self.scopes.pop();
        cur
    }

    fn local_ty(&mut self, t: &syn::Type) -> Option<Ty> {
        let syn::Type::Path(p) = t else {
            self.err(
                t.span(),
                "a local's type is an object type, `bool`, `Option<Type>` or an integer type",
            );
            return None;
        };
        let seg = p.path.segments.last()?;
        let name = seg.ident.to_string();
        if let Some((lo, hi)) = IntKind::from_name(&name).map(IntKind::bounds) {
            return Some(Ty::Int { lo, hi });
        }
        if name == "bool" {
            return Some(Ty::Bool);
        }
        if name == "Option" {
            if let syn::PathArguments::AngleBracketed(a) = &seg.arguments {
                if let Some(syn::GenericArgument::Type(inner)) = a.args.first() {
                    let mut ty = self.local_ty(inner)?;
                    if let Ty::Obj(s) = &mut ty {
                        s.nil = true;
                        return Some(ty);
                    }
                }
            }
            self.err(t.span(), "`Option` takes an object type: `Option<Type>`");
            return None;
        }
        match self.m.type_names.get(&name) {
            Some(&ty) => Some(self.obj_ty(ty)),
            None => {
                self.err(seg.ident.span(), format!("unknown object type `{name}`"));
                None
            }
        }
    }

    fn stmt(&mut self, s: &Stmt, cur: usize) -> Option<usize> {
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
                let ty = match annot {
                    Some(t) => match self.local_ty(t) {
                        Some(ty) => ty,
                        None => return Some(cur),
                    },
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
    fn task_step(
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
    fn macro_step(&mut self, mac: &syn::Macro, cur: usize) -> Option<usize> {
        let name = mac
            .path
            .get_ident()
            .map(|i| i.to_string())
            .unwrap_or_default();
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

    fn step(&mut self, e: &Expr, cur: usize) -> Option<usize> {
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
            Expr::Call(call) => {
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
                    None if name == "wait_until" => {
                        let Some(test) = call.args.first().filter(|_| call.args.len() == 1) else {
                            self.err(call.span(), "write `wait_until(test)`");
                            return Some(cur);
                        };
                        let Ok(cond) = self.bool_expr(test) else {
                            return Some(cur);
                        };
                        let next = self.new_block();
                        let wait = self.new_block();
                        self.tests.insert(wait, spin::text(quote::quote!(#test)));
                        self.end(cur, Term::Goto(wait));
                        self.end(wait, Term::WaitUntil { cond, next });
                        Some(next)
                    }
                    None if name == "achieve" => {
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
                                self.err(gname.span(), format!("`{gname}` is not a goal; `achieve` takes a goal declared in `goal!`"));
                                Some(cur)
                            }
                        }
                    }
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
                    Some(Callable::Var(_)) | Some(Callable::Rigid(_)) => {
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
                        self.err(name.span(), format!("unknown command or task `{name}`"));
                        Some(cur)
                    }
                }
            }
            Expr::Assign(a) => self.assign(a, cur),
            Expr::If(i) => {
                let then = self.new_block();
                let els = self.new_block();
                let bound = self.condition(&i.cond, cur, then, els);
                if let Some((name, k, ty)) = bound.clone() {
                    self.scopes.push(vec![(name, Binding::Local(k), ty)]);
                }
                let t_end = self.stmts(&i.then_branch.stmts, then);
                if bound.is_some() {
                    self.scopes.pop();
                }
                let e_end = match i.else_branch.as_ref().map(|(_, e)| &**e) {
                    Some(Expr::Block(b)) => self.stmts(&b.block.stmts, els),
                    Some(e) => self.step(e, els),
                    None => Some(els),
                };
                self.join(&[t_end, e_end])
            }
            Expr::While(w) => {
                let before = self.errors.len();
                let head = self.new_block();
                self.end(cur, Term::Goto(head));
                let body = self.new_block();
                let exit = self.new_block();
                let bound = self.condition(&w.cond, head, body, exit);
                if let Some((name, k, ty)) = bound.clone() {
                    self.scopes.push(vec![(name, Binding::Local(k), ty)]);
                }
                self.loops.push((exit, true));
                if let Some(end) = self.stmts(&w.body.stmts, body) {
                    self.end(end, Term::Goto(head));
                }
                self.loops.pop();
                if bound.is_some() {
                    self.scopes.pop();
                }
                self.check_rounds(head, w.while_token.span, before);
                Some(exit)
            }
            Expr::Loop(l) => {
                let before = self.errors.len();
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
            Expr::Break(b) => {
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
                    None => {
                        self.err(b.span(), "`break` outside of a loop");
                        Some(cur)
                    }
                }
            }
            Expr::Macro(m) => self.macro_step(&m.mac, cur),
            other => {
                self.err(other.span(), "not a step of a method body: expected an assignment, a command, a task, `let`, `if`, `while`, `loop`, `break` or `fail`");
                Some(cur)
            }
        }
    }

    /// Ends `cur` with the test of `cond`; an `exists(|x: T| ...)` condition binds `x` as a
    /// local of the then-branch, which is returned.
    fn condition(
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
        match self.bool_expr(cond) {
            Ok(c) => self.end(cur, Term::If { cond: c, then, els }),
            Err(Reported) => self.end(cur, Term::Goto(els)),
        }
        None
    }

    /// Rejects the loop starting at `head` (keyword at `keyword`) if a round can pass no
    /// step. Skipped when its body already has errors (`errors_before`): a test that did not
    /// check is lowered as a jump, and the loop would look empty.
    fn check_rounds(&mut self, head: usize, keyword: Span, errors_before: usize) {
        if self.errors.len() != errors_before {
            return;
        }
        if let Some(path) = spin::round_without_step(&self.blocks, &self.tests, head) {
            self.err(keyword, spin::message(&path));
        }
    }

    fn join(&mut self, ends: &[Option<usize>]) -> Option<usize> {
        if ends.iter().all(Option::is_none) {
            return None;
        }
        let join = self.new_block();
        for e in ends.iter().flatten() {
            self.end(*e, Term::Goto(join));
        }
        Some(join)
    }

    /// `x(args) = value` with `x` a state variable: checked, and its parts typed.
    fn var_assignment(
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
                self.err(name.span(), format!("unknown state variable `{name}`"));
                None
            }
        }
    }

    fn assign(&mut self, a: &syn::ExprAssign, cur: usize) -> Option<usize> {
        match &*a.left {
            Expr::Path(p) => {
                let Some(ident) = p.path.get_ident() else {
                    self.err(p.span(), "expected a local or a state variable");
                    return Some(cur);
                };
                match self.lookup(&ident.to_string()) {
                    Some((Binding::Local(k), ty)) => {
                        let Ok(v) = self.expr(&a.right) else { return Some(cur) };
                        let Ok(v) = self.coerce(v, &ty, a.right.span(), &format!("local `{ident}`")) else { return Some(cur) };
                        self.open[cur].push((k, v));
                    }
                    Some((Binding::Param(_), _)) => self.err(ident.span(), format!("cannot assign to parameter `{ident}`; parameters are fixed when the method instance is chosen")),
                    Some((Binding::Bound(_), _)) => self.err(ident.span(), format!("cannot assign to `{ident}`, the variable of a quantifier")),
                    None => self.err(ident.span(), format!("unknown local `{ident}`; declare it with `let {ident} = ...;`")),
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

/// A command's descriptive model, checked: its precondition and its effects (assignments to
/// state variables, evaluated together in the state before the command).
pub struct LoweredModel {
    pub pre: Option<TExpr>,
    pub effects: Vec<(usize, Vec<TExpr>, TExpr)>,
}

/// Checks and lowers the model of command `index`, if it has one.
pub fn lower_model(m: &Model, index: usize, errors: &mut Vec<syn::Error>) -> Option<LoweredModel> {
    let cmd = &m.commands[index];
    if cmd.pre.is_none() && cmd.eff.is_none() {
        return None;
    }
    let mut l = Lower::new(m, &cmd.params);
    let pre = cmd.pre.as_ref().and_then(|p| l.bool_expr(p).ok());
    let mut effects = Vec::new();
    for stmt in cmd.eff.iter().flatten() {
        match stmt {
            Stmt::Expr(Expr::Assign(a), _) => match &*a.left {
                Expr::Call(call) => effects.extend(l.var_assignment(call, &a.right)),
                other => l.err(other.span(), "an effect assigns a state variable: `x(args) = value`"),
            },
            other => l.err(other.span(), "an effect is an assignment `x(args) = value;`; commands, tasks and control do not belong in a model"),
        }
    }
    errors.append(&mut l.errors);
    Some(LoweredModel { pre, effects })
}

/// The longest chain of tasks the bodies can nest without repeating one, counted in entries:
/// the least `DEPTH` a stack needs before recursion starts. `Rae` checks it at compile time.
pub fn min_depth(m: &Model, lowered: &[Lowered]) -> usize {
    let n = m.tasks.len();
    let mut edges = vec![std::collections::BTreeSet::new(); n];
    for (mi, l) in m.methods.iter().zip(lowered) {
        for b in &l.blocks {
            if let Term::Task { task, .. } = b.term {
                edges[mi.target].insert(task);
            }
        }
    }
    fn longest(
        t: usize,
        edges: &[std::collections::BTreeSet<usize>],
        seen: &mut Vec<bool>,
    ) -> usize {
        seen[t] = true;
        let mut below = 0;
        for &u in &edges[t] {
            if !seen[u] {
                below = below.max(longest(u, edges, seen));
            }
        }
        seen[t] = false;
        1 + below
    }
    let min_depth = |t| longest(t, &edges, &mut vec![false; n]);
    (0..n).map(min_depth).max().unwrap_or(1)
}

/// Checks and lowers method `index` of the model.
pub fn lower(m: &Model, index: usize, errors: &mut Vec<syn::Error>) -> Lowered {
    let method = &m.methods[index];
    let mut l = Lower::new(m, &method.params);
    let pre = method.pre.as_ref().and_then(|p| l.bool_expr(p).ok());
    let stop = method.stop.as_ref().and_then(|p| l.bool_expr(p).ok());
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
