//! What the caller chooses: method, tolerances, limits, output.

/// The integration method (all from the `differential-equations` crate; see docs/numerics.md
/// for the measurements behind the choice).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Method {
    /// Verner's 9(8) pair with its 8th-order interpolant (21 evaluations per accepted step).
    /// The default: the most accurate per unit of work at tight tolerances on eq. (3), and its
    /// dense output is as accurate as its steps.
    #[default]
    Verner98,
    /// Dormand–Prince 8(5,3). Slightly fewer evaluations than [`Method::Verner98`], but the
    /// crate's dense output for it is wrong (errors ~1e-7 at rtol 1e-10), so it is refused
    /// with events or interpolated output times; with `dense: false` it steps onto the
    /// output times exactly.
    Dop853,
    /// Kværnø's 7-stage ESDIRK 5(4), L-stable, implicit (Newton on a finite-difference
    /// Jacobian), for stiff systems. The crate's Radau5 and BDF were measured and left out:
    /// Radau5's error did not follow the tolerance (1e-5 at rtol 1e-6 … 1e-12 on the friction
    /// model), BDF collapsed its first step at rtol 1e-10.
    Kvaerno745,
}

/// Which states the solution keeps.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum Output {
    /// The initial state and the state after every accepted step.
    #[default]
    Steps,
    /// The states at these times (non-decreasing, within [t0, t1]): interpolated when
    /// [`Options::dense`] is on, otherwise reached by clipping the steps onto them.
    Times(Vec<f64>),
    /// Only the final state ([`super::Solution::final_state`]).
    Final,
}

/// The options of one integration. `Options::default()` is rtol 1e-10, atol 1e-12,
/// [`Method::Verner98`], at most 100 000 steps, automatic initial step, no maximum step,
/// dense output on, every step kept, no projection.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The method.
    pub method: Method,
    /// Relative tolerance (> 0, finite).
    pub rtol: f64,
    /// Absolute tolerance (> 0, finite).
    pub atol: f64,
    /// The most accepted steps before [`super::FailureKind::TooManySteps`].
    pub max_steps: usize,
    /// The first step; `None` chooses it from the initial derivative.
    pub initial_step: Option<f64>,
    /// The largest step; `None` for no bound but the interval.
    pub max_step: Option<f64>,
    /// Interpolate output times on the method's dense output (on) or step onto them (off).
    pub dense: bool,
    /// Which states to keep.
    pub output: Output,
    /// Project the state back onto the level sets of the invariants after each accepted step
    /// (only when invariants are given).
    pub project: bool,
    /// Event times are located to within this tolerance in t (> 0, finite), times the span
    /// |t₁ − t₀| of the run when that is below 1 (relative for short runs, so that the same
    /// problem in another unit of time has its events located alike), and never below the
    /// spacing of f64 near t.
    pub event_tolerance: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            method: Method::Verner98,
            rtol: 1e-10,
            atol: 1e-12,
            max_steps: 100_000,
            initial_step: None,
            max_step: None,
            dense: true,
            output: Output::Steps,
            project: false,
            event_tolerance: 1e-13,
        }
    }
}
