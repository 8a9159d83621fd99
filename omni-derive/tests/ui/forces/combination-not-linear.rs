use omni::NonholonomicModel;

// A combination is linear in the inputs; it cannot use a coordinate or a square.
#[derive(NonholonomicModel)]
#[model(
    coordinates(x),
    pseudovelocities(v),
    kinematics(x = v),
    kinetic_energy = m*dot(x)^2/2,
    forces(x = F),
    combine(u = F^2, w = x*F),
)]
struct Pushed {
    #[param(positive)] m: f64,
    #[param(input)] F: f64,
}

fn main() {}
