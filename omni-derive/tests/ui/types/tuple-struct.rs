use omni::NonholonomicModel;

#[derive(NonholonomicModel)]
#[model(
    coordinates(x),
    pseudovelocities(v),
    kinematics(x = v),
    kinetic_energy = m*dot(x)^2/2,
)]
struct Particle(f64);

fn main() {}
