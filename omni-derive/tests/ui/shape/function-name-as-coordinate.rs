use omni::NonholonomicModel;

#[derive(NonholonomicModel)]
#[model(
    coordinates(x, cos),
    pseudovelocities(v),
    kinematics(x = v),
    constraint_matrix(cos) = [[1/R]],
    kinetic_energy = (m*dot(x)^2 + J*dot(cos)^2)/2,
)]
struct Disk {
    #[param(positive)] m: f64,
    #[param(positive)] J: f64,
    #[param(positive)] R: f64,
}

fn main() {}
