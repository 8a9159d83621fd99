use omni::models::OmniVehicleFriction;
use omni::NonholonomicModel;

#[derive(NonholonomicModel)]
#[model(extends(OmniVehicleFriction), name = "variant", with(dissipation = -c/2*nu1^2))]
pub struct Variant {
    pub lambda: f64,
    pub big_lambda: f64,
    pub rho: f64,
    pub sigma: f64,
    pub delta: f64,
    pub c: f64,
    pub mass: f64,
    pub radius: f64,
}

fn main() {}
