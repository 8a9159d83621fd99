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
//! assert_eq!(eqs.mass_matrix().nrows(), 1);
//! let d = Disk { m: 2.0, inertia: 0.5, radius: 0.5 };
//! let a = d.mass_matrix(&SVector::from([0.0, 0.0]));
//! assert!((a[(0, 0)] - 4.0).abs() < 1e-12); // m + J/R²
//! ```
//!
//! The description language is documented in [`core::syntax`].
//!
//! # Features
//!
//! - `cli` (default): the `omni` command line and `omni::cli` (clap), with `json`.
//! - `json` (default, through `cli`): the JSON renderer of [`report`] (serde_json).
//! - `figures` (default, through `cli`): parameter sweeps (`numeric::sweep`, rayon, indicatif)
//!   and the paper's figures (`figures`, plotters).
//!
//! A library user who needs neither depends on `omni` with `default-features = false`; the
//! derive, the generated code, [`core`] and the text and LaTeX reports stay. syn is still a
//! dependency (omni-core's front end, and the string parser of the analyses), but a binary
//! that evaluates models and calls `equations()` links none of it: the derive embeds the
//! validated description in omni's own text form.
#![warn(missing_docs)]

extern crate self as omni;

pub mod checked;
#[cfg(feature = "cli")]
pub mod cli;
pub mod core;
#[cfg(feature = "figures")]
pub mod figures;
pub mod models;
pub mod numeric;
pub mod report;
pub mod simulate;
pub mod state;
pub mod verify;

pub use checked::{
    NumericError, ParamError, SignAssumption, Singularity, StateBuffer, StatePart,
    SINGULARITY_TOLERANCE,
};
pub use omni_core::mechanics::Equations;
pub use omni_derive::NonholonomicModel;
pub use state::StateVector;

/// nalgebra, as the generated code and its users see it.
pub use nalgebra;

/// A nonholonomic model: its exact equations and generated `f64` evaluations.
///
/// Implemented by `#[derive(NonholonomicModel)]`. The state is the configuration q (n
/// coordinates) and the pseudovelocities ν (m); the equations are A(q) ν̇ = F(q, ν) with
/// q̇ = V(q) ν. The generated impl's documentation lists the model's coordinates,
/// pseudovelocities and parameters in order, with their symbols and sign assumptions.
///
/// # Checked and unchecked evaluation
///
/// `mass_matrix`, `rhs`, `acceleration`, `kinematics`, `energy` and `state_derivative` are
/// straight-line code for speed: they check nothing, and at parameters that violate the
/// declared signs, or where A is singular, they return numbers that mean nothing (the exact
/// simplification of ν̇ = A⁻¹F may have cancelled the factor that vanishes, so ν̇ can look
/// finite and plausible). [`Self::validate`] (or [`Self::checked`]) checks the parameters once;
/// [`Self::try_acceleration`] and [`Self::try_state_derivative`] check everything on each call
/// and return typed errors.
///
/// # Generic code
///
/// [`Self::Config`] and [`Self::Velocity`] are nalgebra's `SVector<f64, n>` and
/// `SVector<f64, m>`, bounded by [`StateVector`] (sum, difference, scaling), so an integrator
/// can be written once for every model; [`Self::state_derivative`] serves one that works on a
/// flat `&[f64]` state. A classical Runge–Kutta step over any model:
///
/// ```
/// use omni::{NonholonomicModel, StateVector};
///
/// fn rk4<M: NonholonomicModel>(
///     model: &M,
///     q: M::Config,
///     nu: M::Velocity,
///     h: f64,
/// ) -> (M::Config, M::Velocity) {
///     let f = |q: M::Config, nu: M::Velocity| (model.kinematics(&q, &nu), model.acceleration(&q, &nu));
///     let (k1, l1) = f(q, nu);
///     let (k2, l2) = f(q + k1 * (h / 2.0), nu + l1 * (h / 2.0));
///     let (k3, l3) = f(q + k2 * (h / 2.0), nu + l2 * (h / 2.0));
///     let (k4, l4) = f(q + k3 * h, nu + l3 * h);
///     (
///         q + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0),
///         nu + (l1 + l2 * 2.0 + l3 * 2.0 + l4) * (h / 6.0),
///     )
/// }
///
/// // The free omniwheel vehicle keeps its energy.
/// let model = omni::models::OmniVehicle {
///     lambda: 0.3, big_lambda: 0.8, rho: 0.2, sigma: 0.5, mass: 2.0, radius: 0.1,
/// };
/// type M = omni::models::OmniVehicle;
/// let (mut q, mut nu) = (M::config(&[0.0; 6]), M::velocity(&[1.0, -0.5, 0.7]));
/// let e0 = model.energy(&q, &nu);
/// for _ in 0..1000 {
///     (q, nu) = rk4(&model, q, nu, 1e-3);
/// }
/// assert!((model.energy(&q, &nu) - e0).abs() < 1e-9 * e0);
/// ```
pub trait NonholonomicModel {
    /// The model's name (`omniwheel`).
    const NAME: &'static str;
    /// Number of coordinates n.
    const COORDINATES: usize;
    /// Number of pseudovelocities m.
    const PSEUDOVELOCITIES: usize;
    /// Length n + m of the flat state y = (q, ν) of [`Self::state_derivative`].
    const STATE_DIMENSION: usize = Self::COORDINATES + Self::PSEUDOVELOCITIES;
    /// Number of parameters (fields).
    const PARAMETERS: usize;
    /// The model's description, as the compiler saw it without its doc comments (the
    /// generated impl's rustdoc describes the model). For people and tools: [`Self::equations`]
    /// reads the validated description the compiler embedded, not this text.
    const SOURCE: &'static str;
    /// The coordinates' names, in order.
    const COORDINATE_NAMES: &'static [&'static str];
    /// The pseudovelocities' names, in order.
    const PSEUDOVELOCITY_NAMES: &'static [&'static str];
    /// The exact det A of the derived mass matrix, in omni's ASCII syntax; the formula that
    /// [`Self::mass_determinant`] evaluates.
    const MASS_DETERMINANT: &'static str;
    /// Number of the exact first integrals ([`Equations::first_integrals`]), the values of
    /// [`Self::first_integrals`].
    const FIRST_INTEGRALS: usize;
    /// A configuration q: `SVector<f64, n>`.
    type Config: StateVector;
    /// Pseudovelocities ν (and their derivatives ν̇, and F): `SVector<f64, m>`.
    type Velocity: StateVector;
    /// The mass matrix: `SMatrix<f64, m, m>`, which multiplies [`Self::Velocity`].
    type Mass: Copy
        + std::fmt::Debug
        + PartialEq
        + std::ops::Index<(usize, usize), Output = f64>
        + std::ops::Mul<Self::Velocity, Output = Self::Velocity>;
    /// The parameter values in declaration order: `[f64; PARAMETERS]`.
    type Parameters: Copy
        + std::fmt::Debug
        + PartialEq
        + AsRef<[f64]>
        + std::ops::Index<usize, Output = f64>
        + IntoIterator<Item = f64>;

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
    /// Derived once, on first use, by the derivation the compiler ran, from the validated
    /// description ([`Equations::spec`]) the compiler embedded in omni's own text form: the run
    /// time reads no Rust tokens, so a binary that calls it does not link syn.
    ///
    /// # Panics
    /// Never for a model that compiled: the compiler already derived the same source.
    fn equations() -> &'static Equations;
    /// The parameter values, in declaration order (fields, inputs included), without
    /// allocation.
    fn parameter_values(&self) -> Self::Parameters;
    /// The mass matrix A(q), normalized as the model declares.
    ///
    /// Does not check the parameters or q; see [`Self::validate`].
    fn mass_matrix(&self, q: &Self::Config) -> Self::Mass;
    /// det A(q), the exact determinant of the derived mass matrix ([`Self::MASS_DETERMINANT`])
    /// evaluated in f64 (not a floating-point elimination).
    ///
    /// Does not check the parameters or q; see [`Self::validate`].
    fn mass_determinant(&self, q: &Self::Config) -> f64;
    /// The right-hand side F(q, ν) of A ν̇ = F (the generalized forces Q are a part of it:
    /// [`Equations::generalized_forces`]).
    ///
    /// Does not check the parameters or the state; use [`Self::try_acceleration`].
    fn rhs(&self, q: &Self::Config, nu: &Self::Velocity) -> Self::Velocity;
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
    /// The whole vector field on the flat state y = (q, ν) (n + m entries,
    /// [`Self::STATE_DIMENSION`]): writes `out` = (q̇, ν̇), the values of [`Self::kinematics`]
    /// and [`Self::acceleration`], computed by one straight-line body that shares their common
    /// subexpressions. It does not allocate, so an ODE solver can call it on its own buffers.
    ///
    /// Checks nothing but the lengths, like [`Self::acceleration`]; use
    /// [`Self::try_state_derivative`] for the checked evaluation.
    ///
    /// # Panics
    /// If `state` or `out` does not have n + m entries.
    fn state_derivative(&self, state: &[f64], out: &mut [f64]);

    /// The exact first integrals ([`Equations::first_integrals`], in their order) at the flat
    /// state y = (q, ν): writes [`Self::FIRST_INTEGRALS`] values into `out`. Checks nothing but
    /// the lengths.
    ///
    /// # Panics
    /// If `state` does not have n + m entries or `out` not [`Self::FIRST_INTEGRALS`].
    fn first_integrals(&self, state: &[f64], out: &mut [f64]);

    /// The gradients ∂/∂y of [`Self::first_integrals`] at the flat state y = (q, ν), from the
    /// exact derivatives: integral k's gradient in `out[k(n + m)..(k + 1)(n + m)]`, ∂/∂q then
    /// ∂/∂ν. Checks nothing but the lengths.
    ///
    /// # Panics
    /// If `state` does not have n + m entries or `out` not [`Self::FIRST_INTEGRALS`]·(n + m).
    fn first_integral_gradients(&self, state: &[f64], out: &mut [f64]);

    /// The model from its parameter values in declaration order (fields, inputs included): the
    /// inverse of [`Self::parameter_values`]. Checks nothing; see [`Self::validate`].
    ///
    /// # Panics
    /// If `values` does not have [`Self::PARAMETERS`] entries.
    fn from_parameter_values(values: &[f64]) -> Self
    where
        Self: Sized;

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
        checked::check_state(self, q.as_slice(), nu.as_slice())?;
        let acc = self.acceleration(q, nu);
        checked::check_result::<Self>(&[], acc.as_slice())?;
        Ok(acc)
    }

    /// [`Self::state_derivative`] with every check of [`Self::try_acceleration`]: the lengths
    /// of `state` and `out` (n + m), the parameters, every entry of the state finite, A
    /// nonsingular at q, and every entry of (q̇, ν̇) finite. Where it returns `Ok`, `out` holds
    /// exactly what [`Self::state_derivative`] writes; after an error its content means nothing.
    /// It does not allocate.
    fn try_state_derivative(&self, state: &[f64], out: &mut [f64]) -> Result<(), NumericError> {
        let len = Self::STATE_DIMENSION;
        for (what, found) in [
            (StateBuffer::State, state.len()),
            (StateBuffer::Output, out.len()),
        ] {
            if found != len {
                return Err(NumericError::Length {
                    buffer: what,
                    expected: len,
                    found,
                });
            }
        }
        let (q, nu) = state.split_at(Self::COORDINATES);
        checked::check_state(self, q, nu)?;
        self.state_derivative(state, out);
        let (qdot, nudot) = out.split_at(Self::COORDINATES);
        checked::check_result::<Self>(qdot, nudot)
    }
}

/// The README's example, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

#[doc(hidden)]
pub mod __private {
    pub use crate::checked::nonsingular;
    pub use nalgebra;
    /// The second half of a variant's derive, called by its base's callback macro.
    pub use omni_derive::__extend as extend;

    /// The generated `SOURCE`'s initializer: a call, so that rustdoc shows the constant's own
    /// documentation (the description as a code block) rather than the literal as its value.
    #[must_use]
    pub const fn source(text: &'static str) -> &'static str {
        text
    }

    /// Derives a model from the validated description the derive embedded
    /// ([`omni_core::embedded`]'s text: the spec the compiler derived, expressions in omni's
    /// ASCII syntax). No front end and no syn: the text is read by omni's own small reader.
    ///
    /// # Panics
    /// If the text does not read back or derive, which cannot happen for code that compiled:
    /// the compiler derived the same spec.
    pub fn equations_from_embedded(text: &str) -> crate::Equations {
        let spec = match omni_core::embedded::read(text) {
            Ok(spec) => spec,
            Err(e) => panic!("a model that compiled does not read back at run time: {e}"),
        };
        match omni_core::mechanics::derive(&spec) {
            Ok(eq) => eq,
            Err(e) => panic!("a model that compiled failed to derive at run time: {e}"),
        }
    }
}
