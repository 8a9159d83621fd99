//! Built-in vehicles on ideal omniwheels, described by the layout of their wheels
//! ([`OmniwheelLayout`]) rather than by a written-out constraint matrix.

use crate::{Equations, NonholonomicModel};
use omni_core::algebra::Sign;
use omni_core::mechanics::{derive, OmniwheelLayout};
use std::sync::OnceLock;

/// The layout's source and its value: the text shown by `omni models`/`derive` is the code
/// that runs.
macro_rules! layout {
    ($($code:tt)*) => {
        (stringify!($($code)*), || -> OmniwheelLayout { $($code)* })
    };
}

/// Three wheels at the vertices of a regular triangle with its centre at the centre of mass S,
/// at distance d (in wheel radii), each wheel's plane perpendicular to the bisector of its
/// angle (the wheel rolls along the circumcircle): so √3/2 enters Ξ exactly, and every row has
/// the lever arm d/Λ.
pub const REGULAR_TRIANGLE: (&str, fn() -> OmniwheelLayout) = layout! {
    OmniwheelLayout::new("regular-triangle")
        .parameter("d", Sign::Positive)
        .wheel(["0", "d"], ["-1", "0"])
        .wheel(["-sqrt(3)/2*d", "-d/2"], ["1/2", "-sqrt(3)/2"])
        .wheel(["sqrt(3)/2*d", "-d/2"], ["1/2", "sqrt(3)/2"])
};

/// The same vehicle with viscous friction on the wheel axles: the torque −c χ̇ᵢ on each
/// wheel.
pub const REGULAR_TRIANGLE_FRICTION: (&str, fn() -> OmniwheelLayout) = layout! {
    OmniwheelLayout::new("regular-triangle-friction")
        .parameter("d", Sign::Positive)
        .wheel(["0", "d"], ["-1", "0"])
        .wheel(["-sqrt(3)/2*d", "-d/2"], ["1/2", "-sqrt(3)/2"])
        .wheel(["sqrt(3)/2*d", "-d/2"], ["1/2", "sqrt(3)/2"])
        .axle_friction("c")
};

/// Four wheels at the corners (±a, ±b) of a rectangle centred at S, each rolling at 45° to the
/// body axes in the X pattern of a mecanum platform: the ideal-omniwheel idealization of
/// mecanum wheels with 45° rollers.
pub const FOUR_WHEEL: (&str, fn() -> OmniwheelLayout) = layout! {
    OmniwheelLayout::new("four-wheel")
        .parameter("a", Sign::Positive)
        .parameter("b", Sign::Positive)
        .wheel(["a", "b"], ["sqrt(2)/2", "-sqrt(2)/2"])
        .wheel(["a", "-b"], ["sqrt(2)/2", "sqrt(2)/2"])
        .wheel(["-a", "b"], ["sqrt(2)/2", "sqrt(2)/2"])
        .wheel(["-a", "-b"], ["sqrt(2)/2", "-sqrt(2)/2"])
};

/// The equations of a built-in layout, derived once.
fn equations(
    cell: &'static OnceLock<Equations>,
    layout: fn() -> OmniwheelLayout,
) -> &'static Equations {
    cell.get_or_init(|| {
        let spec = layout()
            .build()
            .unwrap_or_else(|e| panic!("a built-in layout is a valid description: {e}"));
        derive(&spec).unwrap_or_else(|e| panic!("a built-in layout derives: {e}"))
    })
}

/// `regular-triangle`'s equations.
pub fn regular_triangle() -> &'static Equations {
    static CELL: OnceLock<Equations> = OnceLock::new();
    equations(&CELL, REGULAR_TRIANGLE.1)
}

/// `regular-triangle-friction`'s equations.
pub fn regular_triangle_friction() -> &'static Equations {
    static CELL: OnceLock<Equations> = OnceLock::new();
    equations(&CELL, REGULAR_TRIANGLE_FRICTION.1)
}

/// `four-wheel`'s equations.
pub fn four_wheel() -> &'static Equations {
    static CELL: OnceLock<Equations> = OnceLock::new();
    equations(&CELL, FOUR_WHEEL.1)
}

/// A built-in layout model: its name and its equations.
pub type Named = (&'static str, fn() -> &'static Equations);

/// The built-in layout models by name: run-time models, evaluated by the tape (they have no
/// generated code).
pub fn all() -> [Named; 3] {
    [
        ("regular-triangle", regular_triangle),
        ("regular-triangle-friction", regular_triangle_friction),
        ("four-wheel", four_wheel),
    ]
}

/// `regular-triangle` written with the derive's `omniwheels(...)`: its generated code is what
/// `omni simulate regular-triangle` runs. Its equations are the layout's exactly, with the
/// parameters and the state in the same order (`tests/layouts.rs`); the registry keeps the
/// layout's equations for everything else, so the derivation shown is the builder's.
#[derive(NonholonomicModel, Clone, Copy, Debug, PartialEq)]
#[model(
    name = "regular-triangle",
    omniwheels((0, d, 180), (-sqrt(3)/2*d, -d/2, -60), (sqrt(3)/2*d, -d/2, 60)),
)]
pub struct RegularTriangle {
    /// λ: J = λ²MR².
    #[param(positive)]
    pub lambda: f64,
    /// Λ: I_S = Λ²MR².
    #[param(symbol = "Lambda", positive)]
    pub big_lambda: f64,
    /// M, the total mass.
    #[param(symbol = "M", positive)]
    pub mass: f64,
    /// R, the wheel radius.
    #[param(symbol = "R", positive)]
    pub radius: f64,
    /// d, the distance of each wheel from S, in wheel radii.
    #[param(positive)]
    pub d: f64,
}

/// `regular-triangle-friction` written with the derive: [`RegularTriangle`] with the Rayleigh
/// function Φ = −(c/2)MR² Σ χ̇ᵢ² of `OmniwheelLayout::axle_friction`, χ̇ᵢ = Ξᵢν.
#[derive(NonholonomicModel, Clone, Copy, Debug, PartialEq)]
#[model(
    extends(RegularTriangle),
    name = "regular-triangle-friction",
    with(dissipation = -c*M*R^2/2*((-nu1 + d/Lambda*nu3)^2
        + (nu1/2 - sqrt(3)/2*nu2 + d/Lambda*nu3)^2
        + (nu1/2 + sqrt(3)/2*nu2 + d/Lambda*nu3)^2)),
)]
pub struct RegularTriangleFriction {
    /// λ: J = λ²MR².
    pub lambda: f64,
    /// Λ: I_S = Λ²MR².
    pub big_lambda: f64,
    /// M, the total mass.
    pub mass: f64,
    /// R, the wheel radius.
    pub radius: f64,
    /// d, the distance of each wheel from S, in wheel radii.
    pub d: f64,
    /// c, the viscous friction coefficient of the axles.
    #[param(positive)]
    pub c: f64,
}

/// `four-wheel` written with the derive: its generated code is what `omni simulate
/// four-wheel` runs (see [`RegularTriangle`]).
#[derive(NonholonomicModel, Clone, Copy, Debug, PartialEq)]
#[model(
    name = "four-wheel",
    omniwheels((a, b, -45), (a, -b, 45), (-a, b, 45), (-a, -b, -45)),
)]
pub struct FourWheel {
    /// λ: J = λ²MR².
    #[param(positive)]
    pub lambda: f64,
    /// Λ: I_S = Λ²MR².
    #[param(symbol = "Lambda", positive)]
    pub big_lambda: f64,
    /// M, the total mass.
    #[param(symbol = "M", positive)]
    pub mass: f64,
    /// R, the wheel radius.
    #[param(symbol = "R", positive)]
    pub radius: f64,
    /// a, half the length of the rectangle, in wheel radii.
    #[param(positive)]
    pub a: f64,
    /// b, half its width.
    #[param(positive)]
    pub b: f64,
}
