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

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn report(marks: proc_macro2::TokenStream) -> Vec<&'static str> {
        let tokens = quote! { mod d {
            state! { type Robot = { r1 }; }
            action! { beep(r: Robot); }
            task! { #marks go(r: Robot); }
            event! { alarm(r: Robot); }
            method! { m(r: Robot) for go(r) { beep(r) } a(r: Robot) for alarm(r) { beep(r) } }
        } };
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let m = crate::analyse::analyse(&d.decls, &mut errors);
        assert!(errors.is_empty());
        contradictions(&m).iter().map(|w| w.item).collect()
    }

    #[test]
    fn an_unmarked_event_among_marked_tasks_is_refused_by_a_link() {
        assert_eq!(report(quote!(#[external])), ["event_the_wire_refuses"]);
        assert!(report(quote!()).is_empty(), "nothing marked: all taken");
    }
}
