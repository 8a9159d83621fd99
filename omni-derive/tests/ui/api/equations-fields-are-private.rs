use omni::NonholonomicModel;

/// The derived equations are read through accessors (`mass_matrix()`, `spec()`, …); their
/// fields are omni-core's own.
#[derive(NonholonomicModel)]
#[model(
    coordinates(x, phi),
    pseudovelocities(v),
    kinematics(x = v),
    constraint_matrix(phi) = [[1/R]],
    kinetic_energy = (m*dot(x)^2 + J*dot(phi)^2)/2,
)]
struct Disk {
    #[param(positive)]
    m: f64,
    #[param(symbol = "J", positive)]
    inertia: f64,
    #[param(positive)]
    R: f64,
}

fn main() {
    let _ = &Disk::equations().mass_matrix;
}
