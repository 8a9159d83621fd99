//! Lowering of a [`Program`] to flat `f64` steps on a register file.
//!
//! The register file holds, in order, the parameters, the state y = (q, ν), the constants,
//! then one register per computed slot. Loads, √n constants and plain copies (`k = r`,
//! `out0 = k11`) take no step: their slots alias the register that holds the value. Each sum
//! becomes two-operand steps accumulated left to right, with the same operations in the same
//! order as the emitted Rust (so the values agree bit for bit: Rust does not contract a·b + c
//! into a fused multiply-add).

use super::error::TapeError;
use super::program::{Instr, Op, Program, Term};
use crate::algebra::Poly;
use std::collections::HashMap;

/// One step: destination first, then operands (register indices).
#[derive(Clone, Copy, PartialEq, Debug)]
pub(super) enum Step {
    /// d = −a.
    Neg(u32, u32),
    /// d = a·b.
    Mul(u32, u32, u32),
    /// d = 1/a.
    Recip(u32, u32),
    /// d = cos a.
    Cos(u32, u32),
    /// d = sin a.
    Sin(u32, u32),
    /// d = a + b.
    Add(u32, u32, u32),
    /// d = a − b.
    Sub(u32, u32, u32),
    /// d = c + a·b (two roundings).
    MulAdd(u32, u32, u32, u32),
}

/// A lowered function: its steps and the registers of its outputs.
#[derive(Clone, Debug)]
pub(super) struct Lowered {
    pub steps: Vec<Step>,
    pub outputs: Vec<u32>,
}

/// A lowered program.
#[derive(Clone, Debug)]
pub(super) struct Flat {
    /// The register file before binding: constants set, everything else NaN.
    pub image: Vec<f64>,
    /// Where the state y begins in the register file (after the parameters).
    pub state_base: usize,
    /// The parameter segment.
    pub parameter: Vec<Step>,
    /// The functions, in the program's order.
    pub functions: Vec<Lowered>,
    /// Registers of the parameter-only reciprocals and their denominators.
    pub divisors: Vec<(u32, Poly)>,
}

/// A summand as operands: a register, its negative, or a product of two registers.
enum Operand {
    Plain(u32),
    Neg(u32),
    Prod(u32, u32),
}

struct Lowerer {
    image: Vec<f64>,
    consts: HashMap<u64, u32>,
    /// The register of each slot (`u32::MAX` until assigned).
    map: Vec<u32>,
    params: usize,
    coordinates: usize,
    pseudovelocities: usize,
}

fn index(i: usize) -> Result<u32, TapeError> {
    u32::try_from(i).map_err(|_| TapeError::TooLarge)
}

impl Lowerer {
    fn register(&mut self, init: f64) -> Result<u32, TapeError> {
        let r = index(self.image.len())?;
        self.image.push(init);
        Ok(r)
    }

    fn constant(&mut self, c: f64) -> Result<u32, TapeError> {
        if let Some(&r) = self.consts.get(&c.to_bits()) {
            return Ok(r);
        }
        let r = self.register(c)?;
        self.consts.insert(c.to_bits(), r);
        Ok(r)
    }

    fn of(&self, s: super::program::Slot) -> Result<u32, TapeError> {
        match self.map.get(s.index()) {
            Some(&r) if r != u32::MAX => Ok(r),
            _ => Err(TapeError::Internal("a slot is read before it is assigned")),
        }
    }

    fn operand(&mut self, t: Term) -> Result<Operand, TapeError> {
        Ok(match t {
            Term::Const(c) => Operand::Plain(self.constant(c)?),
            Term::Slot(x) => Operand::Plain(self.of(x)?),
            Term::Neg(x) => Operand::Neg(self.of(x)?),
            Term::Scaled(c, x) => Operand::Prod(self.constant(c)?, self.of(x)?),
            Term::Product(k, x) => Operand::Prod(self.of(k)?, self.of(x)?),
        })
    }

    /// Σ terms into `d`, left to right. Returns the register holding the sum: `d`, or the
    /// single plain term's own register (then no step was taken).
    fn sum(&mut self, terms: &[Term], d: u32, out: &mut Vec<Step>) -> Result<u32, TapeError> {
        let mut acc: Option<u32> = None;
        for &t in terms {
            let step = match (acc, self.operand(t)?) {
                (None, Operand::Plain(a)) => {
                    acc = Some(a);
                    continue;
                }
                (None, Operand::Neg(a)) => Step::Neg(d, a),
                (None, Operand::Prod(a, b)) => Step::Mul(d, a, b),
                (Some(x), Operand::Plain(a)) => Step::Add(d, x, a),
                (Some(x), Operand::Neg(a)) => Step::Sub(d, x, a),
                (Some(x), Operand::Prod(a, b)) => Step::MulAdd(d, x, a, b),
            };
            out.push(step);
            acc = Some(d);
        }
        match acc {
            Some(r) => Ok(r),
            None => self.constant(0.0),
        }
    }

    /// Lowers one instruction; `param` says which segment it is in.
    fn instr(&mut self, i: &Instr, param: bool, out: &mut Vec<Step>) -> Result<(), TapeError> {
        let (p, n, m) = (self.params, self.coordinates, self.pseudovelocities);
        let r = match (&i.op, param) {
            (Op::Parameter(k), true) if *k < p => index(*k)?,
            (Op::Coordinate(k), false) if *k < n => index(p + k)?,
            (Op::Pseudovelocity(a), false) if *a < m => index(p + n + a)?,
            (Op::Parameter(_) | Op::Coordinate(_) | Op::Pseudovelocity(_), _) => {
                return Err(TapeError::Internal(
                    "a load out of range or in the wrong segment",
                ))
            }
            (Op::Sqrt(k), _) => self.constant(f64::from(*k).sqrt())?,
            (op, _) => self.compute(op, out)?,
        };
        match self.map.get_mut(i.dest.index()) {
            Some(slot) => *slot = r,
            None => {
                return Err(TapeError::Internal(
                    "an instruction assigns an unknown slot",
                ))
            }
        }
        Ok(())
    }

    /// The register holding a computed value (a fresh one, unless the value is a copy).
    fn compute(&mut self, op: &Op, out: &mut Vec<Step>) -> Result<u32, TapeError> {
        let unary = |l: &mut Self, x, f: fn(u32, u32) -> Step, out: &mut Vec<Step>| {
            let a = l.of(x)?;
            let d = l.register(f64::NAN)?;
            out.push(f(d, a));
            Ok::<u32, TapeError>(d)
        };
        match op {
            Op::Cos(x) => unary(self, *x, Step::Cos, out),
            Op::Sin(x) => unary(self, *x, Step::Sin, out),
            Op::Recip(x) => unary(self, *x, Step::Recip, out),
            Op::Mul(x, y) => {
                let (a, b) = (self.of(*x)?, self.of(*y)?);
                let d = self.register(f64::NAN)?;
                out.push(Step::Mul(d, a, b));
                Ok(d)
            }
            // Zero, a constant or a copy: an alias, no step.
            Op::Sum(terms) if terms.is_empty() => self.constant(0.0),
            Op::Sum(terms) if terms.len() == 1 => match terms[0] {
                Term::Const(c) => self.constant(c),
                Term::Slot(x) => self.of(x),
                _ => {
                    let d = self.register(f64::NAN)?;
                    self.sum(terms, d, out)
                }
            },
            Op::Sum(terms) => {
                let d = self.register(f64::NAN)?;
                self.sum(terms, d, out)
            }
            Op::RecipSum(terms) => {
                let d = self.register(f64::NAN)?;
                let s = self.sum(terms, d, out)?;
                out.push(Step::Recip(d, s));
                Ok(d)
            }
            Op::Quotient { numer, recip, .. } => {
                let r = self.of(*recip)?;
                let d = self.register(f64::NAN)?;
                let s = self.sum(numer, d, out)?;
                out.push(Step::Mul(d, s, r));
                Ok(d)
            }
            Op::Parameter(_) | Op::Coordinate(_) | Op::Pseudovelocity(_) | Op::Sqrt(_) => {
                Err(TapeError::Internal("a load is not computed"))
            }
        }
    }
}

/// Lowers a program over `params` parameters and a state of n coordinates and m
/// pseudovelocities.
pub(super) fn lower(
    program: &Program,
    params: usize,
    n: usize,
    m: usize,
) -> Result<Flat, TapeError> {
    let state = n.checked_add(m).ok_or(TapeError::TooLarge)?;
    let fixed = params.checked_add(state).ok_or(TapeError::TooLarge)?;
    let mut l = Lowerer {
        image: vec![f64::NAN; fixed],
        consts: HashMap::new(),
        map: vec![u32::MAX; program.names.len()],
        params,
        coordinates: n,
        pseudovelocities: m,
    };
    let mut parameter = Vec::new();
    for i in &program.parameter {
        l.instr(i, true, &mut parameter)?;
    }
    let mut functions = Vec::with_capacity(program.functions.len());
    for f in &program.functions {
        let mut steps = Vec::new();
        for i in &f.state {
            l.instr(i, false, &mut steps)?;
        }
        let outputs = f
            .outputs
            .iter()
            .map(|&s| l.of(s))
            .collect::<Result<_, _>>()?;
        functions.push(Lowered { steps, outputs });
    }
    let divisors = program
        .divisors
        .iter()
        .map(|(s, d)| Ok((l.of(*s)?, d.clone())))
        .collect::<Result<_, TapeError>>()?;
    Ok(Flat {
        image: l.image,
        state_base: params,
        parameter,
        functions,
        divisors,
    })
}
