//! The paper's vehicles as library models, written with the derive exactly as a user would.

use crate::{Equations, NonholonomicModel};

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
    name = "omniwheel-friction",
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
    dissipation = -c*M*R^2/2*(nu1 + Delta/Lambda*nu3)^2,
    normalize = M*R^2,
)]
pub struct OmniVehicleFriction {
    /// λ: J = λ²MR².
    #[param(positive)]
    pub lambda: f64,
    /// Λ: I_S = Λ²MR².
    #[param(symbol = "Lambda", positive)]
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
    #[param(symbol = "M", positive)]
    pub mass: f64,
    /// R, the wheel radius.
    #[param(symbol = "R", positive)]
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
    name = "omniwheel-controlled",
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
    forces(
        chi1 = b*U1 - c*dot(chi1),
        chi2 = b*U2 - c*dot(chi2),
        chi3 = b*U3 - c*dot(chi3),
    ),
    normalize = M*R^2,
    time_scale = c/(M*R^2),
    combine(
        u1 = M*R^2*b/c^2*(-U2),
        u2 = M*R^2*b/c^2*(U1 - U3),
        u3 = M*R^2*b/c^2*(sigma*U1 + rho*U2 + sigma*U3),
    ),
)]
pub struct OmniVehicleControlled {
    /// λ: J = λ²MR².
    #[param(positive)]
    pub lambda: f64,
    /// Λ: I_S = Λ²MR².
    #[param(symbol = "Lambda", positive)]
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
    #[param(symbol = "M", positive)]
    pub mass: f64,
    /// R, the wheel radius.
    #[param(symbol = "R", positive)]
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

/// A built-in model: its name, a one-line description and its exact equations.
pub struct Builtin {
    /// The name used on the command line.
    pub name: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Its exact equations.
    pub equations: fn() -> &'static Equations,
    /// The model's source as the compiler saw it.
    pub source: &'static str,
}

/// The built-in models, in a fixed order.
pub fn builtin() -> Vec<Builtin> {
    vec![
        Builtin {
            name: OmniVehicle::NAME,
            description: "omniwheel vehicle moving by inertia (paper, section 1)",
            equations: OmniVehicle::equations,
            source: OmniVehicle::SOURCE,
        },
        Builtin {
            name: OmniVehicleFriction::NAME,
            description: "omniwheel vehicle with viscous friction along Qξ (paper, section 2)",
            equations: OmniVehicleFriction::equations,
            source: OmniVehicleFriction::SOURCE,
        },
        Builtin {
            name: OmniVehicleControlled::NAME,
            description: "omniwheel vehicle under constant motor control (paper, section 3)",
            equations: OmniVehicleControlled::equations,
            source: OmniVehicleControlled::SOURCE,
        },
    ]
}

/// A built-in model by name.
pub fn find(name: &str) -> Option<Builtin> {
    builtin().into_iter().find(|b| b.name == name)
}
