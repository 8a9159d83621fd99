//! §2 of the paper, the forces part: the omniwheel vehicle with viscous friction. The printed
//! formulas are claims of `claims/omniwheel-paper.claims`, decided by the verifier's library
//! and their verdicts asserted; the derived forms behind them (B, the quadratic, the
//! conditions written out by hand), the energy balance and the limits are checked directly.

use crate::common::{claim, claim_differs, formula, snapshot};
use omni::core::algebra::{Format, RatFunc};
use omni::models::{OmniVehicle, OmniVehicleFriction};
use omni::verify::Verdict::Agrees;
use omni::{Equations, NonholonomicModel};
use omni_core::algebra::sign::provably_positive;
use omni_core::mechanics::{lagrange, IntegralKind};

fn eq() -> &'static Equations {
    OmniVehicleFriction::equations()
}

fn f(text: &str) -> RatFunc {
    formula(&eq().spec().symbols, text)
}

#[test]
fn equation_4_as_printed() {
    // A₁ν̇₁ − κA₃ν̇₃ = Λ⁻¹ν₂ν₃ − c(ν₁ + ΔΛ⁻¹ν₃), A₂ν̇₂ = −Λ⁻¹ν₁ν₃,
    // −κA₃ν̇₁ + A₃ν̇₃ = −cΔΛ⁻¹(ν₁ + ΔΛ⁻¹ν₃); A is the free vehicle's.
    claim("S2.eq4", Agrees);
    claim("S2.eq4-A", Agrees);
    let e = eq();
    crate::common::same_mass_matrix(e, OmniVehicle::equations());
    snapshot!("section2-rhs", crate::common::part(e, "rhs"));
}

#[test]
fn energy_balance_is_the_power_of_the_friction() {
    // dh/dt = Σ ν_α Q_α = 2Φ: the energy is no longer an integral.
    let e = eq();
    assert!(!e
        .first_integrals()
        .iter()
        .any(|i| i.kind == IntegralKind::Energy));
    let mut power = RatFunc::zero();
    for (a, q) in e.generalized_forces().iter().enumerate() {
        power = &power + &(&RatFunc::var(e.spec().nu(a)) * q);
    }
    assert_eq!(
        e.time_derivative(e.energy()).expect("a time derivative"),
        power
    );
    assert_eq!(power, &e.spec().dissipation * &RatFunc::int(2));
}

#[test]
fn friction_free_limit_is_the_free_vehicle() {
    let e = eq();
    let c = e.spec().symbols.var_named("c").expect("c");
    let at_zero: Vec<RatFunc> = e
        .rhs()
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
    let (a, rhs) = lagrange::mass_matrix_and_rhs(eq().spec());
    assert_eq!(&a, eq().mass_matrix());
    assert_eq!(rhs, eq().rhs());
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
    // ν₁ = 0, ν₂ = v, ν₃ = 0 is steady for every c; B, the cubic and the conditions (5) as
    // printed, by the verifier: each needs Λ⁻¹v for v.
    claim("S2.steady", Agrees);
    claim_differs("S2.B", "Lambda^(-1)");
    claim_differs("S2.cubic", "`v` read as `v*Lambda^(-1)`");
    claim_differs("S2.eq5", "Lambda");
    claim("S2.small-friction", Agrees);
    use omni::core::analysis::linearize;
    let e = eq();
    let lin = linearize(e, "nu1 = 0, nu2 = v, nu3 = 0").expect("steady");
    let s = &lin.symbols;
    let g = |t: &str| formula(s, t);
    // The derived forms themselves. B₁₃ = Λ⁻¹v − cΔΛ⁻¹.
    assert_eq!(
        lin.jacobian,
        omni::core::algebra::Matrix::from_rows(vec![
            vec![g("-c"), g("0"), g("v/Lambda - c*Delta/Lambda")],
            vec![g("0"), g("0"), g("0")],
            vec![g("-c*Delta/Lambda"), g("0"), g("-c*Delta^2/Lambda^2")],
        ])
    );
    // One zero root always (ν₂ is free); det(μA − B) = A₂·μ·(quadratic), A₂ = 1 + 2λ² > 0.
    assert_eq!(lin.zero_roots, 1);
    assert_eq!(lin.kernel_dimension, 1);
    assert_eq!(
        RatFunc::from(lin.positive_factor.clone()),
        g("1 + 2*lambda^2")
    );
    // The quadratic is the printed one with Λ⁻¹v for v.
    let (a1, a3, ka3) = (
        "(1 + lambda^2)",
        "(1 + (2*sigma^2 + rho^2)*lambda^2)",
        "(rho*lambda^2)",
    );
    assert_eq!(
        RatFunc::from(lin.reduced.clone()),
        g(&format!(
            "({a1}*{a3} - {ka3}^2)*mu^2 + (c*(Delta^2/Lambda^2*{a1} + {a3} + 2*Delta/Lambda*{ka3}) \
             - {ka3}*v/Lambda)*mu + c*Delta/Lambda*(v/Lambda)"
        ))
    );
    // Its leading coefficient A₁A₃ − κ²A₃² is the (1, 3) principal minor of A, proved > 0 by
    // the sign machinery (S2.leading-positive, and directly).
    let k = claim("S2.leading-positive", Agrees);
    assert!(k.evidence.starts_with("proved > 0"), "{}", k.evidence);
    let minor = formula(&e.spec().symbols, &format!("{a1}*{a3} - {ka3}^2"));
    let m = e.mass_matrix();
    assert_eq!(
        minor,
        &(&m[(0, 0)] * &m[(2, 2)]) - &(&m[(0, 2)] * &m[(2, 0)])
    );
    assert!(provably_positive(&minor, &e.spec().symbols));
    assert!(provably_positive(&g(&format!("{a1}*{a3} - {ka3}^2")), s));
    // The conditions, written out here (not through the library's removal of positive
    // factors): v > 0 and Λ² times the μ coefficient, c(Δ²A₁ + Λ²A₃ + 2ΔΛκA₃) − ΛκA₃v > 0.
    assert_eq!(
        lin.conditions,
        vec![
            g("v"),
            g(&format!(
                "c*(Delta^2*{a1} + Lambda^2*{a3} + 2*Delta*Lambda*{ka3}) - Lambda*{ka3}*v"
            ))
        ]
    );
    assert!(!lin.violated);
    // The printed (5), v < c(Δ²Λ⁻²A₁ + A₃ + 2ΔΛ⁻¹κA₃)/(κA₃) and cΔΛ⁻¹v > 0, differ: the first
    // is no derived condition times a factor free of the state and the inputs.
    let printed = g(&format!(
        "c*(Delta^2/Lambda^2*{a1} + {a3} + 2*Delta/Lambda*{ka3})/{ka3} - v"
    ));
    let v = s.var_named("v").expect("v");
    for d in &lin.conditions {
        let ratio = &printed / d;
        assert!(
            ratio.diff_var(v) != RatFunc::zero(),
            "the printed first condition is a multiple of a derived one"
        );
    }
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
    claim("S2.c-infinity", Agrees);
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
    claim("S2.c0", Agrees);
    claim("S2.c0-zero-roots", Agrees);
    use omni::core::analysis::linearize;
    let lin = linearize(OmniVehicle::equations(), "nu1 = 0, nu2 = v, nu3 = 0").expect("steady");
    assert_eq!(lin.kernel_dimension, 2, "the manifold of equilibria");
    assert_eq!(lin.conditions, vec![formula(&lin.symbols, "-rho*v")]);
}
