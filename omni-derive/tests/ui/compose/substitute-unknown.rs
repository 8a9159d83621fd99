use omni::models::ChaplyginSleigh;
use omni::NonholonomicModel;

#[derive(NonholonomicModel)]
#[model(extends(ChaplyginSleigh), name = "variant", substitute(b = 0))]
pub struct Variant {
    pub m: f64,
    pub a: f64,
    pub inertia: f64,
}

fn main() {}
