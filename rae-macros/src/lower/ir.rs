//! The lowered form of a method: typed expressions and a control-flow graph of blocks.

use crate::analyse::{Const, Storage, Ty};
use syn::Ident;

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
    /// A call of recursive derived function `f` (an index into `Model::functions`), not
    /// inlined: `again` when it is the function calling itself (its loop goes round again
    /// with `args`), else a call of the function's loop from outside.
    Call {
        f: usize,
        args: Vec<TExpr>,
        again: bool,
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
    /// What lowering found that may be meant: tests whose value is fixed.
    pub warnings: Vec<crate::error::Warning>,
    /// Each statement that directly follows a command in the same sequence: the command, its
    /// arguments, and the statement's span (see `writers::after_goal`).
    pub after_command: Vec<(usize, Vec<TExpr>, proc_macro2::Span)>,
    /// Each `wait_until`: its block and its test's span (see `writers::self_deadlock`).
    pub waits: Vec<(usize, proc_macro2::Span)>,
    /// The span of the statement each step (an assignment, a command, a subtask) was written
    /// as, by the block it ends (see `symbolic`).
    pub steps: std::collections::BTreeMap<usize, proc_macro2::Span>,
    /// Each `concurrent!`: how many branches it opens, and its last branch's span.
    pub concurrents: Vec<(usize, proc_macro2::Span)>,
    /// Each `wait_until`'s block and what it waits for, in words (see `waits`).
    pub wait_texts: Vec<(usize, String)>,
    /// Each `wait_until`'s block whose test reads only variables the platform's facts alone
    /// write, with their names (see `waits`).
    pub wait_facts: Vec<(usize, Vec<String>)>,
}

/// A command's descriptive model, checked: its precondition, its effects (assignments to
/// state variables, evaluated together in the state before the command) and the variables
/// whose facts the platform reports when it ends (`senses:`).
pub struct LoweredModel {
    pub pre: Option<TExpr>,
    pub effects: Vec<(usize, Vec<TExpr>, TExpr)>,
    pub senses: Vec<usize>,
}
