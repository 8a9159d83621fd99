//! Trajectories: adaptive integration of ẏ = f(t, y) with dense output, events and
//! first-integral monitoring.
//!
//! The steps are the `differential-equations` crate's (Verner 9(8) and DOP853 explicit pairs,
//! Kværnø's ESDIRK 5(4) implicit; docs/numerics.md has the measurements behind the choice). omni drives
//! them one step at a time and does the rest itself, the same for every method: output at
//! chosen times, event location on the method's interpolant, the drift of the invariants and
//! the optional projection onto their level set, and typed failures that keep the trajectory
//! computed so far.
//!
//! ```
//! use omni_core::numeric::ode::{FnSystem, Options, Problem};
//! // ẍ = −x as y = (x, ẋ): after a full period the state returns.
//! let sys = FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
//!     dy[0] = y[1];
//!     dy[1] = -y[0];
//! });
//! let sol = Problem::new(sys, 0.0, std::f64::consts::TAU, &[1.0, 0.0]).solve().unwrap();
//! assert!((sol.final_state[0] - 1.0).abs() < 1e-9 && sol.final_state[1].abs() < 1e-9);
//! ```

mod driver;
mod error;
mod event;
mod invariants;
mod options;
mod solution;
mod system;

pub use error::{Failure, FailureKind, OdeError};
pub use event::{Direction, Event};
pub use invariants::Invariants;
pub use options::{Method, Options, Output};
pub use solution::{Drift, EventHit, Solution};
pub use system::{FnSystem, OdeSystem};

/// One initial value problem: the system, the interval [t0, t1] (t1 > t0), y0, and what to do
/// along the way. Built with [`Problem::new`] and the chained setters, run by
/// [`Problem::solve`].
pub struct Problem<'a, S> {
    system: S,
    t0: f64,
    t1: f64,
    y0: Vec<f64>,
    options: Options,
    events: Vec<Event<'a>>,
    invariants: Option<&'a mut (dyn Invariants + 'a)>,
}

impl<S> std::fmt::Debug for Problem<'_, S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Problem")
            .field("t0", &self.t0)
            .field("t1", &self.t1)
            .field("y0", &self.y0)
            .field("options", &self.options)
            .field("events", &self.events)
            .field("invariants", &self.invariants.is_some())
            .finish_non_exhaustive()
    }
}

impl<'a, S: OdeSystem> Problem<'a, S> {
    /// ẏ = f(t, y) on [t0, t1] from y0, with [`Options::default`].
    pub fn new(system: S, t0: f64, t1: f64, y0: &[f64]) -> Self {
        Problem {
            system,
            t0,
            t1,
            y0: y0.to_vec(),
            options: Options::default(),
            events: Vec::new(),
            invariants: None,
        }
    }

    /// Replaces the options.
    pub fn options(mut self, options: Options) -> Self {
        self.options = options;
        self
    }

    /// Adds an event (its index in [`EventHit::event`] is the order of the calls).
    pub fn event(mut self, event: Event<'a>) -> Self {
        self.events.push(event);
        self
    }

    /// Monitors these invariants (and projects onto them when [`Options::project`] is on).
    pub fn invariants(mut self, invariants: &'a mut (dyn Invariants + 'a)) -> Self {
        self.invariants = Some(invariants);
        self
    }

    /// Integrates. Checks the problem first (typed errors, nothing run), then steps; a failure
    /// along the run is [`OdeError::Failed`] with the time reached and the partial solution.
    pub fn solve(self) -> Result<Solution, OdeError> {
        self.check()?;
        driver::solve(self)
    }

    fn check(&self) -> Result<(), OdeError> {
        let o = &self.options;
        let bad = |option, reason| Err(OdeError::InvalidOption { option, reason });
        if !(self.t0.is_finite() && self.t1.is_finite()) {
            return bad("interval", "t0 and t1 must be finite");
        }
        if self.t1 <= self.t0 {
            return bad("interval", "t1 must be greater than t0");
        }
        if !(o.rtol.is_finite() && o.rtol > 0.0) {
            return bad("rtol", "must be finite and positive");
        }
        if !(o.atol.is_finite() && o.atol > 0.0) {
            return bad("atol", "must be finite and positive");
        }
        if !(o.event_tolerance.is_finite() && o.event_tolerance > 0.0) {
            return bad("event_tolerance", "must be finite and positive");
        }
        if let Some(h) = o.initial_step {
            if !(h.is_finite() && h > 0.0) {
                return bad("initial_step", "must be finite and positive");
            }
        }
        if let Some(h) = o.max_step {
            if h.is_nan() || h <= 0.0 {
                return bad("max_step", "must be positive");
            }
        }
        if let Output::Times(ts) = &o.output {
            if ts.iter().any(|t| !(*t >= self.t0 && *t <= self.t1)) {
                return bad("output", "output times must lie in [t0, t1]");
            }
            if ts.windows(2).any(|w| w[1] < w[0]) {
                return bad("output", "output times must be non-decreasing");
            }
        }
        let interpolates =
            !self.events.is_empty() || (o.dense && matches!(o.output, Output::Times(_)));
        if o.method == Method::Dop853 && interpolates {
            return bad(
                "method",
                "DOP853's dense output is faulty in the crate: use Verner98 for events or interpolated output",
            );
        }
        let dim = self.system.dim();
        if self.y0.len() != dim {
            return Err(OdeError::DimensionMismatch {
                expected: dim,
                found: self.y0.len(),
            });
        }
        if let Some((index, &value)) = self.y0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(OdeError::NonFiniteInitialState { index, value });
        }
        Ok(())
    }
}
