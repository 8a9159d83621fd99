//! The Chaplygin sleigh towing n trailers, built at run time with [`SpecBuilder`] for any n
//! ([`sleigh_train`]); the built-in `sleigh-train-1` is the train with one trailer, and
//! [`two_trailers`] the train with two (not a built-in yet: its ν̇ has about 22 000 terms per
//! component, and the checks every built-in goes through — the display's round trip, the tape —
//! take minutes on it).
//!
//! Body 0 is the tractor, the sleigh of `chaplygin-sleigh`: knife edge at Q₀ = (x, y), heading
//! θ, centre of mass at signed distance a ahead of Q₀ along the blade, mass m, moment of inertia
//! I about its centre of mass. Trailer i (1 ≤ i ≤ n) is hitched by a pin Pᵢ at distance b behind
//! the knife edge of body i − 1 (off-axle hitching; b = 0 would put the pin on the blade) and
//! runs on its own knife edge Qᵢ at distance l behind the pin; its centre of mass is at signed
//! distance c ahead of Qᵢ, its mass m_t and its moment of inertia J about the centre of mass
//! (all trailers alike). Its configuration is the hitch angle ψᵢ = θᵢ₋₁ − θᵢ, so the absolute
//! heading is θᵢ = θ − ψ₁ − ⋯ − ψᵢ. The coordinates are (x, y, θ, ψ₁, …, ψₙ), the
//! pseudovelocities the tractor's (v, ω).
//!
//! The pin moves with Ṗᵢ = vᵢ₋₁e(θᵢ₋₁) − bωᵢ₋₁e⊥(θᵢ₋₁); the knife edge of trailer i allows no
//! velocity along e⊥(θᵢ), which gives the recursion
//!
//! ```text
//! vᵢ = vᵢ₋₁ cos ψᵢ + b ωᵢ₋₁ sin ψᵢ,   ωᵢ = (vᵢ₋₁ sin ψᵢ − b ωᵢ₋₁ cos ψᵢ)/l,   ψ̇ᵢ = ωᵢ₋₁ − ωᵢ,
//! ```
//!
//! with (v₀, ω₀) = (v, ω): n knife-edge constraints on two pseudovelocities. Each step multiplies
//! by a 2 × 2 matrix of single atoms, so the coefficients of ψ̇ₙ have 2ⁿ⁻¹ monomials in the
//! atoms sin ψᵢ, cos ψᵢ, all distinct: with b ≠ 0 the size of the map, and of everything
//! derived from it, grows like 2ⁿ (docs/benchmarks.md).
//!
//! A and F depend on the hitch angles only (the plane's translations and rotations are
//! symmetries), so ψ₁, …, ψₙ are the shape coordinates of `omni steady` and `omni linearize`.
//!
//! [`sleigh_train_on_axle`] is the same train with b = 0: each pin on the knife edge of the
//! body ahead (on-axle hitching, the standard n-trailer system of Laumond, "Controllability of
//! a multibody mobile robot", IEEE Trans. Robot. Autom. 9 (1993), and Sørdalen, "Conversion of
//! the kinematics of a car with n trailers into a chained form", ICRA 1993). Then
//! vᵢ = v cos ψ₁ ⋯ cos ψᵢ and ωᵢ = vᵢ₋₁ sin ψᵢ / l are single monomials and the map has 2n + 1
//! terms; the kinetic energy keeps its terms in cos(ψⱼ₊₁ + ⋯ + ψₖ), 2ᵏ⁻ʲ⁻¹ monomials each
//! (docs/benchmarks.md, "Trains of n trailers").

use crate::{Equations, NonholonomicModel};
use omni_core::algebra::Sign;
use omni_core::mechanics::{derive, SpecBuilder};
use std::sync::OnceLock;

/// The heading θᵢ = θ − ψ₁ − ⋯ − ψᵢ of body i, as text.
fn heading(i: usize) -> String {
    (1..=i).fold("theta".to_string(), |s, j| format!("{s} - psi{j}"))
}

/// The angular velocity θ̇ᵢ = θ̇ − ψ̇₁ − ⋯ − ψ̇ᵢ of body i, as text.
fn turning(i: usize) -> String {
    (1..=i).fold("dot(theta)".to_string(), |s, j| {
        format!("{s} - dot(psi{j})")
    })
}

/// The description of the sleigh towing `trailers` trailers (see the module documentation).
pub fn sleigh_train(trailers: usize) -> SpecBuilder {
    train(trailers, Hitch::OffAxle)
}

/// The description of the sleigh towing `trailers` trailers hitched on the axle: the pin of
/// each on the knife edge of the body ahead (b = 0; see the module documentation).
pub fn sleigh_train_on_axle(trailers: usize) -> SpecBuilder {
    train(trailers, Hitch::OnAxle)
}

/// Where a trailer's pin is.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Hitch {
    /// At the distance b > 0 behind the knife edge ahead.
    OffAxle,
    /// On the knife edge ahead (b = 0, and b is no parameter).
    OnAxle,
}

/// The train with `trailers` trailers and the given hitch.
fn train(trailers: usize, hitch: Hitch) -> SpecBuilder {
    let mut coordinates = vec!["x".to_string(), "y".into(), "theta".into()];
    coordinates.extend((1..=trailers).map(|i| format!("psi{i}")));
    let names: Vec<&str> = coordinates.iter().map(String::as_str).collect();
    let (name, b) = match hitch {
        Hitch::OffAxle => (format!("sleigh-train-{trailers}"), "b"),
        Hitch::OnAxle => (format!("sleigh-train-on-axle-{trailers}"), "0"),
    };
    let mut builder = SpecBuilder::new(&name)
        .parameter("m", Sign::Positive)
        .parameter("a", Sign::Real)
        .parameter("I", Sign::Positive);
    if hitch == Hitch::OffAxle {
        builder = builder.parameter("b", Sign::Positive);
    }
    let mut builder = builder
        .parameter("l", Sign::Positive)
        .parameter("m_t", Sign::Positive)
        .parameter("c", Sign::Real)
        .parameter("J", Sign::Positive)
        .coordinates(&names)
        .pseudovelocities(&["v", "omega"])
        .kinematics("x", "cos(theta)*v")
        .kinematics("y", "sin(theta)*v")
        .kinematics("theta", "omega");
    // (vᵢ, ωᵢ) as text, by the recursion of the module documentation.
    let (mut speed, mut turn) = ("v".to_string(), "omega".to_string());
    for i in 1..=trailers {
        let next_speed = format!("(cos(psi{i})*({speed}) + {b}*sin(psi{i})*({turn}))");
        let next_turn = format!("(sin(psi{i})*({speed}) - {b}*cos(psi{i})*({turn}))/l");
        builder = builder.kinematics(&format!("psi{i}"), &format!("{turn} - {next_turn}"));
        (speed, turn) = (next_speed, next_turn);
    }
    // The tractor: the Chaplygin sleigh.
    let mut energy = vec![
        "m/2*((dot(x) - a*sin(theta)*dot(theta))^2 + (dot(y) + a*cos(theta)*dot(theta))^2)"
            .to_string(),
        "I/2*dot(theta)^2".into(),
    ];
    // Trailer i: Ġᵢ = Q̇₀ − Σⱼ kᵢⱼ θ̇ⱼ e⊥(θⱼ) with kᵢ₀ = b, kᵢⱼ = b + l (0 < j < i),
    // kᵢᵢ = l − c (b = 0 on the axle), so |Ġᵢ|² = |Q̇₀|² + 2Σⱼ kᵢⱼ θ̇ⱼ (ẋ sin θⱼ − ẏ cos θⱼ)
    // + Σⱼ,ₖ kᵢⱼ kᵢₖ θ̇ⱼ θ̇ₖ cos(θⱼ − θₖ), written with cos(θⱼ − θₖ) = cos(ψⱼ₊₁ + ⋯ + ψₖ).
    let arm = |i: usize, j: usize| -> &'static str {
        match (j, hitch) {
            (j, _) if j == i => "(l - c)",
            (0, Hitch::OffAxle) => "b",
            (_, Hitch::OffAxle) => "(b + l)",
            (0, Hitch::OnAxle) => "0",
            (_, Hitch::OnAxle) => "l",
        }
    };
    for i in 1..=trailers {
        let mut square = vec!["dot(x)^2 + dot(y)^2".to_string()];
        for j in 0..=i {
            if arm(i, j) == "0" {
                // On the axle: the tractor's turning moves no trailer's pin.
                continue;
            }
            let (h, w) = (heading(j), turning(j));
            square.push(format!(
                "2*{}*({w})*(dot(x)*sin({h}) - dot(y)*cos({h}))",
                arm(i, j)
            ));
            square.push(format!("{}^2*({w})^2", arm(i, j)));
            for k in j + 1..=i {
                let between = (j + 1..=k)
                    .map(|r| format!("psi{r}"))
                    .collect::<Vec<_>>()
                    .join(" + ");
                square.push(format!(
                    "2*{}*{}*({w})*({})*cos({between})",
                    arm(i, j),
                    arm(i, k),
                    turning(k)
                ));
            }
        }
        energy.push(format!("m_t/2*({})", square.join(" + ")));
        energy.push(format!("J/2*({})^2", turning(i)));
    }
    builder.kinetic_energy(&energy.join(" + "))
}

/// The equations of the train with `trailers` trailers, derived once into `cell`.
fn derived(cell: &'static OnceLock<Equations>, trailers: usize) -> &'static Equations {
    cell.get_or_init(|| {
        let spec = sleigh_train(trailers)
            .build()
            .unwrap_or_else(|e| panic!("a built-in train is a valid description: {e}"));
        derive(&spec).unwrap_or_else(|e| panic!("a built-in train derives: {e}"))
    })
}

/// The equations of the train with one trailer, `sleigh-train-1`, derived once.
pub fn one_trailer() -> &'static Equations {
    static CELL: OnceLock<Equations> = OnceLock::new();
    derived(&CELL, 1)
}

/// The equations of the train with two trailers, derived once. (Longer
/// trains come from [`sleigh_train`]; their ν̇ is out of reach of the canonical form:
/// docs/benchmarks.md.)
pub fn two_trailers() -> &'static Equations {
    static CELL: OnceLock<Equations> = OnceLock::new();
    derived(&CELL, 2)
}

/// `sleigh-train-1` written with the derive: [`sleigh_train`]`(1)`'s kinematics and kinetic
/// energy as its text gives them for one trailer. Its generated code is what `omni simulate
/// sleigh-train-1` runs; its equations are the builder's exactly, with the parameters and the
/// state in the same order (`tests/layouts.rs`), and the registry keeps the builder's equations
/// for everything else.
#[derive(NonholonomicModel, Clone, Copy, Debug, PartialEq)]
#[model(
    name = "sleigh-train-1",
    coordinates(x, y, theta, psi1),
    pseudovelocities(v, omega),
    kinematics(
        x = cos(theta)*v,
        y = sin(theta)*v,
        theta = omega,
        psi1 = omega - (sin(psi1)*v - b*cos(psi1)*omega)/l,
    ),
    kinetic_energy = m/2*((dot(x) - a*sin(theta)*dot(theta))^2
        + (dot(y) + a*cos(theta)*dot(theta))^2) + I/2*dot(theta)^2
        + m_t/2*(dot(x)^2 + dot(y)^2
            + 2*b*dot(theta)*(dot(x)*sin(theta) - dot(y)*cos(theta))
            + b^2*dot(theta)^2
            + 2*b*(l - c)*dot(theta)*(dot(theta) - dot(psi1))*cos(psi1)
            + 2*(l - c)*(dot(theta) - dot(psi1))
                *(dot(x)*sin(theta - psi1) - dot(y)*cos(theta - psi1))
            + (l - c)^2*(dot(theta) - dot(psi1))^2)
        + J/2*(dot(theta) - dot(psi1))^2,
)]
pub struct SleighTrain1 {
    /// m, the tractor's mass.
    #[param(positive)]
    pub m: f64,
    /// a, the signed distance from the tractor's knife edge to its centre of mass.
    pub a: f64,
    /// I, the tractor's moment of inertia about its centre of mass.
    #[param(symbol = "I", positive)]
    pub inertia: f64,
    /// b, the distance of the pin behind the tractor's knife edge.
    #[param(positive)]
    pub b: f64,
    /// l, the distance of the trailer's knife edge behind the pin.
    #[param(positive)]
    pub l: f64,
    /// m_t, the trailer's mass.
    #[param(positive)]
    pub m_t: f64,
    /// c, the signed distance from the trailer's knife edge to its centre of mass.
    pub c: f64,
    /// J, the trailer's moment of inertia about its centre of mass.
    #[param(symbol = "J", positive)]
    pub trailer_inertia: f64,
}

/// The built-in trains: `sleigh-train-1`.
pub fn builtin() -> [super::Builtin; 1] {
    [super::Builtin {
        name: "sleigh-train-1",
        type_name: "",
        description: "Chaplygin sleigh towing a trailer hitched behind its knife edge",
        equations: one_trailer,
        source: "omni::models::trains::sleigh_train(1)",
        compiled: Some(crate::simulate::compile::<SleighTrain1>),
        example: super::Example {
            params: "m=1, a=0.5, I=0.8, b=0.3, l=1, m_t=0.5, c=0.2, J=0.3",
            init: "v=1, omega=0.3",
        },
    }]
}
