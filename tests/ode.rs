//! Trajectories of the derived equations: eq. (3) through the generated code, conservation,
//! dense output and events against tight-tolerance runs, the stiff friction case, failures.

use omni::core::algebra::{RatFunc, Role, SymbolId, SymbolKind, Var};
use omni::core::numeric::ode::{
    Direction, Event, FailureKind, FnSystem, Invariants, Method, OdeError, OdeSystem, Options,
    Output, Problem, Solution,
};
use omni::models::{OmniVehicle, OmniVehicleFriction};
use omni::NonholonomicModel;

/// The paper's §1 vehicle at the parameters of eq. (3) (M = R = 1).
pub fn eq3_model() -> OmniVehicle {
    OmniVehicle {
        lambda: 0.1,
        big_lambda: 1.2,
        rho: 0.5,
        sigma: 0.8,
        mass: 1.0,
        radius: 1.0,
    }
}

/// ν(0) of the eq. (3) runs, on q(0) = 0.
pub const NU0: [f64; 3] = [0.3, -0.4, 0.5];

/// A model's generated code as a system on y = (q, ν): q̇ = V(q)ν, ν̇ = A⁻¹F.
pub struct Generated<M>(pub M);

impl<M: NonholonomicModel> OdeSystem for Generated<M> {
    fn dim(&self) -> usize {
        M::COORDINATES + M::PSEUDOVELOCITIES
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        let n = M::COORDINATES;
        let q = M::config(&y[..n]);
        let nu = M::velocity(&y[n..]);
        let qd = self.0.kinematics(&q, &nu);
        let nd = self.0.acceleration(&q, &nu);
        for i in 0..n {
            dy[i] = qd[i];
        }
        for a in 0..M::PSEUDOVELOCITIES {
            dy[n + a] = nd[a];
        }
    }
}

/// The exact first integrals of a model (the energy and every proved integral), evaluated in
/// f64 from the exact rational functions, gradients by exact differentiation.
pub struct ExactIntegrals {
    exprs: Vec<RatFunc>,
    /// gradients[j][i] = ∂I_j/∂y_i, y = (q, ν).
    gradients: Vec<Vec<RatFunc>>,
    spec: omni::core::mechanics::ModelSpec,
    params: Vec<f64>,
}

impl ExactIntegrals {
    pub fn new<M: NonholonomicModel>(model: &M) -> Self {
        let eq = M::equations();
        let spec = eq.spec().clone();
        // The proved integrals include the energy.
        let exprs: Vec<RatFunc> = eq
            .first_integrals()
            .iter()
            .map(|f| f.expr.clone())
            .collect();
        let symbols: Vec<SymbolId> = spec
            .coordinates
            .iter()
            .chain(&spec.pseudovelocities)
            .copied()
            .collect();
        let gradients = exprs
            .iter()
            .map(|e| symbols.iter().map(|&s| e.diff_symbol(s)).collect())
            .collect();
        ExactIntegrals {
            exprs,
            gradients,
            spec,
            params: model.parameter_values().as_ref().to_vec(),
        }
    }

    fn value(&self, e: &RatFunc, y: &[f64]) -> f64 {
        let n = self.spec.coordinates.len();
        let at = |v: Var| -> f64 {
            match self.spec.symbols.get_var(v).kind {
                SymbolKind::Parameter => {
                    let k = self
                        .spec
                        .parameters
                        .iter()
                        .position(|p| Some(p.symbol) == v.symbol())
                        .expect("a parameter");
                    self.params[k]
                }
                SymbolKind::Coordinate => {
                    let i = self
                        .spec
                        .coordinates
                        .iter()
                        .position(|&c| Some(c) == v.symbol())
                        .expect("a coordinate");
                    match v.role() {
                        Role::Sin => y[i].sin(),
                        Role::Cos => y[i].cos(),
                        _ => y[i],
                    }
                }
                SymbolKind::Pseudovelocity => {
                    let a = self
                        .spec
                        .pseudovelocities
                        .iter()
                        .position(|&c| Some(c) == v.symbol())
                        .expect("a pseudovelocity");
                    y[n + a]
                }
                k => panic!("{k:?} in a first integral"),
            }
        };
        e.eval_f64(&at)
    }
}

impl Invariants for ExactIntegrals {
    fn count(&self) -> usize {
        self.exprs.len()
    }
    fn values(&mut self, _t: f64, y: &[f64], values: &mut [f64]) {
        for (v, e) in values.iter_mut().zip(&self.exprs) {
            *v = self.value(e, y);
        }
    }
    fn gradients(&mut self, _t: f64, y: &[f64], gradients: &mut [f64]) {
        let dim = y.len();
        for (j, row) in self.gradients.iter().enumerate() {
            for (i, e) in row.iter().enumerate() {
                gradients[j * dim + i] = self.value(e, y);
            }
        }
    }
}

/// Eq. (3) written out by hand, on ν alone: A ν̇ = Λ⁻¹(ν₂ν₃, −ν₁ν₃, 0).
pub fn eq3_closed_form() -> impl OdeSystem {
    let (l2, bl, rho, sigma): (f64, f64, f64, f64) = (0.01, 1.2, 0.5, 0.8);
    let a = [
        [1.0 + l2, 0.0, -rho * l2],
        [0.0, 1.0 + 2.0 * l2, 0.0],
        [-rho * l2, 0.0, 1.0 + (2.0 * sigma * sigma + rho * rho) * l2],
    ];
    let det = a[0][0] * a[2][2] - a[0][2] * a[2][0];
    FnSystem::new(3, move |_t, y: &[f64], dy: &mut [f64]| {
        let (g1, g2) = (y[1] * y[2] / bl, -y[0] * y[2] / bl);
        dy[0] = a[2][2] / det * g1;
        dy[1] = g2 / a[1][1];
        dy[2] = -a[2][0] / det * g1;
    })
}

fn y0() -> Vec<f64> {
    let mut y = vec![0.0; 6];
    y.extend_from_slice(&NU0);
    y
}

fn eq3_run(options: Options, invariants: Option<&mut ExactIntegrals>) -> Solution {
    let p = Problem::new(Generated(eq3_model()), 0.0, 1000.0, &y0()).options(options);
    match invariants {
        Some(inv) => p.invariants(inv).solve(),
        None => p.solve(),
    }
    .expect("eq. (3) integrates")
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn exact_integrals_agree_with_the_closed_form() {
    // The model has the energy and one linear integral; at y0 they are ½νᵀAν and (Aν)₃ of
    // eq. (3) (up to the integral's normalization, compared through the ratio at two states).
    let mut inv = ExactIntegrals::new(&eq3_model());
    assert_eq!(inv.count(), 2, "energy and the linear integral");
    assert_eq!(
        &OmniVehicle::equations().first_integrals()[0].expr,
        OmniVehicle::equations().energy()
    );
    let mut v = [0.0; 2];
    inv.values(0.0, &y0(), &mut v);
    let a = eq3_model().mass_matrix(&OmniVehicle::config(&[0.0; 6]));
    let e: f64 = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| 0.5 * a[(i, j)] * NU0[i] * NU0[j])
        .sum();
    assert!((v[0] - e).abs() < 1e-15, "energy {} vs ½νᵀAν {e}", v[0]);
    // The exact gradient against central differences.
    let mut g = [0.0; 18];
    inv.gradients(0.0, &y0(), &mut g);
    for i in 0..9 {
        let h = 1e-6;
        let (mut yp, mut ym) = (y0(), y0());
        yp[i] += h;
        ym[i] -= h;
        let (mut vp, mut vm) = ([0.0; 2], [0.0; 2]);
        inv.values(0.0, &yp, &mut vp);
        inv.values(0.0, &ym, &mut vm);
        for j in 0..2 {
            let fd = (vp[j] - vm[j]) / (2.0 * h);
            assert!(
                (fd - g[j * 9 + i]).abs() < 1e-8,
                "∂I{j}/∂y{i}: {fd} vs {}",
                g[j * 9 + i]
            );
        }
    }
}

#[test]
fn eq3_generated_code_agrees_with_the_closed_form() {
    let sol = eq3_run(Options::default(), None);
    let by_hand = Problem::new(eq3_closed_form(), 0.0, 1000.0, &NU0)
        .solve()
        .expect("closed form integrates");
    let d = max_diff(&sol.final_state[6..], &by_hand.final_state);
    assert!(
        d < 1e-8,
        "ν(1000): generated vs closed form differ by {d:e}"
    );
    assert_eq!(sol.final_time, 1000.0);
    assert!(
        sol.steps > 500 && sol.rejected_steps < sol.steps / 10,
        "{} steps",
        sol.steps
    );
    assert_eq!(sol.len(), sol.steps + 1, "initial state and every step");
    assert!(sol.rhs_evaluations >= 16 * sol.steps);
}

#[test]
fn eq3_drift_with_and_without_projection() {
    let mut inv = ExactIntegrals::new(&eq3_model());
    let free = eq3_run(Options::default(), Some(&mut inv));
    let mut inv = ExactIntegrals::new(&eq3_model());
    let projected = eq3_run(
        Options {
            project: true,
            ..Options::default()
        },
        Some(&mut inv),
    );
    let (e0, e1) = (free.invariants[0], projected.invariants[0]);
    let (k0, k1) = (free.invariants[1], projected.invariants[1]);
    eprintln!(
        "energy drift {:.1e} → {:.1e} with projection; linear {:.1e} → {:.1e}; \
         steps {} → {}, rhs {} → {}",
        e0.max_relative_drift,
        e1.max_relative_drift,
        k0.max_relative_drift,
        k1.max_relative_drift,
        free.steps,
        projected.steps,
        free.rhs_evaluations,
        projected.rhs_evaluations
    );
    // A Runge–Kutta method keeps linear integrals to rounding by itself.
    assert!(k0.max_relative_drift < 1e-13, "{k0:?}");
    // Without projection the drift is the method's (rtol 1e-10), and real.
    assert!(e0.max_relative_drift < 1e-8 && e0.max_relative_drift > 1e-13);
    // The target: relative energy drift ≤ 1e-12, which takes the projection.
    assert!(e1.max_relative_drift <= 1e-12, "{e1:?}");
    assert!(k1.max_relative_drift <= 1e-12, "{k1:?}");
    assert!(e1.max_relative_drift * 100.0 < e0.max_relative_drift);
    // The projection moves the state by the drift's order only: the motion is the same.
    assert!(max_diff(&free.final_state, &projected.final_state) < 1e-6);
    assert_eq!(e0.initial, e1.initial);
}

/// Grid times not aligned with anything, and a reference on them from a run at rtol 1e-14
/// that steps onto each time (no interpolation in the reference).
fn grid() -> Vec<f64> {
    (0..700)
        .map(|k| 0.13 + 1.37 * k as f64)
        .filter(|t| *t < 1000.0)
        .collect()
}

fn reference(times: Vec<f64>) -> Solution {
    Problem::new(eq3_closed_form(), 0.0, 1000.0, &NU0)
        .options(Options {
            rtol: 1e-14,
            atol: 1e-16,
            dense: false,
            output: Output::Times(times),
            ..Options::default()
        })
        .solve()
        .expect("reference")
}

#[test]
fn dense_output_matches_a_tight_reference() {
    let times = grid();
    let reference = reference(times.clone());
    let dense = Problem::new(eq3_closed_form(), 0.0, 1000.0, &NU0)
        .options(Options {
            output: Output::Times(times.clone()),
            ..Options::default()
        })
        .solve()
        .expect("dense run");
    assert_eq!(dense.times, times);
    assert_eq!(reference.times, times);
    let err = (0..times.len())
        .map(|i| max_diff(dense.state(i), reference.state(i)))
        .fold(0.0, f64::max);
    // The global error of rtol 1e-10 over [0, 1000] is ~1e-10; the interpolant adds no more.
    assert!(err < 1e-9, "dense output error {err:e}");
    // Interpolation costs no steps: the dense run takes as many as the plain one.
    let plain = Problem::new(eq3_closed_form(), 0.0, 1000.0, &NU0)
        .options(Options {
            output: Output::Final,
            ..Options::default()
        })
        .solve()
        .expect("plain");
    assert_eq!(plain.steps, dense.steps);
    assert_eq!(plain.final_state, dense.final_state);
}

fn nu1_crossings(options: Options, terminal: bool) -> Solution {
    let mut e = Event::new(|_t, y: &[f64]| y[0]);
    if terminal {
        e = e.terminal();
    }
    Problem::new(eq3_closed_form(), 0.0, 1000.0, &NU0)
        .options(options)
        .event(e)
        .solve()
        .expect("events")
}

#[test]
fn events_match_a_tight_reference() {
    let run = nu1_crossings(Options::default(), false);
    let tight = nu1_crossings(
        Options {
            rtol: 1e-14,
            atol: 1e-16,
            ..Options::default()
        },
        false,
    );
    assert!(run.events.len() > 50, "{} crossings", run.events.len());
    assert_eq!(run.events.len(), tight.events.len());
    let err = run
        .events
        .iter()
        .zip(&tight.events)
        .map(|(a, b)| (a.t - b.t).abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-8, "event time error {err:e}");
    // g vanishes on the interpolant, which is of order 8 against the steps' 9: it meets the
    // step ends only to the local error.
    for hit in &run.events {
        assert!(
            hit.y[0].abs() < 1e-10,
            "g = {} at the located time",
            hit.y[0]
        );
    }
    // Alternating directions, and Rising keeps every other one.
    let rising = Problem::new(eq3_closed_form(), 0.0, 1000.0, &NU0)
        .event(Event::new(|_t, y: &[f64]| y[0]).direction(Direction::Rising))
        .solve()
        .expect("rising");
    let expected: Vec<f64> = run
        .events
        .iter()
        .filter(|h| {
            let mut d = [0.0; 3];
            eq3_closed_form().rhs(h.t, &h.y, &mut d);
            d[0] > 0.0
        })
        .map(|h| h.t)
        .collect();
    let got: Vec<f64> = rising.events.iter().map(|h| h.t).collect();
    assert_eq!(got, expected);
}

#[test]
fn a_terminal_event_ends_the_run_at_the_first_zero() {
    let all = nu1_crossings(Options::default(), false);
    let first = nu1_crossings(Options::default(), true);
    assert!(first.terminated_by_event);
    assert_eq!(first.events.len(), 1);
    assert_eq!(first.final_time, all.events[0].t);
    assert_eq!(first.final_state, all.events[0].y);
    assert_eq!(*first.times.last().expect("samples"), first.final_time);
    assert!(first.final_time < 1000.0);
}

#[test]
fn a_poincare_section_of_a_periodic_orbit_is_one_point() {
    // On the level set of the two integrals the reduced motion of eq. (3) is a closed curve:
    // every rising crossing of ν₂ = 0 returns to the same (ν₁, ν₃).
    let sol = Problem::new(eq3_closed_form(), 0.0, 1000.0, &NU0)
        .event(Event::new(|_t, y: &[f64]| y[1]).direction(Direction::Rising))
        .solve()
        .expect("section");
    assert!(sol.events.len() > 20, "{} returns", sol.events.len());
    let p0 = &sol.events[0].y;
    for hit in &sol.events {
        assert!(hit.y[1].abs() < 1e-10);
        assert!(max_diff(&hit.y, p0) < 1e-8, "{:?} vs {p0:?}", hit.y);
    }
    // And the return times are equally spaced: the period.
    let periods: Vec<f64> = sol.events.windows(2).map(|w| w[1].t - w[0].t).collect();
    let spread = periods
        .iter()
        .fold(0.0f64, |m, p| m.max((p - periods[0]).abs()));
    assert!(spread < 1e-8, "periods vary by {spread:e}");
}

fn friction(c: f64) -> OmniVehicleFriction {
    OmniVehicleFriction {
        lambda: 0.1,
        big_lambda: 1.2,
        rho: 0.5,
        sigma: 0.8,
        delta: 0.4,
        c,
        mass: 1.0,
        radius: 1.0,
    }
}

fn friction_run(
    c: f64,
    method: Method,
    t1: f64,
    max_steps: usize,
    rtol: f64,
) -> Result<Solution, OdeError> {
    Problem::new(Generated(friction(c)), 0.0, t1, &y0())
        .options(Options {
            method,
            rtol,
            atol: rtol * 1e-2,
            max_steps,
            ..Options::default()
        })
        .solve()
}

#[test]
fn esdirk_agrees_with_the_explicit_method_on_moderate_friction() {
    let explicit = friction_run(20.0, Method::Verner98, 20.0, 100_000, 1e-12).expect("explicit");
    let implicit = friction_run(20.0, Method::Kvaerno745, 20.0, 100_000, 1e-10).expect("implicit");
    let d = max_diff(&explicit.final_state, &implicit.final_state);
    assert!(d < 1e-7, "Kvaerno745 and Verner differ by {d:e}");
}

#[test]
fn stiff_friction_takes_the_implicit_method() {
    // c = 1e4: the friction mode decays at rate ~c, the motion lives on the scale 1.
    let c = 1e4;
    let implicit = friction_run(c, Method::Kvaerno745, 50.0, 100_000, 1e-8)
        .expect("Kvaerno745 on the stiff case");
    let explicit = friction_run(c, Method::Verner98, 50.0, 20_000, 1e-8);
    match &explicit {
        Err(OdeError::Failed(f)) => {
            assert!(matches!(
                f.kind,
                FailureKind::Stiff | FailureKind::TooManySteps { .. }
            ));
            assert!(f.t < 50.0 && !f.partial.is_empty());
        }
        Ok(sol) => assert!(
            sol.steps > 20 * implicit.steps,
            "{} vs {}",
            sol.steps,
            implicit.steps
        ),
        Err(e) => panic!("{e}"),
    }
    eprintln!(
        "stiff friction: Kvaerno745 {} steps, {} rhs",
        implicit.steps, implicit.rhs_evaluations
    );
    assert!(implicit.steps < 2_000, "{} steps", implicit.steps);
    // Dissipation: the energy never increases (up to the tolerance), and the velocity of Q
    // along Qξ, ν₁ + ΔΛ⁻¹ν₃, is driven to zero (the Chaplygin-sleigh limit).
    let model = friction(c);
    let energy = |y: &[f64]| {
        model.energy(
            &OmniVehicleFriction::config(&y[..6]),
            &OmniVehicleFriction::velocity(&y[6..]),
        )
    };
    let e: Vec<f64> = implicit.samples().map(|(_, y)| energy(y)).collect();
    for w in e.windows(2) {
        assert!(
            w[1] <= w[0] + 1e-8 * e[0],
            "energy rose: {} → {}",
            w[0],
            w[1]
        );
    }
    assert!(e.last().expect("samples") < &e[0]);
    let y = &implicit.final_state;
    let slip = y[6] + 0.4 / 1.2 * y[8];
    assert!(slip.abs() < 1e-6, "ν₁ + ΔΛ⁻¹ν₃ = {slip:e}");
}

#[test]
fn a_blow_up_is_a_step_size_collapse_that_keeps_the_trajectory() {
    // ẏ = y², y(0) = 1: y = 1/(1 − t) blows up at t = 1.
    let sys = FnSystem::new(1, |_t, y: &[f64], dy: &mut [f64]| dy[0] = y[0] * y[0]);
    let err = Problem::new(sys, 0.0, 2.0, &[1.0])
        .solve()
        .expect_err("blow-up");
    let OdeError::Failed(f) = &err else {
        panic!("{err}")
    };
    assert!(
        matches!(
            f.kind,
            FailureKind::StepSizeCollapse { .. } | FailureKind::NonFiniteRhs { .. }
        ),
        "{:?}",
        f.kind
    );
    assert!(f.t < 1.0 && f.t > 0.999, "stopped at t = {}", f.t);
    assert!(f.partial.len() > 10 && f.partial.steps > 10);
    assert_eq!(*f.partial.times.last().expect("kept"), f.t);
    // What was kept is the solution.
    for (t, y) in f.partial.samples().filter(|(t, _)| *t < 0.9) {
        assert!(
            (y[0] - 1.0 / (1.0 - t)).abs() <= 1e-8 * y[0],
            "y({t}) = {}",
            y[0]
        );
    }
    assert!(err.to_string().contains(&format!("t = {}", f.t)), "{err}");
}

#[test]
fn a_nan_in_the_right_hand_side_is_an_error() {
    // ẏ = √(2 − t): NaN beyond t = 2, where a stage lands.
    let sys = FnSystem::new(1, |t, _y: &[f64], dy: &mut [f64]| dy[0] = (2.0 - t).sqrt());
    let err = Problem::new(sys, 0.0, 5.0, &[0.0])
        .solve()
        .expect_err("NaN");
    let OdeError::Failed(f) = &err else {
        panic!("{err}")
    };
    let FailureKind::NonFiniteRhs { index, value, .. } = f.kind else {
        panic!("{:?}", f.kind)
    };
    assert_eq!(index, 0);
    assert!(value.is_nan());
    // The last accepted state may lie just past t = 2 when its stages all lay before it.
    assert!(f.t > 0.5 && f.t < 2.01, "stopped at t = {}", f.t);
    let FailureKind::NonFiniteRhs { t: at, .. } = f.kind else {
        unreachable!()
    };
    assert!(at > 2.0 && at >= f.t);
    assert!(f.partial.steps > 2 && f.partial.len() == f.partial.steps + 1);
    assert!(f.partial.states.iter().all(|v| v.is_finite()));
}

#[test]
fn too_many_steps_is_an_error_with_the_time_reached() {
    let err = Problem::new(eq3_closed_form(), 0.0, 1000.0, &NU0)
        .options(Options {
            max_steps: 10,
            ..Options::default()
        })
        .solve()
        .expect_err("10 steps do not reach t = 1000");
    let OdeError::Failed(f) = &err else {
        panic!("{err}")
    };
    assert_eq!(f.kind, FailureKind::TooManySteps { max_steps: 10 });
    assert_eq!(f.partial.steps, 10);
    assert_eq!(f.partial.len(), 11);
    assert!(f.t > 0.0 && f.t < 1000.0);
    assert_eq!(f.partial.final_time, f.t);
}

#[test]
fn bad_problems_are_refused_before_running() {
    let sys = || eq3_closed_form();
    let run = |p: Problem<'_, _>| p.solve().expect_err("refused");
    let opt = |o: Options| Problem::new(sys(), 0.0, 1.0, &NU0).options(o);
    assert!(matches!(
        run(opt(Options {
            rtol: 0.0,
            ..Options::default()
        })),
        OdeError::InvalidOption { option: "rtol", .. }
    ));
    assert!(matches!(
        run(opt(Options {
            atol: f64::NAN,
            ..Options::default()
        })),
        OdeError::InvalidOption { option: "atol", .. }
    ));
    assert!(matches!(
        run(Problem::new(sys(), 1.0, 1.0, &NU0)),
        OdeError::InvalidOption {
            option: "interval",
            ..
        }
    ));
    assert!(matches!(
        run(opt(Options {
            output: Output::Times(vec![0.5, 0.2]),
            ..Options::default()
        })),
        OdeError::InvalidOption {
            option: "output",
            ..
        }
    ));
    assert!(matches!(
        run(opt(Options {
            method: Method::Dop853,
            ..Options::default()
        })
        .event(Event::new(|_t, y: &[f64]| y[0]))),
        OdeError::InvalidOption {
            option: "method",
            ..
        }
    ));
    assert_eq!(
        run(Problem::new(sys(), 0.0, 1.0, &[1.0, 2.0])),
        OdeError::DimensionMismatch {
            expected: 3,
            found: 2
        }
    );
    assert!(matches!(
        run(Problem::new(sys(), 0.0, 1.0, &[0.0, f64::INFINITY, 0.0])),
        OdeError::NonFiniteInitialState { index: 1, .. }
    ));
}

#[test]
fn dop853_steps_onto_output_times_without_interpolating() {
    let times = grid();
    let reference = reference(times.clone());
    let sol = Problem::new(eq3_closed_form(), 0.0, 1000.0, &NU0)
        .options(Options {
            method: Method::Dop853,
            dense: false,
            output: Output::Times(times.clone()),
            ..Options::default()
        })
        .solve()
        .expect("DOP853");
    assert_eq!(sol.times, times);
    let err = (0..times.len())
        .map(|i| max_diff(sol.state(i), reference.state(i)))
        .fold(0.0, f64::max);
    assert!(err < 1e-8, "DOP853 error {err:e}");
}

#[test]
fn dimensions_beyond_the_fixed_arrays_take_the_same_steps() {
    // Seven uncoupled oscillators ẍ_k = −x_k (dimension 14, a heap state in the driver) and
    // the first one alone (dimension 2, a fixed array): the same motion and error norms up to
    // the rounding of their sums, so the same steps and values to rounding.
    let many = FnSystem::new(14, |_t, y: &[f64], dy: &mut [f64]| {
        for k in 0..7 {
            dy[2 * k] = y[2 * k + 1];
            dy[2 * k + 1] = -y[2 * k];
        }
    });
    let one = FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -y[0];
    });
    let t1 = 10.0 * std::f64::consts::TAU;
    let y0: Vec<f64> = (0..7).flat_map(|_| [1.0, 0.0]).collect();
    let a = Problem::new(many, 0.0, t1, &y0)
        .solve()
        .expect("dimension 14");
    let b = Problem::new(one, 0.0, t1, &[1.0, 0.0])
        .solve()
        .expect("dimension 2");
    assert!(
        a.steps.abs_diff(b.steps) <= 1,
        "{} vs {} steps",
        a.steps,
        b.steps
    );
    for k in 0..7 {
        let d = max_diff(&a.final_state[2 * k..2 * k + 2], &b.final_state);
        assert!(d < 1e-12, "oscillator {k}: {d:e}");
    }
    assert!((b.final_state[0] - 1.0).abs() < 1e-8 && b.final_state[1].abs() < 1e-8);
}

#[test]
fn output_times_stop_at_a_terminal_event() {
    let all = nu1_crossings(Options::default(), false);
    let first = all.events[0].t;
    let times: Vec<f64> = (0..200).map(|k| k as f64 * 0.25).collect();
    for dense in [true, false] {
        let sol = Problem::new(eq3_closed_form(), 0.0, 1000.0, &NU0)
            .options(Options {
                dense,
                output: Output::Times(times.clone()),
                ..Options::default()
            })
            .event(Event::new(|_t, y: &[f64]| y[0]).terminal())
            .solve()
            .expect("terminal");
        let kept: Vec<f64> = times.iter().copied().filter(|&t| t <= first).collect();
        assert_eq!(sol.times, kept, "dense {dense}");
        let reference = reference(kept.iter().copied().filter(|&t| t > 0.0).collect());
        for (i, t) in reference.times.iter().enumerate() {
            let j = sol.times.iter().position(|s| s == t).expect("same times");
            let d = max_diff(sol.state(j), reference.state(i));
            assert!(d < 1e-9, "dense {dense}, t = {t}: {d:e}");
        }
    }
}
