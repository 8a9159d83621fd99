//! §2 of the paper, the forces part: the omniwheel vehicle with viscous friction. Eq. (4) is
//! compared with the derivation as printed; the energy balance is exact.

use crate::common::{formula, snapshot};
use omni::core::algebra::{Format, Printer, RatFunc};
use omni::core::mechanics::{lagrange, IntegralKind};
use omni::models::{OmniVehicle, OmniVehicleFriction};
use omni::{Equations, NonholonomicModel};

fn eq() -> &'static Equations {
    OmniVehicleFriction::equations()
}

fn f(text: &str) -> RatFunc {
    formula(&eq().spec.symbols, text)
}

#[test]
fn equation_4_as_printed() {
    // A₁ν̇₁ − κA₃ν̇₃ = Λ⁻¹ν₂ν₃ − c(ν₁ + ΔΛ⁻¹ν₃), A₂ν̇₂ = −Λ⁻¹ν₁ν₃,
    // −κA₃ν̇₁ + A₃ν̇₃ = −cΔΛ⁻¹(ν₁ + ΔΛ⁻¹ν₃); A is the free vehicle's.
    let e = eq();
    let printed = [
        "nu2*nu3/Lambda - c*(nu1 + Delta/Lambda*nu3)",
        "-nu1*nu3/Lambda",
        "-c*Delta/Lambda*(nu1 + Delta/Lambda*nu3)",
    ];
    let got: Vec<RatFunc> = printed.iter().map(|t| f(t)).collect();
    assert_eq!(e.rhs, got);
    let p = Printer::new(&e.spec.symbols);
    let free = OmniVehicle::equations();
    let q = Printer::new(&free.spec.symbols);
    for i in 0..3 {
        for j in 0..3 {
            assert_eq!(
                p.print(&e.mass_matrix[(i, j)], Format::Ascii),
                q.print(&free.mass_matrix[(i, j)], Format::Ascii)
            );
        }
    }
    let text: Vec<String> = e
        .rhs
        .iter()
        .enumerate()
        .map(|(k, x)| format!("F{} = {}", k + 1, p.print(x, Format::Unicode)))
        .collect();
    snapshot!("section2-rhs", text.join("\n"));
}

#[test]
fn energy_balance_is_the_power_of_the_friction() {
    // dh/dt = Σ ν_α Q_α = 2Φ: the energy is no longer an integral.
    let e = eq();
    assert!(!e
        .first_integrals
        .iter()
        .any(|i| i.kind == IntegralKind::Energy));
    let mut power = RatFunc::zero();
    for (a, q) in e.generalized_forces.iter().enumerate() {
        power = &power + &(&RatFunc::var(e.spec.nu(a)) * q);
    }
    assert_eq!(e.time_derivative(&e.energy), power);
    assert_eq!(power, &e.spec.dissipation * &RatFunc::int(2));
}

#[test]
fn friction_free_limit_is_the_free_vehicle() {
    let e = eq();
    let c = e.spec.symbols.var_named("c").expect("c");
    let at_zero: Vec<RatFunc> = e
        .rhs
        .iter()
        .map(|x| {
            x.subs(&|v| (v == c).then(RatFunc::zero))
                .expect("polynomial")
        })
        .collect();
    assert_eq!(
        at_zero,
        vec![f("nu2*nu3/Lambda"), f("-nu1*nu3/Lambda"), RatFunc::zero()]
    );
}

#[test]
fn tatarinov_and_lagrange_agree_with_forces() {
    let (a, rhs) = lagrange::mass_matrix_and_rhs(&eq().spec);
    assert_eq!(a, eq().mass_matrix);
    assert_eq!(rhs, eq().rhs);
}

#[test]
fn generated_code_includes_the_friction() {
    let v = OmniVehicleFriction {
        lambda: 0.1,
        big_lambda: 1.2,
        rho: 0.5,
        sigma: 0.8,
        delta: 0.7,
        c: 2.5,
        mass: 1.5,
        radius: 0.25,
    };
    crate::numeric::check_generated(&v, 11, 64);
}
