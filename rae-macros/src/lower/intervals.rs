//! Integer values as intervals: what the tests known to hold (`battery(r) < 30` from a
//! `pre:`, `n >= 2` from an `if`) and arithmetic (`battery(r) - 5`) say about an integer's
//! bounds, so that a test the bounds rule out (`battery(r) == 100` there) is found false.
//!
//! An integer value starts at its range; each known test that compares it (or it plus or minus
//! a constant) with a value whose bounds are known narrows it; a sum or difference is bounded
//! by its parts. A value out of its range fails its step when it runs (arithmetic never wraps),
//! so the bounds hold wherever a step went on. What can only be over-approximated (a product of
//! tests, a disjunction among the known tests) is left out, so the bounds are sound: a test
//! they rule out is false in every state the tests allow.

use super::*;
use crate::analyse::Const;

/// Inclusive bounds; `lo > hi` is empty (the tests cannot hold together).
pub(super) type Iv = (i64, i64);

/// How deep a comparison with another non-constant value is followed for its bounds.
const DEPTH: u8 = 3;

fn key(e: &TExpr) -> String {
    format!("{:?}", e.kind)
}

fn meet(a: Iv, b: Iv) -> Iv {
    (a.0.max(b.0), a.1.min(b.1))
}

fn empty(a: Iv) -> bool {
    a.0 > a.1
}

/// `op` with its sides swapped: `a < b` is `b > a`.
fn flip(op: CmpOp) -> CmpOp {
    match op {
        CmpOp::Lt => CmpOp::Gt,
        CmpOp::Le => CmpOp::Ge,
        CmpOp::Gt => CmpOp::Lt,
        CmpOp::Ge => CmpOp::Le,
        o => o,
    }
}

/// The test that holds where `a op b` does not.
fn negate(op: CmpOp) -> CmpOp {
    match op {
        CmpOp::Eq => CmpOp::Ne,
        CmpOp::Ne => CmpOp::Eq,
        CmpOp::Lt => CmpOp::Ge,
        CmpOp::Le => CmpOp::Gt,
        CmpOp::Gt => CmpOp::Le,
        CmpOp::Ge => CmpOp::Lt,
    }
}

/// A comparison in `fact`, negation pushed in: `(op, a, b)`.
fn comparison(fact: &TExpr) -> Option<(CmpOp, &TExpr, &TExpr)> {
    match &fact.kind {
        EKind::Cmp { op, a, b } => Some((*op, a, b)),
        EKind::Not(x) => match &x.kind {
            EKind::Cmp { op, a, b } => Some((negate(*op), a, b)),
            _ => None,
        },
        _ => None,
    }
}

/// `x` as `base + k` for a constant `k`: the base's key and `k`.
fn offset(x: &TExpr) -> (String, i64) {
    if let EKind::Arith { op, a, b } = &x.kind {
        if let EKind::Const(Const::Int(k)) = b.kind {
            let (base, k0) = offset(a);
            let k = if *op == ArithOp::Add { k } else { -k };
            return (base, k0.saturating_add(k));
        }
    }
    (key(x), 0)
}

/// The bounds of integer value `e` where every test of `facts` holds; `None` for a value that is
/// not an integer.
pub(super) fn bounds(e: &TExpr, facts: &[&TExpr]) -> Option<Iv> {
    bounds_at(e, facts, DEPTH)
}

fn bounds_at(e: &TExpr, facts: &[&TExpr], depth: u8) -> Option<Iv> {
    match &e.kind {
        EKind::Const(Const::Int(c)) => return Some((*c, *c)),
        EKind::Arith { op, a, b } => {
            let (x, y) = (bounds_at(a, facts, depth)?, bounds_at(b, facts, depth)?);
            let iv = match op {
                ArithOp::Add => (x.0.saturating_add(y.0), x.1.saturating_add(y.1)),
                ArithOp::Sub => (x.0.saturating_sub(y.1), x.1.saturating_sub(y.0)),
            };
            return Some(narrowed(e, iv, facts, depth));
        }
        EKind::Narrow { inner, to, .. } => {
            let iv = bounds_at(inner, facts, depth)?;
            return Some(match to {
                Ty::Int { lo, hi } => meet(iv, (*lo, *hi)),
                _ => iv,
            });
        }
        _ => {}
    }
    let Ty::Int { lo, hi } = e.ty else {
        return None;
    };
    Some(narrowed(e, (lo, hi), facts, depth))
}

/// `iv` narrowed by each fact comparing `e` (or `e` plus a constant) with a bounded value.
fn narrowed(e: &TExpr, mut iv: Iv, facts: &[&TExpr], depth: u8) -> Iv {
    let (base, k) = offset(e);
    for f in facts {
        let Some((op, a, b)) = comparison(f) else {
            continue;
        };
        for (op, x, y) in [(op, a, b), (flip(op), b, a)] {
            let (xb, xk) = offset(x);
            if xb != base {
                continue;
            }
            // `e - k + xk op y`, so `e op y + k - xk`.
            let shift = k.saturating_sub(xk);
            let other = match &y.kind {
                EKind::Const(Const::Int(c)) => (*c, *c),
                _ if depth > 0 => match bounds_at(y, facts, depth - 1) {
                    Some(b) => b,
                    None => continue,
                },
                _ => continue,
            };
            let o = (other.0.saturating_add(shift), other.1.saturating_add(shift));
            iv = match op {
                CmpOp::Eq => meet(iv, o),
                CmpOp::Lt => (iv.0, iv.1.min(o.1.saturating_sub(1))),
                CmpOp::Le => (iv.0, iv.1.min(o.1)),
                CmpOp::Gt => (iv.0.max(o.0.saturating_add(1)), iv.1),
                CmpOp::Ge => (iv.0.max(o.0), iv.1),
                CmpOp::Ne if o.0 == o.1 && iv.0 == o.0 => (iv.0 + 1, iv.1),
                CmpOp::Ne if o.0 == o.1 && iv.1 == o.0 => (iv.0, iv.1 - 1),
                CmpOp::Ne => iv,
            };
        }
    }
    iv
}

/// Whether the bounds rule `t` out where `facts` hold: no values within them make it true.
pub(super) fn ruled_out(t: &TExpr, facts: &[&TExpr]) -> bool {
    match &t.kind {
        EKind::And(a, b) => ruled_out(a, facts) || ruled_out(b, facts),
        EKind::Or(a, b) => ruled_out(a, facts) && ruled_out(b, facts),
        EKind::Not(x) if matches!(x.kind, EKind::Or(..)) => {
            let EKind::Or(a, b) = &x.kind else {
                return false;
            };
            ruled_out(&not(a), facts) || ruled_out(&not(b), facts)
        }
        _ => {
            let Some((op, a, b)) = comparison(t) else {
                return false;
            };
            let (Some(x), Some(y)) = (bounds(a, facts), bounds(b, facts)) else {
                return false;
            };
            // A value compared with itself is settled by the checks of fixed tests.
            if key(a) == key(b) {
                return false;
            }
            if empty(x) || empty(y) {
                return true;
            }
            match op {
                CmpOp::Eq => empty(meet(x, y)),
                CmpOp::Ne => x.0 == x.1 && y.0 == y.1 && x.0 == y.0,
                CmpOp::Lt => x.0 >= y.1,
                CmpOp::Le => x.0 > y.1,
                CmpOp::Gt => x.1 <= y.0,
                CmpOp::Ge => x.1 < y.0,
            }
        }
    }
}

fn not(a: &TExpr) -> TExpr {
    TExpr {
        kind: EKind::Not(Box::new(a.clone())),
        ty: Ty::Bool,
    }
}

/// Whether the tests of `facts` cannot hold together by their bounds.
pub(super) fn contradict(facts: &[&TExpr]) -> bool {
    facts.iter().any(|f| ruled_out(f, facts))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn int(c: i64) -> TExpr {
        TExpr {
            kind: EKind::Const(Const::Int(c)),
            ty: Ty::Int { lo: c, hi: c },
        }
    }

    fn var(k: usize) -> TExpr {
        TExpr {
            kind: EKind::Local(k),
            ty: Ty::Int { lo: 0, hi: 100 },
        }
    }

    fn cmp(op: CmpOp, a: TExpr, b: TExpr) -> TExpr {
        TExpr {
            kind: EKind::Cmp {
                op,
                a: Box::new(a),
                b: Box::new(b),
            },
            ty: Ty::Bool,
        }
    }

    fn sub(a: TExpr, b: TExpr) -> TExpr {
        TExpr {
            kind: EKind::Arith {
                op: ArithOp::Sub,
                a: Box::new(a),
                b: Box::new(b),
            },
            ty: Ty::Int { lo: -100, hi: 100 },
        }
    }

    #[test]
    fn bounds_follow_tests_and_arithmetic() {
        let below = cmp(CmpOp::Lt, var(0), int(30));
        let facts = [&below];
        assert_eq!(bounds(&var(0), &facts), Some((0, 29)));
        assert_eq!(bounds(&sub(var(0), int(5)), &facts), Some((-5, 24)));
        assert!(ruled_out(
            &cmp(CmpOp::Eq, sub(var(0), int(5)), int(100)),
            &facts
        ));
        // A value the bounds allow, and another value not compared with anything.
        assert!(!ruled_out(&cmp(CmpOp::Eq, var(0), int(29)), &facts));
        assert!(!ruled_out(&cmp(CmpOp::Eq, var(1), int(100)), &facts));
        // Through another value: `x <= y` and `y < 30` bound `x`.
        let le = cmp(CmpOp::Le, var(1), var(0));
        assert!(ruled_out(&cmp(CmpOp::Ge, var(1), int(30)), &[&below, &le]));
        // A fact on `x - 5` bounds `x`.
        let shifted = cmp(CmpOp::Gt, sub(var(2), int(5)), int(90));
        assert_eq!(bounds(&var(2), &[&shifted]), Some((96, 100)));
        assert!(contradict(&[&below, &cmp(CmpOp::Gt, var(0), int(40))]));
    }
}
