//! Three trailers hitched behind the knife edges (`omni::models::trains::sleigh_train(3)`):
//! the derivation gives A and F, but ν̇ = A⁻¹F is not formed (Cramer's numerators pass their
//! bound), and the generated code needs it in closed form, so the derive refuses at the struct
//! and points to the run-time derivation.
use omni::NonholonomicModel;

#[derive(NonholonomicModel)]
#[model(
    name = "three-trailers",
    coordinates(x, y, theta, psi1, psi2, psi3),
    pseudovelocities(v, omega),
    kinematics(
        x = cos(theta)*v,
        y = sin(theta)*v,
        theta = omega,
        psi1 = omega - (sin(psi1)*(v) - b*cos(psi1)*(omega))/l,
        psi2 = (sin(psi1)*(v) - b*cos(psi1)*(omega))/l - (sin(psi2)*((cos(psi1)*(v) + b*sin(psi1)*(omega))) - b*cos(psi2)*((sin(psi1)*(v) - b*cos(psi1)*(omega))/l))/l,
        psi3 = (sin(psi2)*((cos(psi1)*(v) + b*sin(psi1)*(omega))) - b*cos(psi2)*((sin(psi1)*(v) - b*cos(psi1)*(omega))/l))/l - (sin(psi3)*((cos(psi2)*((cos(psi1)*(v) + b*sin(psi1)*(omega))) + b*sin(psi2)*((sin(psi1)*(v) - b*cos(psi1)*(omega))/l))) - b*cos(psi3)*((sin(psi2)*((cos(psi1)*(v) + b*sin(psi1)*(omega))) - b*cos(psi2)*((sin(psi1)*(v) - b*cos(psi1)*(omega))/l))/l))/l,
    ),
    kinetic_energy = m/2*((dot(x) - a*sin(theta)*dot(theta))^2 + (dot(y) + a*cos(theta)*dot(theta))^2)
        + I/2*dot(theta)^2
        + m_t/2*(dot(x)^2 + dot(y)^2
            + 2*b*(dot(theta))*(dot(x)*sin(theta) - dot(y)*cos(theta))
            + b^2*(dot(theta))^2
            + 2*b*(l - c)*(dot(theta))*(dot(theta) - dot(psi1))*cos(psi1)
            + 2*(l - c)*(dot(theta) - dot(psi1))*(dot(x)*sin(theta - psi1) - dot(y)*cos(theta - psi1))
            + (l - c)^2*(dot(theta) - dot(psi1))^2)
        + J/2*(dot(theta) - dot(psi1))^2
        + m_t/2*(dot(x)^2 + dot(y)^2
            + 2*b*(dot(theta))*(dot(x)*sin(theta) - dot(y)*cos(theta))
            + b^2*(dot(theta))^2
            + 2*b*(b + l)*(dot(theta))*(dot(theta) - dot(psi1))*cos(psi1)
            + 2*b*(l - c)*(dot(theta))*(dot(theta) - dot(psi1) - dot(psi2))*cos(psi1 + psi2)
            + 2*(b + l)*(dot(theta) - dot(psi1))*(dot(x)*sin(theta - psi1) - dot(y)*cos(theta - psi1))
            + (b + l)^2*(dot(theta) - dot(psi1))^2
            + 2*(b + l)*(l - c)*(dot(theta) - dot(psi1))*(dot(theta) - dot(psi1) - dot(psi2))*cos(psi2)
            + 2*(l - c)*(dot(theta) - dot(psi1) - dot(psi2))*(dot(x)*sin(theta - psi1 - psi2) - dot(y)*cos(theta - psi1 - psi2))
            + (l - c)^2*(dot(theta) - dot(psi1) - dot(psi2))^2)
        + J/2*(dot(theta) - dot(psi1) - dot(psi2))^2
        + m_t/2*(dot(x)^2 + dot(y)^2
            + 2*b*(dot(theta))*(dot(x)*sin(theta) - dot(y)*cos(theta))
            + b^2*(dot(theta))^2
            + 2*b*(b + l)*(dot(theta))*(dot(theta) - dot(psi1))*cos(psi1)
            + 2*b*(b + l)*(dot(theta))*(dot(theta) - dot(psi1) - dot(psi2))*cos(psi1 + psi2)
            + 2*b*(l - c)*(dot(theta))*(dot(theta) - dot(psi1) - dot(psi2) - dot(psi3))*cos(psi1 + psi2 + psi3)
            + 2*(b + l)*(dot(theta) - dot(psi1))*(dot(x)*sin(theta - psi1) - dot(y)*cos(theta - psi1))
            + (b + l)^2*(dot(theta) - dot(psi1))^2
            + 2*(b + l)*(b + l)*(dot(theta) - dot(psi1))*(dot(theta) - dot(psi1) - dot(psi2))*cos(psi2)
            + 2*(b + l)*(l - c)*(dot(theta) - dot(psi1))*(dot(theta) - dot(psi1) - dot(psi2) - dot(psi3))*cos(psi2 + psi3)
            + 2*(b + l)*(dot(theta) - dot(psi1) - dot(psi2))*(dot(x)*sin(theta - psi1 - psi2) - dot(y)*cos(theta - psi1 - psi2))
            + (b + l)^2*(dot(theta) - dot(psi1) - dot(psi2))^2
            + 2*(b + l)*(l - c)*(dot(theta) - dot(psi1) - dot(psi2))*(dot(theta) - dot(psi1) - dot(psi2) - dot(psi3))*cos(psi3)
            + 2*(l - c)*(dot(theta) - dot(psi1) - dot(psi2) - dot(psi3))*(dot(x)*sin(theta - psi1 - psi2 - psi3) - dot(y)*cos(theta - psi1 - psi2 - psi3))
            + (l - c)^2*(dot(theta) - dot(psi1) - dot(psi2) - dot(psi3))^2)
        + J/2*(dot(theta) - dot(psi1) - dot(psi2) - dot(psi3))^2,
)]
struct ThreeTrailers {
    #[param(positive)] m: f64,
    a: f64,
    #[param(symbol = "I", positive)] inertia: f64,
    #[param(positive)] b: f64,
    #[param(positive)] l: f64,
    #[param(positive)] m_t: f64,
    c: f64,
    #[param(symbol = "J", positive)] trailer_inertia: f64,
}

fn main() {}
