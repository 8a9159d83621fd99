use omni::models::ChaplyginSleigh;
use omni::NonholonomicModel;

#[derive(NonholonomicModel)]
#[model(extends(ChaplyginSleigh), name = "variant", with(dissipation = -k/2*v^2))]
pub struct Variant {
    pub m: f64,
    pub inertia: f64,
    #[param(positive)]
    pub k: f64,
}

fn main() {}
