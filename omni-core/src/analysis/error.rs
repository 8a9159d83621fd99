//! Why an analysis failed: one error type for linearization, steady motions and the rest of
//! [`crate::analysis`].

use super::InputError;
use crate::algebra::budget::{self, Exhausted};
use std::fmt;

/// Why an analysis failed.
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum AnalysisError {
    /// The point (or the written unknowns) could not be read.
    Point(InputError),
    /// The right-hand side does not vanish at the point.
    NotSteady {
        /// F at the point, ASCII.
        residual: Vec<String>,
    },
    /// A or F depend on the configuration where a system in ν alone is needed.
    NotReduced,
    /// A and F depend on the shape coordinates, but the row of q̇ = V(q)ν of one of them
    /// depends on a coordinate outside them: the system in (shape, ν) is not closed.
    NotClosed {
        /// The shape coordinates (those A and F depend on).
        shape: Vec<String>,
        /// The shape coordinate whose row depends on another coordinate.
        row: String,
        /// That other coordinate.
        depends_on: String,
    },
    /// A shape coordinate enters A or F as a polynomial, not through its sine and cosine.
    ShapeNotAnAngle {
        /// The coordinate.
        coordinate: String,
    },
    /// A given relation could not be read.
    Given(InputError),
    /// The mass matrix is singular at the point (det A = 0 there): A δν̇ = B δν is not an
    /// ordinary differential equation.
    SingularMass,
    /// The polynomial system is beyond the solver (what was left, ASCII).
    TooHard {
        /// The equations left when the solver stopped.
        equations: Vec<String>,
    },
    /// A family of steady motions given by equations in its free unknowns (or relations among
    /// the parameters) that the solver did not solve: its points are not explicit, so it is
    /// not linearized at a generic point, where those equations would not hold.
    ImplicitFamily {
        /// The equations and relations, each `= 0`, ASCII.
        equations: Vec<String>,
    },
    /// A sign is needed that the declared signs do not decide.
    SignUnknown {
        /// What the sign decides.
        what: String,
        /// The expression whose sign is needed, ASCII.
        expression: String,
        /// Its symbols that have no declared sign.
        undeclared: Vec<String>,
    },
    /// The exact arithmetic of the analysis used up its budget of work
    /// ([`crate::algebra::budget::ANALYSIS`]).
    TooLarge(Exhausted),
}

impl From<Exhausted> for AnalysisError {
    fn from(e: Exhausted) -> Self {
        AnalysisError::TooLarge(e)
    }
}

/// Runs an analysis within the budget of one analysis ([`budget::ANALYSIS`], shared with an
/// enclosing budget): what runs out of it is [`AnalysisError::TooLarge`].
pub(crate) fn bounded<T>(f: impl FnOnce() -> Result<T, AnalysisError>) -> Result<T, AnalysisError> {
    budget::within(budget::ANALYSIS, f)?
}

impl fmt::Display for AnalysisError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AnalysisError::Point(m) => write!(f, "cannot read the point: {m}"),
            AnalysisError::NotSteady { residual } => write!(
                f,
                "the point is not a steady motion: F = ({}) there, not 0",
                residual.join(", ")
            ),
            AnalysisError::NotReduced => write!(
                f,
                "the equations depend on the coordinates, and this analysis needs A and F free \
                 of q"
            ),
            AnalysisError::NotClosed {
                shape,
                row,
                depends_on,
            } => write!(
                f,
                "A and F depend on the coordinates {}, which join the state; but the row of \
                 `{row}` in q̇ = V(q)ν depends on `{depends_on}`, on which A and F do not \
                 depend, so the equations in ({}, ν) are not closed",
                shape.join(", "),
                shape.join(", ")
            ),
            AnalysisError::ShapeNotAnAngle { coordinate } => write!(
                f,
                "A or F depend on the coordinate `{coordinate}` as a polynomial; omni takes \
                 into the state coordinates that enter through sin and cos (angles) only"
            ),
            AnalysisError::Given(m) => write!(f, "cannot read the given relations: {m}"),
            AnalysisError::SingularMass => write!(
                f,
                "the mass matrix A is singular at the point: det A = 0 there, so A δν̇ = B δν \
                 has no characteristic polynomial of full degree"
            ),
            AnalysisError::TooHard { equations } => write!(
                f,
                "the steady-motion system is beyond the solver (elimination by linear solving, \
                 factor splitting and one resultant); left: {}",
                equations.join(", ")
            ),
            AnalysisError::ImplicitFamily { equations } => write!(
                f,
                "the family is given implicitly by {} = 0, which omni did not solve for its \
                 free unknowns; it is linearized only at explicit points",
                equations.join(" = 0, ")
            ),
            AnalysisError::SignUnknown {
                what,
                expression,
                undeclared,
            } => {
                write!(
                    f,
                    "{what} needs the sign of {expression}, which the declared signs do not decide"
                )?;
                if !undeclared.is_empty() {
                    write!(
                        f,
                        "; declare a sign for {} (#[param(positive)] or `nonzero`)",
                        undeclared
                            .iter()
                            .map(|u| format!("`{u}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )?;
                }
                Ok(())
            }
            AnalysisError::TooLarge(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for AnalysisError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_analysis_past_its_budget_is_too_large() {
        let r: Result<(), _> = bounded(|| {
            budget::charge(budget::ANALYSIS / 2);
            budget::charge(budget::ANALYSIS / 2 + 1);
            Ok(())
        });
        let e = r.expect_err("past the budget");
        assert_eq!(
            e,
            AnalysisError::TooLarge(Exhausted {
                budget: budget::ANALYSIS
            })
        );
        assert!(e.to_string().contains("too large"), "{e}");
        assert!(!budget::active());
        assert_eq!(bounded(|| Ok(3)), Ok(3));
    }
}
