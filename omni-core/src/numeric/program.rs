//! Straight-line programs built from exact expressions: the one hash-consing and hoisting
//! strategy behind both the derive's emitted Rust (`omni-derive/src/codegen.rs`) and the
//! run-time tape ([`super::tape`]).
//!
//! A [`Builder`] turns rational functions over a [`ModelSpec`]'s variables into instructions
//! on slots. It evaluates only the variables its outputs use, shares every repeated variable,
//! power, monomial, coefficient and reciprocal, and puts everything that depends on the
//! parameters alone into one parameter segment: each polynomial is grouped by its monomials in
//! the state (q, ν), and the coefficient of each group, a polynomial in the parameters over a
//! parameter-only denominator, is one hoisted slot. What depends on the state goes into the
//! state segment of the current [`Function`]; several functions share one parameter segment.

use crate::algebra::{Monomial, Poly, RatFunc, Role, Var, Q};
use crate::mechanics::ModelSpec;
use num_traits::{One, ToPrimitive};
use std::collections::HashMap;
use std::fmt;

/// A slot (an SSA value) of a program: an index into [`Program::names`].
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct Slot(pub u32);

impl Slot {
    /// The slot's index as a `usize`.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// The letter of a temporary's name in emitted code.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Prefix {
    /// `p`: a parameter-only variable, power or monomial.
    Parameter,
    /// `s`: a state-dependent value.
    State,
    /// `k`: a hoisted coefficient or a parameter-only reciprocal.
    Coefficient,
    /// `r`: a square root constant √n.
    Radical,
}

impl Prefix {
    /// The letter.
    pub fn letter(self) -> char {
        match self {
            Prefix::Parameter => 'p',
            Prefix::State => 's',
            Prefix::Coefficient => 'k',
            Prefix::Radical => 'r',
        }
    }
}

/// How a slot is named in emitted code.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Name {
    /// A temporary: its letter and its creation number (unique across the letters, from 1).
    Temp(Prefix, usize),
    /// The i-th output of its function (`out3`).
    Output(usize),
}

/// One summand of a [`Op::Sum`]; constants are the `f64` nearest to the exact coefficient.
#[derive(Clone, Copy, PartialEq, Debug)]
pub enum Term {
    /// A constant c.
    Const(f64),
    /// A slot x.
    Slot(Slot),
    /// −x.
    Neg(Slot),
    /// c·x.
    Scaled(f64, Slot),
    /// k·x, k a hoisted coefficient.
    Product(Slot, Slot),
}

/// The value an instruction assigns to its slot.
#[derive(Clone, PartialEq, Debug)]
pub enum Op {
    /// The k-th parameter (struct field, in declaration order).
    Parameter(usize),
    /// The i-th coordinate qᵢ.
    Coordinate(usize),
    /// The α-th pseudovelocity ν_α.
    Pseudovelocity(usize),
    /// √n, correctly rounded.
    Sqrt(u32),
    /// cos x.
    Cos(Slot),
    /// sin x.
    Sin(Slot),
    /// x·y.
    Mul(Slot, Slot),
    /// 1/x.
    Recip(Slot),
    /// t₁ + t₂ + … left to right (0 when empty).
    Sum(Vec<Term>),
    /// 1/(t₁ + t₂ + …).
    RecipSum(Vec<Term>),
    /// (t₁ + t₂ + …)·r; `grouped` says whether emitted code parenthesizes the sum (it does
    /// not change the value: the product is taken last either way).
    Quotient {
        /// The summands.
        numer: Vec<Term>,
        /// The reciprocal multiplied in.
        recip: Slot,
        /// Whether the sum is written in parentheses.
        grouped: bool,
    },
}

/// An assignment `dest = op`.
#[derive(Clone, PartialEq, Debug)]
pub struct Instr {
    /// The slot assigned (each slot exactly once).
    pub dest: Slot,
    /// Its value.
    pub op: Op,
}

/// One function of a program: a state segment and its outputs.
#[derive(Clone, PartialEq, Debug, Default)]
pub struct Function {
    /// State-dependent instructions in order; they read the parameter segment's slots and
    /// their own, never another function's.
    pub state: Vec<Instr>,
    /// The output slots, in order (each assigned in `state`).
    pub outputs: Vec<Slot>,
}

/// A straight-line program: one parameter segment, then functions.
///
/// Invariant: every slot is assigned by exactly one instruction, after the slots it reads (in
/// the parameter segment, or earlier in the same function's state segment).
#[derive(Clone, PartialEq, Debug, Default)]
pub struct Program {
    /// The name of each slot, indexed by [`Slot`].
    pub names: Vec<Name>,
    /// The instructions that depend on the parameters alone, in order.
    pub parameter: Vec<Instr>,
    /// The functions, in the order they were begun.
    pub functions: Vec<Function>,
    /// The parameter-only reciprocals 1/d and their denominators d: the quantities a check of
    /// the parameters must find nonzero.
    pub divisors: Vec<(Slot, Poly)>,
}

/// Why a program could not be built.
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum ProgramError {
    /// A variable that is not a parameter, input, combination, coordinate or pseudovelocity.
    Unbound(String),
    /// More slots than `u32` indexes.
    TooManySlots,
    /// A zero or unnegatable exponent (a monomial out of normal form).
    Exponent(i32),
}

impl fmt::Display for ProgramError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProgramError::Unbound(name) => write!(f, "variable `{name}` has no binding"),
            ProgramError::TooManySlots => write!(f, "the program has more than 2³² slots"),
            ProgramError::Exponent(e) => write!(f, "exponent {e} out of normal form"),
        }
    }
}

impl std::error::Error for ProgramError {}

/// The `f64` nearest to an exact coefficient (NaN when it has none), as every consumer of a
/// program evaluates it.
pub fn constant(c: &Q) -> f64 {
    c.to_f64().unwrap_or(f64::NAN)
}

#[derive(Hash, PartialEq, Eq, Clone)]
enum Key {
    Var(Var),
    Pow(Var, i32),
    Mono(Monomial),
    Coeff(Poly, Poly),
    Recip(Poly),
}

/// A parameter-only coefficient: a constant, or a slot.
enum Factor {
    Const(f64),
    Slot(Slot),
}

/// A program under construction.
pub struct Builder<'a> {
    spec: &'a ModelSpec,
    program: Program,
    /// Hash-consed values; state entries are dropped when a new function begins.
    cache: HashMap<Key, Slot>,
    /// Whether each slot lies in the parameter segment.
    in_parameters: Vec<bool>,
    next: usize,
}

impl<'a> Builder<'a> {
    /// A builder with an empty parameter segment and one open function.
    pub fn new(spec: &'a ModelSpec) -> Self {
        Builder {
            spec,
            program: Program {
                functions: vec![Function::default()],
                ..Program::default()
            },
            cache: HashMap::new(),
            in_parameters: Vec::new(),
            next: 0,
        }
    }

    /// The program so far.
    pub fn program(&self) -> &Program {
        &self.program
    }

    /// The finished program.
    pub fn finish(self) -> Program {
        self.program
    }

    /// Starts a new function: later state values are computed afresh in it (the parameter
    /// segment stays shared).
    pub fn begin_function(&mut self) {
        let inp = &self.in_parameters;
        self.cache.retain(|_, s| inp[s.index()]);
        self.program.functions.push(Function::default());
    }

    /// Appends an output of the current function computing `r`.
    ///
    /// # Errors
    /// As [`Builder::value`].
    pub fn output(&mut self, r: &RatFunc) -> Result<Slot, ProgramError> {
        let op = self.value(r)?;
        let f = self.program.functions.len() - 1;
        let i = self.program.functions[f].outputs.len();
        let dest = self.slot(Name::Output(i), false)?;
        let fun = &mut self.program.functions[f];
        fun.state.push(Instr { dest, op });
        fun.outputs.push(dest);
        Ok(dest)
    }

    fn is_param(&self, v: Var) -> bool {
        self.spec.is_parameter_var(v)
    }

    fn slot(&mut self, name: Name, param: bool) -> Result<Slot, ProgramError> {
        let s = u32::try_from(self.program.names.len()).map_err(|_| ProgramError::TooManySlots)?;
        self.program.names.push(name);
        self.in_parameters.push(param);
        Ok(Slot(s))
    }

    /// A fresh temporary assigned `op`, in the parameter segment when `param`.
    fn define(&mut self, prefix: Prefix, param: bool, op: Op) -> Result<Slot, ProgramError> {
        self.next = self.next.checked_add(1).ok_or(ProgramError::TooManySlots)?;
        let dest = self.slot(Name::Temp(prefix, self.next), param)?;
        let instr = Instr { dest, op };
        if param {
            self.program.parameter.push(instr);
        } else {
            let f = self.program.functions.len() - 1;
            self.program.functions[f].state.push(instr);
        }
        Ok(dest)
    }

    fn prefix(param: bool) -> Prefix {
        if param {
            Prefix::Parameter
        } else {
            Prefix::State
        }
    }

    fn var(&mut self, v: Var) -> Result<Slot, ProgramError> {
        if let Some(&s) = self.cache.get(&Key::Var(v)) {
            return Ok(s);
        }
        let spec = self.spec;
        let param = self.is_param(v);
        let (prefix, op) = match (v.role(), v.symbol()) {
            (Role::Sqrt, _) | (_, None) => (Prefix::Radical, Op::Sqrt(v.raw())),
            (Role::Real | Role::NonZero, Some(i)) => {
                let op = if let Some((_, def)) = spec.combinations.iter().find(|(c, _)| *c == i) {
                    // A named input combination: computed from the field inputs.
                    self.value(def)?
                } else if let Some(k) = spec.parameters.iter().position(|p| p.symbol == i) {
                    Op::Parameter(k)
                } else if let Some(k) = spec.coordinates.iter().position(|&c| c == i) {
                    Op::Coordinate(k)
                } else if let Some(k) = spec.pseudovelocities.iter().position(|&c| c == i) {
                    Op::Pseudovelocity(k)
                } else {
                    return Err(ProgramError::Unbound(spec.symbols.get(i).name.clone()));
                };
                (Self::prefix(param), op)
            }
            (Role::Cos | Role::Sin, Some(i)) => {
                let x = self.var(spec.symbols.var(i))?;
                let op = if v.role() == Role::Cos {
                    Op::Cos(x)
                } else {
                    Op::Sin(x)
                };
                (Self::prefix(param), op)
            }
        };
        let s = self.define(prefix, param, op)?;
        self.cache.insert(Key::Var(v), s);
        Ok(s)
    }

    /// vᵉ by repeated squaring; a negative power is the reciprocal of the positive one.
    fn pow(&mut self, v: Var, e: i32) -> Result<Slot, ProgramError> {
        if e == 1 {
            return self.var(v);
        }
        if e == 0 {
            return Err(ProgramError::Exponent(e));
        }
        if let Some(&s) = self.cache.get(&Key::Pow(v, e)) {
            return Ok(s);
        }
        let param = self.is_param(v);
        let op = if e < 0 {
            let p = self.pow(v, e.checked_neg().ok_or(ProgramError::Exponent(e))?)?;
            Op::Recip(p)
        } else if e % 2 == 0 {
            let h = self.pow(v, e / 2)?;
            Op::Mul(h, h)
        } else {
            let h = self.pow(v, e - 1)?;
            let x = self.var(v)?;
            Op::Mul(h, x)
        };
        let s = self.define(Self::prefix(param), param, op)?;
        self.cache.insert(Key::Pow(v, e), s);
        Ok(s)
    }

    /// A product of powers; prefixes are shared.
    fn mono(&mut self, m: &Monomial) -> Result<Option<Slot>, ProgramError> {
        let f = m.factors();
        let Some((&(v, e), init)) = f.split_last() else {
            return Ok(None);
        };
        if init.is_empty() {
            return self.pow(v, e).map(Some);
        }
        if let Some(&s) = self.cache.get(&Key::Mono(m.clone())) {
            return Ok(Some(s));
        }
        let head = Monomial::from_factors(init.to_vec());
        let h = match self.mono(&head)? {
            Some(h) => h,
            None => return Err(ProgramError::Exponent(0)),
        };
        let t = self.pow(v, e)?;
        let param = f.iter().all(|x| self.is_param(x.0));
        let s = self.define(Self::prefix(param), param, Op::Mul(h, t))?;
        self.cache.insert(Key::Mono(m.clone()), s);
        Ok(Some(s))
    }

    /// Σ c·m over the terms of a polynomial.
    fn sum(&mut self, p: &Poly) -> Result<Vec<Term>, ProgramError> {
        if p.is_zero() {
            return Ok(vec![Term::Const(0.0)]);
        }
        let mut parts = Vec::with_capacity(p.len());
        for (m, c) in p.terms() {
            let t = match (self.mono(m)?, c.is_one(), (-c).is_one()) {
                (None, _, _) => Term::Const(constant(c)),
                (Some(x), true, _) => Term::Slot(x),
                (Some(x), _, true) => Term::Neg(x),
                (Some(x), _, _) => Term::Scaled(constant(c), x),
            };
            parts.push(t);
        }
        Ok(parts)
    }

    /// A hoisted parameter-only value `num / den`.
    fn coefficient(&mut self, num: &Poly, den: &Poly) -> Result<Factor, ProgramError> {
        if den.is_one() {
            if let Some(c) = num.as_constant() {
                return Ok(Factor::Const(constant(&c)));
            }
            if num.len() == 1 && num.terms()[0].1.is_one() {
                if let Some(x) = self.mono(&num.terms()[0].0)? {
                    return Ok(Factor::Slot(x));
                }
            }
        }
        let key = Key::Coeff(num.clone(), den.clone());
        if let Some(&s) = self.cache.get(&key) {
            return Ok(Factor::Slot(s));
        }
        let unit = num.as_constant().filter(|c| c.is_one() || (-c).is_one());
        let op = if den.is_one() {
            Op::Sum(self.sum(num)?)
        } else if let Some(c) = unit {
            // ±1/den: no multiplication by ±1.
            let r = self.recip(den)?;
            Op::Sum(vec![if c.is_one() {
                Term::Slot(r)
            } else {
                Term::Neg(r)
            }])
        } else {
            let numer = self.sum(num)?;
            let recip = self.recip(den)?;
            Op::Quotient {
                numer,
                recip,
                grouped: num.len() != 1,
            }
        };
        let s = self.define(Prefix::Coefficient, true, op)?;
        self.cache.insert(key, s);
        Ok(Factor::Slot(s))
    }

    fn recip(&mut self, den: &Poly) -> Result<Slot, ProgramError> {
        if let Some(&s) = self.cache.get(&Key::Recip(den.clone())) {
            return Ok(s);
        }
        let d = self.sum(den)?;
        let param = den.vars().into_iter().all(|v| self.is_param(v));
        let prefix = if param {
            Prefix::Coefficient
        } else {
            Prefix::State
        };
        let s = self.define(prefix, param, Op::RecipSum(d))?;
        if param {
            self.program.divisors.push((s, den.clone()));
        }
        self.cache.insert(Key::Recip(den.clone()), s);
        Ok(s)
    }

    /// The value of a rational function, its parts defined in the program: the numerator
    /// grouped by state monomial, each group's parameter coefficient hoisted, and a state
    /// denominator's reciprocal multiplied in last.
    ///
    /// # Errors
    /// [`ProgramError::Unbound`] for a variable the spec does not bind; the other variants
    /// when a limit is exceeded.
    pub fn value(&mut self, r: &RatFunc) -> Result<Op, ProgramError> {
        if r.is_zero() {
            return Ok(Op::Sum(Vec::new()));
        }
        let den = r.denom().clone();
        let den_param = den.vars().into_iter().all(|v| self.is_param(v));
        let (coef_den, state_den) = if den_param {
            (den, None)
        } else {
            (Poly::one(), Some(den))
        };
        // Group the numerator by state monomial, in order of first appearance.
        let mut groups: Vec<(Monomial, Vec<(Monomial, Q)>)> = Vec::new();
        let mut index: HashMap<Monomial, usize> = HashMap::new();
        for (m, c) in r.numer().terms() {
            let (s, p) = m.split(|v| !self.is_param(v));
            match index.get(&s) {
                Some(&g) => groups[g].1.push((p, c.clone())),
                None => {
                    index.insert(s.clone(), groups.len());
                    groups.push((s, vec![(p, c.clone())]));
                }
            }
        }
        let mut parts = Vec::with_capacity(groups.len());
        for (s, terms) in groups {
            let coef = Poly::from_terms(terms);
            let unit = coef_den.is_one() && (coef.is_one() || (-&coef).is_one());
            let t = match self.mono(&s)? {
                None => match self.coefficient(&coef, &coef_den)? {
                    Factor::Const(c) => Term::Const(c),
                    Factor::Slot(k) => Term::Slot(k),
                },
                Some(x) if unit && coef.is_one() => Term::Slot(x),
                Some(x) if unit => Term::Neg(x),
                Some(x) => match self.coefficient(&coef, &coef_den)? {
                    Factor::Const(c) => Term::Scaled(c, x),
                    Factor::Slot(k) => Term::Product(k, x),
                },
            };
            parts.push(t);
        }
        Ok(match state_den {
            None => Op::Sum(parts),
            Some(d) => Op::Quotient {
                numer: parts,
                recip: self.recip(&d)?,
                grouped: true,
            },
        })
    }
}
