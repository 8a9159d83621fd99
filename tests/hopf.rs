//! Eigenvalues, stability along the rotary family of §3, Hopf points and the first Lyapunov
//! coefficient (issue 9, items 3 and 4).

use omni::core::algebra::Sign;
use omni::core::analysis::taylor::{TaylorData, TaylorError};
use omni::core::mechanics::{derive, SpecBuilder};
use omni::nalgebra::{Complex, DMatrix};
use omni::numeric::eigen::{
    bisect_label, eigenvalues, generalized_eigenvalues, stability, EigenError, Stability,
};
use omni::numeric::hopf::{first_lyapunov, HopfError};
use omni::Equations;

/// A first-order system x' = f(x) as a model: unit masses, the field as forces on the
/// velocities (so ν̇ = f(ν)), with real parameters.
fn field_model(states: &[&str], field: &[String], params: &[&str]) -> Equations {
    let coords: Vec<String> = states.iter().map(|s| format!("q_{s}")).collect();
    let coord_refs: Vec<&str> = coords.iter().map(|s| s.as_str()).collect();
    let mut b = SpecBuilder::new("field");
    for p in params {
        b = b.parameter(p, Sign::Real);
    }
    b = b.coordinates(&coord_refs).pseudovelocities(states);
    let mut energy = Vec::new();
    for (c, s) in coords.iter().zip(states) {
        b = b.kinematics(c, s);
        energy.push(format!("dot({c})^2"));
    }
    b = b.kinetic_energy(&format!("({})/2", energy.join(" + ")));
    for (c, f) in coords.iter().zip(field) {
        // The field in the velocities: dot(q_x) is x.
        let mut g = f.clone();
        for (c2, s2) in coords.iter().zip(states) {
            g = g.replace(&format!("{{{s2}}}"), &format!("dot({c2})"));
        }
        b = b.force(c, &g);
    }
    derive(&b.build().expect("valid spec")).expect("derives")
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn cyclic_permutation_matrices_do_not_hang() {
    // nalgebra's unbounded QR iteration never returns on these; with the cap the answer is
    // the n-th roots of unity or a typed error.
    for n in [3usize, 4, 5, 6] {
        let m = DMatrix::from_fn(n, n, |i, j| if (i + 1) % n == j { 1.0 } else { 0.0 });
        match eigenvalues(&m) {
            Ok(e) => {
                assert_eq!(e.len(), n);
                for z in &e {
                    assert!(close(z.norm(), 1.0, 1e-12), "{z}");
                    assert!((z.powu(n as u32) - Complex::new(1.0, 0.0)).norm() < 1e-10);
                }
                // Each root of unity once.
                for k in 0..n {
                    let w =
                        Complex::from_polar(1.0, 2.0 * std::f64::consts::PI * k as f64 / n as f64);
                    assert_eq!(e.iter().filter(|z| (*z - w).norm() < 1e-8).count(), 1);
                }
            }
            Err(err) => assert_eq!(err, EigenError::NoConvergence { iterations: 10_000 }),
        }
    }
}

#[test]
fn generalized_eigenvalues_and_labels() {
    // det(μA − B) = 0 with A = diag(2, 1, 4), B = [[−2, 2, 0], [−1, −1, 0], [0, 0, 8]]:
    // A⁻¹B = [[−1, 1, 0], [−1, −1, 0], [0, 0, 2]], μ = −1 ± i, 2.
    let a = DMatrix::from_row_slice(3, 3, &[2.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 4.0]);
    let b = DMatrix::from_row_slice(3, 3, &[-2.0, 2.0, 0.0, -1.0, -1.0, 0.0, 0.0, 0.0, 8.0]);
    let e = generalized_eigenvalues(&a, &b).expect("regular");
    assert!(close(e[0].re, 2.0, 1e-14) && e[0].im.abs() < 1e-14);
    assert!((e[1] - Complex::new(-1.0, -1.0)).norm() < 1e-14);
    assert!((e[2] - Complex::new(-1.0, 1.0)).norm() < 1e-14);
    assert_eq!(stability(&e), Stability::Unstable);
    let b2 = DMatrix::from_row_slice(3, 3, &[-2.0, 2.0, 0.0, -1.0, -1.0, 0.0, 0.0, 0.0, -8.0]);
    let e2 = generalized_eigenvalues(&a, &b2).expect("regular");
    assert_eq!(stability(&e2), Stability::AsymptoticallyStable);
    let b3 = DMatrix::from_row_slice(3, 3, &[0.0, 2.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, -8.0]);
    assert_eq!(
        stability(&generalized_eigenvalues(&a, &b3).expect("regular")),
        Stability::Critical
    );
    // A singular, a NaN, a shape mismatch: typed errors.
    let singular = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
    assert!(matches!(
        generalized_eigenvalues(&singular, &DMatrix::identity(2, 2)),
        Err(EigenError::SingularMass { .. })
    ));
    let nan = DMatrix::from_row_slice(2, 2, &[1.0, f64::NAN, 0.0, 1.0]);
    assert_eq!(
        generalized_eigenvalues(&DMatrix::identity(2, 2), &nan),
        Err(EigenError::NotFinite)
    );
    assert!(matches!(
        generalized_eigenvalues(&DMatrix::identity(2, 2), &DMatrix::identity(3, 3)),
        Err(EigenError::Shape { .. })
    ));
    // Bisection on the label finds the sign change of the trace of [[s, 1], [−1, s]] at 0.
    let label = |s: f64| {
        let m = DMatrix::from_row_slice(2, 2, &[s, 1.0, -1.0, s]);
        Ok(stability(&eigenvalues(&m)?))
    };
    let (lo, hi) = bisect_label(&label, -1.0, 0.7, 1e-12)
        .expect("eigenvalues")
        .expect("a change");
    // The label is critical within the relative tolerance 1e-9 of the axis.
    assert!(lo.abs() < 2e-9 && hi.abs() < 2e-9, "{lo} {hi}");
    assert_eq!(bisect_label(&label, -1.0, -0.5, 1e-12), Ok(None));
}

/// The textbook normal form x' = βx − ωy + ax(x² + y²), y' = ωx + βy + ay(x² + y²).
fn normal_form() -> Equations {
    field_model(
        &["x", "y"],
        &[
            "beta*{x} - w*{y} + a*{x}*({x}^2 + {y}^2)".into(),
            "w*{x} + beta*{y} + a*{y}*({x}^2 + {y}^2)".into(),
        ],
        &["a", "w", "beta"],
    )
}

fn l1_at(eq: &Equations, values: &[(&str, f64)], state: &[f64]) -> Result<f64, HopfError> {
    let t = TaylorData::new(eq).expect("closed in the velocities");
    let bound = t
        .bind(&|name| values.iter().find(|(n, _)| *n == name).map(|(_, v)| *v))
        .expect("all bound");
    first_lyapunov(&bound.at(state), state).map(|h| h.l1)
}

#[test]
fn normal_form_l1_is_two_a_over_omega() {
    // With ⟨q, q⟩ = 1, q = (1, −i)/√2 and l₁ = 2a/ω (a/ω for q = (1, −i)/2, z = x + iy).
    let eq = normal_form();
    for (a, w) in [(1.0, 1.0), (-0.75, 1.0), (0.3, 2.5), (-2.0, 0.4)] {
        let l1 = l1_at(&eq, &[("a", a), ("w", w), ("beta", 0.0)], &[0.0, 0.0]).expect("Hopf");
        assert!(close(l1, 2.0 * a / w, 1e-13), "a = {a}, ω = {w}: {l1}");
    }
    // β ≠ 0: the pair is off the axis.
    assert!(matches!(
        l1_at(&eq, &[("a", 1.0), ("w", 1.0), ("beta", 0.1)], &[0.0, 0.0]),
        Err(HopfError::NoImaginaryPair { .. })
    ));
    // Not an equilibrium.
    assert!(matches!(
        l1_at(&eq, &[("a", 1.0), ("w", 1.0), ("beta", 0.0)], &[0.5, 0.0]),
        Err(HopfError::NotSteady { .. })
    ));
}

#[test]
fn scaled_and_rotated_normal_forms_give_the_scaled_value() {
    // x = kX: X' = βX − ωY + ak²X(X² + Y²): l₁ = 2ak²/ω.
    let eq = normal_form();
    let (a, w, k) = (0.6, 1.5, 3.0);
    let scaled = l1_at(
        &eq,
        &[("a", a * k * k), ("w", w), ("beta", 0.0)],
        &[0.0, 0.0],
    )
    .expect("Hopf");
    assert!(close(scaled, 2.0 * a * k * k / w, 1e-13));
    // In three dimensions with a stable direction z' = −z + x² that does not feed back, turned
    // by the orthogonal u = (3x + 4z)/5, w = (−4x + 3z)/5: J is no longer block diagonal, and
    // l₁ (invariant under orthogonal maps with ⟨q, q⟩ = 1) stays 2a/ω.
    let x = "((3*{u} - 4*{v3})/5)";
    let z = "((4*{u} + 3*{v3})/5)";
    let y = "{v}";
    let fx = format!("-w*{y} + a*{x}*({x}^2 + {y}^2)");
    let fy = format!("w*{x} + a*{y}*({x}^2 + {y}^2)");
    let fz = format!("-{z} + {x}^2");
    let eq3 = field_model(
        &["u", "v", "v3"],
        &[
            format!("(3*({fx}) + 4*({fz}))/5"),
            fy.clone(),
            format!("(-4*({fx}) + 3*({fz}))/5"),
        ],
        &["a", "w"],
    );
    let l1 = l1_at(&eq3, &[("a", a), ("w", w)], &[0.0, 0.0, 0.0]).expect("Hopf");
    assert!(close(l1, 2.0 * a / w, 1e-12), "{l1}");
}

#[test]
fn coordinates_in_the_acceleration_are_refused() {
    // The free vehicle in physical coordinates would be fine; a field that depends on a
    // coordinate is not closed in ν.
    let eq = field_model(&["x"], &["-{x} + sin(q_x)".into()], &[]);
    assert_eq!(
        TaylorData::new(&eq),
        Err(TaylorError::DependsOnCoordinates {
            coordinates: vec!["q_x".into()]
        })
    );
    let eq = normal_form();
    let t = TaylorData::new(&eq).expect("closed");
    match t.bind(&|n| (n == "a").then_some(1.0)) {
        Err(TaylorError::Unbound { name }) => assert!(name == "w" || name == "beta", "{name}"),
        other => panic!("expected an unbound symbol, got {other:?}"),
    }
    assert!(matches!(
        t.bind(&|n| Some(if n == "w" { f64::INFINITY } else { 1.0 })),
        Err(TaylorError::NotFinite { .. })
    ));
}

// ---------------------------------------------------------------------------------------------
// §3: the rotary motions of the controlled vehicle, u₁ = u₃ = 0.

use omni::core::algebra::{RatFunc, Q};
use omni::core::analysis::critical::CriticalKind;
use omni::core::analysis::steady::{steady, SteadyMotions};
use omni::models::OmniVehicleControlled;
use omni::numeric::family::{FamilyAnalysis, PreparedFamily};
use omni::NonholonomicModel;

fn controlled() -> &'static Equations {
    OmniVehicleControlled::equations()
}

fn rotary() -> &'static (SteadyMotions, TaylorData) {
    static CELL: std::sync::OnceLock<(SteadyMotions, TaylorData)> = std::sync::OnceLock::new();
    CELL.get_or_init(|| {
        let st = steady(
            controlled(),
            "nu1 = p, nu2 = r, nu3 = Lambda*omega",
            "u3 = -rho*u1, u1 = 0",
        )
        .expect("solved");
        (st, TaylorData::new(controlled()).expect("closed in ν"))
    })
}

fn q(n: i64, d: i64) -> Q {
    Q::from_i128(n as i128, d as i128)
}

fn prepared() -> &'static PreparedFamily<'static> {
    static CELL: std::sync::OnceLock<PreparedFamily<'static>> = std::sync::OnceLock::new();
    CELL.get_or_init(|| {
        let (st, t) = rotary();
        let k = st
            .families
            .iter()
            .position(|f| f.curve.is_some())
            .expect("the rotary family");
        PreparedFamily::new(controlled(), t, st, k).expect("a curve")
    })
}

fn analyse(lambda: Q, big_lambda: Q, rho: Q, sigma: Q, exact: bool) -> FamilyAnalysis {
    let values = [
        ("lambda", lambda),
        ("Lambda", big_lambda),
        ("rho", rho),
        ("sigma", sigma),
    ];
    prepared().analyse(&values, exact).expect("analysed")
}

#[test]
fn rotary_family_critical_points_are_the_roots_of_r() {
    // λ = 1/10, Λ = 1, ρ = 2, σ = 0: f < 0, so R = fω² + g vanishes at ω± = ±√(−g/f).
    let a = analyse(q(1, 10), q(1, 1), q(2, 1), q(0, 1), true);
    let s = &a.stability;
    assert!(!s.identically_critical);
    let kinds: Vec<CriticalKind> = s.points.iter().map(|p| p.kind).collect();
    assert_eq!(
        kinds,
        vec![
            CriticalKind::PairSumZero,
            CriticalKind::NotOnFamily,
            CriticalKind::PairSumZero
        ]
    );
    // The Hurwitz determinant in ω is R itself (even, degree 2): ω₊ = −ω₋.
    assert_eq!(s.hurwitz.degree(), Some(2));
    assert!(s.hurwitz.coefficients()[1] == Q::int(0));
    let (f, g) = (&s.hurwitz.coefficients()[2], &s.hurwitz.coefficients()[0]);
    let w2 = -(g / f);
    for p in [&s.points[0], &s.points[2]] {
        assert_eq!(p.value.poly.eval(&Q::int(0)), p.value.poly.eval(&Q::int(0)));
        let mut r = p.value.clone();
        r.refine(&q(1, 1_000_000_000));
        let mid = (&r.lo + &r.hi) * q(1, 2);
        let err = (&(&mid * &mid) - &w2).abs();
        assert!(err < q(1, 100_000_000), "ω² = −g/f");
    }
    // Stable between ω₋ and ω₊ (ω ≠ 0), unstable outside: "R < 0 in (−∞, ω₋) ∪ (ω₊, ∞)".
    let labels: Vec<bool> = s.intervals.iter().map(|i| i.stable).collect();
    assert_eq!(labels, vec![false, true, true, false]);
    // Both critical points are Hopf points (the third eigenvalue −M₂/M₃ < 0) with l₁ > 0,
    // the same at ω± (the symmetry (ν₁, ν₂, ν₃) ↦ (−ν₁, ν₂, −ν₃) of eq. (6) at u₁ = u₃ = 0).
    assert_eq!(a.hopf.len(), 2);
    let l1: Vec<f64> = a
        .hopf
        .iter()
        .map(|h| {
            let hp = h.hopf.as_ref().expect("a Hopf point");
            assert!(hp.omega0 > 0.0 && hp.others.len() == 1 && hp.others[0].re < 0.0);
            let ex = h.exact.as_ref().expect("asked").as_ref().expect("decided");
            // The float l₁ inside the exact enclosure (to 1e-10 relative).
            let (lo, hi) = (ex.lo.to_f64(), ex.hi.to_f64());
            assert!(hi - lo <= 1e-12 * lo.abs(), "a tight enclosure");
            assert!(
                close(hp.l1, ex.value(), 1e-10),
                "{} vs {}",
                hp.l1,
                ex.value()
            );
            assert_eq!(ex.sign, 1);
            hp.l1
        })
        .collect();
    assert!(close(l1[0], l1[1], 1e-12), "{l1:?}");
    assert!(l1[0] > 0.0);
}

trait ToF64 {
    fn to_f64(&self) -> f64;
}
impl ToF64 for Q {
    fn to_f64(&self) -> f64 {
        num_traits::ToPrimitive::to_f64(self).expect("finite")
    }
}

#[test]
fn l1_scales_as_lambda_to_the_minus_two() {
    // Exactly: with ν = Λa and u = Λũ, eq. (6) in a is eq. (6) at Λ = 1 (A and Ξ are free of
    // Λ, and Λ⁻¹ν₂ν₃ = Λa₂a₃): f(Λa; Λũ, Λ) = Λ f(a; ũ, 1).
    let e = controlled();
    let sym = |n: &str| e.spec().symbols.var_named(n).expect("symbol");
    let big = sym("Lambda");
    let scaled = |v: omni::core::algebra::Var| -> Option<RatFunc> {
        let n = &e.spec().symbols.get_var(v).name;
        (e.spec().is_pseudovelocity_var(v) || ["u1", "u2", "u3"].contains(&n.as_str()))
            .then(|| &RatFunc::var(big) * &RatFunc::var(v))
    };
    for f in e.acceleration().expect("ν̇ is formed") {
        let lhs = f.subs(&scaled).expect("polynomial substitution");
        let at_one = f.subs(&|v| (v == big).then(RatFunc::one)).expect("Λ = 1");
        assert_eq!(lhs, &RatFunc::var(big) * &at_one);
    }
    // So J is the same at corresponding points, B scales by 1/Λ and C by 1/Λ², and with
    // ⟨q, q⟩ = 1 in both, l₁(Λ) = l₁(1)/Λ²: its sign does not depend on Λ.
    let base = analyse(q(1, 10), q(1, 1), q(2, 1), q(1, 5), false);
    let l1_1 = base.hopf[1].hopf.as_ref().expect("Hopf").l1;
    for big_lambda in [q(1, 3), q(2, 1), q(7, 2)] {
        let a = analyse(q(1, 10), big_lambda.clone(), q(2, 1), q(1, 5), false);
        let h = a.hopf[1].hopf.as_ref().expect("Hopf");
        let l = big_lambda.to_f64();
        assert!(
            close(h.l1 * l * l, l1_1, 1e-11),
            "Λ = {l}: {} vs {}",
            h.l1 * l * l,
            l1_1
        );
        // The critical ω± do not move; ω₀ does not change.
        assert!(close(a.hopf[1].parameter, base.hopf[1].parameter, 1e-15));
        assert!(close(
            h.omega0,
            base.hopf[1].hopf.as_ref().expect("Hopf").omega0,
            1e-12
        ));
    }
}

/// The S = diag(−1, 1, −1) symmetry of eq. (6) at u₁ = u₃ = 0, exactly: f(Sν) = S f(ν). S is
/// orthogonal and maps the Hopf point at ω₊ to the one at ω₋, so l₁ (with ⟨q, q⟩ = 1) is the
/// same at both.
#[test]
fn the_reflection_maps_omega_plus_to_omega_minus() {
    let e = controlled();
    let sign = [-1, 1, -1];
    let reflect = |v: omni::core::algebra::Var| -> Option<RatFunc> {
        let n = e.spec().symbols.get_var(v).name.as_str();
        if n == "u1" || n == "u3" {
            return Some(RatFunc::zero());
        }
        (0..3)
            .find(|&k| e.spec().nu(k) == v)
            .map(|k| RatFunc::var(v).scale(&Q::int(sign[k])))
    };
    let at_zero = |v: omni::core::algebra::Var| -> Option<RatFunc> {
        let n = e.spec().symbols.get_var(v).name.as_str();
        (n == "u1" || n == "u3").then(RatFunc::zero)
    };
    for k in 0..3 {
        let lhs = e.acceleration().expect("ν̇ is formed")[k]
            .subs(&reflect)
            .expect("substitution");
        let rhs = e.acceleration().expect("ν̇ is formed")[k]
            .subs(&at_zero)
            .expect("substitution")
            .scale(&Q::int(sign[k]));
        assert_eq!(lhs, rhs);
    }
}

/// f(λ, ρ, σ) of eq. (7), exactly, from the Hurwitz determinant on the family.
fn f_coefficients() -> Vec<(i32, i32, i32, f64)> {
    let (st, _) = rotary();
    let fam = st
        .families
        .iter()
        .find(|f| f.curve.is_some())
        .expect("rotary");
    let lin = st.linearize(controlled(), fam).expect("steady");
    let omega = st.symbols.var_named("omega").expect("omega");
    let f = lin.hurwitz[1].numer().coefficient(omega, 2);
    let sym = |n: &str| st.symbols.var_named(n).expect("symbol");
    let (l, r, s) = (sym("lambda"), sym("rho"), sym("sigma"));
    f.terms()
        .iter()
        .map(|(m, c)| {
            (
                m.exponent(l),
                m.exponent(r),
                m.exponent(s),
                num_traits::ToPrimitive::to_f64(c).expect("small"),
            )
        })
        .collect()
}

/// Halton's radical inverse of k in base b.
fn halton(mut k: u64, b: u64) -> f64 {
    let (mut x, mut w) = (0.0, 1.0);
    while k > 0 {
        w /= b as f64;
        x += w * (k % b) as f64;
        k /= b;
    }
    x
}

#[derive(Debug, Default)]
struct Sweep {
    points: usize,
    outside: usize,
    certified_positive: usize,
    not_positive: Vec<(f64, f64, f64, f64)>,
    min: (f64, [f64; 3]),
    max: (f64, [f64; 3]),
    worst_disagreement: f64,
    worst_at: [f64; 3],
}

/// The domain f(λ, ρ, σ) < 0 (Λ = 1 by the scaling, σ ≥ 0 since only σ² enters), covered
/// whole by the map (L, θ, τ) ∈ (0, L*) × [0, π/2] × (0, 1) → (λ, ρ, σ): with L = λ²,
/// (ρ², σ²) = r(cos θ, sin θ), f is a quadratic a₀ + a₁r + a₂r² along the ray, negative
/// between its roots r₁ < r₂, and r = r₁ + τ(r₂ − r₁). L* = 3/2 − √2 is the largest L with
/// a point of the domain (tests/section3.rs). Points: Halton (bases 2, 3, 5) from index 1; a
/// ray with no negative part is counted outside. Each point is rounded to multiples of 1/4096
/// (a point that rounding takes out of the domain has no critical points and is counted
/// outside), its Hopf points are found exactly, and l₁'s sign is certified by the exact
/// enclosure at ω₊ (ω₋ is the same by the reflection).
fn sweep(n: u64) -> Sweep {
    let f = f_coefficients();
    let l_star = 1.5 - 2f64.sqrt();
    let mut out = Sweep {
        min: (f64::INFINITY, [0.0; 3]),
        max: (f64::NEG_INFINITY, [0.0; 3]),
        ..Sweep::default()
    };
    for k in 1..=n {
        let big_l = l_star * halton(k, 2);
        let theta = std::f64::consts::FRAC_PI_2 * halton(k, 3);
        let tau = halton(k, 5);
        let (c, s) = (theta.cos(), theta.sin());
        // f along the ray: Σ coef·L^{i/2}·s^{j/2}·t^{k/2} with s = r c, t = r s.
        let mut a = [0.0f64; 3];
        for &(i, j, kk, coef) in &f {
            let deg = ((j + kk) / 2) as usize;
            a[deg] += coef * big_l.powi(i / 2) * c.powi(j / 2) * s.powi(kk / 2);
        }
        let disc = a[1] * a[1] - 4.0 * a[0] * a[2];
        out.points += 1;
        if !(disc > 0.0 && a[1] < 0.0) {
            out.outside += 1;
            continue;
        }
        let (r1, r2) = (
            (-a[1] - disc.sqrt()) / (2.0 * a[2]),
            (-a[1] + disc.sqrt()) / (2.0 * a[2]),
        );
        let r = r1 + tau * (r2 - r1);
        let (lambda, rho, sigma) = (big_l.sqrt(), (r * c).sqrt(), (r * s).sqrt());
        // Rationals with small denominators keep the exact arithmetic small: 1/4096 steps.
        let exact = |x: f64| Q::from_i128((x * 4096.0).round() as i128, 4096);
        let an = analyse(exact(lambda), Q::int(1), exact(rho), exact(sigma), false);
        let hopf: Vec<_> = an.hopf.iter().collect();
        if hopf.len() != 2 {
            // Rounding put the point on the boundary side: no critical points.
            out.outside += 1;
            continue;
        }
        let (st, t) = rotary();
        let l1_float: Vec<f64> = hopf
            .iter()
            .map(|h| h.hopf.as_ref().expect("a Hopf point").l1)
            .collect();
        // The exact enclosure at ω₊.
        let plus = &hopf[1];
        let fam = st
            .families
            .iter()
            .find(|f| f.curve.is_some())
            .expect("rotary");
        let curve = fam.curve.as_ref().expect("curve");
        let vals = [
            ("lambda", exact(lambda)),
            ("Lambda", Q::int(1)),
            ("rho", exact(rho)),
            ("sigma", exact(sigma)),
        ];
        let fixed = |v: omni::core::algebra::Var| -> Option<RatFunc> {
            if v == curve.parameter {
                return None;
            }
            let name = st.symbols.get_var(v).name.as_str();
            if let Some((_, x)) = vals.iter().find(|(n, _)| *n == name) {
                return Some(RatFunc::from(x.clone()));
            }
            st.given
                .iter()
                .chain(std::iter::once(&(curve.input, curve.input_value.clone())))
                .find(|(g, _)| g.same_symbol(v))
                .map(|(_, e)| e.clone())
        };
        let state: Vec<RatFunc> = curve
            .point
            .iter()
            .map(|e| {
                let mut e = e.clone();
                for _ in 0..3 {
                    e = e.subs(&fixed).expect("no division by zero");
                }
                e
            })
            .collect();
        let ex = omni::core::analysis::lyapunov::exact_first_lyapunov(
            t,
            &st.symbols,
            curve.parameter,
            &state,
            &fixed,
            &plus.critical.value,
        )
        .expect("decided");
        let v = ex.value();
        let dis = ((l1_float[1] - v).abs() / v.abs()).max((l1_float[0] - v).abs() / v.abs());
        if dis > out.worst_disagreement {
            out.worst_disagreement = dis;
            out.worst_at = [lambda, rho, sigma];
        }
        if ex.sign > 0 {
            out.certified_positive += 1;
        } else {
            out.not_positive.push((lambda, rho, sigma, v));
        }
        if v < out.min.0 {
            out.min = (v, [lambda, rho, sigma]);
        }
        if v > out.max.0 {
            out.max = (v, [lambda, rho, sigma]);
        }
    }
    out
}

#[test]
fn l1_is_positive_on_the_domain_f_negative() {
    // The paper: "L₁ is positive in the entire domain f(λ, ρ, σ) < 0". 40 Halton points of
    // the map above; each sign certified exactly. The figures are recorded in docs/paper.md
    // (with the 2 000-point run of `l1_sweep_report`).
    let s = sweep(40);
    eprintln!("{s:?}");
    assert!(s.not_positive.is_empty(), "{:?}", s.not_positive);
    assert!(s.certified_positive >= 30, "{s:?}");
    assert!(s.worst_disagreement < 1e-10, "{s:?}");
}

#[test]
#[ignore = "the long run recorded in docs/paper.md: cargo test --test lib -- --ignored l1_sweep_report --nocapture"]
fn l1_sweep_report() {
    let s = sweep(2000);
    println!("{s:#?}");
    assert!(s.not_positive.is_empty());
    // The float l₁ loses digits far out in the domain (λ → 0, ρ and σ in the thousands,
    // l₁ ~ 1e-22): 1.8e-10 relative at worst in the run of docs/paper.md.
    assert!(s.worst_disagreement < 1e-9);
}

/// Bilinear cross product (no conjugation): a null vector of a rank-2 3×3 matrix with rows
/// r₀, r₁ is r₀ × r₁.
fn cross(a: [Complex<f64>; 3], b: [Complex<f64>; 3]) -> [Complex<f64>; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[test]
fn l1_agrees_with_a_centre_manifold_reduction_from_the_printed_equations() {
    // An independent computation at λ = 1/10, Λ = 3/2, ρ = 2, σ = 1/5, u₁ = u₃ = 0: eq. (6) and
    // the steady motion written by hand from the paper (no symbolic core), the real Jordan
    // basis (Re q, −Im q, e₃) with q from a cross product, the quadratic centre manifold
    // z = h(y) solved by hand, and Guckenheimer–Holmes' formula for the reduced planar
    // system; with y = (2 Re z, 2 Im z) and ⟨q, q⟩ = 1, l₁ = 4a/ω₀.
    let (lam, big, rho, sig) = (0.1f64, 1.5f64, 2.0f64, 0.2f64);
    let an = analyse(q(1, 10), q(3, 2), q(2, 1), q(1, 5), false);
    let omega = an.hopf[1].parameter;
    let lib_l1 = an.hopf[1].hopf.as_ref().expect("Hopf").l1;
    let l2 = lam * lam;
    let k = rho * rho + 2.0 * sig * sig;
    let a = DMatrix::from_row_slice(
        3,
        3,
        &[
            1.0 + l2,
            0.0,
            -rho * l2,
            0.0,
            1.0 + 2.0 * l2,
            0.0,
            -rho * l2,
            0.0,
            1.0 + k * l2,
        ],
    );
    let xtx = DMatrix::from_row_slice(3, 3, &[1.0, 0.0, -rho, 0.0, 2.0, 0.0, -rho, 0.0, k]);
    let ainv = a.clone().try_inverse().expect("A > 0");
    // The steady rotation: p = Λρ⁻¹(ρ² + 2σ²)ω, r = 2Λσ²/ρ, ν₃ = Λω, u₂ = Λ(kω² + 4σ²)/ρ.
    let nu = [
        big * k * omega / rho,
        2.0 * big * sig * sig / rho,
        big * omega,
    ];
    let u2 = big * (k * omega * omega + 4.0 * sig * sig) / rho;
    let field = |v: &[f64; 3]| {
        let rhs = omni::nalgebra::DVector::from_vec(vec![
            v[1] * v[2] / big - (xtx[(0, 0)] * v[0] + xtx[(0, 2)] * v[2]),
            -v[0] * v[2] / big + u2 - 2.0 * v[1],
            -(xtx[(2, 0)] * v[0] + xtx[(2, 2)] * v[2]),
        ]);
        &ainv * rhs
    };
    assert!(field(&nu).norm() < 1e-12, "steady");
    let d = DMatrix::from_row_slice(
        3,
        3,
        &[0.0, nu[2], nu[1], -nu[2], 0.0, -nu[0], 0.0, 0.0, 0.0],
    );
    let j = &ainv * (d / big - &xtx);
    let bil = |x: &[f64], y: &[f64]| -> [f64; 3] {
        let v = omni::nalgebra::DVector::from_vec(vec![
            (x[1] * y[2] + x[2] * y[1]) / big,
            -(x[0] * y[2] + x[2] * y[0]) / big,
            0.0,
        ]);
        let w = &ainv * v;
        [w[0], w[1], w[2]]
    };
    let spectrum = eigenvalues(&j).expect("eigenvalues");
    let w0 = spectrum.iter().map(|z| z.im).fold(0.0, f64::max);
    let l3 = spectrum
        .iter()
        .find(|z| z.im.abs() < 1e-12)
        .expect("a real eigenvalue")
        .re;
    let row = |m: &DMatrix<f64>, s: Complex<f64>, i: usize| -> [Complex<f64>; 3] {
        let mut r = [Complex::new(0.0, 0.0); 3];
        for c in 0..3 {
            r[c] = Complex::new(m[(i, c)], 0.0) - if i == c { s } else { Complex::new(0.0, 0.0) };
        }
        r
    };
    let qv = cross(
        row(&j, Complex::new(0.0, w0), 0),
        row(&j, Complex::new(0.0, w0), 1),
    );
    let norm = qv.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    let qv: Vec<Complex<f64>> = qv.iter().map(|z| z / norm).collect();
    let e3 = cross(
        row(&j, Complex::new(l3, 0.0), 0),
        row(&j, Complex::new(l3, 0.0), 1),
    );
    let t = DMatrix::from_fn(3, 3, |r, c| match c {
        0 => qv[r].re,
        1 => -qv[r].im,
        _ => e3[r].re,
    });
    let tinv = t.clone().try_inverse().expect("a basis");
    // g[i][j][k] = (T⁻¹ · ½B(t_j, t_k))_i.
    let mut g = [[[0.0f64; 3]; 3]; 3];
    for jj in 0..3 {
        for kk in 0..3 {
            let tj: Vec<f64> = t.column(jj).iter().copied().collect();
            let tk: Vec<f64> = t.column(kk).iter().copied().collect();
            let b = bil(&tj, &tk);
            for i in 0..3 {
                g[i][jj][kk] = 0.5 * (0..3).map(|m| tinv[(i, m)] * b[m]).sum::<f64>();
            }
        }
    }
    // The centre manifold z = h20 y0² + h11 y0y1 + h02 y1².
    let m = DMatrix::from_row_slice(
        3,
        3,
        &[-l3, w0, 0.0, -2.0 * w0, -l3, 2.0 * w0, 0.0, -w0, -l3],
    );
    let rhs = omni::nalgebra::DVector::from_vec(vec![g[2][0][0], 2.0 * g[2][0][1], g[2][1][1]]);
    let h = m.lu().solve(&rhs).expect("λ₃ ≠ 0");
    let (h20, h11, h02) = (h[0], h[1], h[2]);
    let (fxx, fxy, fyy) = (2.0 * g[0][0][0], 2.0 * g[0][0][1], 2.0 * g[0][1][1]);
    let (gxx, gxy, gyy) = (2.0 * g[1][0][0], 2.0 * g[1][0][1], 2.0 * g[1][1][1]);
    let fxxx = 12.0 * g[0][0][2] * h20;
    let fxyy = 4.0 * (g[0][0][2] * h02 + g[0][1][2] * h11);
    let gxxy = 4.0 * (g[1][0][2] * h11 + g[1][1][2] * h20);
    let gyyy = 12.0 * g[1][1][2] * h02;
    let gh = (fxxx + fxyy + gxxy + gyyy) / 16.0
        + (fxy * (fxx + fyy) - gxy * (gxx + gyy) - fxx * gxx + fyy * gyy) / (16.0 * w0);
    let l1 = 4.0 * gh / w0;
    assert!(close(l1, lib_l1, 1e-10), "{l1} vs {lib_l1}");
    assert!(l1 > 0.0);
}

#[test]
fn bisection_on_the_numeric_label_finds_the_exact_critical_point() {
    // Along the rotary family at λ = 1/10, Λ = 1, ρ = 2, σ = 1/5 (u₂ and ν as the paper's
    // functions of ω), the numeric label changes where the algebra puts ω₊.
    let (lam, rho, sig) = (0.1f64, 2.0f64, 0.2f64);
    let an = analyse(q(1, 10), q(1, 1), q(2, 1), q(1, 5), false);
    let exact_plus = an.hopf[1].parameter;
    let (_, t) = rotary();
    let k = rho * rho + 2.0 * sig * sig;
    let label = |omega: f64| -> Result<Stability, EigenError> {
        let u2 = (k * omega * omega + 4.0 * sig * sig) / rho;
        let vals = [
            ("lambda", lam),
            ("Lambda", 1.0),
            ("rho", rho),
            ("sigma", sig),
            ("u1", 0.0),
            ("u2", u2),
            ("u3", 0.0),
        ];
        let bound = t
            .bind(&|n| vals.iter().find(|(k, _)| *k == n).map(|(_, v)| *v))
            .expect("bound");
        let nu = [k * omega / rho, 2.0 * sig * sig / rho, omega];
        let at = bound.at(&nu);
        let j = DMatrix::from_row_slice(3, 3, &at.jacobian);
        Ok(stability(&eigenvalues(&j)?))
    };
    assert_eq!(label(0.5 * exact_plus), Ok(Stability::AsymptoticallyStable));
    assert_eq!(label(2.0 * exact_plus), Ok(Stability::Unstable));
    let (lo, hi) = bisect_label(&label, 0.5 * exact_plus, 2.0 * exact_plus, 1e-13)
        .expect("eigenvalues")
        .expect("a change of label");
    // The label is "critical" within the axis tolerance, so the change is located to about
    // that tolerance over the slope of Re μ(ω) (2e-7 here, ω₊ ≈ 9.236).
    assert!(
        (lo - exact_plus).abs() < 1e-6 && (hi - exact_plus).abs() < 1e-6,
        "{lo} {hi} {exact_plus}"
    );
}

#[test]
fn a_missing_parameter_value_is_a_typed_error() {
    use omni::core::analysis::{AnalysisError, InputError};
    use omni::numeric::family::FamilyError;
    let values = [("lambda", q(1, 10)), ("Lambda", q(1, 1)), ("rho", q(2, 1))];
    match prepared().analyse(&values, false) {
        Err(FamilyError::Analysis(AnalysisError::Point(InputError::Missing { name }))) => {
            assert_eq!(name, "sigma")
        }
        other => panic!("expected a missing value, got {other:?}"),
    }
}
