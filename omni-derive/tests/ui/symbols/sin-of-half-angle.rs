use omni::NonholonomicModel;

#[derive(NonholonomicModel)]
#[model(
    coordinates(x, y, theta),
    pseudovelocities(v, w),
    kinematics(
        x = cos(theta)*v,
        y = sin(theta/2)*v,
        theta = w,
    ),
    kinetic_energy = (m*(dot(x)^2 + dot(y)^2) + I*dot(theta)^2)/2,
)]
struct Skate {
    #[param(positive)] m: f64,
    #[param(positive)] I: f64,
}

fn main() {}
