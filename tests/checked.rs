//! The checked path of generated code: `validate`, `checked` and `try_acceleration` turn
//! parameters that violate the declared signs, degenerate values that make A singular or a
//! divisor vanish, and NaN or infinite inputs into typed errors, never numbers; at valid
//! parameters `try_acceleration` is `acceleration` (and `try_state_derivative` is
//! `state_derivative`).

use crate::numeric::Lcg;
use omni::core::algebra::Sign;
use omni::models::{
    ChaplyginSleigh, OmniVehicle, OmniVehicleControlled, OmniVehicleFriction, OmniVehicleIncline,
    RollingDisc, Section2Sleigh, SleighIncline, SleighViscous, TwoWheeledVehicle,
};
use omni::{
    NonholonomicModel, NumericError, ParamError, SignAssumption, StateBuffer, StatePart,
    StateVector, SINGULARITY_TOLERANCE,
};

use crate::common::{controlled, friction, omniwheel};

/// A built-in model, made from its parameter values in declaration order.
struct Case<M> {
    make: fn(&[f64]) -> M,
    valid: Vec<f64>,
}

fn random_state<M: NonholonomicModel>(rng: &mut Lcg) -> (M::Config, M::Velocity) {
    let mut x = || (rng.next() % 4096) as f64 / 512.0 - 4.0;
    let q: Vec<f64> = (0..M::COORDINATES).map(|_| x()).collect();
    let nu: Vec<f64> = (0..M::PSEUDOVELOCITIES).map(|_| x()).collect();
    (M::config(&q), M::velocity(&nu))
}

/// Every field gets NaN and ±∞, every declared-positive field 0, −0, a negative value and a
/// tiny negative one, every nonzero field 0: each is the typed error naming that field, from
/// `validate`, `checked` and `try_acceleration`, while the unchecked `acceleration` keeps
/// returning numbers.
fn degenerate_parameters_are_errors<M: NonholonomicModel + std::fmt::Debug>(case: &Case<M>) {
    let spec = &M::equations().spec();
    let valid = (case.make)(&case.valid);
    assert_eq!(
        valid.parameter_values().as_ref(),
        case.valid,
        "constructor order"
    );
    let (q, nu) = random_state::<M>(&mut Lcg(7));
    let mut declared = 0;
    for (k, p) in spec.parameters.iter().enumerate() {
        let symbol = spec.symbols.get(p.symbol);
        let mut bad: Vec<(f64, Option<SignAssumption>)> = vec![
            (f64::NAN, None),
            (f64::INFINITY, None),
            (f64::NEG_INFINITY, None),
        ];
        match symbol.sign {
            Sign::Positive => {
                declared += 1;
                for v in [0.0, -0.0, -1.5, -1e-300] {
                    bad.push((v, Some(SignAssumption::Positive)));
                }
            }
            Sign::NonZero => {
                declared += 1;
                bad.push((0.0, Some(SignAssumption::NonZero)));
            }
            Sign::Real => {}
        }
        for (value, assumption) in bad {
            let mut values = case.valid.clone();
            values[k] = value;
            let model = (case.make)(&values);
            let err = model.validate().expect_err("degenerate parameter accepted");
            let (parameter, sym) = match (&err, assumption) {
                (
                    ParamError::NotFinite {
                        parameter, symbol, ..
                    },
                    None,
                ) => (parameter, symbol),
                (
                    ParamError::Sign {
                        parameter,
                        symbol,
                        assumption: got,
                        value: v,
                    },
                    Some(want),
                ) => {
                    assert_eq!(*got, want);
                    assert_eq!(v.to_bits(), value.to_bits());
                    (parameter, symbol)
                }
                _ => panic!("{}: {} = {value}: wrong error {err:?}", M::NAME, p.field),
            };
            assert_eq!(*parameter, p.field);
            assert_eq!(*sym, symbol.name);
            assert!(err.to_string().contains(&p.field), "{err}");
            // Debug, not ==: NaN payloads are not equal to themselves.
            let same = |e: &dyn std::fmt::Debug| format!("{e:?}");
            let checked = (case.make)(&values).checked().expect_err("checked");
            assert_eq!(same(&checked), same(&err));
            let tried = model.try_acceleration(&q, &nu).err();
            let mut out = vec![0.0; M::STATE_DIMENSION];
            let flat = model
                .try_state_derivative(&flat::<M>(&q, &nu), &mut out)
                .err();
            assert_eq!(same(&flat), same(&tried));
            assert_eq!(same(&tried), same(&Some(NumericError::Parameter(err))));
        }
    }
    assert!(declared > 0, "{} declares signs", M::NAME);
}

/// The flat state y = (q, ν).
fn flat<M: NonholonomicModel>(q: &M::Config, nu: &M::Velocity) -> Vec<f64> {
    q.as_slice().iter().chain(nu.as_slice()).copied().collect()
}

/// `try_state_derivative` is `state_derivative` where the state is valid, fails exactly as
/// `try_acceleration` does on a bad state, and rejects buffers of the wrong length.
fn flat_state_is_checked_like_acceleration<M: NonholonomicModel>(model: &M, rng: &mut Lcg) {
    let len = M::STATE_DIMENSION;
    let (q, nu) = random_state::<M>(rng);
    let y = flat::<M>(&q, &nu);
    let (mut got, mut want) = (vec![0.0; len], vec![0.0; len]);
    model
        .try_state_derivative(&y, &mut got)
        .expect("valid state");
    model.state_derivative(&y, &mut want);
    assert_eq!(
        got.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        want.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
    for k in 0..len {
        let mut bad = y.clone();
        bad[k] = f64::NAN;
        let (n, m) = (M::COORDINATES, M::PSEUDOVELOCITIES);
        let (bq, bnu) = (M::config(&bad[..n]), M::velocity(&bad[n..n + m]));
        let want = model.try_acceleration(&bq, &bnu).err();
        let got = model.try_state_derivative(&bad, &mut vec![0.0; len]).err();
        assert!(want.is_some(), "NaN at y[{k}] accepted");
        assert_eq!(format!("{got:?}"), format!("{want:?}"), "NaN at y[{k}]");
    }
    for (state, out, buffer, found) in [
        (len - 1, len, StateBuffer::State, len - 1),
        (len + 1, len, StateBuffer::State, len + 1),
        (len, len - 1, StateBuffer::Output, len - 1),
    ] {
        let got = model.try_state_derivative(&vec![0.0; state], &mut vec![0.0; out]);
        assert_eq!(
            got,
            Err(NumericError::Length {
                buffer,
                expected: len,
                found
            })
        );
    }
}

fn valid_parameters_pass<M: NonholonomicModel + std::fmt::Debug + PartialEq>(case: &Case<M>) {
    let model = (case.make)(&case.valid);
    assert_eq!(model.validate(), Ok(()));
    let checked = (case.make)(&case.valid).checked().expect("valid");
    assert_eq!(checked, model);
    let mut rng = Lcg(11);
    flat_state_is_checked_like_acceleration(&model, &mut rng);
    for _ in 0..20 {
        let (q, nu) = random_state::<M>(&mut rng);
        let got = model.try_acceleration(&q, &nu).expect("valid state");
        let want = model.acceleration(&q, &nu);
        for a in 0..M::PSEUDOVELOCITIES {
            assert_eq!(got[a].to_bits(), want[a].to_bits(), "same code, same value");
        }
    }
    // A NaN or infinite state is an error naming the coordinate or pseudovelocity.
    let (q, nu) = random_state::<M>(&mut rng);
    for i in 0..M::COORDINATES {
        let mut bad: Vec<f64> = (0..M::COORDINATES).map(|j| q[j]).collect();
        bad[i] = f64::NAN;
        match model.try_acceleration(&M::config(&bad), &nu) {
            Err(NumericError::NotFinite {
                part: StatePart::Coordinate,
                index,
                name,
                value,
            }) => {
                assert_eq!(index, i);
                assert_eq!(name, M::COORDINATE_NAMES[i]);
                assert!(value.is_nan());
            }
            other => panic!("NaN in q[{i}]: {other:?}"),
        }
    }
    for a in 0..M::PSEUDOVELOCITIES {
        let mut bad: Vec<f64> = (0..M::PSEUDOVELOCITIES).map(|j| nu[j]).collect();
        bad[a] = f64::INFINITY;
        match model.try_acceleration(&q, &M::velocity(&bad)) {
            Err(NumericError::NotFinite {
                part: StatePart::Pseudovelocity,
                index,
                name,
                ..
            }) => {
                assert_eq!(index, a);
                assert_eq!(name, M::PSEUDOVELOCITY_NAMES[a]);
            }
            other => panic!("∞ in ν[{a}]: {other:?}"),
        }
    }
}

fn omniwheel_case() -> Case<OmniVehicle> {
    Case {
        make: omniwheel,
        valid: vec![0.3, 0.8, 0.2, 0.5, 2.0, 0.1],
    }
}

fn friction_case() -> Case<OmniVehicleFriction> {
    Case {
        make: friction,
        valid: vec![0.3, 0.8, 0.2, 0.5, 0.4, 1.5, 2.0, 0.1],
    }
}

fn controlled_case() -> Case<OmniVehicleControlled> {
    Case {
        make: controlled,
        valid: vec![0.3, 0.8, 0.2, 0.5, 0.7, 1.5, 2.0, 0.1, 1.0, -0.5, 0.25],
    }
}

/// The sleigh family, each made from its fields in declaration order.
fn sleigh_cases() -> (
    Case<ChaplyginSleigh>,
    Case<Section2Sleigh>,
    Case<SleighIncline>,
    Case<SleighViscous>,
) {
    (
        Case {
            make: |v| ChaplyginSleigh {
                m: v[0],
                a: v[1],
                inertia: v[2],
            },
            valid: vec![2.0, -0.3, 0.7],
        },
        Case {
            make: |v| Section2Sleigh {
                lambda: v[0],
                big_lambda: v[1],
                sigma: v[2],
                delta: v[3],
                mass: v[4],
                radius: v[5],
            },
            valid: vec![0.3, 0.8, 0.5, 0.4, 2.0, 0.1],
        },
        Case {
            make: |v| SleighIncline {
                m: v[0],
                a: v[1],
                inertia: v[2],
                g: v[3],
            },
            valid: vec![2.0, 0.3, 0.7, 9.0],
        },
        Case {
            make: |v| SleighViscous {
                m: v[0],
                a: v[1],
                inertia: v[2],
                k: v[3],
            },
            valid: vec![2.0, 0.3, 0.7, 0.2],
        },
    )
}

/// Both checks of one model with generated code: degenerate parameters are errors, valid ones
/// pass and `try_acceleration` is `acceleration`.
fn both<M: NonholonomicModel + std::fmt::Debug + PartialEq + 'static>(
    case: Case<M>,
) -> Box<dyn Fn()> {
    Box::new(move || {
        degenerate_parameters_are_errors(&case);
        valid_parameters_pass(&case);
    })
}

/// A built-in's struct name and its checks.
type Checks = (&'static str, Box<dyn Fn()>);

/// A case for every built-in with generated code, by its struct's name, in the registry's
/// order.
fn generated_cases() -> Vec<Checks> {
    let (sleigh, section2, incline, viscous) = sleigh_cases();
    let (two_wheeled, omni_incline, disc) = vehicle_cases();
    vec![
        ("OmniVehicle", both(omniwheel_case())),
        ("OmniVehicleFriction", both(friction_case())),
        ("OmniVehicleControlled", both(controlled_case())),
        ("ChaplyginSleigh", both(sleigh)),
        ("Section2Sleigh", both(section2)),
        ("SleighIncline", both(incline)),
        ("SleighViscous", both(viscous)),
        ("TwoWheeledVehicle", both(two_wheeled)),
        ("OmniVehicleIncline", both(omni_incline)),
        ("RollingDisc", both(disc)),
    ]
}

/// Every built-in of the registry with generated code (a struct) has its case here: a new one
/// fails this test until it is added. The run-time models (no struct) are checked on the tape
/// by `every_run_time_builtin_rejects_degenerate_parameters_on_the_tape`.
#[test]
fn every_builtin_model_checks_its_parameters_and_try_acceleration_is_acceleration() {
    let cases = generated_cases();
    let registry: Vec<&str> = omni::models::builtin()
        .iter()
        .map(|b| b.type_name)
        .filter(|t| !t.is_empty())
        .collect();
    let listed: Vec<&str> = cases.iter().map(|c| c.0).collect();
    assert_eq!(
        listed, registry,
        "a case for every built-in with generated code"
    );
    for (_, check) in &cases {
        check();
    }
}

/// The vehicles of `src/models/vehicles.rs`, each made from its fields in declaration order.
fn vehicle_cases() -> (
    Case<TwoWheeledVehicle>,
    Case<OmniVehicleIncline>,
    Case<RollingDisc>,
) {
    (
        Case {
            make: |v| TwoWheeledVehicle {
                body_mass: v[0],
                l: v[1],
                body_inertia: v[2],
                wheel_mass: v[3],
                wheel_axial: v[4],
                wheel_diametral: v[5],
                b: v[6],
                r: v[7],
            },
            valid: vec![3.0, 0.2, 0.4, 0.5, 0.01, 0.006, 0.25, 0.1],
        },
        Case {
            make: |v| OmniVehicleIncline {
                lambda: v[0],
                big_lambda: v[1],
                rho: v[2],
                sigma: v[3],
                mass: v[4],
                radius: v[5],
                g: v[6],
            },
            valid: vec![0.3, 0.8, 0.2, 0.5, 2.0, 0.1, 9.0],
        },
        Case {
            make: |v| RollingDisc {
                m: v[0],
                radius: v[1],
                diametral: v[2],
                axial: v[3],
                g: v[4],
            },
            valid: vec![1.5, 0.3, 0.04, 0.07, 9.8],
        },
    )
}

#[test]
fn a_vanishing_mass_is_an_error_although_acceleration_looks_finite() {
    // The equations are divided by MR²: at M = 0 the physical A = MR²·A₀ is singular, but the
    // normalized formulas no longer contain M and still return plausible numbers.
    let mut p = omniwheel_case().valid;
    p[4] = 0.0;
    let v = omniwheel(&p);
    let (q, nu) = random_state::<OmniVehicle>(&mut Lcg(3));
    assert!((0..3).all(|a| v.acceleration(&q, &nu)[a].is_finite()));
    assert!(matches!(
        v.try_acceleration(&q, &nu),
        Err(NumericError::Parameter(ParamError::Sign {
            parameter: "mass",
            symbol: "M",
            ..
        }))
    ));
    // Radius 0 likewise.
    let mut p = omniwheel_case().valid;
    p[5] = 0.0;
    assert!(matches!(
        omniwheel(&p).validate(),
        Err(ParamError::Sign {
            parameter: "radius",
            ..
        })
    ));
}

#[test]
fn an_underflowing_normalization_factor_is_an_error() {
    // M = 10⁻²⁰⁰ and R = 10⁻¹⁰⁰ are positive, but MR² = 10⁻⁴⁰⁰ is 0 in f64.
    let mut p = omniwheel_case().valid;
    p[4] = 1e-200;
    p[5] = 1e-100;
    match omniwheel(&p).validate() {
        Err(ParamError::Vanishes {
            quantity,
            formula,
            value,
        }) => {
            assert_eq!(quantity, "normalization factor");
            assert_eq!(formula, "M*R^2");
            assert_eq!(value, 0.0);
        }
        other => panic!("{other:?}"),
    }
}

pub(crate) mod degenerate {
    use omni::NonholonomicModel;

    /// A = diag(m, J) with J of no declared sign: singular at J = 0, free of q.
    #[derive(NonholonomicModel, Debug)]
    #[model(
        coordinates(x, y),
        pseudovelocities(u, v),
        kinematics(x = u, y = v),
        kinetic_energy = (m*dot(x)^2 + J*dot(y)^2)/2,
    )]
    pub struct Diagonal {
        #[param(positive)]
        pub m: f64,
        #[param(symbol = "J")]
        pub j: f64,
    }

    /// A = [[m, m], [m, m + e]]: det A = me, nearly dependent rows for small e.
    #[derive(NonholonomicModel, Debug)]
    #[model(
        coordinates(x, y),
        pseudovelocities(u, v),
        kinematics(x = u, y = v),
        kinetic_energy = m*(dot(x) + dot(y))^2/2 + e*dot(y)^2/2,
    )]
    pub struct Sheared {
        #[param(positive)]
        pub m: f64,
        pub e: f64,
    }

    /// A(θ) = diag(m, J + m sin²θ) with J of no declared sign: singular at J = 0, θ = 0.
    #[derive(NonholonomicModel, Debug)]
    #[model(
        coordinates(x, theta),
        pseudovelocities(v, w),
        kinematics(x = v, theta = w),
        kinetic_energy = (m*dot(x)^2 + (J + m*sin(theta)^2)*dot(theta)^2)/2,
    )]
    pub struct Pendular {
        #[param(positive)]
        pub m: f64,
        #[param(symbol = "J")]
        pub j: f64,
    }

    /// A = m + J/(a + b)²: the denominator vanishes at a = −b.
    #[derive(NonholonomicModel, Debug)]
    #[model(
        coordinates(x, phi),
        pseudovelocities(v),
        kinematics(x = v, phi = v/(a + b)),
        kinetic_energy = (m*dot(x)^2 + J*dot(phi)^2)/2,
    )]
    pub struct Geared {
        #[param(positive)]
        pub m: f64,
        #[param(symbol = "J", positive)]
        pub j: f64,
        pub a: f64,
        pub b: f64,
    }
}

#[test]
fn a_singular_state_free_mass_matrix_is_a_parameter_error() {
    use degenerate::Diagonal;
    let d = Diagonal { m: 2.0, j: 0.0 };
    match d.validate() {
        Err(ParamError::SingularMassMatrix(s)) => {
            assert_eq!(s.determinant, Diagonal::MASS_DETERMINANT);
            assert_eq!(s.determinant, "m*J");
            assert_eq!(s.value, 0.0);
            assert_eq!(s.relative, 0.0);
        }
        other => panic!("{other:?}"),
    }
    let q = Diagonal::config(&[0.0, 0.0]);
    let nu = Diagonal::velocity(&[1.0, 1.0]);
    assert!(matches!(
        d.try_acceleration(&q, &nu),
        Err(NumericError::Parameter(ParamError::SingularMassMatrix(_)))
    ));
    // J < 0 is allowed (no declared sign) and A is nonsingular.
    assert_eq!(Diagonal { m: 2.0, j: -1.0 }.validate(), Ok(()));
    assert_eq!(Diagonal { m: 2.0, j: -1.0 }.mass_determinant(&q), -2.0);
}

#[test]
fn a_numerically_singular_mass_matrix_is_an_error_relative_to_hadamards_bound() {
    use degenerate::Sheared;
    // Rows (1, 1) and (1, 1 + e): ‖A₁‖‖A₂‖ ≈ 2, so the ratio is about e/2.
    let q = Sheared::config(&[0.0, 0.0]);
    for e in [1e-13, -1e-13, 0.0] {
        match (Sheared { m: 1.0, e }).validate() {
            Err(ParamError::SingularMassMatrix(s)) => {
                assert!(s.relative <= SINGULARITY_TOLERANCE, "{s:?}");
                assert_eq!(s.value, (Sheared { m: 1.0, e }).mass_determinant(&q));
            }
            other => panic!("e = {e}: {other:?}"),
        }
    }
    // The test is relative: scaling the whole matrix changes nothing.
    for m in [1e-150, 1.0, 1e150] {
        assert_eq!((Sheared { m, e: 1e-3 * m }).validate(), Ok(()), "m = {m}");
        assert!((Sheared { m, e: 1e-13 * m }).validate().is_err(), "m = {m}");
    }
}

#[test]
fn a_configuration_dependent_singularity_is_found_at_the_state() {
    use degenerate::Pendular;
    let p = Pendular { m: 1.0, j: 0.0 };
    // A depends on θ: the parameters alone are valid.
    assert_eq!(p.validate(), Ok(()));
    let nu = Pendular::velocity(&[0.5, 1.0]);
    let at = |theta: f64| Pendular::config(&[0.0, theta]);
    match p.try_acceleration(&at(0.0), &nu) {
        Err(NumericError::SingularMassMatrix(s)) => {
            assert_eq!(s.value, 0.0);
            assert_eq!(s.determinant, Pendular::MASS_DETERMINANT);
            // det A = m(J + m sin²θ), printed in the normal form sin² = 1 − cos².
            assert_eq!(s.determinant, "m*J + m^2 - m^2*cos(theta)^2");
        }
        other => panic!("{other:?}"),
    }
    let ok = p.try_acceleration(&at(0.5), &nu).expect("nonsingular");
    assert_eq!(ok, p.acceleration(&at(0.5), &nu));
    let err = p.try_acceleration(&at(0.0), &nu).expect_err("singular");
    assert!(err.to_string().contains("singular"), "{err}");
}

#[test]
fn a_vanishing_parameter_denominator_is_an_error() {
    use degenerate::Geared;
    let g = Geared {
        m: 1.0,
        j: 0.5,
        a: 0.25,
        b: -0.25,
    };
    match g.validate() {
        Err(ParamError::Vanishes {
            quantity, formula, ..
        }) => {
            assert_eq!(quantity, "denominator");
            assert!(formula.contains('a') && formula.contains('b'), "{formula}");
        }
        other => panic!("{other:?}"),
    }
    let ok = Geared { b: 0.25, ..g };
    assert_eq!(ok.validate(), Ok(()));
}

#[test]
fn errors_are_std_errors_with_a_source() {
    use std::error::Error;
    let mut p = omniwheel_case().valid;
    p[0] = -1.0;
    let v = omniwheel(&p);
    let q = OmniVehicle::config(&[0.0; 6]);
    let nu = OmniVehicle::velocity(&[0.0; 3]);
    let e: Box<dyn Error> = Box::new(v.try_acceleration(&q, &nu).expect_err("invalid"));
    assert_eq!(
        e.to_string(),
        "invalid parameters: parameter `lambda` (lambda) is declared positive but is -1"
    );
    assert_eq!(
        e.source().map(|s| s.to_string()),
        Some(v.validate().expect_err("invalid").to_string())
    );
}

/// The layout models have no generated code: their numeric path is the tape, which checks
/// every declared sign and finiteness when parameters are bound.
#[test]
fn every_run_time_builtin_rejects_degenerate_parameters_on_the_tape() {
    use omni_core::numeric::{Tape, TapeError};
    // Every built-in of the registry without a struct (the layouts and the train): they run
    // on the tape.
    let run_time = omni::models::builtin()
        .into_iter()
        .filter(|b| b.type_name.is_empty());
    for b in run_time {
        let (name, eq) = (b.name, (b.equations)());
        let tape = Tape::new(eq).unwrap_or_else(|e| panic!("{name}: {e}"));
        let valid: Vec<f64> = (0..tape.parameter_count())
            .map(|k| 0.5 + 0.1 * k as f64)
            .collect();
        assert!(tape.bind(&valid).is_ok(), "{name}: valid parameters");
        for (k, p) in eq.spec().parameters.iter().enumerate() {
            let sign = eq.spec().symbols.get(p.symbol).sign;
            let mut bad = valid.clone();
            bad[k] = f64::NAN;
            assert!(
                matches!(tape.bind(&bad), Err(TapeError::NotFiniteParameter { .. })),
                "{name}: NaN for parameter {k}"
            );
            if sign == Sign::Positive {
                for v in [0.0, -1.0] {
                    bad[k] = v;
                    assert!(
                        matches!(tape.bind(&bad), Err(TapeError::Sign { .. })),
                        "{name}: {v} for positive parameter {k}"
                    );
                }
            }
        }
    }
}
