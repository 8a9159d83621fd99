//! Events: zeros of a user's g(t, y), located by root finding on the dense output.

/// Which sign changes of g count.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Direction {
    /// g goes from negative to non-negative.
    Rising,
    /// g goes from positive to non-positive.
    Falling,
    /// Either.
    #[default]
    Both,
}

/// An event function, boxed.
type EventFn<'a> = Box<dyn FnMut(f64, &[f64]) -> f64 + 'a>;

/// An event function g(t, y) with its direction and whether it ends the run.
///
/// A zero is detected when g changes sign between the ends of an accepted step (so two zeros
/// inside one step are missed: bound the step with [`super::Options::max_step`] when g
/// oscillates faster than the motion), then located on the method's interpolant to
/// [`super::Options::event_tolerance`] in t (times the span of the run when it is below 1, so
/// that a run over [0, 10⁻²⁰] locates its events as finely as one over [0, 1]).
pub struct Event<'a> {
    pub(crate) g: EventFn<'a>,
    pub(crate) direction: Direction,
    pub(crate) terminal: bool,
}

impl std::fmt::Debug for Event<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Event")
            .field("direction", &self.direction)
            .field("terminal", &self.terminal)
            .finish_non_exhaustive()
    }
}

impl<'a> Event<'a> {
    /// The event g(t, y) = 0, both directions, not terminal.
    pub fn new(g: impl FnMut(f64, &[f64]) -> f64 + 'a) -> Self {
        Event {
            g: Box::new(g),
            direction: Direction::Both,
            terminal: false,
        }
    }

    /// Only sign changes in this direction.
    pub fn direction(mut self, direction: Direction) -> Self {
        self.direction = direction;
        self
    }

    /// The first zero ends the run (the final state is the state at the zero).
    pub fn terminal(mut self) -> Self {
        self.terminal = true;
        self
    }

    /// Whether g going from `before` to `after` is a crossing of this event.
    pub(crate) fn crosses(&self, before: f64, after: f64) -> bool {
        let rising = before < 0.0 && after >= 0.0;
        let falling = before > 0.0 && after <= 0.0;
        match self.direction {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Both => rising || falling,
        }
    }
}

/// The zero of `g` in [a, b] where g(a) = `ga` and g(b) = `gb` have opposite signs (or
/// gb = 0), to within `tol` in t: the Illinois variant of regula falsi, which keeps the
/// bracket and converges superlinearly, with a bisection whenever the secant point stalls.
/// `None` if g is not finite somewhere.
pub(crate) fn locate(
    mut a: f64,
    mut b: f64,
    mut ga: f64,
    mut gb: f64,
    tol: f64,
    mut g: impl FnMut(f64) -> f64,
) -> Option<f64> {
    if gb == 0.0 {
        return Some(b);
    }
    let mut side = 0i8;
    // 200 halvings exhaust any f64 interval; Illinois needs far fewer.
    for _ in 0..200 {
        // Within the tolerance, or at adjacent floats (a tolerance below t's precision).
        if (b - a).abs() <= tol.max(2.0 * f64::EPSILON * a.abs().max(b.abs())) {
            break;
        }
        let mut c = b - gb * (b - a) / (gb - ga);
        let width = (b - a).abs();
        // A secant point at (or beyond) an end makes no progress: bisect instead.
        if !(c > a.min(b) + 0.01 * width && c < a.max(b) - 0.01 * width) {
            c = 0.5 * (a + b);
        }
        let gc = g(c);
        if !gc.is_finite() {
            return None;
        }
        if gc == 0.0 {
            return Some(c);
        }
        if (gc > 0.0) == (gb > 0.0) {
            b = c;
            gb = gc;
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            ga = gc;
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        }
    }
    // The end where g has the sign after the crossing: the event has happened there.
    Some(b)
}
