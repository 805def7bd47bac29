//! Declarations that contradict each other. Events come only from the platform (a body cannot
//! raise one), and over a link they arrive as the tasks do: a link refuses every task and
//! event the domain does not mark `#[external]`, once it marks any. An event left unmarked
//! among marked ones can then reach the engine only in process, never over the wire.

use super::*;

/// Warnings for events a link would refuse.
pub fn contradictions(m: &Model) -> Vec<Warning> {
    let marked: Vec<String> = m
        .tasks
        .iter()
        .filter(|t| t.external)
        .map(|t| format!("`{}`", t.name))
        .collect();
    if marked.is_empty() {
        return Vec::new();
    }
    m.tasks
        .iter()
        .filter(|t| t.kind == SigKind::Event && !t.external)
        .map(|e| Warning {
            span: e.name.span(),
            item: "event_the_wire_refuses",
            note: format!(
                "event `{}` comes only from the platform, but the domain marks {} `#[external]` and not it, so a link refuses it (only an in-process platform can raise it); mark it `#[external]`",
                e.name,
                marked.join(", ")
            ),
        })
        .collect()
}
