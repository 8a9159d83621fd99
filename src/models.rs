//! The paper's vehicles as library models, written with the derive exactly as a user would.

use crate::{Equations, NonholonomicModel};

pub mod layouts;
pub mod trains;
pub mod vehicles;

pub use vehicles::{OmniVehicleIncline, RollingDisc, TwoWheeledVehicle};

/// The omniwheel vehicle of §1 of the paper: wheels 1 and 3 parallel, wheel 2 perpendicular,
/// centres at the vertices of an isosceles triangle, moving by inertia on a horizontal plane.
///
/// The constraint matrix Ξ and the pseudovelocity map (2) are the printed ones; the kinetic
/// energy is 2T = M(ẋ² + ẏ²) + I_S θ̇² + J(χ̇₁² + χ̇₂² + χ̇₃²) with I_S = Λ²MR², J = λ²MR²
/// (the paper prints the last term as χ̇₃, without the square: an OCR or print slip, since T is
/// quadratic). The equations are divided by MR², as the paper does.
#[derive(NonholonomicModel, Clone, Copy, Debug, PartialEq)]
#[model(
    name = "omniwheel",
    coordinates(x, y, theta, chi1, chi2, chi3),
    pseudovelocities(nu1, nu2, nu3),
    kinematics(
        x = R*cos(theta)*nu1 - R*sin(theta)*nu2,
        y = R*sin(theta)*nu1 + R*cos(theta)*nu2,
        theta = nu3/Lambda,
    ),
    constraint_matrix(chi1, chi2, chi3) = [
        [0, 1, sigma],
        [-1, 0, rho],
        [0, -1, sigma],
    ],
    define(
        I_S = Lambda^2*M*R^2,
        J = lambda^2*M*R^2,
        A1 = 1 + lambda^2,
        A2 = 1 + 2*lambda^2,
        A3 = 1 + (2*sigma^2 + rho^2)*lambda^2,
        kappa = rho*lambda^2/A3,
    ),
    kinetic_energy = (M*(dot(x)^2 + dot(y)^2) + I_S*dot(theta)^2
        + J*(dot(chi1)^2 + dot(chi2)^2 + dot(chi3)^2))/2,
    normalize = M*R^2,
)]
pub struct OmniVehicle {
    /// λ: the wheel's axial moment of inertia is J = λ²MR².
    #[param(positive)]
    pub lambda: f64,
    /// Λ: the body's moment of inertia about the vertical through S is I_S = Λ²MR².
    #[param(symbol = "Lambda", positive)]
    pub big_lambda: f64,
    /// ρ = Λ⁻¹(δ₂ − Δ).
    pub rho: f64,
    /// σ = Λ⁻¹δ₁.
    pub sigma: f64,
    /// M, the total mass.
    #[param(symbol = "M", positive)]
    pub mass: f64,
    /// R, the wheel radius.
    #[param(symbol = "R", positive)]
    pub radius: f64,
}

/// The omniwheel vehicle of §2 of the paper: the free vehicle with viscous friction
/// proportional to the velocity of Q along Qξ, v_Qξ = ν₁ + ΔΛ⁻¹ν₃, through the Rayleigh
/// function Φ = −(c/2)(ν₁ + ΔΛ⁻¹ν₃)² of the equations divided by MR² (so the physical
/// coefficient is cMR², and c is the paper's c in eq. (4)). c = 0 is the free vehicle; c → ∞
/// approaches the Chaplygin sleigh.
#[derive(NonholonomicModel, Clone, Copy, Debug, PartialEq)]
#[model(
    extends(OmniVehicle),
    name = "omniwheel-friction",
    with(dissipation = -c*M*R^2/2*(nu1 + Delta/Lambda*nu3)^2),
)]
pub struct OmniVehicleFriction {
    /// λ: J = λ²MR².
    pub lambda: f64,
    /// Λ: I_S = Λ²MR².
    pub big_lambda: f64,
    /// ρ = Λ⁻¹(δ₂ − Δ).
    pub rho: f64,
    /// σ = Λ⁻¹δ₁.
    pub sigma: f64,
    /// Δ = D/R, the distance from Q to the centre of mass S in wheel radii.
    #[param(symbol = "Delta", positive)]
    pub delta: f64,
    /// c, the friction coefficient of eq. (4).
    #[param(positive)]
    pub c: f64,
    /// M, the total mass.
    pub mass: f64,
    /// R, the wheel radius.
    pub radius: f64,
}

/// The omniwheel vehicle of §3 of the paper under constant control: torques
/// M_i = bU_i − cχ̇_i on the wheel axes from the body (DC motor drives, U_i the control
/// voltages), the equations divided by MR² and written in the time τ = ct/(MR²) with the
/// pseudovelocities rescaled by the same factor, and in the input combinations
/// u = MR²bc⁻²(U₁, U₂, U₃)Ξ. The derivation shows the exponent of c must be −2 for eq. (6) to
/// hold (the paper prints c⁻¹, which is not dimensionless). ρ > 0 as the paper assumes.
#[derive(NonholonomicModel, Clone, Copy, Debug, PartialEq)]
#[model(
    extends(OmniVehicle),
    name = "omniwheel-controlled",
    with(
        forces(
            chi1 = b*U1 - c*dot(chi1),
            chi2 = b*U2 - c*dot(chi2),
            chi3 = b*U3 - c*dot(chi3),
        ),
        time_scale = c/(M*R^2),
        combine(
            u1 = M*R^2*b/c^2*(-U2),
            u2 = M*R^2*b/c^2*(U1 - U3),
            u3 = M*R^2*b/c^2*(sigma*U1 + rho*U2 + sigma*U3),
        ),
    ),
)]
pub struct OmniVehicleControlled {
    /// λ: J = λ²MR².
    pub lambda: f64,
    /// Λ: I_S = Λ²MR².
    pub big_lambda: f64,
    /// ρ = Λ⁻¹(δ₂ − Δ) > 0: the centre of mass lies between the axis of wheels 1, 3 and wheel 2.
    #[param(positive)]
    pub rho: f64,
    /// σ = Λ⁻¹δ₁.
    pub sigma: f64,
    /// b, the motor constant (torque per volt).
    #[param(positive)]
    pub b: f64,
    /// c, the motors' back-EMF damping (torque per wheel angular velocity).
    #[param(positive)]
    pub c: f64,
    /// M, the total mass.
    pub mass: f64,
    /// R, the wheel radius.
    pub radius: f64,
    /// U₁, the control voltage of wheel 1.
    #[param(symbol = "U1", input)]
    pub u1: f64,
    /// U₂, the control voltage of wheel 2.
    #[param(symbol = "U2", input)]
    pub u2: f64,
    /// U₃, the control voltage of wheel 3.
    #[param(symbol = "U3", input)]
    pub u3: f64,
}

/// The Chaplygin sleigh: a rigid body on a horizontal plane resting on a knife edge at its body
/// point Q, which cannot slide across the blade; the centre of mass lies on the blade's line at
/// the signed distance a from Q (a > 0: ahead of Q in the blade's direction). (x, y) is Q, θ the
/// blade's heading, v the speed of Q along the blade and ω = θ̇; m is the mass and I the moment
/// of inertia about the centre of mass.
///
/// The derived equations are A = diag(m, I + ma²), F = (maω², −maνω) with ν = v:
/// m·v̇ = maω², (I + ma²)·ω̇ = −ma·vω, with the energy integral and the invariant measure
/// dv∧dω/|ω|; the straight motions v = v₀, ω = 0 are steady for every v₀. `omni linearize chaplygin-sleigh --at v=v,omega=0` finds the characteristic
/// polynomial μ·((I + ma²)μ + mav): a zero root, explained by the one-parameter family of
/// straight motions through the point (changing v₀ is again a steady motion: the kernel of B is
/// the v-axis, so the zero root is neutral, not a critical case), and the root
/// μ = −mav/(I + ma²). The straight motion is stable (asymptotically in ω, neutrally in v)
/// exactly when av > 0: the centre of mass leads the knife edge in the direction of motion;
/// with av < 0 the sleigh turns around (Chaplygin 1911; Neimark & Fufaev, *Dynamics of
/// Nonholonomic Systems*, 1972, ch. III; Bloch, *Nonholonomic Mechanics and Control*, §1.7).
#[derive(NonholonomicModel, Clone, Copy, Debug, PartialEq)]
#[model(
    name = "chaplygin-sleigh",
    coordinates(x, y, theta),
    pseudovelocities(v, omega),
    kinematics(x = cos(theta)*v, y = sin(theta)*v, theta = omega),
    kinetic_energy = m/2*((dot(x) - a*sin(theta)*dot(theta))^2
        + (dot(y) + a*cos(theta)*dot(theta))^2) + I/2*dot(theta)^2,
)]
pub struct ChaplyginSleigh {
    /// m, the mass.
    #[param(positive)]
    pub m: f64,
    /// a, the signed distance from the knife edge Q to the centre of mass along the blade.
    pub a: f64,
    /// I, the moment of inertia about the vertical through the centre of mass.
    #[param(symbol = "I", positive)]
    pub inertia: f64,
}

/// The sleigh of §2 of the paper: the omniwheel vehicle with the constraint
/// v_Qξ = R(ν₁ + ΔΛ⁻¹ν₃) = 0 (a knife edge at Q along Qη) and wheel 2 removed. The constraint
/// leaves the pseudovelocities ν₂, ν₃ (ν₁ = −ΔΛ⁻¹ν₃ in the map (2)); wheels 1 and 3 still turn
/// with the body, so A = diag(1 + 2λ², 1 + Δ²Λ⁻² + 2σ²λ²). ρ placed wheel 2 and enters
/// nothing: it is substituted by 0 rather than left a parameter without a meaning.
///
/// Linearized at the straight motion ν₂ = v, ν₃ = 0 its nonzero root is
/// μ = −ΔΛ⁻²v/(1 + Δ²Λ⁻² + 2σ²λ²): stable for v > 0, the Chaplygin sleigh's condition. The
/// friction family `omniwheel-friction` keeps wheel 2: as c → ∞ its finite root tends to
/// −ΔΛ⁻²v/(1 + Δ²Λ⁻² + 2σ²λ² + λ²(ΔΛ⁻¹ + ρ)²), wheel 2 spinning at χ̇₂ = (ΔΛ⁻¹ + ρ)ν₃ under the
/// constraint; the two agree exactly when that wheel does not turn (ρ = −ΔΛ⁻¹, wheel 2 at Q)
/// and always in sign, hence in the stability condition v > 0 (`tests/families.rs`).
#[derive(NonholonomicModel, Clone, Copy, Debug, PartialEq)]
#[model(
    extends(OmniVehicle),
    name = "sleigh-section2",
    replace(
        coordinates(x, y, theta, chi1, chi3),
        pseudovelocities(nu2, nu3),
        kinematics(
            x = -R*cos(theta)*Delta/Lambda*nu3 - R*sin(theta)*nu2,
            y = -R*sin(theta)*Delta/Lambda*nu3 + R*cos(theta)*nu2,
            theta = nu3/Lambda,
        ),
        constraint_matrix(chi1, chi3) = [[1, sigma], [-1, sigma]],
        kinetic_energy = (M*(dot(x)^2 + dot(y)^2) + I_S*dot(theta)^2
            + J*(dot(chi1)^2 + dot(chi3)^2))/2,
    ),
    substitute(rho = 0),
)]
pub struct Section2Sleigh {
    /// λ: J = λ²MR².
    pub lambda: f64,
    /// Λ: I_S = Λ²MR².
    pub big_lambda: f64,
    /// σ = Λ⁻¹δ₁.
    pub sigma: f64,
    /// Δ = D/R, the distance from Q to the centre of mass S in wheel radii.
    #[param(symbol = "Delta", positive)]
    pub delta: f64,
    /// M, the total mass.
    pub mass: f64,
    /// R, the wheel radius.
    pub radius: f64,
}

/// The Chaplygin sleigh on a plane inclined to the horizontal, y pointing up the slope: the
/// potential energy U = mg(y + a·sin θ) of its centre of mass, g the component of gravity along
/// the line of steepest slope (g₀ sin α). U depends on the coordinates, so L* does and the
/// equations read θ: m·v̇ = maω² − mg·sin θ, (I + ma²)·ω̇ = −ma·vω − mga·cos θ. T + U is an
/// integral (proved exactly along the derived equations in `tests/families.rs`). F depends on
/// θ, a shape coordinate of `omni steady`/`omni linearize` (θ̇ = ω): there is no steady motion
/// for a ≠ 0 (the knife edge cannot hold the sleigh against the slope at any heading).
#[derive(NonholonomicModel, Clone, Copy, Debug, PartialEq)]
#[model(
    extends(ChaplyginSleigh),
    name = "sleigh-incline",
    with(potential_energy = m*g*(y + a*sin(theta))),
)]
pub struct SleighIncline {
    /// m, the mass.
    pub m: f64,
    /// a, the signed distance from the knife edge to the centre of mass.
    pub a: f64,
    /// I, the moment of inertia about the centre of mass.
    pub inertia: f64,
    /// g, the component of gravity along the slope.
    #[param(positive)]
    pub g: f64,
}

/// The Chaplygin sleigh whose blade drags: viscous friction −kv along the blade, through the
/// Rayleigh function Φ = −kv²/2 (Q_v = ∂Φ/∂v). Φ is quadratic in ν, so the energy balance is
/// dE/dt = Σ ν_α Q_α = 2Φ = −kv² ≤ 0. The only steady motion is rest (F = 0 forces ω = 0,
/// then v = 0; a straight motion slows down). Linearized there, B = diag(−k, 0): the root −k/m
/// and a zero root whose eigenvector, the ω-axis, is not a family of steady motions
/// (v̇ = aω² there), so the zero root is not neutral but Lyapunov's critical case of one zero
/// root, which the linear approximation does not decide. The centre manifold
/// v = maω²/k + … carries ω̇ = −m²a²ω³/(k(I + ma²)) + …: for a ≠ 0 rest is asymptotically
/// stable, with the slow algebraic decay of a cubic. `omni linearize sleigh-viscous --at
/// "v=0, omega=0"` says so: F does not vanish along the kernel of B, a critical case.
#[derive(NonholonomicModel, Clone, Copy, Debug, PartialEq)]
#[model(
    extends(ChaplyginSleigh),
    name = "sleigh-viscous",
    with(dissipation = -k/2*v^2),
)]
pub struct SleighViscous {
    /// m, the mass.
    pub m: f64,
    /// a, the signed distance from the knife edge to the centre of mass.
    pub a: f64,
    /// I, the moment of inertia about the centre of mass.
    pub inertia: f64,
    /// k, the friction coefficient of the blade (force per speed).
    #[param(positive)]
    pub k: f64,
}

/// A built-in model: its name, a one-line description and its exact equations.
pub struct Builtin {
    /// The name used on the command line.
    pub name: &'static str,
    /// The struct's name (`OmniVehicle`), by which a model file extends it; empty for the
    /// run-time layout models ([`layouts`]), which have no struct.
    pub type_name: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Its exact equations.
    pub equations: fn() -> &'static Equations,
    /// The model's source as the compiler saw it (a variant's: its chain, the base first).
    pub source: &'static str,
    /// Its generated code, from parameter values in declaration order: the struct's, or for a
    /// model made at run time its derive twin's ([`layouts::RegularTriangle`],
    /// [`trains::SleighTrain1`]: equal equations, same order of parameters and state). `None`
    /// would have `omni simulate` run it on the tape; every built-in has generated code.
    pub compiled: Option<crate::simulate::Compile>,
    /// Parameter values and an initial state for examples (`omni simulate`'s `--params` and
    /// `--init` syntax), with which every built-in simulates (`tests/models.rs`).
    pub example: Example,
}

/// A built-in's example point: values in `--params`/`--init` syntax.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Example {
    /// Every parameter the equations of motion depend on.
    pub params: &'static str,
    /// Some nonzero pseudovelocities (and coordinates, where the motion depends on them).
    pub init: &'static str,
}

macro_rules! builtin {
    ($model:ident, $description:expr, $params:expr, $init:expr) => {
        Builtin {
            name: $model::NAME,
            type_name: stringify!($model),
            description: $description,
            equations: $model::equations,
            source: $model::SOURCE,
            compiled: Some(crate::simulate::compile::<$model>),
            example: Example {
                params: $params,
                init: $init,
            },
        }
    };
}

/// The built-in models, in a fixed order.
pub fn builtin() -> Vec<Builtin> {
    vec![
        builtin!(
            OmniVehicle,
            "omniwheel vehicle moving by inertia (paper, section 1)",
            "lambda=0.1, Lambda=1.2, rho=0.5, sigma=0.8",
            "nu1=0.3, nu2=-0.4, nu3=0.5"
        ),
        builtin!(
            OmniVehicleFriction,
            "omniwheel vehicle with viscous friction along Qξ (paper, section 2)",
            "lambda=0.1, Lambda=1.2, rho=0.5, sigma=0.8, Delta=0.3, c=0.5",
            "nu1=0.3, nu2=-0.4, nu3=0.5"
        ),
        builtin!(
            OmniVehicleControlled,
            "omniwheel vehicle under constant motor control (paper, section 3)",
            "lambda=0.1, Lambda=1.2, rho=0.5, sigma=0.8, b=1, c=1, M=1, R=0.5, U1=0.2, U2=-0.1, U3=0.3",
            "nu1=0.3, nu2=-0.4, nu3=0.5"
        ),
        builtin!(
            ChaplyginSleigh,
            "Chaplygin sleigh: knife edge, centre of mass at signed distance a along the blade",
            "m=1, a=0.5, I=0.8",
            "v=1, omega=0.3"
        ),
        builtin!(
            Section2Sleigh,
            "the paper's vehicle with v_Qξ = 0 and wheel 2 removed (paper, section 2)",
            "lambda=0.1, Lambda=1.2, sigma=0.8, Delta=0.3",
            "nu2=1, nu3=0.3"
        ),
        builtin!(
            SleighIncline,
            "Chaplygin sleigh on an inclined plane (potential energy of the coordinates)",
            "m=1, a=0.5, I=0.8, g=0.2",
            "v=1, omega=0.3"
        ),
        builtin!(
            SleighViscous,
            "Chaplygin sleigh with viscous friction along the blade",
            "m=1, a=0.5, I=0.8, k=0.4",
            "v=1, omega=0.3"
        ),
        builtin!(
            TwoWheeledVehicle,
            "dynamically symmetric two-wheeled vehicle, free: reduces to the Chaplygin sleigh",
            "m_b=1, l=0.3, I_b=0.5, m_w=0.2, J=0.05, K=0.02, b=0.4, r=0.15",
            "v=1, omega=0.3"
        ),
        builtin!(
            OmniVehicleIncline,
            "omniwheel vehicle on an inclined plane (gravity along the slope)",
            "lambda=0.1, Lambda=1.2, rho=0.5, sigma=0.8, R=1, g=0.2",
            "nu1=0.3, nu2=-0.4, nu3=0.5"
        ),
        builtin!(
            RollingDisc,
            "rolling disc on a horizontal plane, free to lean, turn and spin",
            "m=1, R=0.5, K=0.25, J=0.125, g=9.8",
            "theta=0.2, w_theta=0.1, w_phi=1, w_psi=-3"
        ),
        Builtin {
            name: "regular-triangle",
            type_name: "",
            description: "three omniwheels at the vertices of a regular triangle, free",
            equations: layouts::regular_triangle,
            source: layouts::REGULAR_TRIANGLE.0,
            compiled: Some(crate::simulate::compile::<layouts::RegularTriangle>),
            example: Example {
                params: "lambda=0.1, Lambda=1.2, d=0.8",
                init: "nu1=0.3, nu2=-0.4, nu3=0.5",
            },
        },
        Builtin {
            name: "regular-triangle-friction",
            type_name: "",
            description: "the regular triangle with viscous friction on the wheel axles",
            equations: layouts::regular_triangle_friction,
            source: layouts::REGULAR_TRIANGLE_FRICTION.0,
            compiled: Some(crate::simulate::compile::<layouts::RegularTriangleFriction>),
            example: Example {
                params: "lambda=0.1, Lambda=1.2, d=0.8, c=0.5",
                init: "nu1=0.3, nu2=-0.4, nu3=0.5",
            },
        },
        Builtin {
            name: "four-wheel",
            type_name: "",
            description:
                "four omniwheels at 45° at the corners of a rectangle (mecanum idealization)",
            equations: layouts::four_wheel,
            source: layouts::FOUR_WHEEL.0,
            compiled: Some(crate::simulate::compile::<layouts::FourWheel>),
            example: Example {
                params: "lambda=0.1, Lambda=1.2, a=0.6, b=0.4",
                init: "nu1=0.3, nu2=-0.4, nu3=0.5",
            },
        },
    ]
    .into_iter()
    .chain(trains::builtin())
    .collect()
}

/// A built-in by the Rust path a model file's `extends(...)` gives: its last segment is the
/// struct's name (`OmniVehicle`, `omni::models::OmniVehicle`).
pub fn find_type(path: &str) -> Option<Builtin> {
    let last = path.rsplit("::").next()?;
    builtin()
        .into_iter()
        .find(|b| !b.type_name.is_empty() && b.type_name == last)
}

/// A built-in model by name.
pub fn find(name: &str) -> Option<Builtin> {
    builtin().into_iter().find(|b| b.name == name)
}
