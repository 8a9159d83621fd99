//! Typed failures of an integration; the ones met along the run keep what was computed.

use super::Solution;

/// Why an integration did not complete.
#[derive(Clone, Debug, PartialEq)]
pub enum OdeError {
    /// An option or the interval is unusable (named, with the reason).
    InvalidOption {
        /// The option (`rtol`, `interval`, `output`, …).
        option: &'static str,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// y0 (or an invariant's output) does not have the system's dimension.
    DimensionMismatch {
        /// The system's dimension.
        expected: usize,
        /// What was given.
        found: usize,
    },
    /// A component of y0 is NaN or infinite.
    NonFiniteInitialState {
        /// Its index.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The run started and stopped early; the failure keeps the trajectory up to `t`.
    Failed(Box<Failure>),
}

/// A run that stopped before t1: why, where, and everything computed until then.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// Why.
    pub kind: FailureKind,
    /// The time of the last accepted state.
    pub t: f64,
    /// The solution up to `t` (samples, events, statistics, invariant drift).
    pub partial: Solution,
}

/// The reasons a started run stops.
#[derive(Clone, Debug, PartialEq)]
pub enum FailureKind {
    /// The step size fell below what the arithmetic can resolve at t.
    StepSizeCollapse {
        /// The last step size tried.
        h: f64,
    },
    /// [`super::Options::max_steps`] accepted steps did not reach t1.
    TooManySteps {
        /// The limit.
        max_steps: usize,
    },
    /// The right-hand side returned NaN or ±∞.
    NonFiniteRhs {
        /// The time of the evaluation.
        t: f64,
        /// The first non-finite component.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// An event function returned NaN or ±∞.
    NonFiniteEvent {
        /// The event's index.
        event: usize,
        /// The time of the evaluation.
        t: f64,
    },
    /// An invariant or its gradient was not finite, or the projection's normal equations
    /// were singular (dependent gradients).
    ProjectionFailed,
    /// The explicit method's stiffness test fired repeatedly: use [`super::Method::Kvaerno745`].
    Stiff,
    /// The implicit method's linear algebra failed (singular iteration matrix).
    LinearAlgebra,
}

impl std::fmt::Display for OdeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OdeError::InvalidOption { option, reason } => write!(f, "option {option}: {reason}"),
            OdeError::DimensionMismatch { expected, found } => {
                write!(f, "dimension {found} where the system has {expected}")
            }
            OdeError::NonFiniteInitialState { index, value } => {
                write!(f, "initial state component {index} is {value}")
            }
            OdeError::Failed(failure) => {
                let t = failure.t;
                match &failure.kind {
                    FailureKind::StepSizeCollapse { h } => {
                        write!(f, "step size collapsed to {h:e} at t = {t}")
                    }
                    FailureKind::TooManySteps { max_steps } => {
                        write!(f, "{max_steps} steps reached only t = {t}")
                    }
                    FailureKind::NonFiniteRhs { t: te, index, value } => write!(
                        f,
                        "right-hand side component {index} is {value} at t = {te} (accepted up to t = {t})"
                    ),
                    FailureKind::NonFiniteEvent { event, t: te } => {
                        write!(f, "event {event} is not finite at t = {te}")
                    }
                    FailureKind::ProjectionFailed => {
                        write!(f, "projection onto the invariants failed at t = {t}")
                    }
                    FailureKind::Stiff => write!(
                        f,
                        "the problem is stiff at t = {t}: use the implicit method (Kvaerno745)"
                    ),
                    FailureKind::LinearAlgebra => {
                        write!(f, "the implicit method's linear algebra failed at t = {t}")
                    }
                }
            }
        }
    }
}

impl std::error::Error for OdeError {}
