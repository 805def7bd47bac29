//! Method frames: one coroutine struct per method, its `scan`, `resume` and `Display`.

use super::scan::param_local;
use super::*;
use crate::analyse::{MethodInfo, Storage};
use crate::lower::{Lowered, TExpr, Term};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote, quote_spanned};

impl Gen<'_> {
    pub(super) fn method_items(&self, index: usize, l: &Lowered) -> (Vec<syn::Item>, syn::Variant) {
        let mi = &self.m.methods[index];
        let frame = camel(&mi.name);
        let docs = &mi.docs;
        let pfields: Vec<Ident> = mi.params.iter().map(|p| p.name.clone()).collect();
        let lfields: Vec<Ident> = l
            .locals
            .iter()
            .enumerate()
            .map(|(k, x)| format_ident!("__rae_{}_l{}", x.name, k))
            .collect();
        let linit: Vec<TokenStream> = l
            .locals
            .iter()
            .map(|x| match x.storage {
                Storage::Obj => quote!(Obj::NIL),
                Storage::Bool => quote!(false),
                Storage::Int(_) => quote!(0),
            })
            .collect();

        // Instances: bound parameters come from the task, free ones from the scan's loops or
        // the state (`crate::scan`).
        let (targs, tstore) = self.task_args(mi);
        let id_terms = self.instance_terms(mi, &pfields);
        let offset = Literal::u16_unsuffixed(mi.offset as u16);
        let count = Literal::u16_unsuffixed(mi.count as u16);
        let body_ctx = Ctx {
            mode: Mode::Body,
            params: &pfields,
            locals: &lfields,
            in_self: true,
            loops: false,
        };
        let pre_ctx = Ctx {
            mode: Mode::Pre,
            ..body_ctx
        };
        let stop = self.stop(l, pre_ctx);
        let has_stop = l.stop.is_some();

        // The coroutine: one match arm per block, each ending in its terminator. Concurrent
        // branches keep their own program counters, `branch_pcs`; `done_pc` is past every block.
        let branch_count = branch_count(l);
        let done_pc = l.blocks.len();
        let done_lit = Literal::usize_unsuffixed(done_pc);
        let arms = self.arms(l, &lfields, body_ctx, branch_count);
        let plocals: Vec<Ident> = mi.params.iter().map(|p| param_local(&p.name)).collect();
        let build = quote!(#frame { #(#pfields: #plocals,)* #(#lfields: #linit,)* __rae_pc: 0, __rae_branch_pcs: [#done_lit; #branch_count] });
        let plan = crate::scan::plan(self.m, mi, l.pre.as_ref());
        let scan = self.scan_fn(mi, &plan, &targs, &tstore, &frame, &build);
        let admits = self.admits_fn(mi, &plan, &targs, &tstore);

        let waits_for = waits_for(l);
        let resume = resume_items(&frame, &arms);
        let frame_struct = self.frame_struct(mi, l, &lfields, branch_count);
        let task_and_display = self.task_and_display(mi, &frame, &pfields);
        let item = quote! {
            #frame_struct
            #[allow(unused_variables, unused_mut, unreachable_code, clippy::all)]
            impl #frame {
                const OFFSET: u16 = #offset;
                const COUNT: u16 = #count;

                fn stopped(&self, __rae_s: &State) -> bool {
                    #stop
                }

                const HAS_STOP: bool = #has_stop;

                #scan

                #admits

                fn instance(&self) -> __rae_core::InstanceId {
                    __rae_core::InstanceId(Self::OFFSET #(#id_terms)*)
                }

                #waits_for
            }
            #resume
            #task_and_display
        };
        let variant: syn::Variant = syn::parse_quote!(#(#docs)* #frame(#frame));
        (items(item), variant)
    }

    /// The frame: the method's parameters (public, documented), its locals, the program
    /// counter and one per `concurrent!` branch; spanned on the method's name.
    fn frame_struct(
        &self,
        mi: &MethodInfo,
        l: &Lowered,
        lfields: &[Ident],
        branch_count: usize,
    ) -> TokenStream {
        let frame = camel(&mi.name);
        let docs = &mi.docs;
        let pfields: Vec<&Ident> = mi.params.iter().map(|p| &p.name).collect();
        let pstore: Vec<TokenStream> = mi.params.iter().map(|p| self.storage(&p.storage)).collect();
        let pdocs: Vec<TokenStream> = mi
            .params
            .iter()
            .map(|p| doc(&format!("Parameter `{}`.", p.name)))
            .collect();
        let lstore: Vec<TokenStream> = l.locals.iter().map(|x| self.storage(&x.storage)).collect();
        let pc_ty = if l.blocks.len() <= 256 {
            quote!(u8)
        } else {
            quote!(u16)
        };
        let header = quote_spanned! {mi.name.span()=>
            #(#docs)*
            // Plain data: a copy (a refinement kept in the plan's tree, a choice point's
            // frames) is a move of bytes.
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct
        };
        quote! {
            #header #frame {
                #(#pdocs pub #pfields: #pstore,)*
                #(#lfields: #lstore,)*
                __rae_pc: #pc_ty,
                __rae_branch_pcs: [#pc_ty; #branch_count],
            }
        }
    }

    /// `task()` (the task instance the frame serves, from its bound parameters) and `Display`.
    fn task_and_display(&self, mi: &MethodInfo, frame: &Ident, pfields: &[Ident]) -> TokenStream {
        let task = &self.m.tasks[mi.target];
        let task_variant = camel(&task.name);
        let task_fields: Vec<&Ident> = task.params.iter().map(|p| &p.name).collect();
        let task_values: Vec<TokenStream> = mi
            .bound
            .iter()
            .zip(&task.params)
            .map(|(j, tp)| {
                let f = &pfields[*j];
                match &tp.storage {
                    Storage::Int(i) => quote!(self.#f as #i),
                    _ => quote!(self.#f),
                }
            })
            .collect();
        let shown: Vec<TokenStream> = pfields.iter().map(|f| quote!(&self.#f)).collect();
        let fmt = self.fmt_call(&mi.name.to_string(), &shown);
        quote! {
            #[allow(unused_variables, unused_mut, unreachable_code, clippy::all)]
            impl #frame {
                fn task(&self) -> Task {
                    Task::#task_variant { #(#task_fields: #task_values,)* }
                }
            }
            impl ::core::fmt::Display for #frame {
                fn fmt(&self, __rae_f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                    #fmt
                }
            }
        }
    }

    /// The stop condition, as a test on `self` and the state `s`.
    fn stop(&self, l: &Lowered, pre_ctx: Ctx) -> TokenStream {
        match &l.stop {
            // A stop condition that cannot be evaluated does not stop the method.
            Some(e) => self.expr(e, pre_ctx),
            None => quote!(false),
        }
    }

    /// `scan`'s parameters: the task's arguments `t0, t1, ...` with their storage types.
    fn task_args(&self, mi: &MethodInfo) -> (Vec<Ident>, Vec<TokenStream>) {
        let task = &self.m.tasks[mi.target];
        let targs: Vec<Ident> = (0..task.params.len())
            .map(|k| format_ident!("__rae_t{}", k))
            .collect();
        let tstore: Vec<TokenStream> = task
            .params
            .iter()
            .map(|p| self.storage(&p.storage))
            .collect();
        (targs, tstore)
    }
    /// One match arm per block: its local assignments, then its terminator.
    fn arms(
        &self,
        l: &Lowered,
        lfields: &[Ident],
        body_ctx: Ctx,
        branch_count: usize,
    ) -> Vec<TokenStream> {
        let done_pc = l.blocks.len();
        let mut arms = Vec::new();
        for (b, block) in l.blocks.iter().enumerate() {
            let pc = Literal::usize_unsuffixed(b);
            let ops: Vec<TokenStream> = block
                .ops
                .iter()
                .map(|(k, e)| {
                    let f = &lfields[*k];
                    let v = self.expr(e, body_ctx);
                    quote!(self.#f = #v;)
                })
                .collect();
            let term = self.terminator(&block.term, lfields, body_ctx, branch_count, done_pc);
            arms.push(quote!(#pc => { #(#ops)* #term }));
        }
        arms
    }
    /// The code of a block's terminator: a jump, a test, or a step that returns to the engine.
    fn terminator(
        &self,
        term: &Term,
        lfields: &[Ident],
        body_ctx: Ctx,
        branch_count: usize,
        done_pc: usize,
    ) -> TokenStream {
        match term {
            Term::Goto(n) => goto(*n),
            Term::If { cond, then, els } => {
                let c = self.expr(cond, body_ctx);
                let (t, e) = (
                    Literal::usize_unsuffixed(*then),
                    Literal::usize_unsuffixed(*els),
                );
                quote!(self.__rae_pc = if #c { #t } else { #e };)
            }
            Term::IfExists {
                local,
                ty,
                cond,
                then,
                els,
            } => {
                let f = &lfields[*local];
                let tn = &self.m.types[*ty].name;
                let j = self.kept_cond(*local, *ty, cond);
                let c = self.expr(
                    cond,
                    Ctx {
                        loops: j.is_some(),
                        ..body_ctx
                    },
                );
                let (t, e) = (
                    Literal::usize_unsuffixed(*then),
                    Literal::usize_unsuffixed(*els),
                );
                let scan = quote! {
                    let mut __rae_found = false;
                    for __rae_o in #tn::active(__rae_s) {
                        self.#f = __rae_o;
                        if #c { __rae_found = true; break; }
                    }
                    self.__rae_pc = if __rae_found { #t } else { #e };
                };
                // Where the state keeps the condition's witnesses, the first is read; a
                // first that cannot be evaluated is left to the scan, which fails there.
                match j {
                    Some(j) => Self::kept_exists(j, f, tn, &t, &e, &scan),
                    None => scan,
                }
            }
            Term::Assign {
                var,
                args,
                value,
                next,
            } => {
                let v = &self.m.vars[*var];
                let variant = camel(&v.name);
                let pn: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
                let av: Vec<TokenStream> = args.iter().map(|a| self.expr(a, body_ctx)).collect();
                let val = self.expr(value, body_ctx);
                let g = goto(*next);
                quote! {
                    let __rae_fact = Fact::#variant { #(#pn: #av,)* value: #val };
                    #g
                    return __rae_core::Step::Assign(__rae_fact);
                }
            }
            Term::Command { cmd, args, next } => self.command_step(*cmd, args, *next, body_ctx),
            Term::Task { task, args, next } => self.task_step(*task, args, *next, body_ctx),
            Term::Concurrent { branches, next } => {
                self.concurrent(branches, *next, branch_count, done_pc)
            }
            Term::Suspend { next } => {
                let g = goto(*next);
                quote!(#g return __rae_core::Step::Suspend;)
            }
            Term::WaitUntil { cond, next } => {
                let c = self.expr(cond, body_ctx);
                let g = goto(*next);
                quote!(if #c { #g } else { return __rae_core::Step::Wait; })
            }
            Term::Fail => quote!(return __rae_core::Step::Fail(__rae_core::Failure::Fail);),
            Term::Done => quote!(return __rae_core::Step::Done;),
        }
    }

    /// A command: built from its arguments, returned to the engine to trigger.
    fn command_step(&self, cmd: usize, args: &[TExpr], next: usize, body_ctx: Ctx) -> TokenStream {
        let built = self.build(quote!(Command), &self.m.commands[cmd], args, body_ctx);
        let g = goto(next);
        quote! {
            let __rae_command = #built;
            #g
            return __rae_core::Step::Command(__rae_command);
        }
    }

    /// A subtask: built from its arguments, returned to the engine to refine.
    fn task_step(&self, task: usize, args: &[TExpr], next: usize, body_ctx: Ctx) -> TokenStream {
        let built = self.build(quote!(Task), &self.m.tasks[task], args, body_ctx);
        let g = goto(next);
        quote! {
            let __rae_task = #built;
            #g
            return __rae_core::Step::Task(__rae_task);
        }
    }

    /// `concurrent!`: each branch's first block into `branch_pcs` (unused ones past the end), then the split.
    fn concurrent(
        &self,
        branches: &[usize],
        next: usize,
        branch_count: usize,
        done_pc: usize,
    ) -> TokenStream {
        let n = branches.len() as u8;
        let starts = branches.iter().map(|b| Literal::usize_unsuffixed(*b));
        let rest = (branches.len()..branch_count).map(|_| Literal::usize_unsuffixed(done_pc));
        let g = goto(next);
        quote! {
            self.__rae_branch_pcs = [#(#starts,)* #(#rest,)*];
            #g
            return __rae_core::Step::Concurrent(#n);
        }
    }

    /// The terms `instance()` sums to number the frame's instance: each free parameter's
    /// position in its type times its stride. A free parameter holds an object of its type
    /// (the scan that built the frame took it from the type's objects, or checked it), so its
    /// position is its distance from the type's first object, with no test of the range (the
    /// tests took 116 bytes of the door firmware's flash on the micro:bit).
    fn instance_terms(&self, mi: &MethodInfo, pfields: &[Ident]) -> Vec<TokenStream> {
        crate::scan::digits(self.m, mi)
            .into_iter()
            .map(|(j, _, stride)| {
                let f = &pfields[j];
                let stride = Literal::u16_unsuffixed(stride as u16);
                match self.m.single_type(&mi.params[j].ty) {
                    Some(t) => {
                        let tn = &self.m.types[t].name;
                        quote!(+ (self.#f.0.wrapping_sub(#tn::FIRST) as u16) * #stride)
                    }
                    None => quote!(+ (self.#f as u16) * #stride),
                }
            })
            .collect()
    }
}

/// `resume` (one step of the body from `pc`) and `resume_branch` (the same arms run with a
/// branch's own program counter).
/// `waits_for`: the words for the `wait_until` the body or a branch stands at;
/// `waits_on_facts`: the variables it reads when only facts write them.
fn waits_for(l: &Lowered) -> TokenStream {
    let pcs = l
        .wait_texts
        .iter()
        .map(|(b, _)| Literal::usize_unsuffixed(*b));
    let texts = l.wait_texts.iter().map(|(_, t)| t);
    let fact_pcs = l
        .wait_facts
        .iter()
        .map(|(b, _)| Literal::usize_unsuffixed(*b));
    let fact_names = l.wait_facts.iter().map(|(_, names)| names);
    quote! {
        fn waits_for(&self, branch: u8) -> ::core::option::Option<&'static str> {
            let pc = match (branch as usize).checked_sub(1) {
                ::core::option::Option::None => self.__rae_pc as usize,
                ::core::option::Option::Some(k) => *self.__rae_branch_pcs.get(k)? as usize,
            };
            match pc {
                #(#pcs => ::core::option::Option::Some(#texts),)*
                _ => ::core::option::Option::None,
            }
        }

        fn waits_on_facts(&self, branch: u8) -> ::core::option::Option<&'static [&'static str]> {
            let pc = match (branch as usize).checked_sub(1) {
                ::core::option::Option::None => self.__rae_pc as usize,
                ::core::option::Option::Some(k) => *self.__rae_branch_pcs.get(k)? as usize,
            };
            match pc {
                #(#fact_pcs => ::core::option::Option::Some(&[#(#fact_names),*]),)*
                _ => ::core::option::Option::None,
            }
        }
    }
}

fn resume_items(frame: &Ident, arms: &[TokenStream]) -> TokenStream {
    quote! {
        #[allow(unused_variables, unused_mut, unreachable_code, clippy::all)]
        impl #frame {
        fn resume(&mut self, __rae_s: &State) -> __rae_core::Step<Domain> {
            loop {
                match self.__rae_pc {
                    #(#arms)*
                    _ => return __rae_core::Step::Done,
                }
            }
        }

        /// Runs branch `branch` (1-based) of the open `concurrent!`, or the body for 0.
        fn resume_branch(&mut self, branch: u8, __rae_s: &State) -> __rae_core::Step<Domain> {
            let ::core::option::Option::Some(k) = (branch as usize).checked_sub(1) else {
                return self.resume(__rae_s);
            };
            let ::core::option::Option::Some(&pc) = self.__rae_branch_pcs.get(k) else {
                return __rae_core::Step::Done;
            };
            let main = ::core::mem::replace(&mut self.__rae_pc, pc);
            let step = self.resume(__rae_s);
            if let ::core::option::Option::Some(slot) = self.__rae_branch_pcs.get_mut(k) {
                *slot = self.__rae_pc;
            }
            self.__rae_pc = main;
            step
        }
        }
    }
}

/// `self.__rae_pc = n;`
fn goto(n: usize) -> TokenStream {
    let n = Literal::usize_unsuffixed(n);
    quote!(self.__rae_pc = #n;)
}

/// The most branches any `concurrent!` of the method has: the length of `branch_pcs`.
/// A frame above this many bytes is a cost the author should see: every entry of every
/// refinement stack holds one as large as the domain's largest, an engine `Rae<D, 4, 16>` 64 of
/// them (16 KiB at this size, past a small controller's RAM), a planner `LEN` of them.
const LARGE_FRAME: u64 = 256;

/// The bytes of method `l`'s frame as `frame_struct` lays it out: its fields, rounded up to the
/// widest (rustc reorders them, so no padding sits between).
fn frame_bytes(m: &crate::analyse::Model, mi: &MethodInfo, l: &Lowered) -> u64 {
    let pc = if l.blocks.len() <= 256 { 1 } else { 2 };
    let fields: Vec<u64> = mi
        .params
        .iter()
        .map(|p| super::state::storage_bytes(m, &p.storage))
        .chain(
            l.locals
                .iter()
                .map(|x| super::state::storage_bytes(m, &x.storage)),
        )
        .chain(std::iter::repeat_n(pc, 1 + branch_count(l)))
        .collect();
    let align = fields.iter().copied().max().unwrap_or(1);
    fields.iter().sum::<u64>().div_ceil(align) * align
}

/// A note at the method whose frame is the largest, when it is large: its size, and what the
/// engine and the planners multiply it by, which nothing else shows.
pub fn frame_warnings(
    m: &crate::analyse::Model,
    lowered: &[Lowered],
) -> Vec<crate::error::Warning> {
    let widest = m
        .methods
        .iter()
        .zip(lowered)
        .map(|(mi, l)| (mi, l, frame_bytes(m, mi, l)))
        .max_by_key(|(_, _, n)| *n);
    let Some((mi, l, n)) = widest.filter(|(_, _, n)| *n > LARGE_FRAME) else {
        return Vec::new();
    };
    vec![crate::error::Warning {
        span: mi.name.span(),
        item: "frame_that_is_large",
        note: format!(
            "the frame of `{}` takes about {n} bytes ({} parameter(s), {} local(s), the program counters): every entry of every refinement stack holds a frame as large as the domain's largest, so an engine `Rae<D, 4, 16>` holds 64 of them ({} bytes) and a planner `Serpe<D, DEPTH, LEN>` `LEN` of them ({} bytes at `LEN` = 256); move part of the body into a subtask (a method of its own, with its own frame) or declare fewer locals",
            mi.name,
            mi.params.len(),
            l.locals.len(),
            n * 64,
            n * 256
        ),
    }]
}

fn branch_count(l: &Lowered) -> usize {
    l.blocks
        .iter()
        .filter_map(|b| match &b.term {
            Term::Concurrent { branches, .. } => Some(branches.len()),
            _ => None,
        })
        .max()
        .unwrap_or(0)
}
