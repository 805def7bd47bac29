//! A method's `reserves:` clause: each name is a parameter of an object type or a named
//! object, none twice, at most `RESERVE_MAX` of them.

use super::*;

/// The most objects one method reserves: `rae_core::acting::reserve::RESERVE_MAX`.
pub const RESERVE_MAX: usize = 4;

impl Analyser {
    /// The reservations of method `md`, whose parameters are `params`; a name that is none is
    /// an error at it, and is left out.
    pub(super) fn reserves(
        &mut self,
        md: &parse::MethodDecl,
        params: &[ParamInfo],
    ) -> Vec<Reserve> {
        let mut out: Vec<(Reserve, &Ident)> = Vec::new();
        for name in &md.reserves {
            let Some(r) = self.reserve(md, name, params) else {
                continue;
            };
            if let Some((_, first)) = out.iter().find(|(o, _)| *o == r) {
                let first = suggest::first_at(first.span());
                self.err(
                    name.span(),
                    format!(
                        "`{name}` is reserved twice by method `{}`; {first}",
                        md.name
                    ),
                );
                continue;
            }
            if out.len() == RESERVE_MAX {
                self.err(
                    name.span(),
                    format!("method `{}` reserves more than {RESERVE_MAX} objects; an instance holds at most {RESERVE_MAX} (split the work into subtasks that each reserve some)", md.name),
                );
                continue;
            }
            out.push((r, name));
        }
        out.into_iter().map(|(r, _)| r).collect()
    }

    fn reserve(
        &mut self,
        md: &parse::MethodDecl,
        name: &Ident,
        params: &[ParamInfo],
    ) -> Option<Reserve> {
        let text = name.to_string();
        if let Some(k) = params.iter().position(|p| p.name == *name) {
            return match &params[k].ty {
                Ty::Obj(set) if !set.types.is_empty() => Some(Reserve::Param(k)),
                ty => {
                    let ty = self.m.describe(ty);
                    self.err(name.span(), format!("parameter `{name}` of method `{}` takes {ty}, not objects: only an object can be reserved (a parameter of an object type, or a named object)", md.name));
                    None
                }
            };
        }
        if let Some(&n) = self.m.object_names.get(&text) {
            if self.m.objects[n as usize - 1].ty.is_some() {
                return Some(Reserve::Object(n));
            }
            self.err(name.span(), format!("`{name}` is a symbol, not an object of a type: only an object can be reserved (a parameter of an object type, or a named object)"));
            return None;
        }
        let objects = self
            .m
            .object_names
            .iter()
            .filter(|(_, &n)| self.m.objects[n as usize - 1].ty.is_some())
            .map(|(s, _)| s.as_str());
        let names = params
            .iter()
            .map(|p| p.name.to_string())
            .collect::<Vec<_>>();
        let hint = suggest::hint_or(
            &text,
            names.iter().map(String::as_str).chain(objects),
            "; a method reserves its parameters of an object type or named objects",
        );
        self.err(
            name.span(),
            format!("unknown name `{name}` in `reserves:` of method `{}`: not a parameter or object{hint}", md.name),
        );
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn model(tokens: proc_macro2::TokenStream) -> (Model, Vec<String>) {
        let mut errors = Vec::new();
        let d = parse::domain(tokens, &mut errors).unwrap();
        let m = analyse(&d.decls, &mut errors);
        (m, errors.into_iter().map(|e| e.to_string()).collect())
    }

    #[test]
    fn a_free_parameter_and_a_named_object_are_reserved_in_the_clauses_order() {
        let (m, errors) = model(quote! { mod d {
            state! { type Robot = { r1, r2 }; type Charger = { charger }; }
            action! { plug(r: Robot); }
            task! { charge(); }
            method! { m(r: Robot) for charge() reserves: charger, r { plug(r) } }
        } });
        assert!(errors.is_empty(), "{errors:?}");
        let charger = m.object_names["charger"];
        assert_eq!(
            m.methods[0].reserves,
            [Reserve::Object(charger), Reserve::Param(0)]
        );
    }

    #[test]
    fn a_bool_parameter_is_not_reserved() {
        let (m, errors) = model(quote! { mod d {
            state! { type Robot = { r1 }; }
            action! { plug(r: Robot); }
            task! { charge(fast: bool); }
            method! { m(r: Robot, fast: bool) for charge(fast) reserves: fast { plug(r) } }
        } });
        assert!(m.methods[0].reserves.is_empty());
        assert!(
            errors[0].contains("only an object can be reserved"),
            "{errors:?}"
        );
    }
}
