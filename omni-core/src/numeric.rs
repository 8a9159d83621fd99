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

mod error;
mod lower;
#[cfg(feature = "numeric")]
pub mod ode;
pub mod program;
pub mod tape;

pub use error::TapeError;
pub use tape::{Bound, Quantity, Tape};
