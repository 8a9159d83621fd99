//! A family of models written with the derive: the two derivations agree exactly on each,
//! known results are reproduced, and the generated code agrees with exact evaluation.

use crate::common::{formula, oracle_agrees};
use crate::numeric::check_generated;
use crate::sleigh_fixture::Sleigh;
use omni::core::algebra::RatFunc;
use omni::models::OmniVehicle;
use omni::NonholonomicModel;
use omni_core::mechanics::IntegralKind;

/// A vertical disk rolling on a plane: two pseudovelocities, two nonholonomic constraints.
#[derive(NonholonomicModel)]
#[model(
    coordinates(x, y, phi, theta),
    pseudovelocities(w1, w2),
    kinematics(phi = w1, theta = w2),
    constraint_matrix(x, y) = [[R*cos(theta), 0], [R*sin(theta), 0]],
    kinetic_energy = (m*(dot(x)^2 + dot(y)^2) + Ia*dot(phi)^2 + Ib*dot(theta)^2)/2,
)]
struct RollingDisk {
    #[param(positive)]
    m: f64,
    #[param(symbol = "R", positive)]
    radius: f64,
    #[param(symbol = "Ia", positive)]
    ia: f64,
    #[param(symbol = "Ib", positive)]
    ib: f64,
}

/// The sleigh with its blade velocity measured along the fixed X axis: ẏ = tan θ ẋ. The mass
/// matrix depends on θ, with cos θ in denominators.
#[derive(NonholonomicModel)]
#[model(
    coordinates(x, y, theta),
    pseudovelocities(u, w),
    kinematics(x = u, y = sin(theta)/cos(theta)*u, theta = w),
    kinetic_energy = m/2*(dot(x)^2 + dot(y)^2) + I/2*dot(theta)^2,
)]
struct FixedFrameSleigh {
    #[param(positive)]
    m: f64,
    #[param(symbol = "I", positive)]
    inertia: f64,
}

/// The omniwheel vehicle on a plane inclined along y: L* depends on q through U = M g_s y.
#[derive(NonholonomicModel)]
#[model(
    coordinates(x, y, theta, chi1, chi2, chi3),
    pseudovelocities(nu1, nu2, nu3),
    kinematics(
        x = R*cos(theta)*nu1 - R*sin(theta)*nu2,
        y = R*sin(theta)*nu1 + R*cos(theta)*nu2,
        theta = nu3/Lambda,
    ),
    constraint_matrix(chi1, chi2, chi3) = [[0, 1, sigma], [-1, 0, rho], [0, -1, sigma]],
    kinetic_energy = M*R^2/2*(dot(x)^2/R^2 + dot(y)^2/R^2 + Lambda^2*dot(theta)^2
        + lambda^2*(dot(chi1)^2 + dot(chi2)^2 + dot(chi3)^2)),
    potential_energy = M*g_s*y,
    normalize = M*R^2,
)]
struct InclinedOmni {
    #[param(positive)]
    lambda: f64,
    #[param(symbol = "Lambda", positive)]
    big_lambda: f64,
    rho: f64,
    sigma: f64,
    #[param(symbol = "M", positive)]
    mass: f64,
    #[param(symbol = "R", positive)]
    radius: f64,
    #[param(positive)]
    g_s: f64,
}

#[test]
fn tatarinov_and_lagrange_agree_on_every_model() {
    oracle_agrees(OmniVehicle::equations());
    oracle_agrees(Sleigh::equations());
    oracle_agrees(RollingDisk::equations());
    oracle_agrees(FixedFrameSleigh::equations());
    oracle_agrees(InclinedOmni::equations());
}

#[test]
fn chaplygin_sleigh_textbook_equations() {
    // m v̇ = m a ω², (I + m a²) ω̇ = −m a v ω.
    let eq = Sleigh::equations();
    let s = &eq.spec().symbols;
    assert_eq!(eq.mass_matrix()[(0, 0)], formula(s, "m"));
    assert_eq!(eq.mass_matrix()[(1, 1)], formula(s, "I + m*a^2"));
    assert!(eq.mass_matrix()[(0, 1)].is_zero());
    assert_eq!(
        eq.rhs(),
        vec![formula(s, "m*a*omega^2"), formula(s, "-m*a*v*omega")]
    );
    assert!(eq
        .first_integrals()
        .iter()
        .any(|i| i.kind == IntegralKind::Energy));
    // Two constraints removed from three coordinates by one nonholonomic constraint.
    assert_eq!(
        (eq.constraints().holonomic, eq.constraints().nonholonomic),
        (0, 1)
    );
}

#[test]
fn rolling_disk_integrals_and_constraints() {
    let eq = RollingDisk::equations();
    let s = &eq.spec().symbols;
    assert!(eq.rhs().iter().all(RatFunc::is_zero));
    let linear: Vec<&RatFunc> = eq
        .first_integrals()
        .iter()
        .filter(|i| i.kind == IntegralKind::Linear)
        .map(|i| &i.expr)
        .collect();
    assert_eq!(
        linear,
        vec![&formula(s, "(m*R^2 + Ia)*w1"), &formula(s, "Ib*w2")]
    );
    assert_eq!(
        (eq.constraints().holonomic, eq.constraints().nonholonomic),
        (0, 2)
    );
}

#[test]
fn fixed_frame_sleigh_has_a_configuration_dependent_mass_matrix() {
    let eq = FixedFrameSleigh::equations();
    let s = &eq.spec().symbols;
    assert_eq!(eq.mass_matrix()[(0, 0)], formula(s, "m/cos(theta)^2"));
    assert!(
        eq.invariant_measure().is_none(),
        "the reduced system is not closed in ν"
    );
    assert!(eq
        .first_integrals()
        .iter()
        .any(|i| i.kind == IntegralKind::Energy));
}

#[test]
fn inclined_plane_energy_includes_the_potential() {
    let eq = InclinedOmni::equations();
    let s = &eq.spec().symbols;
    let a3 = "(1 + (2*sigma^2 + rho^2)*lambda^2)";
    // The free vehicle's inertia; gravity adds −g_s/R ∂y/∂ν to F (normalized by MR²).
    assert_eq!(
        *eq.mass_matrix(),
        crate::common::matrix(
            s,
            &[
                &["1 + lambda^2", "0", "-rho*lambda^2"],
                &["0", "1 + 2*lambda^2", "0"],
                &["-rho*lambda^2", "0", a3],
            ]
        )
    );
    assert_eq!(
        eq.rhs(),
        vec![
            formula(s, "nu2*nu3/Lambda - g_s*sin(theta)/R"),
            formula(s, "-nu1*nu3/Lambda - g_s*cos(theta)/R"),
            RatFunc::zero()
        ]
    );
    let energy = eq
        .first_integrals()
        .iter()
        .find(|i| i.kind == IntegralKind::Energy)
        .expect("energy is conserved");
    let kinetic = formula(
        s,
        &format!("M*R^2/2*((1 + lambda^2)*nu1^2 + (1 + 2*lambda^2)*nu2^2 + {a3}*nu3^2 - 2*rho*lambda^2*nu1*nu3)"),
    );
    assert_eq!(energy.expr, &kinetic + &formula(s, "M*g_s*y"));
    assert!(energy.derivative.is_zero());
}

#[test]
fn generated_code_agrees_with_exact_evaluation() {
    let omni = OmniVehicle {
        lambda: 0.1,
        big_lambda: 1.2,
        rho: 0.5,
        sigma: 0.8,
        mass: 2.5,
        radius: 0.3,
    };
    check_generated(&omni, 1, 64);
    check_generated(
        &Sleigh {
            m: 1.5,
            a: 0.25,
            inertia: 0.75,
        },
        2,
        64,
    );
    check_generated(
        &RollingDisk {
            m: 2.0,
            radius: 0.5,
            ia: 0.3,
            ib: 0.15,
        },
        3,
        64,
    );
    check_generated(
        &FixedFrameSleigh {
            m: 1.25,
            inertia: 0.5,
        },
        4,
        64,
    );
    let inclined = InclinedOmni {
        lambda: 0.35,
        big_lambda: 0.9,
        rho: -0.4,
        sigma: 0.6,
        mass: 3.0,
        radius: 0.2,
        g_s: 4.9,
    };
    check_generated(&inclined, 5, 64);
}

/// The omniwheel vehicle driven by DC motors on the wheel axes, M_i = bU_i − cχ̇_i (§3 of the
/// paper, in physical time): inputs U_i are fields like the parameters, kept apart as inputs.
#[derive(NonholonomicModel)]
#[model(
    coordinates(x, y, theta, chi1, chi2, chi3),
    pseudovelocities(nu1, nu2, nu3),
    kinematics(
        x = R*cos(theta)*nu1 - R*sin(theta)*nu2,
        y = R*sin(theta)*nu1 + R*cos(theta)*nu2,
        theta = nu3/Lambda,
    ),
    constraint_matrix(chi1, chi2, chi3) = [[0, 1, sigma], [-1, 0, rho], [0, -1, sigma]],
    kinetic_energy = M*R^2/2*(dot(x)^2/R^2 + dot(y)^2/R^2 + Lambda^2*dot(theta)^2
        + lambda^2*(dot(chi1)^2 + dot(chi2)^2 + dot(chi3)^2)),
    forces(chi1 = b*U1 - c*dot(chi1), chi2 = b*U2 - c*dot(chi2), chi3 = b*U3 - c*dot(chi3)),
)]
struct MotorDriven {
    #[param(positive)]
    lambda: f64,
    #[param(symbol = "Lambda", positive)]
    big_lambda: f64,
    rho: f64,
    sigma: f64,
    #[param(symbol = "M", positive)]
    mass: f64,
    #[param(symbol = "R", positive)]
    radius: f64,
    #[param(positive)]
    b: f64,
    #[param(positive)]
    c: f64,
    #[param(symbol = "U1", input)]
    u1: f64,
    #[param(symbol = "U2", input)]
    u2: f64,
    #[param(symbol = "U3", input)]
    u3: f64,
}

#[test]
fn motor_torques_map_through_the_constraint_matrix() {
    // Q = Ξᵀ(bU − cΞν) = bΞᵀU − cΞᵀΞν.
    let eq = MotorDriven::equations();
    let s = &eq.spec().symbols;
    assert_eq!(
        eq.generalized_forces(),
        vec![
            formula(s, "-b*U2 - c*(nu1 - rho*nu3)"),
            formula(s, "b*(U1 - U3) - 2*c*nu2"),
            formula(
                s,
                "b*(sigma*U1 + rho*U2 + sigma*U3) - c*(-rho*nu1 + (2*sigma^2 + rho^2)*nu3)"
            ),
        ]
    );
    oracle_agrees(eq);
    let kinds: Vec<_> = eq
        .spec()
        .parameters
        .iter()
        .map(|p| eq.spec().symbols.get(p.symbol).kind)
        .collect();
    assert_eq!(
        kinds
            .iter()
            .filter(|k| **k == omni::core::algebra::SymbolKind::Input)
            .count(),
        3
    );
    let v = MotorDriven {
        lambda: 0.2,
        big_lambda: 1.1,
        rho: 0.4,
        sigma: 0.9,
        mass: 2.0,
        radius: 0.3,
        b: 0.6,
        c: 0.8,
        u1: 1.5,
        u2: -0.5,
        u3: 0.25,
    };
    check_generated(&v, 6, 32);
}

/// Every built-in of the registry simulates its example point, with projection, keeping every
/// first integral to 1e-12; one with generated code runs on it (no tape), and the tape of its
/// equations gives the same trajectory: the two evaluate the same program, so the steps, the
/// evaluations and the final state agree exactly. A run-time model (no generated code) runs on
/// the tape.
#[test]
fn every_builtin_simulates_its_example_on_its_generated_code_as_on_the_tape() {
    use omni::simulate::{simulate, MethodName, SimulateRequest};
    let registry = omni::models::builtin();
    assert!(registry.iter().any(|b| b.compiled.is_some()));
    for b in &registry {
        let eq = (b.equations)();
        let req = SimulateRequest {
            params: b.example.params.into(),
            init: b.example.init.into(),
            t_end: 2.0,
            rtol: 1e-10,
            atol: 1e-12,
            method: MethodName::Verner,
            project: true,
            max_steps: 100_000,
            keep_steps: false,
        };
        let run = |name: Option<&str>| {
            simulate(eq, name, &req).unwrap_or_else(|e| panic!("{}: {e}", b.name))
        };
        let built_in = run(Some(b.name));
        assert_eq!(built_in.generated, b.compiled.is_some(), "{}", b.name);
        assert!(
            built_in.defaulted.len() < eq.spec().parameters.len(),
            "{}",
            b.name
        );
        assert_eq!(
            built_in.integrals.len(),
            eq.first_integrals().len(),
            "{}",
            b.name
        );
        for i in &built_in.integrals {
            assert!(
                i.drift.max_relative_drift <= 1e-12,
                "{}: {} drifts {:e}",
                b.name,
                i.name,
                i.drift.max_relative_drift
            );
        }
        let tape = run(None);
        assert!(!tape.generated);
        let s = (&built_in.solution, &tape.solution);
        assert_eq!(s.0.steps, s.1.steps, "{}", b.name);
        assert_eq!(s.0.rhs_evaluations, s.1.rhs_evaluations, "{}", b.name);
        assert_eq!(s.0.final_state, s.1.final_state, "{}", b.name);
    }
}
