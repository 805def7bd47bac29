//! The module's items assembled, and the `Domain` impl: kinds, priorities, goals, instances, timeouts and figures.

use super::*;
use crate::analyse::{IntKind, Model, SigKind};
use crate::bounds::{Bounds, Budget};
use crate::lower::{Lowered, LoweredModel, TExpr};
use crate::parse::Domain;
use proc_macro2::{Ident, Span, TokenStream};
use quote::{quote, ToTokens};
use state::state_budget;

/// The commands, lowered: each one's descriptive model and cost expression, if it has them.
pub struct Commands<'a> {
    pub models: &'a [Option<LoweredModel>],
    pub costs: &'a [Option<TExpr>],
}

/// Generates the module.
pub fn generate(
    d: &Domain,
    m: &Model,
    lowered: &[Lowered],
    lowered_commands: Commands<'_>,
    goals: &[Option<TExpr>],
    figures: &Bounds,
    budget: &Budget,
) -> TokenStream {
    let repr = if m.max_object() < 255 {
        IntKind::U8
    } else {
        IntKind::U16
    };
    let mut g = Gen {
        m,
        repr,
        conds: Vec::new(),
    };
    g.conds = g.kept_conds(lowered);
    let state_budget = state_budget(m, budget);
    let attrs = &d.attrs;
    let vis = &d.vis;
    let ident = &d.ident;
    let items = &d.items;
    let name = ident.to_string();
    let hash = m.hash;

    let types = g.type_items();
    let state = g.state_items();
    let commands: Vec<_> = m.commands.iter().collect();
    let tasks: Vec<_> = m.tasks.iter().collect();
    let Commands { models, costs } = lowered_commands;
    let model_fn = g.models(models, costs);
    let functions = g.function_items();
    let max_effects = models
        .iter()
        .flatten()
        .map(|m| m.effects.len())
        .max()
        .unwrap_or(0);
    let command_enum = g.sig_enum(
        &Ident::new("Command", Span::call_site()),
        &commands,
        "A command to the execution platform.",
    );
    let task_enum = g.sig_enum(
        &Ident::new("Task", Span::call_site()),
        &tasks,
        "A task or an event.",
    );

    let (frames, method_enum) = method_enum(&g, lowered);

    let domain_impl = domain_impl(&g, goals, max_effects, figures, &name, hash);
    let stacks_fit = stacks_fit(lowered, figures.max_branches, &name);
    let core = core_path();
    let module: syn::ItemMod = syn::parse_quote! {
        #(#attrs)*
        #vis mod #ident {
            use #core as __rae_core;

            #(#items)*

            #(#types)*
            #(#state)*
            #(#command_enum)*
            #(#functions)*
            #(#model_fn)*
            #state_budget
            #(#task_enum)*
            #(#frames)*

            #(#method_enum)*

            /// The domain, as the engine sees it.
            #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
            pub struct Domain;

            #domain_impl
            #stacks_fit
        }
    };
    module.into_token_stream()
}

/// The method frames, and `Method`: one variant per method, dispatching `Coroutine` and
/// `Display` to its frame.
fn method_enum(g: &Gen<'_>, lowered: &[Lowered]) -> (Vec<syn::Item>, Vec<syn::Item>) {
    let m = g.m;
    let mut frames = Vec::new();
    let mut variants = Vec::new();
    let mut names = Vec::new();
    for (k, l) in lowered.iter().enumerate() {
        let (item, variant) = g.method_items(k, l);
        frames.extend(item);
        variants.push(variant);
        names.push(camel(&m.methods[k].name));
    }
    let method_match = |call: TokenStream| {
        if names.is_empty() {
            quote!(match *self {})
        } else {
            quote!(match self { #(Method::#names(f) => f.#call,)* })
        }
    };
    let resume = method_match(quote!(resume(__rae_s)));
    let resume_branch = method_match(quote!(resume_branch(branch, __rae_s)));
    let stopped = method_match(quote!(stopped(__rae_s)));
    let has_stop = if names.is_empty() {
        quote!(match *self {})
    } else {
        quote!(match self { #(Method::#names(_) => #names::HAS_STOP,)* })
    };
    let task_of = method_match(quote!(task()));
    let instance = method_match(quote!(instance()));
    let waits_for = method_match(quote!(waits_for(branch)));
    let waits_on_facts = method_match(quote!(waits_on_facts(branch)));
    let fmt = if names.is_empty() {
        quote!(match *self {})
    } else {
        quote!(match self { #(Method::#names(x) => ::core::fmt::Display::fmt(x, f),)* })
    };
    let items = items(quote! {
        /// A method instance, with its coroutine frame.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub enum Method { #(#variants,)* }

        impl __rae_core::Coroutine<Domain> for Method {
            fn resume(&mut self, __rae_s: &State) -> __rae_core::Step<Domain> { #resume }
            fn resume_branch(&mut self, branch: u8, __rae_s: &State) -> __rae_core::Step<Domain> { #resume_branch }
            fn stopped(&self, __rae_s: &State) -> bool { #stopped }
            fn has_stop(&self) -> bool { #has_stop }
            fn task(&self) -> Task { #task_of }
            fn instance(&self) -> __rae_core::InstanceId { #instance }
            fn waits_for(&self, branch: u8) -> ::core::option::Option<&'static str> { #waits_for }
            fn waits_on_facts(&self, branch: u8) -> ::core::option::Option<&'static [&'static str]> { #waits_on_facts }
        }

        impl ::core::fmt::Display for Method {
            fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result { #fmt }
        }
    });
    (frames, items)
}

/// Per task: `next_instance`'s scans, `kind`, `holds` (goals) and `priority` arms.
struct TaskArms {
    instance_body: TokenStream,
    kind_body: TokenStream,
    holds_arms: Vec<TokenStream>,
    priority_arms: Vec<TokenStream>,
    timeout_arms: Vec<TokenStream>,
}

/// The arms, task by task, with the commands' timeouts.
fn task_arms(g: &Gen<'_>, goals: &[Option<TExpr>]) -> TaskArms {
    let m = g.m;
    // Instances: per task, its methods in declaration order.
    let mut instance_arms = Vec::new();
    let mut kind_arms = Vec::new();
    let mut holds_arms = Vec::new();
    let mut priority_arms = Vec::new();
    for (t, sig) in m.tasks.iter().enumerate() {
        let variant = camel(&sig.name);
        let fields: Vec<&Ident> = sig.params.iter().map(|p| &p.name).collect();
        let scans: Vec<TokenStream> = m
            .methods
            .iter()
            .filter(|mi| mi.target == t)
            .map(|mi| {
                let frame = camel(&mi.name);
                quote! {
                    if __rae_from < #frame::OFFSET + #frame::COUNT {
                        if let ::core::option::Option::Some(__rae_found) = #frame::scan(__rae_state, __rae_from, __rae_tried, #(#fields),*) {
                            return ::core::option::Option::Some(__rae_found);
                        }
                    }
                }
            })
            .collect();
        instance_arms.push(
            quote!(Task::#variant { #(#fields),* } => { #(#scans)* ::core::option::Option::None }),
        );
        let kind = match sig.kind {
            SigKind::Event => quote!(Event),
            SigKind::Goal => quote!(Goal),
            _ => quote!(Task),
        };
        if let Some(cond) = &goals[t] {
            let names: Vec<Ident> = sig.params.iter().map(|p| p.name.clone()).collect();
            let ctx = Ctx {
                mode: Mode::Pre,
                params: &names,
                locals: &[],
                in_self: false,
                loops: false,
            };
            let c = g.expr(cond, ctx);
            holds_arms.push(quote!(Task::#variant { #(#fields),* } => #c));
        }
        kind_arms.push(quote!(Task::#variant { .. } => __rae_core::Kind::#kind));
        let priority = sig.priority;
        priority_arms.push(quote!(Task::#variant { .. } => #priority));
    }
    // A command's declared time limit, if any.
    let timeout_arms: Vec<TokenStream> = m
        .commands
        .iter()
        .map(|sig| {
            let variant = camel(&sig.name);
            match sig.timeout {
                Some(t) => quote!(Command::#variant { .. } => ::core::option::Option::Some(#t)),
                None => quote!(Command::#variant { .. } => ::core::option::Option::None),
            }
        })
        .collect();
    let instance_body = if instance_arms.is_empty() {
        quote!(match *task {})
    } else {
        quote!(match *task { #(#instance_arms)* })
    };
    let kind_body = if kind_arms.is_empty() {
        quote!(match *task {})
    } else {
        quote!(match task { #(#kind_arms,)* })
    };
    TaskArms {
        instance_body,
        kind_body,
        holds_arms,
        priority_arms,
        timeout_arms,
    }
}

/// `Domain::admits`: per task, whether any of its methods admits the arguments.
fn admits_body(g: &Gen<'_>) -> TokenStream {
    let m = g.m;
    let arms = m.tasks.iter().enumerate().map(|(t, sig)| {
        let variant = camel(&sig.name);
        let fields: Vec<&Ident> = sig.params.iter().map(|p| &p.name).collect();
        let admits = m.methods.iter().filter(|mi| mi.target == t).map(|mi| {
            let frame = camel(&mi.name);
            quote!(#frame::admits(__rae_state, #(#fields),*))
        });
        quote!(Task::#variant { #(#fields),* } => false #(|| #admits)*)
    });
    quote!(match *task { #(#arms,)* })
}

/// `instances_end`'s body: per task, one past its last method's instances (numbers grow in
/// declaration order), 0 for a task without a method.
fn end_body(g: &Gen<'_>) -> TokenStream {
    let m = g.m;
    let arms: Vec<TokenStream> = m
        .tasks
        .iter()
        .enumerate()
        .map(|(t, sig)| {
            let variant = camel(&sig.name);
            let end = match m.methods.iter().rev().find(|mi| mi.target == t) {
                Some(mi) => {
                    let frame = camel(&mi.name);
                    quote!(#frame::OFFSET as u32 + #frame::COUNT as u32)
                }
                None => quote!(0),
            };
            quote!(Task::#variant { .. } => #end)
        })
        .collect();
    if arms.is_empty() {
        quote!(match *task {})
    } else {
        quote!(match *task { #(#arms,)* })
    }
}

/// `next_instance` and `first_untried`: one walk of the task's scans, which pass over the
/// instances in `tried` where they find them (none for `next_instance`); and `instances_end`.
fn instance_fns(instance_body: &TokenStream, end_body: &TokenStream) -> TokenStream {
    quote! {
        #[inline]
        fn instances_end(task: &Task) -> u32 {
            #end_body
        }

        #[allow(unused_variables)]
        fn next_instance(task: &Task, state: &State, from: u16) -> ::core::option::Option<(__rae_core::InstanceId, Method)> {
            <Self as __rae_core::Domain>::first_untried(task, state, from, &[])
        }

        #[allow(unused_variables)]
        fn first_untried(task: &Task, __rae_state: &State, __rae_from: u16, __rae_tried: &[__rae_core::InstanceId]) -> ::core::option::Option<(__rae_core::InstanceId, Method)> {
            #instance_body
        }
    }
}

/// `Domain::external`, only for a domain that marks a task, event or goal `#[external]`; one
/// that marks nothing keeps the trait's answer: everything is accepted from the wire.
fn external_fn(g: &Gen<'_>) -> Option<TokenStream> {
    let m = g.m;
    if !m.tasks.iter().any(|t| t.external) {
        return None;
    }
    let arms = m.tasks.iter().map(|sig| {
        let variant = camel(&sig.name);
        let external = sig.external;
        quote!(Task::#variant { .. } => #external)
    });
    Some(quote! {
        fn external(task: &Task) -> bool {
            match *task { #(#arms,)* }
        }
    })
}

/// The figures of `impl Domain` as its constants, and the check of an engine's stacks.
fn figure_consts(
    g: &Gen<'_>,
    goals: &[Option<TExpr>],
    max_effects: usize,
    figures: &Bounds,
    name: &str,
    hash: u32,
) -> TokenStream {
    let (min_depth, max_branches) = (figures.min_depth, figures.max_branches);
    let depth_too_small = format!(
        "DEPTH is below MIN_DEPTH = {min_depth} of domain `{name}`, the longest chain of tasks its methods nest: give the engine or planner a DEPTH of {min_depth} or more"
    );
    let max_resume_ops = u32::try_from(figures.max_resume_ops()).unwrap_or(u32::MAX);
    let max_instances = u32::try_from(figures.max_instances()).unwrap_or(u32::MAX);
    let max_scan_ops = u32::try_from(figures.max_scan_ops()).unwrap_or(u32::MAX);
    let max_restart_ops = u32::try_from(figures.max_restart_ops()).unwrap_or(u32::MAX);
    let task_instances = g.m.tasks.iter().zip(&figures.instances).map(|(t, n)| {
        let name = t.name.to_string();
        let n = u32::try_from(*n).unwrap_or(u32::MAX);
        quote!((#name, #n))
    });
    // A goal's condition is tested like a precondition: by holds(), when monitored.
    let goal_ops = goals.iter().flatten().map(|e| crate::bounds::expr(g.m, e));
    let test_ops = goal_ops.fold(figures.test_ops, u64::max);
    let max_test_ops = u32::try_from(test_ops).unwrap_or(u32::MAX);
    let stacks_fit = match figures.max_branches {
        1.. => quote!(__RaeStacksFit<STACKS>),
        0 => quote!(__rae_core::AnyStacks<STACKS>),
    };
    let monitors = g.m.tasks.iter().any(|t| matches!(t.kind, SigKind::Goal))
        || g.m.methods.iter().any(|m| m.stop.is_some());
    quote! {
        type StacksFit<const STACKS: usize> = #stacks_fit;
        const MONITORS: bool = #monitors;
        const NAME: &'static str = #name;
        const HASH: u32 = #hash;
        const MIN_DEPTH: usize = #min_depth;
        const DEPTH_TOO_SMALL: &'static str = #depth_too_small;
        const MAX_BRANCHES: usize = #max_branches;
        const MAX_EFFECTS: usize = #max_effects;
        const MAX_RESUME_OPS: u32 = #max_resume_ops;
        const MAX_INSTANCES: u32 = #max_instances;
        const MAX_SCAN_OPS: u32 = #max_scan_ops;
        const MAX_RESTART_OPS: u32 = #max_restart_ops;
        const MAX_UNTRIED_RESTART_OPS: u32 = 0;
        const TASK_INSTANCES: &'static [(&'static str, u32)] = &[#(#task_instances),*];
        const MAX_TEST_OPS: u32 = #max_test_ops;
    }
}

/// `impl Domain for Domain`: the figures as constants, and the task, command and state
/// functions the engine calls.
fn domain_impl(
    g: &Gen<'_>,
    goals: &[Option<TExpr>],
    max_effects: usize,
    figures: &Bounds,
    name: &str,
    hash: u32,
) -> syn::ItemImpl {
    let figure_consts = figure_consts(g, goals, max_effects, figures, name, hash);
    let admits_body = admits_body(g);
    let TaskArms {
        instance_body,
        kind_body,
        holds_arms,
        priority_arms,
        timeout_arms,
    } = task_arms(g, goals);
    let external_fn = external_fn(g);
    let each_fact = g.each_fact_body();
    // The instance functions, and what each instance reserves.
    let instance_fns = [
        instance_fns(&instance_body, &end_body(g)),
        g.reserves_items(),
    ];
    syn::parse_quote! {
        impl __rae_core::Domain for Domain {
            #figure_consts
            type State = State;
            type Task = Task;
            type Command = Command;
            type Fact = Fact;
            type Method = Method;

            fn kind(task: &Task) -> __rae_core::Kind { #kind_body }

            #[allow(unused_variables, clippy::all)]
            fn each_fact(__rae_s: &State, __rae_each: &mut dyn FnMut(&Fact, bool)) { #each_fact }

            #external_fn

            #[allow(unreachable_code)]
            fn priority(task: &Task) -> u8 {
                match *task {
                    #(#priority_arms,)*
                }
            }

            #[allow(unused_variables, unreachable_code, clippy::all)]
            fn holds(task: &Task, __rae_s: &State) -> bool {
                match *task {
                    #(#holds_arms,)*
                    #[allow(unreachable_patterns)]
                    _ => false,
                }
            }

            #(#instance_fns)*

            #[allow(unused_variables, clippy::all)]
            fn admits(task: &Task, __rae_state: &State) -> bool { #admits_body }

            #[allow(unreachable_code)]
            fn timeout(command: &Command) -> ::core::option::Option<u32> {
                match *command {
                    #(#timeout_arms,)*
                }
            }

            fn cost(command: &Command) -> u16 { __rae_cost(command, ::core::option::Option::None) }

            fn cost_in(command: &Command, state: &State) -> u16 { __rae_cost(command, ::core::option::Option::Some(state)) }

            fn failure(command: &Command) -> u16 { __rae_failure(command) }

            fn model(command: &Command, state: &State, emit: &mut dyn FnMut(Fact)) -> ::core::result::Result<(), __rae_core::ModelError> {
                __rae_model(command, state, emit)
            }

            fn model_apply<F>(command: &Command, state: &mut State, put: F) -> ::core::result::Result<(), __rae_core::ModelError>
            where
                F: FnMut(&mut State, &Fact) -> ::core::result::Result<(), __rae_core::RangeError>,
            {
                __rae_model_apply(command, state, put)
            }

            fn model_swap<R>(command: &Command, state: &mut State, record: R) -> ::core::result::Result<(), __rae_core::ModelError>
            where
                R: FnMut(Fact),
            {
                __rae_model_swap(command, state, record)
            }

            fn apply(state: &mut State, fact: &Fact) -> ::core::result::Result<(), __rae_core::RangeError> {
                __rae_apply(state, fact)
            }

            fn swap(state: &mut State, fact: &Fact) -> ::core::result::Result<Fact, __rae_core::RangeError> { __rae_swap(state, fact) }
        }
    }
}

/// The check of an engine's stacks against the widest `concurrent!`, spanned at its last
/// branch so that an engine too small names the user's line (see `Domain::StacksFit`).
pub(super) fn stacks_fit(lowered: &[Lowered], n: usize, name: &str) -> proc_macro2::TokenStream {
    let widest = lowered
        .iter()
        .flat_map(|l| &l.concurrents)
        .find(|(branches, _)| *branches == n);
    let Some(&(_, span)) = widest else {
        return proc_macro2::TokenStream::new();
    };
    let need = n + 1;
    let msg = format!(
        "an engine of domain `{name}` has fewer stacks than this `concurrent!` of {n} branches needs: {need} (the body's stack and one per branch); give the engine STACKS of {need} or more (`rae::host` runs `Rae<D, 4, 16>`: at most 3 branches), or fewer branches here; `Rae::new_narrow` builds it anyway, to see the split refused at run time"
    );
    let check = quote::quote_spanned! {span=>
        ::core::assert!(STACKS > #n, #msg)
    };
    quote::quote! {
        #[doc(hidden)]
        pub struct __RaeStacksFit<const STACKS: usize>;
        impl<const STACKS: usize> __rae_core::StacksFit for __RaeStacksFit<STACKS> {
            const OK: () = #check;
        }
    }
}
