//! The model description language, shared by the derive macro and the command line: a struct
//! whose `f64` fields are the parameters, described by `#[model(...)]`.
//!
//! ```text
//! #[model(
//!     name = "omniwheel",                                  // optional, default: kebab-case type name
//!     coordinates(x, y, theta, chi1, chi2, chi3),
//!     pseudovelocities(nu1, nu2, nu3),
//!     kinematics(                                         // rows of q̇ = V(q)ν
//!         x = R*cos(theta)*nu1 - R*sin(theta)*nu2,
//!         y = R*sin(theta)*nu1 + R*cos(theta)*nu2,
//!         theta = nu3/Lambda,
//!     ),
//!     constraint_matrix(chi1, chi2, chi3) = [[0, 1, sigma], [-1, 0, rho], [0, -1, sigma]],
//!     define(I_S = Lambda^2*M*R^2, J = lambda^2*M*R^2),
//!     kinetic_energy = (M*(dot(x)^2 + dot(y)^2) + I_S*dot(theta)^2
//!                       + J*(dot(chi1)^2 + dot(chi2)^2 + dot(chi3)^2))/2,
//!     potential_energy = 0,                                // optional
//!     normalize = M*R^2,                                   // optional: divide the equations
//!     crate = ::omni,                                      // optional: path of the facade
//! )]
//! ```
//!
//! Field attribute: `#[param(symbol = "Lambda", positive)]` (`positive`, `nonzero` or `real`,
//! the default; `display = "Λ"` and `latex = "\\Lambda"` override the derived displays).

use crate::algebra::{parse_expr, RatFunc, Sign};
use crate::mechanics::spec::linear_in;
use crate::mechanics::{derive, Declaration, Equations, ExprPlace, ModelSpec};
use proc_macro2::{Delimiter, Span, TokenStream, TokenTree};
use quote::ToTokens;
use syn::ext::IdentExt;
use syn::parse::{Parse, ParseStream, Parser};
use syn::spanned::Spanned;
use syn::{Data, DeriveInput, Fields, Ident, Token};

/// `name = "omniwheel"`
pub const NAME: &str = "name";
/// `crate = ::omni`
pub const CRATE: &str = "crate";
/// `coordinates(x, y, theta)`
pub const COORDINATES: &str = "coordinates";
/// `pseudovelocities(nu1, nu2)`
pub const PSEUDOVELOCITIES: &str = "pseudovelocities";
/// `kinematics(x = R*cos(theta)*nu1, ...)`
pub const KINEMATICS: &str = "kinematics";
/// `constraint_matrix(chi1, chi2) = [[0, 1], [1, 0]]`
pub const CONSTRAINT_MATRIX: &str = "constraint_matrix";
/// `define(J = lambda^2*M*R^2)`
pub const DEFINE: &str = "define";
/// `kinetic_energy = M*dot(x)^2/2`
pub const KINETIC_ENERGY: &str = "kinetic_energy";
/// `potential_energy = M*g*z`
pub const POTENTIAL_ENERGY: &str = "potential_energy";
/// `normalize = M*R^2`
pub const NORMALIZE: &str = "normalize";

/// `dissipation = -c/2*(nu1 + Delta/Lambda*nu3)^2` (Rayleigh function Φ(q, ν), Q = ∂Φ/∂ν)
pub const DISSIPATION: &str = "dissipation";
/// `forces(chi1 = b*U1 - c*dot(chi1), ...)` (generalized forces on coordinates)
pub const FORCES: &str = "forces";
/// `time_scale = c/(M*R^2)` (τ = s·t, pseudovelocities rescaled ν = s·ν̃)
pub const TIME_SCALE: &str = "time_scale";
/// `combine(u1 = b*U1/c, ...)` (named input combinations the equations are written in)
pub const COMBINE: &str = "combine";

const KEYS: [&str; 14] = [
    NAME,
    CRATE,
    COORDINATES,
    PSEUDOVELOCITIES,
    KINEMATICS,
    CONSTRAINT_MATRIX,
    DEFINE,
    KINETIC_ENERGY,
    POTENTIAL_ENERGY,
    DISSIPATION,
    FORCES,
    NORMALIZE,
    TIME_SCALE,
    COMBINE,
];

/// A parsed and validated model, with what code generation needs from the Rust side.
#[derive(Clone)]
pub struct ParsedModel {
    /// The validated specification.
    pub spec: ModelSpec,
    /// The struct's name.
    pub ident: Ident,
    /// Path of the omni facade in generated code.
    pub krate: syn::Path,
    /// The parameter fields, in declaration order (parallel to `spec.parameters`).
    pub fields: Vec<Ident>,
}

/// Collects every error of one input, to report them together.
#[derive(Default)]
struct Ctxt {
    errors: Vec<syn::Error>,
}

impl Ctxt {
    fn push(&mut self, e: syn::Error) {
        self.errors.push(e);
    }
    fn error(&mut self, span: Span, msg: impl std::fmt::Display) {
        self.errors.push(syn::Error::new(span, msg));
    }
    fn check(self) -> syn::Result<()> {
        let mut it = self.errors.into_iter();
        match it.next() {
            None => Ok(()),
            Some(mut e) => {
                for x in it {
                    e.combine(x);
                }
                Err(e)
            }
        }
    }
}

/// One `key ...` item of `#[model(...)]`.
struct Item {
    key: Ident,
    /// `key(args)`
    args: Option<(TokenStream, Span)>,
    /// `key = value` or `key(args) = value`
    value: Option<(TokenStream, Span)>,
}

fn take_until_comma(input: ParseStream) -> syn::Result<TokenStream> {
    input.step(|cursor| {
        let mut rest = *cursor;
        let mut out = TokenStream::new();
        while let Some((tt, next)) = rest.token_tree() {
            if let TokenTree::Punct(p) = &tt {
                if p.as_char() == ',' {
                    return Ok((out, rest));
                }
            }
            out.extend(std::iter::once(tt));
            rest = next;
        }
        Ok((out, rest))
    })
}

/// syn reports the end of a sub-stream at the call site (line 1, column 1 in a file; the derive
/// attribute in the compiler): move such errors to the last token, which is where the
/// expression stops (the dangling `+` of `T = a +`).
fn end_at_last_token<T>(ts: &TokenStream, r: syn::Result<T>) -> syn::Result<T> {
    let Err(err) = r else { return r };
    let Some(last) = ts.clone().into_iter().last() else {
        return Err(err);
    };
    let mut out: Option<syn::Error> = None;
    for e in err {
        let msg = e.to_string();
        let e = match msg.strip_prefix("unexpected end of input, ") {
            Some(rest) => syn::Error::new(
                last.span(),
                format!("unexpected end after `{last}`: {rest}"),
            ),
            None => e,
        };
        match &mut out {
            None => out = Some(e),
            Some(o) => o.combine(e),
        }
    }
    Err(out.unwrap_or_else(|| syn::Error::new(last.span(), "invalid expression")))
}

fn span_of(ts: &TokenStream, fallback: Span) -> Span {
    let mut it = ts.clone().into_iter();
    match it.next() {
        None => fallback,
        Some(first) => {
            let last = it.last().map(|t| t.span()).unwrap_or_else(|| first.span());
            first.span().join(last).unwrap_or_else(|| first.span())
        }
    }
}

/// An error over a whole run of tokens, first to last. (A proc macro on stable cannot join
/// spans, so an error at `span_of(ts)` would point at the first token only.)
fn error_over(ts: &TokenStream, fallback: Span, msg: impl std::fmt::Display) -> syn::Error {
    if ts.is_empty() {
        syn::Error::new(fallback, msg)
    } else {
        syn::Error::new_spanned(ts, msg)
    }
}

/// A type as written, without the token printer's spaces (`Vec<f64>`, not `Vec < f64 >`).
fn type_text(ty: &syn::Type) -> String {
    let s = ty.to_token_stream().to_string();
    let c: Vec<char> = s.chars().collect();
    let word = |ch: char| ch.is_alphanumeric() || ch == '_';
    // Keep the spaces that separate words (`&'a mut f64`, `dyn Fn`) and follow `,` or `;`.
    let keep = |prev: char, next: char| {
        (word(prev) && (word(next) || next == '\'')) || matches!(prev, ',' | ';')
    };
    let mut out = String::new();
    for (i, &ch) in c.iter().enumerate() {
        if ch == ' ' && i > 0 && !keep(c[i - 1], c.get(i + 1).copied().unwrap_or(' ')) {
            continue;
        }
        out.push(ch);
    }
    out
}

/// The `#[model(...)]` items of one attribute, read with recovery: a broken item is reported
/// and skipped up to the next comma, so that one mistake shows as one error.
#[derive(Default)]
struct Items {
    items: Vec<Item>,
    errors: Vec<syn::Error>,
    /// Keys of items that did not parse (their absence is not a second mistake).
    broken: Vec<String>,
    /// Whether some part of the attribute could not be read at all (then no key is reported
    /// missing: it may be in the part that was not read).
    incomplete: bool,
}

/// Whether the cursor is at `key(` or `key =` for a model attribute key: the start of the next
/// item when a comma is missing.
fn at_next_key(cursor: syn::buffer::Cursor) -> bool {
    let Some((id, next)) = cursor.ident() else {
        return false;
    };
    if !KEYS.contains(&id.to_string().as_str()) {
        return false;
    }
    next.group(Delimiter::Parenthesis).is_some()
        || matches!(next.punct(), Some((p, _)) if p.as_char() == '=')
}

/// The value of `key = value`: tokens up to a comma, or up to the next item's key when the comma
/// is missing after a complete operand (`name = "x" coordinates(...)`).
fn take_value(input: ParseStream) -> syn::Result<TokenStream> {
    input.step(|cursor| {
        let mut rest = *cursor;
        let mut out = TokenStream::new();
        let mut after_operand = false;
        while let Some((tt, next)) = rest.token_tree() {
            if let TokenTree::Punct(p) = &tt {
                if p.as_char() == ',' {
                    break;
                }
            }
            if after_operand && at_next_key(rest) {
                break;
            }
            after_operand = !matches!(tt, TokenTree::Punct(_));
            out.extend(std::iter::once(tt));
            rest = next;
        }
        Ok((out, rest))
    })
}

/// Skips to just after the next comma (or the end).
fn skip_item(input: ParseStream) {
    let _ = take_until_comma(input);
    let _ = input.parse::<Option<Token![,]>>();
}

fn parse_item(input: ParseStream, key: Ident) -> syn::Result<Item> {
    let mut args = None;
    if input.peek(syn::token::Paren) {
        let content;
        let paren = syn::parenthesized!(content in input);
        args = Some((content.parse::<TokenStream>()?, paren.span.join()));
    }
    let mut value = None;
    if input.peek(Token![=]) {
        let eq: Token![=] = input.parse()?;
        let ts = take_value(input)?;
        if ts.is_empty() {
            return Err(syn::Error::new(
                eq.span,
                format!("expected a value after `{key} =`"),
            ));
        }
        let sp = span_of(&ts, eq.span);
        value = Some((ts, sp));
    }
    if args.is_none() && value.is_none() {
        return Err(syn::Error::new(
            key.span(),
            format!("`{key}` needs a value: `{key} = ...` or `{key}(...)`"),
        ));
    }
    Ok(Item { key, args, value })
}

fn parse_items_recovering(input: ParseStream) -> syn::Result<Items> {
    let mut out = Items::default();
    while !input.is_empty() {
        let key = match Ident::parse_any(input) {
            Ok(k) => k,
            Err(e) => {
                out.errors.push(syn::Error::new(
                    e.span(),
                    "expected a model attribute such as `kinetic_energy = ...`",
                ));
                out.incomplete = true;
                skip_item(input);
                continue;
            }
        };
        let name = key.to_string();
        match parse_item(input, key) {
            Ok(it) => out.items.push(it),
            Err(e) => {
                out.errors.push(e);
                out.broken.push(name);
                skip_item(input);
                continue;
            }
        }
        if input.is_empty() {
            break;
        }
        if input.peek(Token![,]) {
            input.parse::<Token![,]>()?;
        } else if at_next_key(input.cursor()) {
            // A missing comma before the next item: report it and read on.
            out.errors
                .push(input.error("expected `,` between model attributes"));
        } else {
            out.errors
                .push(input.error("expected `,` between model attributes"));
            out.incomplete = true;
            skip_item(input);
        }
    }
    Ok(out)
}

/// The items of an attribute, or the first error (for readers that need no recovery).
fn parse_items(input: ParseStream) -> syn::Result<Vec<Item>> {
    let r = parse_items_recovering(input)?;
    match r.errors.into_iter().next() {
        Some(e) => Err(e),
        None => Ok(r.items),
    }
}

fn ident_list(ts: &TokenStream) -> syn::Result<Vec<Ident>> {
    let parser = |input: ParseStream| {
        let list = input.parse_terminated(Ident::parse, Token![,])?;
        Ok(list.into_iter().collect::<Vec<_>>())
    };
    end_at_last_token(ts, parser.parse2(ts.clone()))
}

/// `name = expr` pairs separated by commas.
fn assignments(ts: &TokenStream) -> syn::Result<Vec<(Ident, TokenStream, Span)>> {
    let parser = |input: ParseStream| {
        let mut out = Vec::new();
        while !input.is_empty() {
            let id: Ident = input
                .parse()
                .map_err(|e| syn::Error::new(e.span(), "expected `name = expression`"))?;
            let eq: Token![=] = input
                .parse()
                .map_err(|e| syn::Error::new(e.span(), format!("expected `=` after `{id}`")))?;
            let ts = take_until_comma(input)?;
            if ts.is_empty() {
                return Err(syn::Error::new(
                    eq.span,
                    format!("expected an expression after `{id} =`"),
                ));
            }
            let sp = span_of(&ts, eq.span);
            out.push((id, ts, sp));
            if !input.is_empty() {
                input.parse::<Token![,]>()?;
            }
        }
        Ok(out)
    };
    end_at_last_token(ts, parser.parse2(ts.clone()))
}

fn expr(ts: &TokenStream, decl: &mut Declaration, place: ExprPlace) -> syn::Result<RatFunc> {
    let scope = decl.scope(place);
    let parser = |input: ParseStream| {
        let e = parse_expr(input, &scope)?;
        if !input.is_empty() {
            return Err(input.error(format!(
                "unexpected token in {}: expressions use + - * / ^ and parentheses",
                place.describe()
            )));
        }
        Ok(e)
    };
    end_at_last_token(ts, parser.parse2(ts.clone()))
}

/// Rows of a matrix literal `[[a, b], [c, d]]`, each with its span.
fn matrix_rows(ts: &TokenStream, span: Span) -> syn::Result<Vec<(Vec<TokenStream>, Span)>> {
    let mut it = ts.clone().into_iter();
    let outer = match (it.next(), it.next()) {
        (Some(TokenTree::Group(g)), None) if g.delimiter() == Delimiter::Bracket => g,
        _ => {
            return Err(syn::Error::new(
                span,
                "the constraint matrix is a list of rows: `[[0, 1, sigma], [-1, 0, rho], ...]`",
            ))
        }
    };
    let mut rows = Vec::new();
    let split = |ts: TokenStream| -> Vec<TokenStream> {
        let mut parts = vec![TokenStream::new()];
        for tt in ts {
            match &tt {
                TokenTree::Punct(p) if p.as_char() == ',' => parts.push(TokenStream::new()),
                _ => parts
                    .last_mut()
                    .expect("nonempty")
                    .extend(std::iter::once(tt)),
            }
        }
        if parts.last().map(|p| p.is_empty()).unwrap_or(false) {
            parts.pop();
        }
        parts
    };
    for part in split(outer.stream()) {
        let mut pit = part.clone().into_iter();
        match (pit.next(), pit.next()) {
            (Some(TokenTree::Group(g)), None) if g.delimiter() == Delimiter::Bracket => {
                rows.push((split(g.stream()), g.span()));
            }
            _ => {
                return Err(syn::Error::new(
                    span_of(&part, span),
                    "each row of the constraint matrix is a bracketed list: `[0, 1, sigma]`",
                ))
            }
        }
    }
    Ok(rows)
}

fn kebab(name: &str) -> String {
    let mut out = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_uppercase() {
            if i > 0 {
                out.push('-');
            }
            out.extend(c.to_lowercase());
        } else if c == '_' {
            out.push('-');
        } else {
            out.push(c);
        }
    }
    out
}

struct FieldParam {
    field: Ident,
    symbol: String,
    span: Span,
    sign: Sign,
    display: Option<String>,
    latex: Option<String>,
    input: bool,
}

/// Whether a token stream mentions one of the given names (a generic parameter of the struct).
fn mentions(ts: TokenStream, names: &[Ident]) -> bool {
    ts.into_iter().any(|tt| match tt {
        TokenTree::Ident(id) => names.contains(&id),
        TokenTree::Group(g) => mentions(g.stream(), names),
        _ => false,
    })
}

/// Reads one field. A field whose type uses a generic parameter is not reported as a non-f64
/// field: the generic parameter is the mistake, and it is reported once, on the struct.
fn parse_field(f: &syn::Field, generics: &[Ident], cx: &mut Ctxt) -> Option<FieldParam> {
    let field = f.ident.clone()?;
    let is_f64 = matches!(&f.ty, syn::Type::Path(p) if p.qself.is_none() && p.path.is_ident("f64"));
    if !is_f64 && !mentions(f.ty.to_token_stream(), generics) {
        cx.push(syn::Error::new_spanned(
            &f.ty,
            format!(
                "parameter field `{field}` must have type f64, found `{}`: every field of a model \
                 struct is a parameter",
                type_text(&f.ty)
            ),
        ));
    }
    let mut p = FieldParam {
        symbol: field.to_string(),
        span: field.span(),
        field,
        sign: Sign::Real,
        display: None,
        latex: None,
        input: false,
    };
    let mut sign_seen = false;
    for attr in &f.attrs {
        if !attr.path().is_ident("param") {
            continue;
        }
        let r = attr.parse_nested_meta(|meta| {
            let set_sign = |s: Sign, p: &mut FieldParam, seen: &mut bool| -> syn::Result<()> {
                if *seen {
                    return Err(meta.error("more than one sign assumption for this parameter"));
                }
                *seen = true;
                p.sign = s;
                Ok(())
            };
            // #[param(symbol = "Lambda")]
            if meta.path.is_ident("symbol") {
                let s: syn::LitStr = meta.value()?.parse()?;
                p.symbol = s.value();
                p.span = s.span();
                Ok(())
            // #[param(positive)]
            } else if meta.path.is_ident("positive") {
                set_sign(Sign::Positive, &mut p, &mut sign_seen)
            // #[param(nonzero)]
            } else if meta.path.is_ident("nonzero") {
                set_sign(Sign::NonZero, &mut p, &mut sign_seen)
            // #[param(real)]
            } else if meta.path.is_ident("real") {
                set_sign(Sign::Real, &mut p, &mut sign_seen)
            // #[param(input)]: a control, not a parameter
            } else if meta.path.is_ident("input") {
                p.input = true;
                Ok(())
            // #[param(display = "Λ")]
            } else if meta.path.is_ident("display") {
                let s: syn::LitStr = meta.value()?.parse()?;
                p.display = Some(s.value());
                Ok(())
            // #[param(latex = "\\Lambda")]
            } else if meta.path.is_ident("latex") {
                let s: syn::LitStr = meta.value()?.parse()?;
                p.latex = Some(s.value());
                Ok(())
            } else {
                Err(meta.error(format!(
                    "unknown parameter attribute `{}`: expected `symbol = \"...\"`, `positive`, \
                     `nonzero`, `real`, `input`, `display = \"...\"` or `latex = \"...\"`",
                    meta.path.to_token_stream()
                )))
            }
        });
        if let Err(e) = r {
            cx.push(e);
        }
    }
    if !is_valid_symbol(&p.symbol) {
        cx.error(
            p.span,
            format!(
                "`{}` is not a valid symbol name: use an identifier such as `Lambda`",
                p.symbol
            ),
        );
    }
    Some(p)
}

fn is_valid_symbol(s: &str) -> bool {
    let mut c = s.chars();
    matches!(c.next(), Some(ch) if ch.is_alphabetic() || ch == '_')
        && c.all(|ch| ch.is_alphanumeric() || ch == '_')
}

/// Parses and validates a model description. Every error of the input is reported, each at the
/// token it is about.
pub fn parse_model(input: &DeriveInput) -> syn::Result<ParsedModel> {
    let mut cx = Ctxt::default();
    let ident = input.ident.clone();
    match &input.data {
        Data::Enum(e) => cx.error(
            e.enum_token.span,
            format!(
                "NonholonomicModel needs a struct whose f64 fields are the parameters; `{ident}` \
                 is an enum"
            ),
        ),
        Data::Union(u) => cx.error(
            u.union_token.span,
            format!(
                "NonholonomicModel needs a struct whose f64 fields are the parameters; `{ident}` \
                 is a union"
            ),
        ),
        Data::Struct(_) => {}
    }
    if !input.generics.params.is_empty() {
        cx.push(syn::Error::new_spanned(
            &input.generics,
            "a model struct cannot be generic: its parameters are f64 fields",
        ));
    }
    let generics: Vec<Ident> = input
        .generics
        .params
        .iter()
        .map(|g| match g {
            syn::GenericParam::Type(t) => t.ident.clone(),
            syn::GenericParam::Lifetime(l) => l.lifetime.ident.clone(),
            syn::GenericParam::Const(c) => c.ident.clone(),
        })
        .collect();
    let mut params = Vec::new();
    if let Data::Struct(s) = &input.data {
        match &s.fields {
            Fields::Named(named) => {
                for f in &named.named {
                    if let Some(p) = parse_field(f, &generics, &mut cx) {
                        params.push(p);
                    }
                }
            }
            Fields::Unnamed(u) => cx.error(
                u.span(),
                "model parameters must be named fields: `struct Model { pub lambda: f64 }`",
            ),
            Fields::Unit => {}
        }
    }
    // Without named fields the parameters are unknown, and every use of one in the description
    // would be reported as an unknown symbol: the one mistake is the kind of item.
    if !matches!(&input.data, Data::Struct(s) if !matches!(s.fields, Fields::Unnamed(_))) {
        return Err(cx.check().expect_err("an error was pushed"));
    }

    // Gather #[model(...)] items.
    let mut items: Vec<Item> = Vec::new();
    let mut seen_attr = false;
    // Keys whose absence is not reported: their item was broken, or part of an attribute could
    // not be read (`None` then stands for every key).
    let mut unread: Option<Vec<String>> = Some(Vec::new());
    for attr in &input.attrs {
        if !attr.path().is_ident("model") {
            continue;
        }
        seen_attr = true;
        match attr.parse_args_with(parse_items_recovering) {
            Ok(mut r) => {
                items.append(&mut r.items);
                for e in r.errors {
                    cx.push(e);
                }
                match (&mut unread, r.incomplete) {
                    (_, true) => unread = None,
                    (Some(u), false) => u.extend(r.broken),
                    (None, false) => {}
                }
            }
            Err(e) => {
                cx.push(e);
                unread = None;
            }
        }
    }
    let reported_missing = |key: &str| match &unread {
        None => false,
        Some(u) => !u.iter().any(|k| k == key),
    };
    if !seen_attr {
        cx.error(
            ident.span(),
            "missing #[model(...)] attribute: describe the system with \
             #[model(coordinates(...), pseudovelocities(...), kinematics(...), kinetic_energy = ...)]",
        );
        return Err(cx.check().expect_err("an error was pushed"));
    }
    let mut by_key: std::collections::BTreeMap<String, Item> = Default::default();
    for it in items {
        let k = it.key.to_string();
        if !KEYS.contains(&k.as_str()) {
            cx.error(
                it.key.span(),
                format!(
                    "unknown model attribute `{k}`; the attributes are {}",
                    KEYS.iter()
                        .map(|k| format!("`{k}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            );
            continue;
        }
        if by_key.contains_key(&k) {
            cx.error(it.key.span(), format!("duplicate model attribute `{k}`"));
            continue;
        }
        by_key.insert(k, it);
    }
    let shape =
        |cx: &mut Ctxt, it: &Item, want_args: bool, want_value: bool, example: &str| -> bool {
            if it.args.is_some() != want_args || it.value.is_some() != want_value {
                cx.error(
                    it.key.span(),
                    format!("`{}` is written `{example}`", it.key),
                );
                return false;
            }
            true
        };

    let name = match by_key.get(NAME) {
        Some(it) if shape(&mut cx, it, false, true, "name = \"my-model\"") => {
            let (ts, sp) = it.value.as_ref().expect("checked");
            match syn::parse2::<syn::LitStr>(ts.clone()) {
                Ok(s) => s.value(),
                Err(_) => {
                    cx.push(error_over(
                        ts,
                        *sp,
                        "the model name is a string literal: `name = \"my-model\"`",
                    ));
                    kebab(&ident.to_string())
                }
            }
        }
        _ => kebab(&ident.to_string()),
    };
    let krate: syn::Path = match by_key.get(CRATE) {
        Some(it) if shape(&mut cx, it, false, true, "crate = ::omni") => {
            let (ts, sp) = it.value.as_ref().expect("checked");
            match syn::parse2::<syn::Path>(ts.clone()) {
                Ok(p) => p,
                Err(_) => {
                    cx.push(error_over(
                        ts,
                        *sp,
                        "`crate` takes a path, e.g. `crate = ::omni`",
                    ));
                    syn::parse_quote!(::omni)
                }
            }
        }
        _ => syn::parse_quote!(::omni),
    };

    let mut decl = Declaration::new(&name, &ident.to_string());
    for p in &params {
        let disp = match (&p.display, &p.latex) {
            (None, None) => None,
            (u, l) => {
                let (du, dl) = crate::algebra::var::default_display(&p.symbol);
                Some((u.clone().unwrap_or(du), l.clone().unwrap_or(dl)))
            }
        };
        let declared = if p.input {
            decl.input(&p.symbol, &p.field.to_string())
        } else {
            decl.parameter(
                &p.symbol,
                &p.field.to_string(),
                p.sign,
                disp.as_ref().map(|(u, l)| (u.as_str(), l.as_str())),
            )
        };
        if let Err(m) = declared {
            cx.error(p.span, m);
        }
    }

    let list = |cx: &mut Ctxt, key: &str, example: &str| -> Option<Vec<Ident>> {
        match by_key.get(key) {
            None => {
                if reported_missing(key) {
                    cx.error(
                        ident.span(),
                        format!("missing `{example}` in #[model(...)]"),
                    );
                }
                None
            }
            Some(it) => {
                if !shape(cx, it, true, false, example) {
                    return None;
                }
                let (ts, sp) = it.args.as_ref().expect("checked");
                match ident_list(ts) {
                    Ok(v) if v.is_empty() => {
                        cx.error(*sp, format!("`{key}` lists at least one name"));
                        None
                    }
                    Ok(v) => Some(v),
                    Err(e) => {
                        cx.error(e.span(), format!("`{key}` lists identifiers: `{example}`"));
                        None
                    }
                }
            }
        }
    };
    let coords = list(&mut cx, COORDINATES, "coordinates(x, y, theta)");
    let nus = list(&mut cx, PSEUDOVELOCITIES, "pseudovelocities(nu1, nu2)");
    let (Some(coords), Some(nus)) = (coords, nus) else {
        return Err(cx.check().expect_err("an error was pushed"));
    };
    let mut names_ok = true;
    for id in coords.iter().chain(&nus) {
        if crate::mechanics::spec::RESERVED_NAMES.contains(&id.to_string().as_str()) {
            cx.error(
                id.span(),
                format!("`{id}` is a function name and cannot name a symbol"),
            );
            names_ok = false;
            continue;
        }
        let dup = coords.iter().chain(&nus).filter(|o| *o == id).count() > 1;
        let clash = params.iter().any(|p| *id == p.symbol);
        if dup || clash {
            cx.error(id.span(), format!("the symbol `{id}` is declared twice"));
            names_ok = false;
        }
    }
    if !names_ok {
        return Err(cx.check().expect_err("an error was pushed"));
    }
    let cs: Vec<String> = coords.iter().map(|c| c.to_string()).collect();
    let ns: Vec<String> = nus.iter().map(|c| c.to_string()).collect();
    if let Err(m) = decl.variables(
        &cs.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
        &ns.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
    ) {
        let sp = by_key
            .get(PSEUDOVELOCITIES)
            .map(|i| i.key.span())
            .unwrap_or(ident.span());
        cx.error(sp, m);
        return Err(cx.check().expect_err("an error was pushed"));
    }

    // Definitions, in order; each may use the earlier ones.
    if let Some(it) = by_key.get(DEFINE) {
        if shape(&mut cx, it, true, false, "define(J = lambda^2*M*R^2)") {
            match assignments(&it.args.as_ref().expect("checked").0) {
                Ok(defs) => {
                    for (id, ts, _) in defs {
                        let n = id.to_string();
                        if decl.symbols.index(&n).is_some()
                            || decl.definitions.iter().any(|(d, _)| *d == n)
                        {
                            cx.error(
                                id.span(),
                                format!("`{n}` is already a symbol or definition"),
                            );
                            continue;
                        }
                        match expr(&ts, &mut decl, ExprPlace::Definition) {
                            Ok(v) => decl.definitions.push((n, v)),
                            Err(e) => cx.push(e),
                        }
                    }
                }
                Err(e) => cx.push(e),
            }
        }
    }

    // The pseudovelocity map.
    let nu_vars: Vec<_> = decl
        .pseudovelocities
        .iter()
        .map(|&i| decl.symbols.var(i))
        .collect();
    let mut covered: Vec<Option<Span>> = vec![None; coords.len()];
    let mut rows: Vec<(String, RatFunc)> = Vec::new();
    match by_key.get(KINEMATICS) {
        Some(it)
            if shape(
                &mut cx,
                it,
                true,
                false,
                "kinematics(x = R*cos(theta)*nu1, ...)",
            ) =>
        {
            match assignments(&it.args.as_ref().expect("checked").0) {
                Ok(list) => {
                    for (id, ts, sp) in list {
                        let Some(ci) = coords.iter().position(|c| *c == id) else {
                            cx.error(
                                id.span(),
                                format!("`{id}` is not a coordinate: kinematics(...) gives q̇ for coordinates"),
                            );
                            continue;
                        };
                        if covered[ci].is_some() {
                            cx.error(id.span(), format!("a second row for coordinate `{id}`"));
                            continue;
                        }
                        covered[ci] = Some(id.span());
                        match expr(&ts, &mut decl, ExprPlace::Kinematics) {
                            Ok(v) => {
                                if linear_in(&v, &nu_vars).is_none() {
                                    cx.push(error_over(
                                        &ts,
                                        sp,
                                        format!(
                                            "the row for `{id}` must be linear and homogeneous in the \
                                             pseudovelocities ({}): q̇ = V(q)ν",
                                            ns.join(", ")
                                        ),
                                    ));
                                } else {
                                    rows.push((id.to_string(), v));
                                }
                            }
                            Err(e) => cx.push(e),
                        }
                    }
                }
                Err(e) => cx.push(e),
            }
        }
        Some(_) => {}
        None => {
            if !by_key.contains_key(CONSTRAINT_MATRIX)
                && reported_missing(KINEMATICS)
                && reported_missing(CONSTRAINT_MATRIX)
            {
                cx.error(
                    ident.span(),
                    "missing `kinematics(...)`: the pseudovelocity map q̇ = V(q)ν",
                );
            }
        }
    }
    let mut xi: Option<(Vec<String>, Vec<Vec<RatFunc>>)> = None;
    if let Some(it) = by_key.get(CONSTRAINT_MATRIX) {
        if shape(
            &mut cx,
            it,
            true,
            true,
            "constraint_matrix(chi1, chi2) = [[0, 1], [-1, 0]]",
        ) {
            let (ats, asp) = it.args.as_ref().expect("checked");
            let (vts, vsp) = it.value.as_ref().expect("checked");
            let names = match ident_list(ats) {
                Ok(v) => v,
                Err(e) => {
                    cx.error(
                        e.span(),
                        "constraint_matrix(...) lists the coordinates of its rows",
                    );
                    Vec::new()
                }
            };
            let mut ok = !names.is_empty();
            for id in &names {
                match coords.iter().position(|c| c == id) {
                    None => {
                        cx.error(id.span(), format!("`{id}` is not a coordinate"));
                        ok = false;
                    }
                    Some(ci) if covered[ci].is_some() => {
                        cx.error(
                            id.span(),
                            format!("coordinate `{id}` already has a row in kinematics(...)"),
                        );
                        ok = false;
                    }
                    Some(ci) => covered[ci] = Some(id.span()),
                }
            }
            match matrix_rows(vts, *vsp) {
                Ok(mrows) => {
                    if mrows.len() != names.len() && !names.is_empty() {
                        cx.error(
                            *vsp,
                            format!(
                                "Ξ has {} row{} but constraint_matrix({}) lists {} coordinate{}",
                                mrows.len(),
                                if mrows.len() == 1 { "" } else { "s" },
                                names
                                    .iter()
                                    .map(|n| n.to_string())
                                    .collect::<Vec<_>>()
                                    .join(", "),
                                names.len(),
                                if names.len() == 1 { "" } else { "s" },
                            ),
                        );
                        ok = false;
                    }
                    let _ = asp;
                    let mut entries = Vec::new();
                    for (k, (row, rsp)) in mrows.iter().enumerate() {
                        if row.len() != nus.len() {
                            cx.error(
                                *rsp,
                                format!(
                                    "row {} of Ξ has {} entries; it needs one per pseudovelocity ({})",
                                    k + 1,
                                    row.len(),
                                    nus.len()
                                ),
                            );
                            ok = false;
                            continue;
                        }
                        let mut r = Vec::new();
                        for e in row {
                            match expr(e, &mut decl, ExprPlace::ConstraintMatrix) {
                                Ok(v) => r.push(v),
                                Err(err) => {
                                    cx.push(err);
                                    ok = false;
                                }
                            }
                        }
                        entries.push(r);
                    }
                    if ok {
                        xi = Some((names.iter().map(|n| n.to_string()).collect(), entries));
                    }
                }
                Err(e) => cx.push(e),
            }
        }
    }
    let map_complete = covered.iter().all(|c| c.is_some());
    if by_key.contains_key(KINEMATICS) || by_key.contains_key(CONSTRAINT_MATRIX) {
        for (ci, c) in covered.iter().enumerate() {
            if c.is_none() {
                let id = &coords[ci];
                cx.error(
                    id.span(),
                    format!(
                        "the pseudovelocity map gives no row for coordinate `{id}`: add \
                         `{id} = ...` to kinematics(...) or list it in constraint_matrix(...)"
                    ),
                );
            }
        }
    }

    let mut single = |cx: &mut Ctxt,
                      key: &str,
                      place: ExprPlace,
                      example: &str|
     -> Option<(RatFunc, TokenStream)> {
        let it = by_key.get(key)?;
        if !shape(cx, it, false, true, example) {
            return None;
        }
        let (ts, _) = it.value.as_ref().expect("checked");
        match expr(ts, &mut decl, place) {
            Ok(v) => Some((v, ts.clone())),
            Err(e) => {
                cx.push(e);
                None
            }
        }
    };
    let t = single(
        &mut cx,
        KINETIC_ENERGY,
        ExprPlace::KineticEnergy,
        "kinetic_energy = m*dot(x)^2/2",
    );
    if !by_key.contains_key(KINETIC_ENERGY) && reported_missing(KINETIC_ENERGY) {
        cx.error(ident.span(), "missing `kinetic_energy = ...` in #[model(...)]: T(q, q̇) with velocities written dot(q)");
    }
    let u = single(
        &mut cx,
        POTENTIAL_ENERGY,
        ExprPlace::PotentialEnergy,
        "potential_energy = M*g*z",
    );
    let norm = single(
        &mut cx,
        NORMALIZE,
        ExprPlace::Normalization,
        "normalize = M*R^2",
    );
    let phi = single(
        &mut cx,
        DISSIPATION,
        ExprPlace::Dissipation,
        "dissipation = -c/2*nu1^2",
    );
    let time_scale = single(
        &mut cx,
        TIME_SCALE,
        ExprPlace::TimeScale,
        "time_scale = c/(M*R^2)",
    );
    let mut forces: Vec<(String, RatFunc)> = Vec::new();
    if let Some(it) = by_key.get(FORCES) {
        if shape(
            &mut cx,
            it,
            true,
            false,
            "forces(chi1 = b*U1 - c*dot(chi1), ...)",
        ) {
            match assignments(&it.args.as_ref().expect("checked").0) {
                Ok(list) => {
                    for (id, ts, _) in list {
                        if !coords.contains(&id) {
                            cx.error(
                                id.span(),
                                format!(
                                    "`{id}` is not a coordinate: forces(...) act on coordinates"
                                ),
                            );
                            continue;
                        }
                        if forces.iter().any(|(c, _)| id == c) {
                            cx.error(id.span(), format!("a second force on coordinate `{id}`"));
                            continue;
                        }
                        match expr(&ts, &mut decl, ExprPlace::Forces) {
                            Ok(v) => forces.push((id.to_string(), v)),
                            Err(e) => cx.push(e),
                        }
                    }
                }
                Err(e) => cx.push(e),
            }
        }
    }
    let mut combinations: Vec<(String, RatFunc)> = Vec::new();
    if let Some(it) = by_key.get(COMBINE) {
        if shape(
            &mut cx,
            it,
            true,
            false,
            "combine(u1 = M*R^2*b/c^2*U1, ...)",
        ) {
            match assignments(&it.args.as_ref().expect("checked").0) {
                Ok(list) => {
                    for (id, ts, _) in list {
                        let n = id.to_string();
                        if decl.symbols.index(&n).is_some()
                            || decl.definitions.iter().any(|(d, _)| *d == n)
                            || combinations.iter().any(|(c, _)| *c == n)
                        {
                            cx.error(
                                id.span(),
                                format!("`{n}` is already a symbol or definition"),
                            );
                            continue;
                        }
                        match expr(&ts, &mut decl, ExprPlace::Combination) {
                            Ok(v) => {
                                let inputs: Vec<_> = decl
                                    .symbols
                                    .iter()
                                    .filter(|(_, s)| s.kind == crate::algebra::SymbolKind::Input)
                                    .map(|(i, _)| decl.symbols.var(i))
                                    .collect();
                                if linear_in(&v, &inputs).is_none() {
                                    cx.push(error_over(
                                        &ts,
                                        id.span(),
                                        format!(
                                            "`{n}` must be linear and homogeneous in the inputs, \
                                             with parameter coefficients"
                                        ),
                                    ));
                                } else {
                                    combinations.push((n, v));
                                }
                            }
                            Err(e) => cx.push(e),
                        }
                    }
                }
                Err(e) => cx.push(e),
            }
        }
    }
    let t_tokens = t.as_ref().map(|x| x.1.clone()).unwrap_or_default();
    if let Some((n, ts)) = &norm {
        if n.is_zero() {
            cx.push(error_over(
                ts,
                ident.span(),
                "the normalization factor is zero",
            ));
        }
    }
    if !cx.errors.is_empty() || !map_complete {
        cx.check()?;
        unreachable!("incomplete map reported an error");
    }
    let Some((t, _)) = t else {
        return Err(syn::Error::new(ident.span(), "missing kinetic energy"));
    };
    let spec = decl
        .finish(crate::mechanics::Parts {
            rows,
            xi,
            kinetic_energy: t,
            potential_energy: u.map(|x| x.0),
            normalization: norm.map(|x| x.0),
            dissipation: phi.map(|x| x.0),
            forces,
            time_scale: time_scale.map(|x| x.0),
            combinations,
        })
        .map_err(|e| {
            let sp = by_key
                .get(e.part.as_str())
                .map(|i| i.key.span())
                .unwrap_or(ident.span());
            match e.part.as_str() {
                KINETIC_ENERGY => error_over(&t_tokens, sp, e.message),
                _ => syn::Error::new(sp, e.message),
            }
        })?;
    Ok(ParsedModel {
        spec,
        ident,
        krate,
        fields: params.into_iter().map(|p| p.field).collect(),
    })
}

/// Parses, validates and derives. A derivation error (a singular mass matrix) is reported on
/// the kinetic energy, the attribute that introduced it.
pub fn parse_and_derive(input: &DeriveInput) -> syn::Result<(ParsedModel, Equations)> {
    let parsed = parse_model(input)?;
    let tokens = kinetic_energy_tokens(input).unwrap_or_default();
    let eq =
        derive(&parsed.spec).map_err(|e| error_over(&tokens, input.ident.span(), e.to_string()))?;
    Ok((parsed, eq))
}

fn kinetic_energy_tokens(input: &DeriveInput) -> Option<TokenStream> {
    for attr in &input.attrs {
        if attr.path().is_ident("model") {
            if let Ok(items) = attr.parse_args_with(parse_items) {
                if let Some(it) = items.iter().find(|i| i.key == KINETIC_ENERGY) {
                    return it.value.as_ref().map(|v| v.0.clone());
                }
            }
        }
    }
    None
}

/// Derives a model from the source text of its struct (what the derive macro embeds, so that
/// `equations()` at run time goes through the same parser as the compiler).
pub fn equations_from_source(source: &str) -> syn::Result<Equations> {
    let input: DeriveInput = syn::parse_str(source)?;
    parse_and_derive(&input).map(|x| x.1)
}

/// Finds the structs of a file that derive `NonholonomicModel` (at any module depth).
pub fn find_models(file: &syn::File) -> Vec<DeriveInput> {
    fn derives_model(attrs: &[syn::Attribute]) -> bool {
        attrs.iter().any(|a| {
            a.path().is_ident("derive")
                && a.parse_args_with(
                    syn::punctuated::Punctuated::<syn::Path, Token![,]>::parse_terminated,
                )
                .map(|ps| {
                    ps.iter().any(|p| {
                        p.segments
                            .last()
                            .map(|s| s.ident == "NonholonomicModel")
                            .unwrap_or(false)
                    })
                })
                .unwrap_or(false)
        })
    }
    fn walk(items: &[syn::Item], out: &mut Vec<DeriveInput>) {
        for item in items {
            let attrs: &[syn::Attribute] = match item {
                syn::Item::Struct(s) => &s.attrs,
                syn::Item::Enum(e) => &e.attrs,
                syn::Item::Mod(m) => &m.attrs,
                _ => &[],
            };
            if cfg_disabled(attrs) {
                continue;
            }
            match item {
                syn::Item::Struct(s) if derives_model(&s.attrs) => {
                    if let Ok(d) = syn::parse2::<DeriveInput>(s.to_token_stream()) {
                        out.push(d);
                    }
                }
                syn::Item::Enum(e) if derives_model(&e.attrs) => {
                    if let Ok(d) = syn::parse2::<DeriveInput>(e.to_token_stream()) {
                        out.push(d);
                    }
                }
                syn::Item::Mod(m) => {
                    if let Some((_, items)) = &m.content {
                        walk(items, out);
                    }
                }
                _ => {}
            }
        }
    }
    let mut out = Vec::new();
    walk(&file.items, &mut out);
    out
}

/// Whether a `#[cfg(...)]` among the attributes is false whatever the configuration
/// (`cfg(any())`, `cfg(not(all()))`, …): the compiler ignores such an item, and so does the
/// file reader. Predicates that depend on the configuration (`test`, `feature = "..."`) are not
/// decided, and the item is read.
fn cfg_disabled(attrs: &[syn::Attribute]) -> bool {
    /// `Some(value)` for a predicate decided without a configuration.
    fn eval(m: &syn::Meta) -> Option<bool> {
        let syn::Meta::List(l) = m else { return None };
        let args = l
            .parse_args_with(syn::punctuated::Punctuated::<syn::Meta, Token![,]>::parse_terminated)
            .ok()?;
        let vals: Vec<Option<bool>> = args.iter().map(eval).collect();
        if l.path.is_ident("any") {
            if vals.contains(&Some(true)) {
                Some(true)
            } else if vals.iter().all(|v| *v == Some(false)) {
                Some(false)
            } else {
                None
            }
        } else if l.path.is_ident("all") {
            if vals.contains(&Some(false)) {
                Some(false)
            } else if vals.iter().all(|v| *v == Some(true)) {
                Some(true)
            } else {
                None
            }
        } else if l.path.is_ident("not") && vals.len() == 1 {
            vals[0].map(|v| !v)
        } else {
            None
        }
    }
    attrs.iter().any(|a| {
        a.path().is_ident("cfg")
            && a.parse_args::<syn::Meta>()
                .map(|m| {
                    // `cfg(pred)`: wrap the predicate in `all(...)` to evaluate it.
                    let wrapped: syn::Meta = syn::parse_quote!(all(#m));
                    eval(&wrapped) == Some(false)
                })
                .unwrap_or(false)
    })
}

/// The facade path given by `crate = ...`, or `::omni`.
pub fn crate_path(input: &DeriveInput) -> syn::Path {
    for attr in &input.attrs {
        if attr.path().is_ident("model") {
            if let Ok(items) = attr.parse_args_with(parse_items) {
                if let Some(it) = items.iter().find(|i| i.key == CRATE) {
                    if let Some((ts, _)) = &it.value {
                        if let Ok(p) = syn::parse2::<syn::Path>(ts.clone()) {
                            return p;
                        }
                    }
                }
            }
        }
    }
    syn::parse_quote!(::omni)
}

/// Numbers of coordinates and pseudovelocities, when the lists can be read (for the stub impl
/// of a model that failed).
pub fn dimensions(input: &DeriveInput) -> Option<(usize, usize)> {
    let mut n = None;
    let mut m = None;
    for attr in &input.attrs {
        if attr.path().is_ident("model") {
            if let Ok(items) = attr.parse_args_with(parse_items) {
                for it in items {
                    let len = it
                        .args
                        .as_ref()
                        .and_then(|(ts, _)| ident_list(ts).ok())
                        .map(|v| v.len());
                    if it.key == COORDINATES {
                        n = len;
                    } else if it.key == PSEUDOVELOCITIES {
                        m = len;
                    }
                }
            }
        }
    }
    Some((n.filter(|&x| x > 0)?, m.filter(|&x| x > 0)?))
}
