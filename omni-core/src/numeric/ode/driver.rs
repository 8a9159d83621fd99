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
    let dim = y0.len();
    let bridge = Bridge {
        system: RefCell::new(system),
        evaluations: Cell::new(0),
        bad: Cell::new(None),
    };
    let mut run = Run {
        sol: Solution {
            dim,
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
    let ybuf = Y::from_slice(&y0);
    if method.init(&bridge, t0, t1, &ybuf).is_err() {
        return Err(OdeError::InvalidOption {
            option: "initial_step",
            reason: "the method refused the initial step or the interval",
        });
    }
    let stats = |run: &mut Run, _: &M| run.sol.rhs_evaluations = bridge.evaluations.get();
    if let Some((t, index, value)) = bridge.bad.get() {
        stats(&mut run, &method);
        return Err(run.fail(FailureKind::NonFiniteRhs { t, index, value }, t0, &y0));
    }
    method.set_status(Status::Solving);

    let mut g_prev: Vec<f64> = Vec::with_capacity(events.len());
    for (i, e) in events.iter_mut().enumerate() {
        let g = (e.g)(t0, &y0);
        if !g.is_finite() {
            return Err(run.fail(FailureKind::NonFiniteEvent { event: i, t: t0 }, t0, &y0));
        }
        g_prev.push(g);
    }
    let times: &[f64] = match &options.output {
        Output::Times(ts) => ts,
        _ => &[],
    };
    let mut next_time = 0;
    match options.output {
        Output::Steps => run.push(t0, &y0),
        Output::Times(_) => {
            while next_time < times.len() && times[next_time] <= t0 {
                run.push(times[next_time], &y0);
                next_time += 1;
            }
        }
        Output::Final => {}
    }
    let interpolating = options.dense && matches!(options.output, Output::Times(_));
    // Two f64 times closer than this are the same time: relative to the times and to the span
    // of the run, so that a run over [0, 10⁻²⁰] is not "already at its end".
    let span = (t1 - t0).abs();
    let same =
        |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs()).max(span);
    // Events are located to `event_tolerance` in t, relative to the span when it is below 1.
    let event_tolerance = options.event_tolerance * span.min(1.0);
    let mut ybuf_work = y0.clone();
    let mut hits: Vec<(f64, usize)> = Vec::new();

    loop {
        let t = method.t();
        if same(t, t1) {
            break;
        }
        if run.sol.steps >= options.max_steps {
            stats(&mut run, &method);
            let y = method.y().as_ref().to_vec();
            return Err(run.fail(
                FailureKind::TooManySteps {
                    max_steps: options.max_steps,
                },
                t,
                &y,
            ));
        }
        // Clip the step onto t1, or onto the next output time when not interpolating.
        let mut target = t1;
        if !interpolating && next_time < times.len() && times[next_time] < t1 {
            target = times[next_time];
        }
        if t + method.h() > target && !same(t, target) {
            method.set_h(target - t);
        }
        let h = method.h();
        let stepped = method.step(&bridge);
        if let Some((te, index, value)) = bridge.bad.get() {
            stats(&mut run, &method);
            let y = method.y().as_ref().to_vec();
            return Err(run.fail(
                FailureKind::NonFiniteRhs {
                    t: te,
                    index,
                    value,
                },
                method.t(),
                &y,
            ));
        }
        if let Err(e) = stepped {
            stats(&mut run, &method);
            let kind = crate_failure(&e, h);
            let y = method.y().as_ref().to_vec();
            return Err(run.fail(kind, method.t(), &y));
        }
        if let Status::RejectedStep = method.status() {
            run.sol.rejected_steps += 1;
            let h = method.h();
            // A step that no longer changes t: the arithmetic cannot resolve the motion here.
            if h.abs() <= 2.0 * f64::EPSILON * t.abs().max(f64::MIN_POSITIVE) || h.is_nan() {
                stats(&mut run, &method);
                let y = method.y().as_ref().to_vec();
                return Err(run.fail(FailureKind::StepSizeCollapse { h }, t, &y));
            }
            continue;
        }
        run.sol.steps += 1;
        let (ta, tb) = (method.t_prev(), method.t());
        ybuf_work.copy_from_slice(method.y().as_ref());
        if let Some(index) = ybuf_work.iter().position(|v| !v.is_finite()) {
            stats(&mut run, &method);
            let value = ybuf_work[index];
            let y = method.y_prev().as_ref().to_vec();
            return Err(run.fail(
                FailureKind::NonFiniteRhs {
                    t: tb,
                    index,
                    value,
                },
                ta,
                &y,
            ));
        }

        // Events on this step, in time order; the first terminal one ends the run.
        hits.clear();
        for (i, e) in events.iter_mut().enumerate() {
            let g = (e.g)(tb, &ybuf_work);
            if !g.is_finite() {
                stats(&mut run, &method);
                return Err(run.fail(
                    FailureKind::NonFiniteEvent { event: i, t: tb },
                    tb,
                    &ybuf_work,
                ));
            }
            if e.crosses(g_prev[i], g) {
                let mut finite = true;
                let root = locate(ta, tb, g_prev[i], g, event_tolerance, |tc| {
                    match method.interpolate(tc) {
                        Ok(y) => (e.g)(tc, y.as_ref()),
                        Err(_) => {
                            finite = false;
                            f64::NAN
                        }
                    }
                });
                match root {
                    Some(tr) if finite => hits.push((tr, i)),
                    _ => {
                        stats(&mut run, &method);
                        return Err(run.fail(
                            FailureKind::NonFiniteEvent { event: i, t: tb },
                            tb,
                            &ybuf_work,
                        ));
                    }
                }
            }
            g_prev[i] = g;
        }
        hits.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut end = tb;
        let mut terminal_state: Option<Vec<f64>> = None;
        for &(tr, i) in &hits {
            let y = if same(tr, tb) {
                ybuf_work.clone()
            } else {
                method
                    .interpolate(tr.clamp(ta, tb))
                    .map(|y| y.as_ref().to_vec())
                    .unwrap_or_else(|_| ybuf_work.clone())
            };
            let terminal = events[i].terminal;
            run.sol.events.push(EventHit {
                event: i,
                t: tr,
                y: y.clone(),
            });
            if terminal {
                end = tr;
                terminal_state = Some(y);
                break;
            }
        }

        // Output up to `end`.
        match options.output {
            Output::Steps => {
                let y = terminal_state.as_deref().unwrap_or(&ybuf_work);
                run.sol.times.push(end);
                run.sol.states.extend_from_slice(y);
            }
            Output::Times(_) => {
                while next_time < times.len()
                    && (times[next_time] <= end || same(times[next_time], end))
                {
                    let tn = times[next_time];
                    // Stepping onto the times, a time strictly inside the step can only be one
                    // before a terminal event, and events run on interpolating methods only.
                    if same(tn, tb) {
                        run.push(tn, &ybuf_work);
                    } else {
                        match method.interpolate(tn.clamp(ta, tb)) {
                            Ok(y) => run.push(tn, y.as_ref()),
                            Err(_) => run.push(tn, &ybuf_work),
                        }
                    }
                    next_time += 1;
                }
            }
            Output::Final => {}
        }
        if let Some(y) = terminal_state {
            run.sol.terminated_by_event = true;
            if let (Some(inv), Some(m)) = (run.invariants.as_deref_mut(), run.monitor.as_mut()) {
                if !m.record(inv, end, &y) {
                    stats(&mut run, &method);
                    return Err(run.fail(FailureKind::ProjectionFailed, end, &y));
                }
            }
            stats(&mut run, &method);
            run.sol.final_time = end;
            run.sol.final_state = y;
            run.finish_drift();
            return Ok(run.sol);
        }

        // Invariants: projection (then restart the method from the projected state, keeping
        // its step size), and the drift.
        if let (Some(inv), Some(m)) = (run.invariants.as_deref_mut(), run.monitor.as_mut()) {
            if options.project && !same(tb, t1) {
                if !m.project(inv, tb, &mut ybuf_work) {
                    stats(&mut run, &method);
                    return Err(run.fail(FailureKind::ProjectionFailed, tb, &ybuf_work));
                }
                let hn = method.h();
                let yb = Y::from_slice(&ybuf_work);
                if method.init(&bridge, tb, t1, &yb).is_err() {
                    stats(&mut run, &method);
                    return Err(run.fail(FailureKind::StepSizeCollapse { h: hn }, tb, &ybuf_work));
                }
                method.set_h(hn);
                method.set_status(Status::Solving);
                for (i, e) in events.iter_mut().enumerate() {
                    g_prev[i] = (e.g)(tb, &ybuf_work);
                }
                if let Some((te, index, value)) = bridge.bad.get() {
                    stats(&mut run, &method);
                    return Err(run.fail(
                        FailureKind::NonFiniteRhs {
                            t: te,
                            index,
                            value,
                        },
                        tb,
                        &ybuf_work,
                    ));
                }
                if matches!(options.output, Output::Steps) {
                    let n = run.sol.states.len();
                    run.sol.states[n - dim..].copy_from_slice(&ybuf_work);
                }
            } else if options.project && same(tb, t1) {
                if !m.project(inv, tb, &mut ybuf_work) {
                    stats(&mut run, &method);
                    return Err(run.fail(FailureKind::ProjectionFailed, tb, &ybuf_work));
                }
                if matches!(options.output, Output::Steps) {
                    let n = run.sol.states.len();
                    run.sol.states[n - dim..].copy_from_slice(&ybuf_work);
                }
            }
            if !m.record(inv, tb, &ybuf_work) {
                stats(&mut run, &method);
                return Err(run.fail(FailureKind::ProjectionFailed, tb, &ybuf_work));
            }
        }
    }
    stats(&mut run, &method);
    run.sol.final_time = method.t();
    run.sol.final_state = ybuf_work;
    run.finish_drift();
    Ok(run.sol)
}
