use omni::NonholonomicModel;

#[derive(NonholonomicModel)]
#[model(
    coordinates(x),
    pseudovelocities(v),
    kinematics(x = v),
    kinetic_energy = m*dot(x)^2/2,
)]
enum Particle {
    Light,
    Heavy,
}

fn main() {}
