//! The vector type of a model's state parts: [`StateVector`], implemented exactly by nalgebra's
//! `SVector<f64, D>`.
//!
//! A trait cannot name `SVector<f64, Self::N>` with an associated constant on stable Rust, so
//! [`NonholonomicModel::Config`](crate::NonholonomicModel::Config) and
//! [`NonholonomicModel::Velocity`](crate::NonholonomicModel::Velocity) are bounded by this
//! sealed trait instead: it has no implementation but `SVector<f64, D>`, and it gives generic
//! code the vector-space arithmetic (sum, difference, scaling) an integrator needs.

use nalgebra::SVector;
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Index, IndexMut, Mul, MulAssign, Neg, Sub, SubAssign};

mod sealed {
    /// Keeps [`super::StateVector`] to the nalgebra vectors it is written for, so methods can be
    /// added to it without breaking anyone.
    pub trait Sealed {}
    impl<const D: usize> Sealed for nalgebra::SVector<f64, D> {}
}

/// A fixed-size `f64` vector with vector-space arithmetic: `SVector<f64, D>` and nothing else.
///
/// ```
/// use omni::StateVector;
/// use omni::nalgebra::SVector;
///
/// fn midpoint<V: StateVector>(a: V, b: V) -> V {
///     (a + b) * 0.5
/// }
/// let m = midpoint(SVector::from([0.0, 2.0]), SVector::from([2.0, 4.0]));
/// assert_eq!(m.as_slice(), &[1.0, 3.0]);
/// ```
pub trait StateVector:
    Copy
    + Debug
    + PartialEq
    + Index<usize, Output = f64>
    + IndexMut<usize>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign<f64>
    + sealed::Sealed
{
    /// The number of entries.
    const DIM: usize;
    /// The zero vector.
    fn zeros() -> Self;
    /// The vector of these entries.
    ///
    /// # Panics
    /// If `values` does not have [`Self::DIM`] entries.
    fn from_slice(values: &[f64]) -> Self;
    /// The entries, in order.
    fn as_slice(&self) -> &[f64];
    /// The entries, in order, for writing.
    fn as_mut_slice(&mut self) -> &mut [f64];
    /// The Euclidean norm.
    fn norm(&self) -> f64;
}

impl<const D: usize> StateVector for SVector<f64, D> {
    const DIM: usize = D;

    fn zeros() -> Self {
        SVector::zeros()
    }

    fn from_slice(values: &[f64]) -> Self {
        assert_eq!(values.len(), D, "the vector has {D} entries");
        SVector::from_column_slice(values)
    }

    fn as_slice(&self) -> &[f64] {
        nalgebra::Matrix::as_slice(self)
    }

    fn as_mut_slice(&mut self) -> &mut [f64] {
        nalgebra::Matrix::as_mut_slice(self)
    }

    fn norm(&self) -> f64 {
        nalgebra::Matrix::norm(self)
    }
}
