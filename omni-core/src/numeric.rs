//! Numbers from the exact equations. The symbolic path stays exact; this module is where floats
//! begin, once a caller asks for numbers.
//!
//! - [`program`] builds a straight-line program from rational functions, with the one
//!   hash-consing and hoisting strategy of the code base (the derive's emitted Rust,
//!   `omni-derive`'s `codegen`, is a rendering of such a program).
//! - [`tape`] lowers the programs of a model's equations (state derivative, mass matrix, forces,
//!   energy, first integrals and the exact Jacobians) to flat `f64` instructions, for models
//!   read from a file or built at run time.
//! - `ode` (feature `numeric`) integrates a system given as plain slices (y = (q, ν),
//!   ẏ = (V(q)ν, A⁻¹F)), so the same driver serves the generated code and a tape.
//! - [`singular`]: the mass matrix's singularity test in f64 (Hadamard's ratio).
//! - `eigen`, `hopf`, `cycle`, `family` (feature `numeric`): the eigenvalues at a numeric
//!   steady motion and their stability label, Hopf points with the first Lyapunov coefficient
//!   l₁ from the exact Taylor data, the limit cycles near them, and the exact critical values
//!   and Hopf points along a steady family (continuation in the family's parameter).

#[cfg(feature = "numeric")]
pub mod cycle;
#[cfg(feature = "numeric")]
pub mod eigen;
mod error;
#[cfg(feature = "numeric")]
pub mod family;
mod flat;
#[cfg(feature = "numeric")]
pub mod hopf;
#[cfg(feature = "numeric")]
pub mod ode;
pub mod program;
pub mod singular;
pub mod tape;

pub use error::TapeError;
pub use tape::{Bound, Quantity, Tape};
