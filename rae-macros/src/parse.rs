//! Stage 1: the tokens of a `#[domain] mod` into the declarations it holds.
//!
//! Only syntax is checked here. Method bodies and preconditions are Rust-shaped, so syn parses
//! them as statements and expressions and the later stages give them their meaning.

use proc_macro2::{Span, TokenStream};
use syn::parse::{ParseStream, Parser};
use syn::punctuated::Punctuated;
use syn::{parenthesized, Attribute, Expr, Ident, Item, LitInt, Stmt, Token};

mod action;
mod function;
mod goal;
mod locals;
mod method;
mod state;

use action::sig;
use function::function;
use goal::goal;
pub use locals::RANGE_MACRO;
use method::method;
use state::state_items;
pub use state::type_expr;

/// The prefix of every name the generated code gives its own bindings, fields and helpers.
pub const RESERVED: &str = "__rae_";

/// Every identifier of the module that starts with [`RESERVED`] is an error at it: so no name
/// of the author's can meet one of the generated code's, whatever the scope.
fn reserved(tokens: TokenStream, errors: &mut Vec<syn::Error>) {
    for tree in tokens {
        match tree {
            proc_macro2::TokenTree::Ident(i) if i.to_string().starts_with(RESERVED) => {
                errors.push(syn::Error::new(
                    i.span(),
                    format!("`{i}`: names starting with `{RESERVED}` are the generated code's; rename it"),
                ));
            }
            proc_macro2::TokenTree::Group(g) => reserved(g.stream(), errors),
            _ => {}
        }
    }
}

/// A whole domain module.
pub struct Domain {
    pub attrs: Vec<Attribute>,
    pub vis: syn::Visibility,
    pub ident: Ident,
    /// Items of the module that are not declarations: passed through untouched.
    pub items: Vec<Item>,
    pub decls: Decls,
}

/// The declarations, in source order within each kind.
#[derive(Default)]
pub struct Decls {
    pub types: Vec<TypeDecl>,
    pub vars: Vec<VarDecl>,
    pub rigids: Vec<RigidDecl>,
    pub commands: Vec<Sig>,
    pub tasks: Vec<Sig>,
    pub events: Vec<Sig>,
    pub goals: Vec<Sig>,
    pub functions: Vec<FunctionDecl>,
    pub methods: Vec<MethodDecl>,
}

/// `name(params) -> range = expression;`: a derived function.
pub struct FunctionDecl {
    pub docs: Vec<Attribute>,
    pub name: Ident,
    pub params: Vec<Param>,
    pub range: TypeExpr,
    pub body: Expr,
}

/// `type Robot = { r1, r2 };` or `type Block = 100;`
pub struct TypeDecl {
    pub docs: Vec<Attribute>,
    pub name: Ident,
    pub objects: Objects,
}

/// The objects of a type: named, counted, or up to a capacity with the active count set when
/// the state is built (`..=64`).
pub enum Objects {
    Named(Vec<Ident>),
    Counted(LitInt),
    Capacity(LitInt),
}

/// `name: type`
pub struct Param {
    pub name: Ident,
    pub ty: TypeExpr,
}

/// A range: alternatives joined by `|`.
#[cfg_attr(test, derive(Debug))]
pub struct TypeExpr {
    pub span: Span,
    pub alts: Vec<Alt>,
}

impl TypeExpr {
    /// The range as text, for comparing two declarations.
    pub fn text(&self) -> String {
        let alts: Vec<String> = self
            .alts
            .iter()
            .map(|a| match a {
                Alt::Name(i) => i.to_string(),
                Alt::Nil => "nil".into(),
                Alt::Bool(_) => "bool".into(),
                Alt::Int {
                    storage, lo, hi, ..
                } => format!("{storage} in {lo}..={hi}"),
            })
            .collect();
        alts.join(" | ")
    }
}

/// One alternative of a range.
#[cfg_attr(test, derive(Debug))]
pub enum Alt {
    /// An object type, or a symbol such as `unknown`.
    Name(Ident),
    /// `nil`, also written `Option<T>`.
    Nil,
    /// `bool`.
    Bool(Span),
    /// `u8 in 0..=100`.
    Int {
        storage: Ident,
        lo: i64,
        hi: i64,
        span: Span,
    },
}

/// `loc(r: Robot) -> Location = loc1;`, or a rigid function or relation given when the state
/// is built: `rigid dist(a: Location, b: Location) -> u8 in 0..=9;`, `rigid adjacent(a: L, b: L);`.
pub struct VarDecl {
    pub docs: Vec<Attribute>,
    pub name: Ident,
    pub params: Vec<Param>,
    pub range: TypeExpr,
    pub default: Option<Expr>,
    /// `rigid`, for a relation or function given per problem (no fact changes it), and whether
    /// it was written as a relation (without `->`).
    pub rigid: Option<(Ident, bool)>,
}

/// `rigid adjacent(a: Dock, b: Dock) = { (d1, d2), (d2, d1) };`: fixed for the domain.
pub struct RigidDecl {
    pub docs: Vec<Attribute>,
    pub name: Ident,
    pub params: Vec<Param>,
    pub tuples: Vec<Punctuated<Ident, Token![,]>>,
}

/// A command, task or event: `take(r: Robot, o: Container, l: Location);`
pub struct Sig {
    pub docs: Vec<Attribute>,
    pub name: Ident,
    pub params: Vec<Param>,
    /// A command's descriptive model: `pre: test` and `eff { assignments }`, for planning.
    pub pre: Option<Expr>,
    /// `senses: x, y`: the state variables whose facts the platform sends when the command
    /// ends (its keyword, then the names).
    pub senses: Option<(Ident, Vec<Ident>)>,
    pub eff: Option<(Ident, Vec<Stmt>)>,
    /// A task's or event's priority on the agenda: `priority 3`.
    pub priority: Option<LitInt>,
    /// A command's time limit in ticks: `timeout 20`.
    pub timeout: Option<LitInt>,
    /// `#[external]`: the wire may start it.
    pub external: Option<Ident>,
    /// A command's declared cost, for the planners' efficiency: `cost 3`, or an expression
    /// over its parameters and rigid functions, `cost dist(from, to)`.
    pub cost: Option<Expr>,
    /// A command's weighted outcomes: the weights of `eff w { .. }` and of `| w fail`.
    pub odds: Option<(syn::LitFloat, syn::LitFloat)>,
}

/// `m_fetch(r: Robot, c: Container) for fetch(r, c) pre: test { body }`
pub struct MethodDecl {
    pub docs: Vec<Attribute>,
    pub name: Ident,
    pub params: Vec<Param>,
    pub target: Ident,
    pub target_args: Vec<Ident>,
    pub pre: Option<Expr>,
    /// A condition that, once true while the method runs, fails it: `stop: test`.
    pub stop: Option<Expr>,
    /// The objects the instance holds while it runs: `reserves: r, charger`.
    pub reserves: Vec<Ident>,
    pub body: Vec<Stmt>,
}

/// The declaration macros the domain understands.
const DECLARATION_MACROS: &str =
    "`state!`, `action!`, `task!`, `event!`, `goal!`, `function!` or `method!`";

/// Their names, for "did you mean".
const DECLARATION_NAMES: [&str; 7] = [
    "state", "action", "task", "event", "goal", "function", "method",
];

/// Parses the module that `#[domain]` is attached to. Errors are collected, not stopped at.
pub fn domain(item: TokenStream, errors: &mut Vec<syn::Error>) -> syn::Result<Domain> {
    reserved(item.clone(), errors);
    let module: syn::ItemMod = syn::parse2(item)?;
    let Some((_, content)) = module.content else {
        return Err(syn::Error::new_spanned(
            &module.ident,
            "a domain is an inline module: write `mod name { ... }`",
        ));
    };
    let mut decls = Decls::default();
    let mut items = Vec::new();
    for item in content {
        let Item::Macro(m) = &item else {
            items.push(item);
            continue;
        };
        let Some(name) = m.mac.path.get_ident().map(|i| i.to_string()) else {
            items.push(item);
            continue;
        };
        let tokens = m.mac.tokens.clone();
        let result = match name.as_str() {
            "state" => state_items.parse2(tokens).map(|(t, v, r)| {
                decls.types.extend(t);
                decls.vars.extend(v);
                decls.rigids.extend(r);
            }),
            "action" => many(sig).parse2(tokens).map(|s| decls.commands.extend(s)),
            "task" => many(sig).parse2(tokens).map(|s| decls.tasks.extend(s)),
            "event" => many(sig).parse2(tokens).map(|s| decls.events.extend(s)),
            "goal" => many(goal).parse2(tokens).map(|s| decls.goals.extend(s)),
            "function" => many(function)
                .parse2(tokens)
                .map(|s| decls.functions.extend(s)),
            "method" => many(method).parse2(tokens).map(|s| decls.methods.extend(s)),
            other => {
                // A macro named like a declaration macro is taken for a misspelled one, not
                // passed on to rustc as the author's own.
                if let Some(near) = crate::suggest::closest(other, DECLARATION_NAMES) {
                    Err(syn::Error::new_spanned(
                        &m.mac.path,
                        format!("unknown declaration macro `{other}!`; did you mean `{near}!`? The declaration macros are {DECLARATION_MACROS}"),
                    ))
                } else {
                    items.push(item);
                    Ok(())
                }
            }
        };
        if let Err(e) = result {
            errors.push(e);
        }
    }
    Ok(Domain {
        attrs: module.attrs,
        vis: module.vis,
        ident: module.ident,
        items,
        decls,
    })
}

/// Zero or more of `one` until the input ends.
fn many<T>(one: fn(ParseStream) -> syn::Result<T>) -> impl Fn(ParseStream) -> syn::Result<Vec<T>> {
    move |input| {
        let mut out = Vec::new();
        while !input.is_empty() {
            out.push(one(input)?);
        }
        Ok(out)
    }
}

type StateItems = (Vec<TypeDecl>, Vec<VarDecl>, Vec<RigidDecl>);

/// `(name: type, ...)`
fn params(input: ParseStream) -> syn::Result<Vec<Param>> {
    let inner;
    parenthesized!(inner in input);
    let mut out = Vec::new();
    while !inner.is_empty() {
        let name: Ident = inner.parse()?;
        inner.parse::<Token![:]>().map_err(|e| {
            syn::Error::new(
                e.span(),
                format!("parameter `{name}` needs a type: `{name}: Type`"),
            )
        })?;
        let ty = type_expr(&inner)?;
        out.push(Param { name, ty });
        if inner.is_empty() {
            break;
        }
        inner.parse::<Token![,]>()?;
    }
    Ok(out)
}

/// Takes `#[external]` out of a declaration's attributes: the rest flow to the generated item.
/// A mark near `external` is a misspelling of it (rustc would only say it cannot find it), and
/// a second one is given twice.
fn external(attrs: Vec<Attribute>) -> syn::Result<(Vec<Attribute>, Option<Ident>)> {
    let mut mark: Option<Ident> = None;
    let mut rest = Vec::new();
    for a in attrs {
        match (&a.meta, a.path().get_ident()) {
            (syn::Meta::Path(_), Some(i)) if i == "external" => {
                if let Some(first) = &mark {
                    let msg = format!(
                        "`#[external]` is given twice; {}",
                        crate::suggest::first_at(first.span())
                    );
                    return Err(syn::Error::new(i.span(), msg));
                }
                mark = Some(i.clone());
            }
            (_, Some(i)) if crate::suggest::closest(&i.to_string(), ["external"]).is_some() => {
                let msg = format!("unknown attribute `#[{i}]`; did you mean `#[external]`?");
                return Err(syn::Error::new(i.span(), msg));
            }
            _ => rest.push(a),
        }
    }
    Ok((rest, mark))
}

fn peek_word(input: ParseStream, word: &str) -> bool {
    input.peek(Ident) && input.fork().parse::<Ident>().is_ok_and(|i| i == word)
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    #[test]
    fn union_range_with_symbol() {
        let t: TypeExpr = syn::parse2(quote!(Location | Robot | unknown)).unwrap();
        let names: Vec<String> = t
            .alts
            .iter()
            .map(|a| match a {
                Alt::Name(i) => i.to_string(),
                _ => "?".into(),
            })
            .collect();
        assert_eq!(names, ["Location", "Robot", "unknown"]);
    }

    #[test]
    fn option_is_nil_alternative() {
        let t: TypeExpr = syn::parse2(quote!(Option<Container>)).unwrap();
        assert!(matches!(t.alts[0], Alt::Name(ref i) if i == "Container"));
        assert!(matches!(t.alts[1], Alt::Nil));
    }

    #[test]
    fn integer_range() {
        let t: TypeExpr = syn::parse2(quote!(i16 in -5..=100)).unwrap();
        assert!(matches!(
            t.alts[0],
            Alt::Int {
                lo: -5,
                hi: 100,
                ..
            }
        ));
    }

    #[test]
    fn method_with_pre_and_body() {
        let m = method
            .parse2(quote! {
                /// doc
                m_search(r: Robot, c: Container) for search(r, c)
                pre: pos(c) == unknown
                { move_to(r, l); fail }
            })
            .unwrap();
        assert_eq!(m.name, "m_search");
        assert_eq!(m.target, "search");
        assert_eq!(m.target_args.len(), 2);
        assert!(m.pre.is_some());
        assert_eq!(m.body.len(), 2);
        assert_eq!(m.docs.len(), 1);
    }

    #[test]
    fn capacity_type_and_rigid_declarations_given_per_problem() {
        let (types, vars, rigids) = state_items
            .parse2(quote! {
                type Place = ..=64;
                rigid road(a: Place, b: Place);
                rigid dist(a: Place, b: Place) -> u8 in 0..=9 = 0;
                rigid fixed(a: Place) = {};
                at() -> Option<Place> = nil;
            })
            .unwrap();
        assert!(matches!(&types[0].objects, Objects::Capacity(n) if n.base10_digits() == "64"));
        let rigid: Vec<(String, Option<bool>)> = vars
            .iter()
            .map(|v| (v.name.to_string(), v.rigid.as_ref().map(|r| r.1)))
            .collect();
        assert_eq!(
            rigid,
            [
                ("road".into(), Some(true)),
                ("dist".into(), Some(false)),
                ("at".into(), None)
            ]
        );
        // A relation given per problem is a `bool` starting `false`.
        assert!(matches!(vars[0].range.alts[..], [Alt::Bool(_)]));
        assert_eq!(rigids.len(), 1, "`= {{}}` is fixed for the domain");
    }

    #[test]
    fn half_open_capacity_is_an_error() {
        let e = state_items
            .parse2(quote!(type Place = ..64;))
            .err()
            .unwrap();
        assert!(e.to_string().contains("with `..=`"), "{e}");
    }

    #[test]
    fn method_reserves_its_objects_before_pre() {
        let m = method
            .parse2(quote! {
                m_charge(r: Robot) for charge(r) reserves: r, charger pre: low(r) { plug(r) }
            })
            .unwrap();
        let names: Vec<String> = m.reserves.iter().map(|i| i.to_string()).collect();
        assert_eq!(names, ["r", "charger"]);
        assert!(m.pre.is_some());
        let none = method.parse2(quote!(m(r: Robot) for go(r) { })).unwrap();
        assert!(none.reserves.is_empty());
    }

    #[test]
    fn method_without_for_is_an_error() {
        let e = method.parse2(quote!(m(r: Robot) { })).err().unwrap();
        assert!(e.to_string().contains("expected `for`"), "{e}");
    }
}
