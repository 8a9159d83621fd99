//! Numbers from exact expressions without a compiler: straight-line programs.
//!
//! [`program`] builds a straight-line program from rational functions, with the one
//! hash-consing and hoisting strategy of the code base (the derive's emitted Rust,
//! [`crate::codegen`], is a rendering of such a program).

pub mod program;
