//! §3 of the paper: the vehicle under constant motor control. The model states the physical
//! torques M_i = bU_i − cχ̇_i, the time scale τ = ct/(MR²) and the input combinations
//! u = MR²bc⁻²UΞ; eq. (6) is compared with the derivation as printed.

use crate::common::{formula, snapshot};
use omni::core::algebra::{Format, Printer, RatFunc, Sign};
use omni::core::mechanics::{derive, lagrange, SpecBuilder};
use omni::models::{OmniVehicle, OmniVehicleControlled};
use omni::{Equations, NonholonomicModel};

pub fn eq() -> &'static Equations {
    OmniVehicleControlled::equations()
}

fn f(text: &str) -> RatFunc {
    formula(&eq().spec.symbols, text)
}

/// The controlled vehicle as the builder states it, optionally without the time scale and
/// the combinations (to see what they do).
fn controlled(time_scale: bool, combine: bool) -> Equations {
    let mut b = SpecBuilder::new("controlled");
    for (p, s) in [
        ("lambda", Sign::Positive),
        ("Lambda", Sign::Positive),
        ("rho", Sign::Positive),
        ("sigma", Sign::Real),
        ("b", Sign::Positive),
        ("c", Sign::Positive),
        ("M", Sign::Positive),
        ("R", Sign::Positive),
    ] {
        b = b.parameter(p, s);
    }
    b = b
        .input("U1")
        .input("U2")
        .input("U3")
        .coordinates(&["x", "y", "theta", "chi1", "chi2", "chi3"])
        .pseudovelocities(&["nu1", "nu2", "nu3"])
        .kinematics("x", "R*cos(theta)*nu1 - R*sin(theta)*nu2")
        .kinematics("y", "R*sin(theta)*nu1 + R*cos(theta)*nu2")
        .kinematics("theta", "nu3/Lambda")
        .constraint_matrix(
            &["chi1", "chi2", "chi3"],
            &[
                &["0", "1", "sigma"],
                &["-1", "0", "rho"],
                &["0", "-1", "sigma"],
            ],
        )
        .kinetic_energy(
            "(M*(dot(x)^2 + dot(y)^2) + Lambda^2*M*R^2*dot(theta)^2 \
             + lambda^2*M*R^2*(dot(chi1)^2 + dot(chi2)^2 + dot(chi3)^2))/2",
        )
        .force("chi1", "b*U1 - c*dot(chi1)")
        .force("chi2", "b*U2 - c*dot(chi2)")
        .force("chi3", "b*U3 - c*dot(chi3)")
        .normalize("M*R^2");
    if time_scale {
        b = b.time_scale("c/(M*R^2)");
    }
    if combine {
        b = b
            .combine("u1", "M*R^2*b/c^2*(-U2)")
            .combine("u2", "M*R^2*b/c^2*(U1 - U3)")
            .combine("u3", "M*R^2*b/c^2*(sigma*U1 + rho*U2 + sigma*U3)");
    }
    derive(&b.build().expect("valid spec")).expect("derives")
}

#[test]
fn equation_6_as_printed() {
    // A ν̇ = Λ⁻¹a + u − ΞᵀΞν, a = (ν₂ν₃, −ν₁ν₃, 0); ΞᵀΞ = [[1, 0, −ρ], [0, 2, 0],
    // [−ρ, 0, 2σ² + ρ²]]; A is the free vehicle's.
    let e = eq();
    let printed = [
        "nu2*nu3/Lambda + u1 - (nu1 - rho*nu3)",
        "-nu1*nu3/Lambda + u2 - 2*nu2",
        "u3 - (-rho*nu1 + (2*sigma^2 + rho^2)*nu3)",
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
    let mut text: Vec<String> = vec![format!(
        "τ = ({})·t",
        p.print(&e.spec.time_scale, Format::Unicode)
    )];
    for (c, x) in &e.spec.combinations {
        text.push(format!(
            "{} = {}",
            e.spec.symbols.get(*c).unicode,
            p.print(x, Format::Unicode)
        ));
    }
    for (k, x) in e.rhs.iter().enumerate() {
        text.push(format!("F{} = {}", k + 1, p.print(x, Format::Unicode)));
    }
    snapshot!("section3-rhs", text.join("\n"));
}

#[test]
fn builder_and_derive_agree() {
    let b = controlled(true, true);
    let p = Printer::new(&b.spec.symbols);
    let q = Printer::new(&eq().spec.symbols);
    let show = |pr: &Printer, v: &[RatFunc]| -> Vec<String> {
        v.iter().map(|x| pr.print(x, Format::Ascii)).collect()
    };
    assert_eq!(show(&p, &b.rhs), show(&q, &eq().rhs));
    assert_eq!(show(&p, &b.acceleration), show(&q, &eq().acceleration));
}

#[test]
fn the_input_scale_needs_c_to_the_minus_two() {
    // Without the combinations, the input term of the rescaled equations is k·UΞ with
    // k = MR²bc⁻²; the paper prints u = MR²bc⁻¹UΞ, which would leave A ν̇ = Λ⁻¹a + c⁻¹u − ΞᵀΞν
    // (and is not dimensionless: c is a torque per angular velocity).
    let e = controlled(true, false);
    let s = &e.spec.symbols;
    let at_rest: Vec<RatFunc> = e
        .rhs
        .iter()
        .map(|x| {
            x.subs(&|v| e.spec.is_pseudovelocity_var(v).then(RatFunc::zero))
                .expect("polynomial")
        })
        .collect();
    let u_xi = |k: &str| {
        vec![
            formula(s, &format!("{k}*(-U2)")),
            formula(s, &format!("{k}*(U1 - U3)")),
            formula(s, &format!("{k}*(sigma*U1 + rho*U2 + sigma*U3)")),
        ]
    };
    assert_eq!(at_rest, u_xi("M*R^2*b/c^2"));
    assert_ne!(at_rest, u_xi("M*R^2*b/c"));
    // In physical time the same term is (b/(MR²))UΞ and the friction is (c/(MR²))ΞᵀΞν.
    let phys = controlled(false, false);
    let s = &phys.spec.symbols;
    assert_eq!(
        phys.rhs[1],
        formula(s, "-nu1*nu3/Lambda + b/(M*R^2)*(U1 - U3) - 2*c/(M*R^2)*nu2")
    );
}

#[test]
fn the_time_scale_is_consistent_with_the_physical_power() {
    // h is the physical energy in the rescaled ν; dh/dτ = (1/s)·dh/dt = (1/s)·Σ ν_α Q_α,
    // with Q the physical generalized forces (time t), stated in ν̃ and u.
    let e = eq();
    let spec = &e.spec;
    let mut power = RatFunc::zero();
    for (a, q) in e.generalized_forces.iter().enumerate() {
        power = &power + &(&RatFunc::var(spec.nu(a)) * q);
    }
    let expected = &spec.rescale(&power) / &spec.time_scale;
    assert_eq!(e.time_derivative(&e.energy), expected);
}

#[test]
fn tatarinov_and_lagrange_agree_with_time_scale_and_combinations() {
    let (a, rhs) = lagrange::mass_matrix_and_rhs(&eq().spec);
    assert_eq!(a, eq().mass_matrix);
    assert_eq!(rhs, eq().rhs);
}

#[test]
fn generated_code_uses_the_combinations() {
    let v = OmniVehicleControlled {
        lambda: 0.25,
        big_lambda: 1.1,
        rho: 0.5,
        sigma: 0.75,
        b: 0.5,
        c: 1.25,
        mass: 2.0,
        radius: 0.5,
        u1: 0.5,
        u2: -1.5,
        u3: 2.0,
    };
    crate::numeric::check_generated(&v, 21, 64);
}
