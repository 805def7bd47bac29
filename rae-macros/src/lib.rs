#![warn(clippy::too_many_lines)]
#![doc = include_str!("../../docs/dsl.md")]
//!
//! ## Inside the macro
//!
//! Four stages, one module each, with one file per construct inside: `parse` (tokens to
//! declarations; a file per declaration macro), `analyse` (names, objects, ranges; a file per
//! pass), `lower` (bodies checked in `lower/check.rs` and `lower/operators.rs`, lowered to a
//! control-flow graph in `lower/body.rs` and `lower/control.rs`, loops proven to pass a step
//! in `lower/spin.rs`, the task depth in
//! `lower/depth.rs`, narrowing by tests in `lower/narrow.rs`, locals' ranges in
//! `lower/local_ty.rs`, derived functions inlined (or, where they call themselves, made loops) in `lower/function.rs`, dead declarations
//! in `lower/dead.rs`, degenerate declarations in `lower/degenerate.rs`, declarations that
//! contradict each other in `lower/contradictions.rs`, bodies followed over the commands' models
//! in `lower/symbolic.rs` (what a command's `senses:` lets the platform change in `lower/senses.rs`, integers as intervals in `lower/intervals.rs`), values nothing writes in `lower/values.rs`, holds written by hand in `lower/holds.rs`, claims written by hand in `lower/claims.rs`) and `codegen` (Rust items; a file per generated family, warnings as
//! deprecated constants in `codegen/warnings.rs`). Beside them, `scan` plans each method's
//! instance enumeration (which free parameters a precondition fixes, where each conjunct is
//! tested; written out by `codegen/scan.rs`), `bounds` computes the work per step and checks
//! the attribute's budget, and `hash` the domain's fingerprint, and `suggest` the one "did you mean" every name resolved
//! anywhere is answered with, and `allow` the warnings a declaration's `#[allow(..)]` silences. Errors of every stage are collected and reported together; a check
//! that failed returns `error::Reported` once its error is pushed.

mod allow;
mod analyse;
mod bounds;
mod codegen;
mod error;
mod hash;
mod lower;
mod parse;
mod scan;
mod suggest;

use proc_macro::TokenStream;

/// Compiles a domain module. See the crate's README for the language.
#[proc_macro_attribute]
pub fn domain(attr: TokenStream, item: TokenStream) -> TokenStream {
    let mut errors = Vec::new();
    let budget = bounds::budget(attr.into(), &mut errors);
    let item: proc_macro2::TokenStream = item.into();
    let module = item.clone();
    let mut d = match parse::domain(item, &mut errors) {
        Ok(d) => d,
        Err(e) => return e.to_compile_error().into(),
    };
    // A declaration that did not parse is missing from the model: checking names against it
    // would only add errors that follow from the first.
    if !errors.is_empty() {
        return combine(errors).to_compile_error().into();
    }
    let allows = allow::Allows::take(&mut d.decls);
    let mut model = analyse::analyse(&d.decls, &mut errors);
    model.hash = hash::with_behaviour(model.hash, &module);
    for k in 0..model.functions.len() {
        let body = lower::check_function(&model, k, &mut errors);
        model.functions[k].lowered = body;
    }
    let model = model;
    let mut lowered: Vec<_> = (0..model.methods.len())
        .map(|k| lower::lower(&model, k, &mut errors))
        .collect();
    let models: Vec<_> = (0..model.commands.len())
        .map(|k| lower::lower_model(&model, k, &mut errors))
        .collect();
    lower::explain_waits(&model, &mut lowered, &models);
    let lowered = lowered;
    let costs: Vec<_> = (0..model.commands.len())
        .map(|k| lower::lower_cost(&model, k, &mut errors))
        .collect();
    let goals: Vec<_> = (0..model.tasks.len())
        .map(|k| lower::lower_goal(&model, k, &mut errors))
        .collect();
    let mut warnings = lower::dead(&model, &lowered, &mut errors);
    warnings.extend(lower::fixed_tests(&model, &lowered, &goals));
    warnings.extend(lower::fixed_models(&model, &models));
    warnings.extend(lower::void_effects(&model, &models));
    warnings.extend(lower::after_goal(&model, &lowered, &goals, &models));
    warnings.extend(lower::self_deadlock(&model, &lowered, &models));
    warnings.extend(lower::symbolic(&model, &lowered, &goals, &models));
    warnings.extend(lower::unwritten_values(&model, &lowered, &goals, &models));
    warnings.extend(lower::hand_holds(&model, &lowered, &models));
    warnings.extend(lower::hand_claims(&model, &lowered));
    warnings.extend(lower::detours(&model, &lowered, &models));
    warnings.extend(lower::degenerate(&model, &lowered));
    warnings.extend(lower::contradictions(&model));
    warnings.extend(lower::rigid_data(&model));
    warnings.extend(lower::races(&model, &lowered, &models));
    warnings.extend(codegen::size_warnings(&model));
    warnings.extend(codegen::frame_warnings(&model, &lowered));
    if !errors.is_empty() {
        return combine(errors).to_compile_error().into();
    }
    let figures = bounds::bounds(&model, &lowered);
    bounds::check(&model, &figures, &budget, &mut errors);
    if !errors.is_empty() {
        return combine(errors).to_compile_error().into();
    }
    let mut out = codegen::generate(
        &d,
        &model,
        &lowered,
        codegen::Commands {
            models: &models,
            costs: &costs,
        },
        &goals,
        &figures,
        &budget,
    );
    warnings.extend(model.warnings.iter().cloned());
    warnings.retain(|w| allows.keep(w));
    out.extend(codegen::warnings(&warnings));
    if std::env::var_os("RAE_EXPAND").is_some() {
        let _ = std::fs::write(expansion_path(&d.ident), out.to_string());
    }
    out.into()
}

/// Where `RAE_EXPAND` writes a module's expansion: named by the crate, the file and line of the
/// attribute, and the module, so two modules of one name (a crate's several `mod model`) or of
/// two crates do not overwrite each other: `$TMPDIR/rae-expansion-domains-src_door_rs-14-model.rs`.
fn expansion_path(module: &proc_macro2::Ident) -> std::path::PathBuf {
    let at = proc_macro::Span::call_site();
    let krate = std::env::var("CARGO_CRATE_NAME").unwrap_or_default();
    let file: String = at
        .file()
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    let name = format!("rae-expansion-{krate}-{file}-{}-{module}.rs", at.line());
    std::env::temp_dir().join(name)
}

/// All errors as one, in the order they were found.
fn combine(errors: Vec<syn::Error>) -> syn::Error {
    let mut iter = errors.into_iter();
    let mut all = iter
        .next()
        .unwrap_or_else(|| syn::Error::new(proc_macro2::Span::call_site(), "no error"));
    for e in iter {
        all.combine(e);
    }
    all
}
