//! Invariant measures with shape coordinates (issue 10, item 5): densities
//! ∏|f_j(s)|^{b_j} ∏|ν_k|^{a_k} of the system in (s, ν), found and proved exactly, or proved
//! absent within the ansatz (`omni_core::mechanics::measure`).

use omni::core::algebra::{Poly, RatFunc, Sign, Var};
use omni_core::mechanics::{derive, shape_measure, ShapeMeasureSearch, SpecBuilder};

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
    let det = eq.mass_matrix.determinant();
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
        let s = eq.spec.symbols.id(angle).expect("the angle");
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
