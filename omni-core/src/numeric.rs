//! Numbers from exact expressions without a compiler: straight-line programs and the `f64`
//! tape that runs them.
//!
//! [`program`] builds a straight-line program from rational functions, with the one
//! hash-consing and hoisting strategy of the code base (the derive's emitted Rust,
//! [`crate::codegen`], is a rendering of such a program). [`tape`] lowers the programs of a
//! model's equations (state derivative, mass matrix, forces, energy, first integrals and the
//! exact Jacobians) to flat `f64` instructions, for models read from a file or built at run
//! time.

mod error;
mod lower;
pub mod program;
pub mod tape;

pub use error::TapeError;
pub use tape::{Bound, Quantity, Tape};
