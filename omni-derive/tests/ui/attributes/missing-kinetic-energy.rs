use omni::NonholonomicModel;

#[derive(NonholonomicModel)]
#[model(
    coordinates(x, phi),
    pseudovelocities(v),
    kinematics(x = v),
    constraint_matrix(phi) = [[1/R]],
)]
struct Disk {
    #[param(positive)] R: f64,
}

fn main() {}
