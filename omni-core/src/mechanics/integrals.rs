//! Conservation laws found and proved exactly along the equations: the energy integral,
//! linear integrals Σ c_k ∂L*/∂ν_k with constant coefficients, and invariant measures
//! ∏|ν_k|^{a_k} dν of the reduced system.

use super::derive::Equations;
use crate::algebra::{lcm, Matrix, Monomial, Poly, RatFunc, Var};
use std::collections::BTreeMap;

/// What kind of first integral.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum IntegralKind {
    /// The energy (Jacobi) integral.
    Energy,
    /// A linear integral Σ c_k ∂L*/∂ν_k.
    Linear,
}

/// A first integral, with the exact proof that it is conserved.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct FirstIntegral {
    /// Kind.
    pub kind: IntegralKind,
    /// The conserved function of (q, ν).
    pub expr: RatFunc,
    /// For a linear integral, the coefficients c_k of ∂L*/∂ν_k (empty for the energy).
    pub coefficients: Vec<RatFunc>,
    /// Its derivative along the equations, computed exactly: zero.
    pub derivative: RatFunc,
    /// The inputs (and input combinations) the integral depends on: the derivative is taken
    /// with the inputs constant, so the integral holds while these are constant, and not
    /// along a varying control. Empty when it holds whatever the inputs do.
    pub constant_inputs: Vec<crate::algebra::SymbolId>,
}

/// An invariant measure ∏_k |ν_k|^{a_k} dν₁∧…∧dν_m of the reduced system ν̇ = A⁻¹F(ν).
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct InvariantMeasure {
    /// The exponents a_k (a particular solution: free exponents set to zero).
    pub exponents: Vec<RatFunc>,
    /// Dimension of the family of solutions (0: the exponents are unique).
    pub free_directions: usize,
    /// div(ρ f)/ρ, computed exactly: zero.
    pub divergence: RatFunc,
}

/// Splits expressions over a common denominator and collects the numerators by the monomials
/// of the variables selected by `state`; returns the matrix whose columns are the expressions
/// and whose rows are the state monomials, entries free of the state variables.
pub fn coefficient_matrix(exprs: &[RatFunc], state: &dyn Fn(Var) -> bool) -> Matrix {
    let mut den = Poly::one();
    for e in exprs {
        if !e.is_zero() {
            den = lcm(&den, e.denom());
        }
    }
    let mut rows: BTreeMap<Monomial, Vec<Poly>> = BTreeMap::new();
    for (k, e) in exprs.iter().enumerate() {
        if e.is_zero() {
            continue;
        }
        let factor = crate::algebra::div_exact(&den, e.denom()).expect("lcm is a multiple");
        let num = e.numer() * &factor;
        for (m, c) in num.terms() {
            let (s, p) = m.split(state);
            let entry = rows
                .entry(s)
                .or_insert_with(|| vec![Poly::zero(); exprs.len()]);
            entry[k] = &entry[k] + &Poly::term(p, c.clone());
        }
    }
    Matrix::from_rows(
        rows.into_values()
            .map(|r| r.into_iter().map(RatFunc::from).collect())
            .collect(),
    )
}

/// Scales a vector so that its first nonzero entry is 1.
pub fn normalize_vector(v: Vec<RatFunc>) -> Vec<RatFunc> {
    normalize_vector_by(v, &|_| true)
}

/// Scales a vector so that its first nonzero entry that `may_divide` accepts is 1 (the
/// vector as it is when there is none): a linear integral is not divided by an input, which
/// may vanish.
pub fn normalize_vector_by(v: Vec<RatFunc>, may_divide: &dyn Fn(&RatFunc) -> bool) -> Vec<RatFunc> {
    let pivot = v.iter().find(|x| !x.is_zero() && may_divide(x));
    match pivot.and_then(|x| x.recip()) {
        Some(s) => v.iter().map(|x| x * &s).collect(),
        None => v,
    }
}

/// The inputs and input combinations an expression depends on, in the order of the table.
fn inputs_of(spec: &crate::mechanics::ModelSpec, e: &RatFunc) -> Vec<crate::algebra::SymbolId> {
    let input = |i: &crate::algebra::SymbolId| {
        spec.symbols.get(*i).kind == crate::algebra::SymbolKind::Input
    };
    e.symbol_ids().into_iter().filter(input).collect()
}

/// The energy and the linear integrals of a derived model.
pub fn first_integrals(eq: &Equations) -> Vec<FirstIntegral> {
    let spec = &eq.spec;
    let mut out = Vec::new();
    if let Some(de) = eq.time_derivative(&eq.energy).filter(|de| de.is_zero()) {
        out.push(FirstIntegral {
            kind: IntegralKind::Energy,
            expr: eq.energy.clone(),
            coefficients: Vec::new(),
            derivative: de,
            constant_inputs: inputs_of(spec, &eq.energy),
        });
    }
    let m = spec.m();
    let momenta: Vec<RatFunc> = (0..m).map(|a| eq.lagrangian.diff_var(spec.nu(a))).collect();
    // d/dt ∂L*/∂ν_k by Tatarinov's identity, A ν̇ = F: norm·F_k + Σ_i (Vν)_i ∂²L*/∂q_i∂ν_k —
    // polynomial when F is, with no A⁻¹. Each integral found is then proved with the full
    // time derivative along the equations.
    let g: Vec<RatFunc> = momenta
        .iter()
        .zip(&eq.rhs)
        .map(|(p, f)| {
            let mut acc = f * &spec.normalization;
            for i in 0..spec.n() {
                let d = p.diff_symbol(spec.coordinates[i]);
                if !d.is_zero() {
                    acc = &acc + &(&d * &spec.velocity_in_nu(i));
                }
            }
            acc
        })
        .collect();
    let state = |v: Var| !spec.is_parameter_var(v);
    let mat = coefficient_matrix(&g, &state);
    let basis = if mat.nrows() == 0 {
        (0..m)
            .map(|k| {
                (0..m)
                    .map(|j| {
                        if j == k {
                            RatFunc::one()
                        } else {
                            RatFunc::zero()
                        }
                    })
                    .collect()
            })
            .collect()
    } else {
        mat.null_space()
    };
    let free_of_inputs = |x: &RatFunc| inputs_of(spec, x).is_empty();
    for c in basis {
        let c = normalize_vector_by(c, &free_of_inputs);
        let mut expr = RatFunc::zero();
        for (ck, pk) in c.iter().zip(&momenta) {
            if !ck.is_zero() {
                expr = &expr + &(ck * pk);
            }
        }
        if expr.is_zero() {
            continue;
        }
        // ∇_ν Σ c_k ∂L*/∂ν_k = A_raw c = A·(norm·c): the witness of the proof without A⁻¹.
        let witness: Vec<RatFunc> = c.iter().map(|ck| ck * &spec.normalization).collect();
        let d = eq
            .time_derivative_along(&expr, &witness)
            .or_else(|| eq.time_derivative(&expr));
        if let Some(d) = d.filter(|d| d.is_zero()) {
            out.push(FirstIntegral {
                kind: IntegralKind::Linear,
                constant_inputs: inputs_of(spec, &expr),
                expr,
                coefficients: c,
                derivative: d,
            });
        }
    }
    out
}

/// Solves div(ρ f) = 0 for ρ = ∏|ν_k|^{a_k}, f = A⁻¹F, when the reduced system is closed in ν
/// (A and F free of the coordinates). `None` when it is not closed or has no such measure.
pub fn invariant_measure(eq: &Equations) -> Option<InvariantMeasure> {
    let spec = &eq.spec;
    let m = spec.m();
    let on_q = |e: &RatFunc| e.contains_where(|v| spec.is_coordinate_var(v));
    if eq.acceleration.as_ref().ok()?.iter().any(on_q) {
        return None;
    }
    // With ν̇_k = N_k/D (D free of ν), div(ρf)/ρ = 0 times D·∏ν is the polynomial identity
    // Σ_k a_k N_k ∏_{j≠k} ν_j + (Σ_k ∂N_k/∂ν_k) ∏_j ν_j = 0, linear in the exponents a.
    let (nums, den) = eq.acceleration_common.as_ref()?;
    if den.contains_where(|v| spec.is_pseudovelocity_var(v)) {
        return None;
    }
    let nu: Vec<Poly> = (0..m).map(|k| Poly::var(spec.nu(k))).collect();
    let prod_except = |skip: Option<usize>| {
        let mut p = Poly::one();
        for (j, v) in nu.iter().enumerate() {
            if Some(j) != skip {
                p = &p * v;
            }
        }
        p
    };
    let mut divergence = Poly::zero();
    for k in 0..m {
        divergence = &divergence + &nums[k].diff_var(spec.nu(k));
    }
    let mut cols: Vec<RatFunc> = (0..m)
        .map(|k| RatFunc::from(&nums[k] * &prod_except(Some(k))))
        .collect();
    cols.push(RatFunc::from(&divergence * &prod_except(None)));
    let state = |v: Var| !spec.is_parameter_var(v);
    let mat = coefficient_matrix(&cols, &state);
    let basis = mat.null_space();
    let particular = basis.iter().find(|v| !v[m].is_zero())?;
    let scale = particular[m].recip()?;
    let exponents: Vec<RatFunc> = particular[..m].iter().map(|x| x * &scale).collect();
    let free_directions = basis.len() - 1;
    // div(ρf)/ρ = div f + Σ_k a_k f_k/ν_k = (Σ_k a_k C_k + C_m) / (D ∏ν), evaluated exactly.
    let mut scaled = cols[m].clone();
    for k in 0..m {
        if !exponents[k].is_zero() {
            scaled = &scaled + &(&exponents[k] * &cols[k]);
        }
    }
    let check = &scaled / &RatFunc::from(den * &prod_except(None));
    Some(InvariantMeasure {
        exponents,
        free_directions,
        divergence: check,
    })
}
