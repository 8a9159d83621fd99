//! The vehicles of `src/models/vehicles.rs`: the dynamically symmetric two-wheeled vehicle and
//! its reduction to the Chaplygin sleigh, the omniwheel vehicle on an incline; and what a zero
//! root of a linearization is (neutral along a family of steady motions, or a critical case).

use crate::common::{formula, oracle_agrees, snapshot};
use omni::core::algebra::{Format, Printer, RatFunc};
use omni::core::analysis::{linearize, AnalysisError};
use omni::models::{
    layouts, ChaplyginSleigh, OmniVehicle, OmniVehicleIncline, SleighViscous, TwoWheeledVehicle,
};
use omni::{Equations, NonholonomicModel};
use omni_core::algebra::sign::provably_positive;
use omni_core::mechanics::IntegralKind;

fn f(eq: &Equations, text: &str) -> RatFunc {
    formula(&eq.spec().symbols, text)
}

/// `e` of model `a` as an expression of model `b`: printed in the ASCII form and parsed back.
fn transfer(a: &Equations, b: &Equations, e: &RatFunc) -> RatFunc {
    formula(
        &b.spec().symbols,
        &Printer::new(&a.spec().symbols).print(e, Format::Ascii),
    )
}

fn energy_integral(eq: &Equations) -> &RatFunc {
    let i = eq
        .first_integrals()
        .iter()
        .find(|i| i.kind == IntegralKind::Energy)
        .expect("the energy is an integral");
    assert!(i.derivative.is_zero());
    &i.expr
}

fn linearization_text(eq: &Equations, at: &str) -> String {
    let lin = linearize(eq, at).expect("a steady motion");
    omni::report::text_linearization(eq, &lin, Format::Unicode, None)
}

/// The vehicle's effective mass and moment about Q, as the reduction identifies them.
const MASS: &str = "(m_b + 2*m_w + 2*J/r^2)";
const MOMENT: &str = "(I_b + m_b*l^2 + 2*m_w*b^2 + 2*K + 2*J*b^2/r^2)";

/// The Chaplygin sleigh with its parameters replaced by the two-wheeled vehicle's, as the
/// reduction identifies them: m the effective mass, ma the body's first moment m_b·l, and
/// I + ma² the moment of inertia about Q with the wheels' spin.
#[derive(NonholonomicModel, Debug)]
#[model(
    extends(ChaplyginSleigh),
    name = "sleigh-as-two-wheeled",
    substitute(
        m = m_b + 2*m_w + 2*J/r^2,
        a = m_b*l/(m_b + 2*m_w + 2*J/r^2),
        I = I_b + m_b*l^2 + 2*m_w*b^2 + 2*K + 2*J*b^2/r^2
            - m_b^2*l^2/(m_b + 2*m_w + 2*J/r^2),
    ),
)]
struct SleighAsTwoWheeled {
    #[param(symbol = "m_b", positive)]
    body_mass: f64,
    l: f64,
    #[param(symbol = "I_b", positive)]
    body_inertia: f64,
    #[param(symbol = "m_w", positive)]
    wheel_mass: f64,
    #[param(symbol = "J", positive)]
    wheel_axial: f64,
    #[param(symbol = "K", positive)]
    wheel_diametral: f64,
    #[param(positive)]
    b: f64,
    #[param(positive)]
    r: f64,
}

/// The vehicle without dynamic symmetry: the right wheel's axial moment J₂ differs from the
/// left's J.
#[derive(NonholonomicModel, Debug)]
#[model(
    extends(TwoWheeledVehicle),
    name = "two-wheeled-unequal",
    replace(
        kinetic_energy = m_b/2*((dot(x) - l*sin(theta)*dot(theta))^2
                + (dot(y) + l*cos(theta)*dot(theta))^2) + I_b/2*dot(theta)^2
            + m_w/2*((dot(x) - b*cos(theta)*dot(theta))^2 + (dot(y) - b*sin(theta)*dot(theta))^2)
            + m_w/2*((dot(x) + b*cos(theta)*dot(theta))^2 + (dot(y) + b*sin(theta)*dot(theta))^2)
            + J/2*dot(phi1)^2 + J2/2*dot(phi2)^2 + K*dot(theta)^2,
    ),
)]
struct UnequalWheels {
    body_mass: f64,
    l: f64,
    body_inertia: f64,
    wheel_mass: f64,
    wheel_axial: f64,
    wheel_diametral: f64,
    b: f64,
    r: f64,
    #[param(symbol = "J2", positive)]
    right_axial: f64,
}

#[test]
fn two_wheeled_vehicle_equations_and_straight_motion() {
    let e = TwoWheeledVehicle::equations();
    oracle_agrees(e);
    assert_eq!(
        *e.mass_matrix(),
        crate::common::matrix(&e.spec().symbols, &[&[MASS, "0"], &["0", MOMENT]])
    );
    assert_eq!(e.rhs(), vec![f(e, "m_b*l*omega^2"), f(e, "-m_b*l*v*omega")]);
    assert_eq!(
        *energy_integral(e),
        f(e, &format!("{MASS}*v^2/2 + {MOMENT}*omega^2/2"))
    );
    // The wheels' rolling: φ₁ − φ₂ + 2bθ/r is an integral of the constraints (one holonomic).
    let s = &e.spec().symbols;
    let phi = |k: usize| e.spec().map.row(e.spec().constraint_rows[k]).to_vec();
    assert_eq!(phi(0), vec![formula(s, "1/r"), formula(s, "-b/r")]);
    assert_eq!(phi(1), vec![formula(s, "1/r"), formula(s, "b/r")]);
    // Straight motion v, ω = 0: the zero root of the family of straight motions, and
    // μ = −m_b·l·v/(I + ma²): stable iff lv > 0, the body's centre of mass ahead of the axle.
    let lin = linearize(e, "v = v, omega = 0").expect("steady");
    assert_eq!((lin.zero_roots, lin.kernel_dimension), (1, 1));
    assert!(lin.kernel_steady && !lin.has_jordan_block());
    assert_eq!(lin.conditions, vec![formula(&lin.symbols, "l*v")]);
    let mu = lin.symbols.var_named("mu").expect("mu");
    let root = -&(&RatFunc::from(lin.reduced.coefficient(mu, 0))
        / &RatFunc::from(lin.reduced.coefficient(mu, 1)));
    assert_eq!(root, formula(&lin.symbols, &format!("-m_b*l*v/{MOMENT}")));
    snapshot!("vehicle-two-wheeled", omni::report::text(e));
    snapshot!(
        "vehicle-two-wheeled-linearization",
        linearization_text(e, "v = v, omega = 0")
    );
    let model = TwoWheeledVehicle {
        body_mass: 3.0,
        l: 0.2,
        body_inertia: 0.4,
        wheel_mass: 0.5,
        wheel_axial: 0.01,
        wheel_diametral: 0.006,
        b: 0.25,
        r: 0.1,
    };
    crate::numeric::check_generated(&model, 31, 32);
}

/// The reduction by derivation: the sleigh's equations, with m, a, I replaced as the vehicle
/// identifies them, are the vehicle's equations exactly — A, F, ν̇, the energy and the
/// invariant measure — and the identified I is a physical moment of inertia (positive).
#[test]
fn two_wheeled_vehicle_reduces_to_the_chaplygin_sleigh() {
    let vehicle = TwoWheeledVehicle::equations();
    let sleigh = SleighAsTwoWheeled::equations();
    oracle_agrees(sleigh);
    let to_vehicle = |e: &RatFunc| transfer(sleigh, vehicle, e);
    for i in 0..2 {
        for j in 0..2 {
            assert_eq!(
                to_vehicle(&sleigh.mass_matrix()[(i, j)]),
                vehicle.mass_matrix()[(i, j)],
                "A[{i}][{j}]"
            );
        }
        assert_eq!(to_vehicle(&sleigh.rhs()[i]), vehicle.rhs()[i], "F[{i}]");
        assert_eq!(
            to_vehicle(&sleigh.acceleration().expect("ν̇ is formed")[i]),
            vehicle.acceleration().expect("ν̇ is formed")[i],
            "ν̇[{i}]"
        );
    }
    assert_eq!(
        to_vehicle(energy_integral(sleigh)),
        *energy_integral(vehicle)
    );
    assert_eq!(sleigh.invariant_measure(), vehicle.invariant_measure());
    // x, y, θ move alike: the sleigh's kinematics rows are the vehicle's first three.
    for k in 0..3 {
        for a in 0..2 {
            assert_eq!(
                to_vehicle(&sleigh.spec().map[(k, a)]),
                vehicle.spec().map[(k, a)]
            );
        }
    }
    // The identified sleigh's I exceeds the body's own: a physical sleigh.
    let s = &vehicle.spec().symbols;
    let identified = formula(s, &format!("{MOMENT} - m_b^2*l^2/{MASS}"));
    let excess = &identified - &formula(s, "I_b");
    assert!(provably_positive(&identified, s), "I > 0");
    assert!(provably_positive(&excess, s), "I − I_b > 0");
    // Without the dynamic symmetry the reduction fails: unequal wheels couple v and ω in A.
    let unequal = UnequalWheels::equations();
    oracle_agrees(unequal);
    assert_eq!(unequal.mass_matrix()[(0, 1)], f(unequal, "b*(J2 - J)/r^2"));
}

#[test]
fn omniwheel_incline_conserves_kinetic_plus_potential_energy() {
    let e = OmniVehicleIncline::equations();
    oracle_agrees(e);
    let base = OmniVehicle::equations();
    crate::common::same_mass_matrix(e, base);
    // Gravity along the slope: −(g/R)(sin θ, cos θ, 0) beside the free vehicle's F.
    let gravity = [
        f(e, "-g/R*sin(theta)"),
        f(e, "-g/R*cos(theta)"),
        RatFunc::zero(),
    ];
    for (k, g) in gravity.iter().enumerate() {
        assert_eq!(e.rhs()[k], &transfer(base, e, &base.rhs()[k]) + g, "F[{k}]");
    }
    // T + U with U = Mgy, and its derivative along the derived equations is exactly 0.
    let h = &transfer(base, e, base.energy()) + &f(e, "M*g*y");
    assert_eq!(*energy_integral(e), h);
    assert!(e.time_derivative(&h).expect("a time derivative").is_zero());
    assert!(!e
        .time_derivative(&transfer(base, e, base.energy()))
        .expect("a time derivative")
        .is_zero());
    // Gravity has no moment about S: the linear integral of §1 survives the slope.
    let linear = f(
        e,
        "M*R^2*((1 + (2*sigma^2 + rho^2)*lambda^2)*nu3 - rho*lambda^2*nu1)",
    );
    assert!(e
        .time_derivative(&linear)
        .expect("a time derivative")
        .is_zero());
    assert!(e
        .first_integrals()
        .iter()
        .any(|i| i.kind == IntegralKind::Linear && i.expr == linear));
    // No steady motion: F depends on θ, which is then a shape coordinate of the state (θ̇ = ν₃/Λ
    // closes), so the point needs θ; at rest gravity along the slope leaves F ≠ 0 at any θ.
    assert!(matches!(
        linearize(e, "nu1 = 0, nu2 = 0, nu3 = 0"),
        Err(AnalysisError::Point(_))
    ));
    for theta in ["0", "t"] {
        let at = format!("nu1 = 0, nu2 = 0, nu3 = 0, theta = {theta}");
        assert!(
            matches!(linearize(e, &at), Err(AnalysisError::NotSteady { .. })),
            "{at}: {:?}",
            linearize(e, &at).map(|_| ())
        );
    }
    snapshot!("vehicle-omniwheel-incline", omni::report::text(e));
    let model = OmniVehicleIncline {
        lambda: 0.3,
        big_lambda: 1.2,
        rho: 0.4,
        sigma: 0.9,
        mass: 2.0,
        radius: 0.15,
        g: 4.0,
    };
    crate::numeric::check_generated(&model, 32, 32);
}

/// A zero root is neutral when the kernel of B is a family of steady motions through the point,
/// and a critical case when it is not — with or without a Jordan block.
#[test]
fn zero_roots_are_neutral_along_steady_families_and_critical_otherwise() {
    // The sleigh's straight motions, the paper's rectilinear motions, the triangle's (with its
    // Jordan block): the kernel of B is made of steady motions.
    for (eq, at) in [
        (ChaplyginSleigh::equations(), "v = v, omega = 0"),
        (OmniVehicle::equations(), "nu1 = 0, nu2 = v, nu3 = 0"),
        (layouts::regular_triangle(), "nu1 = 0, nu2 = v, nu3 = 0"),
    ] {
        let lin = linearize(eq, at).expect("steady");
        assert!(lin.kernel_steady, "{}", eq.spec().name);
    }
    // The viscous sleigh at rest: B = diag(−k, 0), whose kernel, the ω-axis, is not steady
    // (v̇ = aω² ≠ 0 there): Lyapunov's critical case of one zero root, semisimple.
    let e = SleighViscous::equations();
    let lin = linearize(e, "v = 0, omega = 0").expect("rest is steady");
    assert_eq!((lin.zero_roots, lin.kernel_dimension), (1, 1));
    assert!(!lin.kernel_steady && !lin.has_jordan_block());
    let text = linearization_text(e, "v = 0, omega = 0");
    assert!(!text.contains("manifold of equilibria"), "{text}");
    assert!(text.contains("not a family of steady motions"), "{text}");
    assert!(text.contains("critical case"), "{text}");
    let json = omni::report::json_linearization(e, &lin);
    assert_eq!(json["kernel_steady"], serde_json::Value::Bool(false));
}

#[test]
fn the_vehicles_are_listed_among_the_builtins() {
    let names: Vec<&str> = omni::models::builtin().iter().map(|b| b.name).collect();
    for name in ["two-wheeled", "omniwheel-incline", "rolling-disc"] {
        assert!(names.contains(&name), "{name} in {names:?}");
    }
}
