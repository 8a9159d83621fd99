//! What an integration returns: samples, events, statistics, invariant drift.

/// One located event.
#[derive(Clone, Debug, PartialEq)]
pub struct EventHit {
    /// The event's index (order of [`super::Problem::event`] calls).
    pub event: usize,
    /// The time of the zero of g.
    pub t: f64,
    /// The state there (on the interpolant).
    pub y: Vec<f64>,
}

/// How far one invariant moved along the run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drift {
    /// I(y0).
    pub initial: f64,
    /// I at the final state.
    pub final_value: f64,
    /// max over accepted steps of |I(y) − I(y0)| / |I(y0)| (absolute when I(y0) = 0).
    pub max_relative_drift: f64,
    /// The same at the final state.
    pub final_relative_drift: f64,
}

/// The trajectory and its statistics.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Solution {
    /// The system's dimension.
    pub dim: usize,
    /// The sample times.
    pub times: Vec<f64>,
    /// The sample states, `dim` values per sample, flat.
    pub states: Vec<f64>,
    /// The last accepted time (t1 when the run completed, the event's time when a terminal
    /// event stopped it).
    pub final_time: f64,
    /// The state at `final_time`.
    pub final_state: Vec<f64>,
    /// The events located, in time order.
    pub events: Vec<EventHit>,
    /// Whether a terminal event stopped the run.
    pub terminated_by_event: bool,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Evaluations of the right-hand side (including the implicit method's Jacobian).
    pub rhs_evaluations: usize,
    /// Per invariant, in the order the invariants give them (empty without invariants).
    pub invariants: Vec<Drift>,
}

impl Solution {
    /// The number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The state of sample `i`.
    ///
    /// # Panics
    /// If `i >= self.len()`.
    pub fn state(&self, i: usize) -> &[f64] {
        &self.states[i * self.dim..(i + 1) * self.dim]
    }

    /// (t, y) of every sample.
    pub fn samples(&self) -> impl Iterator<Item = (f64, &[f64])> + '_ {
        self.times
            .iter()
            .copied()
            .zip(self.states.chunks_exact(self.dim.max(1)))
    }
}
