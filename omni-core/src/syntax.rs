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
//!
//! The front end that reads it lives in [`crate::front`] (ast, validate, lower); this module
//! keeps the names its callers use.

pub use crate::front::{
    equations_from_source, Key, COMBINE, CONSTRAINT_MATRIX, COORDINATES, CRATE, DEFINE,
    DISSIPATION, EXTENDS, FORCES, KINEMATICS, KINETIC_ENERGY, NAME, NORMALIZE, POTENTIAL_ENERGY,
    PSEUDOVELOCITIES, REPLACE, SUBSTITUTE, TIME_SCALE, WITH,
};

// The derive's and the command line's entry points, on syn's types: reachable, not documented
// as omni's interface.
#[doc(hidden)]
pub use crate::front::{
    crate_path, dimensions, extends_of, find_models, parse_and_derive, parse_and_derive_chain,
    parse_model, parse_model_chain, resolve_chain, ParsedModel,
};
