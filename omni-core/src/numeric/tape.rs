//! The numeric tape: a model's equations as flat `f64` instructions, for models read from a
//! file or built at run time (no compiler to run the derive).
//!
//! [`Tape::new`] builds one [`Program`](super::program::Program) for all of a model's
//! quantities ([`Quantity`]): one shared parameter segment, then one function per quantity,
//! among them the exact Jacobian of the state derivative, differentiated symbolically before it
//! is taped ([`Tape::without_jacobian`] leaves it out). Its exact arithmetic runs within
//! [`TAPE_WORK`]. [`Tape::bind`] checks the parameter values, runs the parameter segment once and
//! returns a [`Bound`] evaluator; each call then runs one function's state segment into the
//! caller's slice, without allocating.
//!
//! # Scratch: `&self` with interior cells
//!
//! A [`Bound`] owns its register file as `Vec<Cell<f64>>`, so evaluation takes `&self` (what an
//! ODE solver's `fn(&self, y, dy)` expects) at no run-time cost: a `Cell<f64>` is read and
//! written like an `f64`, with no borrow flag. The price is that a `Bound` is `Send` but not
//! `Sync`: clone it for each thread (a clone copies the bound parameter values).
//!
//! # Checked and unchecked evaluation
//!
//! [`Bound::eval`] (and [`Bound::derivative`], [`Bound::jacobian`]) check the lengths, that the
//! state is finite, and that every output is finite, with a typed [`TapeError`]. The
//! `_unchecked` variants check nothing but the lengths (and panic on a wrong one): at a pole
//! they return NaN or infinities, and, since the exact simplification of ν̇ = A⁻¹F may cancel
//! a vanishing factor, possibly finite numbers where A is singular. Neither path tests A for
//! singularity; for that, evaluate [`Quantity::MassMatrix`].
//!
//! The values are those of the derive's generated code bit for bit: the same program, the same
//! operations in the same order. Like the generated code, the tape evaluates each exact form
//! without the cancellation of the trigonometric normal form (sin²θ is not 1 − cos²θ near
//! θ = 0), and refuses an exact constant with no normal `f64` ([`TapeError::Program`] with
//! [`ProgramError::Constant`](super::program::ProgramError::Constant)); see
//! [`super::program`].

use super::error::TapeError;
use super::flat::{lower, Flat, Lowered, Step};
use super::program::Builder;
use crate::algebra::{Format, Printer, RatFunc, Sign};
use crate::mechanics::{Equations, ModelSpec};
use std::cell::Cell;

/// A quantity of the model, as a function of the state y = (q, ν).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Quantity {
    /// The state derivative ẏ = (V(q)ν, A⁻¹F): n + m values.
    Derivative,
    /// ν̇ = A⁻¹F: m values.
    Acceleration,
    /// q̇ = V(q)ν: n values.
    Kinematics,
    /// The mass matrix A(q), row-major: m² values.
    MassMatrix,
    /// The right-hand side F(q, ν) of A ν̇ = F: m values.
    Forces,
    /// The energy integral (not normalized): one value.
    Energy,
    /// The Jacobian ∂ẏᵢ/∂yⱼ of the state derivative, row-major: (n + m)² values.
    Jacobian,
    /// The k-th exact first integral of [`Equations::first_integrals`]: one value.
    Integral(usize),
    /// The gradient ∂I_k/∂y of the k-th first integral: n + m values.
    IntegralGradient(usize),
}

/// The number of quantities other than the first integrals: [`Tape::new`] builds their
/// functions in the order of [`Quantity`], then the integrals, then their gradients.
const FIXED: usize = 7;

/// A parameter as the checks see it.
#[derive(Clone, Debug)]
struct ParameterInfo {
    symbol: String,
    sign: Sign,
}

/// Parameter values checked as [`Tape::bind`] checks them before it runs anything: each finite
/// and within its declared sign, in declaration order, the first failure returned. (Also the
/// generated code's path in `omni simulate`, so that both report a bad value alike.)
///
/// # Errors
/// [`TapeError::ParameterCount`], [`TapeError::NotFiniteParameter`], [`TapeError::Sign`].
pub fn check_parameters(spec: &ModelSpec, params: &[f64]) -> Result<(), TapeError> {
    check_infos(&parameter_infos(spec), params)
}

/// The parameters of a model as the checks see them, in declaration order.
fn parameter_infos(spec: &ModelSpec) -> Vec<ParameterInfo> {
    spec.parameters
        .iter()
        .map(|p| {
            let s = spec.symbols.get(p.symbol);
            ParameterInfo {
                symbol: s.name.clone(),
                sign: s.sign,
            }
        })
        .collect()
}

/// [`check_parameters`] on the infos.
fn check_infos(infos: &[ParameterInfo], params: &[f64]) -> Result<(), TapeError> {
    let expected = infos.len();
    if params.len() != expected {
        return Err(TapeError::ParameterCount {
            expected,
            found: params.len(),
        });
    }
    for (index, (p, &value)) in infos.iter().zip(params).enumerate() {
        let symbol = || p.symbol.clone();
        if !value.is_finite() {
            return Err(TapeError::NotFiniteParameter {
                index,
                symbol: symbol(),
                value,
            });
        }
        let violated = match p.sign {
            Sign::Real => false,
            Sign::Positive => value <= 0.0,
            Sign::NonZero => value == 0.0,
        };
        if violated {
            return Err(TapeError::Sign {
                index,
                symbol: symbol(),
                value,
                assumption: p.sign,
            });
        }
    }
    Ok(())
}

/// The work (units of [`crate::algebra::budget`]) building a tape may spend in its exact
/// arithmetic: the analyses' budget, 10–20 s here. The built-ins' tapes take a small part of it;
/// the Jacobian of a sleigh towing two trailers off the axle (ν̇ of about 22 000 terms a
/// component) would take minutes and gigabytes, and is refused at it.
pub const TAPE_WORK: u64 = crate::algebra::budget::ANALYSIS;

/// A model's equations compiled to an `f64` tape.
#[derive(Clone, Debug)]
pub struct Tape {
    n: usize,
    m: usize,
    /// Whether the exact Jacobian was built ([`Tape::new`]; not [`Tape::without_jacobian`]).
    jacobian: bool,
    integrals: usize,
    parameters: Vec<ParameterInfo>,
    state_names: Vec<String>,
    flat: Flat,
    /// The printed denominators of `flat.divisors`.
    divisor_texts: Vec<String>,
}

/// The state derivative (V(q)ν, ν̇) and, when asked for, its Jacobian, exact (empty
/// otherwise).
fn derivative_and_jacobian(
    eq: &Equations,
    acceleration: &[RatFunc],
    with_jacobian: bool,
) -> (Vec<RatFunc>, Vec<RatFunc>) {
    let spec = &eq.spec;
    let f: Vec<RatFunc> = (0..spec.n())
        .map(|i| spec.velocity_in_nu(i))
        .chain(acceleration.iter().cloned())
        .collect();
    let jac = match with_jacobian {
        true => f.iter().flat_map(|fi| eq.state_gradient(fi)).collect(),
        false => Vec::new(),
    };
    (f, jac)
}

impl Tape {
    /// Compiles a model's equations, the exact Jacobian of the state derivative among them.
    ///
    /// # Errors
    /// [`TapeError::Program`] if an expression reads a variable the model does not bind,
    /// [`TapeError::TooLarge`] beyond `u32` register indexes, [`TapeError::Exhausted`] when
    /// the exact quantities take more than [`TAPE_WORK`].
    pub fn new(eq: &Equations) -> Result<Tape, TapeError> {
        Tape::build(eq, true)
    }

    /// [`Tape::new`] without the Jacobian, which an explicit integrator does not read and
    /// which is most of a large model's tape (a quotient rule on every entry of ν̇):
    /// [`Quantity::Jacobian`] is then [`TapeError::NoJacobian`], every other quantity the same
    /// bit for bit.
    ///
    /// # Errors
    /// As [`Tape::new`].
    pub fn without_jacobian(eq: &Equations) -> Result<Tape, TapeError> {
        Tape::build(eq, false)
    }

    fn build(eq: &Equations, with_jacobian: bool) -> Result<Tape, TapeError> {
        crate::algebra::budget::within(TAPE_WORK, || Tape::build_unbounded(eq, with_jacobian))
            .map_err(TapeError::Exhausted)?
    }

    fn build_unbounded(eq: &Equations, with_jacobian: bool) -> Result<Tape, TapeError> {
        let spec = &eq.spec;
        let (n, m) = (spec.n(), spec.m());
        let acceleration = eq
            .acceleration
            .as_ref()
            .map_err(|why| TapeError::NoAcceleration(why.to_string()))?;
        let (derivative, jacobian) = derivative_and_jacobian(eq, acceleration, with_jacobian);
        let mass: Vec<RatFunc> = eq.mass_matrix.to_rows().into_iter().flatten().collect();
        let kinematics = derivative[..n].to_vec();
        let mut functions: Vec<Vec<RatFunc>> = vec![
            derivative,
            acceleration.clone(),
            kinematics,
            mass,
            eq.rhs.clone(),
            vec![eq.energy.clone()],
            jacobian,
        ];
        let integrals = eq.first_integrals();
        functions.extend(integrals.iter().map(|i| vec![i.expr.clone()]));
        functions.extend(integrals.iter().map(|i| eq.state_gradient(&i.expr)));
        let mut b = Builder::new(spec);
        for (k, outputs) in functions.iter().enumerate() {
            if k > 0 {
                b.begin_function();
            }
            for r in outputs {
                b.output(r)?;
            }
        }
        let program = b.finish();
        let flat = lower(&program, spec.parameters.len(), n, m)?;
        let printer = Printer::new(&spec.symbols);
        let divisor_texts = flat
            .divisors
            .iter()
            .map(|(_, d)| printer.print(&RatFunc::from(d.clone()), Format::Ascii))
            .collect();
        let parameters = parameter_infos(spec);
        let state_names = spec
            .coordinates
            .iter()
            .chain(&spec.pseudovelocities)
            .map(|&i| spec.symbols.get(i).name.clone())
            .collect();
        Ok(Tape {
            n,
            m,
            jacobian: with_jacobian,
            integrals: integrals.len(),
            parameters,
            state_names,
            flat,
            divisor_texts,
        })
    }

    /// Number of coordinates n.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of pseudovelocities m.
    pub fn m(&self) -> usize {
        self.m
    }

    /// Length of the state y = (q, ν), n + m.
    pub fn state_len(&self) -> usize {
        self.n + self.m
    }

    /// Number of parameter values [`Tape::bind`] takes (fields in declaration order, inputs
    /// included).
    pub fn parameter_count(&self) -> usize {
        self.parameters.len()
    }

    /// Number of first integrals.
    pub fn integral_count(&self) -> usize {
        self.integrals
    }

    /// Total number of steps (parameter segment and every function): a size measure.
    pub fn step_count(&self) -> usize {
        self.flat.parameter.len()
            + self
                .flat
                .functions
                .iter()
                .map(|f| f.steps.len())
                .sum::<usize>()
    }

    fn function(&self, q: Quantity) -> Result<&Lowered, TapeError> {
        let count = self.integrals;
        let k = match q {
            Quantity::Integral(k) | Quantity::IntegralGradient(k) if k >= count => {
                return Err(TapeError::NoSuchIntegral { index: k, count })
            }
            Quantity::Integral(k) => FIXED + k,
            Quantity::IntegralGradient(k) => FIXED + count + k,
            Quantity::Derivative => 0,
            Quantity::Acceleration => 1,
            Quantity::Kinematics => 2,
            Quantity::MassMatrix => 3,
            Quantity::Forces => 4,
            Quantity::Energy => 5,
            Quantity::Jacobian if !self.jacobian => return Err(TapeError::NoJacobian),
            Quantity::Jacobian => 6,
        };
        self.flat
            .functions
            .get(k)
            .ok_or(TapeError::Internal("a quantity without a function"))
    }

    /// The number of steps one evaluation of a quantity runs.
    ///
    /// # Errors
    /// [`TapeError::NoSuchIntegral`] for a first integral the model does not have.
    pub fn steps_of(&self, q: Quantity) -> Result<usize, TapeError> {
        Ok(self.function(q)?.steps.len())
    }

    /// The number of values of a quantity.
    ///
    /// # Errors
    /// [`TapeError::NoSuchIntegral`] for a first integral the model does not have.
    pub fn output_len(&self, q: Quantity) -> Result<usize, TapeError> {
        Ok(self.function(q)?.outputs.len())
    }

    /// Binds parameter values (fields in declaration order, inputs included): checks them and
    /// runs the parameter segment once.
    ///
    /// # Errors
    /// [`TapeError::ParameterCount`], [`TapeError::NotFiniteParameter`], [`TapeError::Sign`]
    /// for a value violating its declared `positive`/`nonzero`, and [`TapeError::Vanishes`] when
    /// a parameter-only denominator of the formulas is zero; the first found, in that order
    /// (parameters in declaration order).
    pub fn bind(&self, params: &[f64]) -> Result<Bound<'_>, TapeError> {
        check_infos(&self.parameters, params)?;
        let bound = self.bind_unchecked(params);
        for ((r, _), text) in self.flat.divisors.iter().zip(&self.divisor_texts) {
            let v = bound.regs[*r as usize].get();
            if !(v.is_finite() && v != 0.0) {
                return Err(TapeError::Vanishes {
                    formula: text.clone(),
                    reciprocal: v,
                });
            }
        }
        Ok(bound)
    }

    /// Binds parameter values without checking them.
    ///
    /// # Panics
    /// If `params` does not have [`Tape::parameter_count`] values.
    pub fn bind_unchecked(&self, params: &[f64]) -> Bound<'_> {
        assert_eq!(
            params.len(),
            self.parameters.len(),
            "a tape binds one value per parameter"
        );
        let regs: Vec<Cell<f64>> = self.flat.image.iter().map(|&x| Cell::new(x)).collect();
        for (c, &x) in regs.iter().zip(params) {
            c.set(x);
        }
        run(&self.flat.parameter, &regs);
        Bound { tape: self, regs }
    }
}

/// Runs steps on a register file.
///
/// The register file's length is a power of two and every index is below it, so masking an
/// index changes nothing; it lets the compiler drop the bounds checks (`i & mask < mask + 1`),
/// which measured about a third of a step's instructions.
#[inline]
fn run(steps: &[Step], r: &[Cell<f64>]) {
    let mask = r.len().saturating_sub(1);
    let Some(r) = r.get(..=mask) else {
        return; // an empty register file: no steps either
    };
    let at = |i: u32| &r[i as usize & mask];
    let g = |i: u32| at(i).get();
    for &s in steps {
        match s {
            Step::Neg(d, a) => at(d).set(-g(a)),
            Step::Mul(d, a, b) => at(d).set(g(a) * g(b)),
            Step::Recip(d, a) => at(d).set(1.0 / g(a)),
            Step::Cos(d, a) => at(d).set(g(a).cos()),
            Step::Sin(d, a) => at(d).set(g(a).sin()),
            Step::Add(d, a, b) => at(d).set(g(a) + g(b)),
            Step::Sub(d, a, b) => at(d).set(g(a) - g(b)),
            Step::MulAdd(d, c, a, b) => at(d).set(g(c) + g(a) * g(b)),
            Step::MulSub(d, a, b, c) => at(d).set(g(a) * g(b) - g(c)),
            Step::SinCos(d, e, a) => {
                let (s, c) = g(a).sin_cos();
                at(d).set(s);
                at(e).set(c);
            }
            Step::OneMinusCos(d, s, c) => {
                let (s, c) = (g(s), g(c));
                at(d).set(if c >= 0.0 { s * s / (1.0 + c) } else { 1.0 - c });
            }
            Step::OnePlusCos(d, s, c) => {
                let (s, c) = (g(s), g(c));
                at(d).set(if c >= 0.0 { 1.0 + c } else { s * s / (1.0 - c) });
            }
        }
    }
}

/// A tape with its parameters bound: evaluates quantities at states.
#[derive(Clone, Debug)]
pub struct Bound<'t> {
    tape: &'t Tape,
    /// Parameters, state, constants, then the slots; the parameter segment's values are
    /// set at binding and never overwritten.
    regs: Vec<Cell<f64>>,
}

impl Bound<'_> {
    /// The tape.
    pub fn tape(&self) -> &Tape {
        self.tape
    }

    #[inline]
    fn run_into(&self, f: &Lowered, y: &[f64], out: &mut [f64]) {
        let base = self.tape.flat.state_base;
        for &i in &f.loads {
            let i = i as usize;
            self.regs[base + i].set(y[i]);
        }
        run(&f.steps, &self.regs);
        for (o, &r) in out.iter_mut().zip(&f.outputs) {
            *o = self.regs[r as usize].get();
        }
    }

    /// Evaluates a quantity at y = (q, ν) into `out`, checking nothing but the lengths.
    ///
    /// # Panics
    /// If `y` does not have n + m values, `out` does not have the quantity's length, or the
    /// quantity is a first integral the model does not have (or the Jacobian of a tape built
    /// without it).
    pub fn eval_unchecked(&self, q: Quantity, y: &[f64], out: &mut [f64]) {
        let f = match self.tape.function(q) {
            Ok(f) => f,
            Err(e) => panic!("{e}"),
        };
        assert_eq!(y.len(), self.tape.state_len(), "a state has n + m values");
        assert_eq!(
            out.len(),
            f.outputs.len(),
            "the output has the quantity's length"
        );
        self.run_into(f, y, out);
    }

    /// Evaluates a quantity at y = (q, ν) into `out`, with every check.
    ///
    /// # Errors
    /// [`TapeError::NoSuchIntegral`], [`TapeError::StateLength`], [`TapeError::OutputLength`],
    /// [`TapeError::NotFiniteState`] (the first such value), [`TapeError::NotFiniteOutput`]
    /// (the first such value; `out` then holds every computed value).
    pub fn eval(&self, q: Quantity, y: &[f64], out: &mut [f64]) -> Result<(), TapeError> {
        let f = self.tape.function(q)?;
        let expected = self.tape.state_len();
        if y.len() != expected {
            return Err(TapeError::StateLength {
                expected,
                found: y.len(),
            });
        }
        if out.len() != f.outputs.len() {
            return Err(TapeError::OutputLength {
                expected: f.outputs.len(),
                found: out.len(),
            });
        }
        if let Some(index) = y.iter().position(|x| !x.is_finite()) {
            return Err(TapeError::NotFiniteState {
                index,
                name: self.tape.state_names[index].clone(),
                value: y[index],
            });
        }
        self.run_into(f, y, out);
        match out.iter().position(|x| !x.is_finite()) {
            Some(index) => Err(TapeError::NotFiniteOutput {
                quantity: q,
                index,
                value: out[index],
            }),
            None => Ok(()),
        }
    }

    /// ẏ = (V(q)ν, A⁻¹F) at y, checked ([`Bound::eval`]).
    ///
    /// # Errors
    /// As [`Bound::eval`].
    pub fn derivative(&self, y: &[f64], dy: &mut [f64]) -> Result<(), TapeError> {
        self.eval(Quantity::Derivative, y, dy)
    }

    /// ẏ at y, unchecked ([`Bound::eval_unchecked`]): the fast path for an ODE solver.
    ///
    /// # Panics
    /// If `y` or `dy` does not have n + m values.
    pub fn derivative_unchecked(&self, y: &[f64], dy: &mut [f64]) {
        self.eval_unchecked(Quantity::Derivative, y, dy);
    }

    /// The Jacobian ∂ẏᵢ/∂yⱼ at y into `jac` (row-major, (n + m)²), checked.
    ///
    /// # Errors
    /// As [`Bound::eval`].
    pub fn jacobian(&self, y: &[f64], jac: &mut [f64]) -> Result<(), TapeError> {
        self.eval(Quantity::Jacobian, y, jac)
    }

    /// The Jacobian at y, unchecked.
    ///
    /// # Panics
    /// If `y` does not have n + m values or `jac` (n + m)².
    pub fn jacobian_unchecked(&self, y: &[f64], jac: &mut [f64]) {
        self.eval_unchecked(Quantity::Jacobian, y, jac);
    }
}
