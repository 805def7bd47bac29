//! Checking of operators: `!`, `-`, `&&`, `||`, arithmetic and comparisons, with their ranges.

use super::*;
use crate::analyse::{Const, Ty};
use proc_macro2::Span;
use syn::spanned::Spanned;
use syn::{BinOp, UnOp};

impl Lower<'_> {
    /// `!test` and `-value`.
    pub(super) fn unary(&mut self, u: &syn::ExprUnary) -> R<TExpr> {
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
                // The right side is tested only when the left is true (`&&`) or false (`||`).
                let mark = self.assume(self.facts_of(&b.left, matches!(b.op, BinOp::And(_))));
                let r = self.bool_expr(&b.right);
                self.restore(mark);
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
    pub(super) fn arith(&mut self, b: &syn::ExprBinary, op_span: Span) -> R<TExpr> {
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
    pub(super) fn comparison(
        &mut self,
        b: &syn::ExprBinary,
        op_span: Span,
        cmp: Option<CmpOp>,
    ) -> R<TExpr> {
        let op = cmp.unwrap_or(CmpOp::Eq);
        self.cmp_facts.remove(&narrow::node_id(b));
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
        self.settled_comparison(b, op, &l, &r);
        self.record_comparison(b, op, &l, &r);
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
    pub(super) fn constant_comparison(&self, op: CmpOp, l: &TExpr, r: &TExpr) -> Option<String> {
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
            (None, None) => return self.ordered_ranges(op, &l.ty, &r.ty),
            (Some(_), Some(_)) => return None,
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

    /// An ordering between two integer ranges whose outcome the ranges fix: one lies wholly
    /// below (or at) the other.
    fn ordered_ranges(&self, op: CmpOp, l: &Ty, r: &Ty) -> Option<String> {
        let (Ty::Int { lo: a0, hi: a1 }, Ty::Int { lo: b0, hi: b1 }) = (l, r) else {
            return None;
        };
        let (always_true, always_false) = match op {
            CmpOp::Lt => (a1 < b0, a0 >= b1),
            CmpOp::Le => (a1 <= b0, a0 > b1),
            CmpOp::Gt => (a0 > b1, a1 <= b0),
            CmpOp::Ge => (a0 >= b1, a1 < b0),
            CmpOp::Eq | CmpOp::Ne => (false, false),
        };
        if !always_true && !always_false {
            return None;
        }
        let side = if a1 <= b0 {
            "at or below"
        } else {
            "at or above"
        };
        Some(format!(
            "{} lies wholly {side} {}, so this test is always {always_true}; compare values whose ranges overlap",
            self.m.describe(l),
            self.m.describe(r),
        ))
    }
}
