//! The model specification: what a user declares about a nonholonomic system.

use crate::algebra::{parse_str, Matrix, RatFunc, Scope, Sign, SymbolKind, Symbols, Var};
use std::fmt;

/// A parameter of the model: a symbol and the struct field that holds its value.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Parameter {
    /// Symbol index.
    pub symbol: u32,
    /// The Rust field that holds the value (the symbol name when built without a struct).
    pub field: String,
}

/// A declarative description of a system with linear nonholonomic constraints, given by the
/// full pseudovelocity map q̇ = V(q)ν.
///
/// Invariant: the symbol table lists parameters, coordinates and pseudovelocities in
/// declaration order, followed by the derived symbols (velocities `dot(q)`, accelerations
/// `ddot(q)`, momenta `p_q`, pseudoaccelerations `dot(ν)`), one per coordinate or
/// pseudovelocity, in the same order, and last the named input combinations; `map` is n × m.
/// `combinations` and `input_inverse` are inverse linear maps between the field inputs and the
/// combinations.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct ModelSpec {
    /// The model's name (`omniwheel`).
    pub name: String,
    /// The Rust type that declares it (empty for a programmatic spec).
    pub type_name: String,
    /// All symbols.
    pub symbols: Symbols,
    /// Parameters in declaration order.
    pub parameters: Vec<Parameter>,
    /// Coordinates q_i.
    pub coordinates: Vec<u32>,
    /// Pseudovelocities ν_α.
    pub pseudovelocities: Vec<u32>,
    /// Velocities q̇_i (symbols `dot(q)`), parallel to `coordinates`.
    pub velocities: Vec<u32>,
    /// Accelerations q̈_i (`ddot(q)`), parallel to `coordinates`.
    pub accelerations: Vec<u32>,
    /// Formal momenta p_i (`p_q`), parallel to `coordinates`.
    pub momenta: Vec<u32>,
    /// Pseudoaccelerations ν̇_α (`dot(nu)`), parallel to `pseudovelocities`.
    pub pseudo_accelerations: Vec<u32>,
    /// The pseudovelocity map V(q), n × m.
    pub map: Matrix,
    /// Indices (into `coordinates`) of the rows given by the constraint matrix Ξ, in order.
    pub constraint_rows: Vec<usize>,
    /// Kinetic energy T(q, q̇).
    pub kinetic_energy: RatFunc,
    /// Potential energy U(q) (zero when not given).
    pub potential_energy: RatFunc,
    /// The Rayleigh function Φ(q, ν): generalized forces Q_α = ∂Φ/∂ν_α (zero when not given).
    pub dissipation: RatFunc,
    /// Generalized forces F_i(q, q̇) on the coordinates, parallel to `coordinates` (zero when not
    /// given); they act on the pseudovelocities as Q_α = Σ_i F_i V_iα.
    pub forces: Vec<RatFunc>,
    /// The factor the equations are divided by (1 when not given).
    pub normalization: RatFunc,
    /// Named abbreviations, for display.
    pub definitions: Vec<(String, RatFunc)>,
    /// The time scale s of τ = s·t (1 when not given): the equations are written in τ with
    /// the pseudovelocities rescaled, ν = s·ν̃, so that A dν̃/dτ = F(q, sν̃)/s² and
    /// dq/dτ = V(q)ν̃. Parameters only, provably positive.
    pub time_scale: RatFunc,
    /// Named input combinations u_j = Σ K_ji U_i (symbol, expression in the field inputs):
    /// the equations are written in them.
    pub combinations: Vec<(u32, RatFunc)>,
    /// The field inputs in terms of the combinations, U_i = Σ (K⁻¹)_ij u_j (input symbol,
    /// expression), when combinations are declared.
    pub input_inverse: Vec<(u32, RatFunc)>,
}

/// A spec that failed validation, with what is wrong.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct SpecError {
    /// Which part of the description is wrong (`kinetic_energy`, `kinematics`, …).
    pub part: String,
    /// What is wrong and how to fix it.
    pub message: String,
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.part, self.message)
    }
}

impl std::error::Error for SpecError {}

impl ModelSpec {
    /// The variable of the i-th coordinate.
    pub fn q(&self, i: usize) -> Var {
        self.symbols.var(self.coordinates[i])
    }
    /// The variable of the i-th velocity.
    pub fn qdot(&self, i: usize) -> Var {
        self.symbols.var(self.velocities[i])
    }
    /// The variable of the i-th acceleration.
    pub fn qddot(&self, i: usize) -> Var {
        self.symbols.var(self.accelerations[i])
    }
    /// The variable of the i-th momentum.
    pub fn p(&self, i: usize) -> Var {
        self.symbols.var(self.momenta[i])
    }
    /// The variable of the α-th pseudovelocity.
    pub fn nu(&self, a: usize) -> Var {
        self.symbols.var(self.pseudovelocities[a])
    }
    /// The variable of the α-th pseudoacceleration.
    pub fn nudot(&self, a: usize) -> Var {
        self.symbols.var(self.pseudo_accelerations[a])
    }
    /// Number of coordinates n.
    pub fn n(&self) -> usize {
        self.coordinates.len()
    }
    /// Number of pseudovelocities m.
    pub fn m(&self) -> usize {
        self.pseudovelocities.len()
    }
    /// Whether a variable is constant along a motion: a parameter or an input (or a trig atom
    /// of one, or an algebraic constant).
    pub fn is_parameter_var(&self, v: Var) -> bool {
        match v.role {
            crate::algebra::Role::Sqrt => true,
            _ => matches!(
                self.symbols.get(v.index).kind,
                SymbolKind::Parameter | SymbolKind::Input
            ),
        }
    }
    /// Whether a variable is a named input combination.
    pub fn is_combination_var(&self, v: Var) -> bool {
        v.role != crate::algebra::Role::Sqrt && self.combinations.iter().any(|(i, _)| *i == v.index)
    }
    /// Rewrites an expression of the physical equations (time t, pseudovelocities ν, field
    /// inputs U) as one of the equations this spec states: field inputs replaced by the
    /// combinations, and ν by s·ν̃. Applied to a right-hand side it is then divided by s²
    /// ([`ModelSpec::rescale_rhs`]).
    pub fn rescale(&self, e: &RatFunc) -> RatFunc {
        let s = &self.time_scale;
        let unit_scale = s.is_one();
        if unit_scale && self.input_inverse.is_empty() {
            return e.clone();
        }
        e.subs(&|v| {
            if v.role == crate::algebra::Role::Sqrt {
                return None;
            }
            if let Some((_, x)) = self.input_inverse.iter().find(|(i, _)| *i == v.index) {
                if v.role == crate::algebra::Role::Real || v.role == crate::algebra::Role::NonZero {
                    return Some(x.clone());
                }
            }
            if !unit_scale && self.is_pseudovelocity_var(v) {
                return Some(s * &RatFunc::var(v));
            }
            None
        })
        .expect("substituting polynomials in a polynomial cannot divide by zero")
    }
    /// F(q, sν̃; U(u))/s²: a right-hand side of A ν̇ = F in time t, rewritten for τ = s·t.
    pub fn rescale_rhs(&self, f: &RatFunc) -> RatFunc {
        let r = self.rescale(f);
        if self.time_scale.is_one() {
            r
        } else {
            &r / &(&self.time_scale * &self.time_scale)
        }
    }
    /// Whether a variable belongs to the configuration (a coordinate or its trig atom).
    pub fn is_coordinate_var(&self, v: Var) -> bool {
        v.role != crate::algebra::Role::Sqrt
            && self.symbols.get(v.index).kind == SymbolKind::Coordinate
    }
    /// Whether a variable is a pseudovelocity.
    pub fn is_pseudovelocity_var(&self, v: Var) -> bool {
        v.role != crate::algebra::Role::Sqrt
            && self.symbols.get(v.index).kind == SymbolKind::Pseudovelocity
    }
    /// (Vν)_i, the velocity of coordinate i in terms of the pseudovelocities.
    pub fn velocity_in_nu(&self, i: usize) -> RatFunc {
        let mut acc = RatFunc::zero();
        for a in 0..self.m() {
            let e = &self.map[(i, a)];
            if !e.is_zero() {
                acc = &acc + &(e * &RatFunc::var(self.nu(a)));
            }
        }
        acc
    }
}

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

    /// Validates and builds the spec.
    pub fn build(self) -> Result<ModelSpec, SpecError> {
        let err = |part: &str, e: syn::Error| SpecError {
            part: part.to_string(),
            message: e.to_string(),
        };
        let mut decl = Declaration::new(&self.name, "");
        for (p, s, disp) in &self.params {
            decl.parameter(
                p,
                p,
                *s,
                disp.as_ref().map(|(u, l)| (u.as_str(), l.as_str())),
            )
            .map_err(|m| SpecError {
                part: "parameters".into(),
                message: m,
            })?;
        }
        for name in &self.inputs {
            decl.input(name, name).map_err(|m| SpecError {
                part: "inputs".into(),
                message: m,
            })?;
        }
        let coords: Vec<&str> = self.coords.iter().map(|s| s.as_str()).collect();
        let nus: Vec<&str> = self.nus.iter().map(|s| s.as_str()).collect();
        decl.variables(&coords, &nus).map_err(|m| SpecError {
            part: "coordinates".into(),
            message: m,
        })?;
        for (n, e) in &self.defs {
            let v =
                parse_str(e, &decl.scope(ExprPlace::Definition)).map_err(|e| err("define", e))?;
            decl.definitions.push((n.clone(), v));
        }
        let mut rows = Vec::new();
        for (c, e) in &self.rows {
            let v = parse_str(e, &decl.scope(ExprPlace::Kinematics))
                .map_err(|e| err("kinematics", e))?;
            rows.push((c.clone(), v));
        }
        let mut xi = None;
        if let Some((names, entries)) = &self.xi {
            let mut m = Vec::new();
            for r in entries {
                let mut row = Vec::new();
                for e in r {
                    row.push(
                        parse_str(e, &decl.scope(ExprPlace::ConstraintMatrix))
                            .map_err(|e| err("constraint_matrix", e))?,
                    );
                }
                m.push(row);
            }
            xi = Some((names.clone(), m));
        }
        let t = match &self.t {
            Some(t) => parse_str(t, &decl.scope(ExprPlace::KineticEnergy))
                .map_err(|e| err("kinetic_energy", e))?,
            None => {
                return Err(SpecError {
                    part: "kinetic_energy".into(),
                    message: "missing kinetic energy".into(),
                })
            }
        };
        let u = match &self.u {
            Some(u) => Some(
                parse_str(u, &decl.scope(ExprPlace::PotentialEnergy))
                    .map_err(|e| err("potential_energy", e))?,
            ),
            None => None,
        };
        let norm = match &self.norm {
            Some(n) => Some(
                parse_str(n, &decl.scope(ExprPlace::Normalization))
                    .map_err(|e| err("normalize", e))?,
            ),
            None => None,
        };
        let phi = match &self.phi {
            Some(e) => Some(
                parse_str(e, &decl.scope(ExprPlace::Dissipation))
                    .map_err(|e| err("dissipation", e))?,
            ),
            None => None,
        };
        let mut forces = Vec::new();
        for (c, e) in &self.forces {
            let v = parse_str(e, &decl.scope(ExprPlace::Forces)).map_err(|e| err("forces", e))?;
            forces.push((c.clone(), v));
        }
        let time_scale = match &self.time_scale {
            Some(e) => Some(
                parse_str(e, &decl.scope(ExprPlace::TimeScale))
                    .map_err(|e| err("time_scale", e))?,
            ),
            None => None,
        };
        let mut combinations = Vec::new();
        for (c, e) in &self.combinations {
            let v =
                parse_str(e, &decl.scope(ExprPlace::Combination)).map_err(|e| err("combine", e))?;
            combinations.push((c.clone(), v));
        }
        decl.finish(Parts {
            rows,
            xi,
            kinetic_energy: t,
            potential_energy: u,
            normalization: norm,
            dissipation: phi,
            forces,
            time_scale,
            combinations,
        })
    }
}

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

    fn allows(self, k: SymbolKind) -> bool {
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
}

/// The part of a model description that declares symbols, shared by the builder and the
/// attribute parser: the symbol table grows here in the canonical order.
#[derive(Clone, Debug)]
pub struct Declaration {
    /// The model name.
    pub name: String,
    /// The declaring type.
    pub type_name: String,
    /// The table.
    pub symbols: Symbols,
    /// Parameters.
    pub parameters: Vec<Parameter>,
    /// Coordinates.
    pub coordinates: Vec<u32>,
    /// Pseudovelocities.
    pub pseudovelocities: Vec<u32>,
    /// Definitions so far.
    pub definitions: Vec<(String, RatFunc)>,
}

/// The function names of the expression language, which cannot name a symbol.
pub const RESERVED_NAMES: [&str; 5] = ["sin", "cos", "sqrt", "dot", "ddot"];

impl Declaration {
    /// A declaration with no symbols yet.
    pub fn new(name: &str, type_name: &str) -> Self {
        Declaration {
            name: name.to_string(),
            type_name: type_name.to_string(),
            symbols: Symbols::new(),
            parameters: Vec::new(),
            coordinates: Vec::new(),
            pseudovelocities: Vec::new(),
            definitions: Vec::new(),
        }
    }

    fn check_name(&self, name: &str) -> Result<(), String> {
        if RESERVED_NAMES.contains(&name) {
            return Err(format!(
                "`{name}` is a function name and cannot name a symbol"
            ));
        }
        if self.symbols.index(name).is_some() {
            return Err(format!("the symbol `{name}` is declared twice"));
        }
        Ok(())
    }

    /// Declares a parameter.
    pub fn parameter(
        &mut self,
        name: &str,
        field: &str,
        sign: Sign,
        display: Option<(&str, &str)>,
    ) -> Result<(), String> {
        self.check_name(name)?;
        let i = match display {
            Some((u, l)) => self
                .symbols
                .add_with_display(name, u, l, SymbolKind::Parameter, sign),
            None => self.symbols.add(name, SymbolKind::Parameter, sign),
        };
        self.parameters.push(Parameter {
            symbol: i,
            field: field.to_string(),
        });
        Ok(())
    }

    /// Declares an input: a field-bound symbol like a parameter, of kind [`SymbolKind::Input`].
    pub fn input(&mut self, name: &str, field: &str) -> Result<(), String> {
        self.check_name(name)?;
        let i = self.symbols.add(name, SymbolKind::Input, Sign::Real);
        self.parameters.push(Parameter {
            symbol: i,
            field: field.to_string(),
        });
        Ok(())
    }

    /// Declares the coordinates and pseudovelocities and the symbols derived from them.
    pub fn variables(&mut self, coords: &[&str], nus: &[&str]) -> Result<(), String> {
        if coords.is_empty() {
            return Err("a model needs at least one coordinate".into());
        }
        if nus.is_empty() {
            return Err("a model needs at least one pseudovelocity".into());
        }
        if nus.len() > coords.len() {
            return Err(format!(
                "{} pseudovelocities for {} coordinates: there can be at most one per coordinate",
                nus.len(),
                coords.len()
            ));
        }
        for c in coords {
            self.check_name(c)?;
            let i = self.symbols.add(c, SymbolKind::Coordinate, Sign::Real);
            self.coordinates.push(i);
        }
        for v in nus {
            self.check_name(v)?;
            let i = self.symbols.add(v, SymbolKind::Pseudovelocity, Sign::Real);
            self.pseudovelocities.push(i);
        }
        Ok(())
    }

    fn derived_symbols(&mut self) -> (Vec<u32>, Vec<u32>, Vec<u32>, Vec<u32>) {
        let mut vel = Vec::new();
        let mut acc = Vec::new();
        let mut mom = Vec::new();
        let mut nud = Vec::new();
        for &c in &self.coordinates.clone() {
            let s = self.symbols.get(c).clone();
            let (u, l) = dotted(&s.unicode, &s.latex, '\u{307}', "dot");
            vel.push(self.symbols.add_with_display(
                &format!("dot({})", s.name),
                &u,
                &l,
                SymbolKind::Velocity(c),
                Sign::Real,
            ));
        }
        for &c in &self.coordinates.clone() {
            let s = self.symbols.get(c).clone();
            let (u, l) = dotted(&s.unicode, &s.latex, '\u{308}', "ddot");
            acc.push(self.symbols.add_with_display(
                &format!("ddot({})", s.name),
                &u,
                &l,
                SymbolKind::Acceleration(c),
                Sign::Real,
            ));
        }
        for &c in &self.coordinates.clone() {
            let s = self.symbols.get(c).clone();
            let name = format!("p_{}", s.name);
            let idx = if self.symbols.index(&name).is_some() {
                // A user symbol already has this name: fall back to an unambiguous one.
                let alt = format!("p__{}", s.name);
                self.symbols.add_with_display(
                    &alt,
                    &format!("p_{}", s.unicode),
                    &format!("p_{{{}}}", s.latex),
                    SymbolKind::Momentum(c),
                    Sign::Real,
                )
            } else {
                self.symbols.add_with_display(
                    &name,
                    &format!("p_{}", s.unicode),
                    &format!("p_{{{}}}", s.latex),
                    SymbolKind::Momentum(c),
                    Sign::Real,
                )
            };
            mom.push(idx);
        }
        for &v in &self.pseudovelocities.clone() {
            let s = self.symbols.get(v).clone();
            let (u, l) = dotted(&s.unicode, &s.latex, '\u{307}', "dot");
            nud.push(self.symbols.add_with_display(
                &format!("dot({})", s.name),
                &u,
                &l,
                SymbolKind::PseudoAcceleration(v),
                Sign::Real,
            ));
        }
        (vel, acc, mom, nud)
    }

    /// The scope for an expression at a given place. Velocities `dot(q)` are available as soon
    /// as the coordinates are declared.
    pub fn scope(&mut self, place: ExprPlace) -> Scope<'_> {
        self.ensure_derived();
        let allowed: &'static dyn Fn(SymbolKind) -> bool = match place {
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
        };
        Scope {
            symbols: &self.symbols,
            definitions: &self.definitions,
            allowed,
            what: place.describe(),
        }
    }

    fn ensure_derived(&mut self) {
        if !self.coordinates.is_empty()
            && self
                .symbols
                .index(&format!(
                    "dot({})",
                    self.symbols.get(self.coordinates[0]).name
                ))
                .is_none()
        {
            self.derived_symbols();
        }
    }

    /// Assembles and validates the spec from parsed parts.
    pub fn finish(mut self, parts: Parts) -> Result<ModelSpec, SpecError> {
        let Parts {
            rows,
            xi,
            kinetic_energy: t,
            potential_energy: u,
            normalization: norm,
            dissipation,
            forces,
            time_scale,
            combinations,
        } = parts;
        self.ensure_derived();
        let fail = |part: &str, message: String| SpecError {
            part: part.to_string(),
            message,
        };
        let n = self.coordinates.len();
        let m = self.pseudovelocities.len();
        let coord_index = |name: &str, symbols: &Symbols, coords: &[u32]| -> Option<usize> {
            let i = symbols.index(name)?;
            coords.iter().position(|&c| c == i)
        };
        let nu_vars: Vec<Var> = self
            .pseudovelocities
            .iter()
            .map(|&i| self.symbols.var(i))
            .collect();
        let mut map: Vec<Option<Vec<RatFunc>>> = vec![None; n];
        for (c, e) in rows {
            let Some(i) = coord_index(&c, &self.symbols, &self.coordinates) else {
                return Err(fail(
                    "kinematics",
                    format!("`{c}` is not a coordinate; the map gives q̇ for each coordinate"),
                ));
            };
            if map[i].is_some() {
                return Err(fail("kinematics", format!("two rows for coordinate `{c}`")));
            }
            map[i] = Some(linear_in(&e, &nu_vars).ok_or_else(|| {
                fail(
                    "kinematics",
                    format!(
                        "the row for `{c}` must be linear and homogeneous in the pseudovelocities \
                         (q̇ = V(q)ν)"
                    ),
                )
            })?);
        }
        let mut constraint_rows = Vec::new();
        if let Some((names, entries)) = xi {
            if names.len() != entries.len() {
                return Err(fail(
                    "constraint_matrix",
                    format!(
                        "Ξ has {} rows for {} listed coordinates",
                        entries.len(),
                        names.len()
                    ),
                ));
            }
            for (k, (c, row)) in names.iter().zip(entries).enumerate() {
                if row.len() != m {
                    return Err(fail(
                        "constraint_matrix",
                        format!(
                            "row {} of Ξ has {} entries; it needs one per pseudovelocity ({m})",
                            k + 1,
                            row.len()
                        ),
                    ));
                }
                let Some(i) = coord_index(c, &self.symbols, &self.coordinates) else {
                    return Err(fail(
                        "constraint_matrix",
                        format!("`{c}` is not a coordinate"),
                    ));
                };
                if map[i].is_some() {
                    return Err(fail(
                        "constraint_matrix",
                        format!("coordinate `{c}` has a row in both kinematics and Ξ"),
                    ));
                }
                map[i] = Some(row);
                constraint_rows.push(i);
            }
        }
        if let Some(i) = map.iter().position(|r| r.is_none()) {
            let c = &self.symbols.get(self.coordinates[i]).name;
            return Err(fail(
                "kinematics",
                format!(
                    "the pseudovelocity map gives no row for coordinate `{c}`: add `{c} = ...` \
                     to kinematics(...) or list it in constraint_matrix(...)"
                ),
            ));
        }
        let map = Matrix::from_rows(map.into_iter().map(|r| r.unwrap_or_default()).collect());
        if map.rank() < m {
            return Err(fail(
                "kinematics",
                format!(
                    "the pseudovelocity map has rank {} < {m}: the pseudovelocities are not independent",
                    map.rank()
                ),
            ));
        }
        let (velocities, accelerations, momenta, pseudo_accelerations) = {
            let find = |f: &dyn Fn(SymbolKind) -> bool| -> Vec<u32> {
                self.symbols
                    .iter()
                    .filter(|(_, s)| f(s.kind))
                    .map(|(i, _)| i)
                    .collect()
            };
            (
                find(&|k| matches!(k, SymbolKind::Velocity(_))),
                find(&|k| matches!(k, SymbolKind::Acceleration(_))),
                find(&|k| matches!(k, SymbolKind::Momentum(_))),
                find(&|k| matches!(k, SymbolKind::PseudoAcceleration(_))),
            )
        };
        // The kinetic energy must be a polynomial of degree ≤ 2 in the velocities.
        let is_vel = |v: Var| {
            v.role != crate::algebra::Role::Sqrt
                && matches!(self.symbols.get(v.index).kind, SymbolKind::Velocity(_))
        };
        if t.denom().contains_where(is_vel) {
            return Err(fail(
                "kinetic_energy",
                "the kinetic energy must be quadratic in the velocities dot(q); a velocity appears in a denominator".into(),
            ));
        }
        let deg = t.numer().degree_where(is_vel).unwrap_or(0);
        if deg > 2 {
            return Err(fail(
                "kinetic_energy",
                format!("the kinetic energy must be quadratic in the velocities dot(q); it has degree {deg}"),
            ));
        }
        if t.numer()
            .terms()
            .iter()
            .any(|(mm, _)| mm.factors().iter().any(|&(v, e)| is_vel(v) && e < 0))
        {
            return Err(fail(
                "kinetic_energy",
                "the kinetic energy must be quadratic in the velocities dot(q)".into(),
            ));
        }
        let normalization = norm.unwrap_or_else(RatFunc::one);
        if normalization.is_zero() {
            return Err(fail("normalize", "the normalization factor is zero".into()));
        }
        let mut force_rows = vec![RatFunc::zero(); n];
        for (c, e) in forces {
            let Some(i) = coord_index(&c, &self.symbols, &self.coordinates) else {
                return Err(fail("forces", format!("`{c}` is not a coordinate")));
            };
            if !force_rows[i].is_zero() {
                return Err(fail("forces", format!("two forces on coordinate `{c}`")));
            }
            force_rows[i] = e;
        }
        let time_scale = time_scale.unwrap_or_else(RatFunc::one);
        if !crate::algebra::sign::provably_positive(&time_scale, &self.symbols) {
            return Err(fail(
                "time_scale",
                "the time scale s of τ = s·t must be positive under the declared signs \
                 (declare its parameters `positive`)"
                    .into(),
            ));
        }
        let (combos, input_inverse) = self
            .combinations(combinations)
            .map_err(|m| fail("combine", m))?;
        Ok(ModelSpec {
            name: self.name,
            type_name: self.type_name,
            symbols: self.symbols,
            parameters: self.parameters,
            coordinates: self.coordinates,
            pseudovelocities: self.pseudovelocities,
            velocities,
            accelerations,
            momenta,
            pseudo_accelerations,
            map,
            constraint_rows,
            kinetic_energy: t,
            potential_energy: u.unwrap_or_default(),
            dissipation: dissipation.unwrap_or_default(),
            forces: force_rows,
            normalization,
            definitions: self.definitions,
            time_scale,
            combinations: combos,
            input_inverse,
        })
    }

    /// Declares the combination symbols and inverts the linear map from the field inputs.
    #[allow(clippy::type_complexity)]
    fn combinations(
        &mut self,
        combinations: Vec<(String, RatFunc)>,
    ) -> Result<(Vec<(u32, RatFunc)>, Vec<(u32, RatFunc)>), String> {
        if combinations.is_empty() {
            return Ok((Vec::new(), Vec::new()));
        }
        let inputs: Vec<u32> = self
            .parameters
            .iter()
            .map(|p| p.symbol)
            .filter(|&i| self.symbols.get(i).kind == SymbolKind::Input)
            .collect();
        let input_vars: Vec<Var> = inputs.iter().map(|&i| self.symbols.var(i)).collect();
        let mut rows = Vec::new();
        for (name, e) in &combinations {
            let row = linear_in(e, &input_vars).ok_or_else(|| {
                format!(
                    "`{name}` must be a linear combination of the inputs ({}) with parameter \
                     coefficients",
                    inputs
                        .iter()
                        .map(|&i| self.symbols.get(i).name.clone())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })?;
            rows.push(row);
        }
        if rows.len() != inputs.len() {
            return Err(format!(
                "{} combinations for {} inputs: the equations are rewritten in the combinations, \
                 so they must determine every input",
                rows.len(),
                inputs.len()
            ));
        }
        let k = Matrix::from_rows(rows);
        let mut declared = Vec::new();
        for (name, e) in &combinations {
            self.check_name(name)?;
            if self.definitions.iter().any(|(d, _)| d == name) {
                return Err(format!("`{name}` is already a definition"));
            }
            let i = self.symbols.add(name, SymbolKind::Input, Sign::Real);
            declared.push((i, e.clone()));
        }
        // U = K⁻¹u: column j of K⁻¹ solves K x = e_j; Cramer over a common denominator.
        let u: Vec<RatFunc> = declared
            .iter()
            .map(|(i, _)| RatFunc::var(self.symbols.var(*i)))
            .collect();
        let (num, den) = k.solve_common(&u).ok_or_else(|| {
            "the combinations do not determine the inputs: their coefficient matrix is singular"
                .to_string()
        })?;
        let inverse = inputs
            .iter()
            .zip(num)
            .map(|(&i, n)| (i, &RatFunc::from(n) / &RatFunc::from(den.clone())))
            .collect();
        Ok((declared, inverse))
    }
}

/// The parsed parts of a model description, before validation.
#[derive(Clone, Debug, Default)]
pub struct Parts {
    /// Kinematics rows: (coordinate name, expression linear in ν).
    pub rows: Vec<(String, RatFunc)>,
    /// The constraint-matrix block: its row coordinates and entries.
    pub xi: Option<(Vec<String>, Vec<Vec<RatFunc>>)>,
    /// T(q, q̇).
    pub kinetic_energy: RatFunc,
    /// U(q).
    pub potential_energy: Option<RatFunc>,
    /// The normalization factor.
    pub normalization: Option<RatFunc>,
    /// Φ(q, ν).
    pub dissipation: Option<RatFunc>,
    /// Generalized forces: (coordinate name, F_i(q, q̇)).
    pub forces: Vec<(String, RatFunc)>,
    /// The time scale s of τ = s·t.
    pub time_scale: Option<RatFunc>,
    /// Named input combinations: (name, expression linear in the inputs).
    pub combinations: Vec<(String, RatFunc)>,
}

/// Coefficients of an expression that is linear and homogeneous in the given variables.
pub fn linear_in(e: &RatFunc, vars: &[Var]) -> Option<Vec<RatFunc>> {
    if vars.iter().any(|&v| e.denom().contains(v)) {
        return None;
    }
    let mut rest = e.numer().clone();
    let mut out = Vec::new();
    for &v in vars {
        let c = rest.coefficient(v, 1);
        if vars.iter().any(|&w| c.contains(w)) {
            return None;
        }
        let (picked, others) = rest.partition(|mm| mm.exponent(v) != 0);
        if picked.terms().iter().any(|(mm, _)| mm.exponent(v) != 1) {
            return None;
        }
        rest = others;
        out.push(RatFunc::new(c, e.denom().clone()));
    }
    if !rest.is_zero() {
        return None;
    }
    Some(out)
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
