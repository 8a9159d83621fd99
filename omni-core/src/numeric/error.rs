//! The typed errors of the numeric tape.

use super::program::ProgramError;
use super::tape::Quantity;
use crate::algebra::Sign;
use std::fmt;

/// Why a tape could not be built, bound or evaluated.
#[derive(Clone, PartialEq, Debug)]
pub enum TapeError {
    /// The equations could not be written as a program.
    Program(ProgramError),
    /// The program exceeds the `u32` register indexes.
    TooLarge,
    /// ν̇ = A⁻¹F was not formed (the reason, in words: [`crate::mechanics::AccelerationOmitted`]),
    /// so there is no state derivative to compile.
    NoAcceleration(String),
    /// The tape was built without the Jacobian ([`super::Tape::without_jacobian`]).
    NoJacobian,
    /// Building the tape's exact quantities (the Jacobian of ν̇ above all: a quotient rule on
    /// every entry) ran out of the tape's work budget ([`super::tape::TAPE_WORK`]).
    Exhausted(crate::algebra::budget::Exhausted),
    /// A bug in the lowering (an invariant of [`super::program::Program`] broken).
    Internal(&'static str),
    /// Not one value per parameter.
    ParameterCount {
        /// The model's number of parameters (fields, inputs included).
        expected: usize,
        /// The number given.
        found: usize,
    },
    /// A parameter is NaN or infinite.
    NotFiniteParameter {
        /// Its position in declaration order.
        index: usize,
        /// Its symbol.
        symbol: String,
        /// The value.
        value: f64,
    },
    /// A parameter violates its declared sign.
    Sign {
        /// Its position in declaration order.
        index: usize,
        /// Its symbol.
        symbol: String,
        /// The value.
        value: f64,
        /// The declaration (`Positive` or `NonZero`).
        assumption: Sign,
    },
    /// A parameter-only denominator of the formulas vanishes (or its reciprocal is not
    /// finite) at the given parameters.
    Vanishes {
        /// The denominator, in omni's ASCII syntax.
        formula: String,
        /// The reciprocal computed.
        reciprocal: f64,
    },
    /// The requested first integral does not exist.
    NoSuchIntegral {
        /// The index asked for.
        index: usize,
        /// The number of first integrals.
        count: usize,
    },
    /// The state does not have n + m values.
    StateLength {
        /// n + m.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// The output slice has the wrong length.
    OutputLength {
        /// The quantity's number of values.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A state value is NaN or infinite.
    NotFiniteState {
        /// Its index in y = (q, ν).
        index: usize,
        /// The coordinate's or pseudovelocity's name.
        name: String,
        /// The value.
        value: f64,
    },
    /// A computed value is NaN or infinite (a pole of the formulas, or overflow).
    NotFiniteOutput {
        /// What was evaluated.
        quantity: Quantity,
        /// The index of the value in the output.
        index: usize,
        /// The value.
        value: f64,
    },
}

impl fmt::Display for TapeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TapeError::Program(e) => write!(f, "cannot build the program: {e}"),
            TapeError::TooLarge => write!(f, "the program has more than 2³² registers"),
            TapeError::NoAcceleration(why) => write!(f, "no state derivative to compile: {why}"),
            TapeError::NoJacobian => write!(
                f,
                "the tape was built without the Jacobian (Tape::without_jacobian); build it \
                 with Tape::new to evaluate the Jacobian"
            ),
            TapeError::Exhausted(e) => write!(f, "cannot build the tape: {e}"),
            TapeError::Internal(what) => write!(f, "internal error in the tape: {what}"),
            TapeError::ParameterCount { expected, found } => {
                write!(f, "expected {expected} parameter values, got {found}")
            }
            TapeError::NotFiniteParameter { index, symbol, value } => {
                write!(f, "parameter {index} (`{symbol}`) is not finite: {value}")
            }
            TapeError::Sign {
                index,
                symbol,
                value,
                assumption,
            } => write!(
                f,
                "parameter {index} (`{symbol}`) is declared {} but is {value}",
                match assumption {
                    Sign::Positive => "positive",
                    Sign::NonZero => "nonzero",
                    Sign::Real => "real",
                }
            ),
            TapeError::Vanishes {
                formula,
                reciprocal,
            } => write!(
                f,
                "the denominator {formula} vanishes at these parameters (1/({formula}) = {reciprocal})"
            ),
            TapeError::NoSuchIntegral { index, count } => {
                write!(f, "first integral {index} requested; the model has {count}")
            }
            TapeError::StateLength { expected, found } => {
                write!(f, "a state has {expected} values (q, ν), got {found}")
            }
            TapeError::OutputLength { expected, found } => {
                write!(f, "the output needs {expected} values, the slice has {found}")
            }
            TapeError::NotFiniteState { index, name, value } => {
                write!(f, "state value {index} (`{name}`) is not finite: {value}")
            }
            TapeError::NotFiniteOutput {
                quantity,
                index,
                value,
            } => write!(f, "{quantity:?}[{index}] is not finite: {value}"),
        }
    }
}

impl std::error::Error for TapeError {}

impl From<ProgramError> for TapeError {
    fn from(e: ProgramError) -> Self {
        TapeError::Program(e)
    }
}
