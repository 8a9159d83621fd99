use omni::NonholonomicModel;

// Two combinations of the same input direction cannot be inverted.
#[derive(NonholonomicModel)]
#[model(
    coordinates(x, y),
    pseudovelocities(vx, vy),
    kinematics(x = vx, y = vy),
    kinetic_energy = m*(dot(x)^2 + dot(y)^2)/2,
    forces(x = F1 + F2, y = F1 - F2),
    combine(a = F1 + F2, b = 2*F1 + 2*F2),
)]
struct Pushed {
    #[param(positive)] m: f64,
    #[param(input)] F1: f64,
    #[param(input)] F2: f64,
}

fn main() {}
