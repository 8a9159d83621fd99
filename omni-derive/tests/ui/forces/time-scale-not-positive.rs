use omni::NonholonomicModel;

// The time scale needs a sign: k is declared real.
#[derive(NonholonomicModel)]
#[model(
    coordinates(x),
    pseudovelocities(v),
    kinematics(x = v),
    kinetic_energy = m*dot(x)^2/2,
    forces(x = -k*dot(x)),
    time_scale = k/m,
)]
struct Damped {
    #[param(positive)] m: f64,
    k: f64,
}

fn main() {}
