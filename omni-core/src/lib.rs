//! omni-core: the exact algebra, nonholonomic mechanics, description language and numerics
//! behind omni. The code generator of the derive lives in `omni-derive`.
//!
//! Everything on the symbolic path is exact (`BigRational` coefficients); floating point appears
//! only in emitted code and numeric evaluation.
#![warn(missing_docs)]

pub mod algebra;
pub mod analysis;
pub mod embedded;
pub mod front;
pub mod mechanics;
pub mod numeric;
pub mod syntax;
