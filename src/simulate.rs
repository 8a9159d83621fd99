//! `omni simulate`: one trajectory of a model from given parameters and initial state, with
//! the drift of its exact first integrals.
//!
//! The right-hand side of a built-in model is its generated straight-line code
//! ([`NonholonomicModel::state_derivative`]); a model read from a file runs on the numeric
//! tape ([`Tape`]), which computes the same values. The first integrals (the energy and every
//! linear integral the derivation proved) and their gradients always come from the tape, for
//! monitoring and for the optional projection onto their level set.
//!
//! Parameters: every parameter that ν̇ = A⁻¹F depends on must be given. One that only scales
//! the configuration's quadratures q̇ = V(q)ν or the integrals (the built-ins' M and R, which
//! the normalized equations (3) do not contain) takes the value 1 when not given, and the
//! report lists it under `defaulted`: the motion of ν does not depend on it, and the relative
//! drifts do not either.

use crate::core::algebra::{parse_str, Scope, SymbolId, Symbols, Var, Q};
use crate::models::{OmniVehicle, OmniVehicleControlled, OmniVehicleFriction};
use crate::numeric_error::{hadamard_ratio, SINGULARITY_TOLERANCE};
use crate::{Equations, NonholonomicModel};
use num_traits::Zero;
use omni_core::analysis::input::{pi_multiple, refuse_pi, with_pi};
use omni_core::numeric::ode::{
    FnSystem, Invariants, Method, OdeError, Options, Output, Problem, Solution,
};
use omni_core::numeric::{Bound, Quantity, Tape, TapeError};
use std::fmt;

/// The integration method as the command line names it.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum MethodName {
    /// Verner's 9(8) pair (the default).
    #[default]
    Verner,
    /// Dormand–Prince 8(5,3).
    Dop853,
    /// Kværnø's ESDIRK 5(4), implicit, for stiff friction.
    Esdirk,
}

impl MethodName {
    /// The integrator's method.
    pub fn method(self) -> Method {
        match self {
            MethodName::Verner => Method::Verner98,
            MethodName::Dop853 => Method::Dop853,
            MethodName::Esdirk => Method::Kvaerno745,
        }
    }

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            MethodName::Verner => "verner",
            MethodName::Dop853 => "dop853",
            MethodName::Esdirk => "esdirk",
        }
    }
}

/// What to integrate and how, as the command line gives it.
#[derive(Clone, Debug)]
pub struct SimulateRequest {
    /// `--params "lambda=0.1, Lambda=1.2"`.
    pub params: String,
    /// `--init "nu1=0.3, nu2=-0.4"` (unset components start at 0).
    pub init: String,
    /// The end time (the start is 0).
    pub t_end: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// The method.
    pub method: MethodName,
    /// Project onto the level set of the first integrals after each step.
    pub project: bool,
    /// The most accepted steps.
    pub max_steps: usize,
    /// Keep every accepted step (for `--csv`).
    pub keep_steps: bool,
}

/// Why a simulation could not start or did not finish.
#[derive(Clone, Debug, PartialEq)]
pub enum SimulateError {
    /// A `--params`/`--init` entry is malformed, unknown, repeated, not a number or not finite.
    Value {
        /// `--params` or `--init`.
        flag: &'static str,
        /// What is wrong.
        message: String,
    },
    /// Parameters that ν̇ depends on were not given.
    MissingParameters {
        /// Their names.
        names: Vec<String>,
    },
    /// `--t-end`, `--rtol`, `--atol` or `--max-steps` is unusable.
    Option {
        /// The flag.
        flag: &'static str,
        /// Its value.
        value: f64,
        /// The requirement.
        reason: &'static str,
    },
    /// The parameters violate a declared sign or make a formula's denominator vanish.
    Parameters(TapeError),
    /// The mass matrix is singular at the initial state.
    SingularMass {
        /// |det A| / ∏ᵢ ‖Aᵢ‖₂ at the initial state.
        relative: f64,
    },
    /// The right-hand side or a first integral is not finite at the initial state.
    InitialState(TapeError),
    /// The model could not be compiled to a tape.
    Tape(TapeError),
    /// The integrator refused the problem or stopped; a stop keeps the trajectory (written to
    /// `--csv` before the error is reported).
    Integration(OdeError),
}

impl fmt::Display for SimulateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimulateError::Value { flag, message } => write!(f, "`{flag}`: {message}"),
            SimulateError::MissingParameters { names } => write!(
                f,
                "`--params`: no value for {} (the equations of motion depend on {})",
                names.join(", "),
                if names.len() == 1 { "it" } else { "them" }
            ),
            SimulateError::Option {
                flag,
                value,
                reason,
            } => write!(
                f,
                "`{flag} {}`: {reason}",
                crate::report::text::number(*value)
            ),
            SimulateError::Parameters(e) => write!(f, "`--params`: {e}"),
            SimulateError::SingularMass { relative } => write!(
                f,
                "the mass matrix is singular at the initial state (|det A| / Hadamard bound = \
                 {relative:e}, tolerance {SINGULARITY_TOLERANCE:e})"
            ),
            SimulateError::InitialState(e) => write!(f, "at the initial state: {e}"),
            SimulateError::Tape(e) => write!(f, "the model's tape: {e}"),
            SimulateError::Integration(e) => write!(f, "the integration: {e}"),
        }
    }
}

impl std::error::Error for SimulateError {}

/// One first integral's drift along the run.
#[derive(Clone, Debug, PartialEq)]
pub struct IntegralDrift {
    /// `energy`, or `linear_1`, `linear_2`, … in the derivation's order.
    pub name: String,
    /// Its index in [`Equations::first_integrals`].
    pub index: usize,
    /// The drift.
    pub drift: omni_core::numeric::ode::Drift,
}

/// A finished simulation.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// The parameter values used, in declaration order (symbol, value).
    pub parameters: Vec<(String, f64)>,
    /// The parameters that took the default 1 (see the module documentation).
    pub defaulted: Vec<String>,
    /// The names of the state components y = (q, ν).
    pub state_names: Vec<String>,
    /// The initial state.
    pub initial_state: Vec<f64>,
    /// Whether the generated code (built-in) or the tape (file) computed the right-hand side.
    pub generated: bool,
    /// The request's method.
    pub method: MethodName,
    /// Whether the state was projected.
    pub projected: bool,
    /// The solution (samples only with [`SimulateRequest::keep_steps`]).
    pub solution: Solution,
    /// Per first integral.
    pub integrals: Vec<IntegralDrift>,
}

/// The names of a first integral list: `energy`, `linear_1`, ….
pub fn integral_names(eq: &Equations) -> Vec<String> {
    let mut linear = 0;
    eq.first_integrals()
        .iter()
        .map(|fi| match fi.kind {
            omni_core::mechanics::IntegralKind::Energy => "energy".to_string(),
            omni_core::mechanics::IntegralKind::Linear => {
                linear += 1;
                format!("linear_{linear}")
            }
        })
        .collect()
}

/// Reads `name = value, …` exactly: each name accepted by `known` (else `unknown` says why),
/// given once, each value an exact constant of omni's syntax (`0.1`, `-2/3`); `check` sees each
/// `(name, value)` as written before it is parsed. Returns (name, value as written, value).
/// The one reader of the numeric commands' value lists (`--params` of `omni hopf`, `--params`
/// and `--init` of `omni simulate`).
pub fn parse_exact_values(
    flag: &'static str,
    text: &str,
    symbols: &Symbols,
    known: impl Fn(&str) -> bool,
    unknown: &str,
    check: impl Fn(&str, &str) -> Result<(), String>,
) -> Result<Vec<(String, String, Q)>, SimulateError> {
    let read = |name: &str, value: &str| {
        refuse_pi(name, value, symbols).map_err(|e| e.to_string())?;
        read_constant(name, value, symbols)
    };
    read_values(flag, text, (known, unknown), check, read)
}

/// Reads `name = value, …` (each name known and given once, each value passing `check`) with
/// `read` for the values.
fn read_values<T>(
    flag: &'static str,
    text: &str,
    (known, unknown): (impl Fn(&str) -> bool, &str),
    check: impl Fn(&str, &str) -> Result<(), String>,
    read: impl Fn(&str, &str) -> Result<T, String>,
) -> Result<Vec<(String, String, T)>, SimulateError> {
    let err = |message: String| SimulateError::Value { flag, message };
    let mut out: Vec<(String, String, T)> = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (name, value) = part
            .split_once('=')
            .ok_or_else(|| err(format!("`{part}` is not of the form name = value")))?;
        let (name, value) = (name.trim(), value.trim());
        if !known(name) {
            return Err(err(format!("`{name}` is not {unknown}")));
        }
        if out.iter().any(|(n, _, _)| n == name) {
            return Err(err(format!("`{name}` is given twice")));
        }
        check(name, value).map_err(err)?;
        let x = read(name, value).map_err(err)?;
        out.push((name.to_string(), value.to_string(), x));
    }
    Ok(out)
}

/// An exact constant written in the ASCII form over `symbols`.
fn read_constant(name: &str, value: &str, symbols: &Symbols) -> Result<Q, String> {
    let e = parse_str(value, &Scope::everything(symbols))
        .map_err(|e| format!("the value of `{name}`: {e}"))?;
    e.as_constant()
        .ok_or_else(|| format!("the value of `{name}` is not a number"))
}

/// Reads `name = value, …` as [`parse_exact_values`] does, each value also finite in f64 (and
/// not written as a floating-point special such as `NaN` or `inf`). Here a value may also be
/// a + b·π with exact a and b (`pi/2`, `1 - pi`), `pi` (or `π`) meaning π unless the model
/// declares a symbol of that name: the value is the f64 nearest to a plus b times the f64
/// nearest to π.
pub fn parse_values(
    flag: &'static str,
    text: &str,
    symbols: &Symbols,
    known: impl Fn(&str) -> bool,
    unknown: &str,
) -> Result<Vec<(String, f64)>, SimulateError> {
    let special = |name: &str, value: &str| {
        let lower = value.to_ascii_lowercase();
        let bare = lower.trim_start_matches(['+', '-']);
        if ["nan", "inf", "infinity"].contains(&bare) {
            return Err(format!("`{name} = {value}` is not a finite number"));
        }
        Ok(())
    };
    let read = |name: &str, value: &str| {
        let (a, b) = read_with_pi(name, value, symbols)?;
        let f = |q: &Q| num_traits::ToPrimitive::to_f64(q).unwrap_or(f64::NAN);
        let x = if b.is_zero() {
            f(&a)
        } else {
            f(&a) + f(&b) * std::f64::consts::PI
        };
        if !x.is_finite() {
            return Err(format!("`{name} = {value}` is not finite in f64"));
        }
        Ok(x)
    };
    let values = read_values(flag, text, (known, unknown), special, read)?;
    Ok(values.into_iter().map(|(name, _, x)| (name, x)).collect())
}

/// A value a + b·π with exact a and b, π written `pi` or `π` (when not a model symbol).
fn read_with_pi(name: &str, value: &str, symbols: &Symbols) -> Result<(Q, Q), String> {
    let (table, pis) = with_pi(symbols);
    let e = parse_str(value, &Scope::everything(&table))
        .map_err(|e| format!("the value of `{name}`: {e}"))?;
    let not_a_number = || format!("the value of `{name}` is not a number (nor a + b·pi)");
    let (rest, b) = pi_multiple(&e, &pis).ok_or_else(not_a_number)?;
    Ok((rest.as_constant().ok_or_else(not_a_number)?, b))
}

/// Whether ν̇ depends on the parameter with this symbol (directly, or through a named input
/// combination the equations are written in).
fn acceleration_needs(eq: &Equations, symbol: SymbolId) -> bool {
    let has = |v: Var| v.symbol() == Some(symbol);
    // Without ν̇ in closed form, what A and F read (a superset of what A⁻¹F reads).
    let formulas: Vec<omni_core::algebra::RatFunc> = match eq.acceleration() {
        Some(acceleration) => acceleration.to_vec(),
        None => eq
            .mass_matrix()
            .to_rows()
            .into_iter()
            .flatten()
            .chain(eq.rhs().iter().cloned())
            .collect(),
    };
    formulas.iter().any(|a| {
        a.contains_where(has)
            || eq.spec().combinations.iter().any(|(c, e)| {
                let c = *c;
                a.contains_where(move |v: Var| v.symbol() == Some(c)) && e.contains_where(has)
            })
    })
}

/// The first integrals from the tape, with their gradients.
struct TapeIntegrals<'b, 't> {
    bound: &'b Bound<'t>,
    count: usize,
    dim: usize,
}

impl Invariants for TapeIntegrals<'_, '_> {
    fn count(&self) -> usize {
        self.count
    }
    fn values(&mut self, _t: f64, y: &[f64], values: &mut [f64]) {
        for (k, v) in values.iter_mut().enumerate() {
            self.bound
                .eval_unchecked(Quantity::Integral(k), y, std::slice::from_mut(v));
        }
    }
    fn gradients(&mut self, _t: f64, y: &[f64], gradients: &mut [f64]) {
        for (k, g) in gradients.chunks_exact_mut(self.dim).enumerate() {
            self.bound
                .eval_unchecked(Quantity::IntegralGradient(k), y, g);
        }
    }
}

/// A built-in's generated state derivative y ↦ ẏ.
type GeneratedRhs = Box<dyn Fn(&[f64], &mut [f64])>;

/// The generated right-hand side of a built-in model at these parameter values (declaration
/// order), or `None` when `name` is no built-in.
fn builtin_rhs(name: &str, p: &[f64]) -> Option<GeneratedRhs> {
    fn boxed<M: NonholonomicModel + 'static>(m: M) -> GeneratedRhs {
        Box::new(move |y, dy| m.state_derivative(y, dy))
    }
    Some(match name {
        n if n == OmniVehicle::NAME => boxed(builtin_omniwheel(p)),
        n if n == OmniVehicleFriction::NAME => boxed(builtin_friction(p)),
        n if n == OmniVehicleControlled::NAME => boxed(builtin_controlled(p)),
        _ => return None,
    })
}

/// The built-in models from their parameter values in declaration order (the order of
/// [`NonholonomicModel::parameter_values`], which the tests check these against).
#[doc(hidden)]
pub fn builtin_omniwheel(p: &[f64]) -> OmniVehicle {
    OmniVehicle {
        lambda: p[0],
        big_lambda: p[1],
        rho: p[2],
        sigma: p[3],
        mass: p[4],
        radius: p[5],
    }
}

#[doc(hidden)]
/// See [`builtin_omniwheel`].
pub fn builtin_friction(p: &[f64]) -> OmniVehicleFriction {
    OmniVehicleFriction {
        lambda: p[0],
        big_lambda: p[1],
        rho: p[2],
        sigma: p[3],
        delta: p[4],
        c: p[5],
        mass: p[6],
        radius: p[7],
    }
}

#[doc(hidden)]
/// See [`builtin_omniwheel`].
pub fn builtin_controlled(p: &[f64]) -> OmniVehicleControlled {
    OmniVehicleControlled {
        lambda: p[0],
        big_lambda: p[1],
        rho: p[2],
        sigma: p[3],
        b: p[4],
        c: p[5],
        mass: p[6],
        radius: p[7],
        u1: p[8],
        u2: p[9],
        u3: p[10],
    }
}

/// Integrates the model `eq` (a built-in when `builtin` is its name) as `req` asks.
///
/// # Errors
/// Every bad input is a [`SimulateError`] before anything runs; a run that stops early is
/// [`SimulateError::Integration`] with [`OdeError::Failed`], which keeps the trajectory.
pub fn simulate(
    eq: &Equations,
    builtin: Option<&str>,
    req: &SimulateRequest,
) -> Result<Simulation, SimulateError> {
    let spec = eq.spec();
    let sy = &spec.symbols;
    let symbol = |s: SymbolId| sy.get(s).name.clone();
    let param_names: Vec<String> = spec.parameters.iter().map(|p| symbol(p.symbol)).collect();
    let state_names: Vec<String> = spec
        .coordinates
        .iter()
        .chain(&spec.pseudovelocities)
        .map(|&s| symbol(s))
        .collect();
    let given = parse_values(
        "--params",
        &req.params,
        sy,
        |n| param_names.iter().any(|p| p == n),
        "a parameter of the model",
    )?;
    let init = parse_values(
        "--init",
        &req.init,
        sy,
        |n| state_names.iter().any(|s| s == n),
        "a coordinate or pseudovelocity of the model",
    )?;
    let mut values = Vec::with_capacity(param_names.len());
    let (mut missing, mut defaulted) = (Vec::new(), Vec::new());
    for (p, name) in spec.parameters.iter().zip(&param_names) {
        match given.iter().find(|(n, _)| n == name) {
            Some((_, v)) => values.push(*v),
            None if acceleration_needs(eq, p.symbol) => {
                missing.push(name.clone());
                values.push(f64::NAN);
            }
            None => {
                defaulted.push(name.clone());
                values.push(1.0);
            }
        }
    }
    if !missing.is_empty() {
        return Err(SimulateError::MissingParameters { names: missing });
    }
    let option = |flag, value: f64, reason| {
        Err(SimulateError::Option {
            flag,
            value,
            reason,
        })
    };
    if !(req.t_end.is_finite() && req.t_end > 0.0) {
        return option("--t-end", req.t_end, "must be finite and positive");
    }
    if !(req.rtol.is_finite() && req.rtol > 0.0) {
        return option("--rtol", req.rtol, "must be finite and positive");
    }
    if !(req.atol.is_finite() && req.atol > 0.0) {
        return option("--atol", req.atol, "must be finite and positive");
    }
    if req.max_steps == 0 {
        return option("--max-steps", 0.0, "must be at least 1");
    }
    let tape = Tape::new(eq).map_err(SimulateError::Tape)?;
    let bound = tape.bind(&values).map_err(SimulateError::Parameters)?;
    let dim = tape.state_len();
    let mut y0 = vec![0.0; dim];
    for (name, v) in &init {
        if let Some(i) = state_names.iter().position(|s| s == name) {
            y0[i] = *v;
        }
    }
    let m = tape.m();
    let mut a = vec![0.0; m * m];
    bound
        .eval(Quantity::MassMatrix, &y0, &mut a)
        .map_err(SimulateError::InitialState)?;
    let relative = hadamard_ratio(&a, m);
    if relative.is_nan() || relative <= SINGULARITY_TOLERANCE {
        return Err(SimulateError::SingularMass { relative });
    }
    let mut dy = vec![0.0; dim];
    bound
        .derivative(&y0, &mut dy)
        .map_err(SimulateError::InitialState)?;
    let count = tape.integral_count();
    for k in 0..count {
        let mut v = [0.0];
        bound
            .eval(Quantity::Integral(k), &y0, &mut v)
            .map_err(SimulateError::InitialState)?;
    }
    let options = Options {
        method: req.method.method(),
        rtol: req.rtol,
        atol: req.atol,
        max_steps: req.max_steps,
        output: if req.keep_steps {
            Output::Steps
        } else {
            Output::Final
        },
        project: req.project && count > 0,
        ..Options::default()
    };
    let mut integrals = TapeIntegrals {
        bound: &bound,
        count,
        dim,
    };
    let generated = builtin.and_then(|name| builtin_rhs(name, &values));
    let is_generated = generated.is_some();
    let result = match generated {
        Some(f) => run(
            FnSystem::new(dim, move |_t, y: &[f64], dy: &mut [f64]| f(y, dy)),
            &y0,
            req.t_end,
            options,
            &mut integrals,
        ),
        None => run(
            FnSystem::new(dim, |_t, y: &[f64], dy: &mut [f64]| {
                bound.derivative_unchecked(y, dy)
            }),
            &y0,
            req.t_end,
            options,
            &mut integrals,
        ),
    };
    let solution = result.map_err(SimulateError::Integration)?;
    let names = integral_names(eq);
    let integrals = solution
        .invariants
        .iter()
        .zip(names)
        .enumerate()
        .map(|(index, (d, name))| IntegralDrift {
            name,
            index,
            drift: *d,
        })
        .collect();
    Ok(Simulation {
        parameters: param_names.into_iter().zip(values).collect(),
        defaulted,
        state_names,
        initial_state: y0,
        generated: is_generated,
        method: req.method,
        projected: req.project && count > 0,
        solution,
        integrals,
    })
}

fn run<F: FnMut(f64, &[f64], &mut [f64])>(
    system: FnSystem<F>,
    y0: &[f64],
    t_end: f64,
    options: Options,
    integrals: &mut TapeIntegrals<'_, '_>,
) -> Result<Solution, OdeError> {
    let mut problem = Problem::new(system, 0.0, t_end, y0).options(options);
    if integrals.count > 0 {
        problem = problem.invariants(integrals);
    }
    problem.solve()
}

/// The CSV of a trajectory: a header `t,<state names>` and one line per sample, every number
/// in Rust's shortest round-trip form.
pub fn csv(state_names: &[String], solution: &Solution) -> String {
    use std::fmt::Write;
    let mut out = String::from("t");
    for n in state_names {
        out.push(',');
        out.push_str(n);
    }
    out.push('\n');
    for (t, y) in solution.samples() {
        let _ = write!(out, "{t:e}");
        for v in y {
            let _ = write!(out, ",{v:e}");
        }
        out.push('\n');
    }
    out
}
