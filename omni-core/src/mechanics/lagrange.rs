//! The test oracle: Lagrange's equations with multipliers,
//!
//! ```text
//! d/dt ∂L/∂q̇ − ∂L/∂q = Σ_j λ_j ω_j,     ω_j(V_α) = 0,
//! ```
//!
//! with the multipliers eliminated by projecting onto the admissible velocities (multiplying
//! by Vᵀ annihilates every reaction Σ λ_j ω_j), then q̇ = V(q)ν and
//! q̈ = V(q)ν̇ + Σ_j ∂V/∂q_j (Vν)_j ν. No bracket is computed: this shares nothing with the
//! Tatarinov derivation but the algebra, so the two agree exactly only if both are right.

use super::derive::on_constraints;
use super::spec::ModelSpec;
use crate::algebra::{Matrix, RatFunc};

/// The mass matrix and right-hand side by the multiplier method, divided by the normalization.
pub fn mass_matrix_and_rhs(spec: &ModelSpec) -> (Matrix, Vec<RatFunc>) {
    let (n, m) = (spec.n(), spec.m());
    let lag = &spec.kinetic_energy - &spec.potential_energy;
    // E_i = d/dt ∂L/∂q̇_i − ∂L/∂q_i in the variables (q, q̇, q̈).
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
            &dt - &lag.diff_symbol(spec.coordinates[i])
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
    let e: Vec<RatFunc> = e.iter().map(on).collect();
    let norm = &spec.normalization;
    // Forces: Φ acts on ν directly; F_i through the admissible velocities.
    let forces = super::derive::generalized_forces(spec, &qdot);
    let g: Vec<RatFunc> = (0..m)
        .map(|a| {
            let mut acc = RatFunc::zero();
            for i in 0..n {
                let v = &spec.map[(i, a)];
                if !v.is_zero() {
                    acc = &acc + &(v * &e[i]);
                }
            }
            &(&acc - &forces[a]) / norm
        })
        .collect();
    let a = Matrix::from_fn(m, m, |a, b| g[a].diff_var(spec.nudot(b)));
    let rhs = g
        .iter()
        .map(|ga| {
            let at_rest = ga
                .subs(&|v| {
                    (0..m)
                        .find(|&b| spec.nudot(b) == v)
                        .map(|_| RatFunc::zero())
                })
                .expect("polynomial substitution");
            spec.rescale_rhs(&-at_rest)
        })
        .collect();
    (a, rhs)
}
