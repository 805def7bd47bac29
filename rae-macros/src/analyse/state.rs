//! Pass 2: state variables (ranges, defaults) and rigid relations (truth tables).

use super::*;
use crate::parse::{self};
use syn::punctuated::Punctuated;
use syn::Token;

impl Analyser {
    pub(super) fn state(&mut self, d: &parse::Decls) {
        self.vars(d);
        self.rigids(d);
    }

    /// State variables: parameters, range and default value.
    fn vars(&mut self, d: &parse::Decls) {
        let a = self;
        for v in &d.vars {
            let params = a.params(&v.params, &format!("state variable `{}`", v.name));
            for p in &params {
                if a.m.single_type(&p.ty).is_none() {
                    let s = v
                        .params
                        .iter()
                        .find(|q| q.name == p.name)
                        .map(|q| q.ty.span)
                        .unwrap_or(p.name.span());
                    a.err(
                        s,
                        format!(
                            "a parameter of state variable `{}` ranges over one object type",
                            v.name
                        ),
                    );
                }
            }
            let Some((ty, storage)) = a.ty(&v.range) else {
                continue;
            };
            let default = match &v.default {
                Some(e) => a
                    .constant(e, &ty, &format!("`{}`", v.name))
                    .unwrap_or(Const::Bool(false)),
                None => a.first_value(&ty),
            };
            a.declare_callable(&v.name, Callable::Var(a.m.vars.len()));
            a.m.vars.push(Var {
                docs: v.docs.clone(),
                name: v.name.clone(),
                params,
                ty,
                storage,
                default,
                rigid: v.rigid.as_ref().map(|(_, relation)| Rigidity {
                    relation: *relation,
                    complete: !*relation && v.default.is_none(),
                }),
            });
        }
    }

    /// A tuple of relation `r` given again: the error names the first.
    fn tuple_twice(&mut self, r: &parse::RigidDecl, tuple: &Punctuated<Ident, Token![,]>) {
        let text = |t: &Punctuated<Ident, Token![,]>| -> Vec<String> {
            t.iter().map(ToString::to_string).collect()
        };
        let first = r.tuples.iter().find(|t| text(t) == text(tuple));
        let first = first
            .and_then(|t| t.first())
            .map_or(r.name.span(), Ident::span);
        self.err(
            tuple.first().map_or(r.name.span(), Ident::span),
            format!(
                "tuple `({})` of relation `{}` is given twice; {}",
                text(tuple).join(", "),
                r.name,
                crate::suggest::first_at(first)
            ),
        );
    }

    /// Rigid relations: parameters checked, listed tuples into a truth table.
    fn rigids(&mut self, d: &parse::Decls) {
        let a = self;
        for r in &d.rigids {
            let params = a.params(&r.params, &format!("relation `{}`", r.name));
            let mut dims = Vec::new();
            for p in &params {
                match a.m.single_type(&p.ty) {
                    Some(t) => dims.push(t),
                    None => a.err(
                        p.name.span(),
                        format!(
                            "a parameter of relation `{}` ranges over one object type",
                            r.name
                        ),
                    ),
                }
            }
            let size: usize = dims.iter().map(|t| a.m.types[*t].count as usize).product();
            let mut table = vec![false; if dims.len() == params.len() { size } else { 0 }];
            if dims.len() == params.len() {
                for tuple in &r.tuples {
                    if tuple.len() != dims.len() {
                        let span = tuple.first().map(|i| i.span()).unwrap_or(r.name.span());
                        a.err(
                            span,
                            format!(
                                "relation `{}` takes {} objects per tuple, found {}",
                                r.name,
                                dims.len(),
                                tuple.len()
                            ),
                        );
                        continue;
                    }
                    let mut index = 0usize;
                    let mut ok = true;
                    for (obj, t) in tuple.iter().zip(&dims) {
                        let (first, end) = a.m.type_range(*t);
                        match a.m.object_names.get(&obj.to_string()) {
                            Some(id) if *id >= first && *id < end => {
                                index =
                                    index * a.m.types[*t].count as usize + (*id - first) as usize;
                            }
                            Some(_) => {
                                a.err(
                                    obj.span(),
                                    format!("`{obj}` is not a {}", a.m.types[*t].name),
                                );
                                ok = false;
                            }
                            None => {
                                let hint = a.object_hint(&obj.to_string());
                                a.err(obj.span(), format!("unknown object `{obj}`{hint}"));
                                ok = false;
                            }
                        }
                    }
                    if ok && std::mem::replace(&mut table[index], true) {
                        a.tuple_twice(r, tuple);
                    }
                }
            }
            a.declare_callable(&r.name, Callable::Rigid(a.m.rigids.len()));
            a.m.rigids.push(Rigid {
                docs: r.docs.clone(),
                name: r.name.clone(),
                params,
                table,
            });
        }
    }
}
