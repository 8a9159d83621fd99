//! Invariant measures with shape coordinates (issue 10, item 5): densities
//! ∏|f_j(s)|^{b_j} ∏|ν_k|^{a_k} of the system in (s, ν), found and proved exactly, or proved
//! absent within the ansatz (`omni_core::mechanics::measure`).

use omni::core::algebra::{divide, lcm, Poly, RatFunc, Sign, Var};
use omni_core::mechanics::{
    acceleration_terms, derive, shape_measure, shape_measure_within, ShapeMeasureSearch,
    SpecBuilder, SHAPE_MEASURE_TERMS,
};

/// A two-link planar arm without gravity, a holonomic system in the velocities ν = q̇:
/// Liouville's theorem in (q, p) with p = M(q)q̇ gives the density det M(q₂) in (q₂, q̇), the
/// classical check. The search must find exactly it: |det A|¹, no power of |ν_k|.
#[test]
fn liouville_density_of_a_holonomic_arm_is_det_a() {
    let spec = SpecBuilder::new("arm")
        .parameter("I1", Sign::Positive)
        .parameter("I2", Sign::Positive)
        .parameter("k", Sign::Positive)
        .coordinates(&["q1", "q2"])
        .pseudovelocities(&["w1", "w2"])
        .kinematics("q1", "w1")
        .kinematics("q2", "w2")
        .kinetic_energy(
            "(I1 + I2 + 2*k*cos(q2))/2*dot(q1)^2 + (I2 + k*cos(q2))*dot(q1)*dot(q2) \
             + I2/2*dot(q2)^2",
        )
        .build()
        .expect("a valid model");
    let eq = derive(&spec).expect("derived");
    let Some(ShapeMeasureSearch::Found(m)) = shape_measure(&eq) else {
        panic!("the Liouville density is found");
    };
    assert!(m.divergence.is_zero());
    assert_eq!(m.free_directions, 0);
    assert!(m.exponents.iter().all(RatFunc::is_zero));
    let det = eq.mass_matrix().determinant();
    let det = det.numer().primitive_integer().1;
    for (f, b) in m.factors.iter().zip(&m.factor_exponents) {
        let expected = if *f == det {
            RatFunc::one()
        } else {
            RatFunc::zero()
        };
        assert_eq!(*b, expected, "the exponent of {f:?}");
    }
    assert!(m.factors.contains(&det));
}

/// The models with shape coordinates hold no measure of the ansatz; each is proved (the linear
/// system for the exponents has no solution). The sleigh with a trailer and the sleigh on the
/// incline have attracting motions (asymptotically stable straight motion, the sleigh's slide
/// down the slope), which no invariant measure with a positive density allows.
#[test]
fn models_with_shape_coordinates_have_no_measure_of_the_ansatz() {
    for (name, angle, det_factor) in [
        ("sleigh-train-1", "psi1", true),
        ("sleigh-incline", "theta", false),
        ("omniwheel-incline", "theta", false),
    ] {
        let eq = (omni::models::find(name).expect("a built-in").equations)();
        let Some(ShapeMeasureSearch::Absent { factors }) = shape_measure(eq) else {
            panic!("{name}: no measure of the ansatz");
        };
        let s = eq.spec().symbols.id(angle).expect("the angle");
        let (cos, sin) = (Poly::var(Var::cos(s)), Poly::var(Var::sin(s)));
        assert!(factors.contains(&cos) && factors.contains(&sin));
        // det A depends on the hitch angle; on the incline A is constant.
        assert_eq!(factors.len(), if det_factor { 3 } else { 2 }, "{name}");
    }
}

/// Without shape coordinates the search is the one of ∏|ν_k|^{a_k} alone.
#[test]
fn without_shape_coordinates_there_is_no_shape_search() {
    for name in ["chaplygin-sleigh", "omniwheel", "regular-triangle"] {
        let eq = (omni::models::find(name).expect("a built-in").equations)();
        assert!(shape_measure(eq).is_none(), "{name}");
    }
}

/// The size of the canonical ν̇: every component's numerator and denominator.
fn canonical_terms(eq: &omni::Equations) -> usize {
    eq.acceleration()
        .expect("ν̇ is formed")
        .iter()
        .map(|a| a.numer().len() + a.denom().len())
        .sum()
}

/// The common denominator of the canonical ν̇: the lcm of its components' denominators.
fn common_denominator(eq: &omni::Equations) -> Poly {
    eq.acceleration()
        .expect("ν̇ is formed")
        .iter()
        .fold(Poly::one(), |d, a| lcm(&d, a.denom()))
}

/// The size guard: the search runs exactly up to its bound on the terms of the canonical ν̇,
/// and past it says so instead of claiming anything.
#[test]
fn the_search_past_its_size_bound_is_not_searched() {
    let eq = (omni::models::find("sleigh-train-1")
        .expect("a built-in")
        .equations)();
    let terms = acceleration_terms(eq).expect("ν̇ is formed");
    assert_eq!(terms, canonical_terms(eq));
    assert!(terms <= SHAPE_MEASURE_TERMS);
    assert_eq!(
        shape_measure_within(eq, terms - 1),
        Some(ShapeMeasureSearch::NotSearched {
            terms: Some(terms),
            bound: terms - 1
        })
    );
    assert!(matches!(
        shape_measure_within(eq, terms),
        Some(ShapeMeasureSearch::Absent { .. })
    ));
}

/// The two-trailer train (a canonical ν̇ of about 44 000 terms) is past the bound: not
/// searched, with its size, and the derivation report says so rather than "none of this form".
#[test]
fn the_two_trailer_train_is_not_searched() {
    let eq = omni::models::trains::two_trailers();
    let terms = acceleration_terms(eq).expect("ν̇ is formed");
    assert_eq!(terms, canonical_terms(eq));
    assert!(terms > 40_000, "{terms}");
    assert_eq!(
        shape_measure(eq),
        Some(ShapeMeasureSearch::NotSearched {
            terms: Some(terms),
            bound: SHAPE_MEASURE_TERMS
        })
    );
    let doc = omni::report::derivation::document(eq);
    let section = doc
        .section("shape_measure")
        .expect("the shape-measure section");
    let text = omni::report::text::section(&doc, section);
    assert!(
        text.contains(&format!(
            "not searched: ν̇ too large ({terms} terms, bound {SHAPE_MEASURE_TERMS})"
        )),
        "{text}"
    );
    assert!(!text.contains("none of this form"), "{text}");
}

/// ν̇ = A⁻¹F = adj(A)F/det A (issue 10, item 5): for every built-in the common denominator of
/// the canonical ν̇ divides det A exactly, in the ring of normal forms (no built-in's det A
/// forces a conjugate on the canonical form). The table of sizes is docs/vehicles.md's
/// (`examples/acceleration_size.rs`).
#[test]
fn the_common_denominator_of_every_builtin_divides_det_a() {
    for b in omni::models::builtin() {
        let eq = (b.equations)();
        let det = eq.mass_matrix().determinant();
        let d = common_denominator(eq);
        assert!(
            divide(det.numer(), &d).is_some(),
            "{}: D does not divide det A",
            b.name
        );
    }
}

/// The two-trailer train's det A has terms in sin ψ₁ sin ψ₂, so the sine-free denominator of
/// the canonical form is its norm: D does not divide det A, it divides the denominator of
/// det A's reciprocal (the factor the trigonometric normal form forces), and det A divides D.
#[test]
fn the_two_trailer_denominator_divides_the_normal_form_of_det_a() {
    let eq = omni::models::trains::two_trailers();
    let det = eq.mass_matrix().determinant();
    let d = common_denominator(eq);
    assert!(divide(det.numer(), &d).is_none());
    let forced = det.recip().expect("det A is not zero");
    assert!(divide(forced.denom(), &d).is_some());
    assert!(divide(&d, det.numer()).is_some());
}

/// A linear integral whose coefficients involve an input holds only while the input is
/// constant, says so, and is not divided by the input (which may vanish): for F = (v₂, u·v₂)
/// on a free particle in the plane, d/dt(u·v₁ − v₂) = 0 at constant u, and the integral is
/// −u·v₁ + v₂ (at u = 0 it is v₂, as it must be), not v₁ − v₂/u.
#[test]
fn an_integral_at_constant_inputs_says_so_and_does_not_divide_by_an_input() {
    use omni::core::algebra::Sign;
    use omni::core::mechanics::{derive, IntegralKind, SpecBuilder};
    let spec = SpecBuilder::new("gyro")
        .parameter("m", Sign::Positive)
        .input("u")
        .coordinates(&["x", "y"])
        .pseudovelocities(&["v1", "v2"])
        .kinematics("x", "v1")
        .kinematics("y", "v2")
        .kinetic_energy("(dot(x)^2 + dot(y)^2)/2")
        .force("x", "dot(y)")
        .force("y", "u*dot(y)")
        .build()
        .expect("a valid model");
    let eq = derive(&spec).expect("derives");
    let linear: Vec<_> = eq
        .first_integrals()
        .iter()
        .filter(|f| f.kind == IntegralKind::Linear)
        .collect();
    assert_eq!(linear.len(), 1);
    let s = &eq.spec().symbols;
    let want = [
        crate::common::formula(s, "-u"),
        crate::common::formula(s, "1"),
    ];
    assert_eq!(linear[0].coefficients, want);
    assert_eq!(linear[0].constant_inputs, vec![s.id("u").expect("u")]);
    let text = omni::report::text(&eq);
    assert!(text.contains("an integral while u is constant"), "{text}");
}
