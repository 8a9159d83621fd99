//! The model description language, shared by the derive macro and the command line: a struct
//! whose `f64` fields are the parameters, described by `#[model(...)]`.
//!
//! ```text
//! #[model(
//!     name = "omniwheel",                                  // optional, default: kebab-case type name
//!     coordinates(x, y, theta, chi1, chi2, chi3),
//!     pseudovelocities(nu1, nu2, nu3),
//!     kinematics(                                         // rows of q̇ = V(q)ν
//!         x = R*cos(theta)*nu1 - R*sin(theta)*nu2,
//!         y = R*sin(theta)*nu1 + R*cos(theta)*nu2,
//!         theta = nu3/Lambda,
//!     ),
//!     constraint_matrix(chi1, chi2, chi3) = [[0, 1, sigma], [-1, 0, rho], [0, -1, sigma]],
//!     define(I_S = Lambda^2*M*R^2, J = lambda^2*M*R^2),
//!     kinetic_energy = (M*(dot(x)^2 + dot(y)^2) + I_S*dot(theta)^2
//!                       + J*(dot(chi1)^2 + dot(chi2)^2 + dot(chi3)^2))/2,
//!     potential_energy = 0,                                // optional
//!     normalize = M*R^2,                                   // optional: divide the equations
//!     crate = ::omni,                                      // optional: path of the facade
//! )]
//! ```
//!
//! A vehicle on ideal omniwheels can be described by the layout of its wheels instead
//! ([`crate::mechanics::OmniwheelLayout`] at run time, the same equations):
//!
//! ```text
//! #[model(
//!     name = "triangle",
//!     omniwheels((0, d, 180), (-sqrt(3)/2*d, -d/2, -60), (sqrt(3)/2*d, -d/2, 60)),
//! )]
//! ```
//!
//! Each wheel is `(x, y, angle)`: its centre in the body axes of the centre of mass S, in wheel
//! radii (exact expressions: rationals, `sqrt(n)`, parameters), and the direction in which it
//! rolls, an angle in degrees from the body's x axis that is a multiple of 15 (its cosine and
//! sine are then exact in square roots), or a unit vector of numbers `(x, y, (3/5, 4/5))`. The
//! layout writes the coordinates x, y, θ, χ₁ … χₙ, the pseudovelocities ν₁, ν₂ (the body-frame
//! velocity of S over R) and ν₃ = Λθ̇, the kinematics, Ξ with rows (eₓ, eᵧ, (xeᵧ − yeₓ)/Λ),
//! the kinetic energy 2T = M(ẋ² + ẏ²) + Λ²MR²θ̇² + λ²MR²Σχ̇ᵢ² and `normalize = M*R^2`; the
//! struct declares λ, Λ, M and R (symbols `lambda`, `Lambda`, `M`, `R`) beside the layout's own
//! parameters, and may add forces, dissipation or a potential energy. A variant extends it as
//! any base, and `replace(omniwheels(...))` changes the layout.
//!
//! A variant starts from another model and says what it changes, nothing else:
//!
//! ```text
//! #[model(
//!     extends(OmniVehicle),                                // the base, by its Rust path
//!     name = "omniwheel-friction",
//!     with(dissipation = -c*M*R^2/2*(nu1 + Delta/Lambda*nu3)^2),   // parts the base lacks
//!     replace(normalize = M),                              // parts the base has, anew
//!     substitute(sigma = 0),                               // base parameters as expressions
//! )]
//! ```
//!
//! `with` and `replace` take the attributes above (not `name`, `crate`); for the keyed lists
//! `kinematics`, `define`, `forces` and `combine` they work entry by entry. A variant's field
//! named as a base field is that parameter, with the base's `#[param]`; other fields are new
//! parameters (with their own `#[param]`); a substituted parameter has no field.
//!
//! Field attribute: `#[param(symbol = "Lambda", positive)]` (`positive`, `nonzero` or `real`,
//! the default; `display = "Λ"` and `latex = "\\Lambda"` override the derived displays).
//! The reports show the model's `name` and a `display` as written, so neither may hold an
//! invisible character (a control character such as a line break, a line separator, a
//! bidirectional override); a `latex` display is LaTeX written into the output as it is, so it
//! is a math-mode fragment of letters, digits, `_ ^ { } ' ( ) [ ] , . + - * / |`, the spacing
//! commands and the letter, accent and font commands of [`crate::front::names`]
//! (`\input`, `%` or `^^` are refused).
//!
//! The front end that reads it lives in [`crate::front`] (ast, validate, lower); this module
//! keeps the names its callers use.

pub use crate::front::{
    equations_from_source, Key, COMBINE, CONSTRAINT_MATRIX, COORDINATES, CRATE, DEFINE,
    DISSIPATION, EXTENDS, FORCES, KINEMATICS, KINETIC_ENERGY, NAME, NORMALIZE, OMNIWHEELS,
    POTENTIAL_ENERGY, PSEUDOVELOCITIES, REPLACE, SUBSTITUTE, TIME_SCALE, WITH,
};

// The derive's and the command line's entry points, on syn's types: reachable, not documented
// as omni's interface.
#[doc(hidden)]
pub use crate::front::{
    crate_path, dimensions, extends_of, find_models, parse_and_derive, parse_and_derive_chain,
    parse_model, parse_model_chain, resolve_chain, ParsedModel,
};
