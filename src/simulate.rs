//! `omni simulate`: one trajectory of a model from given parameters and initial state, with
//! the drift of its exact first integrals.
//!
//! A built-in with generated code (its registry entry's [`crate::models::Builtin::compiled`])
//! runs entirely on it: the vector field ([`NonholonomicModel::state_derivative`]), the mass
//! matrix checked at the start, and the first integrals (the energy and every linear integral
//! the derivation proved) with their gradients, for monitoring and for the optional projection
//! onto their level set ([`NonholonomicModel::first_integrals`]); no tape is built. A model
//! read from a file, or built at run time, runs on the numeric tape ([`Tape`]), which computes
//! the same values. Both paths check the same things in the same order and say so alike.
//!
//! Parameters: every parameter that ν̇ = A⁻¹F depends on must be given. One that only scales
//! the configuration's quadratures q̇ = V(q)ν or the integrals (the built-ins' M and R, which
//! the normalized equations (3) do not contain) takes the value 1 when not given, and the
//! report lists it under `defaulted`: the motion of ν does not depend on it, and the relative
//! drifts do not either.

use crate::checked::{hadamard_ratio, SINGULARITY_TOLERANCE};
use crate::core::algebra::{parse_str, Scope, SymbolId, Symbols, Var, Q};
use crate::{Equations, NonholonomicModel};
use num_traits::Zero;
use omni_core::front::point::{pi_multiple, refuse_pi, with_pi};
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
    // The symbol table with π, built once for every value.
    let pi = with_pi(symbols);
    let read = |name: &str, value: &str| {
        let (a, b) = read_with_pi(name, value, &pi)?;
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
fn read_with_pi(
    name: &str,
    value: &str,
    (table, pis): &(Symbols, Vec<Var>),
) -> Result<(Q, Q), String> {
    let e = parse_str(value, &Scope::everything(table))
        .map_err(|e| format!("the value of `{name}`: {e}"))?;
    let not_a_number = || format!("the value of `{name}` is not a number (nor a + b·pi)");
    let (rest, b) = pi_multiple(&e, pis).ok_or_else(not_a_number)?;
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
    let mut y0 = vec![0.0; state_names.len()];
    for (name, v) in &init {
        if let Some(i) = state_names.iter().position(|s| s == name) {
            y0[i] = *v;
        }
    }
    let compiled = builtin
        .and_then(crate::models::find)
        .and_then(|b| b.compiled);
    let run = Run {
        eq,
        req,
        values: &values,
        y0: &y0,
    };
    let (solution, count) = match compiled {
        Some(compile) => run.generated(compile(&values).as_ref())?,
        None => run.tape()?,
    };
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
        generated: compiled.is_some(),
        method: req.method,
        projected: req.project && count > 0,
        solution,
        integrals,
    })
}

/// A model's generated code behind one object-safe interface: what a simulation evaluates.
/// Every [`NonholonomicModel`] is one; [`compile`] builds it from parameter values.
pub trait Compiled {
    /// [`NonholonomicModel::validate`].
    ///
    /// # Errors
    /// As [`NonholonomicModel::validate`].
    fn check(&self) -> Result<(), crate::ParamError>;
    /// A (m × m, row-major) at the configuration q.
    fn mass_at(&self, q: &[f64], out: &mut [f64]);
    /// [`NonholonomicModel::state_derivative`].
    fn derivative(&self, y: &[f64], dy: &mut [f64]);
    /// [`NonholonomicModel::FIRST_INTEGRALS`].
    fn integral_count(&self) -> usize;
    /// [`NonholonomicModel::first_integrals`].
    fn integrals(&self, y: &[f64], out: &mut [f64]);
    /// [`NonholonomicModel::first_integral_gradients`].
    fn integral_gradients(&self, y: &[f64], out: &mut [f64]);
}

impl<M: NonholonomicModel> Compiled for M {
    fn check(&self) -> Result<(), crate::ParamError> {
        NonholonomicModel::validate(self)
    }
    fn mass_at(&self, q: &[f64], out: &mut [f64]) {
        let a = self.mass_matrix(&M::config(q));
        let m = M::PSEUDOVELOCITIES;
        for (k, o) in out.iter_mut().enumerate().take(m * m) {
            *o = a[(k / m, k % m)];
        }
    }
    fn derivative(&self, y: &[f64], dy: &mut [f64]) {
        self.state_derivative(y, dy);
    }
    fn integral_count(&self) -> usize {
        M::FIRST_INTEGRALS
    }
    fn integrals(&self, y: &[f64], out: &mut [f64]) {
        self.first_integrals(y, out);
    }
    fn integral_gradients(&self, y: &[f64], out: &mut [f64]) {
        self.first_integral_gradients(y, out);
    }
}

/// Builds a model's generated code from its parameter values in declaration order.
pub type Compile = fn(&[f64]) -> Box<dyn Compiled>;

/// [`Compile`] for the model `M`.
pub fn compile<M: NonholonomicModel + 'static>(values: &[f64]) -> Box<dyn Compiled> {
    Box::new(M::from_parameter_values(values))
}

/// One requested run: the checks at the initial state and the integration, on the generated
/// code or on the tape. Both check the same things in the same order and report them alike.
struct Run<'a> {
    eq: &'a Equations,
    req: &'a SimulateRequest,
    values: &'a [f64],
    y0: &'a [f64],
}

impl Run<'_> {
    fn options(&self, count: usize) -> Options {
        Options {
            method: self.req.method.method(),
            rtol: self.req.rtol,
            atol: self.req.atol,
            max_steps: self.req.max_steps,
            output: if self.req.keep_steps {
                Output::Steps
            } else {
                Output::Final
            },
            project: self.req.project && count > 0,
            ..Options::default()
        }
    }

    /// Integrates `system` from the initial state to `t_end`, monitoring (and with `--project`
    /// projecting onto) the first integrals: the solution and the number of integrals.
    fn integrate<F: FnMut(f64, &[f64], &mut [f64])>(
        &self,
        system: FnSystem<F>,
        integrals: &mut dyn Invariants,
    ) -> Result<(Solution, usize), SimulateError> {
        let count = integrals.count();
        let solution = run(
            system,
            self.y0,
            self.req.t_end,
            self.options(count),
            integrals,
        );
        Ok((solution.map_err(SimulateError::Integration)?, count))
    }

    /// The run on the tape (a model without generated code), built without the Jacobian that
    /// the explicit methods do not read (the implicit one differentiates numerically).
    fn tape(&self) -> Result<(Solution, usize), SimulateError> {
        let tape = Tape::without_jacobian(self.eq).map_err(SimulateError::Tape)?;
        let bound = tape.bind(self.values).map_err(SimulateError::Parameters)?;
        let (dim, m, y0) = (tape.state_len(), tape.m(), self.y0);
        let mut a = vec![0.0; m * m];
        bound
            .eval(Quantity::MassMatrix, y0, &mut a)
            .map_err(SimulateError::InitialState)?;
        nonsingular(&a, m)?;
        let mut dy = vec![0.0; dim];
        bound
            .derivative(y0, &mut dy)
            .map_err(SimulateError::InitialState)?;
        let count = tape.integral_count();
        for k in 0..count {
            let mut v = [0.0];
            bound
                .eval(Quantity::Integral(k), y0, &mut v)
                .map_err(SimulateError::InitialState)?;
        }
        let mut integrals = TapeIntegrals {
            bound: &bound,
            count,
            dim,
        };
        let system = FnSystem::new(dim, |_t, y: &[f64], dy: &mut [f64]| {
            bound.derivative_unchecked(y, dy)
        });
        self.integrate(system, &mut integrals)
    }

    /// The run on a built-in's generated code: no tape is built. The parameters are checked
    /// as [`Tape::bind`] checks them (finite, declared signs, in declaration order, then the
    /// generated [`NonholonomicModel::validate`]), the initial state as [`Bound::eval`] checks
    /// it.
    fn generated(&self, model: &dyn Compiled) -> Result<(Solution, usize), SimulateError> {
        let spec = self.eq.spec();
        omni_core::numeric::tape::check_parameters(spec, self.values)
            .map_err(SimulateError::Parameters)?;
        match model.check() {
            // The last of `validate`'s checks, so every other passed: A is checked below at
            // the initial state, as on the tape (finite, then Hadamard's ratio).
            Ok(()) | Err(crate::ParamError::SingularMassMatrix(_)) => {}
            Err(crate::ParamError::Vanishes { formula, value, .. }) => {
                return Err(SimulateError::Parameters(TapeError::Vanishes {
                    formula: formula.to_string(),
                    reciprocal: 1.0 / value,
                }))
            }
            // Finiteness and signs were checked above, in the tape's words.
            Err(e) => {
                return Err(SimulateError::Value {
                    flag: "--params",
                    message: e.to_string(),
                })
            }
        }
        let (n, m, y0) = (spec.n(), spec.m(), self.y0);
        let dim = y0.len();
        let mut a = vec![0.0; m * m];
        model.mass_at(&y0[..n], &mut a);
        finite_output(Quantity::MassMatrix, &a)?;
        nonsingular(&a, m)?;
        let mut dy = vec![0.0; dim];
        model.derivative(y0, &mut dy);
        finite_output(Quantity::Derivative, &dy)?;
        let count = model.integral_count();
        let mut v = vec![0.0; count];
        model.integrals(y0, &mut v);
        for (k, x) in v.iter().enumerate() {
            finite_output(Quantity::Integral(k), std::slice::from_ref(x))?;
        }
        let mut integrals = GeneratedIntegrals { model, count };
        let system = FnSystem::new(dim, |_t, y: &[f64], dy: &mut [f64]| model.derivative(y, dy));
        self.integrate(system, &mut integrals)
    }
}

/// The mass matrix at the initial state must be nonsingular (Hadamard's ratio).
fn nonsingular(a: &[f64], m: usize) -> Result<(), SimulateError> {
    let relative = hadamard_ratio(a, m);
    if relative.is_nan() || relative <= SINGULARITY_TOLERANCE {
        return Err(SimulateError::SingularMass { relative });
    }
    Ok(())
}

/// Every value of a quantity at the initial state finite, as [`Bound::eval`] requires.
fn finite_output(quantity: Quantity, out: &[f64]) -> Result<(), SimulateError> {
    match out.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(SimulateError::InitialState(TapeError::NotFiniteOutput {
            quantity,
            index,
            value: out[index],
        })),
        None => Ok(()),
    }
}

/// The first integrals from the generated code, with their gradients.
struct GeneratedIntegrals<'m> {
    model: &'m dyn Compiled,
    count: usize,
}

impl Invariants for GeneratedIntegrals<'_> {
    fn count(&self) -> usize {
        self.count
    }
    fn values(&mut self, _t: f64, y: &[f64], values: &mut [f64]) {
        self.model.integrals(y, values);
    }
    fn gradients(&mut self, _t: f64, y: &[f64], gradients: &mut [f64]) {
        self.model.integral_gradients(y, gradients);
    }
}

fn run<F: FnMut(f64, &[f64], &mut [f64])>(
    system: FnSystem<F>,
    y0: &[f64],
    t_end: f64,
    options: Options,
    integrals: &mut dyn Invariants,
) -> Result<Solution, OdeError> {
    let mut problem = Problem::new(system, 0.0, t_end, y0).options(options);
    if integrals.count() > 0 {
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
