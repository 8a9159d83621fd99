use omni::models::ChaplyginSleigh;
use omni::NonholonomicModel;

/// A variant of a built-in in a crate of its own, with the base's fields and one new.
#[derive(NonholonomicModel)]
#[model(extends(ChaplyginSleigh), name = "turn-damper", with(dissipation = -k/2*omega^2))]
pub struct TurnDamper {
    pub m: f64,
    pub a: f64,
    pub inertia: f64,
    #[param(positive)]
    pub k: f64,
}

fn main() {
    let s = TurnDamper { m: 1.0, a: 0.5, inertia: 1.0, k: 2.0 };
    let q = TurnDamper::config(&[0.0, 0.0, 0.0]);
    let nu = TurnDamper::velocity(&[1.0, 1.0]);
    // F = (maω², −maνω − kω) = (0.5, −2.5).
    let f = s.rhs(&q, &nu);
    assert_eq!((f[0], f[1]), (0.5, -2.5));
}
