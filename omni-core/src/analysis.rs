//! Analysis of steady motions: linearization at a point given exactly, the characteristic
//! polynomial det(μA − B) by fraction-free elimination, zero roots from manifolds of
//! equilibria factored out, and the Hurwitz determinants of what remains.
//!
//! One concept per file: [`error`] (why an analysis failed), [`linearization`] (A δν̇ = B δν
//! and its polynomial), [`hurwitz`] (Hurwitz determinants, Liénard–Chipart), [`implication`]
//! (sign proofs between conditions), [`limits`] (limits at infinity), [`fresh`] (new symbols),
//! and the analyses built on them: [`steady`], [`shape`], [`kernel`], [`critical`],
//! [`lyapunov`], [`taylor`]. They take typed points and problems ([`Point`],
//! [`steady::SteadyProblem`]); the command line's text forms are read by
//! [`crate::front::point`].

pub mod critical;
pub mod error;
pub mod fresh;
pub mod hurwitz;
pub mod implication;
pub mod kernel;
pub mod limits;
pub mod linearization;
pub mod lyapunov;
pub mod shape;
pub mod steady;
pub mod taylor;

pub use crate::front::point::InputError;
pub use error::AnalysisError;
pub use fresh::fresh_symbol;
pub use hurwitz::hurwitz_determinants;
pub(crate) use hurwitz::lienard_chipart;
pub use implication::{implied_by, without_implied, without_positive_factors};
pub use limits::{conditions_at_infinity, limit_at_infinity, Limit};
pub use linearization::{
    linearize, linearize_at, linearize_given, linearize_point, Linearization, Point,
};
