//! The numeric tape (`omni::core::numeric`) against the derive's generated code (bit for bit:
//! both run the same straight-line program, with the same operations in the same order),
//! against exact rational evaluation (the Jacobians), against central differences, along the
//! conservation laws, and on bad input.

use crate::expanded::{SphericalPendulum, StrictSleigh};
use crate::numeric::{random_state, Lcg};
use crate::sleigh_fixture::Sleigh;
use num_traits::ToPrimitive;
use omni::core::algebra::{RatFunc, Sign, Var, Q};
use omni::core::numeric::{Bound, Quantity, Tape, TapeError};
use omni::models::{OmniVehicle, OmniVehicleControlled, OmniVehicleFriction};
use omni::{Equations, NonholonomicModel};
use omni_core::numeric::program::{Builder, ProgramError};

use crate::common::{controlled, friction, omniwheel};

/// A uniform f64 in [-4, 4) with 31 random bits.
fn uniform(rng: &mut Lcg) -> f64 {
    rng.next() as f64 / f64::from(1u32 << 31) * 8.0 - 4.0
}

/// Parameter values that respect the declared signs (positive in [1/4, 4.25), nonzero away
/// from 0, real in [-4, 4)).
fn random_parameters(eq: &Equations, rng: &mut Lcg) -> Vec<f64> {
    let spec = eq.spec();
    spec.parameters
        .iter()
        .map(|p| {
            let x = uniform(rng);
            match spec.symbols.get(p.symbol).sign {
                Sign::Positive => 0.25 + (x + 4.0) / 2.0,
                Sign::NonZero => x.signum() * (0.25 + x.abs()),
                Sign::Real => x,
            }
        })
        .collect()
}

/// Equal bit for bit (two NaNs count as equal: their payloads are not specified).
fn same_bits(tape: &[f64], generated: &[f64], what: &str) {
    assert_eq!(tape.len(), generated.len(), "{what}: lengths");
    for (k, (&a, &b)) in tape.iter().zip(generated).enumerate() {
        assert!(
            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
            "{what}[{k}]: tape {a:e}, generated {b:e}"
        );
    }
}

fn eval(b: &Bound, q: Quantity, y: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; b.tape().output_len(q).expect("quantity")];
    b.eval_unchecked(q, y, &mut out);
    out
}

/// Compares every quantity the generated code has with the tape of `eq`, at `draws` random
/// parameter values (`make` builds the model from them) and `points` random states each.
fn agrees_with_generated<M: NonholonomicModel>(
    eq: &Equations,
    make: fn(&[f64]) -> M,
    seed: u64,
    draws: usize,
    points: usize,
) {
    let tape = Tape::new(eq).expect("the equations tape");
    let (n, m) = (tape.n(), tape.m());
    let mut rng = Lcg(seed);
    let mut checked = 0;
    for _ in 0..draws {
        let params = random_parameters(eq, &mut rng);
        let model = make(&params);
        assert_eq!(
            model.parameter_values().as_ref(),
            &params[..],
            "fields in declaration order"
        );
        let Ok(bound) = tape.bind(&params) else {
            continue; // a parameter-only denominator vanished: no formula to compare
        };
        for _ in 0..points {
            let y: Vec<f64> = (0..n + m).map(|_| uniform(&mut rng)).collect();
            let (q, nu) = (M::config(&y[..n]), M::velocity(&y[n..]));
            let kin: Vec<f64> = (0..n).map(|i| model.kinematics(&q, &nu)[i]).collect();
            let acc: Vec<f64> = (0..m).map(|a| model.acceleration(&q, &nu)[a]).collect();
            let f: Vec<f64> = (0..m).map(|a| model.rhs(&q, &nu)[a]).collect();
            let mass = model.mass_matrix(&q);
            let a: Vec<f64> = (0..m * m).map(|k| mass[(k / m, k % m)]).collect();
            let both: Vec<f64> = kin.iter().chain(&acc).copied().collect();
            same_bits(&eval(&bound, Quantity::Derivative, &y), &both, "derivative");
            same_bits(&eval(&bound, Quantity::Kinematics, &y), &kin, "kinematics");
            same_bits(
                &eval(&bound, Quantity::Acceleration, &y),
                &acc,
                "acceleration",
            );
            same_bits(&eval(&bound, Quantity::Forces, &y), &f, "forces");
            same_bits(&eval(&bound, Quantity::MassMatrix, &y), &a, "mass matrix");
            let e = model.energy(&q, &nu);
            same_bits(&eval(&bound, Quantity::Energy, &y), &[e], "energy");
            checked += 1;
        }
    }
    assert!(
        checked >= draws * points / 2,
        "too few parameter draws bound"
    );
}

fn sleigh(p: &[f64]) -> Sleigh {
    Sleigh {
        m: p[0],
        a: p[1],
        inertia: p[2],
    }
}

fn strict(p: &[f64]) -> StrictSleigh {
    StrictSleigh {
        m: p[0],
        a: p[1],
        inertia: p[2],
        wheel: p[3],
        k: p[4],
        r: p[5],
        d: p[6],
        g: p[7],
        b: p[8],
        c: p[9],
        voltage: p[10],
    }
}

#[test]
fn tape_is_the_generated_code_bit_for_bit() {
    agrees_with_generated(OmniVehicle::equations(), omniwheel, 11, 8, 32);
    agrees_with_generated(OmniVehicleFriction::equations(), friction, 12, 8, 32);
    agrees_with_generated(OmniVehicleControlled::equations(), controlled, 13, 8, 32);
    agrees_with_generated(Sleigh::equations(), sleigh, 14, 8, 32);
    // Every feature of the code generator: √2, a nonzero parameter, a combination of
    // inputs, a time scale, state and parameter denominators.
    agrees_with_generated(StrictSleigh::equations(), strict, 15, 8, 32);
    // sin²θ and 1 − cos θ, evaluated stably: both branches of 1 − cos θ (θ in [−4, 4)).
    agrees_with_generated(SphericalPendulum::equations(), spherical, 16, 8, 32);
}

fn spherical(p: &[f64]) -> SphericalPendulum {
    SphericalPendulum {
        m: p[0],
        l: p[1],
        g: p[2],
    }
}

#[test]
fn tape_of_a_model_file_is_the_derive_of_the_same_source() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/sleigh.rs");
    let models = omni::cli::load(path, None).expect("the fixture loads");
    assert_eq!(models.len(), 1);
    agrees_with_generated(&models[0], sleigh, 21, 8, 32);
}

#[test]
fn tape_of_a_model_built_at_run_time_is_the_derive_of_the_same_model() {
    use omni::core::mechanics::SpecBuilder;
    let spec = SpecBuilder::new("sleigh")
        .parameter("m", Sign::Positive)
        .parameter("a", Sign::Positive)
        .parameter("I", Sign::Positive)
        .coordinates(&["x", "y", "theta"])
        .pseudovelocities(&["v", "omega"])
        .kinematics("x", "cos(theta)*v")
        .kinematics("y", "sin(theta)*v")
        .kinematics("theta", "omega")
        .kinetic_energy(
            "m/2*((dot(x) - a*sin(theta)*dot(theta))^2 + (dot(y) + a*cos(theta)*dot(theta))^2) \
             + I/2*dot(theta)^2",
        )
        .build()
        .expect("valid spec");
    let eq = omni::core::mechanics::derive(&spec).expect("derives");
    agrees_with_generated(&eq, sleigh, 22, 8, 32);
}

/// The Jacobians (of ẏ, and of each first integral) against the exact rational value of the
/// symbolic derivative at points where sin and cos are rational.
fn jacobians_are_exact(eq: &Equations, seed: u64, points: usize) {
    let spec = eq.spec();
    let tape = Tape::new(eq).expect("tapes");
    let (n, m) = (spec.n(), spec.m());
    let mut rng = Lcg(seed);
    let params = random_parameters(eq, &mut rng);
    let bound = tape.bind(&params).expect("valid parameters");
    let grad = |e: &RatFunc| -> Vec<RatFunc> {
        let dq = spec.coordinates.iter().map(|&c| e.diff_symbol(c));
        dq.chain((0..m).map(|a| e.diff_var(spec.nu(a)))).collect()
    };
    let f: Vec<RatFunc> = (0..n)
        .map(|i| spec.velocity_in_nu(i))
        .chain(eq.acceleration().expect("ν̇ is formed").iter().cloned())
        .collect();
    let jac: Vec<RatFunc> = f.iter().flat_map(&grad).collect();
    for _ in 0..points {
        let p = random_state(eq, &params, &mut rng);
        let y: Vec<f64> = p.q.iter().chain(&p.nu).copied().collect();
        let at: &dyn Fn(Var) -> Q = &*p.exact;
        let close = |got: &[f64], exact: &[RatFunc], what: &str| {
            for (k, (g, e)) in got.iter().zip(exact).enumerate() {
                let e = e.eval_exact(at).expect("no pole").to_f64().expect("finite");
                assert!(
                    (g - e).abs() <= 1e-12 * (1.0 + e.abs()),
                    "{what}[{k}]: tape {g}, exact {e}"
                );
            }
        };
        close(&eval(&bound, Quantity::Jacobian, &y), &jac, "jacobian");
        for (k, i) in eq.first_integrals().iter().enumerate() {
            close(
                &eval(&bound, Quantity::Integral(k), &y),
                std::slice::from_ref(&i.expr),
                "integral",
            );
            close(
                &eval(&bound, Quantity::IntegralGradient(k), &y),
                &grad(&i.expr),
                "gradient",
            );
        }
    }
}

#[test]
fn jacobian_tapes_agree_with_the_exact_derivatives() {
    jacobians_are_exact(OmniVehicle::equations(), 31, 16);
    jacobians_are_exact(OmniVehicleFriction::equations(), 32, 16);
    jacobians_are_exact(OmniVehicleControlled::equations(), 33, 16);
    jacobians_are_exact(Sleigh::equations(), 34, 16);
}

/// Independent of the symbolic derivative: central differences of the derivative tape match
/// the Jacobian tape, and each first integral's gradient is orthogonal to ẏ (dI/dt = 0).
fn jacobian_by_differences_and_conservation(eq: &Equations, seed: u64, points: usize) {
    let tape = Tape::new(eq).expect("tapes");
    let len = tape.state_len();
    let mut rng = Lcg(seed);
    let params = random_parameters(eq, &mut rng);
    let bound = tape.bind(&params).expect("valid parameters");
    for _ in 0..points {
        let y: Vec<f64> = (0..len).map(|_| uniform(&mut rng) / 2.0).collect();
        let jac = eval(&bound, Quantity::Jacobian, &y);
        for j in 0..len {
            let h = 1e-5 * (1.0 + y[j].abs());
            let mut yp = y.clone();
            let mut ym = y.clone();
            yp[j] += h;
            ym[j] -= h;
            let (fp, fm) = (
                eval(&bound, Quantity::Derivative, &yp),
                eval(&bound, Quantity::Derivative, &ym),
            );
            for i in 0..len {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                let got = jac[i * len + j];
                assert!(
                    (fd - got).abs() <= 1e-6 * (1.0 + got.abs()),
                    "J[{i}][{j}]: tape {got}, differences {fd}"
                );
            }
        }
        let dy = eval(&bound, Quantity::Derivative, &y);
        for k in 0..tape.integral_count() {
            let g = eval(&bound, Quantity::IntegralGradient(k), &y);
            let rate: f64 = g.iter().zip(&dy).map(|(a, b)| a * b).sum();
            let scale: f64 = g.iter().zip(&dy).map(|(a, b)| (a * b).abs()).sum();
            assert!(rate.abs() <= 1e-12 * (1.0 + scale), "dI_{k}/dt = {rate}");
        }
    }
}

#[test]
fn jacobian_matches_differences_and_integrals_are_conserved() {
    jacobian_by_differences_and_conservation(OmniVehicle::equations(), 41, 8);
    jacobian_by_differences_and_conservation(OmniVehicleFriction::equations(), 42, 8);
    jacobian_by_differences_and_conservation(OmniVehicleControlled::equations(), 43, 8);
    jacobian_by_differences_and_conservation(Sleigh::equations(), 44, 8);
    jacobian_by_differences_and_conservation(StrictSleigh::equations(), 45, 8);
    let free = Tape::new(OmniVehicle::equations()).expect("tapes");
    assert!(
        free.integral_count() > 0,
        "the free vehicle has first integrals"
    );
}

/// StrictSleigh's parameters: m, a, I, J, k, r, d, g, b, c, U.
const STRICT: [f64; 11] = [
    2.0, 0.5, 0.25, 0.125, -1.5, 0.25, 0.75, 9.81, 0.5, 0.25, 1.0,
];

fn with(k: usize, x: f64) -> Vec<f64> {
    let mut p = STRICT.to_vec();
    p[k] = x;
    p
}

#[test]
fn bad_parameters_give_typed_errors() {
    let tape = Tape::new(StrictSleigh::equations()).expect("tapes");
    assert_eq!(tape.parameter_count(), 11);
    assert!(tape.bind(&STRICT).is_ok());
    assert_eq!(
        tape.bind(&STRICT[..10]).err(),
        Some(TapeError::ParameterCount {
            expected: 11,
            found: 10
        })
    );
    match tape.bind(&with(2, f64::NAN)) {
        Err(TapeError::NotFiniteParameter {
            index: 2,
            symbol,
            value,
        }) => {
            assert_eq!(symbol, "I");
            assert!(value.is_nan());
        }
        other => panic!("{other:?}"),
    }
    let sign = |k: usize, x: f64, assumption: Sign, symbol: &str| {
        assert_eq!(
            tape.bind(&with(k, x)).err(),
            Some(TapeError::Sign {
                index: k,
                symbol: symbol.into(),
                value: x,
                assumption
            })
        );
    };
    sign(0, 0.0, Sign::Positive, "m");
    sign(0, -2.0, Sign::Positive, "m");
    sign(4, 0.0, Sign::NonZero, "k");
    assert!(
        tape.bind(&with(10, f64::INFINITY)).is_err(),
        "an input must be finite"
    );
    // r + d = 0: the wheel's ratio v/(r + d) has a vanishing parameter-only denominator.
    let mut p = STRICT.to_vec();
    p[5] = 0.75;
    p[6] = -0.75;
    match tape.bind(&p) {
        Err(TapeError::Vanishes {
            formula,
            reciprocal,
        }) => {
            assert!(formula.contains('r') && formula.contains('d'), "{formula}");
            assert!(!reciprocal.is_finite());
        }
        other => panic!("{other:?}"),
    }
    // The unchecked binding takes the same values and returns what IEEE arithmetic gives.
    let b = tape.bind_unchecked(&p);
    let mut dy = [0.0; 6];
    b.derivative_unchecked(&[0.0, 0.0, 0.5, 0.0, 1.0, 1.0], &mut dy);
    assert!(!dy[3].is_finite(), "dφ/dt = v/(r + d) at r + d = 0");
}

#[test]
fn bad_states_give_typed_errors() {
    let tape = Tape::new(StrictSleigh::equations()).expect("tapes");
    let b = tape.bind(&STRICT).expect("valid");
    let y = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
    let mut dy = [0.0; 6];
    assert!(b.derivative(&y, &mut dy).is_ok());
    assert_eq!(
        b.derivative(&y[..5], &mut dy).err(),
        Some(TapeError::StateLength {
            expected: 6,
            found: 5
        })
    );
    assert_eq!(
        b.derivative(&y, &mut dy[..4]).err(),
        Some(TapeError::OutputLength {
            expected: 6,
            found: 4
        })
    );
    let mut jac = [0.0; 36];
    assert!(b.jacobian(&y, &mut jac).is_ok());
    assert_eq!(
        b.jacobian(&y, &mut dy).err(),
        Some(TapeError::OutputLength {
            expected: 36,
            found: 6
        })
    );
    let mut bad = y;
    bad[4] = f64::NEG_INFINITY;
    assert_eq!(
        b.derivative(&bad, &mut dy).err(),
        Some(TapeError::NotFiniteState {
            index: 4,
            name: "v".into(),
            value: f64::NEG_INFINITY
        })
    );
    // ν² overflows in the energy.
    let mut huge = y;
    huge[5] = 1e200;
    let mut e = [0.0];
    match b.eval(Quantity::Energy, &huge, &mut e) {
        Err(TapeError::NotFiniteOutput {
            quantity: Quantity::Energy,
            index: 0,
            value,
        }) => {
            assert!(!value.is_finite())
        }
        other => panic!("{other:?}"),
    }
    let count = tape.integral_count();
    assert_eq!(
        b.eval(Quantity::Integral(count), &y, &mut e).err(),
        Some(TapeError::NoSuchIntegral {
            index: count,
            count
        })
    );
    assert_eq!(
        tape.output_len(Quantity::IntegralGradient(count)).err(),
        Some(TapeError::NoSuchIntegral {
            index: count,
            count
        })
    );
}

#[test]
#[should_panic(expected = "n + m")]
fn unchecked_evaluation_panics_on_a_wrong_length() {
    let tape = Tape::new(Sleigh::equations()).expect("tapes");
    let b = tape.bind_unchecked(&[1.0, 0.5, 0.25]);
    b.derivative_unchecked(&[0.0; 4], &mut [0.0; 5]);
}

#[test]
fn an_unbound_variable_is_a_typed_error() {
    let spec = &Sleigh::equations().spec();
    let mut b = Builder::new(spec);
    // q̇ is not a variable of a state function: the equations are written in ν.
    let r = RatFunc::var(spec.qdot(0));
    assert_eq!(
        b.value(&r).err(),
        Some(ProgramError::Unbound("dot(x)".into()))
    );
}

#[test]
fn a_bound_tape_is_deterministic_and_clones_independently() {
    let tape = Tape::new(OmniVehicleFriction::equations()).expect("tapes");
    let mut rng = Lcg(51);
    let params = random_parameters(OmniVehicleFriction::equations(), &mut rng);
    let a = tape.bind(&params).expect("valid");
    let b = a.clone();
    let y: Vec<f64> = (0..tape.state_len()).map(|_| uniform(&mut rng)).collect();
    let z: Vec<f64> = y.iter().map(|x| x * 0.5).collect();
    let first = eval(&a, Quantity::Jacobian, &y);
    let _ = eval(&b, Quantity::Jacobian, &z);
    same_bits(&eval(&a, Quantity::Jacobian, &y), &first, "repeated call");
    same_bits(&eval(&b, Quantity::Jacobian, &y), &first, "clone");
    let again = Tape::new(OmniVehicleFriction::equations()).expect("tapes");
    assert_eq!(again.step_count(), tape.step_count());
    same_bits(
        &eval(&again.bind(&params).expect("valid"), Quantity::Jacobian, &y),
        &first,
        "rebuilt",
    );
}

/// A tape without the Jacobian evaluates every other quantity bit for bit as the full tape,
/// and says so, typed, when the Jacobian is asked for.
#[test]
fn a_tape_without_the_jacobian_is_the_full_tape_but_for_it() {
    let eq = OmniVehicleFriction::equations();
    let (full, lean) = (
        Tape::new(eq).expect("tapes"),
        Tape::without_jacobian(eq).expect("tapes"),
    );
    assert!(lean.step_count() < full.step_count());
    let mut rng = Lcg(53);
    let params = random_parameters(eq, &mut rng);
    let (a, b) = (
        full.bind(&params).expect("valid"),
        lean.bind(&params).expect("valid"),
    );
    let y: Vec<f64> = (0..full.state_len()).map(|_| uniform(&mut rng)).collect();
    let mut quantities = vec![
        Quantity::Derivative,
        Quantity::Acceleration,
        Quantity::Kinematics,
        Quantity::MassMatrix,
        Quantity::Forces,
        Quantity::Energy,
    ];
    for k in 0..full.integral_count() {
        quantities.extend([Quantity::Integral(k), Quantity::IntegralGradient(k)]);
    }
    for q in quantities {
        same_bits(&eval(&b, q, &y), &eval(&a, q, &y), &format!("{q:?}"));
    }
    assert_eq!(
        lean.output_len(Quantity::Jacobian),
        Err(TapeError::NoJacobian)
    );
    let mut jac = vec![0.0; full.state_len() * full.state_len()];
    assert_eq!(b.jacobian(&y, &mut jac), Err(TapeError::NoJacobian));
}
