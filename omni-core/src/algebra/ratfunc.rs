//! Rational functions in canonical form.

use super::gcd::{div_exact, gcd};
use super::poly::{forward_owned, Monomial, Poly, Q};
use super::var::{SymbolId, Var};
use num_traits::{One, Zero};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Bounds on the work of a normal form ([`RatFunc::new_within`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// Term products all rationalization steps may form together.
    pub products: usize,
    /// Terms of the numerator and the denominator together after each step.
    pub terms: usize,
    /// Limb products all rationalization steps may form together: a step multiplying p by the
    /// conjugate c costs `p.product_limbs(c)` ([`Poly::product_limbs`]), so coefficients of
    /// thousands of bits count for what their products and reductions cost. `u64::MAX`: not
    /// counted.
    pub limbs: u64,
    /// Work all the gcds of the normal form may do together, charged with their arithmetic
    /// ([`super::gcd::gcd_within`]). `u64::MAX`: each gcd within the modular gcd's own bound
    /// on terms ([`super::gcd::Method::Bounded`]).
    pub gcd_work: u64,
}

impl Budget {
    /// No bound: what [`RatFunc::new`] uses.
    pub const UNBOUNDED: Budget = Budget {
        products: usize::MAX,
        terms: usize::MAX,
        limbs: u64::MAX,
        gcd_work: u64::MAX,
    };

    /// The expression parser's budget for one operation (`parse_limits.rs`).
    pub const PARSER: Budget = Budget {
        products: super::parse_limits::MAX_PRODUCTS,
        terms: super::parse_limits::MAX_TERMS,
        limbs: super::parse_limits::MAX_LIMB_PRODUCTS,
        gcd_work: super::parse_limits::MAX_GCD_WORK,
    };
}

/// Why a bounded normal form refused ([`RatFunc::new_within`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TooLarge {
    /// Rationalizing would form this many term products (counted up to the step refused).
    Products(usize),
    /// A rationalization step would leave this many terms.
    Terms(usize),
    /// Rationalizing would form this many limb products (counted up to the step refused).
    Limbs(u64),
    /// A gcd of the normal form would need the remainder sequence (the modular gcd refused
    /// past its bounds), whose coefficients can grow without a useful bound.
    Gcd,
    /// The reciprocal of zero.
    Zero,
}

/// A rational function `num / den`.
///
/// Invariant (canonical form, so that equal functions are equal structures):
/// - `den` has nonnegative exponents, contains no algebraic atom (`sin`, `√`: denominators are
///   rationalized by conjugates), has no monomial factor in `NonZero` variables (those move to
///   `num` as negative exponents), has coprime integer coefficients and a positive leading
///   coefficient;
/// - `num` may carry negative exponents on `NonZero` variables only;
/// - `num` and `den` have no common factor; zero is `0/1`.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct RatFunc {
    num: Poly,
    den: Poly,
}

impl std::fmt::Debug for RatFunc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.den.is_one() {
            write!(f, "{:?}", self.num)
        } else {
            write!(f, "{:?} / {:?}", self.num, self.den)
        }
    }
}

impl Default for RatFunc {
    fn default() -> Self {
        Self::zero()
    }
}

impl From<Poly> for RatFunc {
    fn from(p: Poly) -> Self {
        // A polynomial is already canonical as a rational function with denominator 1.
        RatFunc {
            num: p,
            den: Poly::one(),
        }
    }
}

impl From<Q> for RatFunc {
    fn from(c: Q) -> Self {
        RatFunc::from(Poly::constant(c))
    }
}

impl RatFunc {
    /// Zero.
    pub fn zero() -> Self {
        RatFunc::from(Poly::zero())
    }

    /// One.
    pub fn one() -> Self {
        RatFunc::from(Poly::one())
    }

    /// An integer.
    pub fn int(n: i64) -> Self {
        RatFunc::from(Poly::int(n))
    }

    /// A variable.
    pub fn var(v: Var) -> Self {
        RatFunc::from(Poly::var(v))
    }

    /// The numerator.
    pub fn numer(&self) -> &Poly {
        &self.num
    }

    /// The denominator.
    pub fn denom(&self) -> &Poly {
        &self.den
    }

    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }

    /// Whether this is one.
    pub fn is_one(&self) -> bool {
        self.num.is_one() && self.den.is_one()
    }

    /// The polynomial, when the denominator is 1.
    pub fn as_poly(&self) -> Option<&Poly> {
        if self.den.is_one() {
            Some(&self.num)
        } else {
            None
        }
    }

    /// The constant value, when this is a constant.
    pub fn as_constant(&self) -> Option<Q> {
        let n = self.num.as_constant()?;
        let d = self.den.as_constant()?;
        Some(n / d)
    }

    /// `num / den` brought to canonical form.
    ///
    /// The cost grows with the algebraic atoms of `den`: rationalizing by conjugates doubles the
    /// denominator once per distinct square root and sine in it, so a denominator with k of them
    /// is multiplied by 2ᵏ − 1 conjugates. [`RatFunc::new_within`] bounds that work.
    ///
    /// # Panics
    /// If `den` is zero (use [`RatFunc::checked_div`] for a fallible division).
    pub fn new(num: Poly, den: Poly) -> Self {
        match Self::new_within(num, den, Budget::UNBOUNDED) {
            Ok(r) => r,
            Err(e) => unreachable!("an unbounded normal form refused: {e:?}"),
        }
    }

    /// [`RatFunc::new`] within a budget: refuses, before forming it, a rationalization step
    /// that would pass `budget.products` term products or `budget.limbs` limb products in all
    /// or leave more than `budget.terms` terms (numerator and denominator together), and a gcd
    /// past `budget.gcd_work` (or, with that unbounded, one that needs the remainder sequence).
    ///
    /// # Panics
    /// If `den` is zero.
    pub fn new_within(num: Poly, den: Poly, budget: Budget) -> Result<Self, TooLarge> {
        assert!(!den.is_zero(), "rational function with zero denominator");
        if num.is_zero() {
            return Ok(Self::zero());
        }
        if let Some(c) = den.as_constant() {
            return Ok(RatFunc {
                num: num.scale(&c.recip()),
                den: Poly::one(),
            });
        }
        let (mut num, mut den) = (num, den);
        // A common factor cancelled before the rationalization is not multiplied by the
        // conjugates (a·c/(b·c) with c holding roots and sines would rationalize c as well,
        // seconds on the algebra fuzzer's inputs). The gcd is the free ring's, atoms as
        // indeterminates: num = g·n' and den = g·d' there hold in the ring too, g ≠ 0 in the
        // ring since it divides den, and n', d' stay reduced (their degrees in each atom are at
        // most num's and den's).
        // A finite budget takes no gcd that needs the remainder sequence; with a gcd budget,
        // all its gcds share it.
        let bounded = budget != Budget::UNBOUNDED;
        let gcd_work = std::cell::Cell::new(budget.gcd_work);
        let gcd_within = |a: &Poly, b: &Poly| {
            if budget.gcd_work != u64::MAX {
                super::gcd::gcd_within(a, b, &gcd_work).ok_or(TooLarge::Gcd)
            } else if bounded {
                super::gcd::gcd_by(a, b, super::gcd::Method::Bounded).ok_or(TooLarge::Gcd)
            } else {
                Ok(gcd(a, b))
            }
        };
        if den.contains_where(|v| v.is_algebraic()) && num.is_polynomial() && den.is_polynomial() {
            let g = gcd_within(&num, &den)?;
            if !g.is_constant() {
                if let (Some(n), Some(d)) = (div_exact(&num, &g), div_exact(&den, &g)) {
                    (num, den) = (n, d);
                }
            }
        }
        // Rationalize: multiply by conjugates until the denominator has no algebraic atom.
        let (mut spent, mut spent_limbs) = (0usize, 0u64);
        while let Some(conj) = den.rationalizing_conjugate() {
            let products = (num.len().saturating_add(den.len())).saturating_mul(conj.len());
            spent = spent.saturating_add(products);
            if spent > budget.products {
                return Err(TooLarge::Products(spent));
            }
            if budget.limbs != u64::MAX {
                let limbs = num
                    .product_limbs(&conj)
                    .saturating_add(den.product_limbs(&conj));
                spent_limbs = spent_limbs.saturating_add(limbs);
                if spent_limbs > budget.limbs {
                    return Err(TooLarge::Limbs(spent_limbs));
                }
            }
            num = &num * &conj;
            den = &den * &conj;
            assert!(
                !den.is_zero(),
                "conjugate of a nonzero denominator vanished"
            );
            let terms = num.len().saturating_add(den.len());
            if terms > budget.terms {
                return Err(TooLarge::Terms(terms));
            }
        }
        if num.is_zero() {
            return Ok(Self::zero());
        }
        // Move monomial factors in invertible variables to the numerator.
        let mc = den.nonzero_monomial_content();
        if !mc.is_one() {
            let inv = Poly::monomial_inverse(&mc);
            den = den.mul_monomial(&inv);
            num = num.mul_monomial(&inv);
        }
        // Cancel the gcd, which may be any factor of the denominator.
        let candidate = den.clone();
        RatFunc::from_parts_dividing_with(num, den, Some(&candidate), &gcd_within)
    }

    /// `num / den` where every common factor of `num` and `den` divides `candidate`, and `den`
    /// is already atom-free, polynomial and free of monomial factors in invertible variables
    /// (a product of canonical denominators): only gcd(num, candidate) is computed.
    ///
    /// The numerator is made polynomial by a unit monomial shift and split by its
    /// algebraic-atom pattern, so that only atom-free polynomials enter the gcd.
    fn from_parts_dividing(num: Poly, den: Poly, candidate: Option<&Poly>) -> RatFunc {
        match Self::from_parts_dividing_with(num, den, candidate, &|a, b| Ok(gcd(a, b))) {
            Ok(r) => r,
            Err(e) => unreachable!("an unbounded gcd refused: {e:?}"),
        }
    }

    /// [`RatFunc::from_parts_dividing`] with the gcd given (a bounded one may refuse).
    fn from_parts_dividing_with(
        num: Poly,
        den: Poly,
        candidate: Option<&Poly>,
        gcd: &dyn Fn(&Poly, &Poly) -> Result<Poly, TooLarge>,
    ) -> Result<RatFunc, TooLarge> {
        if num.is_zero() {
            return Ok(RatFunc::zero());
        }
        let (mut num, mut den) = (num, den);
        if let Some(c) = candidate.filter(|c| !c.is_constant()) {
            let shift = Poly::monomial_inverse(&num.nonzero_monomial_content());
            let shifted = num.mul_monomial(&shift);
            let mut g = c.clone();
            for part in algebraic_parts(&shifted) {
                g = gcd(&g, &part)?;
                if g.is_one() {
                    break;
                }
            }
            if !g.is_constant() {
                let reduced = div_exact(&shifted, &g).expect("gcd divides the numerator");
                num = reduced.mul_monomial(&Poly::monomial_inverse(&shift));
                den = div_exact(&den, &g).expect("gcd divides the denominator");
            }
        }
        if den.is_constant() {
            let c = den.as_constant().expect("constant");
            return Ok(RatFunc::from(num.scale(&c.recip())));
        }
        let (c, pp) = den.primitive_integer();
        Ok(RatFunc {
            num: num.scale(&c.recip()),
            den: pp,
        })
    }

    /// `self / o`, or `None` when `o` is zero.
    pub fn checked_div(&self, o: &RatFunc) -> Option<RatFunc> {
        if o.is_zero() {
            return None;
        }
        if o.num.contains_where(|v| v.is_algebraic()) {
            // 1/o would rationalize o's numerator by its conjugates, a common factor with
            // self's numerator included; the normal form of the quotient cancels the free-ring
            // gcd first, so only what remains is rationalized.
            return Some(RatFunc::new(&self.num * &o.den, &self.den * &o.num));
        }
        Some(self * &o.recip_unchecked())
    }

    /// `1 / self` within a budget (see [`RatFunc::new_within`]); `Err(TooLarge::Zero)` for zero.
    pub fn recip_within(&self, budget: Budget) -> Result<RatFunc, TooLarge> {
        if self.is_zero() {
            return Err(TooLarge::Zero);
        }
        RatFunc::new_within(self.den.clone(), self.num.clone(), budget)
    }

    fn recip_unchecked(&self) -> RatFunc {
        RatFunc::new(self.den.clone(), self.num.clone())
    }

    /// `1 / self`, or `None` for zero.
    pub fn recip(&self) -> Option<RatFunc> {
        if self.is_zero() {
            None
        } else {
            Some(self.recip_unchecked())
        }
    }

    /// `self^n` for an integer `n` (`None` for a negative power of zero).
    pub fn pow(&self, n: i32) -> Option<RatFunc> {
        let base = if n >= 0 { self.clone() } else { self.recip()? };
        let k = n.unsigned_abs();
        // Powers of coprime parts stay coprime, but atoms may need reduction: renormalize.
        if base.den.is_one() {
            return Some(RatFunc::from(base.num.pow(k)));
        }
        Some(RatFunc::new(base.num.pow(k), base.den.pow(k)))
    }

    /// Multiplies by a rational constant.
    pub fn scale(&self, c: &Q) -> RatFunc {
        if c.is_zero() {
            return RatFunc::zero();
        }
        RatFunc {
            num: self.num.scale(c),
            den: self.den.clone(),
        }
    }

    /// Partial derivative with respect to a plain variable.
    pub fn diff_var(&self, v: Var) -> RatFunc {
        self.diff_with(|p| p.diff_var(v))
    }

    /// Partial derivative with respect to a symbol (its plain variable and its trig
    /// atoms).
    pub fn diff_symbol(&self, symbol: SymbolId) -> RatFunc {
        self.diff_with(|p| p.diff_symbol(symbol))
    }

    fn diff_with(&self, d: impl Fn(&Poly) -> Poly) -> RatFunc {
        let dn = d(&self.num);
        if self.den.is_one() {
            return RatFunc::from(dn);
        }
        let dd = d(&self.den);
        if dd.is_zero() {
            return RatFunc::new(dn, self.den.clone());
        }
        RatFunc::new(
            &(&dn * &self.den) - &(&self.num * &dd),
            &self.den * &self.den,
        )
    }

    /// Whether the variable occurs.
    pub fn contains(&self, v: Var) -> bool {
        self.num.contains(v) || self.den.contains(v)
    }

    /// Whether a variable satisfying the predicate occurs.
    pub fn contains_where(&self, f: impl Fn(Var) -> bool + Copy) -> bool {
        self.num.contains_where(f) || self.den.contains_where(f)
    }

    /// All variables that occur.
    pub fn vars(&self) -> std::collections::BTreeSet<Var> {
        let mut s = self.num.vars();
        s.extend(self.den.vars());
        s
    }

    /// The symbols that occur, each once, in the order of their ids: a sine or cosine counts as
    /// its argument's symbol, an algebraic constant √p as none.
    pub fn symbol_ids(&self) -> Vec<super::SymbolId> {
        let mut ids: Vec<super::SymbolId> = self
            .vars()
            .into_iter()
            .filter(|v| v.role() != super::Role::Sqrt)
            .filter_map(|v| v.symbol())
            .collect();
        ids.sort();
        ids.dedup();
        ids
    }

    /// Simultaneous substitution of rational functions for variables; variables without a
    /// replacement are kept. Returns `None` if a substitution divides by zero.
    pub fn subs(&self, f: &dyn Fn(Var) -> Option<RatFunc>) -> Option<RatFunc> {
        let n = subs_poly(&self.num, f)?;
        let d = subs_poly(&self.den, f)?;
        n.checked_div(&d)
    }

    /// Evaluates with `f64` values of the variables.
    pub fn eval_f64(&self, f: &dyn Fn(Var) -> f64) -> f64 {
        self.num.eval_f64(f) / self.den.eval_f64(f)
    }

    /// Evaluates exactly (`None` on division by zero).
    pub fn eval_exact(&self, f: &dyn Fn(Var) -> Q) -> Option<Q> {
        let n = self.num.eval_exact(f)?;
        let d = self.den.eval_exact(f)?;
        if d.is_zero() {
            None
        } else {
            Some(n / d)
        }
    }
}

/// Substitutes into a polynomial, term by term, allowing negative exponents.
fn subs_poly(p: &Poly, f: &dyn Fn(Var) -> Option<RatFunc>) -> Option<RatFunc> {
    if p.vars().into_iter().all(|v| f(v).is_none()) {
        return Some(RatFunc::from(p.clone()));
    }
    // Polynomial fast path: every replacement polynomial and every exponent nonnegative.
    let mut polys: std::collections::BTreeMap<Var, Poly> = Default::default();
    let mut poly_path = p.is_polynomial();
    for v in p.vars() {
        if let Some(r) = f(v) {
            match r.as_poly() {
                Some(pp) => {
                    polys.insert(v, pp.clone());
                }
                None => poly_path = false,
            }
        }
    }
    if poly_path {
        return Some(RatFunc::from(p.subs_many(&|v| polys.get(&v).cloned())));
    }
    let mut acc = RatFunc::zero();
    for (m, c) in p.terms() {
        let mut keep = Vec::new();
        let mut t = RatFunc::from(Poly::constant(c.clone()));
        for &(v, e) in m.factors() {
            match f(v) {
                Some(r) => t = &t * &r.pow(e)?,
                None => keep.push((v, e)),
            }
        }
        let mono = RatFunc::from(Poly::term(Monomial::from_factors(keep), Q::one()));
        acc = &acc + &(&t * &mono);
    }
    Some(acc)
}

/// Splits a polynomial by the pattern of algebraic atoms in its monomials and returns the
/// atom-free coefficient of each pattern.
fn algebraic_parts(p: &Poly) -> Vec<Poly> {
    let mut groups: std::collections::BTreeMap<Vec<Var>, Vec<(Monomial, Q)>> = Default::default();
    for (m, c) in p.terms() {
        let atoms: Vec<Var> = m
            .factors()
            .iter()
            .filter(|x| x.0.is_algebraic())
            .map(|x| x.0)
            .collect();
        let rest: Vec<(Var, i32)> = m
            .factors()
            .iter()
            .copied()
            .filter(|x| !x.0.is_algebraic())
            .collect();
        groups
            .entry(atoms)
            .or_default()
            .push((Monomial::from_factors(rest), c.clone()));
    }
    groups.into_values().map(Poly::from_terms).collect()
}

impl Add for &RatFunc {
    type Output = RatFunc;
    fn add(self, o: &RatFunc) -> RatFunc {
        if self.is_zero() {
            return o.clone();
        }
        if o.is_zero() {
            return self.clone();
        }
        // Henrici's sum: with g = gcd(b, d), a/b + c/d = (a·d/g + c·b/g) / (b·d/g), and a common
        // factor of that numerator and denominator can only divide g.
        if self.den == o.den {
            if self.den.is_one() {
                return RatFunc::from(&self.num + &o.num);
            }
            return RatFunc::from_parts_dividing(
                &self.num + &o.num,
                self.den.clone(),
                Some(&self.den),
            );
        }
        if o.den.is_one() {
            return RatFunc::from_parts_dividing(
                &self.num + &(&o.num * &self.den),
                self.den.clone(),
                None,
            );
        }
        if self.den.is_one() {
            return RatFunc::from_parts_dividing(
                &(&self.num * &o.den) + &o.num,
                o.den.clone(),
                None,
            );
        }
        let g = gcd(&self.den, &o.den);
        if g.is_one() {
            return RatFunc::from_parts_dividing(
                &(&self.num * &o.den) + &(&o.num * &self.den),
                &self.den * &o.den,
                None,
            );
        }
        let b1 = div_exact(&self.den, &g).expect("gcd divides");
        let d1 = div_exact(&o.den, &g).expect("gcd divides");
        RatFunc::from_parts_dividing(
            &(&self.num * &d1) + &(&o.num * &b1),
            &(&b1 * &d1) * &g,
            Some(&g),
        )
    }
}

impl Neg for &RatFunc {
    type Output = RatFunc;
    fn neg(self) -> RatFunc {
        RatFunc {
            num: -&self.num,
            den: self.den.clone(),
        }
    }
}

impl Sub for &RatFunc {
    type Output = RatFunc;
    fn sub(self, o: &RatFunc) -> RatFunc {
        self + &(-o)
    }
}

impl Mul for &RatFunc {
    type Output = RatFunc;
    fn mul(self, o: &RatFunc) -> RatFunc {
        if self.is_zero() || o.is_zero() {
            return RatFunc::zero();
        }
        if self.den.is_one() && o.den.is_one() {
            return RatFunc::from(&self.num * &o.num);
        }
        // Products of atoms reduce (sin² = 1 − cos²) and can meet a rationalized denominator:
        // then only the full normalization is canonical.
        let atoms = |p: &Poly| p.contains_where(|v| v.is_algebraic());
        if atoms(&self.num) && atoms(&o.num) {
            return RatFunc::new(&self.num * &o.num, &self.den * &o.den);
        }
        // (a/b)(c/d) with a/b, c/d reduced: a common factor of ac and bd divides gcd(a, d)·gcd(c, b).
        // Cancel against each denominator separately (smaller gcds than one big one).
        let (x, y) = (
            RatFunc::from_parts_dividing(self.num.clone(), o.den.clone(), Some(&o.den)),
            RatFunc::from_parts_dividing(o.num.clone(), self.den.clone(), Some(&self.den)),
        );
        let num = &x.num * &y.num;
        let den = &x.den * &y.den;
        RatFunc::from_parts_dividing(num, den, None)
    }
}

impl Div for &RatFunc {
    type Output = RatFunc;
    /// # Panics
    /// On division by zero; see [`RatFunc::checked_div`].
    fn div(self, o: &RatFunc) -> RatFunc {
        self.checked_div(o).expect("division by zero")
    }
}

forward_owned!(Add, add, RatFunc);
forward_owned!(Sub, sub, RatFunc);
forward_owned!(Mul, mul, RatFunc);
forward_owned!(Div, div, RatFunc);

impl Neg for RatFunc {
    type Output = RatFunc;
    fn neg(self) -> RatFunc {
        -&self
    }
}

impl RatFunc {
    /// Whether numerator and denominator are both free of negative exponents and the
    /// denominator is 1.
    pub fn is_polynomial(&self) -> bool {
        self.den.is_one() && self.num.is_polynomial()
    }
}
