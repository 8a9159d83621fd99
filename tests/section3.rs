//! §3 of the paper: the vehicle under constant motor control. The model states the physical
//! torques M_i = bU_i − cχ̇_i, the time scale τ = ct/(MR²) and the input combinations
//! u = MR²bc⁻²UΞ. The printed formulas are claims of `claims/omniwheel-paper.claims`, decided
//! by the verifier's library and their verdicts asserted; the derived forms, the variants of
//! the model and the wheel-inertia bound (no claim decides it yet) are checked directly.

use crate::common::{claim, claim_differs, formula, snapshot};
use omni::core::algebra::{Format, Printer, RatFunc, Sign, Q};
use omni::core::analysis::steady::{steady, Opening, SteadyMotions};
use omni::core::analysis::AnalysisError;
use omni::models::{OmniVehicle, OmniVehicleControlled};
use omni::report::document::Shown;
use omni::verify::Verdict::{Agrees, Differs};
use omni::{Equations, NonholonomicModel};
use omni_core::algebra::sign::provably_positive;
use omni_core::mechanics::{derive, lagrange, SpecBuilder};

pub fn eq() -> &'static Equations {
    OmniVehicleControlled::equations()
}

/// The controlled vehicle as the builder states it, optionally without the time scale and
/// the combinations (to see what they do).
pub(crate) fn controlled(time_scale: bool, combine: bool, rho: Sign) -> Equations {
    let mut b = SpecBuilder::new("controlled");
    for (p, s) in [
        ("lambda", Sign::Positive),
        ("Lambda", Sign::Positive),
        ("rho", rho),
        ("sigma", Sign::Real),
        ("b", Sign::Positive),
        ("c", Sign::Positive),
        ("M", Sign::Positive),
        ("R", Sign::Positive),
    ] {
        b = b.parameter(p, s);
    }
    b = b
        .input("U1")
        .input("U2")
        .input("U3")
        .coordinates(&["x", "y", "theta", "chi1", "chi2", "chi3"])
        .pseudovelocities(&["nu1", "nu2", "nu3"])
        .kinematics("x", "R*cos(theta)*nu1 - R*sin(theta)*nu2")
        .kinematics("y", "R*sin(theta)*nu1 + R*cos(theta)*nu2")
        .kinematics("theta", "nu3/Lambda")
        .constraint_matrix(
            &["chi1", "chi2", "chi3"],
            &[
                &["0", "1", "sigma"],
                &["-1", "0", "rho"],
                &["0", "-1", "sigma"],
            ],
        )
        .kinetic_energy(
            "(M*(dot(x)^2 + dot(y)^2) + Lambda^2*M*R^2*dot(theta)^2 \
             + lambda^2*M*R^2*(dot(chi1)^2 + dot(chi2)^2 + dot(chi3)^2))/2",
        )
        .force("chi1", "b*U1 - c*dot(chi1)")
        .force("chi2", "b*U2 - c*dot(chi2)")
        .force("chi3", "b*U3 - c*dot(chi3)")
        .normalize("M*R^2");
    if time_scale {
        b = b.time_scale("c/(M*R^2)");
    }
    if combine {
        b = b
            .combine("u1", "M*R^2*b/c^2*(-U2)")
            .combine("u2", "M*R^2*b/c^2*(U1 - U3)")
            .combine("u3", "M*R^2*b/c^2*(sigma*U1 + rho*U2 + sigma*U3)");
    }
    derive(&b.build().expect("valid spec")).expect("derives")
}

#[test]
fn equation_6_as_printed() {
    // A ν̇ = Λ⁻¹a + u − ΞᵀΞν, a = (ν₂ν₃, −ν₁ν₃, 0); ΞᵀΞ = [[1, 0, −ρ], [0, 2, 0],
    // [−ρ, 0, 2σ² + ρ²]]; A is the free vehicle's.
    // As printed, u = MR²bc⁻¹UΞ: the verifier finds the exponent of c is −2 (see
    // `the_input_scale_needs_c_to_the_minus_two`).
    claim_differs("S3.eq6", "exponent -1 → -2");
    let e = eq();
    crate::common::same_mass_matrix(e, OmniVehicle::equations());
    // The time scale and the input combinations (the report's first sections), then F.
    let text = format!(
        "{}\n{}\n{}",
        crate::common::part(e, "model"),
        crate::common::part(e, "combinations"),
        crate::common::part(e, "rhs")
    );
    snapshot!("section3-rhs", text);
}

#[test]
fn builder_and_derive_agree() {
    let b = controlled(true, true, Sign::Positive);
    let p = Printer::new(&b.spec().symbols);
    let q = Printer::new(&eq().spec().symbols);
    let show = |pr: &Printer, v: &[RatFunc]| -> Vec<String> {
        v.iter().map(|x| pr.print(x, Format::Ascii)).collect()
    };
    assert_eq!(show(&p, b.rhs()), show(&q, eq().rhs()));
    assert_eq!(
        show(&p, b.acceleration().expect("ν̇ is formed")),
        show(&q, eq().acceleration().expect("ν̇ is formed"))
    );
}

#[test]
fn the_input_scale_needs_c_to_the_minus_two() {
    // Without the combinations, the input term of the rescaled equations is k·UΞ with
    // k = MR²bc⁻²; the paper prints u = MR²bc⁻¹UΞ, which would leave A ν̇ = Λ⁻¹a + c⁻¹u − ΞᵀΞν
    // (and is not dimensionless: c is a torque per angular velocity).
    let e = controlled(true, false, Sign::Positive);
    let s = &e.spec().symbols;
    let at_rest: Vec<RatFunc> = e
        .rhs()
        .iter()
        .map(|x| {
            x.subs(&|v| e.spec().is_pseudovelocity_var(v).then(RatFunc::zero))
                .expect("polynomial")
        })
        .collect();
    let u_xi = |k: &str| {
        vec![
            formula(s, &format!("{k}*(-U2)")),
            formula(s, &format!("{k}*(U1 - U3)")),
            formula(s, &format!("{k}*(sigma*U1 + rho*U2 + sigma*U3)")),
        ]
    };
    assert_eq!(at_rest, u_xi("M*R^2*b/c^2"));
    assert_ne!(at_rest, u_xi("M*R^2*b/c"));
    // In physical time the same term is (b/(MR²))UΞ and the friction is (c/(MR²))ΞᵀΞν.
    let phys = controlled(false, false, Sign::Positive);
    let s = &phys.spec().symbols;
    assert_eq!(
        phys.rhs()[1],
        formula(s, "-nu1*nu3/Lambda + b/(M*R^2)*(U1 - U3) - 2*c/(M*R^2)*nu2")
    );
}

#[test]
fn the_time_scale_is_consistent_with_the_physical_power() {
    // h is the physical energy in the rescaled ν; dh/dτ = (1/s)·dh/dt = (1/s)·Σ ν_α Q_α,
    // with Q the physical generalized forces (time t), stated in ν̃ and u.
    let e = eq();
    let spec = e.spec();
    let mut power = RatFunc::zero();
    for (a, q) in e.generalized_forces().iter().enumerate() {
        power = &power + &(&RatFunc::var(spec.nu(a)) * q);
    }
    let expected = &spec.rescale(&power) / &spec.time_scale;
    assert_eq!(
        e.time_derivative(e.energy()).expect("a time derivative"),
        expected
    );
}

#[test]
fn tatarinov_and_lagrange_agree_with_time_scale_and_combinations() {
    let (a, rhs) = lagrange::mass_matrix_and_rhs(eq().spec());
    assert_eq!(&a, eq().mass_matrix());
    assert_eq!(rhs, eq().rhs());
}

#[test]
fn generated_code_uses_the_combinations() {
    let v = OmniVehicleControlled {
        lambda: 0.25,
        big_lambda: 1.1,
        rho: 0.5,
        sigma: 0.75,
        b: 0.5,
        c: 1.25,
        mass: 2.0,
        radius: 0.5,
        u1: 0.5,
        u2: -1.5,
        u3: 2.0,
    };
    crate::numeric::check_generated(&v, 21, 64);
}

const UNKNOWNS: &str = "nu1 = p, nu2 = r, nu3 = Lambda*omega";

fn families(given: &str) -> SteadyMotions {
    steady(eq(), UNKNOWNS, given).expect("the steady system is solved")
}

#[test]
fn steady_motions_as_printed() {
    // The rectilinear motions p = u₁, r = u₂/2, ω = 0; the rotary motions
    // Λ(ρ² + 2σ²)ω² + ρu₁ω + (4Λσ² − u₂ρ) = 0 with p = u₁ + Λρ⁻¹(ρ² + 2σ²)ω, r = 2Λρ⁻¹σ² (on
    // the parabola, where u₂ is the function of ω the quadratic gives); the branches open
    // to the right; the printed vertex lacks a Λ⁻¹ in ω₀ and has 2 for 4 in (u₂)₀.
    claim("S3.rectilinear", Agrees);
    claim("S3.rotary", Agrees);
    claim("S3.rotary-p-r", Agrees);
    claim("S3.parabola-opens", Agrees);
    claim_differs("S3.vertex-omega0", "Lambda^(-1)");
    claim_differs("S3.vertex-u2", "number 2 → 4");
    let st = families("u3 = -rho*u1");
    let g = |t: &str| formula(&st.symbols, t);
    assert_eq!(st.families.len(), 2);
    let rect = &st.families[0];
    assert!(rect.equations.is_empty() && rect.curve.is_none());
    let rot = &st.families[1];
    assert_eq!(rot.nonzero, vec![g("omega").numer().clone()]);
    let c = rot
        .curve
        .as_ref()
        .expect("a curve in the (u2, omega) plane");
    assert_eq!(st.symbols.get_var(c.input).name, "u2");
    assert_eq!(st.symbols.get_var(c.parameter).name, "omega");
    // The vertex, derived: ω₀ = −ρu₁/(2Λ(ρ² + 2σ²)), (u₂)₀ = 4Λσ²/ρ − ρu₁²/(4Λ(ρ² + 2σ²)),
    // which is the vertex of the printed quadratic too.
    assert_eq!(c.folds.len(), 1);
    let v = &c.folds[0];
    assert_eq!(v.parameter, g("-rho*u1/(2*Lambda*(rho^2 + 2*sigma^2))"));
    assert_eq!(
        v.input,
        g("4*Lambda*sigma^2/rho - rho*u1^2/(4*Lambda*(rho^2 + 2*sigma^2))")
    );
    assert_eq!(v.opens, Ok(Opening::TowardsLarger));
    snapshot!("section3-steady", omni::report::text_steady(eq(), &st));
}

#[test]
fn rectilinear_motions_stable_iff_printed_condition() {
    // "The rectilinear motions are asymptotically stable for 4Λσ² − ρu₂ > 0": the derived
    // Liénard–Chipart conditions reduce to this one (the others follow from it).
    claim("S3.rectilinear-stability", Agrees);
    let st = families("u3 = -rho*u1");
    let lin = st.linearize(eq(), &st.families[0]).expect("steady");
    assert_eq!(lin.zero_roots, 0);
    assert_eq!(lin.conditions.len(), 1);
}

#[test]
fn rotary_characteristic_polynomial() {
    let st = families("u3 = -rho*u1");
    let e = eq();
    let lin = st
        .linearize(e, &st.families[1])
        .expect("steady on the curve");
    let g = |t: &str| formula(&st.symbols, t);
    let m: Vec<RatFunc> = (0..=3)
        .map(|k| RatFunc::from(lin.charpoly.coefficient(lin.mu, k)))
        .collect();
    // The printed M₃ > 0, M₂ > 0 (proved by the sign machinery), M₁ > 0 (refuted at an exact
    // point), M₀ and its roots ω = 0, ω₀ (ω₀ without its Λ⁻¹, as in the vertex).
    for id in ["S3.M3-positive", "S3.M2-positive"] {
        let k = claim(id, Agrees);
        assert!(k.evidence.starts_with("proved > 0"), "{id}: {}", k.evidence);
    }
    let k = claim("S3.M1-positive", Differs);
    assert!(k.evidence.contains("at the exact point"), "{}", k.evidence);
    claim("S3.M0", Agrees);
    claim_differs("S3.sign-change", "Lambda^(-1)");
    // M₃ = det A, proved > 0 as an inequality of the parameters (not only as a determinant).
    assert_eq!(m[3], e.mass_matrix().determinant());
    assert!(provably_positive(&m[3], &st.symbols));
    assert!(provably_positive(&m[2], &st.symbols));
    // M₀ vanishes at ω = 0 and at the derived ω₀ (the vertex).
    let omega = st.symbols.var_named("omega").expect("omega");
    let at_omega = |x: &RatFunc, w: &RatFunc| {
        x.subs(&|v| (v == omega).then(|| w.clone()))
            .expect("polynomial")
    };
    assert!(at_omega(&m[0], &RatFunc::zero()).is_zero());
    assert!(at_omega(&m[0], &g("-rho*u1/(2*Lambda*(rho^2 + 2*sigma^2))")).is_zero());
    // M₁ > 0 is printed too, but it is not true for every u₁: at λ = Λ = ρ = 1, σ = 0 it is
    // 4 + 3ω² + u₁ω, which is −3 at u₁ = 10, ω = −1 (a point of the family: u₂ = g(ω) is
    // real). It holds for u₁ = 0 (the case of eq. (7)).
    assert!(!provably_positive(&m[1], &st.symbols));
    let at = |v: omni::core::algebra::Var| -> Q {
        match st.symbols.get_var(v).name.as_str() {
            "lambda" | "Lambda" | "rho" => Q::int(1),
            "sigma" => Q::int(0),
            "u1" => Q::int(10),
            "omega" => Q::int(-1),
            other => panic!("unexpected symbol {other}"),
        }
    };
    assert_eq!(m[1].eval_exact(&at), Some(Q::int(-3)));
    let at_rest = families("u3 = -rho*u1, u1 = 0");
    let lin0 = at_rest
        .linearize(e, &at_rest.families[1])
        .expect("steady on the curve");
    let m1 = RatFunc::from(lin0.charpoly.coefficient(lin0.mu, 1));
    assert!(provably_positive(&m1, &at_rest.symbols));
    let text = crate::common::formulas(
        &st.symbols,
        (0..=3)
            .rev()
            .map(|k| (["M₀", "M₁", "M₂", "M₃"][k], Shown::Expr(m[k].clone())))
            .collect(),
    );
    snapshot!("section3-rotary-charpoly", text);
}

#[test]
fn hurwitz_r_is_f_omega_squared_plus_g() {
    // For u₃ = −ρu₁ = 0: R = M₁M₂ − M₀M₃ = f(λ, ρ, σ)ω² + g(λ, ρ, σ), f a cubic in λ².
    claim("S3.eq7", Agrees);
    claim("S3.f-cubic", Agrees);
    let st = families("u3 = -rho*u1, u1 = 0");
    let e = eq();
    let lin = st.linearize(e, &st.families[1]).expect("steady");
    let mk = |k: i32| RatFunc::from(lin.charpoly.coefficient(lin.mu, k));
    let r = &(&mk(1) * &mk(2)) - &(&mk(0) * &mk(3));
    // The Hurwitz determinant Δ₂ is R (the charpoly has no positive factor here).
    assert_eq!(lin.positive_factor, omni::core::algebra::Poly::one());
    assert_eq!(lin.hurwitz[1], r);
    let omega = st.symbols.var_named("omega").expect("omega");
    let lambda = st.symbols.var_named("lambda").expect("lambda");
    let num = r.numer();
    assert!(r.denom().is_one());
    let degrees: Vec<i32> = num.coefficients_in(omega).iter().map(|(k, _)| *k).collect();
    assert_eq!(degrees, vec![0, 2]);
    let g_coef = num.coefficient(omega, 0);
    let f_coef = num.coefficient(omega, 2);
    // f is a polynomial of degree 3 in λ² (only even powers of λ, up to λ⁶).
    assert_eq!(f_coef.degree(lambda), Some(6));
    assert!(f_coef
        .coefficients_in(lambda)
        .iter()
        .all(|(k, _)| k % 2 == 0));
    // g > 0, and f takes both signs: eq. (7) has roots only where f < 0.
    assert!(provably_positive(
        &RatFunc::from(g_coef.clone()),
        &st.symbols
    ));
    let f_at = |l: Q, rho: Q, sigma: Q| {
        RatFunc::from(f_coef.clone())
            .eval_exact(&|v| match st.symbols.get_var(v).name.as_str() {
                "lambda" => l.clone(),
                "rho" => rho.clone(),
                "sigma" => sigma.clone(),
                other => panic!("f depends on {other}"),
            })
            .expect("polynomial")
    };
    assert!(f_at(Q::new(1.into(), 10.into()), Q::int(2), Q::int(0)).is_negative());
    assert!(f_at(Q::int(1), Q::int(1), Q::int(1)).is_positive());
    let text = crate::common::formulas(
        &st.symbols,
        vec![
            ("R = M₁M₂ − M₀M₃", Shown::Collected(num.clone(), omega)),
            ("f", Shown::Poly(f_coef.clone())),
            ("g", Shown::Poly(g_coef.clone())),
        ],
    );
    snapshot!("section3-r-f-g", text);
}

#[test]
fn opening_side_needs_a_declared_sign() {
    // With ρ declared real, the side the parabola opens to is the sign of Λ(ρ² + 2σ²)/ρ:
    // a typed error that names ρ.
    let e = controlled(true, true, Sign::Real);
    let st = steady(&e, UNKNOWNS, "u3 = -rho*u1").expect("solves");
    let rot = st
        .families
        .iter()
        .find(|f| f.curve.is_some())
        .expect("rotary family");
    match &rot.curve.as_ref().expect("curve").folds[0].opens {
        Err(AnalysisError::SignUnknown { undeclared, .. }) => {
            assert_eq!(undeclared, &vec!["rho".to_string()])
        }
        other => panic!("expected SignUnknown, got {other:?}"),
    }
}

#[test]
fn systems_beyond_the_solver_and_bad_relations_are_typed_errors() {
    // ẋ² + ẏ² = ẏ² + ż² = ż² + ẋ² = 1: nothing is linear, no factor splits, and one resultant
    // leaves a system that is not triangular.
    let spec = SpecBuilder::new("three")
        .coordinates(&["x", "y", "z"])
        .pseudovelocities(&["a", "b", "c"])
        .kinematics("x", "a")
        .kinematics("y", "b")
        .kinematics("z", "c")
        .kinetic_energy("(dot(x)^2 + dot(y)^2 + dot(z)^2)/2")
        .force("x", "1 - dot(x)^2 - dot(y)^2")
        .force("y", "1 - dot(y)^2 - dot(z)^2")
        .force("z", "1 - dot(z)^2 - dot(x)^2")
        .build()
        .expect("spec");
    let e = derive(&spec).expect("derives");
    assert!(matches!(
        steady(&e, "", ""),
        Err(AnalysisError::TooHard { .. })
    ));
    assert!(matches!(
        steady(eq(), UNKNOWNS, "zeta = 1"),
        Err(AnalysisError::Given(_))
    ));
    assert!(matches!(
        steady(eq(), UNKNOWNS, "u3 = nu1"),
        Err(AnalysisError::Given(_))
    ));
    assert!(matches!(
        steady(eq(), "nu4 = p", ""),
        Err(AnalysisError::Point(_))
    ));
}

#[test]
fn wheel_inertia_bound_on_the_section_sigma_zero() {
    // "The maximum dimensionless inertia moment of the wheel for which there exists a solution
    // to Eq. (7) is less than 0.15." Eq. (7) has roots where f < 0. On σ = 0, f = aρ⁴ + bρ² + c
    // with a = 4λ⁴ > 0 and c > 0, so f < 0 for some ρ iff b < 0 and b² − 4ac > 0. In L = λ²
    // (J = λ²MR²): b² − 4ac = (4L² − 12L + 1)(2L + 1)², so the bound is L* = 3/2 − √2.
    use omni::core::algebra::Poly;
    use omni_core::algebra::univariate::UPoly;
    let st = families("u3 = -rho*u1, u1 = 0, sigma = 0");
    let lin = st.linearize(eq(), &st.families[1]).expect("steady");
    let omega = st.symbols.var_named("omega").expect("omega");
    let rho = st.symbols.var_named("rho").expect("rho");
    let lambda = st.symbols.var_named("lambda").expect("lambda");
    let f0 = lin.hurwitz[1].numer().coefficient(omega, 2);
    let (a, b, c) = (
        f0.coefficient(rho, 4),
        f0.coefficient(rho, 2),
        f0.coefficient(rho, 0),
    );
    assert_eq!(f0.degree(rho), Some(4));
    assert!(provably_positive(&RatFunc::from(a.clone()), &st.symbols));
    assert!(provably_positive(&RatFunc::from(c.clone()), &st.symbols));
    let disc = &(&b * &b) - &(&a * &c).scale(&Q::int(4));
    // λ^{2k} ↦ L^k.
    let in_l = |p: &Poly| -> UPoly {
        let mut coeffs = vec![Q::int(0); 1 + p.degree(lambda).unwrap_or(0) as usize / 2];
        for (k, cf) in p.coefficients_in(lambda) {
            assert!(k % 2 == 0, "only even powers of λ");
            coeffs[k as usize / 2] = cf.as_constant().expect("a number");
        }
        UPoly::new(coeffs)
    };
    let d = in_l(&disc);
    let l = |c: &[i64]| UPoly::new(c.iter().map(|&x| Q::int(x)).collect());
    let factor = l(&[1, -12, 4]);
    let square = l(&[1, 2]);
    let product = {
        let to = |u: &UPoly| u.to_poly(lambda);
        UPoly::from_poly(&(&(&to(&factor) * &to(&square)) * &to(&square)), lambda).expect("poly")
    };
    assert_eq!(d, product);
    let roots = factor.real_roots();
    let bound = roots[0].radical().expect("quadratic");
    let sqrt2 = RatFunc::var(omni::core::algebra::Var::sqrt(2).expect("2 is prime"));
    assert_eq!(bound, &RatFunc::from(Q::new(3.into(), 2.into())) - &sqrt2);
    let (lo, hi) = roots[0].enclosure(10);
    assert_eq!((lo.as_str(), hi.as_str()), ("0.0857864376", "0.0857864377"));
    // b < 0 there (b = 4L² + 4L − 1 is increasing on L > 0 and negative at L = 1/10), so the
    // bound is attained, and it is below 0.15 as printed.
    let bl = in_l(&b);
    assert_eq!(bl, l(&[-1, 4, 4]));
    assert!(bl.eval(&Q::new(1.into(), 10.into())).is_negative());
    let mut r = roots[0].clone();
    r.refine(&Q::new(1.into(), 100.into()));
    assert!(r.hi < Q::new(3.into(), 20.into()));
}

#[test]
fn singular_mass_matrix_at_the_point_is_a_typed_error() {
    // A = diag(m, 1) with m real: steady at ν = 0; with m = 0 given, A is singular there.
    let spec = SpecBuilder::new("massless")
        .parameter("m", Sign::Real)
        .coordinates(&["x", "y"])
        .pseudovelocities(&["a", "b"])
        .kinematics("x", "a")
        .kinematics("y", "b")
        .kinetic_energy("(m*dot(x)^2 + dot(y)^2)/2")
        .force("x", "-dot(x)")
        .force("y", "-dot(y)")
        .build()
        .expect("spec");
    let e = derive(&spec).expect("derives for m ≠ 0");
    let st = steady(&e, "", "m = 0").expect("solves");
    assert_eq!(st.families.len(), 1);
    assert_eq!(
        st.linearize(&e, &st.families[0]),
        Err(AnalysisError::SingularMass)
    );
    let ok = steady(&e, "", "m = 1/2").expect("solves");
    let lin = ok.linearize(&e, &ok.families[0]).expect("regular");
    assert!(lin.conditions.is_empty() && !lin.violated);
}

#[test]
fn without_the_relation_the_steady_motions_are_one_cubic_family() {
    // Without u₃ = −ρu₁ the steady motions are one family, a cubic in ω whose constant term
    // −2(u₃ + ρu₁) vanishes exactly when ω = 0 is a root: the rectilinear motions need the
    // printed relation.
    claim("S3.rectilinear-relation", Agrees);
    let st = families("");
    assert_eq!(st.families.len(), 1);
    let e = &st.families[0].equations[0];
    let omega = st.symbols.var_named("omega").expect("omega");
    assert_eq!(e.degree(omega), Some(3));
    assert_eq!(
        RatFunc::from(e.coefficient(omega, 0)),
        formula(&st.symbols, "-2*(u3 + rho*u1)")
    );
}

#[test]
fn a_parameter_named_mu_and_given_values_against_declared_signs() {
    // The variable of the characteristic polynomial is fresh even when the model has a mu.
    let spec = SpecBuilder::new("damped")
        .parameter("m", Sign::Positive)
        .parameter("mu", Sign::Real)
        .coordinates(&["x"])
        .pseudovelocities(&["v"])
        .kinematics("x", "v")
        .kinetic_energy("m*dot(x)^2/2")
        .force("x", "-mu*dot(x)")
        .build()
        .expect("spec");
    let e = derive(&spec).expect("derives");
    let lin = omni::core::analysis::linearize(&e, "v = 0").expect("steady");
    assert_eq!(lin.symbols.get_var(lin.mu).name, "mu_1");
    assert_eq!(lin.conditions, vec![formula(&lin.symbols, "mu")]);
    // ρ > 0 is declared: ρ = −1 is refused, ρ = 2 is taken.
    assert!(matches!(
        steady(eq(), UNKNOWNS, "rho = -1"),
        Err(AnalysisError::Given(
            omni::core::analysis::InputError::ContradictsSign { .. }
        ))
    ));
    let st = families("u3 = -rho*u1, rho = 2, sigma = 1/2, Lambda = 1");
    let c = st.families[1].curve.as_ref().expect("curve");
    // u₂ = g(ω) with ρ = 2, σ = 1/2, Λ = 1: (2Λσ²/ρ + Λρ)ω² + u₁ω + 4Λσ²/ρ = (9/4)ω² + u₁ω + 1/2.
    assert_eq!(
        c.input_value,
        formula(&st.symbols, "9/4*omega^2 + u1*omega + 1/2")
    );
}

#[test]
fn wheel_inertia_bound_for_every_rho_and_sigma() {
    // The same bound holds over all (ρ, σ). In L = λ², s = ρ², t = σ² ≥ 0, f is a quadratic in
    // (s, t) whose s², st, t² coefficients are positive (so f → +∞ along the quadrant) and whose
    // Hessian determinant is −64L⁶ < 0 (no interior minimum): inf f over the quadrant is on an
    // edge. On t = 0 f < 0 somewhere iff L < 3/2 − √2 (previous test); on s = 0 iff
    // 16L² + 10L − 2 < 0 and −128L³ − 156L² − 40L + 4 > 0, a smaller bound (≈ 0.0760). So the
    // largest L with a solution of eq. (7) is 3/2 − √2 ≈ 0.0858 < 0.15, as printed.
    use omni::core::algebra::{Monomial, Poly, Symbols};
    use omni_core::algebra::univariate::UPoly;
    let st = families("u3 = -rho*u1, u1 = 0");
    let lin = st.linearize(eq(), &st.families[1]).expect("steady");
    let sym = |n: &str| st.symbols.var_named(n).expect("symbol");
    let (omega, lambda, rho, sigma) = (sym("omega"), sym("lambda"), sym("rho"), sym("sigma"));
    let f = lin.hurwitz[1].numer().coefficient(omega, 2);
    // (λ, ρ, σ) ↦ (L, s, t) on even exponents.
    let mut table = Symbols::new();
    let li = table.add("L", omni::core::algebra::SymbolKind::Other, Sign::Positive);
    let si = table.add("s", omni::core::algebra::SymbolKind::Other, Sign::Real);
    let ti = table.add("t", omni::core::algebra::SymbolKind::Other, Sign::Real);
    let (l, s, t) = (table.var(li), table.var(si), table.var(ti));
    let halved = Poly::from_terms(
        f.terms()
            .iter()
            .map(|(m, c)| {
                let e = |v| {
                    let k = m.exponent(v);
                    assert!(k % 2 == 0, "even powers only");
                    k / 2
                };
                (
                    Monomial::from_factors(vec![(l, e(lambda)), (s, e(rho)), (t, e(sigma))]),
                    c.clone(),
                )
            })
            .collect(),
    );
    assert_eq!(halved.degree(s), Some(2));
    assert_eq!(halved.degree(t), Some(2));
    let coef = |i: i32, j: i32| halved.coefficient(s, i).coefficient(t, j);
    let positive = |p: &Poly| provably_positive(&RatFunc::from(p.clone()), &table);
    assert!(positive(&coef(2, 0)) && positive(&coef(1, 1)) && positive(&coef(0, 2)));
    assert!(coef(2, 1).is_zero() && coef(1, 2).is_zero() && coef(2, 2).is_zero());
    let hessian_det = &(&coef(2, 0).scale(&Q::int(4)) * &coef(0, 2)) - &(&coef(1, 1) * &coef(1, 1));
    assert_eq!(
        hessian_det,
        Poly::term(Monomial::var(l, 6), Q::int(-64)),
        "4·f_ss·f_tt − f_st² (the Hessian determinant)"
    );
    // The edge s = 0: f = a t² + b t + c with a, c > 0.
    let (a, b, c) = (coef(0, 2), coef(0, 1), coef(0, 0));
    assert!(positive(&a) && positive(&c));
    let in_l = |p: &Poly| UPoly::from_poly(p, l).expect("a polynomial in L");
    let disc = in_l(&(&(&b * &b) - &(&a * &c).scale(&Q::int(4))));
    assert_eq!(
        disc,
        UPoly::new([4, -40, -156, -128].iter().map(|&k| Q::int(k)).collect())
    );
    assert_eq!(
        in_l(&b),
        UPoly::new([-2, 10, 16].iter().map(|&k| Q::int(k)).collect())
    );
    // Its positive root is below 3/2 − √2 = 0.0857…: the t = 0 edge decides.
    let roots: Vec<_> = disc
        .real_roots()
        .into_iter()
        .filter(|r| r.hi > Q::int(0))
        .collect();
    assert_eq!(roots.len(), 1);
    let mut r = roots[0].clone();
    r.refine(&Q::new(1.into(), 1000.into()));
    assert!(r.hi < Q::new(857.into(), 10000.into()), "{r}");
    let (lo, _) = r.enclosure(4);
    assert_eq!(lo, "0.0760");
}
