//! Numbers from the exact equations: trajectories of the derived systems in `f64`.
//!
//! The symbolic path stays exact; this module is where floats begin, once a caller asks for
//! numbers. [`ode`] integrates a system given as plain slices (y = (q, ν), ẏ = (V(q)ν, A⁻¹F)),
//! so the same driver serves the derive's generated code and a run-time evaluator.

#[cfg(feature = "numeric")]
pub mod ode;
