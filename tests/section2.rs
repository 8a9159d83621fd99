//! §2 of the paper, the forces part: the omniwheel vehicle with viscous friction. Eq. (4) is
//! compared with the derivation as printed; the energy balance is exact.

use crate::common::{formula, snapshot};
use omni::core::algebra::{Format, RatFunc};
use omni::models::{OmniVehicle, OmniVehicleFriction};
use omni::{Equations, NonholonomicModel};
use omni_core::mechanics::{lagrange, IntegralKind};

fn eq() -> &'static Equations {
    OmniVehicleFriction::equations()
}

fn f(text: &str) -> RatFunc {
    formula(&eq().spec.symbols, text)
}

#[test]
fn equation_4_as_printed() {
    // A₁ν̇₁ − κA₃ν̇₃ = Λ⁻¹ν₂ν₃ − c(ν₁ + ΔΛ⁻¹ν₃), A₂ν̇₂ = −Λ⁻¹ν₁ν₃,
    // −κA₃ν̇₁ + A₃ν̇₃ = −cΔΛ⁻¹(ν₁ + ΔΛ⁻¹ν₃); A is the free vehicle's.
    let e = eq();
    let printed = [
        "nu2*nu3/Lambda - c*(nu1 + Delta/Lambda*nu3)",
        "-nu1*nu3/Lambda",
        "-c*Delta/Lambda*(nu1 + Delta/Lambda*nu3)",
    ];
    let got: Vec<RatFunc> = printed.iter().map(|t| f(t)).collect();
    assert_eq!(e.rhs, got);
    crate::common::same_mass_matrix(e, OmniVehicle::equations());
    snapshot!("section2-rhs", crate::common::part(e, "rhs"));
}

#[test]
fn energy_balance_is_the_power_of_the_friction() {
    // dh/dt = Σ ν_α Q_α = 2Φ: the energy is no longer an integral.
    let e = eq();
    assert!(!e
        .first_integrals
        .iter()
        .any(|i| i.kind == IntegralKind::Energy));
    let mut power = RatFunc::zero();
    for (a, q) in e.generalized_forces.iter().enumerate() {
        power = &power + &(&RatFunc::var(e.spec.nu(a)) * q);
    }
    assert_eq!(e.time_derivative(&e.energy), power);
    assert_eq!(power, &e.spec.dissipation * &RatFunc::int(2));
}

#[test]
fn friction_free_limit_is_the_free_vehicle() {
    let e = eq();
    let c = e.spec.symbols.var_named("c").expect("c");
    let at_zero: Vec<RatFunc> = e
        .rhs
        .iter()
        .map(|x| {
            x.subs(&|v| (v == c).then(RatFunc::zero))
                .expect("polynomial")
        })
        .collect();
    assert_eq!(
        at_zero,
        vec![f("nu2*nu3/Lambda"), f("-nu1*nu3/Lambda"), RatFunc::zero()]
    );
}

#[test]
fn tatarinov_and_lagrange_agree_with_forces() {
    let (a, rhs) = lagrange::mass_matrix_and_rhs(&eq().spec);
    assert_eq!(a, eq().mass_matrix);
    assert_eq!(rhs, eq().rhs);
}

#[test]
fn generated_code_includes_the_friction() {
    let v = OmniVehicleFriction {
        lambda: 0.1,
        big_lambda: 1.2,
        rho: 0.5,
        sigma: 0.8,
        delta: 0.7,
        c: 2.5,
        mass: 1.5,
        radius: 0.25,
    };
    crate::numeric::check_generated(&v, 11, 64);
}

#[test]
fn linearization_at_rectilinear_motion() {
    // ν₁ = 0, ν₂ = v, ν₃ = 0 is steady for every c; B and the characteristic polynomial.
    use omni::core::analysis::linearize;
    let e = eq();
    let lin = linearize(e, "nu1 = 0, nu2 = v, nu3 = 0").expect("steady");
    let s = &lin.symbols;
    let g = |t: &str| formula(s, t);
    // Derived B₁₃ = Λ⁻¹v − cΔΛ⁻¹; the paper prints v − cΔΛ⁻¹ (without Λ⁻¹ on v).
    assert_eq!(
        lin.jacobian,
        omni::core::algebra::Matrix::from_rows(vec![
            vec![g("-c"), g("0"), g("v/Lambda - c*Delta/Lambda")],
            vec![g("0"), g("0"), g("0")],
            vec![g("-c*Delta/Lambda"), g("0"), g("-c*Delta^2/Lambda^2")],
        ])
    );
    assert_ne!(lin.jacobian[(0, 2)], g("v - c*Delta/Lambda"));
    // One zero root always (ν₂ is free); det(μA − B) = A₂·μ·(quadratic), A₂ = 1 + 2λ² > 0.
    assert_eq!(lin.zero_roots, 1);
    assert_eq!(lin.kernel_dimension, 1);
    assert_eq!(
        RatFunc::from(lin.positive_factor.clone()),
        g("1 + 2*lambda^2")
    );
    // The printed cubic's quadratic, μ²[A₁A₃ − κ²A₃²] + μ[c(Δ²Λ⁻²A₁ + A₃ + 2ΔΛ⁻¹κA₃) − κA₃v]
    // + cΔΛ⁻¹v, with v as printed and with v replaced by Λ⁻¹v (the derived B₁₃).
    let (a1, a3, ka3) = (
        "(1 + lambda^2)",
        "(1 + (2*sigma^2 + rho^2)*lambda^2)",
        "(rho*lambda^2)",
    );
    let quadratic = |v: &str| {
        g(&format!(
            "({a1}*{a3} - {ka3}^2)*mu^2 + (c*(Delta^2/Lambda^2*{a1} + {a3} + 2*Delta/Lambda*{ka3})              - {ka3}*{v})*mu + c*Delta/Lambda*{v}"
        ))
    };
    assert_ne!(RatFunc::from(lin.reduced.clone()), quadratic("v"));
    assert_eq!(RatFunc::from(lin.reduced.clone()), quadratic("(v/Lambda)"));
    // Conditions (5): v < c(Δ²Λ⁻²A₁ + A₃ + 2ΔΛ⁻¹κA₃)/(κA₃) and cΔΛ⁻¹v > 0. Derived (Liénard–
    // Chipart, positive factors removed): the μ coefficient > 0, with Λ⁻¹v for v, and v > 0.
    let mu_coefficient = g(&format!(
        "c*(Delta^2/Lambda^2*{a1} + {a3} + 2*Delta/Lambda*{ka3}) - {ka3}*v/Lambda"
    ));
    let up_to_positive = |e: &RatFunc| omni::core::analysis::without_positive_factors(e, s);
    assert_eq!(
        lin.conditions,
        vec![g("v"), up_to_positive(&mu_coefficient)]
    );
    assert!(!lin.violated);
    let text = omni::report::text_linearization(e, &lin, Format::Unicode, None);
    snapshot!("section2-linearization", text);
}

#[test]
fn linearizing_off_a_steady_motion_is_an_error() {
    use omni::core::analysis::{linearize, AnalysisError};
    match linearize(eq(), "nu1 = 1, nu2 = 0, nu3 = 1") {
        Err(AnalysisError::NotSteady { residual }) => assert_eq!(residual.len(), 3),
        other => panic!("expected NotSteady, got {other:?}"),
    }
    assert!(matches!(
        linearize(eq(), "nu1 = 0"),
        Err(AnalysisError::Point(_))
    ));
}

#[test]
fn large_friction_gives_the_sleigh_condition() {
    // "As c → ∞, the stability conditions (5) become the above stability condition v > 0 for
    // the Chaplygin sleigh": the leading coefficients in c of the derived conditions, with the
    // quadratic form Δ²Λ⁻²A₁ + 2ΔΛ⁻¹κA₃ + A₃ of the positive-definite A proved positive.
    use omni::core::analysis::{conditions_at_infinity, linearize};
    let lin = linearize(eq(), "nu1 = 0, nu2 = v, nu3 = 0").expect("steady");
    let s = &lin.symbols;
    let c = s.var_named("c").expect("c");
    assert_eq!(
        conditions_at_infinity(&lin.conditions, c, s),
        vec![formula(s, "v")]
    );
    // The sleigh itself (the fixture model, blade at the origin of its frame): v > 0.
    let sleigh = crate::sleigh_fixture::Sleigh::equations();
    let sl = linearize(sleigh, "v = v, omega = 0").expect("steady");
    assert_eq!(sl.conditions, vec![formula(&sl.symbols, "v")]);
}

#[test]
fn free_vehicle_has_two_zero_roots_and_the_printed_condition() {
    // c = 0: two zero eigenvalues (the manifold ν₃ = 0 of equilibria), and the stability
    // condition −κA₃v > 0 (derived with Λ⁻¹v, equivalent since Λ > 0; κA₃ = ρλ²).
    use omni::core::analysis::linearize;
    let lin = linearize(OmniVehicle::equations(), "nu1 = 0, nu2 = v, nu3 = 0").expect("steady");
    assert_eq!(lin.zero_roots, 2);
    assert_eq!(lin.kernel_dimension, 2);
    assert_eq!(lin.conditions, vec![formula(&lin.symbols, "-rho*v")]);
}
