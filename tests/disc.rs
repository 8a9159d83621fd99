//! The rolling disc (`rolling-disc`, issue 10, item 5: leaning bodies): its equations checked by
//! the second derivation, the energy integral, the steady motions in the lean θ (upright
//! straight rolling and steady turning at a constant lean), the linearization at the upright
//! straight rolling against the classical stability condition, and the invariant measure
//! cos²θ found in the shape coordinate.

use crate::common::{formula, matrix, oracle_agrees, snapshot};
use omni::core::algebra::{Format, RatFunc};
use omni::core::analysis::{linearize, steady::steady};
use omni::models::RollingDisc;
use omni::{Equations, NonholonomicModel};
use omni_core::mechanics::{shape_measure, IntegralKind, ShapeMeasureSearch};

fn f(eq: &Equations, text: &str) -> RatFunc {
    formula(&eq.spec().symbols, text)
}

/// A and F by hand. With ω₃ = ψ̇ + φ̇ sin θ the velocity of the centre is
/// Ġ = −Rω₃t − Rθ̇n, so T* = ((K + mR²)θ̇² + Kφ̇²cos²θ + (J + mR²)ω₃²)/2; the derivation must
/// give its Hessian, and the Lagrange derivation with multipliers the same A and F.
#[test]
fn rolling_disc_agrees_with_the_lagrange_derivation() {
    let e = RollingDisc::equations();
    oracle_agrees(e);
    // A and F depend on the lean alone (heading, position and spin are symmetries).
    let shape = omni::core::analysis::shape::closed_shape(e).expect("closed");
    assert_eq!(shape, [3]);
    let s = &e.spec().symbols;
    assert_eq!(
        e.mass_matrix(),
        &matrix(
            s,
            &[
                &["K + m*R^2", "0", "0"],
                &[
                    "0",
                    "K*cos(theta)^2 + (J + m*R^2)*sin(theta)^2",
                    "(J + m*R^2)*sin(theta)",
                ],
                &["0", "(J + m*R^2)*sin(theta)", "J + m*R^2"],
            ],
        )
    );
    // Gravity's moment mgR sin θ, the gyroscopic coupling of turning and spin, the
    // centrifugal term; the lean rate couples the other two.
    let rhs = [
        "(J + m*R^2 - K)*cos(theta)*sin(theta)*w_phi^2 + (J + m*R^2)*cos(theta)*w_phi*w_psi \
         + m*g*R*sin(theta)",
        "w_theta*(2*(K - J - m*R^2)*cos(theta)*sin(theta)*w_phi - J*cos(theta)*w_psi)",
        "-(J + 2*m*R^2)*cos(theta)*w_theta*w_phi",
    ];
    for (k, text) in rhs.iter().enumerate() {
        assert_eq!(e.rhs()[k], f(e, text), "F[{k}]");
    }
    assert_eq!(
        e.mass_matrix().determinant(),
        f(e, "K*(K + m*R^2)*(J + m*R^2)*cos(theta)^2")
    );
    snapshot!("vehicle-rolling-disc", omni::report::text(e));
    let model = RollingDisc {
        m: 1.5,
        radius: 0.3,
        diametral: 0.04,
        axial: 0.07,
        g: 9.8,
    };
    crate::numeric::check_generated(&model, 41, 32);
}

#[test]
fn rolling_disc_conserves_kinetic_plus_potential_energy() {
    let e = RollingDisc::equations();
    let h = f(
        e,
        "((K + m*R^2)*w_theta^2 + K*cos(theta)^2*w_phi^2 \
         + (J + m*R^2)*(w_psi + sin(theta)*w_phi)^2)/2 + m*g*R*cos(theta)",
    );
    let energy = e
        .first_integrals()
        .iter()
        .find(|i| i.kind == IntegralKind::Energy)
        .expect("the energy is an integral");
    assert!(energy.derivative.is_zero());
    assert_eq!(energy.expr, h);
    assert!(e.time_derivative(&h).expect("a time derivative").is_zero());
    // Without U it is not: gravity does work on the lean.
    assert!(!e
        .time_derivative(&(&h - &f(e, "m*g*R*cos(theta)")))
        .expect("a time derivative")
        .is_zero());
}

/// `omni steady rolling-disc`, without a relation: the upright straight rolling (θ = 0,
/// w_θ = w_φ = 0, w_ψ free) and the steady turning at a constant lean, where F₁ = 0 reads, in
/// the spin ω₃ = w_ψ + w_φ sin θ about the axis and the turning rate Ω = w_φ,
/// (J + mR²)ω₃Ω cos θ − KΩ² sin θ cos θ + mgR sin θ = 0 — the classical relation of a disc
/// rolling on a circle (Neimark & Fufaev 1972, ch. III; O'Reilly 1996, the steady motions):
/// given θ₀ and Ω ≠ 0 it fixes the spin. For small θ and forward rolling (ψ̇ < 0,
/// since ẋ = −R cos φ ψ̇) a disc leaning to its left (θ > 0) turns left (Ω > 0).
#[test]
fn steady_motions_of_the_rolling_disc() {
    let e = RollingDisc::equations();
    let st = steady(e, "", "").expect("solved");
    let s = &st.symbols;
    let var = |n: &str| s.var_named(n).unwrap_or_else(|| panic!("{n}"));
    let (w_phi, w_psi) = (var("w_phi"), var("w_psi"));
    // The upright straight rolling, any spin.
    let upright = st
        .families
        .iter()
        .find(|f| f.free == [w_psi] && f.shape[0].cos == RatFunc::one() && f.shape[0].sin.is_zero())
        .expect("the upright straight rolling");
    assert!(upright.relations.is_empty() && upright.implicit_relations.is_empty());
    assert!(upright.point[0].is_zero() && upright.point[1].is_zero());
    assert_eq!(upright.point[2], formula(s, "w_psi"));
    // The steady turning: w_θ = 0, θ and Ω = w_φ free, the spin from the relation.
    let turning = st
        .families
        .iter()
        .find(|f| f.free.contains(&w_phi) && f.shape[0].sin == formula(s, "sin(theta)"))
        .expect("a two-parameter family of steady turnings");
    assert!(turning.relations.is_empty() && turning.implicit_relations.is_empty());
    assert!(turning.point[0].is_zero());
    let omega3 = &turning.point[2] + &(&turning.point[1] * &f(e, "sin(theta)"));
    let classical = &(&(&f(e, "(J + m*R^2)*cos(theta)*w_phi") * &omega3)
        - &f(e, "K*w_phi^2*sin(theta)*cos(theta)"))
        + &f(e, "m*g*R*sin(theta)");
    assert!(classical.is_zero(), "{classical:?}");
    assert_eq!(
        turning.point[2],
        f(
            e,
            "((K - J - m*R^2)*cos(theta)*sin(theta)*w_phi^2 - m*g*R*sin(theta))\
             /((J + m*R^2)*cos(theta)*w_phi)"
        )
    );
    // Every family is a steady motion: F vanishes there (`linearize` checks it).
    for family in &st.families {
        let _ = st.linearize(e, family).expect("a steady motion");
    }
    snapshot!(
        "vehicle-rolling-disc-steady",
        omni::report::text_steady(e, &st)
    );
}

/// The upright straight rolling w_ψ = ω. The system is conservative, so the linear
/// approximation can only be neutral or unstable: det(μA − B) = μ²(J + mR²)·r(μ) with the
/// reduced r(μ) = K(K + mR²)μ² + J(J + mR²)ω² − mgRK even in μ. Its roots are imaginary
/// (neutral) exactly when ω² > KmgR/(J(J + mR²)), the classical condition
/// ω² > AmgR/(C(C + mR²)) with A = K, C = J (Neimark & Fufaev, *Dynamics of Nonholonomic
/// Systems*, 1972, ch. III; O'Reilly, Nonlinear Dyn. 10, 1996, 287–305); for the uniform thin
/// disc (K = mR²/4, J = mR²/2) ω² > g/(3R). Below it one root is real and positive: unstable.
/// omni's Liénard–Chipart conditions are those of asymptotic stability, which no conservative
/// system has (Δ₁ = 0): the condition `0 > 0` is violated, and the report says that no
/// asymptotic stability is proved and that roots on the imaginary axis are a critical case —
/// not "unstable" (which it said for every ω before `Linearization::unstable`): no coefficient
/// is provably negative for a free ω. At rest (ω = 0) the constant term is −mgRK < 0 and the
/// report says unstable: the upright disc at rest falls.
#[test]
fn upright_rolling_linearization_and_the_classical_stability_condition() {
    let e = RollingDisc::equations();
    let lin = linearize(e, "theta = 0, w_theta = 0, w_phi = 0, w_psi = omega").expect("steady");
    let s = &lin.symbols;
    // State (θ, w_θ, w_φ, w_ψ): two zero roots, both from the kernel of B — the change of the
    // spin ω, and the tangent mgR·δθ + (J + mR²)ω·δw_φ = 0 of the steady turnings that branch
    // off the upright rolling.
    assert_eq!((lin.zero_roots, lin.kernel_dimension), (2, 2));
    assert!(lin.kernel_steady && !lin.has_jordan_block());
    assert_eq!(
        RatFunc::from(lin.positive_factor.clone()),
        formula(s, "J + m*R^2")
    );
    assert_eq!(
        RatFunc::from(lin.reduced.clone()),
        formula(s, "K*(K + m*R^2)*mu^2 + J*(J + m*R^2)*omega^2 - m*g*R*K")
    );
    let mu = lin.mu;
    assert!(lin.reduced.coefficient(mu, 1).is_zero());
    // The neutral condition: the constant term over the positive leading one.
    let c0 = RatFunc::from(lin.reduced.coefficient(mu, 0));
    assert_eq!(
        &c0 / &formula(s, "J*(J + m*R^2)"),
        formula(s, "omega^2 - K*m*g*R/(J*(J + m*R^2))")
    );
    // The uniform thin disc: ω² > g/(3R).
    let uniform = c0
        .subs(&|v| {
            if s.var_named("K") == Some(v) {
                Some(formula(s, "m*R^2/4"))
            } else if s.var_named("J") == Some(v) {
                Some(formula(s, "m*R^2/2"))
            } else {
                None
            }
        })
        .expect("a polynomial");
    assert_eq!(uniform, formula(s, "m^2*R^3/4*(3*R*omega^2 - g)"));
    // What the report says: the asymptotic conditions, the first the neutral condition, and
    // a violated one (Δ₁ = 0 of a polynomial even in μ).
    assert_eq!(
        lin.conditions,
        [
            formula(s, "J*(J + m*R^2)*omega^2 - m*R*K*g"),
            RatFunc::zero()
        ]
    );
    assert!(lin.violated);
    assert!(!lin.unstable, "neutral above the critical speed");
    assert!(lin.hurwitz.iter().all(RatFunc::is_zero));
    let rest = linearize(e, "theta = 0, w_theta = 0, w_phi = 0, w_psi = 0").expect("steady");
    assert!(rest.unstable, "the upright disc at rest falls");
    snapshot!(
        "vehicle-rolling-disc-linearization",
        omni::report::text_linearization(e, &lin, Format::Unicode, None)
    );
}

/// The shape-measure search finds ρ = cos²θ in (θ, w_θ, w_φ, w_ψ): no power of |ν_k|, and
/// div(ρX)/ρ = 0 exactly. The density is det A up to the constant K(K + mR²)(J + mR²), so the
/// measure is dθ d³p* with p* = Aν the momenta — the phase volume of Liouville's theorem,
/// which the constraints happen not to spoil here (Borisov & Mamaev, "Rolling of a rigid body
/// on a plane and sphere. Hierarchy of dynamics", Regul. Chaotic Dyn. 7, 2002, 177–200: a body
/// of revolution rolling on a plane has an invariant measure). Checked independently: the
/// divergence Σ ∂ν̇_k/∂ν_k = 2w_θ tan θ (θ̇ = w_θ does not depend on θ) cancels
/// d(ln cos²θ)/dt = −2w_θ tan θ.
#[test]
fn the_rolling_disc_has_the_invariant_measure_cos_squared_lean() {
    let e = RollingDisc::equations();
    let Some(ShapeMeasureSearch::Found(m)) = shape_measure(e) else {
        panic!("a measure of the ansatz");
    };
    assert!(m.divergence.is_zero());
    assert!(m.exponents.iter().all(RatFunc::is_zero));
    let (cos, sin) = (f(e, "cos(theta)"), f(e, "sin(theta)"));
    let factors: Vec<RatFunc> = m.factors.iter().cloned().map(RatFunc::from).collect();
    assert_eq!(factors, [sin.clone(), cos.clone()]);
    assert_eq!(m.factor_exponents, [RatFunc::zero(), f(e, "2")]);
    assert_eq!(m.free_directions, 0);
    // The divergence by hand.
    let spec = e.spec();
    let divergence = spec
        .pseudovelocities
        .iter()
        .zip(e.acceleration().expect("ν̇ is formed"))
        .fold(RatFunc::zero(), |d, (&w, a)| &d + &a.diff_symbol(w));
    assert_eq!(divergence, f(e, "2*w_theta*sin(theta)/cos(theta)"));
    let rho = &cos * &cos;
    assert!(
        (&divergence + &(&e.time_derivative(&rho).expect("a time derivative") / &rho)).is_zero()
    );
    // Not the flat measure: ρ = 1 is not invariant.
    assert!(!divergence.is_zero());
}

/// The generated code of the uniform thin disc (m = R = 1, K = 1/4, J = 1/2, g = 9.8: the
/// threshold ω² = g/3, ω ≈ 1.81), integrated by a fixed-step Runge–Kutta scheme from a lean
/// of 0.01 rad: above the threshold the lean stays small, below it grows like e^{μt} with
/// μ² = (mgRK − J(J + mR²)ω²)/(K(K + mR²)) > 0 and the disc falls.
#[test]
fn the_uniform_disc_rolls_upright_above_the_threshold_and_falls_below_it() {
    let disc = RollingDisc {
        m: 1.0,
        radius: 1.0,
        diametral: 0.25,
        axial: 0.5,
        g: 9.8,
    };
    let largest_lean = |omega: f64| {
        // y = (x, y, φ, θ, ψ, w_θ, w_φ, w_ψ); rolling forward is w_ψ < 0.
        let mut y = [0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0, -omega];
        let h = 1e-3;
        let mut largest: f64 = 0.0;
        let rate = |y: &[f64; 8]| {
            let mut d = [0.0; 8];
            disc.state_derivative(y, &mut d);
            d
        };
        let step = |y: &[f64; 8], d: &[f64; 8], c: f64| {
            let mut z = *y;
            for (z, d) in z.iter_mut().zip(d) {
                *z += c * d;
            }
            z
        };
        for _ in 0..5000 {
            let k1 = rate(&y);
            let k2 = rate(&step(&y, &k1, h / 2.0));
            let k3 = rate(&step(&y, &k2, h / 2.0));
            let k4 = rate(&step(&y, &k3, h));
            for i in 0..8 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            largest = largest.max(y[3].abs());
            if largest > 1.0 {
                break;
            }
        }
        largest
    };
    // Linearly, Kδw_φ + Jωδθ is constant, so δθ oscillates about θ* = 0.01·c/(c − mgRK),
    // c = J(J + mR²)ω²: at twice the threshold (c = 4mgRK) between 0.01 and 0.0167.
    let threshold = (9.8f64 / 3.0).sqrt();
    let above = largest_lean(2.0 * threshold);
    assert!(above < 0.02, "{above}");
    let below = largest_lean(0.7 * threshold);
    assert!(below > 0.3, "{below}");
}
