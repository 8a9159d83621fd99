//! Built-in vehicles on ideal omniwheels, described by the layout of their wheels
//! ([`OmniwheelLayout`]) rather than by a written-out constraint matrix.

use crate::Equations;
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
