//! Lowering of a [`Program`] to flat `f64` steps on a register file.
//!
//! The register file holds, in order, the parameters, the state y = (q, ν), the constants,
//! then one register per computed slot, padded to a power of two. Loads, √n constants and
//! plain copies (`k = r`, `out0 = k11`) take no step: their slots alias the register that
//! holds the value. Each sum becomes steps accumulated left to right, the first two terms
//! fused where an exact identity allows (a·b + x = x + a·b, −a + b = b − a), and the sin and cos
//! of one angle are one step. The operations and their order are the emitted Rust's, so the
//! values agree bit for bit (Rust does not contract a·b + c into a fused multiply-add, and
//! `sin_cos` returns what `sin` and `cos` do). The stable 1 ∓ cos x of an angle is one step,
//! with the emitted code's branch and operations.

use super::error::TapeError;
use super::program::{Instr, Op, Program, Slot, Term};
use crate::algebra::Poly;
use std::collections::{HashMap, HashSet};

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
    /// d = a·b − c (two roundings).
    MulSub(u32, u32, u32, u32),
    /// (d, e) = (sin a, cos a), one step for the two atoms of one angle.
    SinCos(u32, u32, u32),
    /// d = 1 − c from s = sin x, c = cos x: `if c >= 0 { s·s / (1 + c) } else { 1 − c }`.
    OneMinusCos(u32, u32, u32),
    /// d = 1 + c from s = sin x, c = cos x: `if c >= 0 { 1 + c } else { s·s / (1 − c) }`.
    OnePlusCos(u32, u32, u32),
}

/// A lowered function: the state values it reads, its steps and the registers of its outputs.
#[derive(Clone, Debug)]
pub(super) struct Lowered {
    /// Indices into y of the values read, ascending. They are copied into the register file
    /// one by one: a bulk copy (memmove's wide, overlapping stores) defeats store-to-load
    /// forwarding for the steps that read them at once, which measured 5× slower.
    pub loads: Vec<u32>,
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
    /// Angles of the current segment whose sin and cos are both taken.
    pairs: HashSet<Slot>,
    /// The (sin, cos) registers of a pair already computed.
    sincos: HashMap<Slot, (u32, u32)>,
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

    fn of(&self, s: Slot) -> Result<u32, TapeError> {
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
    /// single plain term's own register (then no step was taken). The first two terms are one
    /// step where an exact identity allows (IEEE addition commutes, and x − y is x + (−y)).
    fn sum(&mut self, terms: &[Term], d: u32, out: &mut Vec<Step>) -> Result<u32, TapeError> {
        let ops = terms
            .iter()
            .map(|&t| self.operand(t))
            .collect::<Result<Vec<_>, _>>()?;
        let mut rest = ops.into_iter();
        let (first, second) = match (rest.next(), rest.next()) {
            (None, _) => return self.constant(0.0),
            (Some(Operand::Plain(a)), None) => return Ok(a),
            (Some(f), s) => (f, s),
        };
        let pair = match (&first, &second) {
            (Operand::Plain(a), Some(Operand::Plain(b))) => Some(Step::Add(d, *a, *b)),
            (Operand::Plain(a), Some(Operand::Neg(b))) => Some(Step::Sub(d, *a, *b)),
            (Operand::Plain(x), Some(Operand::Prod(a, b))) => Some(Step::MulAdd(d, *x, *a, *b)),
            (Operand::Neg(a), Some(Operand::Plain(b))) => Some(Step::Sub(d, *b, *a)),
            (Operand::Prod(a, b), Some(Operand::Plain(x))) => Some(Step::MulAdd(d, *x, *a, *b)),
            (Operand::Prod(a, b), Some(Operand::Neg(x))) => Some(Step::MulSub(d, *a, *b, *x)),
            _ => None,
        };
        let later = match pair {
            Some(step) => {
                out.push(step);
                None
            }
            None => {
                out.push(match first {
                    Operand::Plain(_) => return Err(TapeError::Internal("an unpaired plain term")),
                    Operand::Neg(a) => Step::Neg(d, a),
                    Operand::Prod(a, b) => Step::Mul(d, a, b),
                });
                second
            }
        };
        for op in later.into_iter().chain(rest) {
            out.push(match op {
                Operand::Plain(a) => Step::Add(d, d, a),
                Operand::Neg(a) => Step::Sub(d, d, a),
                Operand::Prod(a, b) => Step::MulAdd(d, d, a, b),
            });
        }
        Ok(d)
    }

    /// Finds the angles of a segment whose sin and cos are both taken.
    fn begin_segment(&mut self, instrs: &[Instr]) {
        let (mut sin, mut cos) = (HashSet::new(), HashSet::new());
        for i in instrs {
            match i.op {
                Op::Sin(x) => sin.insert(x),
                Op::Cos(x) => cos.insert(x),
                _ => false,
            };
        }
        self.pairs = sin.intersection(&cos).copied().collect();
        self.sincos.clear();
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
            Op::Cos(x) | Op::Sin(x) if self.pairs.contains(x) => {
                let (s, c) = match self.sincos.get(x) {
                    Some(&sc) => sc,
                    None => {
                        let a = self.of(*x)?;
                        let sc = (self.register(f64::NAN)?, self.register(f64::NAN)?);
                        out.push(Step::SinCos(sc.0, sc.1, a));
                        self.sincos.insert(*x, sc);
                        sc
                    }
                };
                Ok(if matches!(op, Op::Sin(_)) { s } else { c })
            }
            Op::Cos(x) => unary(self, *x, Step::Cos, out),
            Op::Sin(x) => unary(self, *x, Step::Sin, out),
            Op::Recip(x) => unary(self, *x, Step::Recip, out),
            Op::OneMinusCos { sin, cos } | Op::OnePlusCos { sin, cos } => {
                let (a, b) = (self.of(*sin)?, self.of(*cos)?);
                let d = self.register(f64::NAN)?;
                out.push(if matches!(op, Op::OnePlusCos { .. }) {
                    Step::OnePlusCos(d, a, b)
                } else {
                    Step::OneMinusCos(d, a, b)
                });
                Ok(d)
            }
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
        pairs: HashSet::new(),
        sincos: HashMap::new(),
    };
    let mut parameter = Vec::new();
    l.begin_segment(&program.parameter);
    for i in &program.parameter {
        l.instr(i, true, &mut parameter)?;
    }
    let mut functions = Vec::with_capacity(program.functions.len());
    for f in &program.functions {
        let mut steps = Vec::new();
        let mut loads = Vec::new();
        l.begin_segment(&f.state);
        for i in &f.state {
            l.instr(i, false, &mut steps)?;
            match i.op {
                Op::Coordinate(k) => loads.push(index(k)?),
                Op::Pseudovelocity(a) => loads.push(index(n + a)?),
                _ => {}
            }
        }
        loads.sort_unstable();
        let outputs = f
            .outputs
            .iter()
            .map(|&s| l.of(s))
            .collect::<Result<_, _>>()?;
        functions.push(Lowered {
            loads,
            steps,
            outputs,
        });
    }
    let divisors = program
        .divisors
        .iter()
        .map(|(s, d)| Ok((l.of(*s)?, d.clone())))
        .collect::<Result<_, TapeError>>()?;
    // A power-of-two register file: see `tape::run`.
    let size = l.image.len().max(1).checked_next_power_of_two();
    l.image.resize(size.ok_or(TapeError::TooLarge)?, f64::NAN);
    Ok(Flat {
        image: l.image,
        state_base: params,
        parameter,
        functions,
        divisors,
    })
}
