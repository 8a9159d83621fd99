use omni::nalgebra::SVector;
use omni::NonholonomicModel;

/// A rolling disk reduced to a particle on a line, with a wheel of inertia J.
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
    assert_eq!(Disk::NAME, "disk");
    assert_eq!((Disk::COORDINATES, Disk::PSEUDOVELOCITIES, Disk::PARAMETERS), (2, 1, 3));
    let eqs = Disk::equations();
    assert_eq!(eqs.mass_matrix().nrows(), 1);
    let d = Disk { m: 2.0, inertia: 0.5, R: 0.5 };
    assert_eq!(d.parameter_values(), [2.0, 0.5, 0.5]);
    let q = SVector::from([0.0, 0.0]);
    let nu = SVector::from([3.0]);
    let a = d.mass_matrix(&q);
    assert!((a[(0, 0)] - 4.0).abs() < 1e-12); // m + J/R²
    assert!(d.rhs(&q, &nu)[0].abs() < 1e-12);
    assert!(d.acceleration(&q, &nu)[0].abs() < 1e-12);
    let qdot = d.kinematics(&q, &nu);
    assert!((qdot[0] - 3.0).abs() < 1e-12 && (qdot[1] - 6.0).abs() < 1e-12);
    assert!((d.energy(&q, &nu) - 18.0).abs() < 1e-12); // (m + J/R²) v²/2
}
