//! Pass 4: method headers against the task they serve, and their instance numbers.

use super::*;
use crate::parse::{self};
use std::collections::BTreeMap;
use syn::Ident;

impl Analyser {
    pub(super) fn method_headers(&mut self, d: &parse::Decls) {
        let a = self;
        let mut offset: u32 = 0;
        let mut method_names = BTreeMap::new();
        // Each method's header and body as text, without its name and docs: a second method
        // with the same text is a copy.
        let mut shapes: BTreeMap<String, &Ident> = BTreeMap::new();
        for md in &d.methods {
            a.method_twice(md, &mut method_names, &mut shapes);
            a.unread_params(md);
            a.method_name(md);
            let params = a.params(&md.params, &format!("method `{}`", md.name));
            let target = match a.m.callables.get(&md.target.to_string()).copied() {
                Some(Callable::Task(t)) => t,
                Some(_) => {
                    a.err(md.target.span(), format!("`{}` is not a task or event; a method serves a task declared in `task!` or an event declared in `event!`", md.target));
                    continue;
                }
                None => {
                    let tasks = a.m.names(|c| matches!(c, Callable::Task(_)));
                    let hint = crate::suggest::hint_or(
                        &md.target.to_string(),
                        tasks,
                        "; declare it in `task!` or `event!`",
                    );
                    a.err(
                        md.target.span(),
                        format!("unknown task `{}`{hint}", md.target),
                    );
                    continue;
                }
            };
            let task_params: Vec<(Ident, Ty)> = a.m.tasks[target]
                .params
                .iter()
                .map(|p| (p.name.clone(), p.ty.clone()))
                .collect();
            if md.target_args.len() != task_params.len() {
                let span = md
                    .target_args
                    .first()
                    .map(|i| i.span())
                    .unwrap_or(md.target.span());
                a.err(
                    span,
                    format!(
                        "task `{}` takes {} argument{}, found {}",
                        md.target,
                        task_params.len(),
                        if task_params.len() == 1 { "" } else { "s" },
                        md.target_args.len()
                    ),
                );
                continue;
            }
            let reserves = a.reserves(md, &params);
            let bound = a.bind(md, &params, &task_params);
            let (free, mut count) = a.free_params(&params, &bound);
            if offset as u64 + count > u16::MAX as u64 {
                a.err(md.name.span(), format!("method `{}` has {count} instances, which brings the domain past 65535 method instances; bind more parameters through the task", md.name));
                count = 0;
            }
            a.m.methods.push(MethodInfo {
                docs: md.docs.clone(),
                name: md.name.clone(),
                params,
                target,
                bound,
                free,
                offset,
                count: count as u32,
                pre: md.pre.clone(),
                stop: md.stop.clone(),
                reserves,
                body: md.body.clone(),
            });
            offset += count as u32;
        }
    }

    /// A method declared twice (an error) or a copy of another under a new name (a warning).
    fn method_twice<'d>(
        &mut self,
        md: &'d parse::MethodDecl,
        names: &mut BTreeMap<String, proc_macro2::Span>,
        shapes: &mut BTreeMap<String, &'d Ident>,
    ) {
        if let Some(first) = names.insert(md.name.to_string(), md.name.span()) {
            let first = crate::suggest::first_at(first);
            self.err(
                md.name.span(),
                format!("method `{}` is declared twice; {first}", md.name),
            );
        }
        if let Some(first) = shapes.insert(shape(md), &md.name) {
            self.m.warnings.push(crate::error::Warning {
                span: md.name.span(),
                item: "method_copies_another",
                note: format!("method `{}` has the parameters, task, tests and body of method `{first}` ({}): it only runs the same steps again after `{first}` fails; remove the copy, or write the retry in one body", md.name, crate::suggest::first_at(first.span())),
            });
        }
    }

    /// A parameter that no clause and no step reads. One that RAE chooses is chosen for
    /// nothing (each instance does the same); one the task binds may be ignored on purpose
    /// (a method for the case where nothing is left to do), so it is warned only when another
    /// parameter of its type is read: the sign of a copied line that names the other one.
    fn unread_params(&mut self, md: &parse::MethodDecl) {
        let read = super::unread::method_reads(md);
        let is_read = |p: &parse::Param| read.contains(&p.name.to_string());
        for p in md.params.iter().filter(|p| !is_read(p)) {
            let bound = md.target_args.contains(&p.name);
            let twin = md
                .params
                .iter()
                .find(|q| is_read(q) && q.ty.text() == p.ty.text());
            let why = match (bound, twin) {
                (false, _) => "RAE tries an instance for each of its values, and every one does the same".to_string(),
                (true, Some(q)) => format!("the method does the same whatever it is, while `{}` of the same type is read (is `{}` written where `{}` was meant?)", q.name, q.name, p.name),
                (true, None) => continue,
            };
            self.m.warnings.push(crate::error::Warning {
                span: p.name.span(),
                item: "parameter_that_nothing_reads",
                note: format!("parameter `{}` of method `{}` is read by no clause and no step: {why}; use it, or silence this with `#[allow(parameter_that_nothing_reads)]` on the method", p.name, md.name),
            });
        }
    }

    /// For each task argument, the method parameter it names, checked against the task's range.
    fn bind(
        &mut self,
        md: &parse::MethodDecl,
        params: &[ParamInfo],
        task_params: &[(Ident, Ty)],
    ) -> Vec<usize> {
        let a = self;
        let mut bound = Vec::new();
        for (arg, (_, tty)) in md.target_args.iter().zip(task_params) {
            match params.iter().position(|p| p.name == *arg) {
                Some(j) => {
                    if bound.contains(&j) {
                        a.err(
                            arg.span(),
                            format!("parameter `{arg}` is bound twice by the task"),
                        );
                    }
                    if !a.m.subset(tty, &params[j].ty) {
                        a.err(
                            arg.span(),
                            format!(
                                "parameter `{arg}` is {} but task `{}` gives it {}",
                                a.m.describe(&params[j].ty),
                                md.target,
                                a.m.describe(tty)
                            ),
                        );
                    }
                    bound.push(j);
                }
                None => {
                    let names: Vec<String> = params.iter().map(|p| p.name.to_string()).collect();
                    let hint = crate::suggest::hint_or(
                        &arg.to_string(),
                        names.iter().map(String::as_str),
                        "; the task's arguments name the method's parameters",
                    );
                    a.err(
                        arg.span(),
                        format!("`{arg}` is not a parameter of method `{}`{hint}", md.name),
                    )
                }
            }
        }
        bound
    }

    /// The parameters the task does not bind, and how many ground instances they make.
    fn free_params(&mut self, params: &[ParamInfo], bound: &[usize]) -> (Vec<usize>, u64) {
        let a = self;
        let mut free = Vec::new();
        let mut count: u64 = 1;
        for (j, p) in params.iter().enumerate() {
            if bound.contains(&j) {
                continue;
            }
            let n = match (&p.ty, a.m.single_type(&p.ty)) {
                (_, Some(t)) => a.m.types[t].count as u64,
                (Ty::Bool, _) => 2,
                _ => {
                    a.err(p.name.span(), format!("parameter `{}` is not bound by the task, so Instances enumerates it: give it one object type or `bool`", p.name));
                    1
                }
            };
            count *= n;
            free.push(j);
        }
        (free, count)
    }

    /// A method's name must not be a command's, task's or event's (the log could not tell them
    /// apart) nor make a frame named like a generated item.
    fn method_name(&mut self, md: &parse::MethodDecl) {
        let name = md.name.to_string();
        if let Some(c) = self.m.callables.get(&name).copied() {
            let what = match c {
                Callable::Command(_) => "a command",
                Callable::Task(_) => "a task or event",
                Callable::Var(_) => "a state variable",
                Callable::Rigid(_) => "a rigid relation",
                Callable::Function(_) => "a derived function",
            };
            self.err(
                md.name.span(),
                format!("method `{name}` has the name of {what}, and the log could not tell them apart; rename the method (e.g. `m_{name}`)"),
            );
        }
        let frame: String = name
            .split('_')
            .map(|part| {
                let mut chars = part.chars();
                chars
                    .next()
                    .map_or(String::new(), |c| c.to_uppercase().chain(chars).collect())
            })
            .collect();
        if super::objects::GENERATED.contains(&frame.as_str())
            || self.m.type_names.contains_key(&frame)
        {
            self.err(
                md.name.span(),
                format!("method `{name}` would generate a frame named `{frame}`, which is already an item of the domain; rename the method"),
            );
        }
    }
}

/// A method's parameters, task, tests and body as text: what two copies share.
fn shape(md: &parse::MethodDecl) -> String {
    use quote::ToTokens;
    let mut out = String::new();
    for p in &md.params {
        out += &format!("{}:{}", p.name, p.ty.text());
    }
    out += &format!(" for {}(", md.target);
    for a in &md.target_args {
        out += &format!("{a},");
    }
    for r in &md.reserves {
        out += &format!(" reserves {r}");
    }
    for (word, e) in [("pre", &md.pre), ("stop", &md.stop)] {
        if let Some(e) = e {
            out += &format!(") {word}: {}", e.to_token_stream());
        }
    }
    for s in &md.body {
        out += &s.to_token_stream().to_string();
    }
    out
}
