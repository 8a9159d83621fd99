use omni::NonholonomicModel;

#[derive(NonholonomicModel)]
#[model(
    coordinates(x, phi),
    pseudovelocities(v),
    kinematics(x = r*v),
    constraint_matrix(phi) = [[1/R]],
    kinetic_energy = (m*dot(x)^2 + I*dot(phi)^2)/2,
)]
struct Disk {
    #[param(positive)] m: f64,
    #[param(positive)] J: f64,
    #[param(positive)] R: f64,
}

fn main() {
    let d = Disk { m: 1.0, J: 0.5, R: 0.5 };
    let q = omni::nalgebra::SVector::from([0.0, 0.0]);
    let nu = omni::nalgebra::SVector::from([1.0]);
    let _ = (Disk::equations(), d.acceleration(&q, &nu), d.kinematics(&q, &nu));
}
