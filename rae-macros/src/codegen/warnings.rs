//! Warnings: a proc macro cannot emit one itself, so each is a deprecated constant used at the
//! declaration it is about; rustc reports the use, with the note, at that span.

use crate::lower::Warning;
use proc_macro2::TokenStream;
use quote::{format_ident, quote, quote_spanned};

/// One anonymous `const` per warning, beside the module.
pub fn warnings(warnings: &[Warning]) -> TokenStream {
    warnings
        .iter()
        .map(|w| {
            debug_assert!(
                crate::error::WARNINGS.contains(&w.item),
                "warning `{}` is missing from error::WARNINGS",
                w.item
            );
            let item = format_ident!("{}", w.item, span = w.span);
            let note = &w.note;
            let used = quote_spanned! {w.span=> #item };
            quote! {
                const _: () = {
                    #[deprecated(note = #note)]
                    #[allow(non_upper_case_globals)]
                    const #item: () = ();
                    #used
                };
            }
        })
        .collect()
}
