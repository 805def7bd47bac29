//! Pass 3: commands, tasks, events and goals: parameters, models, priorities, timeouts.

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
                let sig = Signature {
                    external: s.external.is_some(),
                    docs: s.docs.clone(),
                    name: s.name.clone(),
                    params,
                    kind,
                    pre: s.pre.clone(),
                    eff: s.eff.as_ref().map(|(_, stmts)| stmts.clone()),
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
