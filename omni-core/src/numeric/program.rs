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
//!
//! # Precision: no cancellation from the normal form
//!
//! The exact layer writes sin²x as 1 − cos²x, so a term the user wrote as m·sin²θ would be
//! evaluated as m − m·cos²θ: near θ = 0 (or π) that difference of two nearly equal numbers
//! loses all relative precision (at θ = 10⁻⁸ it is 0), and so would det A, A⁻¹F and the
//! energy. The builder therefore groups the terms of each state polynomial (a numerator, a
//! state denominator) by their monomial μ in the state with the cosines taken out (ν, q and
//! sines), and factors the powers of 1 − cos x and 1 + cos x out of each group's polynomial in
//! the cosines and parameters, exactly: G = (1 − c)ᵃ (1 + c)ᵇ Q with Q(c = ±1) ≢ 0, tested by
//! exact division. A group with such a factor is evaluated as μ · (1 − c)ᵃ (1 + c)ᵇ · Q, with
//! (1 − c)ᵏ (1 + c)ᵏ written sin²ᵏx (k = min(a, b): a sin²θ the user wrote is sin θ · sin θ
//! again, no branch) and what is left of one factor computed without cancellation
//! ([`Op::OneMinusCos`], [`Op::OnePlusCos`]: 1 − c = sin²x / (1 + c) when c ≥ 0, and
//! 1 + c = sin²x / (1 − c) when c < 0). What is left, Q and the groups without such a factor, has no cancellation from the
//! normal form near cos x = ±1 (there Q is near its nonzero value at ±1), and none near
//! cos x = 0 either, where the normal form's cosines are the small atoms. A cancellation the
//! model itself writes, U = mgl(1 − cos θ), is factored the same way and so computed stably
//! too. Polynomials without such a factor are built exactly as before, term for term.
//!
//! Parameter-only quantities (hoisted coefficients, the divisors `validate` checks) are
//! evaluated as written; only a parameter angle's cosine inside a state group is factored.
//!
//! # Constants
//!
//! Every exact coefficient becomes the nearest `f64` ([`constant`]); one that has no normal
//! `f64` (it overflows to ±∞, or underflows to a subnormal or 0, e.g. 10⁻⁴⁰⁰) is refused with
//! [`ProgramError::Constant`] rather than silently becoming 0 or ∞: the model should be
//! written in other units.

use crate::algebra::{Monomial, Poly, RatFunc, Role, Var, Q};
use crate::mechanics::ModelSpec;
use num_traits::{One, ToPrimitive, Zero};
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
    /// 1 − cos x of an angle, from its `sin` and `cos` slots, without cancellation:
    /// `if cos >= 0 { sin·sin / (1 + cos) } else { 1 − cos }`.
    OneMinusCos {
        /// sin x.
        sin: Slot,
        /// cos x.
        cos: Slot,
    },
    /// 1 + cos x of an angle, from its `sin` and `cos` slots, without cancellation:
    /// `if cos >= 0 { 1 + cos } else { sin·sin / (1 − cos) }`.
    OnePlusCos {
        /// sin x.
        sin: Slot,
        /// cos x.
        cos: Slot,
    },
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
    /// An exact constant with no normal `f64`: it would overflow to ±∞ or underflow to a
    /// subnormal or 0 (the constant, printed exactly).
    Constant(String),
}

impl fmt::Display for ProgramError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProgramError::Unbound(name) => write!(f, "variable `{name}` has no binding"),
            ProgramError::TooManySlots => write!(f, "the program has more than 2³² slots"),
            ProgramError::Exponent(e) => write!(f, "exponent {e} out of normal form"),
            ProgramError::Constant(c) => write!(
                f,
                "the exact constant {c} has no normal f64 (it would overflow to infinity or \
                 underflow to zero); write the model in other units"
            ),
        }
    }
}

impl std::error::Error for ProgramError {}

/// The `f64` nearest to an exact coefficient, as every consumer of a program evaluates it.
///
/// # Errors
/// [`ProgramError::Constant`] when it has no normal `f64`: a nonzero constant whose nearest
/// `f64` is infinite, 0 or subnormal (a scale of 10⁻⁴⁰⁰ or 10⁴⁰⁰ in the model).
pub fn constant(c: &Q) -> Result<f64, ProgramError> {
    if c.is_zero() {
        return Ok(0.0);
    }
    match c.to_f64() {
        Some(x) if x.is_normal() => Ok(x),
        _ => Err(ProgramError::Constant(c.to_string())),
    }
}

/// p / (c − a) when c − a divides p exactly (p(c = a) ≡ 0, a = ±1), by synthetic division in
/// `c`; `None` otherwise, or when p has a negative power of `c` or none.
fn divide_root(p: &Poly, c: Var, a: &Q) -> Option<Poly> {
    let parts = p.coefficients_in(c);
    let low = parts.first()?.0;
    let d = usize::try_from(parts.last()?.0).ok()?;
    if low < 0 || d == 0 {
        return None;
    }
    let mut dense = vec![Poly::zero(); d + 1];
    for (k, q) in parts {
        dense[usize::try_from(k).ok()?] = q;
    }
    // r_{k−1} = p_k + a·r_k from r_d = 0; the remainder is p_0 + a·r_0.
    let mut r = Poly::zero();
    let mut quotient = Poly::zero();
    for k in (1..=d).rev() {
        r = &dense[k] + &r.scale(a);
        let e = i32::try_from(k - 1).ok()?;
        quotient = &quotient + &r.mul_monomial(&Monomial::var(c, e));
    }
    (&dense[0] + &r.scale(a)).is_zero().then_some(quotient)
}

/// G = (1 − c)ᵃ (1 + c)ᵇ Q for each cosine c of G, exactly: the nonzero powers (c, a, b) and
/// the cofactor Q.
fn factor_versines(g: &Poly) -> (Vec<(Var, u32, u32)>, Poly) {
    let (one, minus_one) = (Q::one(), -Q::one());
    let mut rest = g.clone();
    let mut factors = Vec::new();
    let cosines: Vec<Var> = g
        .vars()
        .into_iter()
        .filter(|v| v.role() == Role::Cos)
        .collect();
    for c in cosines {
        let (mut a, mut b) = (0, 0);
        // p = (c − 1)·q = (1 − c)·(−q); p = (c + 1)·q.
        while let Some(q) = divide_root(&rest, c, &one) {
            rest = -q;
            a += 1;
        }
        while let Some(q) = divide_root(&rest, c, &minus_one) {
            rest = q;
            b += 1;
        }
        if a + b > 0 {
            factors.push((c, a, b));
        }
    }
    (factors, rest)
}

/// The terms of a polynomial with one state monomial μ free of cosines (ν, q, sines), with the
/// powers of 1 ∓ cos factored out of their polynomial in the cosines and parameters:
/// μ · Π (1 − c)ᵃ (1 + c)ᵇ · rest.
struct Group {
    key: Monomial,
    factors: Vec<(Var, u32, u32)>,
    rest: Poly,
}

#[derive(Hash, PartialEq, Eq, Clone)]
enum Key {
    Var(Var),
    Pow(Var, i32),
    Mono(Monomial),
    Coeff(Poly, Poly),
    Recip(Poly),
    /// (1 − c)ᵉ (`false`) or (1 + c)ᵉ (`true`) of a cosine c.
    Versine(Var, bool, u32),
    /// μ · Π (1 − c)ᵃ (1 + c)ᵇ.
    Factored(Monomial, Vec<(Var, u32, u32)>),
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
                (None, _, _) => Term::Const(constant(c)?),
                (Some(x), true, _) => Term::Slot(x),
                (Some(x), _, true) => Term::Neg(x),
                (Some(x), _, _) => Term::Scaled(constant(c)?, x),
            };
            parts.push(t);
        }
        Ok(parts)
    }

    /// A hoisted parameter-only value `num / den`.
    fn coefficient(&mut self, num: &Poly, den: &Poly) -> Result<Factor, ProgramError> {
        if den.is_one() {
            if let Some(c) = num.as_constant() {
                return Ok(Factor::Const(constant(&c)?));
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
        let param = den.vars().into_iter().all(|v| self.is_param(v));
        let groups = if param { Vec::new() } else { self.groups(den) };
        let op = if groups.iter().any(|g| !g.factors.is_empty()) {
            // A state denominator with a factor 1 ∓ cos: its stable value, then 1/x.
            let terms = self.stable_terms(groups, &Poly::one())?;
            Op::Recip(self.define(Prefix::State, false, Op::Sum(terms))?)
        } else {
            Op::RecipSum(self.sum(den)?)
        };
        let prefix = if param {
            Prefix::Coefficient
        } else {
            Prefix::State
        };
        let s = self.define(prefix, param, op)?;
        if param {
            self.program.divisors.push((s, den.clone()));
        }
        self.cache.insert(Key::Recip(den.clone()), s);
        Ok(s)
    }

    /// The value of a rational function, its parts defined in the program: the numerator
    /// grouped by state monomial, each group's parameter coefficient hoisted, and a state
    /// denominator's reciprocal multiplied in last; the powers of 1 ∓ cos factored out of
    /// numerator and denominator (see the module docs).
    ///
    /// # Errors
    /// [`ProgramError::Unbound`] for a variable the spec does not bind,
    /// [`ProgramError::Constant`] for a coefficient with no normal `f64`; the other variants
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
        let groups = self.groups(r.numer());
        let parts = if groups.iter().all(|g| g.factors.is_empty()) {
            self.grouped_terms(r.numer(), &coef_den)?
        } else {
            self.stable_terms(groups, &coef_den)?
        };
        Ok(match state_den {
            None => Op::Sum(parts),
            Some(d) => Op::Quotient {
                numer: parts,
                recip: self.recip(&d)?,
                grouped: true,
            },
        })
    }

    /// The terms of `p / coef_den` (`coef_den` parameter-only): `p` grouped by state
    /// monomial, in order of first appearance, each group's coefficient hoisted.
    fn grouped_terms(&mut self, p: &Poly, coef_den: &Poly) -> Result<Vec<Term>, ProgramError> {
        let mut groups: Vec<(Monomial, Vec<(Monomial, Q)>)> = Vec::new();
        let mut index: HashMap<Monomial, usize> = HashMap::new();
        for (m, c) in p.terms() {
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
                None => match self.coefficient(&coef, coef_den)? {
                    Factor::Const(c) => Term::Const(c),
                    Factor::Slot(k) => Term::Slot(k),
                },
                Some(x) if unit && coef.is_one() => Term::Slot(x),
                Some(x) if unit => Term::Neg(x),
                Some(x) => match self.coefficient(&coef, coef_den)? {
                    Factor::Const(c) => Term::Scaled(c, x),
                    Factor::Slot(k) => Term::Product(k, x),
                },
            };
            parts.push(t);
        }
        Ok(parts)
    }

    /// The groups of a polynomial by state monomial free of cosines, in order of first
    /// appearance, each with its powers of 1 ∓ cos factored out; no group when the polynomial
    /// has no cosine.
    fn groups(&self, p: &Poly) -> Vec<Group> {
        if !p.contains_where(|v| v.role() == Role::Cos) {
            return Vec::new();
        }
        let mut groups: Vec<(Monomial, Vec<(Monomial, Q)>)> = Vec::new();
        let mut index: HashMap<Monomial, usize> = HashMap::new();
        for (m, c) in p.terms() {
            let (key, rest) = m.split(|v| !self.is_param(v) && v.role() != Role::Cos);
            match index.get(&key) {
                Some(&g) => groups[g].1.push((rest, c.clone())),
                None => {
                    index.insert(key.clone(), groups.len());
                    groups.push((key, vec![(rest, c.clone())]));
                }
            }
        }
        groups
            .into_iter()
            .map(|(key, terms)| {
                let (factors, rest) = factor_versines(&Poly::from_terms(terms));
                Group { key, factors, rest }
            })
            .collect()
    }

    /// The terms of a polynomial given by its groups (`coef_den` divides each coefficient):
    /// a group without a factor 1 ∓ cos as [`Builder::grouped_terms`] writes it, a group with
    /// one as the single term rest · (μ · Π (1 − c)ᵃ (1 + c)ᵇ).
    fn stable_terms(
        &mut self,
        groups: Vec<Group>,
        coef_den: &Poly,
    ) -> Result<Vec<Term>, ProgramError> {
        let mut parts = Vec::with_capacity(groups.len());
        for g in groups {
            if g.factors.is_empty() {
                let whole = g.rest.mul_monomial(&g.key);
                parts.extend(self.grouped_terms(&whole, coef_den)?);
                continue;
            }
            let x = self.factored(&g.key, &g.factors)?;
            let rest = self.grouped_terms(&g.rest, coef_den)?;
            parts.push(match rest.as_slice() {
                [Term::Const(c)] if *c == 1.0 => Term::Slot(x),
                [Term::Const(c)] if *c == -1.0 => Term::Neg(x),
                [Term::Const(c)] => Term::Scaled(*c, x),
                [Term::Slot(k)] => Term::Product(*k, x),
                _ => {
                    let param = g.rest.vars().into_iter().all(|v| self.is_param(v));
                    let k = self.define(Self::prefix(param), param, Op::Sum(rest))?;
                    Term::Product(k, x)
                }
            });
        }
        Ok(parts)
    }

    /// μ · Π (1 − c)ᵃ (1 + c)ᵇ, hash-consed; (1 − c)ᵏ (1 + c)ᵏ is sin²ᵏx, k = min(a, b).
    fn factored(
        &mut self,
        key: &Monomial,
        factors: &[(Var, u32, u32)],
    ) -> Result<Slot, ProgramError> {
        let k = Key::Factored(key.clone(), factors.to_vec());
        if let Some(&s) = self.cache.get(&k) {
            return Ok(s);
        }
        let mut acc = self.mono(key)?;
        for &(c, a, b) in factors {
            // (1 − c)ᵏ (1 + c)ᵏ = sin²ᵏx: a power of the sine, then what is left of one factor.
            let k = a.min(b);
            let mut parts = Vec::with_capacity(2);
            if k > 0 {
                let symbol = c.symbol().ok_or(ProgramError::Exponent(0))?;
                let e = i32::try_from(2 * u64::from(k)).map_err(|_| ProgramError::TooManySlots)?;
                parts.push(self.pow(Var::sin(symbol), e)?);
            }
            for (plus, e) in [(false, a - k), (true, b - k)] {
                if e > 0 {
                    parts.push(self.versine(c, plus, e)?);
                }
            }
            for p in parts {
                acc = Some(match acc {
                    None => p,
                    Some(h) => self.mul(h, p)?,
                });
            }
        }
        let s = acc.ok_or(ProgramError::Exponent(0))?;
        self.cache.insert(k, s);
        Ok(s)
    }

    /// x·y, in the parameter segment when both are.
    fn mul(&mut self, x: Slot, y: Slot) -> Result<Slot, ProgramError> {
        let param = self.in_parameters[x.index()] && self.in_parameters[y.index()];
        self.define(Self::prefix(param), param, Op::Mul(x, y))
    }

    /// (1 − c)ᵉ, or (1 + c)ᵉ when `plus`, of a cosine c, by repeated squaring.
    fn versine(&mut self, c: Var, plus: bool, e: u32) -> Result<Slot, ProgramError> {
        let k = Key::Versine(c, plus, e);
        if let Some(&s) = self.cache.get(&k) {
            return Ok(s);
        }
        let s = if e > 1 {
            let h = self.versine(c, plus, e / 2)?;
            let sq = self.mul(h, h)?;
            if e % 2 == 1 {
                let x = self.versine(c, plus, 1)?;
                self.mul(sq, x)?
            } else {
                sq
            }
        } else {
            let symbol = c.symbol().ok_or(ProgramError::Exponent(0))?;
            let sin = self.var(Var::sin(symbol))?;
            let cos = self.var(c)?;
            let param = self.is_param(c);
            let op = if plus {
                Op::OnePlusCos { sin, cos }
            } else {
                Op::OneMinusCos { sin, cos }
            };
            self.define(Self::prefix(param), param, op)?
        };
        self.cache.insert(k, s);
        Ok(s)
    }
}
