//! The programmatic front end: a [`SpecBuilder`] fills the same ast as the derive, from
//! strings, and goes through the same validate and lower stages; its errors carry the same
//! wording, without a place ([`SpecError`] names the key instead).

use super::ast::{Assign, Attrs, Entry, Expr, Key, List, Model, Name, Param, Xi};
use super::Ctxt;
use crate::algebra::Sign;
use crate::mechanics::ModelSpec;
use proc_macro2::{Span, TokenStream};
use std::fmt;

/// A description that failed the front end's rules, with what is wrong.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct SpecError {
    /// Which part of the description is wrong: an attribute key, or [`Key::Param`].
    pub key: Key,
    /// What is wrong and how to fix it, worded as the derive words it.
    pub message: String,
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.key, self.message)
    }
}

impl std::error::Error for SpecError {}

/// A parameter as the builder records it: name, sign, optional (Unicode, LaTeX) displays.
type ParamDecl = (String, Sign, Option<(String, String)>);

/// Builds a [`ModelSpec`] from text, for use without the derive macro (tests, tools).
/// Expressions are in the ASCII form.
///
/// ```
/// use omni_core::mechanics::SpecBuilder;
/// use omni_core::algebra::Sign;
/// let spec = SpecBuilder::new("particle")
///     .parameter("m", Sign::Positive)
///     .coordinates(&["x"])
///     .pseudovelocities(&["v"])
///     .kinematics("x", "v")
///     .kinetic_energy("m*dot(x)^2/2")
///     .build()
///     .unwrap();
/// assert_eq!(spec.n(), 1);
/// ```
#[derive(Clone, Debug, Default)]
pub struct SpecBuilder {
    name: String,
    params: Vec<ParamDecl>,
    coords: Vec<String>,
    nus: Vec<String>,
    rows: Vec<(String, String)>,
    xi: Option<(Vec<String>, Vec<Vec<String>>)>,
    defs: Vec<(String, String)>,
    t: Option<String>,
    u: Option<String>,
    norm: Option<String>,
    inputs: Vec<String>,
    phi: Option<String>,
    forces: Vec<(String, String)>,
    time_scale: Option<String>,
    combinations: Vec<(String, String)>,
    /// A variant's base, and what it adds, replaces and substitutes.
    base: Option<Box<SpecBuilder>>,
    with: Option<Box<SpecBuilder>>,
    replace: Option<Box<SpecBuilder>>,
    substitutions: Vec<(String, String)>,
}

impl SpecBuilder {
    /// Starts a spec with a name.
    pub fn new(name: &str) -> Self {
        SpecBuilder {
            name: name.to_string(),
            ..Default::default()
        }
    }
    /// Declares a parameter with a sign assumption.
    pub fn parameter(mut self, name: &str, sign: Sign) -> Self {
        self.params.push((name.to_string(), sign, None));
        self
    }
    /// Declares a parameter with explicit Unicode and LaTeX displays.
    pub fn parameter_display(mut self, name: &str, sign: Sign, unicode: &str, latex: &str) -> Self {
        self.params.push((
            name.to_string(),
            sign,
            Some((unicode.to_string(), latex.to_string())),
        ));
        self
    }
    /// Declares the coordinates.
    pub fn coordinates(mut self, names: &[&str]) -> Self {
        self.coords = names.iter().map(|s| s.to_string()).collect();
        self
    }
    /// Declares the pseudovelocities.
    pub fn pseudovelocities(mut self, names: &[&str]) -> Self {
        self.nus = names.iter().map(|s| s.to_string()).collect();
        self
    }
    /// One row of the pseudovelocity map: q̇ = expression linear in ν.
    pub fn kinematics(mut self, coordinate: &str, expr: &str) -> Self {
        self.rows.push((coordinate.to_string(), expr.to_string()));
        self
    }
    /// The constraint matrix Ξ: (q̇_rows) = Ξ ν.
    pub fn constraint_matrix(mut self, rows: &[&str], entries: &[&[&str]]) -> Self {
        self.xi = Some((
            rows.iter().map(|s| s.to_string()).collect(),
            entries
                .iter()
                .map(|r| r.iter().map(|s| s.to_string()).collect())
                .collect(),
        ));
        self
    }
    /// A named abbreviation.
    pub fn define(mut self, name: &str, expr: &str) -> Self {
        self.defs.push((name.to_string(), expr.to_string()));
        self
    }
    /// The kinetic energy T(q, q̇), velocities written `dot(q)`.
    pub fn kinetic_energy(mut self, expr: &str) -> Self {
        self.t = Some(expr.to_string());
        self
    }
    /// The potential energy U(q).
    pub fn potential_energy(mut self, expr: &str) -> Self {
        self.u = Some(expr.to_string());
        self
    }
    /// Declares an input symbol (a control).
    pub fn input(mut self, name: &str) -> Self {
        self.inputs.push(name.to_string());
        self
    }
    /// The Rayleigh function Φ(q, ν), Q_α = ∂Φ/∂ν_α.
    pub fn dissipation(mut self, expr: &str) -> Self {
        self.phi = Some(expr.to_string());
        self
    }
    /// A generalized force F_i(q, q̇) on a coordinate.
    pub fn force(mut self, coordinate: &str, expr: &str) -> Self {
        self.forces.push((coordinate.to_string(), expr.to_string()));
        self
    }
    /// Divide the equations by this factor.
    pub fn normalize(mut self, expr: &str) -> Self {
        self.norm = Some(expr.to_string());
        self
    }
    /// The time scale s of τ = s·t, with the pseudovelocities rescaled (ν = s·ν̃).
    pub fn time_scale(mut self, expr: &str) -> Self {
        self.time_scale = Some(expr.to_string());
        self
    }
    /// A named input combination `name = expr` (linear in the inputs); the equations are
    /// written in the combinations once they determine every input.
    pub fn combine(mut self, name: &str, expr: &str) -> Self {
        self.combinations.push((name.to_string(), expr.to_string()));
        self
    }

    /// Starts a variant of `base` (`extends(Base)` of the derive): the base's description,
    /// changed by [`with`](Self::with), [`replace`](Self::replace) and
    /// [`substitute`](Self::substitute) and nothing else. Its parameters are the base's (less
    /// the substituted ones), then those the `with` part declares.
    ///
    /// ```
    /// use omni_core::mechanics::SpecBuilder;
    /// use omni_core::algebra::Sign;
    /// let free = SpecBuilder::new("particle")
    ///     .parameter("m", Sign::Positive)
    ///     .coordinates(&["x"])
    ///     .pseudovelocities(&["v"])
    ///     .kinematics("x", "v")
    ///     .kinetic_energy("m*dot(x)^2/2");
    /// let damped = SpecBuilder::variant("damped-particle", &free)
    ///     .with(|p| p.parameter("c", Sign::Positive).dissipation("-c*v^2/2"))
    ///     .build()
    ///     .unwrap();
    /// assert_eq!(damped.parameters.len(), 2);
    /// // Adding what the base has is refused, and so is replacing what it lacks.
    /// let twice = SpecBuilder::variant("x", &free).with(|p| p.kinetic_energy("dot(x)^2"));
    /// assert!(twice.build().is_err());
    /// ```
    pub fn variant(name: &str, base: &SpecBuilder) -> Self {
        SpecBuilder {
            name: name.to_string(),
            base: Some(Box::new(base.clone())),
            ..Default::default()
        }
    }
    /// A variant's additions (`with(...)` of the derive): parts the base lacks, entries of
    /// `kinematics`, `define`, `forces` and `combine` it lacks, and new parameters and inputs.
    pub fn with(mut self, part: impl FnOnce(SpecBuilder) -> SpecBuilder) -> Self {
        let prev = self.with.take().map(|b| *b).unwrap_or_default();
        self.with = Some(Box::new(part(prev)));
        self
    }
    /// A variant's replacements (`replace(...)` of the derive): parts, or keyed entries, the
    /// base has, given anew.
    pub fn replace(mut self, part: impl FnOnce(SpecBuilder) -> SpecBuilder) -> Self {
        let prev = self.replace.take().map(|b| *b).unwrap_or_default();
        self.replace = Some(Box::new(part(prev)));
        self
    }
    /// A variant's substitution of a base parameter by an expression (`substitute(p = e)`):
    /// the parameter is no longer one, and every part of the base reads `e` for it.
    pub fn substitute(mut self, parameter: &str, expr: &str) -> Self {
        self.substitutions
            .push((parameter.to_string(), expr.to_string()));
        self
    }

    /// Validates and builds the spec: the first mistake, worded as the derive words it.
    pub fn build(self) -> Result<ModelSpec, SpecError> {
        let mut cx = Ctxt::default();
        let model = self.model(&mut cx);
        let spec = super::spec(&model, &mut cx);
        cx.first()?;
        Ok(spec.expect("no error was reported, so the spec was built"))
    }

    /// The ast of the description, a variant's composed on its base's. The builder has no
    /// source to point into: every place is the call site.
    fn model(&self, cx: &mut Ctxt) -> Model {
        let Some(base) = &self.base else {
            return self.own(cx);
        };
        let base = base.model(cx);
        let at = Span::call_site();
        let mut attrs = Attrs::new();
        attrs.name = entry(Some(self.name.clone()));
        let mut params: Vec<Param> = Vec::new();
        let gone = |p: &Param| self.substitutions.iter().any(|(n, _)| *n == p.symbol.text);
        params.extend(base.params.iter().filter(|p| !gone(p)).cloned());
        if let Some(w) = &self.with {
            let part = w.own(cx);
            params.extend(part.params);
            attrs.with = entry(Some(Box::new(part.attrs)));
        }
        if let Some(r) = &self.replace {
            let part = r.own(cx);
            if !part.params.is_empty() {
                cx.at(
                    Key::Param,
                    at,
                    "new parameters and inputs of a variant are declared in its `with` part",
                );
            }
            attrs.replace = entry(Some(Box::new(part.attrs)));
        }
        attrs.substitute = entry(assigns(&self.substitutions, Key::Substitute, cx));
        let variant = Model {
            type_name: Name::new("", at),
            params,
            attrs,
        };
        // Messages name the base by its model name: the builder has no type.
        let base_name = base.attrs.name.as_ref().map(|n| n.value.clone());
        let base = Model {
            type_name: Name::new(&base_name.unwrap_or_default(), at),
            ..base
        };
        super::compose::compose(&base, &variant, cx)
    }

    /// The ast of this builder's own description (for a variant's part: only what it sets).
    fn own(&self, cx: &mut Ctxt) -> Model {
        let at = Span::call_site();
        let names = |v: &[String]| -> Vec<Name> { v.iter().map(|n| Name::new(n, at)).collect() };
        let list = |v: &[String]| {
            (!v.is_empty()).then(|| List {
                names: names(v),
                span: at,
            })
        };
        let mut attrs = Attrs::new();
        attrs.name = entry(Some(self.name.clone()));
        attrs.coordinates = entry(list(&self.coords));
        attrs.pseudovelocities = entry(list(&self.nus));
        attrs.define = entry(assigns(&self.defs, Key::Define, cx));
        attrs.kinematics = entry(assigns(&self.rows, Key::Kinematics, cx));
        let xi = self.xi.as_ref().map(|(rows_of, rows)| {
            let rows = rows.iter().map(|r| {
                let entries = r.iter().filter_map(|e| expr(e, Key::ConstraintMatrix, cx));
                (entries.collect(), at)
            });
            let rows = rows.collect();
            let rows_of = List {
                names: names(rows_of),
                span: at,
            };
            Xi {
                rows_of,
                rows,
                span: at,
            }
        });
        attrs.constraint_matrix = entry(xi);
        let single = |text: &Option<String>, key, cx: &mut Ctxt| {
            entry(text.as_ref().and_then(|t| expr(t, key, cx)))
        };
        attrs.kinetic_energy = single(&self.t, Key::KineticEnergy, cx);
        attrs.potential_energy = single(&self.u, Key::PotentialEnergy, cx);
        attrs.normalize = single(&self.norm, Key::Normalize, cx);
        attrs.dissipation = single(&self.phi, Key::Dissipation, cx);
        attrs.time_scale = single(&self.time_scale, Key::TimeScale, cx);
        attrs.forces = entry(assigns(&self.forces, Key::Forces, cx));
        attrs.combine = entry(assigns(&self.combinations, Key::Combine, cx));
        Model {
            type_name: Name::new("", at),
            params: self.params(),
            attrs,
        }
    }

    /// The parameters, then the inputs, in the order declared.
    fn params(&self) -> Vec<Param> {
        let at = Span::call_site();
        let param = |name: &String, sign, input| Param {
            field: None,
            field_name: name.clone(),
            symbol: Name::new(name, at),
            sign,
            display: None,
            latex: None,
            input,
            attributed: false,
        };
        let params = self.params.iter().map(|(name, sign, display)| Param {
            display: display.as_ref().map(|d| d.0.clone()),
            latex: display.as_ref().map(|d| d.1.clone()),
            ..param(name, *sign, false)
        });
        let inputs = self.inputs.iter().map(|name| param(name, Sign::Real, true));
        params.chain(inputs).collect()
    }
}

/// An attribute of the builder: its place is the call site.
fn entry<T>(value: Option<T>) -> Option<Entry<T>> {
    value.map(|value| Entry {
        key: Span::call_site(),
        value,
    })
}

/// An expression from text: its tokens, as the derive would see them.
fn expr(text: &str, key: Key, cx: &mut Ctxt) -> Option<Expr> {
    let at = Span::call_site();
    match text.parse::<TokenStream>() {
        Ok(tokens) => Some(Expr { tokens, span: at }),
        Err(e) => {
            cx.at(key, at, format!("`{text}` is not an expression: {e}"));
            None
        }
    }
}

/// `name = expression` pairs from text; `None` when there are none.
fn assigns(pairs: &[(String, String)], key: Key, cx: &mut Ctxt) -> Option<Vec<Assign>> {
    let at = Span::call_site();
    let mut out = Vec::new();
    for (name, text) in pairs {
        if let Some(value) = expr(text, key, cx) {
            let name = Name::new(name, at);
            out.push(Assign { name, value });
        }
    }
    (!pairs.is_empty()).then_some(out)
}
