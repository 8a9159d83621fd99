//! The second derivation (Lagrange's equations with multipliers, `mechanics::lagrange`) against
//! Tatarinov's (`mechanics::derive`) on every built-in model, and the evidence that the
//! cross-check is not blind to forces: the two paths compute forces, time scale, input
//! combinations and normalization each with their own code, and a deliberately wrong force in
//! either path (through the test hooks `derive_with_forces`, `mass_matrix_and_rhs_with`) makes
//! them disagree on every forced model.

use crate::common::{oracle_agrees, oracle_agrees_with_integrals};
use omni::core::algebra::RatFunc;
use omni::Equations;
use omni_core::mechanics::derive::{derive_with_forces, generalized_forces, on_constraints};
use omni_core::mechanics::lagrange::{
    coordinate_forces, mass_matrix_and_rhs, mass_matrix_and_rhs_with,
};
use omni_core::mechanics::ModelSpec;

fn models() -> Vec<&'static Equations> {
    omni::models::builtin()
        .iter()
        .map(|b| (b.equations)())
        .collect()
}

fn forced(eq: &Equations) -> bool {
    eq.generalized_forces().iter().any(|q| !q.is_zero())
}

#[test]
fn every_builtin_model_agrees_exactly_between_the_two_methods() {
    let all = models();
    // The built-ins cover each part the two paths compute separately.
    assert!(all.iter().any(|e| !e.spec().dissipation.is_zero()), "Φ");
    assert!(all
        .iter()
        .any(|e| e.spec().forces.iter().any(|f| !f.is_zero())));
    assert!(all.iter().any(|e| !e.spec().time_scale.is_one()), "τ = s·t");
    assert!(
        all.iter().any(|e| !e.spec().combinations.is_empty()),
        "u = KU"
    );
    assert!(all.iter().any(|e| !e.spec().normalization.is_one()), "N");
    for eq in all {
        oracle_agrees(eq);
    }
}

/// Σ_i V_iα Q_i on q̇ = V(q)ν: the multiplier method's forces on the pseudovelocities.
fn projected(spec: &ModelSpec, q: &[RatFunc]) -> Vec<RatFunc> {
    let qdot: Vec<RatFunc> = (0..spec.n()).map(|i| spec.velocity_in_nu(i)).collect();
    (0..spec.m())
        .map(|a| {
            q.iter().enumerate().fold(RatFunc::zero(), |acc, (i, qi)| {
                &acc + &(&spec.map[(i, a)] * &on_constraints(spec, qi, &qdot))
            })
        })
        .collect()
}

#[test]
fn the_two_force_computations_agree_on_the_pseudovelocities() {
    // Tatarinov: Q_α = ∂Φ/∂ν_α + Σ F_i V_iα. Lagrange: Q_i = F_i + ∂Φ(q, W q̇)/∂q̇_i on the
    // coordinates, W a left inverse of V, then projected. Equal on every model.
    for eq in models() {
        let spec = eq.spec();
        assert_eq!(
            projected(spec, &coordinate_forces(spec)),
            eq.generalized_forces(),
            "{}",
            spec.name
        );
    }
}

// Deliberate errors of the kinds a force code can make.

fn tatarinov_dissipation_sign_flipped(spec: &ModelSpec, qdot: &[RatFunc]) -> Vec<RatFunc> {
    let right = generalized_forces(spec, qdot);
    (0..spec.m())
        .map(|a| &right[a] - &(&spec.dissipation.diff_var(spec.nu(a)) * &RatFunc::int(2)))
        .collect()
}

fn tatarinov_coordinate_forces_dropped(spec: &ModelSpec, _qdot: &[RatFunc]) -> Vec<RatFunc> {
    (0..spec.m())
        .map(|a| spec.dissipation.diff_var(spec.nu(a)))
        .collect()
}

fn tatarinov_forces_projected_by_the_wrong_column(
    spec: &ModelSpec,
    qdot: &[RatFunc],
) -> Vec<RatFunc> {
    let right = generalized_forces(spec, qdot);
    let m = spec.m();
    (0..m).map(|a| right[(a + 1) % m].clone()).collect()
}

fn lagrange_forces_sign_flipped(spec: &ModelSpec) -> Vec<RatFunc> {
    coordinate_forces(spec).iter().map(|q| -q).collect()
}

fn lagrange_dissipation_through_the_transpose(spec: &ModelSpec) -> Vec<RatFunc> {
    // Φ(q, Vᵀq̇) for Φ(q, W q̇): right only where VᵀV = E.
    let mut q: Vec<RatFunc> = spec.forces.clone();
    q.resize(spec.n(), RatFunc::zero());
    let nu: Vec<RatFunc> = (0..spec.m())
        .map(|a| {
            (0..spec.n()).fold(RatFunc::zero(), |acc, i| {
                &acc + &(&spec.map[(i, a)] * &RatFunc::var(spec.qdot(i)))
            })
        })
        .collect();
    let phi = spec
        .dissipation
        .subs(&|v| {
            (0..spec.m())
                .find(|&a| spec.nu(a) == v)
                .map(|a| nu[a].clone())
        })
        .expect("polynomial");
    for (i, qi) in q.iter_mut().enumerate() {
        *qi = &*qi + &phi.diff_var(spec.qdot(i));
    }
    q
}

#[test]
fn a_wrong_force_in_either_path_breaks_the_cross_check() {
    let (mut seen, mut transpose_caught) = (0, 0);
    for eq in models().into_iter().filter(|e| forced(e)) {
        seen += 1;
        let spec = eq.spec();
        let name = &spec.name;
        let (a, f) = mass_matrix_and_rhs(spec);
        assert_eq!((&a, f.as_slice()), (eq.mass_matrix(), eq.rhs()), "{name}");
        let has_phi = !spec.dissipation.is_zero();
        let has_f = spec.forces.iter().any(|x| !x.is_zero());
        // Tatarinov with a wrong force, against the multiplier method.
        let mut wrong: Vec<(&str, omni_core::mechanics::derive::PseudovelocityForces)> = vec![(
            "wrong column",
            tatarinov_forces_projected_by_the_wrong_column,
        )];
        if has_phi {
            wrong.push(("Φ with the wrong sign", tatarinov_dissipation_sign_flipped));
        }
        if has_f {
            wrong.push(("F_i dropped", tatarinov_coordinate_forces_dropped));
        }
        for (what, w) in wrong {
            let t = derive_with_forces(spec, w).expect("derives");
            assert_eq!(
                t.mass_matrix(),
                eq.mass_matrix(),
                "{name}: forces leave A alone"
            );
            assert_ne!(t.rhs(), f, "{name}: Tatarinov with {what} still agrees");
        }
        // The multiplier method with a wrong force, against Tatarinov.
        let (_, f) = mass_matrix_and_rhs_with(spec, lagrange_forces_sign_flipped);
        assert_ne!(
            f,
            eq.rhs(),
            "{name}: Lagrange with the forces' sign flipped"
        );
        // Through Vᵀ instead of a left inverse: right exactly when VᵀV = E (the sleighs).
        let (_, f) = mass_matrix_and_rhs_with(spec, lagrange_dissipation_through_the_transpose);
        let v = &spec.map;
        let orthonormal = v.transpose().mul(v) == omni::core::algebra::Matrix::identity(spec.m());
        if has_phi && !orthonormal {
            transpose_caught += 1;
            assert_ne!(f, eq.rhs(), "{name}: Lagrange with Φ through Vᵀ");
        } else {
            assert_eq!(
                f,
                eq.rhs(),
                "{name}: Φ = 0 or VᵀV = E, so Vᵀ is a left inverse"
            );
        }
    }
    assert!(seen >= 4, "forced built-ins: {seen}");
    assert!(transpose_caught >= 1);
}

#[test]
fn the_time_scale_and_the_combinations_are_each_paths_own() {
    // A spec with its time scale or its combinations changed behind the derivation's back:
    // the multiplier method follows the spec, so it differs from the equations derived
    // before, and agrees with a fresh Tatarinov derivation of the changed spec.
    let eq = omni::models::find("omniwheel-controlled")
        .map(|b| (b.equations)())
        .expect("built-in");
    let mut spec = eq.spec().clone();
    spec.time_scale = &spec.time_scale * &RatFunc::int(2);
    let (a, f) = mass_matrix_and_rhs(&spec);
    assert_ne!(f, eq.rhs(), "the time scale enters the right-hand side");
    let fresh = omni_core::mechanics::derive(&spec).expect("derives");
    assert_eq!((a, f), (fresh.mass_matrix().clone(), fresh.rhs().to_vec()));
    // The stored inverse of the combinations is Tatarinov's; the multiplier method inverts K
    // itself, so a corrupted stored inverse shows.
    let mut spec = eq.spec().clone();
    let (u, x) = spec.input_inverse[0].clone();
    spec.input_inverse[0] = (u, &x * &RatFunc::int(2));
    let corrupted = omni_core::mechanics::derive(&spec).expect("derives");
    let (_, f) = mass_matrix_and_rhs(&spec);
    assert_eq!(
        f,
        eq.rhs(),
        "the multiplier method does not read the stored inverse"
    );
    assert_ne!(corrupted.rhs(), f, "Tatarinov's path does");
}

/// Every model the test suite writes beyond the built-ins agrees with the oracle (A, F, ν̇ and
/// the first integrals, `common::oracle_agrees`): the strict all-features sleigh of
/// `expanded.rs`, the strict and shadowed models of `derive.rs`, the degenerate models of
/// `checked.rs`, and the §3 builder variants with and without the time scale and the input
/// combinations.
#[test]
fn every_model_of_the_test_suite_agrees_with_the_oracle() {
    use crate::checked::degenerate::{Diagonal, Geared, Pendular, Sheared};
    use crate::derive::shadowing::{Overridden, Particle};
    use omni::core::algebra::Sign;
    use omni::NonholonomicModel;
    let derived = [
        crate::expanded::StrictSleigh::equations(),
        crate::derive::strict::Strict::equations(),
        Particle::equations(),
        Overridden::equations(),
        Diagonal::equations(),
        Sheared::equations(),
        Pendular::equations(),
        Geared::equations(),
    ];
    for eq in derived {
        oracle_agrees_with_integrals(eq);
    }
    for time_scale in [false, true] {
        for combine in [false, true] {
            for rho in [Sign::Positive, Sign::Real] {
                let eq = crate::section3::controlled(time_scale, combine, rho);
                oracle_agrees_with_integrals(&eq);
            }
        }
    }
}
