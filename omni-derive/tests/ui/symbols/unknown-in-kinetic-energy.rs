use omni::NonholonomicModel;

#[derive(NonholonomicModel)]
#[model(
    coordinates(x, phi),
    pseudovelocities(v),
    kinematics(x = v),
    constraint_matrix(phi) = [[1/R]],
    kinetic_energy = (m*dot(x)^2 + I*dot(phi)^2)/2,
)]
struct Disk {
    #[param(positive)] m: f64,
    #[param(positive)] J: f64,
    #[param(positive)] R: f64,
}

fn main() {
    let eqs = Disk::equations();
    let d = Disk { m: 1.0, J: 0.5, R: 0.5 };
    let _ = (eqs, d.mass_matrix(&omni::nalgebra::SVector::from([0.0, 0.0])));
}
