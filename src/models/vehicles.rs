//! Wheeled vehicles beyond the paper's §1–3: the dynamically symmetric two-wheeled vehicle that
//! reduces to the Chaplygin sleigh, the paper's omniwheel vehicle on an inclined plane, and the
//! rolling disc.

use super::OmniVehicle;
use crate::NonholonomicModel;

/// The dynamically symmetric two-wheeled vehicle without control and friction (E. A. Devyanin's
/// model, the paper's reference [5]; Neimark & Fufaev, *Dynamics of Nonholonomic Systems*, 1972,
/// ch. III; Bloch, *Nonholonomic Mechanics and Control*, 2003; Borisov & Mamaev, "The dynamics
/// of a Chaplygin sleigh", J. Appl. Math. Mech. 73, 2009).
///
/// A rigid body carries two equal wheels of radius r on a common axle, at the distances ±b from
/// the axle's midpoint Q; the wheels turn freely on the axle (no motor, no friction in the
/// bearings) and roll on a horizontal plane without slipping, forwards or sideways; a third
/// support (a ball caster) carries part of the weight and exerts no horizontal force. (x, y) is
/// Q, θ the heading, φ₁ the left and φ₂ the right wheel's angle of rotation; v is the speed of
/// Q along the heading and ω = θ̇. The body has mass m_b and moment of inertia I_b about the
/// vertical through its centre of mass, which lies on the vehicle's axis of symmetry at the
/// signed distance l ahead of Q; each wheel has mass m_w, moment of inertia J about its axle
/// and K about a diameter.
///
/// "Dynamically symmetric" is read as the paper's reduction needs it: the mass distribution is
/// symmetric about the vertical plane through the axis of symmetry (equal wheels at equal
/// distances, the body's centre of mass on the axis), so that L* has no vω term. Rolling gives
/// φ̇₁ = (v − bω)/r, φ̇₂ = (v + bω)/r, and the no-slip condition across the axle is the
/// knife edge of the Chaplygin sleigh at Q. The derived equations are
///
/// ```text
/// (m_b + 2m_w + 2J/r²) v̇ = m_b l ω²,
/// (I_b + m_b l² + 2m_w b² + 2K + 2Jb²/r²) ω̇ = −m_b l vω,
/// ```
///
/// the sleigh's equations m v̇ = maω², (I + ma²) ω̇ = −mavω exactly under the identification
/// m = m_b + 2m_w + 2J/r², ma = m_b l, I + ma² = I_b + m_b l² + 2m_w b² + 2K + 2Jb²/r²
/// (I > I_b > 0, so the sleigh is a physical one): the wheels' spin and mass add to the
/// translational inertia and to the moment about Q, and only the body's first moment m_b l
/// couples v and ω. The straight motion is stable exactly when lv > 0, the body's centre of
/// mass leading the axle (`tests/vehicles.rs`, with the reduction checked by derivation).
#[derive(NonholonomicModel, Clone, Copy, Debug, PartialEq)]
#[model(
    name = "two-wheeled",
    coordinates(x, y, theta, phi1, phi2),
    pseudovelocities(v, omega),
    kinematics(x = cos(theta)*v, y = sin(theta)*v, theta = omega),
    constraint_matrix(phi1, phi2) = [[1/r, -b/r], [1/r, b/r]],
    kinetic_energy = m_b/2*((dot(x) - l*sin(theta)*dot(theta))^2
            + (dot(y) + l*cos(theta)*dot(theta))^2) + I_b/2*dot(theta)^2
        + m_w/2*((dot(x) - b*cos(theta)*dot(theta))^2 + (dot(y) - b*sin(theta)*dot(theta))^2)
        + m_w/2*((dot(x) + b*cos(theta)*dot(theta))^2 + (dot(y) + b*sin(theta)*dot(theta))^2)
        + J/2*(dot(phi1)^2 + dot(phi2)^2) + K*dot(theta)^2,
)]
pub struct TwoWheeledVehicle {
    /// m_b, the body's mass (without the wheels).
    #[param(symbol = "m_b", positive)]
    pub body_mass: f64,
    /// l, the signed distance from the axle's midpoint Q to the body's centre of mass, along
    /// the heading.
    pub l: f64,
    /// I_b, the body's moment of inertia about the vertical through its centre of mass.
    #[param(symbol = "I_b", positive)]
    pub body_inertia: f64,
    /// m_w, the mass of each wheel.
    #[param(symbol = "m_w", positive)]
    pub wheel_mass: f64,
    /// J, each wheel's moment of inertia about its axle.
    #[param(symbol = "J", positive)]
    pub wheel_axial: f64,
    /// K, each wheel's moment of inertia about a diameter.
    #[param(symbol = "K", positive)]
    pub wheel_diametral: f64,
    /// b, half the track: the distance from Q to each wheel's centre.
    #[param(positive)]
    pub b: f64,
    /// r, the wheel radius.
    #[param(positive)]
    pub r: f64,
}

/// The omniwheel vehicle of §1 on a plane inclined to the horizontal: y points up the line of
/// steepest slope and g is the component of gravity along it (g₀ sin α). (x, y) is the centre
/// of mass S of the whole vehicle, so the potential energy is U = Mgy; it depends on the
/// coordinates, so L* = T* − U does. Divided by MR² as the base is, the generalized forces are
/// −(g/R)(sin θ, cos θ, 0): gravity acts on ν₁, ν₂ and exerts no moment about S, so the linear
/// integral of §1, ∂T*/∂ν₃ = MR²(A₃ν₃ − κA₃ν₁), survives the slope, and the energy
/// T + U = MR²νᵀAν/2 + Mgy is an integral (both proved exactly along the equations in
/// `tests/vehicles.rs`). There is no steady motion: with ν₃ = 0 the free part of F vanishes
/// and gravity does not, with ν₃ ≠ 0 θ turns and so does the force (the vehicle slides down
/// the slope on its rolling wheels).
#[derive(NonholonomicModel, Clone, Copy, Debug, PartialEq)]
#[model(
    extends(OmniVehicle),
    name = "omniwheel-incline",
    with(potential_energy = M*g*y),
)]
pub struct OmniVehicleIncline {
    /// λ: J = λ²MR².
    pub lambda: f64,
    /// Λ: I_S = Λ²MR².
    pub big_lambda: f64,
    /// ρ = Λ⁻¹(δ₂ − Δ).
    pub rho: f64,
    /// σ = Λ⁻¹δ₁.
    pub sigma: f64,
    /// M, the total mass.
    pub mass: f64,
    /// R, the wheel radius.
    pub radius: f64,
    /// g, the component of gravity along the slope.
    #[param(positive)]
    pub g: f64,
}

/// The rolling disc: a thin rigid disc (or any body of revolution with a sharp rim) of radius R
/// rolling without slipping on a horizontal plane, free to lean, turn and spin (Neimark &
/// Fufaev, *Dynamics of Nonholonomic Systems*, 1972, ch. III; O'Reilly, "The dynamics of rolling
/// disks and sliding disks", Nonlinear Dyn. 10, 1996, 287–305).
///
/// (x, y) is the geometric contact point P, φ the heading of the rolling direction
/// t = (cos φ, sin φ, 0), θ the lean from the vertical (θ = 0 upright) and ψ the spin. With
/// e = (−sin φ, cos φ, 0) the unit vector from the contact point to the centre is
/// u = cos θ ẑ + sin θ e, the centre G = P + Ru and the axis n = t × u (n·ẑ = sin θ); the
/// angular velocity is ω = φ̇ẑ − θ̇t + ψ̇n. Rolling without slipping, v_G = ω × Ru, gives
/// Ṗ = −Rψ̇t: ẋ = −R cos φ ψ̇, ẏ = −R sin φ ψ̇, with the pseudovelocities (θ̇, φ̇, ψ̇). The
/// kinetic energy is T = m|Ġ|²/2 + (K(θ̇² + φ̇² cos²θ) + J(ψ̇ + φ̇ sin θ)²)/2, K the moment of
/// inertia about a diameter and J about the axis (the literature's A and C; a uniform thin disc
/// has K = mR²/4, J = mR²/2), and U = mgR cos θ.
///
/// A and F depend on the lean θ alone, a shape coordinate of `omni steady` and
/// `omni linearize` (θ̇ = w_θ). The upright straight rolling θ = 0, w_θ = w_φ = 0, w_ψ = ω is
/// a steady motion for every ω, and the linear approximation there is neutral exactly when
/// ω² > KmgR/(J(J + mR²)) (for the uniform disc ω² > g/(3R)), the classical condition, and
/// unstable below it. The steady turning at a constant lean θ₀ with the turning rate Ω = w_φ
/// obeys (J + mR²)ω₃Ω cos θ₀ − KΩ² sin θ₀ cos θ₀ + mgR sin θ₀ = 0, ω₃ = w_ψ + Ω sin θ₀ the
/// spin about the axis. The energy T + U is an integral, and cos²θ dθ dν an invariant measure
/// (`tests/disc.rs` checks all of it exactly; `docs/vehicles.md`).
#[derive(NonholonomicModel, Clone, Copy, Debug, PartialEq)]
#[model(
    name = "rolling-disc",
    coordinates(x, y, phi, theta, psi),
    pseudovelocities(w_theta, w_phi, w_psi),
    kinematics(
        x = -R*cos(phi)*w_psi,
        y = -R*sin(phi)*w_psi,
        phi = w_phi,
        theta = w_theta,
        psi = w_psi,
    ),
    kinetic_energy = m/2*((dot(x) - R*cos(theta)*sin(phi)*dot(theta)
            - R*sin(theta)*cos(phi)*dot(phi))^2
        + (dot(y) + R*cos(theta)*cos(phi)*dot(theta) - R*sin(theta)*sin(phi)*dot(phi))^2
        + R^2*sin(theta)^2*dot(theta)^2)
        + K/2*(dot(theta)^2 + cos(theta)^2*dot(phi)^2)
        + J/2*(dot(psi) + sin(theta)*dot(phi))^2,
    potential_energy = m*g*R*cos(theta),
)]
pub struct RollingDisc {
    /// m, the mass.
    #[param(positive)]
    pub m: f64,
    /// R, the radius.
    #[param(symbol = "R", positive)]
    pub radius: f64,
    /// K, the moment of inertia about a diameter through the centre (the literature's A).
    #[param(symbol = "K", positive)]
    pub diametral: f64,
    /// J, the moment of inertia about the axis (the literature's C).
    #[param(symbol = "J", positive)]
    pub axial: f64,
    /// g, the acceleration of gravity.
    #[param(positive)]
    pub g: f64,
}
