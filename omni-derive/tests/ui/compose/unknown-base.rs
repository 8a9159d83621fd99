use omni::NonholonomicModel;

#[derive(NonholonomicModel)]
#[model(extends(NoSuchSleigh), name = "variant", with(dissipation = -k/2*v^2))]
pub struct Variant {
    pub m: f64,
    #[param(positive)]
    pub k: f64,
}

fn main() {}
