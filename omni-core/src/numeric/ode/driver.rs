//! The step loop: omni drives the crate's methods one step at a time and does the rest itself
//! (output, events, invariants, projection, checks), so every method gets the same behaviour.

use std::cell::{Cell, RefCell};

use differential_equations::error::Error as CrateError;
use differential_equations::interpolate::Interpolation;
use differential_equations::methods::{DiagonallyImplicitRungeKutta, ExplicitRungeKutta};
use differential_equations::ode::{OrdinaryNumericalMethod, ODE};
use differential_equations::status::Status;
use differential_equations::traits::State;

use super::event::locate;
use super::invariants::{relative_drift, Monitor};
use super::{
    Drift, EventHit, Failure, FailureKind, Method, OdeError, OdeSystem, Output, Problem, Solution,
};

/// A state buffer the crate can work on: fixed arrays for the common small dimensions (the
/// crate clones states per stage, and a heap vector there costs 3× the whole run on eq. (3)),
/// a vector beyond.
pub(crate) trait Buf: State<f64> + AsRef<[f64]> + AsMut<[f64]> {
    fn from_slice(s: &[f64]) -> Self;
}

impl<const N: usize> Buf for [f64; N] {
    fn from_slice(s: &[f64]) -> Self {
        let mut a = [0.0; N];
        a.copy_from_slice(s);
        a
    }
}

impl Buf for Vec<f64> {
    fn from_slice(s: &[f64]) -> Self {
        s.to_vec()
    }
}

/// The system seen through the crate's `&self` interface; counts evaluations and keeps the
/// first non-finite value it returned.
struct Bridge<S> {
    system: RefCell<S>,
    evaluations: Cell<usize>,
    bad: Cell<Option<(f64, usize, f64)>>,
}

impl<S: OdeSystem, Y: Buf> ODE<f64, Y> for Bridge<S> {
    fn diff(&self, t: f64, y: &Y, dy: &mut Y) {
        self.system.borrow_mut().rhs(t, y.as_ref(), dy.as_mut());
        self.evaluations.set(self.evaluations.get() + 1);
        if self.bad.get().is_none() {
            if let Some((i, v)) = dy.as_ref().iter().enumerate().find(|(_, v)| !v.is_finite()) {
                self.bad.set(Some((t, i, *v)));
            }
        }
    }
}

/// Dispatches on the dimension (fixed arrays up to 12) and the method.
pub(crate) fn solve<S: OdeSystem>(p: Problem<'_, S>) -> Result<Solution, OdeError> {
    macro_rules! dims {
        ($($n:literal)*) => {
            match p.system.dim() {
                $($n => with_method::<[f64; $n], S>(p),)*
                _ => with_method::<Vec<f64>, S>(p),
            }
        };
    }
    dims!(1 2 3 4 5 6 7 8 9 10 11 12)
}

fn with_method<Y: Buf, S: OdeSystem>(p: Problem<'_, S>) -> Result<Solution, OdeError> {
    let o = &p.options;
    let (rtol, atol) = (o.rtol, o.atol);
    let h0 = o.initial_step.unwrap_or(0.0);
    let h_max = o.max_step.unwrap_or(f64::INFINITY);
    match o.method {
        Method::Verner98 => {
            let m = ExplicitRungeKutta::rkv988e()
                .rtol(rtol)
                .atol(atol)
                .h0(h0)
                .h_max(h_max)
                .max_steps(usize::MAX);
            run::<Y, S, _>(m, p)
        }
        Method::Dop853 => {
            let m = ExplicitRungeKutta::dop853()
                .rtol(rtol)
                .atol(atol)
                .h0(h0)
                .h_max(h_max)
                .max_steps(usize::MAX);
            run::<Y, S, _>(m, p)
        }
        Method::Kvaerno745 => {
            let m = DiagonallyImplicitRungeKutta::kvaerno745()
                .rtol(rtol)
                .atol(atol)
                .h0(h0)
                .h_max(h_max)
                .max_steps(usize::MAX);
            run::<Y, S, _>(m, p)
        }
    }
}

/// What the loop keeps besides the method's own state.
struct Run<'p, 'a> {
    sol: Solution,
    monitor: Option<Monitor>,
    invariants: Option<&'p mut (dyn super::Invariants + 'a)>,
}

impl Run<'_, '_> {
    fn fail(mut self, kind: FailureKind, t: f64, y: &[f64]) -> OdeError {
        self.sol.final_time = t;
        self.sol.final_state = y.to_vec();
        self.finish_drift();
        OdeError::Failed(Box::new(Failure {
            kind,
            t,
            partial: self.sol,
        }))
    }

    fn finish_drift(&mut self) {
        if let Some(m) = &self.monitor {
            self.sol.invariants = (0..m.initial.len())
                .map(|j| Drift {
                    initial: m.initial[j],
                    final_value: m.last[j],
                    max_relative_drift: m.max_drift[j],
                    final_relative_drift: relative_drift(m.last[j], m.initial[j]),
                })
                .collect();
        }
    }

    fn push(&mut self, t: f64, y: &[f64]) {
        self.sol.times.push(t);
        self.sol.states.extend_from_slice(y);
    }
}

fn crate_failure(e: &CrateError<f64, impl State<f64>>, h: f64) -> FailureKind {
    match e {
        CrateError::Stiffness { .. } => FailureKind::Stiff,
        CrateError::LinearAlgebra { .. } => FailureKind::LinearAlgebra,
        // The crate's own limit is off (usize::MAX); anything else is a step it could not take.
        _ => FailureKind::StepSizeCollapse { h },
    }
}

/// Why the loop stops early: the failure, and the time and state it reports.
struct Stop {
    kind: FailureKind,
    t: f64,
    y: Vec<f64>,
}

impl Stop {
    fn new(kind: FailureKind, t: f64, y: &[f64]) -> Self {
        Stop {
            kind,
            t,
            y: y.to_vec(),
        }
    }
}

/// The step loop's settings, fixed for the run.
struct Loop<'t> {
    t1: f64,
    /// The output times (`Output::Times`), else empty.
    times: &'t [f64],
    /// Whether output times are interpolated (else stepped onto).
    interpolating: bool,
    /// Two f64 times closer than this are the same time (relative to the times and the span).
    span: f64,
    /// Events are located to this in t.
    event_tolerance: f64,
    max_steps: usize,
    project: bool,
    /// Whether every step is a sample (`Output::Steps`).
    steps: bool,
}

impl<'t> Loop<'t> {
    fn new(options: &'t super::Options, t0: f64, t1: f64) -> Self {
        let times: &[f64] = match &options.output {
            Output::Times(ts) => ts,
            _ => &[],
        };
        let span = (t1 - t0).abs();
        Loop {
            t1,
            times,
            interpolating: options.dense && matches!(options.output, Output::Times(_)),
            span,
            // Relative to the span when it is below 1.
            event_tolerance: options.event_tolerance * span.min(1.0),
            max_steps: options.max_steps,
            project: options.project,
            steps: matches!(options.output, Output::Steps),
        }
    }

    /// Whether a and b are the same time: relative to the times and to the span of the run, so
    /// that a run over [0, 10⁻²⁰] is not "already at its end".
    fn same(&self, a: f64, b: f64) -> bool {
        (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs()).max(self.span)
    }
}

/// The first non-finite value the system returned, as a failure at (t, y).
fn bad_rhs<S>(bridge: &Bridge<S>, t: f64, y: &[f64]) -> Result<(), Stop> {
    match bridge.bad.get() {
        Some((te, index, value)) => Err(Stop::new(
            FailureKind::NonFiniteRhs {
                t: te,
                index,
                value,
            },
            t,
            y,
        )),
        None => Ok(()),
    }
}

fn run<Y, S, M>(mut method: M, p: Problem<'_, S>) -> Result<Solution, OdeError>
where
    Y: Buf,
    S: OdeSystem,
    M: OrdinaryNumericalMethod<f64, Y> + Interpolation<f64, Y>,
{
    let Problem {
        system,
        t0,
        t1,
        y0,
        options,
        mut events,
        invariants,
    } = p;
    let bridge = Bridge {
        system: RefCell::new(system),
        evaluations: Cell::new(0),
        bad: Cell::new(None),
    };
    let mut run = Run {
        sol: Solution {
            dim: y0.len(),
            ..Solution::default()
        },
        monitor: None,
        invariants,
    };
    if let Some(inv) = run.invariants.as_deref_mut() {
        match Monitor::new(inv, t0, &y0) {
            Some(m) => run.monitor = Some(m),
            None => return Err(run.fail(FailureKind::ProjectionFailed, t0, &y0)),
        }
    }
    if method.init(&bridge, t0, t1, &Y::from_slice(&y0)).is_err() {
        return Err(OdeError::InvalidOption {
            option: "initial_step",
            reason: "the method refused the initial step or the interval",
        });
    }
    if let Err(stop) = bad_rhs(&bridge, t0, &y0) {
        run.sol.rhs_evaluations = bridge.evaluations.get();
        return Err(run.fail(stop.kind, stop.t, &stop.y));
    }
    method.set_status(Status::Solving);
    let g_prev = match initial_events(&mut events, t0, &y0) {
        Ok(g) => g,
        Err(stop) => return Err(run.fail(stop.kind, stop.t, &stop.y)),
    };
    let lp = Loop::new(&options, t0, t1);
    let mut next_time = initial_output(&mut run.sol, &options.output, t0, &y0);
    let mut state = Stepping {
        events: &mut events,
        g_prev,
        hits: Vec::new(),
        y: y0.clone(),
    };
    let result = loop {
        match state.step(&lp, &mut method, &bridge, &mut run, &mut next_time) {
            Ok(Some(true)) => break Ok(()),
            Ok(_) => continue,
            Err(stop) => break Err(stop),
        }
    };
    run.sol.rhs_evaluations = bridge.evaluations.get();
    match result {
        Err(stop) => Err(run.fail(stop.kind, stop.t, &stop.y)),
        Ok(()) if run.sol.terminated_by_event => {
            run.finish_drift();
            Ok(run.sol)
        }
        Ok(()) => {
            run.sol.final_time = method.t();
            run.sol.final_state = state.y;
            run.finish_drift();
            Ok(run.sol)
        }
    }
}

/// Every event's g at the start, each finite.
fn initial_events(events: &mut [super::Event<'_>], t0: f64, y0: &[f64]) -> Result<Vec<f64>, Stop> {
    let mut g_prev: Vec<f64> = Vec::with_capacity(events.len());
    for (i, e) in events.iter_mut().enumerate() {
        let g = (e.g)(t0, y0);
        if !g.is_finite() {
            return Err(Stop::new(
                FailureKind::NonFiniteEvent { event: i, t: t0 },
                t0,
                y0,
            ));
        }
        g_prev.push(g);
    }
    Ok(g_prev)
}

/// The samples at t0 (every step, or the output times at or before t0): the index of the
/// next output time.
fn initial_output(sol: &mut Solution, output: &Output, t0: f64, y0: &[f64]) -> usize {
    let mut next_time = 0;
    match output {
        Output::Steps => {
            sol.times.push(t0);
            sol.states.extend_from_slice(y0);
        }
        Output::Times(times) => {
            while next_time < times.len() && times[next_time] <= t0 {
                sol.times.push(times[next_time]);
                sol.states.extend_from_slice(y0);
                next_time += 1;
            }
        }
        Output::Final => {}
    }
    next_time
}

/// What changes from step to step besides the method: the events' last values, the hits of
/// the current step, the accepted state.
struct Stepping<'e, 'a> {
    events: &'e mut Vec<super::Event<'a>>,
    g_prev: Vec<f64>,
    hits: Vec<(f64, usize)>,
    y: Vec<f64>,
}

impl Stepping<'_, '_> {
    /// One attempt at a step: `Some(true)` when the run is over (t1 reached, or a terminal
    /// event, whose time and state are then the solution's final ones), `Some(false)` after an
    /// accepted step, `None` after a rejected one.
    fn step<Y, S, M>(
        &mut self,
        lp: &Loop<'_>,
        method: &mut M,
        bridge: &Bridge<S>,
        run: &mut Run<'_, '_>,
        next_time: &mut usize,
    ) -> Result<Option<bool>, Stop>
    where
        Y: Buf,
        S: OdeSystem,
        M: OrdinaryNumericalMethod<f64, Y> + Interpolation<f64, Y>,
    {
        let t = method.t();
        if lp.same(t, lp.t1) {
            return Ok(Some(true));
        }
        if !advance(lp, method, bridge, run, *next_time)? {
            return Ok(None);
        }
        run.sol.steps += 1;
        let (ta, tb) = (method.t_prev(), method.t());
        self.y.copy_from_slice(method.y().as_ref());
        if let Some(index) = self.y.iter().position(|v| !v.is_finite()) {
            let kind = FailureKind::NonFiniteRhs {
                t: tb,
                index,
                value: self.y[index],
            };
            return Err(Stop::new(kind, ta, method.y_prev().as_ref()));
        }
        self.locate_events(lp, method, ta, tb)?;
        let (end, terminal_state) = self.record_hits(lp, method, run, ta, tb);
        output_to(
            lp,
            method,
            run,
            next_time,
            (ta, tb),
            end,
            terminal_state.as_deref(),
            &self.y,
        );
        if let Some(y) = terminal_state {
            run.sol.terminated_by_event = true;
            if let (Some(inv), Some(m)) = (run.invariants.as_deref_mut(), run.monitor.as_mut()) {
                if !m.record(inv, end, &y) {
                    return Err(Stop::new(FailureKind::ProjectionFailed, end, &y));
                }
            }
            run.sol.final_time = end;
            run.sol.final_state = y;
            return Ok(Some(true));
        }
        self.invariants(lp, method, bridge, run, tb)?;
        Ok(Some(false))
    }

    /// The events that change sign on the step [ta, tb], located on the method's interpolant,
    /// in time order (then by index).
    fn locate_events<Y: Buf, M: Interpolation<f64, Y>>(
        &mut self,
        lp: &Loop<'_>,
        method: &mut M,
        ta: f64,
        tb: f64,
    ) -> Result<(), Stop> {
        self.hits.clear();
        for (i, e) in self.events.iter_mut().enumerate() {
            let g = (e.g)(tb, &self.y);
            let not_finite =
                || Stop::new(FailureKind::NonFiniteEvent { event: i, t: tb }, tb, &self.y);
            if !g.is_finite() {
                return Err(not_finite());
            }
            if e.crosses(self.g_prev[i], g) {
                let mut finite = true;
                let root = locate(
                    ta,
                    tb,
                    self.g_prev[i],
                    g,
                    lp.event_tolerance,
                    |tc| match method.interpolate(tc) {
                        Ok(y) => (e.g)(tc, y.as_ref()),
                        Err(_) => {
                            finite = false;
                            f64::NAN
                        }
                    },
                );
                match root {
                    Some(tr) if finite => self.hits.push((tr, i)),
                    _ => return Err(not_finite()),
                }
            }
            self.g_prev[i] = g;
        }
        self.hits
            .sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        Ok(())
    }

    /// Records the step's hits up to the first terminal one: the end of the step (that event's
    /// time, else tb) and the terminal event's state.
    fn record_hits<Y: Buf, M: Interpolation<f64, Y>>(
        &self,
        lp: &Loop<'_>,
        method: &mut M,
        run: &mut Run<'_, '_>,
        ta: f64,
        tb: f64,
    ) -> (f64, Option<Vec<f64>>) {
        for &(tr, i) in &self.hits {
            let y = if lp.same(tr, tb) {
                self.y.clone()
            } else {
                method
                    .interpolate(tr.clamp(ta, tb))
                    .map(|y| y.as_ref().to_vec())
                    .unwrap_or_else(|_| self.y.clone())
            };
            let terminal = self.events[i].terminal;
            run.sol.events.push(EventHit {
                event: i,
                t: tr,
                y: y.clone(),
            });
            if terminal {
                return (tr, Some(y));
            }
        }
        (tb, None)
    }

    /// Invariants after an accepted step at tb: the projection (then the method restarted
    /// from the projected state, keeping its step size) and the drift.
    fn invariants<Y, S, M>(
        &mut self,
        lp: &Loop<'_>,
        method: &mut M,
        bridge: &Bridge<S>,
        run: &mut Run<'_, '_>,
        tb: f64,
    ) -> Result<(), Stop>
    where
        Y: Buf,
        S: OdeSystem,
        M: OrdinaryNumericalMethod<f64, Y> + Interpolation<f64, Y>,
    {
        let (Some(inv), Some(m)) = (run.invariants.as_deref_mut(), run.monitor.as_mut()) else {
            return Ok(());
        };
        let failed = |y: &[f64]| Stop::new(FailureKind::ProjectionFailed, tb, y);
        if lp.project {
            if !m.project(inv, tb, &mut self.y) {
                return Err(failed(&self.y));
            }
            if !lp.same(tb, lp.t1) {
                let hn = method.h();
                if method
                    .init(bridge, tb, lp.t1, &Y::from_slice(&self.y))
                    .is_err()
                {
                    return Err(Stop::new(
                        FailureKind::StepSizeCollapse { h: hn },
                        tb,
                        &self.y,
                    ));
                }
                method.set_h(hn);
                method.set_status(Status::Solving);
                for (i, e) in self.events.iter_mut().enumerate() {
                    self.g_prev[i] = (e.g)(tb, &self.y);
                }
                bad_rhs(bridge, tb, &self.y)?;
            }
            if lp.steps {
                let n = run.sol.states.len();
                run.sol.states[n - self.y.len()..].copy_from_slice(&self.y);
            }
        }
        if !m.record(inv, tb, &self.y) {
            return Err(failed(&self.y));
        }
        Ok(())
    }
}

/// Tries one step from the method's t: the step clipped onto t1 (or onto the next output
/// time, when not interpolating). `true` when it was accepted, `false` when rejected; a step
/// that fails, returns a non-finite value or can no longer change t stops the run.
fn advance<Y, S, M>(
    lp: &Loop<'_>,
    method: &mut M,
    bridge: &Bridge<S>,
    run: &mut Run<'_, '_>,
    next_time: usize,
) -> Result<bool, Stop>
where
    Y: Buf,
    S: OdeSystem,
    M: OrdinaryNumericalMethod<f64, Y> + Interpolation<f64, Y>,
{
    let t = method.t();
    let here = |method: &M, kind| Stop::new(kind, method.t(), method.y().as_ref());
    if run.sol.steps >= lp.max_steps {
        let kind = FailureKind::TooManySteps {
            max_steps: lp.max_steps,
        };
        return Err(Stop::new(kind, t, method.y().as_ref()));
    }
    let mut target = lp.t1;
    if !lp.interpolating && next_time < lp.times.len() && lp.times[next_time] < lp.t1 {
        target = lp.times[next_time];
    }
    if t + method.h() > target && !lp.same(t, target) {
        method.set_h(target - t);
    }
    let h = method.h();
    let stepped = method.step(bridge);
    bad_rhs(bridge, method.t(), method.y().as_ref())?;
    if let Err(e) = stepped {
        return Err(here(method, crate_failure(&e, h)));
    }
    if let Status::RejectedStep = method.status() {
        run.sol.rejected_steps += 1;
        let h = method.h();
        // A step that no longer changes t: the arithmetic cannot resolve the motion here.
        if h.abs() <= 2.0 * f64::EPSILON * t.abs().max(f64::MIN_POSITIVE) || h.is_nan() {
            return Err(Stop::new(
                FailureKind::StepSizeCollapse { h },
                t,
                method.y().as_ref(),
            ));
        }
        return Ok(false);
    }
    Ok(true)
}

/// The samples of an accepted step [ta, tb] up to `end`: the step's end state (or the
/// terminal event's), or every output time reached, on the interpolant inside the step.
#[allow(clippy::too_many_arguments)]
fn output_to<Y: Buf, M: Interpolation<f64, Y>>(
    lp: &Loop<'_>,
    method: &mut M,
    run: &mut Run<'_, '_>,
    next_time: &mut usize,
    (ta, tb): (f64, f64),
    end: f64,
    terminal_state: Option<&[f64]>,
    y: &[f64],
) {
    if lp.steps {
        run.sol.times.push(end);
        run.sol
            .states
            .extend_from_slice(terminal_state.unwrap_or(y));
        return;
    }
    let times = lp.times;
    while *next_time < times.len() && (times[*next_time] <= end || lp.same(times[*next_time], end))
    {
        let tn = times[*next_time];
        // Stepping onto the times, a time strictly inside the step can only be one before a
        // terminal event, and events run on interpolating methods only.
        if lp.same(tn, tb) {
            run.push(tn, y);
        } else {
            match method.interpolate(tn.clamp(ta, tb)) {
                Ok(v) => run.push(tn, v.as_ref()),
                Err(_) => run.push(tn, y),
            }
        }
        *next_time += 1;
    }
}
