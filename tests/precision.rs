//! The precision of the emitted `f64` code and of the tape on near-singular states: a term
//! written sin²θ is evaluated without the cancellation of the normal form's 1 − cos²θ (the
//! generated code and the tape against closed forms, to a few ulps relative, at θ = 10⁻⁸,
//! 10⁻⁴, π/2 − 10⁻⁸, π − 10⁻⁸), the checked path does not call such an A singular, an
//! integration through the pole's neighbourhood conserves the energy, and exact constants
//! without a normal `f64` are refused.

use crate::ode::Generated;
use omni::core::algebra::{Sign, Q};
use omni::core::mechanics::{derive, SpecBuilder};
use omni::core::numeric::ode::{Options, Problem};
use omni::core::numeric::{Quantity, Tape, TapeError};
use omni::NonholonomicModel;
use omni_core::numeric::program::{constant, ProgramError};
use std::f64::consts::{FRAC_PI_2, PI};

/// A spherical pendulum of mass m on a rod of length l: A = diag(m l², m l² sin²θ).
#[derive(NonholonomicModel, Debug, Clone)]
#[model(
    coordinates(theta, phi),
    pseudovelocities(w, p),
    kinematics(theta = w, phi = p),
    kinetic_energy = m*l^2*(dot(theta)^2 + sin(theta)^2*dot(phi)^2)/2,
    potential_energy = -m*g*l*cos(theta),
)]
pub struct Spherical {
    /// m, the mass.
    #[param(positive)]
    pub m: f64,
    /// l, the length.
    #[param(positive)]
    pub l: f64,
    /// g, gravity.
    #[param(real)]
    pub g: f64,
}

/// The angles of the near-singular states: close to the poles and to the equator.
const ANGLES: [f64; 4] = [1e-8, 1e-4, FRAC_PI_2 - 1e-8, PI - 1e-8];

const MODEL: Spherical = Spherical {
    m: 1.5,
    l: 0.75,
    g: 9.81,
};

/// |found − expected| ≤ `ulps` · ε · |expected|, relative.
fn close(found: f64, expected: f64, ulps: f64, what: &str) {
    let err = (found - expected).abs();
    assert!(
        err <= ulps * f64::EPSILON * expected.abs(),
        "{what}: {found:e}, closed form {expected:e}, relative error {:.1e}",
        err / expected.abs()
    );
}

/// The closed forms at y = (θ, φ, θ̇, φ̇): A (row-major), det A, ν̇ and the energy.
struct Closed {
    mass: [f64; 4],
    det: f64,
    acceleration: [f64; 2],
    energy: f64,
}

fn closed(p: &Spherical, y: [f64; 4]) -> Closed {
    let (s, c) = y[0].sin_cos();
    let (w, v) = (y[2], y[3]);
    let ml2 = p.m * p.l * p.l;
    Closed {
        mass: [ml2, 0.0, 0.0, ml2 * s * s],
        det: ml2 * ml2 * s * s,
        acceleration: [s * c * v * v - p.g / p.l * s, -2.0 * c * w * v / s],
        energy: ml2 / 2.0 * (w * w + s * s * v * v) - p.m * p.g * p.l * c,
    }
}

/// A state at angle θ with θ̇ = 1/2 and φ̇ = 3/10.
fn state(theta: f64) -> [f64; 4] {
    [theta, 0.25, 0.5, 0.3]
}

/// Compares values with closed forms, entry by entry (an exact 0 must be 0).
fn all_close(found: &[f64], expected: &[f64], what: &str) {
    for (k, (&f, &e)) in found.iter().zip(expected).enumerate() {
        if e == 0.0 {
            assert_eq!(f, 0.0, "{what}[{k}]");
        } else {
            close(f, e, 16.0, &format!("{what}[{k}]"));
        }
    }
}

#[test]
fn generated_code_keeps_relative_precision_of_sin_squared() {
    for theta in ANGLES {
        let y = state(theta);
        let want = closed(&MODEL, y);
        let (q, nu) = (Spherical::config(&y[..2]), Spherical::velocity(&y[2..]));
        let a = MODEL.mass_matrix(&q);
        let mass = [a[(0, 0)], a[(0, 1)], a[(1, 0)], a[(1, 1)]];
        let at = format!("θ = {theta:e}");
        all_close(&mass, &want.mass, &format!("A at {at}"));
        close(
            MODEL.mass_determinant(&q),
            want.det,
            16.0,
            &format!("det A at {at}"),
        );
        let acc = MODEL.acceleration(&q, &nu);
        all_close(acc.as_slice(), &want.acceleration, &format!("ν̇ at {at}"));
        close(
            MODEL.energy(&q, &nu),
            want.energy,
            16.0,
            &format!("E at {at}"),
        );
        let mut dy = [0.0; 4];
        MODEL.state_derivative(&y, &mut dy);
        all_close(&dy[2..], &want.acceleration, &format!("ẏ at {at}"));
    }
}

#[test]
fn energy_near_the_pole_is_not_cancelled() {
    // T = m l² sin²θ φ̇²/2 = 1/2 at θ = 10⁻⁸, φ̇ = 10⁸ (1 − cos²θ rounds to 0 there).
    let p = Spherical {
        m: 1.0,
        l: 1.0,
        g: 0.0,
    };
    let y = [1e-8, 0.0, 0.0, 1e8];
    let (q, nu) = (Spherical::config(&y[..2]), Spherical::velocity(&y[2..]));
    close(p.energy(&q, &nu), closed(&p, y).energy, 16.0, "E");
}

#[test]
fn checked_path_does_not_call_sin_squared_singular() {
    for theta in ANGLES {
        let y = state(theta);
        let (q, nu) = (Spherical::config(&y[..2]), Spherical::velocity(&y[2..]));
        let acc = MODEL
            .try_acceleration(&q, &nu)
            .unwrap_or_else(|e| panic!("A at θ = {theta:e} is well conditioned: {e}"));
        all_close(acc.as_slice(), &closed(&MODEL, y).acceleration, "ν̇");
        let mut dy = [0.0; 4];
        MODEL
            .try_state_derivative(&y, &mut dy)
            .unwrap_or_else(|e| panic!("ẏ at θ = {theta:e}: {e}"));
    }
    // At the pole itself A is singular, and still said to be.
    let (q, nu) = (
        Spherical::config(&[0.0, 0.0]),
        Spherical::velocity(&[0.5, 0.3]),
    );
    assert!(MODEL.try_acceleration(&q, &nu).is_err());
}

/// The spherical pendulum built at run time.
fn run_time_model() -> omni::Equations {
    let spec = SpecBuilder::new("spherical")
        .parameter("m", Sign::Positive)
        .parameter("l", Sign::Positive)
        .parameter("g", Sign::Real)
        .coordinates(&["theta", "phi"])
        .pseudovelocities(&["w", "p"])
        .kinematics("theta", "w")
        .kinematics("phi", "p")
        .kinetic_energy("m*l^2*(dot(theta)^2 + sin(theta)^2*dot(phi)^2)/2")
        .potential_energy("-m*g*l*cos(theta)")
        .build()
        .expect("valid spec");
    derive(&spec).expect("derives")
}

fn eval(b: &omni::core::numeric::Bound, q: Quantity, y: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; b.tape().output_len(q).expect("quantity")];
    b.eval(q, y, &mut out).expect("finite");
    out
}

#[test]
fn tape_keeps_relative_precision_of_sin_squared() {
    let eq = run_time_model();
    let tape = Tape::new(&eq).expect("tape");
    let bound = tape.bind(&[MODEL.m, MODEL.l, MODEL.g]).expect("binds");
    // The derive's own equations on a tape: the generated code's values bit for bit.
    let generated = Tape::new(Spherical::equations()).expect("tape");
    let generated = generated.bind(&[MODEL.m, MODEL.l, MODEL.g]).expect("binds");
    for theta in ANGLES {
        let y = state(theta);
        let want = closed(&MODEL, y);
        let at = format!("θ = {theta:e}");
        let mass = eval(&bound, Quantity::MassMatrix, &y);
        all_close(&mass, &want.mass, &format!("tape A at {at}"));
        let acc = eval(&bound, Quantity::Acceleration, &y);
        all_close(&acc, &want.acceleration, &format!("tape ν̇ at {at}"));
        let e = eval(&bound, Quantity::Energy, &y);
        close(e[0], want.energy, 16.0, &format!("tape E at {at}"));
        let (q, nu) = (Spherical::config(&y[..2]), Spherical::velocity(&y[2..]));
        let mut dy = [0.0; 4];
        MODEL.state_derivative(&y, &mut dy);
        let from_tape = eval(&generated, Quantity::Derivative, &y);
        let a = MODEL.mass_matrix(&q);
        let pairs = [
            (from_tape, dy.to_vec()),
            (
                eval(&generated, Quantity::MassMatrix, &y),
                vec![a[(0, 0)], a[(0, 1)], a[(1, 0)], a[(1, 1)]],
            ),
            (
                eval(&generated, Quantity::Energy, &y),
                vec![MODEL.energy(&q, &nu)],
            ),
        ];
        for (t, g) in pairs {
            let same = t.iter().zip(&g).all(|(a, b)| a.to_bits() == b.to_bits());
            assert!(same, "tape {t:?}, generated {g:?} at {at}");
        }
    }
}

#[test]
fn integration_through_the_pole_conserves_energy() {
    // A free particle on the unit sphere passing at δ = 10⁻⁶ from the pole with speed
    // v = sin δ · φ̇ ≈ 1: a great circle, cos θ(t) = cos δ · cos(v t), T = v²/2 constant.
    let p = Spherical {
        m: 1.0,
        l: 1.0,
        g: 0.0,
    };
    let (delta, spin): (f64, f64) = (1e-6, 1e6);
    let y0 = [delta, 0.0, 0.0, spin];
    let v = delta.sin() * spin;
    let t1 = 1.0;
    let solution = Problem::new(Generated(p.clone()), 0.0, t1, &y0)
        .options(Options {
            rtol: 1e-10,
            atol: 1e-12,
            ..Options::default()
        })
        .solve()
        .unwrap_or_else(|e| panic!("integrates: {e}"));
    let y = &solution.final_state;
    let theta = (delta.cos() * (v * t1).cos()).acos();
    let err = (y[0] - theta).abs() / theta;
    assert!(
        err < 1e-7,
        "θ(1) = {}, closed form {theta}: {err:.1e}",
        y[0]
    );
    let (q, nu) = (Spherical::config(&y[..2]), Spherical::velocity(&y[2..]));
    let drift = (p.energy(&q, &nu) - v * v / 2.0).abs() / (v * v / 2.0);
    assert!(drift < 1e-8, "relative energy drift {drift:.1e}");
}

#[test]
fn constants_without_a_normal_f64_are_refused() {
    let ten = Q::from(10i64);
    let pow = |e: u32| (0..e).fold(Q::from(1i64), |acc, _| &acc * &ten);
    let huge = pow(400);
    let tiny = &Q::from(1i64) / &huge;
    // 2⁻¹⁰⁷⁴ is below the smallest subnormal, 2⁻¹⁰⁶⁰ a subnormal: neither is normal.
    let two = Q::from(2i64);
    let subnormal = &Q::from(1i64) / &(0..1060).fold(Q::from(1i64), |acc, _| &acc * &two);
    for c in [&huge, &tiny, &-&huge, &subnormal] {
        assert!(matches!(constant(c), Err(ProgramError::Constant(_))), "{c}");
    }
    assert_eq!(constant(&Q::from(0i64)), Ok(0.0));
    assert_eq!(constant(&(&Q::from(1i64) / &Q::from(4i64))), Ok(0.25));
    for scale in ["10^400", "10^(-400)"] {
        let spec = SpecBuilder::new("particle")
            .parameter("m", Sign::Positive)
            .coordinates(&["x"])
            .pseudovelocities(&["v"])
            .kinematics("x", "v")
            .kinetic_energy(&format!("{scale}*m*dot(x)^2/2"))
            .potential_energy("m*x")
            .build()
            .expect("valid spec");
        let eq = derive(&spec).expect("derives");
        match Tape::new(&eq) {
            Err(TapeError::Program(ProgramError::Constant(c))) => {
                assert!(c.len() > 400, "the constant printed exactly: {c}");
            }
            other => panic!("a scale {scale} is refused, not {other:?}"),
        }
    }
}
