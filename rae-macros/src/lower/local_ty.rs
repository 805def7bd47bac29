//! The annotation of a local: a Rust-like type (`Robot`, `Option<Robot>`, `bool`, `u8`) or a
//! range written as in `state!` (`Robot | nil`, `u8 in 0..=9`), which the parser wrapped.

use super::*;
use crate::analyse::{IntKind, ObjSet, Ty};
use crate::parse::Alt;
use syn::spanned::Spanned;

impl Lower<'_> {
    pub(super) fn local_ty(&mut self, t: &syn::Type) -> Option<Ty> {
        if let syn::Type::Macro(m) = t {
            if m.mac.path.is_ident(crate::parse::RANGE_MACRO) {
                return self.range_ty(&m.mac);
            }
        }
        let syn::Type::Path(p) = t else {
            self.err(
                t.span(),
                "a local's type is an object type, `bool`, `Option<Type>` or an integer type",
            );
            return None;
        };
        let seg = p.path.segments.last()?;
        let name = seg.ident.to_string();
        if let Some((lo, hi)) = IntKind::from_name(&name).map(IntKind::bounds) {
            return Some(Ty::Int { lo, hi });
        }
        if name == "bool" {
            return Some(Ty::Bool);
        }
        if name == "Option" {
            if let syn::PathArguments::AngleBracketed(a) = &seg.arguments {
                if let Some(syn::GenericArgument::Type(inner)) = a.args.first() {
                    let mut ty = self.local_ty(inner)?;
                    if let Ty::Obj(s) = &mut ty {
                        s.nil = true;
                        return Some(ty);
                    }
                }
            }
            self.err(t.span(), "`Option` takes an object type: `Option<Type>`");
            return None;
        }
        match self.m.type_names.get(&name) {
            Some(&ty) => Some(self.obj_ty(ty)),
            None => {
                let types = self.m.type_names.keys().map(String::as_str);
                let hint = crate::suggest::hint(&name, types.chain(["bool", "Option"]));
                self.err(
                    seg.ident.span(),
                    format!("unknown object type `{name}`{hint}"),
                );
                None
            }
        }
    }

    /// A range as in `state!`, made only of names the domain declares.
    fn range_ty(&mut self, mac: &syn::Macro) -> Option<Ty> {
        let te = match mac.parse_body::<crate::parse::TypeExpr>() {
            Ok(te) => te,
            Err(e) => {
                self.errors.push(e);
                return None;
            }
        };
        let mut set = ObjSet::default();
        let mut scalar = None;
        for alt in &te.alts {
            match alt {
                Alt::Nil => set.nil = true,
                Alt::Bool(_) => scalar = Some(Ty::Bool),
                Alt::Int {
                    lo,
                    hi,
                    storage,
                    span,
                } => {
                    let kind = IntKind::from_name(&storage.to_string()).unwrap_or(IntKind::I32);
                    let (min, max) = kind.bounds();
                    if lo > hi || *lo < min || *hi > max {
                        self.err(*span, format!("`{storage} in {lo}..={hi}` is not a range of `{storage}` ({min}..={max}); write `{storage} in lo..=hi` with lo <= hi inside it"));
                        return None;
                    }
                    scalar = Some(Ty::Int { lo: *lo, hi: *hi });
                }
                Alt::Name(i) => {
                    let name = i.to_string();
                    if let Some(&t) = self.m.type_names.get(&name) {
                        set.types.insert(t);
                    } else if let Some(&id) = self.m.object_names.get(&name) {
                        set.syms.insert(id);
                    } else {
                        let names = self.m.type_names.keys().chain(self.m.object_names.keys());
                        let hint = crate::suggest::hint_or(
                            &name,
                            names.map(String::as_str).chain(["nil"]),
                            "; a local's range is made of names declared in `state!`, and `nil`",
                        );
                        self.err(i.span(), format!("`{name}` is not an object type, object or symbol of the domain{hint}"));
                        return None;
                    }
                }
            }
        }
        match scalar {
            Some(_) if te.alts.len() > 1 => {
                self.err(
                    te.span,
                    "`bool` and integer ranges cannot be joined with other values by `|`",
                );
                None
            }
            Some(ty) => Some(ty),
            None => Some(Ty::Obj(set)),
        }
    }
}
