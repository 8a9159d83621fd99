//! The derive as a user meets it: strict lints on the generated code, the `crate = ...`
//! override against a shadowing module, and the run-time `equations()` agreeing with the
//! compile-time derivation.
//!
//! rustc and clippy skip most lints in the output of a proc macro (it is an external macro), so
//! a `#[deny(...)]` around a derive proves little. The expansion of some models is therefore
//! also committed as ordinary source, `tests/expanded.rs`, compiled (and linted by clippy) under
//! strict lints in `tests/lib.rs`. The code generator lives in `omni-derive`, and so do the tests
//! of its expansion (`omni-derive/src/tests.rs`: the snapshot, and `tests/expanded.rs` kept
//! equal to the current expansion).

use omni::models::OmniVehicle;
use omni::NonholonomicModel;

#[test]
fn the_committed_expansion_runs() {
    use crate::expanded::StrictSleigh;
    let s = StrictSleigh {
        m: 2.0,
        a: 0.3,
        inertia: 0.5,
        wheel: 0.1,
        k: 2.0,
        r: 0.2,
        d: 0.1,
        g: 9.81,
        b: 0.7,
        c: 1.5,
        voltage: 1.0,
    };
    assert_eq!(s.validate(), Ok(()));
    // A ν̇ = F and det A = mass_determinant at random states (√2 keeps the exact comparison of
    // tests/numeric.rs out: it evaluates at rational points).
    let mut rng = crate::numeric::Lcg(5);
    for _ in 0..20 {
        let mut x = || (rng.next() % 4096) as f64 / 512.0 - 4.0;
        let q = StrictSleigh::config(&[x(), x(), x(), x()]);
        let nu = StrictSleigh::velocity(&[x(), x()]);
        let a = s.mass_matrix(&q);
        let f = s.rhs(&q, &nu);
        let acc = s.acceleration(&q, &nu);
        let residual = a * acc - f;
        assert!(residual.norm() <= 1e-10 * (1.0 + f.norm()), "A ν̇ = F");
        let det = s.mass_determinant(&q);
        assert!(
            (det - a.determinant()).abs() <= 1e-12 * (1.0 + det.abs()),
            "det A"
        );
    }
    let q = StrictSleigh::config(&[0.0, 0.0, 0.4, 0.0]);
    let nu = StrictSleigh::velocity(&[1.0, 0.5]);
    assert_eq!(s.try_acceleration(&q, &nu), Ok(s.acceleration(&q, &nu)));
    // The flat vector field: (q̇, ν̇) to the bit, checked and unchecked.
    let y = [0.0, 0.0, 0.4, 0.0, 1.0, 0.5];
    let (mut out, mut checked) = ([f64::NAN; 6], [f64::NAN; 6]);
    s.state_derivative(&y, &mut out);
    assert_eq!(s.try_state_derivative(&y, &mut checked), Ok(()));
    let (qdot, nudot) = (s.kinematics(&q, &nu), s.acceleration(&q, &nu));
    let want: Vec<f64> = qdot.iter().chain(nudot.iter()).copied().collect();
    assert_eq!(out.to_vec(), want);
    assert_eq!(checked, out);
    // r + d = 0 is a vanishing denominator of the kinematics.
    assert!(matches!(
        StrictSleigh { d: -0.2, ..s }.validate(),
        Err(omni::ParamError::Vanishes { .. })
    ));
    assert!(matches!(
        StrictSleigh { k: 0.0, ..s }.validate(),
        Err(omni::ParamError::Sign {
            assumption: omni::SignAssumption::NonZero,
            ..
        })
    ));
}

#[test]
fn run_time_equations_match_a_fresh_derivation() {
    // SOURCE is the description alone: the doc comments stay on the struct.
    assert!(
        !OmniVehicle::SOURCE.contains("# [doc"),
        "{}",
        OmniVehicle::SOURCE
    );
    let first: syn::DeriveInput = syn::parse_str(OmniVehicle::SOURCE).expect("parses");
    assert!(first.attrs.iter().all(|a| a.path().is_ident("model")));
    if let syn::Data::Struct(st) = &first.data {
        assert!(st
            .fields
            .iter()
            .all(|f| f.attrs.iter().all(|a| a.path().is_ident("param"))));
    }
    let fresh = omni::core::syntax::equations_from_source(OmniVehicle::SOURCE).expect("derives");
    assert_eq!(&fresh, OmniVehicle::equations());
}

/// `equations()` reads the validated description the compiler embedded (no front end at run
/// time); for every built-in derive model (variants included) it is exactly what the front end
/// and the derivation make of the original description.
#[test]
fn embedded_description_gives_the_equations_of_the_original_one() {
    let mut checked = Vec::new();
    for b in omni::models::builtin() {
        if b.type_name.is_empty() {
            continue; // A layout built at run time: no derive, nothing embedded.
        }
        let fresh = omni::core::syntax::equations_from_source(b.source).expect("derives");
        assert_eq!((b.equations)(), &fresh, "{}", b.name);
        checked.push(b.name);
    }
    // Every derive built-in of the registry, however many there are.
    let derive_builtins = omni::models::builtin()
        .iter()
        .filter(|b| !b.type_name.is_empty())
        .count();
    assert!(derive_builtins > 0);
    assert_eq!(checked.len(), derive_builtins, "{checked:?}");
    // A variant, whose description is a chain: the composed spec is embedded.
    use crate::variants_fixture::TurnDamper;
    let fresh = omni::core::syntax::equations_from_source(TurnDamper::SOURCE).expect("derives");
    assert_eq!(TurnDamper::equations(), &fresh);
}

#[deny(
    warnings,
    unused_qualifications,
    unused_results,
    missing_debug_implementations
)]
pub(crate) mod strict {
    use omni::NonholonomicModel;

    /// A model compiled under strict lints.
    #[derive(NonholonomicModel, Debug)]
    #[model(
        coordinates(x, theta),
        pseudovelocities(v, w),
        kinematics(x = v*cos(theta) - w*sin(theta), theta = w/k),
        kinetic_energy = m*dot(x)^2/2 + m*k^2*dot(theta)^2/2,
    )]
    pub struct Strict {
        #[param(positive)]
        pub m: f64,
        #[param(positive)]
        pub k: f64,
    }
}

pub(crate) mod shadowing {
    /// A local module named like the facade: generated code must not pick it up.
    #[allow(dead_code)]
    mod omni {}

    use ::omni::NonholonomicModel;

    #[derive(NonholonomicModel)]
    #[model(
        coordinates(x),
        pseudovelocities(v),
        kinematics(x = v),
        kinetic_energy = m*dot(x)^2/2,
    )]
    pub struct Particle {
        #[param(positive)]
        pub m: f64,
    }

    pub mod renamed {
        pub use ::omni as facade;
    }

    #[derive(NonholonomicModel)]
    #[model(
        crate = renamed::facade,
        coordinates(x),
        pseudovelocities(v),
        kinematics(x = v),
        kinetic_energy = m*dot(x)^2/2,
    )]
    pub struct Overridden {
        #[param(positive)]
        pub m: f64,
    }
}

#[test]
fn strict_lints_and_crate_override_compile_and_run() {
    let s = strict::Strict { m: 2.0, k: 0.5 };
    let a = s.mass_matrix(&strict::Strict::config(&[0.0, 0.0]));
    assert!((a[(0, 0)] - 2.0).abs() < 1e-15);
    let p = shadowing::Particle { m: 3.0 };
    let v = shadowing::Particle::velocity(&[2.0]);
    assert!((p.energy(&shadowing::Particle::config(&[0.0]), &v) - 6.0).abs() < 1e-15);
    let o = shadowing::Overridden { m: 3.0 };
    assert_eq!(o.parameter_values(), [3.0]);
    assert_eq!(shadowing::Overridden::NAME, "overridden");
}

/// The energy's derivative along the equations, two ways, for every built-in: without A⁻¹
/// (∇_ν h = A·(s²·norm·ν), so ∇_ν h · A⁻¹F = s²·norm·ν·F: `time_derivative_along`, the way
/// the derivation proves the integral) and over Cramer's common denominator of ν̇ (the
/// numerators N_k and D of `acceleration_common`, summed here by hand).
#[test]
fn the_energy_derivative_without_the_inverse_is_the_one_over_cramer() {
    use omni::core::algebra::RatFunc;
    for b in omni::models::builtin() {
        let eq = (b.equations)();
        let spec = eq.spec();
        let h = eq.energy();
        let scale = &(&spec.time_scale * &spec.time_scale) * &spec.normalization;
        let w: Vec<RatFunc> = (0..spec.m())
            .map(|a| &scale * &RatFunc::var(spec.nu(a)))
            .collect();
        let along = eq
            .time_derivative_along(h, &w)
            .unwrap_or_else(|| panic!("{}: A·w is ∇_ν h", b.name));
        let (nums, den) = eq.acceleration_common().expect("Cramer's form");
        let den = RatFunc::from(den.clone());
        let mut cramer = RatFunc::zero();
        for i in 0..spec.n() {
            let d = h.diff_symbol(spec.coordinates[i]);
            cramer = &cramer + &(&d * &spec.velocity_in_nu(i));
        }
        for (a, n) in nums.iter().enumerate() {
            let g = h.diff_var(spec.nu(a));
            cramer = &cramer + &(&(&g * &RatFunc::from(n.clone())) / &den);
        }
        assert_eq!(along, cramer, "{}", b.name);
        // A wrong witness is refused, not used.
        let twice: Vec<RatFunc> = w.iter().map(|x| x * &RatFunc::int(2)).collect();
        assert!(h.contains_where(|v| spec.is_pseudovelocity_var(v)));
        assert!(eq.time_derivative_along(h, &twice).is_none(), "{}", b.name);
    }
}

/// The parts of a derivation computed on first request (the first integrals, the invariant
/// measure, the structure of the constraints) do not depend on who asks first: asked for first
/// inside a budget of one unit of work, far too small for them, they are computed outside it,
/// and the equations equal a fresh derivation's (whose parts are asked for outside any budget).
#[test]
fn cached_parts_of_a_derivation_do_not_depend_on_a_budget() {
    use omni_core::algebra::budget;
    for b in omni::models::builtin() {
        let spec = (b.equations)().spec().clone();
        let fresh = omni::core::mechanics::derive(&spec).expect("derives");
        let asked = omni::core::mechanics::derive(&spec).expect("derives");
        let inside = budget::within(1, || {
            (
                asked.first_integrals().len(),
                asked.invariant_measure().is_some(),
                asked.constraints().nonholonomic,
            )
        });
        assert!(inside.is_ok(), "{}: {inside:?}", b.name);
        assert_eq!(asked, fresh, "{}", b.name);
        assert_eq!(format!("{asked:?}"), format!("{fresh:?}"), "{}", b.name);
    }
}
