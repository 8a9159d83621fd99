//! Stage 1, the ast: a model description read once into a typed form, every part with its span.
//! The derive and the file reader read a struct and its `#[model(...)]` attributes
//! ([`Model::from_derive`]); the builder fills the same form from strings (its spans are the
//! call site). Nothing here knows what a symbol means: that is the validate stage.

use super::items::{self, Item, Items};
use super::Ctxt;
use crate::algebra::Sign;
use proc_macro2::{Span, TokenStream, TokenTree};
use quote::ToTokens;
use syn::spanned::Spanned;
use syn::{Data, DeriveInput, Fields, Ident};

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
/// `constraint_matrix(chi1, chi2) = [[0, 1], [-1, 0]]`
pub const CONSTRAINT_MATRIX: &str = "constraint_matrix";
/// `define(J = lambda^2*M*R^2)`
pub const DEFINE: &str = "define";
/// `kinetic_energy = m*dot(x)^2/2`
pub const KINETIC_ENERGY: &str = "kinetic_energy";
/// `potential_energy = M*g*z`
pub const POTENTIAL_ENERGY: &str = "potential_energy";
/// `dissipation = -c/2*nu1^2` (Rayleigh function Φ(q, ν), Q = ∂Φ/∂ν)
pub const DISSIPATION: &str = "dissipation";
/// `forces(chi1 = b*U1 - c*dot(chi1), ...)` (generalized forces on coordinates)
pub const FORCES: &str = "forces";
/// `normalize = M*R^2`
pub const NORMALIZE: &str = "normalize";
/// `time_scale = c/(M*R^2)` (τ = s·t, pseudovelocities rescaled ν = s·ν̃)
pub const TIME_SCALE: &str = "time_scale";
/// `combine(u1 = M*R^2*b/c^2*U1, ...)` (named input combinations the equations are written in)
pub const COMBINE: &str = "combine";
/// `omniwheels((0, d, 180), (x, y, angle), ...)` (a vehicle on ideal omniwheels by the layout
/// of its wheels: it gives the coordinates, pseudovelocities, kinematics, Ξ, kinetic energy and
/// normalization of [`crate::mechanics::OmniwheelLayout`])
pub const OMNIWHEELS: &str = "omniwheels";
/// `extends(OmniVehicle)` (a variant: the base's description, changed by `with`, `replace` and
/// `substitute`)
pub const EXTENDS: &str = "extends";
/// `with(dissipation = -c/2*nu1^2, ...)` (parts the base does not have)
pub const WITH: &str = "with";
/// `replace(normalize = m, ...)` (parts of the base, given anew)
pub const REPLACE: &str = "replace";
/// `substitute(rho = sigma/2, ...)` (parameters of the base replaced by expressions)
pub const SUBSTITUTE: &str = "substitute";

/// A part of a model description: an attribute key, a parameter, or the struct itself. Every
/// error of the front end is about one of them.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Key {
    /// [`NAME`]
    Name,
    /// [`CRATE`]
    Crate,
    /// [`COORDINATES`]
    Coordinates,
    /// [`PSEUDOVELOCITIES`]
    Pseudovelocities,
    /// [`KINEMATICS`]
    Kinematics,
    /// [`CONSTRAINT_MATRIX`]
    ConstraintMatrix,
    /// [`DEFINE`]
    Define,
    /// [`KINETIC_ENERGY`]
    KineticEnergy,
    /// [`POTENTIAL_ENERGY`]
    PotentialEnergy,
    /// [`DISSIPATION`]
    Dissipation,
    /// [`FORCES`]
    Forces,
    /// [`NORMALIZE`]
    Normalize,
    /// [`TIME_SCALE`]
    TimeScale,
    /// [`COMBINE`]
    Combine,
    /// [`OMNIWHEELS`]
    Omniwheels,
    /// [`EXTENDS`]
    Extends,
    /// [`WITH`]
    With,
    /// [`REPLACE`]
    Replace,
    /// [`SUBSTITUTE`]
    Substitute,
    /// A parameter or input: a field with its `#[param(...)]` (`SpecBuilder::parameter`).
    Param,
    /// The model as a whole: the struct, or the `#[model(...)]` attribute.
    Model,
}

impl Key {
    /// The attribute keys, in the order the language reference lists them.
    pub const ATTRIBUTES: [Key; 15] = [
        Key::Name,
        Key::Crate,
        Key::Coordinates,
        Key::Pseudovelocities,
        Key::Kinematics,
        Key::ConstraintMatrix,
        Key::Define,
        Key::KineticEnergy,
        Key::PotentialEnergy,
        Key::Dissipation,
        Key::Forces,
        Key::Normalize,
        Key::TimeScale,
        Key::Combine,
        Key::Omniwheels,
    ];

    /// The keys of a variant, which say how it changes its base.
    pub const COMPOSITION: [Key; 4] = [Key::Extends, Key::With, Key::Replace, Key::Substitute];

    /// The key as written (`kinetic_energy`); `param` and `model` for the other parts.
    pub fn name(self) -> &'static str {
        match self {
            Key::Name => NAME,
            Key::Crate => CRATE,
            Key::Coordinates => COORDINATES,
            Key::Pseudovelocities => PSEUDOVELOCITIES,
            Key::Kinematics => KINEMATICS,
            Key::ConstraintMatrix => CONSTRAINT_MATRIX,
            Key::Define => DEFINE,
            Key::KineticEnergy => KINETIC_ENERGY,
            Key::PotentialEnergy => POTENTIAL_ENERGY,
            Key::Dissipation => DISSIPATION,
            Key::Forces => FORCES,
            Key::Normalize => NORMALIZE,
            Key::TimeScale => TIME_SCALE,
            Key::Combine => COMBINE,
            Key::Omniwheels => OMNIWHEELS,
            Key::Extends => EXTENDS,
            Key::With => WITH,
            Key::Replace => REPLACE,
            Key::Substitute => SUBSTITUTE,
            Key::Param => "param",
            Key::Model => "model",
        }
    }

    /// The attribute key written `name`, if there is one (a description or a composition key).
    pub fn attribute(name: &str) -> Option<Key> {
        Key::ATTRIBUTES
            .into_iter()
            .chain(Key::COMPOSITION)
            .find(|k| k.name() == name)
    }

    /// Whether a variant may give the key inside `with(...)` or `replace(...)`: the parts of a
    /// description, not its name, facade path or composition.
    pub fn is_part(self) -> bool {
        Key::ATTRIBUTES.contains(&self) && !matches!(self, Key::Name | Key::Crate)
    }

    /// How the key is written, for messages.
    pub fn example(self) -> &'static str {
        match self {
            Key::Name => "name = \"my-model\"",
            Key::Crate => "crate = ::omni",
            Key::Coordinates => "coordinates(x, y, theta)",
            Key::Pseudovelocities => "pseudovelocities(nu1, nu2)",
            Key::Kinematics => "kinematics(x = R*cos(theta)*nu1, ...)",
            Key::ConstraintMatrix => "constraint_matrix(chi1, chi2) = [[0, 1], [-1, 0]]",
            Key::Define => "define(J = lambda^2*M*R^2)",
            Key::KineticEnergy => "kinetic_energy = m*dot(x)^2/2",
            Key::PotentialEnergy => "potential_energy = M*g*z",
            Key::Dissipation => "dissipation = -c/2*nu1^2",
            Key::Forces => "forces(chi1 = b*U1 - c*dot(chi1), ...)",
            Key::Normalize => "normalize = M*R^2",
            Key::TimeScale => "time_scale = c/(M*R^2)",
            Key::Combine => "combine(u1 = M*R^2*b/c^2*U1, ...)",
            Key::Omniwheels => "omniwheels((0, d, 180), (-sqrt(3)/2*d, -d/2, -60), ...)",
            Key::Extends => "extends(OmniVehicle)",
            Key::With => "with(dissipation = -c/2*nu1^2, ...)",
            Key::Replace => "replace(normalize = m, ...)",
            Key::Substitute => "substitute(rho = sigma/2, ...)",
            Key::Param => "#[param(symbol = \"Lambda\", positive)]",
            Key::Model => "#[model(...)]",
        }
    }
}

impl std::fmt::Display for Key {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A name as written, with its place.
#[derive(Clone, Debug)]
pub(crate) struct Name {
    pub text: String,
    pub span: Span,
}

impl Name {
    pub fn new(text: &str, span: Span) -> Self {
        Name {
            text: text.to_string(),
            span,
        }
    }
    fn of(id: &Ident) -> Self {
        Name::new(&id.to_string(), id.span())
    }
}

/// An expression as written. Its tokens are parsed in the lowering, where its scope is known.
#[derive(Clone, Debug)]
pub(crate) struct Expr {
    pub tokens: TokenStream,
    /// Where to report when the tokens are empty.
    pub span: Span,
}

/// `name = expression`, an item of `kinematics(...)`, `define(...)`, `forces(...)`, `combine(...)`.
#[derive(Clone, Debug)]
pub(crate) struct Assign {
    pub name: Name,
    pub value: Expr,
}

/// An attribute as given: the span of its key (or of the struct, for the builder) and its value.
#[derive(Clone, Debug)]
pub(crate) struct Entry<T> {
    pub key: Span,
    pub value: T,
}

/// A list of names, `coordinates(x, y)`, with the span of its parentheses.
#[derive(Clone, Debug)]
pub(crate) struct List {
    pub names: Vec<Name>,
    pub span: Span,
}

/// `constraint_matrix(chi1, chi2) = [[...], [...]]`.
#[derive(Clone, Debug)]
pub(crate) struct Xi {
    /// The coordinates whose rows Ξ gives.
    pub rows_of: List,
    /// The rows: entries and the span of each row's brackets.
    pub rows: Vec<(Vec<Expr>, Span)>,
    /// The span of the matrix.
    pub span: Span,
}

/// A parameter or input field.
#[derive(Clone, Debug)]
pub(crate) struct Param {
    /// The field (`None` for the builder, whose parameters are not fields).
    pub field: Option<Ident>,
    /// The field's name as the spec records it.
    pub field_name: String,
    /// Its symbol (`symbol = "Lambda"`, default the field name), where it is written.
    pub symbol: Name,
    pub sign: Sign,
    pub display: Option<String>,
    pub latex: Option<String>,
    pub input: bool,
    /// Whether the field carries `#[param(...)]` (a variant's field of a base parameter
    /// inherits the base's and must not).
    pub attributed: bool,
}

/// The `#[model(...)]` attributes, one field per key.
#[derive(Clone, Debug, Default)]
pub(crate) struct Attrs {
    pub name: Option<Entry<String>>,
    pub krate: Option<Entry<syn::Path>>,
    pub coordinates: Option<Entry<List>>,
    pub pseudovelocities: Option<Entry<List>>,
    pub kinematics: Option<Entry<Vec<Assign>>>,
    pub constraint_matrix: Option<Entry<Xi>>,
    pub define: Option<Entry<Vec<Assign>>>,
    pub kinetic_energy: Option<Entry<Expr>>,
    pub potential_energy: Option<Entry<Expr>>,
    pub dissipation: Option<Entry<Expr>>,
    pub forces: Option<Entry<Vec<Assign>>>,
    pub normalize: Option<Entry<Expr>>,
    pub time_scale: Option<Entry<Expr>>,
    pub combine: Option<Entry<Vec<Assign>>>,
    /// `omniwheels(...)`: the wheels as read, until [`super::omniwheels::expand`] writes the
    /// parts they stand for.
    pub omniwheels: Option<Entry<Vec<super::omniwheels::WrittenWheel>>>,
    /// `extends(Base)`: the base, by its Rust path.
    pub extends: Option<Entry<syn::Path>>,
    /// `with(...)`: parts the base does not have.
    pub with: Option<Entry<Box<Attrs>>>,
    /// `replace(...)`: parts of the base, given anew.
    pub replace: Option<Entry<Box<Attrs>>>,
    /// `substitute(p = expr, ...)`: base parameters replaced by expressions.
    pub substitute: Option<Entry<Vec<Assign>>>,
    /// Inside `with(...)` or `replace(...)`: only the parts of a description may be given.
    nested: bool,
    /// Keys given, read or not (a second one is a duplicate).
    given: Vec<Key>,
    /// Keys given but not read, whose absence is therefore not a second mistake; `None` when
    /// part of an attribute could not be read (it may hold any key).
    unread: Option<Vec<Key>>,
}

/// A model description: the struct's name, its parameters and its attributes.
#[derive(Clone, Debug)]
pub(crate) struct Model {
    /// The declaring type (empty text for the builder).
    pub type_name: Name,
    pub params: Vec<Param>,
    pub attrs: Attrs,
}

impl Attrs {
    /// Attributes with nothing given and nothing unread (the builder starts here).
    pub fn new() -> Self {
        Attrs {
            unread: Some(Vec::new()),
            ..Default::default()
        }
    }

    /// Whether `key` may be reported missing: it was not given broken, and every attribute was
    /// read to its end.
    pub fn missing_reported(&self, key: Key) -> bool {
        matches!(&self.unread, Some(u) if !u.contains(&key))
    }

    /// Whether `key` was given but could not be read.
    pub fn unread(&self, key: Key) -> bool {
        !self.missing_reported(key)
    }

    /// The keys given but not read; `None` when part of an attribute could not be read.
    pub fn unread_keys(&self) -> Option<Vec<Key>> {
        self.unread.clone()
    }

    /// Part of the description could not be read: no key is reported missing.
    pub fn set_unread_all(&mut self) {
        self.unread = None;
    }

    pub fn mark_unread(&mut self, key: Key) {
        if let Some(u) = &mut self.unread {
            u.push(key);
        }
    }

    /// Reads the items of one attribute into the typed fields.
    fn read(&mut self, items: Items, cx: &mut Ctxt) {
        for e in items.errors {
            cx.push(Key::Model, e);
        }
        if items.incomplete {
            self.unread = None;
        }
        for key in items.broken.iter().filter_map(|k| Key::attribute(k)) {
            self.mark_unread(key);
        }
        for item in items.items {
            self.item(item, cx);
        }
    }

    /// One item: one branch per key, each with an example of how the key is written.
    fn item(&mut self, it: Item, cx: &mut Ctxt) {
        let written = it.key.to_string();
        let Some(key) = Key::attribute(&written) else {
            return cx.at(Key::Model, it.key.span(), unknown_key(&written));
        };
        if self.nested && !key.is_part() {
            let msg = format!(
                "`{written}` cannot be given inside `with(...)` or `replace(...)`: they hold the \
                 parts of a description (`dissipation = ...`, `forces(...)`, ...)"
            );
            return cx.at(key, it.key.span(), msg);
        }
        if self.given.contains(&key) {
            let msg = format!("duplicate model attribute `{written}`");
            return cx.at(key, it.key.span(), msg);
        }
        self.given.push(key);
        if !self.read_key(key, &it, cx) {
            self.mark_unread(key);
        }
    }

    /// Reads the value of a known key: one branch per key, each with an example above it.
    /// `false` when the value could not be read (the error is reported).
    fn read_key(&mut self, key: Key, it: &Item, cx: &mut Ctxt) -> bool {
        let at = it.key.span();
        match key {
            // name = "omniwheel"
            Key::Name => put(
                &mut self.name,
                at,
                value(it, key, cx).and_then(|v| lit_str(v, cx)),
            ),
            // crate = ::omni
            Key::Crate => put(
                &mut self.krate,
                at,
                value(it, key, cx).and_then(|v| path(v, cx)),
            ),
            // coordinates(x, y, theta)
            Key::Coordinates => put(&mut self.coordinates, at, names(it, key, cx)),
            // pseudovelocities(nu1, nu2)
            Key::Pseudovelocities => put(&mut self.pseudovelocities, at, names(it, key, cx)),
            // kinematics(x = R*cos(theta)*nu1, y = R*sin(theta)*nu1, theta = nu2)
            Key::Kinematics => put(&mut self.kinematics, at, pairs(it, key, cx)),
            // constraint_matrix(chi1, chi2) = [[0, 1], [-1, 0]]
            Key::ConstraintMatrix => put(&mut self.constraint_matrix, at, xi(it, cx)),
            // define(I_S = Lambda^2*M*R^2, J = lambda^2*M*R^2)
            Key::Define => put(&mut self.define, at, pairs(it, key, cx)),
            // kinetic_energy = m*dot(x)^2/2
            Key::KineticEnergy => put(&mut self.kinetic_energy, at, single(it, key, cx)),
            // potential_energy = M*g*z
            Key::PotentialEnergy => put(&mut self.potential_energy, at, single(it, key, cx)),
            // dissipation = -c/2*nu1^2
            Key::Dissipation => put(&mut self.dissipation, at, single(it, key, cx)),
            // forces(chi1 = b*U1 - c*dot(chi1), chi2 = b*U2 - c*dot(chi2))
            Key::Forces => put(&mut self.forces, at, pairs(it, key, cx)),
            // normalize = M*R^2
            Key::Normalize => put(&mut self.normalize, at, single(it, key, cx)),
            // time_scale = c/(M*R^2)
            Key::TimeScale => put(&mut self.time_scale, at, single(it, key, cx)),
            // combine(u1 = M*R^2*b/c^2*(-U2), u2 = M*R^2*b/c^2*U1)
            Key::Combine => put(&mut self.combine, at, pairs(it, key, cx)),
            // omniwheels((0, d, 180), (-sqrt(3)/2*d, -d/2, -60), (sqrt(3)/2*d, -d/2, 60))
            Key::Omniwheels => put(
                &mut self.omniwheels,
                at,
                args(it, key, cx).and_then(|a| super::omniwheels::wheels(a, cx)),
            ),
            // extends(OmniVehicle)
            Key::Extends => put(
                &mut self.extends,
                at,
                args(it, key, cx).and_then(|v| path_of(v, key, cx)),
            ),
            // with(dissipation = -c/2*nu1^2, forces(chi1 = b*U1))
            Key::With => put(&mut self.with, at, parts(it, key, cx)),
            // replace(normalize = m, kinetic_energy = m*dot(x)^2/2)
            Key::Replace => put(&mut self.replace, at, parts(it, key, cx)),
            // substitute(rho = sigma/2)
            Key::Substitute => put(&mut self.substitute, at, pairs(it, key, cx)),
            Key::Param | Key::Model => unreachable!("not an attribute key"),
        }
    }
}

/// `key(a, b, c)`: a list of names.
fn names(it: &Item, key: Key, cx: &mut Ctxt) -> Option<List> {
    args(it, key, cx).and_then(|a| list(a, key, cx))
}

/// `with(...)` or `replace(...)`: the items inside, read as the parts of a description.
fn parts(it: &Item, key: Key, cx: &mut Ctxt) -> Option<Box<Attrs>> {
    let (ts, _) = args(it, key, cx)?;
    let items = syn::parse::Parser::parse2(items::parse_items_recovering, ts.clone());
    let mut attrs = Attrs::new();
    attrs.nested = true;
    match items {
        Ok(items) => attrs.read(items, cx),
        Err(e) => {
            cx.push(key, e);
            return None;
        }
    }
    // A layout inside `replace(...)` stands for the parts it gives, which replace the base's.
    let _ = super::omniwheels::expand(&mut attrs, cx);
    Some(Box::new(attrs))
}

/// `key(a = expr, b = expr)`: assignments.
fn pairs(it: &Item, key: Key, cx: &mut Ctxt) -> Option<Vec<Assign>> {
    args(it, key, cx).and_then(|a| assigns(a, key, cx))
}

/// `key = expr`: one expression.
fn single(it: &Item, key: Key, cx: &mut Ctxt) -> Option<Expr> {
    value(it, key, cx).map(expr)
}

/// Stores an attribute that was read; `false` when it was not.
fn put<T>(slot: &mut Option<Entry<T>>, key: Span, value: Option<T>) -> bool {
    let read = value.is_some();
    *slot = value.map(|value| Entry { key, value });
    read
}

fn unknown_key(written: &str) -> String {
    let keys: Vec<String> = Key::ATTRIBUTES
        .iter()
        .map(|k| format!("`{}`", k.name()))
        .collect();
    let variant: Vec<String> = Key::COMPOSITION
        .iter()
        .map(|k| format!("`{}`", k.name()))
        .collect();
    format!(
        "unknown model attribute `{written}`; the attributes are {}, and for a variant {}",
        keys.join(", "),
        variant.join(", ")
    )
}

/// The item is written `key(args)`, or `key(args) = value` when `with_value`; else its form is
/// reported, quoting the example.
fn shape(it: &Item, key: Key, want_args: bool, want_value: bool, cx: &mut Ctxt) -> bool {
    if it.args.is_some() != want_args || it.value.is_some() != want_value {
        let msg = format!("`{}` is written `{}`", it.key, key.example());
        cx.at(key, it.key.span(), msg);
        return false;
    }
    true
}

fn value<'a>(it: &'a Item, key: Key, cx: &mut Ctxt) -> Option<&'a (TokenStream, Span)> {
    shape(it, key, false, true, cx).then(|| it.value.as_ref().expect("checked"))
}

fn args<'a>(it: &'a Item, key: Key, cx: &mut Ctxt) -> Option<&'a (TokenStream, Span)> {
    shape(it, key, true, false, cx).then(|| it.args.as_ref().expect("checked"))
}

fn expr((ts, sp): &(TokenStream, Span)) -> Expr {
    Expr {
        tokens: ts.clone(),
        span: *sp,
    }
}

fn lit_str((ts, sp): &(TokenStream, Span), cx: &mut Ctxt) -> Option<String> {
    match syn::parse2::<syn::LitStr>(ts.clone()) {
        Ok(s) => Some(s.value()),
        Err(_) => {
            let msg = format!(
                "the model name is a string literal: `{}`",
                Key::Name.example()
            );
            cx.over(Key::Name, ts, *sp, msg);
            None
        }
    }
}

fn path((ts, sp): &(TokenStream, Span), cx: &mut Ctxt) -> Option<syn::Path> {
    match syn::parse2::<syn::Path>(ts.clone()) {
        Ok(p) => Some(p),
        Err(_) => {
            let msg = format!("`crate` takes a path, e.g. `{}`", Key::Crate.example());
            cx.over(Key::Crate, ts, *sp, msg);
            None
        }
    }
}

fn path_of((ts, sp): &(TokenStream, Span), key: Key, cx: &mut Ctxt) -> Option<syn::Path> {
    match syn::parse2::<syn::Path>(ts.clone()) {
        Ok(p) => Some(p),
        Err(_) => {
            let msg = format!("`{key}` names the base model's struct: `{}`", key.example());
            cx.over(key, ts, *sp, msg);
            None
        }
    }
}

fn list((ts, sp): &(TokenStream, Span), key: Key, cx: &mut Ctxt) -> Option<List> {
    match items::ident_list(ts) {
        Ok(v) => Some(List {
            names: v.iter().map(Name::of).collect(),
            span: *sp,
        }),
        Err(e) => {
            let msg = format!("`{key}` lists identifiers: `{}`", key.example());
            cx.at(key, e.span(), msg);
            None
        }
    }
}

fn assigns((ts, _): &(TokenStream, Span), key: Key, cx: &mut Ctxt) -> Option<Vec<Assign>> {
    match items::assignments(ts) {
        Ok(list) => Some(
            list.into_iter()
                .map(|(id, tokens, span)| Assign {
                    name: Name::of(&id),
                    value: Expr { tokens, span },
                })
                .collect(),
        ),
        Err(e) => {
            cx.push(key, e);
            None
        }
    }
}

fn xi(it: &Item, cx: &mut Ctxt) -> Option<Xi> {
    let key = Key::ConstraintMatrix;
    if !shape(it, key, true, true, cx) {
        return None;
    }
    let (ats, asp) = it.args.as_ref().expect("checked");
    let (vts, vsp) = it.value.as_ref().expect("checked");
    let names = items::ident_list(ats).map_err(|e| {
        cx.at(
            key,
            e.span(),
            "constraint_matrix(...) lists the coordinates of its rows",
        )
    });
    let rows = items::matrix_rows(vts, *vsp).map_err(|e| cx.push(key, e));
    let rows = rows.ok()?.into_iter().map(|(entries, span)| {
        let entries = entries
            .into_iter()
            .map(|tokens| Expr {
                span: items::span_of(&tokens, span),
                tokens,
            })
            .collect();
        (entries, span)
    });
    Some(Xi {
        rows_of: List {
            names: names.ok()?.iter().map(Name::of).collect(),
            span: *asp,
        },
        rows: rows.collect(),
        span: *vsp,
    })
}

impl Model {
    /// Reads a struct and its attributes. `None` when there is nothing to describe: not a struct
    /// with named fields, or no `#[model(...)]` (the errors say which).
    pub fn from_derive(input: &DeriveInput, cx: &mut Ctxt) -> Option<Model> {
        let params = fields(input, cx)?;
        let mut attrs = Attrs::new();
        let mut seen = false;
        for attr in input.attrs.iter().filter(|a| a.path().is_ident("model")) {
            seen = true;
            match attr.parse_args_with(items::parse_items_recovering) {
                Ok(items) => attrs.read(items, cx),
                Err(e) => {
                    cx.push(Key::Model, e);
                    attrs.unread = None;
                }
            }
        }
        let layout = super::omniwheels::expand(&mut attrs, cx);
        if !seen {
            cx.at(
                Key::Model,
                input.ident.span(),
                "missing #[model(...)] attribute: describe the system with \
                 #[model(coordinates(...), pseudovelocities(...), kinematics(...), kinetic_energy = ...)]",
            );
            return None;
        }
        if let Some(at) = layout {
            super::omniwheels::check_parameters(&params, at, cx);
        }
        Some(Model {
            type_name: Name::of(&input.ident),
            params,
            attrs,
        })
    }
}

/// The parameter fields of a struct. Without named fields the parameters are unknown, and every
/// use of one in the description would be reported as an unknown symbol: the one mistake is
/// the kind of item, and `None` stops there.
fn fields(input: &DeriveInput, cx: &mut Ctxt) -> Option<Vec<Param>> {
    let ident = &input.ident;
    let not_a_struct = |what| {
        format!(
            "NonholonomicModel needs a struct whose f64 fields are the parameters; `{ident}` is {what}"
        )
    };
    match &input.data {
        Data::Enum(e) => cx.at(Key::Model, e.enum_token.span, not_a_struct("an enum")),
        Data::Union(u) => cx.at(Key::Model, u.union_token.span, not_a_struct("a union")),
        Data::Struct(_) => {}
    }
    if !input.generics.params.is_empty() {
        cx.push(
            Key::Model,
            syn::Error::new_spanned(
                &input.generics,
                "a model struct cannot be generic: its parameters are f64 fields",
            ),
        );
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
    let Data::Struct(s) = &input.data else {
        return None;
    };
    match &s.fields {
        Fields::Named(named) => Some(
            named
                .named
                .iter()
                .filter_map(|f| field(f, &generics, cx))
                .collect(),
        ),
        Fields::Unnamed(u) => {
            let msg = "model parameters must be named fields: `struct Model { pub lambda: f64 }`";
            cx.at(Key::Model, u.span(), msg);
            None
        }
        Fields::Unit => Some(Vec::new()),
    }
}

/// Whether a token stream mentions one of the given names (a generic parameter of the struct).
fn mentions(ts: TokenStream, names: &[Ident]) -> bool {
    ts.into_iter().any(|tt| match tt {
        TokenTree::Ident(id) => names.contains(&id),
        TokenTree::Group(g) => mentions(g.stream(), names),
        _ => false,
    })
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

/// Reads one field. A field whose type uses a generic parameter is not reported as a non-f64
/// field: the generic parameter is the mistake, and it is reported once, on the struct.
fn field(f: &syn::Field, generics: &[Ident], cx: &mut Ctxt) -> Option<Param> {
    let field = f.ident.clone()?;
    let is_f64 = matches!(&f.ty, syn::Type::Path(p) if p.qself.is_none() && p.path.is_ident("f64"));
    if !is_f64 && !mentions(f.ty.to_token_stream(), generics) {
        let msg = format!(
            "parameter field `{field}` must have type f64, found `{}`: every field of a model \
             struct is a parameter",
            type_text(&f.ty)
        );
        cx.push(Key::Param, syn::Error::new_spanned(&f.ty, msg));
    }
    let mut p = Param {
        field_name: field.to_string(),
        symbol: Name::of(&field),
        field: Some(field),
        sign: Sign::Real,
        display: None,
        latex: None,
        input: false,
        attributed: false,
    };
    let mut sign_seen = false;
    for attr in f.attrs.iter().filter(|a| a.path().is_ident("param")) {
        p.attributed = true;
        if let Err(e) = attr.parse_nested_meta(|meta| param_key(&meta, &mut p, &mut sign_seen)) {
            cx.push(Key::Param, e);
        }
    }
    Some(p)
}

/// One key of `#[param(...)]`: one branch per key, each with an example.
fn param_key(meta: &syn::meta::ParseNestedMeta, p: &mut Param, seen: &mut bool) -> syn::Result<()> {
    let mut sign = |s: Sign| {
        if std::mem::replace(seen, true) {
            return Err(meta.error("more than one sign assumption for this parameter"));
        }
        p.sign = s;
        Ok(())
    };
    let string = || -> syn::Result<syn::LitStr> { meta.value()?.parse() };
    // #[param(symbol = "Lambda")]
    if meta.path.is_ident("symbol") {
        let s = string()?;
        p.symbol = Name::new(&s.value(), s.span());
        Ok(())
    // #[param(positive)]
    } else if meta.path.is_ident("positive") {
        sign(Sign::Positive)
    // #[param(nonzero)]
    } else if meta.path.is_ident("nonzero") {
        sign(Sign::NonZero)
    // #[param(real)]
    } else if meta.path.is_ident("real") {
        sign(Sign::Real)
    // #[param(input)]: a control, not a parameter
    } else if meta.path.is_ident("input") {
        p.input = true;
        Ok(())
    // #[param(display = "Λ")]
    } else if meta.path.is_ident("display") {
        p.display = Some(string()?.value());
        Ok(())
    // #[param(latex = "\\Lambda")]
    } else if meta.path.is_ident("latex") {
        p.latex = Some(string()?.value());
        Ok(())
    } else {
        Err(meta.error(format!(
            "unknown parameter attribute `{}`: expected `symbol = \"...\"`, `positive`, \
             `nonzero`, `real`, `input`, `display = \"...\"` or `latex = \"...\"`",
            meta.path.to_token_stream()
        )))
    }
}
