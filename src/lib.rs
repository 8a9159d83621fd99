//! omni: exact equations of motion for nonholonomic wheeled vehicles.
//!
//! Describe a system on a struct whose `f64` fields are its parameters; `#[derive(NonholonomicModel)]`
//! derives the exact equations at compile time by Tatarinov's method, emits straight-line `f64`
//! code for them, and keeps the exact derivation available through
//! [`NonholonomicModel::equations`].
//!
//! ```
//! use omni::NonholonomicModel;
//! use omni::nalgebra::SVector;
//!
//! /// A rolling disk reduced to a particle on a line, with a wheel of inertia J.
//! #[derive(NonholonomicModel)]
//! #[model(
//!     coordinates(x, phi),
//!     pseudovelocities(v),
//!     kinematics(x = v),
//!     constraint_matrix(phi) = [[1/R]],
//!     kinetic_energy = (m*dot(x)^2 + J*dot(phi)^2)/2,
//! )]
//! struct Disk {
//!     #[param(positive)] m: f64,
//!     #[param(symbol = "J", positive)] inertia: f64,
//!     #[param(symbol = "R", positive)] radius: f64,
//! }
//!
//! let eqs = Disk::equations();
//! assert_eq!(eqs.mass_matrix.nrows(), 1);
//! let d = Disk { m: 2.0, inertia: 0.5, radius: 0.5 };
//! let a = d.mass_matrix(&SVector::from([0.0, 0.0]));
//! assert!((a[(0, 0)] - 4.0).abs() < 1e-12); // m + J/R²
//! ```
//!
//! The description language is documented in [`core::syntax`].
#![warn(missing_docs)]

extern crate self as omni;

pub mod cli;
pub mod models;
pub mod report;

pub use omni_core as core;
pub use omni_core::mechanics::Equations;
pub use omni_derive::NonholonomicModel;

/// nalgebra, as the generated code and its users see it.
pub use nalgebra;

/// A nonholonomic model: its exact equations and generated `f64` evaluations.
///
/// Implemented by `#[derive(NonholonomicModel)]`. The state is the configuration q (n
/// coordinates) and the pseudovelocities ν (m); the equations are A(q) ν̇ = F(q, ν) with
/// q̇ = V(q) ν.
pub trait NonholonomicModel {
    /// The model's name (`omniwheel`).
    const NAME: &'static str;
    /// Number of coordinates n.
    const COORDINATES: usize;
    /// Number of pseudovelocities m.
    const PSEUDOVELOCITIES: usize;
    /// Number of parameters (fields).
    const PARAMETERS: usize;
    /// The model's description, as the compiler saw it; [`Self::equations`] derives from it.
    const SOURCE: &'static str;
    /// A configuration q, `SVector<f64, n>`.
    type Config: Clone + std::fmt::Debug + std::ops::Index<usize, Output = f64>;
    /// Pseudovelocities ν, `SVector<f64, m>`.
    type Velocity: Clone + std::fmt::Debug + std::ops::Index<usize, Output = f64>;
    /// The mass matrix, `SMatrix<f64, m, m>`.
    type Mass: Clone + std::fmt::Debug + std::ops::Index<(usize, usize), Output = f64>;

    /// A configuration from its n values.
    ///
    /// # Panics
    /// If `values` does not have n entries.
    fn config(values: &[f64]) -> Self::Config;
    /// Pseudovelocities from their m values.
    ///
    /// # Panics
    /// If `values` does not have m entries.
    fn velocity(values: &[f64]) -> Self::Velocity;

    /// The exact derivation: L*, A, P_α, brackets, F, integrals, constraint structure.
    /// Derived once, on first use, by the same parser and derivation the compiler ran.
    ///
    /// # Panics
    /// Never for a model that compiled: the compiler already derived the same source.
    fn equations() -> &'static Equations;
    /// The parameter values, in declaration order.
    fn parameter_values(&self) -> Vec<f64>;
    /// The mass matrix A(q), normalized as the model declares.
    fn mass_matrix(&self, q: &Self::Config) -> Self::Mass;
    /// The right-hand side F(q, ν) of A ν̇ = F.
    fn forces(&self, q: &Self::Config, nu: &Self::Velocity) -> Self::Velocity;
    /// ν̇ = A⁻¹F, from the exact solution.
    fn acceleration(&self, q: &Self::Config, nu: &Self::Velocity) -> Self::Velocity;
    /// q̇ = V(q) ν.
    fn kinematics(&self, q: &Self::Config, nu: &Self::Velocity) -> Self::Config;
    /// The energy integral (not normalized).
    fn energy(&self, q: &Self::Config, nu: &Self::Velocity) -> f64;
}

/// The README's example, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

#[doc(hidden)]
pub mod __private {
    pub use nalgebra;

    /// Derives a model from the source the compiler saw.
    ///
    /// # Panics
    /// If the source does not derive, which cannot happen for code that compiled.
    pub fn equations_from_source(source: &str) -> crate::Equations {
        match omni_core::syntax::equations_from_source(source) {
            Ok(eq) => eq,
            Err(e) => panic!("a model that compiled failed to derive at run time: {e}"),
        }
    }
}
