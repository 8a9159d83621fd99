use omni::NonholonomicModel;

#[derive(NonholonomicModel)]
#[model(
    coordinates(x, phi),
    pseudovelocities(v),
    kinematics(x = v),
    constraint_matrix(phi) = [[1/R]],
    kinetic_energy = (m*dot(x)^3 + J*dot(phi)^2)/2,
)]
struct Disk {
    #[param(positive)] m: f64,
    #[param(positive)] J: f64,
    #[param(positive)] R: f64,
}

fn main() {}
