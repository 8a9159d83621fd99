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
pub mod numeric;
pub mod numeric_error;
pub mod report;

pub use numeric_error::{
    NumericError, ParamError, SignAssumption, Singularity, StatePart, SINGULARITY_TOLERANCE,
};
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
///
/// # Checked and unchecked evaluation
///
/// `mass_matrix`, `forces`, `acceleration`, `kinematics` and `energy` are straight-line code
/// for speed: they check nothing, and at parameters that violate the declared signs, or where
/// A is singular, they return numbers that mean nothing (the exact simplification of ν̇ = A⁻¹F
/// may have cancelled the factor that vanishes, so ν̇ can look finite and plausible).
/// [`Self::validate`] (or [`Self::checked`]) checks the parameters once;
/// [`Self::try_acceleration`] checks everything on each call and returns typed errors.
pub trait NonholonomicModel {
    /// The model's name (`omniwheel`).
    const NAME: &'static str;
    /// Number of coordinates n.
    const COORDINATES: usize;
    /// Number of pseudovelocities m.
    const PSEUDOVELOCITIES: usize;
    /// Number of parameters (fields).
    const PARAMETERS: usize;
    /// The model's description, as the compiler saw it without its doc comments (the
    /// generated impl's rustdoc describes the model); [`Self::equations`] derives from it.
    const SOURCE: &'static str;
    /// The coordinates' names, in order.
    const COORDINATE_NAMES: &'static [&'static str];
    /// The pseudovelocities' names, in order.
    const PSEUDOVELOCITY_NAMES: &'static [&'static str];
    /// The exact det A of the derived mass matrix, in omni's ASCII syntax; the formula that
    /// [`Self::mass_determinant`] evaluates.
    const MASS_DETERMINANT: &'static str;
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
    ///
    /// Does not check the parameters or q; see [`Self::validate`].
    fn mass_matrix(&self, q: &Self::Config) -> Self::Mass;
    /// det A(q), the exact determinant of the derived mass matrix ([`Self::MASS_DETERMINANT`])
    /// evaluated in f64 (not a floating-point elimination).
    ///
    /// Does not check the parameters or q; see [`Self::validate`].
    fn mass_determinant(&self, q: &Self::Config) -> f64;
    /// The right-hand side F(q, ν) of A ν̇ = F.
    ///
    /// Does not check the parameters or the state; use [`Self::try_acceleration`].
    fn forces(&self, q: &Self::Config, nu: &Self::Velocity) -> Self::Velocity;
    /// ν̇ = A⁻¹F, from the exact solution.
    ///
    /// Does not check the parameters, the state, or that A is nonsingular at q, and may
    /// return finite numbers where A is singular; use [`Self::try_acceleration`].
    fn acceleration(&self, q: &Self::Config, nu: &Self::Velocity) -> Self::Velocity;
    /// q̇ = V(q) ν.
    ///
    /// Does not check the parameters or the state; see [`Self::validate`].
    fn kinematics(&self, q: &Self::Config, nu: &Self::Velocity) -> Self::Config;
    /// The energy integral (not normalized).
    ///
    /// Does not check the parameters or the state; see [`Self::validate`].
    fn energy(&self, q: &Self::Config, nu: &Self::Velocity) -> f64;

    /// Checks the parameters: every field (parameters and inputs) finite, every declared sign
    /// (`positive` > 0, `nonzero` ≠ 0), the normalization factor, the time scale and every
    /// parameter-only denominator of the generated formulas finite and nonzero in f64, and,
    /// when A does not depend on q, A nonsingular (det A from [`Self::MASS_DETERMINANT`],
    /// tested as [`SINGULARITY_TOLERANCE`] says). When A depends on q its singularity is a
    /// property of the state, checked by [`Self::try_acceleration`].
    ///
    /// The first failure found is returned, in that order (fields in declaration order).
    fn validate(&self) -> Result<(), ParamError>;

    /// The checked construction: `Model { .. }.checked()?` is the model, if its parameters
    /// pass [`Self::validate`].
    fn checked(self) -> Result<Self, ParamError>
    where
        Self: Sized,
    {
        self.validate()?;
        Ok(self)
    }

    /// ν̇ = A⁻¹F with every check: the parameters ([`Self::validate`]), q and ν finite, A
    /// nonsingular at q (the exact det A(q) against Hadamard's bound, see
    /// [`SINGULARITY_TOLERANCE`]), and every component of the result finite. Where it returns
    /// `Ok`, the value is exactly that of [`Self::acceleration`].
    fn try_acceleration(
        &self,
        q: &Self::Config,
        nu: &Self::Velocity,
    ) -> Result<Self::Velocity, NumericError> {
        self.validate()?;
        for i in 0..Self::COORDINATES {
            if !q[i].is_finite() {
                return Err(NumericError::NotFinite {
                    part: StatePart::Coordinate,
                    index: i,
                    name: Self::COORDINATE_NAMES[i],
                    value: q[i],
                });
            }
        }
        for a in 0..Self::PSEUDOVELOCITIES {
            if !nu[a].is_finite() {
                return Err(NumericError::NotFinite {
                    part: StatePart::Pseudovelocity,
                    index: a,
                    name: Self::PSEUDOVELOCITY_NAMES[a],
                    value: nu[a],
                });
            }
        }
        numeric_error::nonsingular::<Self>(self.mass_determinant(q), &self.mass_matrix(q))
            .map_err(NumericError::SingularMassMatrix)?;
        let acc = self.acceleration(q, nu);
        for a in 0..Self::PSEUDOVELOCITIES {
            if !acc[a].is_finite() {
                return Err(NumericError::NotFiniteResult {
                    index: a,
                    name: Self::PSEUDOVELOCITY_NAMES[a],
                    value: acc[a],
                });
            }
        }
        Ok(acc)
    }
}

/// The README's example, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

#[doc(hidden)]
pub mod __private {
    pub use crate::numeric_error::nonsingular;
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
