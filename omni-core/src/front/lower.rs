//! Stage 3, the lowering: a validated description into a [`ModelSpec`]. The symbol table is
//! declared in the canonical order, each expression is parsed in the scope of its place, and
//! the rules on the algebra ([`super::validate`]) are applied to each quantity as it is built,
//! their messages reported on the attribute that introduced it.

use super::ast::{Expr, Key};
use super::expr::{parse_expr, Scope};
use super::validate::{self, key_span, Valid};
use super::Ctxt;
use crate::algebra::{Matrix, RatFunc, Sign, SymbolId, SymbolKind, Symbols, Var};
use crate::mechanics::{ModelSpec, Parameter};
use syn::parse::{ParseStream, Parser};

/// Where an expression stands in a model description; decides which symbols it may use.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum ExprPlace {
    /// `define(name = …)`: parameters, coordinates, velocities, earlier definitions.
    Definition,
    /// A row of the pseudovelocity map: parameters, coordinates, pseudovelocities.
    Kinematics,
    /// An entry of Ξ: parameters and coordinates.
    ConstraintMatrix,
    /// T(q, q̇): parameters, coordinates, velocities.
    KineticEnergy,
    /// U(q): parameters and coordinates.
    PotentialEnergy,
    /// The normalization factor: parameters only.
    Normalization,
    /// Φ(q, ν): parameters, inputs, coordinates, pseudovelocities.
    Dissipation,
    /// F_i(q, q̇): parameters, inputs, coordinates, velocities.
    Forces,
    /// The time scale s of τ = s·t: parameters only.
    TimeScale,
    /// A named input combination: parameters and inputs.
    Combination,
}

impl ExprPlace {
    /// What the place is called in messages.
    pub fn describe(self) -> &'static str {
        match self {
            ExprPlace::Definition => "a definition",
            ExprPlace::Kinematics => "the pseudovelocity map",
            ExprPlace::ConstraintMatrix => "the constraint matrix",
            ExprPlace::KineticEnergy => "the kinetic energy",
            ExprPlace::PotentialEnergy => "the potential energy",
            ExprPlace::Normalization => "the normalization",
            ExprPlace::Dissipation => "the dissipation function",
            ExprPlace::Forces => "a generalized force",
            ExprPlace::TimeScale => "the time scale",
            ExprPlace::Combination => "an input combination",
        }
    }

    /// Whether a symbol of kind `k` may appear at this place.
    pub fn allows(self, k: SymbolKind) -> bool {
        use SymbolKind::*;
        match self {
            ExprPlace::Definition => matches!(k, Parameter | Coordinate | Velocity(_)),
            ExprPlace::Kinematics => matches!(k, Parameter | Coordinate | Pseudovelocity),
            ExprPlace::ConstraintMatrix | ExprPlace::PotentialEnergy => {
                matches!(k, Parameter | Coordinate)
            }
            ExprPlace::KineticEnergy => matches!(k, Parameter | Coordinate | Velocity(_)),
            ExprPlace::Normalization | ExprPlace::TimeScale => matches!(k, Parameter),
            ExprPlace::Combination => matches!(k, Parameter | Input),
            ExprPlace::Dissipation => matches!(k, Parameter | Input | Coordinate | Pseudovelocity),
            ExprPlace::Forces => matches!(k, Parameter | Input | Coordinate | Velocity(_)),
        }
    }

    /// Which symbols the place allows, as the `'static` predicate a [`Scope`] holds.
    fn predicate(self) -> &'static dyn Fn(SymbolKind) -> bool {
        match self {
            ExprPlace::Definition => &|k| ExprPlace::Definition.allows(k),
            ExprPlace::Kinematics => &|k| ExprPlace::Kinematics.allows(k),
            ExprPlace::ConstraintMatrix => &|k| ExprPlace::ConstraintMatrix.allows(k),
            ExprPlace::KineticEnergy => &|k| ExprPlace::KineticEnergy.allows(k),
            ExprPlace::PotentialEnergy => &|k| ExprPlace::PotentialEnergy.allows(k),
            ExprPlace::Normalization => &|k| ExprPlace::Normalization.allows(k),
            ExprPlace::Dissipation => &|k| ExprPlace::Dissipation.allows(k),
            ExprPlace::Forces => &|k| ExprPlace::Forces.allows(k),
            ExprPlace::TimeScale => &|k| ExprPlace::TimeScale.allows(k),
            ExprPlace::Combination => &|k| ExprPlace::Combination.allows(k),
        }
    }
}

/// The symbols of a model under construction, in the canonical order of [`ModelSpec`].
struct Declaration {
    symbols: Symbols,
    parameters: Vec<Parameter>,
    coordinates: Vec<SymbolId>,
    pseudovelocities: Vec<SymbolId>,
    /// Velocities, accelerations, momenta, pseudoaccelerations.
    derived: [Vec<SymbolId>; 4],
    definitions: Vec<(String, RatFunc)>,
    /// The tokens of each definition, parallel to `definitions`.
    written: Vec<proc_macro2::TokenStream>,
}

impl Declaration {
    /// Declares the parameters and inputs, the coordinates and pseudovelocities, and the
    /// symbols derived from them. The names were validated: each is new.
    fn new(v: &Valid) -> Self {
        let mut symbols = Symbols::new();
        let mut parameters = Vec::new();
        for p in &v.model.params {
            let name = &p.symbol.text;
            let symbol = if p.input {
                symbols.add(name, SymbolKind::Input, Sign::Real)
            } else if p.display.is_none() && p.latex.is_none() {
                symbols.add(name, SymbolKind::Parameter, p.sign)
            } else {
                let (u, l) = crate::algebra::var::default_display(name);
                let u = p.display.clone().unwrap_or(u);
                let l = p.latex.clone().unwrap_or(l);
                symbols.add_with_display(name, &u, &l, SymbolKind::Parameter, p.sign)
            };
            let field = p.field_name.clone();
            parameters.push(Parameter { symbol, field });
        }
        let mut add = |names: &[super::ast::Name], kind| -> Vec<SymbolId> {
            let add = |n: &super::ast::Name| symbols.add(&n.text, kind, Sign::Real);
            names.iter().map(add).collect()
        };
        let coordinates = add(v.coordinates, SymbolKind::Coordinate);
        let pseudovelocities = add(v.pseudovelocities, SymbolKind::Pseudovelocity);
        let mut d = Declaration {
            symbols,
            parameters,
            coordinates,
            pseudovelocities,
            derived: Default::default(),
            definitions: Vec::new(),
            written: Vec::new(),
        };
        d.derived = d.derived_symbols();
        d
    }

    /// q̇ and q̈ for each coordinate, then p for each coordinate, then ν̇ for each
    /// pseudovelocity.
    fn derived_symbols(&mut self) -> [Vec<SymbolId>; 4] {
        let coords = self.coordinates.clone();
        let dot = |u: &str, l: &str| dotted(u, l, '\u{307}', "dot");
        let ddot = |u: &str, l: &str| dotted(u, l, '\u{308}', "ddot");
        let vel = self.each(&coords, |n| format!("dot({n})"), SymbolKind::Velocity, dot);
        let acc = self.each(
            &coords,
            |n| format!("ddot({n})"),
            SymbolKind::Acceleration,
            ddot,
        );
        let momentum = |u: &str, l: &str| (format!("p_{u}"), format!("p_{{{l}}}"));
        let mut mom = Vec::new();
        for &c in &coords {
            let name = format!("p_{}", self.symbols.get(c).name);
            // A user symbol already has this name: fall back to an unambiguous one.
            let taken = self.symbols.id(&name).is_some();
            let name = move |n: &str| {
                if taken {
                    format!("p__{n}")
                } else {
                    format!("p_{n}")
                }
            };
            mom.extend(self.each(&[c], name, SymbolKind::Momentum, momentum));
        }
        let nus = self.pseudovelocities.clone();
        let nud = self.each(
            &nus,
            |n| format!("dot({n})"),
            SymbolKind::PseudoAcceleration,
            dot,
        );
        [vel, acc, mom, nud]
    }

    /// Adds one derived symbol per symbol of `of`: its name, kind and displays from the base.
    fn each(
        &mut self,
        of: &[SymbolId],
        name: impl Fn(&str) -> String,
        kind: impl Fn(SymbolId) -> SymbolKind,
        display: impl Fn(&str, &str) -> (String, String),
    ) -> Vec<SymbolId> {
        let mut out = Vec::new();
        for &c in of {
            let s = self.symbols.get(c).clone();
            let (u, l) = display(&s.unicode, &s.latex);
            out.push(
                self.symbols
                    .add_with_display(&name(&s.name), &u, &l, kind(c), Sign::Real),
            );
        }
        out
    }

    /// The scope of an expression at a place.
    fn scope(&self, place: ExprPlace) -> Scope<'_> {
        Scope {
            symbols: &self.symbols,
            definitions: &self.definitions,
            written: &self.written,
            allowed: place.predicate(),
            what: place.describe(),
            quotient_rule: match place {
                ExprPlace::KineticEnergy => Some(super::validate::kinetic_energy_quotient),
                _ => None,
            },
        }
    }

    /// Parses one expression at its place; the error is at the token that is wrong.
    fn parse(&self, e: &Expr, place: ExprPlace) -> syn::Result<RatFunc> {
        let scope = self.scope(place);
        let parser = |input: ParseStream| {
            let v = parse_expr(input, &scope)?;
            if !input.is_empty() {
                return Err(input.error(format!(
                    "unexpected token in {}: expressions use + - * / ^ and parentheses",
                    place.describe()
                )));
            }
            Ok(v)
        };
        super::items::end_at_last_token(&e.tokens, parser.parse2(e.tokens.clone()))
    }

    /// Parses an expression, reporting an error under `key`.
    fn expr(&self, e: &Expr, place: ExprPlace, key: Key, cx: &mut Ctxt) -> Option<RatFunc> {
        self.parse(e, place).map_err(|err| cx.push(key, err)).ok()
    }

    fn vars(&self, of: &[SymbolId]) -> Vec<Var> {
        of.iter().map(|&i| self.symbols.var(i)).collect()
    }

    /// The input symbols, in declaration order.
    fn inputs(&self) -> Vec<SymbolId> {
        let input = |i: &SymbolId| self.symbols.get(*i).kind == SymbolKind::Input;
        self.parameters
            .iter()
            .map(|p| p.symbol)
            .filter(input)
            .collect()
    }
}

/// Unicode and LaTeX of a dotted symbol: a combining mark after the first glyph, `\dot{}` on
/// the LaTeX stem.
fn dotted(unicode: &str, latex: &str, mark: char, cmd: &str) -> (String, String) {
    let mut u = String::new();
    let mut chars = unicode.chars();
    if let Some(c) = chars.next() {
        u.push(c);
        u.push(mark);
    }
    u.extend(chars);
    let l = match latex.find("_{") {
        Some(k) => format!("\\{cmd}{{{}}}{}", &latex[..k], &latex[k..]),
        None => format!("\\{cmd}{{{latex}}}"),
    };
    (u, l)
}

/// The default model name: the type name in kebab case (`OmniVehicle` → `omni-vehicle`).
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

/// The expressions of a model, parsed.
struct Parsed {
    /// For each coordinate, its row of V(q) once given.
    map: Vec<Option<Vec<RatFunc>>>,
    constraint_rows: Vec<usize>,
    kinetic_energy: Option<RatFunc>,
    potential_energy: Option<RatFunc>,
    normalization: Option<RatFunc>,
    dissipation: Option<RatFunc>,
    time_scale: Option<RatFunc>,
    forces: Vec<(usize, RatFunc)>,
    /// (name, coefficients in the inputs, expression)
    combinations: Vec<(String, Vec<RatFunc>, RatFunc)>,
}

/// Lowers a validated description. `None` when an error was reported (here or before).
pub(crate) fn lower(v: &Valid, cx: &mut Ctxt) -> Option<ModelSpec> {
    let mut decl = Declaration::new(v);
    for d in &v.definitions {
        if let Some(e) = decl.expr(&d.value, ExprPlace::Definition, Key::Define, cx) {
            decl.definitions.push((d.name.text.clone(), e));
            decl.written.push(d.value.tokens.clone());
        }
    }
    let parsed = parse_parts(v, &decl, cx);
    if cx.has_errors() {
        return None;
    }
    assemble(v, decl, parsed, cx)
}

/// Parses every expression after the definitions, in the order of the language reference, and
/// applies the rules on each that need its algebra alone.
fn parse_parts(v: &Valid, decl: &Declaration, cx: &mut Ctxt) -> Parsed {
    let a = &v.model.attrs;
    let nus = decl.vars(&decl.pseudovelocities);
    let mut map = vec![None; v.coordinates.len()];
    for (ci, row) in &v.kinematics {
        let Some(e) = decl.expr(&row.value, ExprPlace::Kinematics, Key::Kinematics, cx) else {
            continue;
        };
        match validate::kinematics_row(&row.name.text, &e, &nus, v.pseudovelocities) {
            Ok(coefficients) => map[*ci] = Some(coefficients),
            Err(msg) => cx.over(Key::Kinematics, &row.value.tokens, row.value.span, msg),
        }
    }
    let mut constraint_rows = Vec::new();
    if let Some((rows_of, rows)) = &v.xi {
        for (ci, row) in rows_of.iter().zip(rows) {
            let place = ExprPlace::ConstraintMatrix;
            let entries = row
                .iter()
                .map(|e| decl.expr(e, place, Key::ConstraintMatrix, cx));
            let entries: Vec<Option<RatFunc>> = entries.collect();
            map[*ci] = entries.into_iter().collect();
            constraint_rows.push(*ci);
        }
    }
    let single = |e: &Option<super::ast::Entry<Expr>>, place, key, cx: &mut Ctxt| {
        e.as_ref().and_then(|e| decl.expr(&e.value, place, key, cx))
    };
    let t = single(
        &a.kinetic_energy,
        ExprPlace::KineticEnergy,
        Key::KineticEnergy,
        cx,
    );
    let u = single(
        &a.potential_energy,
        ExprPlace::PotentialEnergy,
        Key::PotentialEnergy,
        cx,
    );
    let norm = single(&a.normalize, ExprPlace::Normalization, Key::Normalize, cx);
    let phi = single(&a.dissipation, ExprPlace::Dissipation, Key::Dissipation, cx);
    let s = single(&a.time_scale, ExprPlace::TimeScale, Key::TimeScale, cx);
    let mut forces = Vec::new();
    for (ci, f) in &v.forces {
        if let Some(e) = decl.expr(&f.value, ExprPlace::Forces, Key::Forces, cx) {
            forces.push((*ci, e));
        }
    }
    let combinations = parse_combinations(v, decl, cx);
    if let (Some(n), Some(e)) = (&norm, &a.normalize) {
        if let Err(msg) = validate::normalize(n) {
            cx.over(Key::Normalize, &e.value.tokens, v.model.type_name.span, msg);
        }
    }
    Parsed {
        map,
        constraint_rows,
        kinetic_energy: t,
        potential_energy: u,
        normalization: norm,
        dissipation: phi,
        time_scale: s,
        forces,
        combinations,
    }
}

/// `combine(...)`: each entry parsed and checked linear in the inputs.
fn parse_combinations(
    v: &Valid,
    decl: &Declaration,
    cx: &mut Ctxt,
) -> Vec<(String, Vec<RatFunc>, RatFunc)> {
    let inputs = decl.vars(&decl.inputs());
    let mut out = Vec::new();
    for c in &v.combinations {
        let Some(e) = decl.expr(&c.value, ExprPlace::Combination, Key::Combine, cx) else {
            continue;
        };
        match validate::combination(&c.name.text, &e, &inputs) {
            Ok(row) => out.push((c.name.text.clone(), row, e)),
            Err(msg) => cx.over(Key::Combine, &c.value.tokens, c.name.span, msg),
        }
    }
    out
}

/// Applies the rules on the whole (rank of V, degree of T, sign of s, the inputs determined by
/// the combinations) and builds the spec.
fn assemble(v: &Valid, mut decl: Declaration, p: Parsed, cx: &mut Ctxt) -> Option<ModelSpec> {
    let a = &v.model.attrs;
    let here = v.model.type_name.span;
    let map = Matrix::from_rows(
        p.map
            .into_iter()
            .map(|r| r.expect("validated: a row for each coordinate"))
            .collect(),
    );
    let t = p.kinetic_energy.expect("validated: a kinetic energy");
    let time_scale = p.time_scale.unwrap_or_else(RatFunc::one);
    check_whole(v, &decl, (&map, &t, &time_scale), cx);
    let (combinations, input_inverse) = match combinations(&mut decl, p.combinations) {
        Ok(c) => c,
        Err(msg) => {
            let at = key_span(&[a.combine.as_ref().map(|e| e.key)], here);
            cx.at(Key::Combine, at, msg);
            return None;
        }
    };
    if cx.has_errors() {
        return None;
    }
    let mut forces = vec![RatFunc::zero(); v.coordinates.len()];
    for (ci, f) in p.forces {
        forces[ci] = f;
    }
    let [velocities, accelerations, momenta, pseudo_accelerations] = decl.derived;
    let type_name = v.model.type_name.text.clone();
    Some(ModelSpec {
        name: a
            .name
            .as_ref()
            .map(|e| e.value.clone())
            .unwrap_or_else(|| kebab(&type_name)),
        type_name,
        symbols: decl.symbols,
        parameters: decl.parameters,
        coordinates: decl.coordinates,
        pseudovelocities: decl.pseudovelocities,
        velocities,
        accelerations,
        momenta,
        pseudo_accelerations,
        map,
        constraint_rows: p.constraint_rows,
        kinetic_energy: t,
        potential_energy: p.potential_energy.unwrap_or_default(),
        dissipation: p.dissipation.unwrap_or_default(),
        forces,
        normalization: p.normalization.unwrap_or_else(RatFunc::one),
        definitions: decl.definitions,
        time_scale,
        combinations,
        input_inverse,
    })
}

/// The rules on V(q), T and s, each reported on the attribute that introduced the quantity.
fn check_whole(
    v: &Valid,
    decl: &Declaration,
    (map, t, s): (&Matrix, &RatFunc, &RatFunc),
    cx: &mut Ctxt,
) {
    let a = &v.model.attrs;
    let here = v.model.type_name.span;
    if let Err(msg) = validate::pseudovelocity_rank(map, decl.pseudovelocities.len()) {
        let keys = [
            a.kinematics.as_ref().map(|e| e.key),
            a.constraint_matrix.as_ref().map(|e| e.key),
        ];
        cx.at(Key::Kinematics, key_span(&keys, here), msg);
    }
    if let Err(msg) = validate::kinetic_energy(t, &decl.symbols) {
        let e = a.kinetic_energy.as_ref().expect("given");
        cx.over(Key::KineticEnergy, &e.value.tokens, e.key, msg);
    }
    if let Err(msg) = validate::time_scale(s, &decl.symbols) {
        let at = key_span(&[a.time_scale.as_ref().map(|e| e.key)], here);
        cx.at(Key::TimeScale, at, msg);
    }
}

/// A spec's input combinations (symbol, expression) and the inverse map (input, expression).
type Combinations = (Vec<(SymbolId, RatFunc)>, Vec<(SymbolId, RatFunc)>);

/// Declares the combination symbols, last in the table, and inverts the linear map from the
/// field inputs to them.
fn combinations(
    decl: &mut Declaration,
    combinations: Vec<(String, Vec<RatFunc>, RatFunc)>,
) -> Result<Combinations, String> {
    if combinations.is_empty() {
        return Ok((Vec::new(), Vec::new()));
    }
    let inputs = decl.inputs();
    let mut k = Vec::new();
    let mut declared = Vec::new();
    for (name, row, e) in combinations {
        k.push(row);
        let i = decl.symbols.add(&name, SymbolKind::Input, Sign::Real);
        declared.push((i, e));
    }
    let u: Vec<RatFunc> = declared
        .iter()
        .map(|(i, _)| RatFunc::var(decl.symbols.var(*i)))
        .collect();
    let (num, den) = validate::combinations_invert(k, inputs.len(), &u)?;
    let inverse = inputs
        .iter()
        .zip(num)
        .map(|(&i, n)| (i, &RatFunc::from(n) / &RatFunc::from(den.clone())))
        .collect();
    Ok((declared, inverse))
}
