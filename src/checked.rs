//! Typed errors of the checked path of generated code: [`ParamError`] from
//! [`NonholonomicModel::validate`] and [`NumericError`] from
//! [`NonholonomicModel::try_acceleration`] and [`NonholonomicModel::try_state_derivative`].
//!
//! The unchecked functions (`mass_matrix`, `rhs`, `acceleration`, …) evaluate the exact
//! formulas as they stand. The exact simplification may have cancelled a factor that vanishes
//! at degenerate parameters (A ν̇ = F with A singular still has a finite-looking ν̇ = A⁻¹F after
//! cancellation), so only the checked path says whether the numbers mean anything.

use crate::NonholonomicModel;
use std::fmt;

pub use omni_core::numeric::singular::{hadamard_ratio, SINGULARITY_TOLERANCE};
use omni_core::numeric::singular::{hadamard_underflows, row_norm};

/// A declared sign assumption of a parameter (`#[param(positive)]`, `#[param(nonzero)]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SignAssumption {
    /// `positive`: the value must be > 0.
    Positive,
    /// `nonzero`: the value must be ≠ 0.
    NonZero,
}

impl fmt::Display for SignAssumption {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SignAssumption::Positive => "positive",
            SignAssumption::NonZero => "nonzero",
        })
    }
}

/// A singular mass matrix: the exact determinant's formula and its value.
#[derive(Clone, Debug, PartialEq)]
pub struct Singularity {
    /// det A as a formula in omni's ASCII syntax over the model's symbols.
    pub determinant: &'static str,
    /// Its value in f64 (0, tiny, or not finite).
    pub value: f64,
    /// |det A| / ∏ᵢ ‖Aᵢ‖₂, compared with [`SINGULARITY_TOLERANCE`]: 0 when det A is 0 or A
    /// has a zero row, NaN when det A or an entry of A is not finite.
    pub relative: f64,
}

impl fmt::Display for Singularity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the mass matrix is singular: det A = {} = {:e} (|det A| / Hadamard bound = {:e}, \
             tolerance {:e})",
            self.determinant, self.value, self.relative, SINGULARITY_TOLERANCE
        )
    }
}

/// Parameter values the generated code cannot be trusted with.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamError {
    /// A parameter (or input) is NaN or infinite.
    NotFinite {
        /// The struct field.
        parameter: &'static str,
        /// The model's symbol for it.
        symbol: &'static str,
        /// The value.
        value: f64,
    },
    /// A parameter violates its declared sign.
    Sign {
        /// The struct field.
        parameter: &'static str,
        /// The model's symbol for it.
        symbol: &'static str,
        /// The value.
        value: f64,
        /// The declaration it violates.
        assumption: SignAssumption,
    },
    /// A parameter-only quantity the equations divide by evaluates to 0 or a value that is not
    /// finite in f64: the normalization factor, the time scale, or a denominator of the
    /// generated formulas (which may vanish for parameters of no declared sign, or underflow).
    Vanishes {
        /// What it is (`normalization factor`, `time scale`, `denominator`).
        quantity: &'static str,
        /// Its formula in omni's ASCII syntax.
        formula: &'static str,
        /// Its value in f64.
        value: f64,
    },
    /// The mass matrix, free of the configuration, is singular at these parameters.
    SingularMassMatrix(Singularity),
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamError::NotFinite {
                parameter,
                symbol,
                value,
            } => write!(
                f,
                "parameter `{parameter}` ({symbol}) is not finite: {value}"
            ),
            ParamError::Sign {
                parameter,
                symbol,
                value,
                assumption,
            } => write!(
                f,
                "parameter `{parameter}` ({symbol}) is declared {assumption} but is {value}"
            ),
            ParamError::Vanishes {
                quantity,
                formula,
                value,
            } => write!(
                f,
                "the {quantity} {formula} evaluates to {value} at these parameters"
            ),
            ParamError::SingularMassMatrix(s) => write!(f, "{s} at these parameters"),
        }
    }
}

impl std::error::Error for ParamError {}

/// Which part of the state a value belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StatePart {
    /// A coordinate q_i.
    Coordinate,
    /// A pseudovelocity ν_α.
    Pseudovelocity,
}

impl fmt::Display for StatePart {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            StatePart::Coordinate => "coordinate",
            StatePart::Pseudovelocity => "pseudovelocity",
        })
    }
}

/// A buffer of [`NonholonomicModel::try_state_derivative`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateBuffer {
    /// The state y = (q, ν).
    State,
    /// The output (q̇, ν̇).
    Output,
}

impl fmt::Display for StateBuffer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            StateBuffer::State => "the state (q, ν)",
            StateBuffer::Output => "the output (q̇, ν̇)",
        })
    }
}

/// Why a checked evaluation returned no number.
#[derive(Clone, Debug, PartialEq)]
pub enum NumericError {
    /// The parameters are invalid ([`NonholonomicModel::validate`]).
    Parameter(ParamError),
    /// A state value is NaN or infinite.
    NotFinite {
        /// Coordinate or pseudovelocity.
        part: StatePart,
        /// Its index in q or ν.
        index: usize,
        /// Its name in the model.
        name: &'static str,
        /// The value.
        value: f64,
    },
    /// The mass matrix is singular (or numerically singular, see [`SINGULARITY_TOLERANCE`]) at
    /// the given configuration.
    SingularMassMatrix(Singularity),
    /// The result has a component that is NaN or infinite (overflow).
    NotFiniteResult {
        /// q̇_i (only from [`NonholonomicModel::try_state_derivative`]) or ν̇_α.
        part: StatePart,
        /// The index i of q̇_i or α of ν̇_α.
        index: usize,
        /// The name of q_i or ν_α.
        name: &'static str,
        /// The value.
        value: f64,
    },
    /// A flat buffer of [`NonholonomicModel::try_state_derivative`] does not have n + m
    /// entries.
    Length {
        /// Which buffer.
        buffer: StateBuffer,
        /// n + m.
        expected: usize,
        /// Its length.
        found: usize,
    },
}

impl fmt::Display for NumericError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NumericError::Parameter(e) => write!(f, "invalid parameters: {e}"),
            NumericError::NotFinite {
                part,
                index,
                name,
                value,
            } => write!(f, "{part} {index} ({name}) is not finite: {value}"),
            NumericError::SingularMassMatrix(s) => write!(f, "{s} at this configuration"),
            NumericError::NotFiniteResult {
                part,
                index,
                name,
                value,
            } => {
                let what = match part {
                    StatePart::Coordinate => "velocity",
                    StatePart::Pseudovelocity => "acceleration",
                };
                write!(
                    f,
                    "the {what} d{name}/dt (component {index}) is not finite: {value}"
                )
            }
            NumericError::Length {
                buffer,
                expected,
                found,
            } => write!(f, "{buffer} has {found} entries, not n + m = {expected}"),
        }
    }
}

impl std::error::Error for NumericError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            NumericError::Parameter(e) => Some(e),
            _ => None,
        }
    }
}

impl From<ParamError> for NumericError {
    fn from(e: ParamError) -> Self {
        NumericError::Parameter(e)
    }
}

/// The singularity test of [`SINGULARITY_TOLERANCE`] on the value `det` of the exact
/// determinant and the matrix `a` it belongs to. When that value overflows or underflows f64
/// (an A whose entries are all of order 10²⁰⁰ has det A = 10⁴⁰⁰ for m = 2; of order 10⁻²⁰⁰,
/// 10⁻⁴⁰⁰) while the entries are finite, the ratio is that of the rows scaled to unit norm
/// ([`hadamard_ratio`]), which does not depend on the scale; an exact 0 where f64 could
/// represent the determinant is singular. Allocates only in the first case.
pub fn nonsingular<M: NonholonomicModel + ?Sized>(
    det: f64,
    a: &M::Mass,
) -> Result<(), Singularity> {
    let m = M::PSEUDOVELOCITIES;
    let entries = (0..m).all(|i| (0..m).all(|j| a[(i, j)].is_finite()));
    let norm = |i: usize| row_norm((0..m).map(move |j| a[(i, j)]));
    let relative = if !entries {
        f64::NAN
    } else if (0..m).any(|i| norm(i) == 0.0) {
        // A zero row is a singular matrix whatever the determinant's rounding says.
        0.0
    } else if !det.is_finite() || (det == 0.0 && hadamard_underflows(m, norm)) {
        // Out of f64's range (det overflowed, or a det of 0 where Hadamard's bound itself is
        // below f64's normal numbers, so the 0 may be an underflow): decided on the matrix
        // itself, rows scaled to unit norm.
        let flat: Vec<f64> = (0..m)
            .flat_map(|i| (0..m).map(move |j| a[(i, j)]))
            .collect();
        hadamard_ratio(&flat, m)
    } else if det == 0.0 {
        // An exact 0 of the exact determinant at a scale f64 represents: singular.
        0.0
    } else {
        // ln|det| − Σ ln‖Aᵢ‖ rather than the quotient, which could overflow or underflow.
        (0..m)
            .fold(det.abs().ln(), |acc, i| acc - norm(i).ln())
            .exp()
    };
    if relative > SINGULARITY_TOLERANCE {
        Ok(())
    } else {
        Err(Singularity {
            determinant: M::MASS_DETERMINANT,
            value: det,
            relative,
        })
    }
}

/// The checks before a checked evaluation at (q, ν): the parameters, every entry finite (q
/// first, in order), and A nonsingular at q.
pub(crate) fn check_state<M: NonholonomicModel + ?Sized>(
    model: &M,
    q: &[f64],
    nu: &[f64],
) -> Result<(), NumericError> {
    model.validate()?;
    let parts = [
        (StatePart::Coordinate, q, M::COORDINATE_NAMES),
        (StatePart::Pseudovelocity, nu, M::PSEUDOVELOCITY_NAMES),
    ];
    for (part, values, names) in parts {
        if let Some((index, &value)) = values.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(NumericError::NotFinite {
                part,
                index,
                name: names[index],
                value,
            });
        }
    }
    let q = M::config(q);
    nonsingular::<M>(model.mass_determinant(&q), &model.mass_matrix(&q))
        .map_err(NumericError::SingularMassMatrix)
}

/// The check after a checked evaluation: every entry of q̇ (empty when not computed) and ν̇
/// finite, in that order.
pub(crate) fn check_result<M: NonholonomicModel + ?Sized>(
    qdot: &[f64],
    nudot: &[f64],
) -> Result<(), NumericError> {
    let parts = [
        (StatePart::Coordinate, qdot, M::COORDINATE_NAMES),
        (StatePart::Pseudovelocity, nudot, M::PSEUDOVELOCITY_NAMES),
    ];
    for (part, values, names) in parts {
        if let Some((index, &value)) = values.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(NumericError::NotFiniteResult {
                part,
                index,
                name: names[index],
                value,
            });
        }
    }
    Ok(())
}
