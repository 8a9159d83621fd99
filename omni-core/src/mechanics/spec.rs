//! The model specification: what a user declares about a nonholonomic system, as the front end
//! ([`crate::front`]) validated and lowered it.

use crate::algebra::{Matrix, RatFunc, SymbolId, SymbolKind, Symbols, Var};

/// A parameter of the model: a symbol and the struct field that holds its value.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Parameter {
    /// The symbol.
    pub symbol: SymbolId,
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
    pub coordinates: Vec<SymbolId>,
    /// Pseudovelocities ν_α.
    pub pseudovelocities: Vec<SymbolId>,
    /// Velocities q̇_i (symbols `dot(q)`), parallel to `coordinates`.
    pub velocities: Vec<SymbolId>,
    /// Accelerations q̈_i (`ddot(q)`), parallel to `coordinates`.
    pub accelerations: Vec<SymbolId>,
    /// Formal momenta p_i (`p_q`), parallel to `coordinates`.
    pub momenta: Vec<SymbolId>,
    /// Pseudoaccelerations ν̇_α (`dot(nu)`), parallel to `pseudovelocities`.
    pub pseudo_accelerations: Vec<SymbolId>,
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
    pub combinations: Vec<(SymbolId, RatFunc)>,
    /// The field inputs in terms of the combinations, U_i = Σ (K⁻¹)_ij u_j (input symbol,
    /// expression), when combinations are declared.
    pub input_inverse: Vec<(SymbolId, RatFunc)>,
}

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
    /// of one, or an algebraic constant). `false` for a variable of no symbol of the model's
    /// table.
    pub fn is_parameter_var(&self, v: Var) -> bool {
        match v.role() {
            crate::algebra::Role::Sqrt => true,
            // A symbol of another table (a point's new unknown) is not one of the model's.
            _ => self
                .symbols
                .of_var(v)
                .is_some_and(|s| matches!(s.kind, SymbolKind::Parameter | SymbolKind::Input)),
        }
    }
    /// Whether a variable is a named input combination.
    pub fn is_combination_var(&self, v: Var) -> bool {
        self.combinations
            .iter()
            .any(|(i, _)| Some(*i) == v.symbol())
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
            if v.role() == crate::algebra::Role::Sqrt {
                return None;
            }
            if let Some((_, x)) = self
                .input_inverse
                .iter()
                .find(|(i, _)| Some(*i) == v.symbol())
            {
                if v.role() == crate::algebra::Role::Real
                    || v.role() == crate::algebra::Role::NonZero
                {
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
        v.role() != crate::algebra::Role::Sqrt
            && self.symbols.get_var(v).kind == SymbolKind::Coordinate
    }
    /// Whether a variable is a pseudovelocity.
    pub fn is_pseudovelocity_var(&self, v: Var) -> bool {
        v.role() != crate::algebra::Role::Sqrt
            && self.symbols.get_var(v).kind == SymbolKind::Pseudovelocity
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

/// A quantity of a spec that holds a symbol its place does not allow (a velocity in U, a
/// coordinate in the time scale): [`ModelSpec::scope_violation`].
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct ScopeViolation {
    /// Where the symbol is.
    pub place: crate::front::ExprPlace,
    /// The symbol's name (`dot(x)`).
    pub symbol: String,
    /// What kind of symbol it is, as the messages say it ("a velocity").
    pub kind: &'static str,
}

impl std::fmt::Display for ScopeViolation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "`{}` is {} and cannot appear in {}",
            self.symbol,
            self.kind,
            self.place.describe()
        )
    }
}

impl ModelSpec {
    /// The first symbol of a quantity that its place does not allow, by the rules of the
    /// description language ([`crate::front::ExprPlace`]), checked on the spec itself: the
    /// front end refuses such a symbol where it is written or used, and this is the same rule
    /// for a spec built any other way (by hand, read back from its embedded text).
    /// `derive` refuses a spec with one.
    pub fn scope_violation(&self) -> Option<ScopeViolation> {
        use crate::front::ExprPlace as P;
        let map = (0..self.n()).flat_map(|i| (0..self.m()).map(move |a| (i, a)));
        let mut quantities: Vec<(P, &RatFunc)> = map
            .map(|(i, a)| (P::ConstraintMatrix, &self.map[(i, a)]))
            .collect();
        quantities.extend([
            (P::KineticEnergy, &self.kinetic_energy),
            (P::PotentialEnergy, &self.potential_energy),
            (P::Dissipation, &self.dissipation),
            (P::Normalization, &self.normalization),
            (P::TimeScale, &self.time_scale),
        ]);
        quantities.extend(self.forces.iter().map(|f| (P::Forces, f)));
        quantities.extend(self.combinations.iter().map(|(_, e)| (P::Combination, e)));
        quantities.into_iter().find_map(|(place, e)| {
            let s = e
                .symbol_ids()
                .into_iter()
                .map(|i| self.symbols.get(i))
                .find(|s| !place.allows(s.kind))?;
            Some(ScopeViolation {
                place,
                symbol: s.name.clone(),
                kind: crate::front::kind_name(s.kind),
            })
        })
    }
}

/// The function names of the expression language, which cannot name a symbol.
pub const RESERVED_NAMES: [&str; 6] = ["sin", "cos", "tan", "sqrt", "dot", "ddot"];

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
