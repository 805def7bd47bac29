//! Pass 3: commands, tasks, events and goals: parameters, models, priorities, timeouts, costs
//! and weighted outcomes.

use super::*;
use crate::parse::{self};

impl Analyser {
    pub(super) fn signatures(&mut self, d: &parse::Decls) {
        let a = self;
        for (list, kind) in [
            (&d.commands, SigKind::Command),
            (&d.tasks, SigKind::Task),
            (&d.events, SigKind::Event),
            (&d.goals, SigKind::Goal),
        ] {
            for s in list {
                let what = match kind {
                    SigKind::Command => "command",
                    SigKind::Task => "task",
                    SigKind::Event => "event",
                    SigKind::Goal => "goal",
                };
                let params = a.params(&s.params, &format!("{what} `{}`", s.name));
                a.clauses_of_kind(s, kind, what);
                let cost = a.cost(s, what);
                let sig = Signature {
                    external: s.external.is_some(),
                    docs: s.docs.clone(),
                    name: s.name.clone(),
                    params,
                    kind,
                    pre: s.pre.clone(),
                    eff: s.eff.as_ref().map(|(_, stmts)| stmts.clone()),
                    senses: s.senses.clone(),
                    priority: match (&s.priority, kind) {
                        (None, _) => 0,
                        (Some(p), SigKind::Task | SigKind::Event) => match p.base10_parse::<u8>() {
                            Ok(v) => v,
                            Err(_) => {
                                a.err(p.span(), "a priority is a number from 0 to 255");
                                0
                            }
                        },
                        (Some(p), _) => {
                            a.err(p.span(), format!("only tasks and events have a priority on the agenda; {what} `{}` has none", s.name));
                            0
                        }
                    },
                    timeout: s.timeout.as_ref().and_then(|t| {
                        if kind != SigKind::Command {
                            a.err(
                                t.span(),
                                format!(
                                    "only commands have a timeout; {what} `{}` is refined by methods",
                                    s.name
                                ),
                            );
                            return None;
                        }
                        match t.base10_parse::<u32>() {
                            Ok(v) if v > 0 => Some(v),
                            _ => {
                                a.err(
                                    t.span(),
                                    "a timeout is a number of ticks from 1 to 4294967295",
                                );
                                None
                            }
                        }
                    }),
                    cost: cost.0,
                    cost_expr: cost.1,
                    failure: a.odds(s),
                };
                if kind == SigKind::Command {
                    a.declare_callable(&s.name, Callable::Command(a.m.commands.len()));
                    a.m.commands.push(sig);
                } else {
                    a.declare_callable(&s.name, Callable::Task(a.m.tasks.len()));
                    a.m.tasks.push(sig);
                }
            }
        }
    }

    /// Clauses that only some kinds take: a model (commands), `#[external]` (not commands).
    fn clauses_of_kind(&mut self, s: &parse::Sig, kind: SigKind, what: &str) {
        if kind == SigKind::Task || kind == SigKind::Event {
            let model = s
                .pre
                .as_ref()
                .map(syn::spanned::Spanned::span)
                .or(s.senses.as_ref().map(|(kw, _)| kw.span()))
                .or(s.eff.as_ref().map(|(kw, _)| kw.span()));
            if let Some(span) = model {
                self.err(
                    span,
                    format!(
                        "only commands have descriptive models; {what} `{}` is refined by methods",
                        s.name
                    ),
                );
            }
        }
        if let (Some(mark), SigKind::Command) = (&s.external, kind) {
            self.err(mark.span(), format!("only tasks, events and goals come from the wire; command `{}` cannot be external", s.name));
        }
    }
}

impl Analyser {
    /// A command's declared cost (1 without `cost N`), and its expression where it is not a
    /// number (checked when the model is lowered); only commands have one.
    fn cost(&mut self, s: &parse::Sig, what: &str) -> (u16, Option<syn::Expr>) {
        let Some(c) = &s.cost else { return (1, None) };
        if what != "command" {
            let msg = format!(
                "only commands have a cost; {what} `{}` is refined by methods",
                s.name
            );
            self.err(syn::spanned::Spanned::span(c), msg);
            return (1, None);
        }
        let syn::Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Int(n),
            ..
        }) = c
        else {
            return (1, Some(c.clone()));
        };
        match n.base10_parse::<u16>() {
            Ok(v) if v > 0 => (v, None),
            _ => {
                self.err(n.span(), "a cost is a whole number from 1 to 65535");
                (1, None)
            }
        }
    }

    /// The chance of the `fail` outcome in 65536ths (0 for a deterministic model). The weights
    /// must be positive and sum to 1: they are not normalised, so a typo is not silently
    /// rescaled.
    fn odds(&mut self, s: &parse::Sig) -> u16 {
        let Some((win, lose)) = &s.odds else { return 0 };
        let (Ok(w), Ok(l)) = (win.base10_parse::<f64>(), lose.base10_parse::<f64>()) else {
            self.err(win.span(), "an outcome's weight is a number such as 0.8");
            return 0;
        };
        for (lit, v) in [(win, w), (lose, l)] {
            if !(v > 0.0 && v < 1.0) {
                self.err(
                    lit.span(),
                    "an outcome's weight is a number between 0 and 1, both excluded",
                );
                return 0;
            }
        }
        if (w + l - 1.0).abs() > 1e-9 {
            let msg = format!(
                "the weights of a command's outcomes sum to {}, not 1",
                ((w + l) * 1e6).round() / 1e6
            );
            self.err(lose.span(), msg);
            return 0;
        }
        // At least 1: a declared failure is never rounded away.
        ((l * 65536.0).round() as u32).clamp(1, 65535) as u16
    }
}
