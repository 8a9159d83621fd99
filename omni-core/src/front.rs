//! The front end: a model description in, a validated [`ModelSpec`] out, in three stages that
//! every source goes through alike.
//!
//! ```text
//! #[model(...)] tokens (the derive) ──┐
//! FILE.rs (the command line) ─────────┼─> ast ──> validate ──> lower ──> ModelSpec
//! SpecBuilder strings (run time) ─────┘
//! ```
//!
//! - `ast` (`front/ast.rs`): the struct and its `#[model(...)]` attributes, read once into a
//!   typed description, each part with its span; `items` is the token-level reader under it,
//!   with its recovery from a broken item. The builder (`front/builder.rs`) fills the same
//!   description from strings.
//! - `validate` (`front/validate.rs`): every rule of the language, once, named after its key.
//! - `lower` (`front/lower.rs`): symbols declared, expressions parsed in their scopes, the
//!   rules on the algebra applied, the spec assembled.
//!
//! Every stage reports into one `Ctxt`, each error with the [`Key`] it is about: the derive and
//! the file reader emit every error at its span ([`syn::Error`], combined), the builder returns
//! the first as a [`SpecError`] naming the key. The language itself is described in
//! [`crate::syntax`].

mod ast;
mod builder;
mod compose;
pub mod expr;
mod files;
mod items;
mod lower;
pub mod names;
mod omniwheels;
pub mod point;
#[cfg(test)]
mod tests;
mod validate;

pub use ast::{
    Key, COMBINE, CONSTRAINT_MATRIX, COORDINATES, CRATE, DEFINE, DISSIPATION, EXTENDS, FORCES,
    KINEMATICS, KINETIC_ENERGY, NAME, NORMALIZE, OMNIWHEELS, POTENTIAL_ENERGY, PSEUDOVELOCITIES,
    REPLACE, SUBSTITUTE, TIME_SCALE, WITH,
};
pub use builder::{SpecBuilder, SpecError};
pub use expr::{kind_name, parse_expr, parse_str, ExprError, Scope};
pub use files::{find_models, resolve_chain};
pub use lower::ExprPlace;
pub use omniwheels::{Omniwheel, OmniwheelLayout, MAX_WHEELS};

use crate::mechanics::{derive, Equations, ModelSpec};
use proc_macro2::{Span, TokenStream};
use syn::{DeriveInput, Ident};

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

/// Collects every error of one description, each with the key it is about, to report them
/// together (serde's `Ctxt`).
#[derive(Default)]
pub(crate) struct Ctxt {
    problems: Vec<(Key, syn::Error)>,
}

impl Ctxt {
    /// An error at one place.
    pub fn at(&mut self, key: Key, span: Span, msg: impl std::fmt::Display) {
        self.problems.push((key, syn::Error::new(span, msg)));
    }
    /// An error over a whole run of tokens, first to last (a proc macro on stable cannot join
    /// spans, so an error at one span would point at the first token only).
    pub fn over(
        &mut self,
        key: Key,
        ts: &TokenStream,
        fallback: Span,
        msg: impl std::fmt::Display,
    ) {
        let e = match ts.is_empty() {
            true => syn::Error::new(fallback, msg),
            false => syn::Error::new_spanned(ts, msg),
        };
        self.problems.push((key, e));
    }
    /// An error found by syn or the expression parser.
    pub fn push(&mut self, key: Key, e: syn::Error) {
        self.problems.push((key, e));
    }
    /// How many errors so far.
    pub fn len(&self) -> usize {
        self.problems.len()
    }
    /// Whether any error was reported.
    pub fn has_errors(&self) -> bool {
        !self.problems.is_empty()
    }
    /// Every error, combined, for the compiler or the file reader.
    pub fn check(self) -> syn::Result<()> {
        let mut it = self.problems.into_iter().map(|(_, e)| e);
        let Some(mut first) = it.next() else {
            return Ok(());
        };
        for e in it {
            first.combine(e);
        }
        Err(first)
    }
    /// The first error, for the builder, whose spans point nowhere.
    pub fn first(self) -> Result<(), SpecError> {
        match self.problems.into_iter().next() {
            None => Ok(()),
            Some((key, e)) => Err(SpecError {
                key,
                message: e.to_string(),
            }),
        }
    }
}

/// Validates and lowers a description.
fn spec(model: &ast::Model, cx: &mut Ctxt) -> Option<ModelSpec> {
    let valid = validate::check(model, cx)?;
    lower::lower(&valid, cx)
}

/// Reads a chain of descriptions, a root and then variants each extending the one before it
/// (a single model is a chain of one), into the one description it stands for.
fn read_chain(inputs: &[DeriveInput], cx: &mut Ctxt) -> Option<ast::Model> {
    let (first, rest) = inputs.split_first()?;
    let mut model = ast::Model::from_derive(first, cx)?;
    let a = &model.attrs;
    if let Some(e) = &a.extends {
        let base = quote::ToTokens::to_token_stream(&e.value);
        let msg = format!(
            "unknown model `{}` to extend: no struct of that name derives NonholonomicModel \
             here, and no built-in has that name",
            tokens_plain(&base)
        );
        cx.over(Key::Extends, &base, e.key, msg);
        return None;
    }
    for (key, at) in [
        (Key::With, a.with.as_ref().map(|e| e.key)),
        (Key::Replace, a.replace.as_ref().map(|e| e.key)),
        (Key::Substitute, a.substitute.as_ref().map(|e| e.key)),
    ] {
        if let Some(at) = at {
            let msg = format!("`{key}` changes a base model: it needs `extends(Base)` beside it");
            cx.at(key, at, msg);
        }
    }
    for input in rest {
        let variant = ast::Model::from_derive(input, cx)?;
        model = compose::compose(&model, &variant, cx);
    }
    Some(model)
}

/// A path as written, without the token printer's spaces (`omni::models::OmniVehicle`).
fn tokens_plain(ts: &TokenStream) -> String {
    ts.to_string().replace(' ', "")
}

/// Reads, validates and lowers a chain (see [`read_chain`]); also its ast, for what the caller
/// reports later.
fn parse(inputs: &[DeriveInput]) -> syn::Result<(ParsedModel, ast::Model)> {
    let last = inputs.last().expect("a chain holds at least its model");
    let mut cx = Ctxt::default();
    let model = read_chain(inputs, &mut cx);
    let spec = model.as_ref().and_then(|m| spec(m, &mut cx));
    cx.check()?;
    let (model, spec) = model
        .zip(spec)
        .expect("no error was reported, so the spec was built");
    let parsed = ParsedModel {
        spec,
        ident: last.ident.clone(),
        krate: krate(&model),
        fields: model
            .params
            .iter()
            .filter_map(|p| p.field.clone())
            .collect(),
    };
    Ok((parsed, model))
}

fn krate(model: &ast::Model) -> syn::Path {
    match &model.attrs.krate {
        Some(e) => e.value.clone(),
        None => syn::parse_quote!(::omni),
    }
}

/// Parses and validates a model description. Every error of the input is reported, each at the
/// token it is about.
pub fn parse_model(input: &DeriveInput) -> syn::Result<ParsedModel> {
    parse_model_chain(std::slice::from_ref(input))
}

/// [`parse_model`] for a variant: its chain, the root first and the variant last.
pub fn parse_model_chain(inputs: &[DeriveInput]) -> syn::Result<ParsedModel> {
    parse(inputs).map(|(parsed, _)| parsed)
}

/// Parses, validates and derives. A derivation error (a singular mass matrix) is reported on
/// the kinetic energy, the attribute that introduced it.
pub fn parse_and_derive(input: &DeriveInput) -> syn::Result<(ParsedModel, Equations)> {
    parse_and_derive_chain(std::slice::from_ref(input))
}

/// [`parse_and_derive`] for a variant: its chain, the root first and the variant last.
pub fn parse_and_derive_chain(inputs: &[DeriveInput]) -> syn::Result<(ParsedModel, Equations)> {
    let (parsed, model) = parse(inputs)?;
    let eq = derive(&parsed.spec).map_err(|e| {
        let mut cx = Ctxt::default();
        let t = model.attrs.kinetic_energy.as_ref().expect("validated");
        let at = inputs.last().expect("nonempty").ident.span();
        cx.over(Key::KineticEnergy, &t.value.tokens, at, e);
        cx.check().expect_err("an error was reported")
    })?;
    Ok((parsed, eq))
}

/// Derives a model from the source text of its struct (a derived model's `SOURCE`; at run time
/// `equations()` reads the embedded spec instead, [`crate::embedded`]). A variant's source is
/// its chain: the root's struct, then each variant's, the model derived last.
pub fn equations_from_source(source: &str) -> syn::Result<Equations> {
    let inputs = syn::parse::Parser::parse_str(parse_many, source)?;
    if inputs.is_empty() {
        return Err(syn::Error::new(Span::call_site(), "no model in the source"));
    }
    parse_and_derive_chain(&inputs).map(|x| x.1)
}

/// Structs one after another.
pub(crate) fn parse_many(input: syn::parse::ParseStream) -> syn::Result<Vec<DeriveInput>> {
    let mut out = Vec::new();
    while !input.is_empty() {
        out.push(input.parse()?);
    }
    Ok(out)
}

/// The base a variant names in `extends(...)`, when the struct is a variant.
pub fn extends_of(input: &DeriveInput) -> Option<syn::Path> {
    let model = ast::Model::from_derive(input, &mut Ctxt::default())?;
    model.attrs.extends.map(|e| e.value)
}

/// The facade path given by `crate = ...`, or `::omni` (for the stub impl of a model that
/// failed, read from its ast).
pub fn crate_path(input: &DeriveInput) -> syn::Path {
    let mut cx = Ctxt::default();
    match ast::Model::from_derive(input, &mut cx) {
        Some(model) => krate(&model),
        None => syn::parse_quote!(::omni),
    }
}

/// Numbers of coordinates and pseudovelocities, when the lists can be read (for the stub impl
/// of a model that failed, read from its ast).
pub fn dimensions(input: &DeriveInput) -> Option<(usize, usize)> {
    let model = ast::Model::from_derive(input, &mut Ctxt::default())?;
    let len = |e: &Option<ast::Entry<ast::List>>| e.as_ref().map(|e| e.value.names.len());
    let n = len(&model.attrs.coordinates).filter(|&x| x > 0)?;
    let m = len(&model.attrs.pseudovelocities).filter(|&x| x > 0)?;
    Some((n, m))
}
