//! The test oracle: Lagrange's equations with multipliers,
//!
//! ```text
//! d/dt ∂L/∂q̇ − ∂L/∂q = Q + Σ_j λ_j ω_j,     ω_j(V_α) = 0,
//! ```
//!
//! with the multipliers eliminated by projecting onto the admissible velocities (multiplying
//! by Vᵀ annihilates every reaction Σ λ_j ω_j), then q̇ = V(q)ν and
//! q̈ = V(q)ν̇ + Σ_j ∂V/∂q_j (Vν)_j ν. No bracket is computed.
//!
//! Everything that turns the spec's raw parts into the equations is this module's own code, so
//! that the two derivations agree exactly only if both are right:
//!
//! - **forces** are written on the coordinates, Q_i(q, q̇) = F_i(q, q̇) + ∂Φ̂/∂q̇_i, with the
//!   Rayleigh function Φ(q, ν) carried to the velocities by a left inverse of the map,
//!   Φ̂(q, q̇) = Φ(q, W(q)q̇), W = V_S⁻¹ on m independent rows S of V (WV = E, so the
//!   projection Σ_i V_iα ∂Φ̂/∂q̇_i is ∂Φ/∂ν_α by the chain rule, not by definition) and
//!   projected with the inertial terms, before the constraints are substituted;
//! - the **time scale** τ = s·t is applied to the coordinates, q̇ ↦ s·q′, q̈ ↦ s²·q″ in the
//!   equations of each coordinate (Tatarinov's path rescales the pseudovelocities of its
//!   right-hand side instead);
//! - the **input combinations** u = KU are inverted here from K (read off the declared
//!   combinations), not taken from the spec's stored inverse;
//! - the **normalization** N and s² divide each coordinate's equation before the projection.

use super::derive::on_constraints;
use super::spec::{linear_in, ModelSpec};
use crate::algebra::{Matrix, RatFunc, Role, SymbolKind, Var};

/// Forces on the coordinates Q_i(q, q̇), in physical time and the field inputs.
pub type CoordinateForces = fn(&ModelSpec) -> Vec<RatFunc>;

/// The mass matrix and right-hand side by the multiplier method, divided by the normalization,
/// in the declared time scale and input combinations.
///
/// # Panics
///
/// On a spec that breaks the invariants the front end establishes: a map without m
/// independent rows while Φ ≠ 0, or input combinations that are not an invertible linear map
/// of the field inputs.
pub fn mass_matrix_and_rhs(spec: &ModelSpec) -> (Matrix, Vec<RatFunc>) {
    mass_matrix_and_rhs_with(spec, coordinate_forces)
}

/// [`mass_matrix_and_rhs`] with the forces on the coordinates computed by `forces`: the hook
/// by which a test shows that the cross-check sees a wrong force.
///
/// # Panics
///
/// As [`mass_matrix_and_rhs`].
pub fn mass_matrix_and_rhs_with(
    spec: &ModelSpec,
    forces: CoordinateForces,
) -> (Matrix, Vec<RatFunc>) {
    let (n, m) = (spec.n(), spec.m());
    let lag = &spec.kinetic_energy - &spec.potential_energy;
    let q_forces = forces(spec);
    // E_i − Q_i in the variables (q, q̇, q̈) of physical time.
    let e: Vec<RatFunc> = (0..n)
        .map(|i| {
            let pi = lag.diff_var(spec.qdot(i));
            let mut dt = RatFunc::zero();
            for j in 0..n {
                let a = pi.diff_symbol(spec.coordinates[j]);
                if !a.is_zero() {
                    dt = &dt + &(&a * &RatFunc::var(spec.qdot(j)));
                }
                let b = pi.diff_var(spec.qdot(j));
                if !b.is_zero() {
                    dt = &dt + &(&b * &RatFunc::var(spec.qddot(j)));
                }
            }
            &(&dt - &lag.diff_symbol(spec.coordinates[i])) - &q_forces[i]
        })
        .collect();
    // τ = s·t: q̇ = s·q′ and q̈ = s²·q″ (the same symbols now mean d/dτ), the field inputs in
    // the combinations, and each equation divided by N·s².
    let s = &spec.time_scale;
    let inputs = field_inputs_in_combinations(spec);
    let divisor = &spec.normalization * &(s * s);
    let e: Vec<RatFunc> = e
        .iter()
        .map(|x| {
            let scaled = x
                .subs(&|v| {
                    if let Some(j) = (0..n).find(|&j| spec.qdot(j) == v) {
                        return Some(s * &RatFunc::var(spec.qdot(j)));
                    }
                    if let Some(j) = (0..n).find(|&j| spec.qddot(j) == v) {
                        return Some(&(s * s) * &RatFunc::var(spec.qddot(j)));
                    }
                    if matches!(v.role(), Role::Real | Role::NonZero) {
                        return inputs
                            .iter()
                            .find(|(w, _)| w.same_symbol(v))
                            .map(|(_, x)| x.clone());
                    }
                    None
                })
                .expect("substituting polynomials cannot divide by zero");
            &scaled / &divisor
        })
        .collect();
    // Projected onto the admissible velocities, then on the constraints.
    let g: Vec<RatFunc> = (0..m)
        .map(|a| {
            let mut acc = RatFunc::zero();
            for (i, ei) in e.iter().enumerate() {
                let v = &spec.map[(i, a)];
                if !v.is_zero() && !ei.is_zero() {
                    acc = &acc + &(v * ei);
                }
            }
            acc
        })
        .collect();
    let qdot: Vec<RatFunc> = (0..n).map(|i| spec.velocity_in_nu(i)).collect();
    let qddot: Vec<RatFunc> = (0..n)
        .map(|i| {
            let mut acc = RatFunc::zero();
            for a in 0..m {
                let v = &spec.map[(i, a)];
                if v.is_zero() {
                    continue;
                }
                acc = &acc + &(v * &RatFunc::var(spec.nudot(a)));
                for j in 0..n {
                    let d = v.diff_symbol(spec.coordinates[j]);
                    if !d.is_zero() && !qdot[j].is_zero() {
                        acc = &acc + &(&(&d * &qdot[j]) * &RatFunc::var(spec.nu(a)));
                    }
                }
            }
            acc
        })
        .collect();
    let on = |x: &RatFunc| {
        let x = on_constraints(spec, x, &qdot);
        x.subs(&|v| {
            (0..n)
                .find(|&i| spec.qddot(i) == v)
                .map(|i| qddot[i].clone())
        })
        .expect("polynomial substitution")
    };
    let g: Vec<RatFunc> = g.iter().map(on).collect();
    let a = Matrix::from_fn(m, m, |a, b| g[a].diff_var(spec.nudot(b)));
    let rhs = g
        .iter()
        .map(|ga| {
            -&ga.subs(&|v| {
                (0..m)
                    .find(|&b| spec.nudot(b) == v)
                    .map(|_| RatFunc::zero())
            })
            .expect("polynomial substitution")
        })
        .collect();
    (a, rhs)
}

/// Q_i(q, q̇) = F_i(q, q̇) + ∂/∂q̇_i Φ(q, W(q)q̇), W a left inverse of the map: the forces of
/// the spec on its coordinates, in physical time.
///
/// # Panics
///
/// When Φ ≠ 0 and no m rows of the map are independent (the map then has rank < m, which
/// the front end refuses).
pub fn coordinate_forces(spec: &ModelSpec) -> Vec<RatFunc> {
    let n = spec.n();
    let mut q: Vec<RatFunc> = (0..n)
        .map(|i| spec.forces.get(i).cloned().unwrap_or_else(RatFunc::zero))
        .collect();
    if spec.dissipation.is_zero() {
        return q;
    }
    let (rows, w) = left_inverse(spec).expect("the map has m independent rows");
    // ν = W q̇_S.
    let nu_of_qdot: Vec<RatFunc> = (0..spec.m())
        .map(|a| {
            let mut acc = RatFunc::zero();
            for (k, &i) in rows.iter().enumerate() {
                let c = &w[(a, k)];
                if !c.is_zero() {
                    acc = &acc + &(c * &RatFunc::var(spec.qdot(i)));
                }
            }
            acc
        })
        .collect();
    let phi = spec
        .dissipation
        .subs(&|v| {
            (0..spec.m())
                .find(|&a| spec.nu(a) == v)
                .map(|a| nu_of_qdot[a].clone())
        })
        .expect("substituting polynomials cannot divide by zero");
    for (i, qi) in q.iter_mut().enumerate() {
        let d = phi.diff_var(spec.qdot(i));
        if !d.is_zero() {
            *qi = &*qi + &d;
        }
    }
    q
}

/// The first m rows S of the map (in order) that are independent, and V_S⁻¹.
fn left_inverse(spec: &ModelSpec) -> Option<(Vec<usize>, Matrix)> {
    let (n, m) = (spec.n(), spec.m());
    let mut rows: Vec<usize> = Vec::with_capacity(m);
    // Greedy: keep a row when it raises the rank of the rows kept (the Gram determinant of
    // the kept rows is nonzero exactly when they are independent).
    for i in 0..n {
        let mut trial = rows.clone();
        trial.push(i);
        let k = trial.len();
        let gram = Matrix::from_fn(k, k, |r, c| {
            let mut acc = RatFunc::zero();
            for a in 0..m {
                acc = &acc + &(&spec.map[(trial[r], a)] * &spec.map[(trial[c], a)]);
            }
            acc
        });
        if !gram.determinant().is_zero() {
            rows = trial;
            if rows.len() == m {
                break;
            }
        }
    }
    if rows.len() < m {
        return None;
    }
    let vs = Matrix::from_fn(m, m, |r, c| spec.map[(rows[r], c)].clone());
    vs.inverse().map(|w| (rows, w))
}

/// Each field input U_i as a function of the declared combinations, U = K⁻¹u, with K read
/// off the combinations' expressions (empty without combinations).
fn field_inputs_in_combinations(spec: &ModelSpec) -> Vec<(Var, RatFunc)> {
    if spec.combinations.is_empty() {
        return Vec::new();
    }
    let fields: Vec<Var> = spec
        .symbols
        .iter()
        .filter(|(i, s)| {
            s.kind == SymbolKind::Input && !spec.combinations.iter().any(|(c, _)| c == i)
        })
        .map(|(i, _)| spec.symbols.var(i))
        .collect();
    let k: Vec<Vec<RatFunc>> = spec
        .combinations
        .iter()
        .map(|(_, e)| linear_in(e, &fields).expect("a combination is linear in the inputs"))
        .collect();
    let u: Vec<RatFunc> = spec
        .combinations
        .iter()
        .map(|(c, _)| RatFunc::var(spec.symbols.var(*c)))
        .collect();
    let solved = Matrix::from_rows(k)
        .solve(&u)
        .expect("the combinations are an invertible map of the inputs");
    fields.into_iter().zip(solved).collect()
}
