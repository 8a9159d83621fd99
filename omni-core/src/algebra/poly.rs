//! Sparse multivariate (Laurent) polynomials with rational coefficients, kept in normal form.

use super::var::{Role, SymbolId, Var};
use num_bigint::BigInt;

use num_traits::{One, Zero};
use std::collections::BTreeSet;
use std::ops::{Add, Mul, Neg, Sub};

pub use super::rational::Q;

/// The rational number `n/d`.
///
/// # Panics
/// If `d` is zero.
pub fn q(n: i64, d: i64) -> Q {
    Q::from_i128(n as i128, d as i128)
}

/// Variables with their exponents.
type Factors = Vec<(Var, i32)>;

/// A power product of variables.
///
/// Invariant: sorted by variable, strictly increasing, no zero exponents; negative exponents only
/// on `NonZero` variables (and transiently on `Sqrt`, removed by reduction); `Sin` and `Sqrt`
/// exponents in a reduced monomial are 1. A `Sqrt` atom is the square root of a prime (see
/// `radical.rs`), so a monomial may hold several (√2·√3 is printed √6).
///
/// Exponents are `i32` and every sum of exponents is checked: inputs are bounded by the parser's
/// limits (`parse_limits.rs`), so an overflow is a bug and panics rather than wraps.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug, Default)]
pub struct Monomial(Vec<(Var, i32)>);

impl Monomial {
    /// The empty product.
    pub fn one() -> Self {
        Monomial(Vec::new())
    }

    /// `v^e`.
    pub fn var(v: Var, e: i32) -> Self {
        if e == 0 {
            Self::one()
        } else {
            Monomial(vec![(v, e)])
        }
    }

    /// Builds a monomial from factors in any order (equal variables are merged).
    pub fn from_factors(mut f: Vec<(Var, i32)>) -> Self {
        f.sort_by_key(|a| a.0);
        let mut out: Vec<(Var, i32)> = Vec::with_capacity(f.len());
        for (v, e) in f {
            match out.last_mut() {
                Some((w, ee)) if *w == v => *ee = add_exponents(*ee, e),
                _ => out.push((v, e)),
            }
        }
        out.retain(|x| x.1 != 0);
        Monomial(out)
    }

    /// The factors, sorted by variable.
    pub fn factors(&self) -> &[(Var, i32)] {
        &self.0
    }

    /// Exponent of `v` (0 when absent).
    pub fn exponent(&self, v: Var) -> i32 {
        match self.0.binary_search_by_key(&v, |x| x.0) {
            Ok(i) => self.0[i].1,
            Err(_) => 0,
        }
    }

    /// Splits into the factors selected by the predicate and the others: `(selected, rest)`.
    pub fn split(&self, f: impl Fn(Var) -> bool) -> (Monomial, Monomial) {
        let (a, b): (Factors, Factors) = self.0.iter().partition(|x| f(x.0));
        (Monomial(a), Monomial(b))
    }

    /// Whether this is the empty product.
    pub fn is_one(&self) -> bool {
        self.0.is_empty()
    }

    /// Sum of the exponents.
    ///
    /// # Panics
    /// If the sum overflows `i32` (impossible within the parser's limits).
    pub fn total_degree(&self) -> i32 {
        self.0.iter().fold(0, |acc, x| add_exponents(acc, x.1))
    }

    /// The product of two monomials (not reduced).
    pub fn mul(&self, other: &Monomial) -> Monomial {
        let (a, b) = (&self.0, &other.0);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].0.cmp(&b[j].0) {
                std::cmp::Ordering::Less => {
                    out.push(a[i]);
                    i += 1;
                }
                std::cmp::Ordering::Greater => {
                    out.push(b[j]);
                    j += 1;
                }
                std::cmp::Ordering::Equal => {
                    let e = add_exponents(a[i].1, b[j].1);
                    if e != 0 {
                        out.push((a[i].0, e));
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend_from_slice(&b[j..]);
        Monomial(out)
    }

    /// This monomial with the exponent of `v` replaced by `e`.
    pub fn with_exponent(&self, v: Var, e: i32) -> Monomial {
        let mut f: Vec<(Var, i32)> = self.0.iter().copied().filter(|x| x.0 != v).collect();
        if e != 0 {
            f.push((v, e));
            f.sort_by_key(|a| a.0);
        }
        Monomial(f)
    }

    fn needs_reduction(&self) -> bool {
        self.0
            .iter()
            .any(|&(v, e)| matches!(v.role(), Role::Sin | Role::Sqrt) && e != 1)
    }
}

/// `a + b` for exponents.
///
/// # Panics
/// On overflow: exponents entering the algebra are bounded by the parser's limits, and no
/// derivation multiplies them past `i32`, so an overflow is a bug in omni, never wrapped.
pub(crate) fn add_exponents(a: i32, b: i32) -> i32 {
    a.checked_add(b)
        .unwrap_or_else(|| panic!("exponent overflow: {a} + {b} does not fit i32"))
}

/// A polynomial: Σ c_m m over monomials m, coefficients in ℚ.
///
/// Invariant (normal form): terms sorted by monomial in strictly increasing order, no zero
/// coefficient, every monomial reduced (sin exponents 0/1, one √ atom at most with exponent 1).
/// Hence two polynomials are equal as functions iff they are equal as structures.
#[derive(Clone, PartialEq, Eq, Hash, Default)]
pub struct Poly {
    terms: Vec<(Monomial, Q)>,
}

/// Pushes the reduced expansion of `c·m` onto `out`.
fn reduce_into(m: Monomial, c: Q, out: &mut Vec<(Monomial, Q)>) {
    if !m.needs_reduction() {
        out.push((m, c));
        return;
    }
    // Algebraic constants first: (√p)^e = p^(e div 2) · (√p)^(e mod 2) for a prime p.
    let mut c = c;
    let mut rest: Vec<(Var, i32)> = Vec::with_capacity(m.0.len());
    let mut sin_hit: Option<(Var, i32)> = None;
    for &(v, e) in &m.0 {
        match v.role() {
            Role::Sqrt => {
                let half = e.div_euclid(2);
                let p = Q::from_integer(BigInt::from(v.raw()));
                if half >= 0 {
                    c *= num_traits::pow(p, half.unsigned_abs() as usize);
                } else {
                    c /= num_traits::pow(p, half.unsigned_abs() as usize);
                }
                if e.rem_euclid(2) == 1 {
                    rest.push((v, 1));
                }
            }
            Role::Sin if e >= 2 && sin_hit.is_none() => sin_hit = Some((v, e)),
            _ => rest.push((v, e)),
        }
    }
    match sin_hit {
        None => {
            let m = Monomial::from_factors(rest);
            reduce_into(m, c, out)
        }
        Some((s, e)) => {
            // s^e = s^(e mod 2) (1 − cos²)^(e div 2), expanded binomially.
            let k = (e / 2) as u32;
            let cv = s.with_role(Role::Cos);
            if e % 2 == 1 {
                rest.push((s, 1));
            }
            let base = Monomial::from_factors(rest);
            let mut binom = BigInt::one();
            for j in 0..=k {
                let mut coeff = c.clone() * Q::from_integer(binom.clone());
                if j % 2 == 1 {
                    coeff = -coeff;
                }
                let mm = base.mul(&Monomial::var(cv, 2 * j as i32));
                reduce_into(mm, coeff, out);
                binom = binom * BigInt::from(k - j) / BigInt::from(j + 1);
            }
        }
    }
}

impl Poly {
    /// The zero polynomial.
    pub fn zero() -> Self {
        Poly { terms: Vec::new() }
    }

    /// The constant 1.
    pub fn one() -> Self {
        Self::constant(Q::one())
    }

    /// A constant polynomial.
    pub fn constant(c: Q) -> Self {
        if c.is_zero() {
            Self::zero()
        } else {
            Poly {
                terms: vec![(Monomial::one(), c)],
            }
        }
    }

    /// An integer constant.
    pub fn int(n: i64) -> Self {
        Self::constant(Q::from_integer(BigInt::from(n)))
    }

    /// The polynomial consisting of one variable.
    pub fn var(v: Var) -> Self {
        Self::term(Monomial::var(v, 1), Q::one())
    }

    /// `c·m`, reduced to normal form.
    pub fn term(m: Monomial, c: Q) -> Self {
        Self::from_terms(vec![(m, c)])
    }

    /// Builds a polynomial from arbitrary terms: reduces, sorts and collects them.
    pub fn from_terms(terms: Vec<(Monomial, Q)>) -> Self {
        let mut red = Vec::with_capacity(terms.len());
        for (m, c) in terms {
            if !c.is_zero() {
                reduce_into(m, c, &mut red);
            }
        }
        Self::collect(red)
    }

    /// Sorts reduced terms and adds equal monomials.
    fn collect(mut terms: Vec<(Monomial, Q)>) -> Self {
        terms.sort_by(|a, b| a.0.cmp(&b.0));
        let mut out: Vec<(Monomial, Q)> = Vec::with_capacity(terms.len());
        for (m, c) in terms {
            if let Some(last) = out.last_mut() {
                if last.0 == m {
                    last.1 += c;
                    continue;
                }
            }
            out.push((m, c));
        }
        out.retain(|t| !t.1.is_zero());
        Poly { terms: out }
    }

    /// The terms in canonical order.
    pub fn terms(&self) -> &[(Monomial, Q)] {
        &self.terms
    }

    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// The coefficients' size in 64-bit words, summed over the terms ([`Q::limbs`]).
    pub fn limbs(&self) -> u64 {
        self.terms.iter().map(|(_, c)| c.limbs()).sum()
    }

    /// The cost of the product `p·q` in limb products: Σ over the term pairs of
    /// (limbs(a) + limbs(b))², a's and b's coefficients measured by [`Q::limbs`]. Multiplying
    /// two coefficients costs limbs(a)·limbs(b) word products, but collecting the terms adds
    /// rationals of that size and reduces each sum by a gcd, quadratic in the size of the
    /// result: that is what dominates when the coefficients have thousands of bits.
    /// Computed from the sums of limbs and of their squares, without forming a pair.
    pub fn product_limbs(&self, q: &Poly) -> u64 {
        let moments = |p: &Poly| {
            p.terms.iter().fold((0u64, 0u64), |(s, s2), (_, c)| {
                let l = c.limbs();
                (s.saturating_add(l), s2.saturating_add(l.saturating_mul(l)))
            })
        };
        let ((s, s2), (t, t2)) = (moments(self), moments(q));
        let (n, m) = (self.terms.len() as u64, q.terms.len() as u64);
        m.saturating_mul(s2)
            .saturating_add(s.saturating_mul(t).saturating_mul(2))
            .saturating_add(n.saturating_mul(t2))
    }

    /// Whether there are no terms (the zero polynomial).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Whether the polynomial is zero.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// Whether the polynomial is a constant (zero included).
    pub fn is_constant(&self) -> bool {
        self.terms.is_empty() || (self.terms.len() == 1 && self.terms[0].0.is_one())
    }

    /// The constant value, if the polynomial is constant.
    pub fn as_constant(&self) -> Option<Q> {
        match self.terms.len() {
            0 => Some(Q::zero()),
            1 if self.terms[0].0.is_one() => Some(self.terms[0].1.clone()),
            _ => None,
        }
    }

    /// Whether the polynomial is exactly 1.
    pub fn is_one(&self) -> bool {
        self.terms.len() == 1 && self.terms[0].0.is_one() && self.terms[0].1.is_one()
    }

    /// The coefficient of the greatest monomial (zero for the zero polynomial).
    pub fn leading_coefficient(&self) -> Q {
        self.terms
            .last()
            .map(|t| t.1.clone())
            .unwrap_or_else(Q::zero)
    }

    /// All variables that occur.
    pub fn vars(&self) -> BTreeSet<Var> {
        let mut s = BTreeSet::new();
        for (m, _) in &self.terms {
            for &(v, _) in m.factors() {
                s.insert(v);
            }
        }
        s
    }

    /// Whether the variable occurs.
    pub fn contains(&self, v: Var) -> bool {
        self.terms.iter().any(|(m, _)| m.exponent(v) != 0)
    }

    /// Whether any variable satisfying the predicate occurs.
    pub fn contains_where(&self, f: impl Fn(Var) -> bool) -> bool {
        self.terms
            .iter()
            .any(|(m, _)| m.factors().iter().any(|&(v, _)| f(v)))
    }

    /// Greatest exponent of `v` (0 for a polynomial free of it; `None` for zero).
    pub fn degree(&self, v: Var) -> Option<i32> {
        self.terms.iter().map(|(m, _)| m.exponent(v)).max()
    }

    /// Least exponent of `v` (`None` for zero).
    pub fn min_degree(&self, v: Var) -> Option<i32> {
        self.terms.iter().map(|(m, _)| m.exponent(v)).min()
    }

    /// Multiplies by a scalar.
    pub fn scale(&self, c: &Q) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        Poly {
            terms: self.terms.iter().map(|(m, a)| (m.clone(), a * c)).collect(),
        }
    }

    /// Multiplies by a monomial (with reduction).
    pub fn mul_monomial(&self, m: &Monomial) -> Poly {
        if m.is_one() {
            return self.clone();
        }
        Poly::from_terms(
            self.terms
                .iter()
                .map(|(mm, c)| (mm.mul(m), c.clone()))
                .collect(),
        )
    }

    /// `self^n`.
    pub fn pow(&self, n: u32) -> Poly {
        let mut acc = Poly::one();
        let mut base = self.clone();
        let mut n = n;
        while n > 0 {
            if n & 1 == 1 {
                acc = &acc * &base;
            }
            n >>= 1;
            if n > 0 {
                base = &base * &base;
            }
        }
        acc
    }

    /// Groups the terms by the exponent of `v`: `self = Σ_k coeff_k · v^k`, coefficients free of `v`.
    pub fn coefficients_in(&self, v: Var) -> Vec<(i32, Poly)> {
        let mut groups: std::collections::BTreeMap<i32, Vec<(Monomial, Q)>> = Default::default();
        for (m, c) in &self.terms {
            let e = m.exponent(v);
            groups
                .entry(e)
                .or_default()
                .push((m.with_exponent(v, 0), c.clone()));
        }
        groups
            .into_iter()
            .map(|(e, t)| (e, Poly::collect(t)))
            .collect()
    }

    /// Coefficient of `v^k` (free of `v`).
    pub fn coefficient(&self, v: Var, k: i32) -> Poly {
        let t: Vec<(Monomial, Q)> = self
            .terms
            .iter()
            .filter(|(m, _)| m.exponent(v) == k)
            .map(|(m, c)| (m.with_exponent(v, 0), c.clone()))
            .collect();
        Poly::collect(t)
    }

    /// Splits off the part selected by a monomial predicate: `(selected, rest)`.
    pub fn partition(&self, f: impl Fn(&Monomial) -> bool) -> (Poly, Poly) {
        let (a, b): (Vec<_>, Vec<_>) = self.terms.iter().cloned().partition(|(m, _)| f(m));
        (Poly { terms: a }, Poly { terms: b })
    }

    /// Partial derivative with respect to a plain variable (a symbol of role `Real`/`NonZero`);
    /// trigonometric atoms of the same index are not touched (see [`Poly::diff_symbol`]).
    pub fn diff_var(&self, v: Var) -> Poly {
        let mut out = Vec::new();
        for (m, c) in &self.terms {
            let e = m.exponent(v);
            if e != 0 {
                out.push((
                    m.with_exponent(v, add_exponents(e, -1)),
                    c * Q::from_integer(BigInt::from(e)),
                ));
            }
        }
        Poly::from_terms(out)
    }

    /// Partial derivative with respect to a symbol: the plain variable and its
    /// `sin`/`cos` atoms (d sin q/dq = cos q, d cos q/dq = −sin q).
    pub fn diff_symbol(&self, symbol: SymbolId) -> Poly {
        let mut out = Vec::new();
        for (m, c) in &self.terms {
            for &(v, e) in m.factors() {
                if v.symbol() != Some(symbol) {
                    continue;
                }
                let ce = c * Q::from_integer(BigInt::from(e));
                let lowered = m.with_exponent(v, add_exponents(e, -1));
                match v.role() {
                    Role::Real | Role::NonZero => out.push((lowered, ce)),
                    Role::Cos => {
                        let s = Var::sin(symbol);
                        out.push((lowered.mul(&Monomial::var(s, 1)), -ce));
                    }
                    Role::Sin => {
                        let cv = Var::cos(symbol);
                        out.push((lowered.mul(&Monomial::var(cv, 1)), ce));
                    }
                    Role::Sqrt => {}
                }
            }
        }
        Poly::from_terms(out)
    }

    /// Substitutes a polynomial for a variable that occurs with nonnegative exponents only.
    ///
    /// # Panics
    /// If `v` occurs with a negative exponent (use the rational-function substitution).
    pub fn subs(&self, v: Var, value: &Poly) -> Poly {
        if !self.contains(v) {
            return self.clone();
        }
        let mut acc = Poly::zero();
        for (e, coeff) in self.coefficients_in(v) {
            assert!(
                e >= 0,
                "Poly::subs: negative exponent of the substituted variable"
            );
            acc = &acc + &(&coeff * &value.pow(e as u32));
        }
        acc
    }

    /// Simultaneous substitution of polynomials for variables with nonnegative exponents;
    /// variables without a replacement are kept.
    pub fn subs_many(&self, f: &dyn Fn(Var) -> Option<Poly>) -> Poly {
        let mut acc = Vec::new();
        let mut cache: std::collections::BTreeMap<(Var, i32), Poly> = Default::default();
        for (m, c) in &self.terms {
            let mut keep = Vec::new();
            let mut prod = Poly::constant(c.clone());
            for &(v, e) in m.factors() {
                match f(v) {
                    Some(val) => {
                        assert!(e >= 0, "Poly::subs_many: negative exponent");
                        let p = cache.entry((v, e)).or_insert_with(|| val.pow(e as u32));
                        prod = &prod * &*p;
                    }
                    None => keep.push((v, e)),
                }
            }
            let prod = prod.mul_monomial(&Monomial(keep));
            acc.extend(prod.terms);
        }
        Poly::collect(acc)
    }

    /// Evaluates with `f64` values for the variables.
    pub fn eval_f64(&self, f: &dyn Fn(Var) -> f64) -> f64 {
        use num_traits::ToPrimitive;
        self.terms
            .iter()
            .map(|(m, c)| {
                let mut x = c.to_f64().unwrap_or(f64::NAN);
                for &(v, e) in m.factors() {
                    x *= f(v).powi(e);
                }
                x
            })
            .sum()
    }

    /// Evaluates exactly with rational values for the variables (`None` on division by zero).
    pub fn eval_exact(&self, f: &dyn Fn(Var) -> Q) -> Option<Q> {
        let mut acc = Q::zero();
        for (m, c) in &self.terms {
            let mut x = c.clone();
            for &(v, e) in m.factors() {
                let val = f(v);
                if e < 0 {
                    if val.is_zero() {
                        return None;
                    }
                    x /= num_traits::pow(val, (-e) as usize);
                } else {
                    x *= num_traits::pow(val, e as usize);
                }
            }
            acc += x;
        }
        Some(acc)
    }

    /// `(c, p)` with `self = c·p`, `p` having coprime integer coefficients and a positive
    /// leading coefficient. For zero, `(0, 0)`.
    pub fn primitive_integer(&self) -> (Q, Poly) {
        if self.is_zero() {
            return (Q::zero(), Poly::zero());
        }
        // gcd_big, not num-integer's binary gcd: see rational.rs.
        use super::rational::gcd_big;
        let mut den_lcm = BigInt::one();
        for (_, c) in &self.terms {
            let d = c.denom();
            if !d.is_one() {
                let g = gcd_big(&den_lcm, &d);
                den_lcm = &den_lcm / &g * d;
            }
        }
        let mut num_gcd = BigInt::zero();
        for (_, c) in &self.terms {
            let n = c.numer() * (&den_lcm / c.denom());
            num_gcd = gcd_big(&num_gcd, &n);
            if num_gcd.is_one() {
                break;
            }
        }
        let mut content = Q::new(num_gcd, den_lcm);
        if self.leading_coefficient().is_negative() {
            content = -content;
        }
        let p = self.scale(&content.recip());
        (content, p)
    }

    /// Minimal exponent of each `NonZero` variable over all terms, as a monomial (the monomial
    /// content with respect to the invertible variables).
    pub fn nonzero_monomial_content(&self) -> Monomial {
        let mut f = Vec::new();
        for v in self.vars() {
            if v.role() == Role::NonZero {
                let e = self.min_degree(v).unwrap_or(0);
                if e != 0 {
                    f.push((v, e));
                }
            }
        }
        Monomial(f)
    }

    /// `self` divided by [`Self::nonzero_monomial_content`]: a unit in the invertible
    /// variables set apart, so that their smallest exponent is 0 (what the gcd and exact
    /// division take: polynomials, not Laurent polynomials).
    pub fn without_nonzero_monomial_content(&self) -> Poly {
        self.mul_monomial(&Self::monomial_inverse(&self.nonzero_monomial_content()))
    }

    /// The inverse of a monomial with only `NonZero` variables.
    pub fn monomial_inverse(m: &Monomial) -> Monomial {
        Monomial(m.factors().iter().map(|&(v, e)| (v, -e)).collect())
    }

    /// Whether every exponent is nonnegative.
    pub fn is_polynomial(&self) -> bool {
        self.terms
            .iter()
            .all(|(m, _)| m.factors().iter().all(|x| x.1 >= 0))
    }

    /// Total degree in the variables selected by the predicate (`None` for zero).
    pub fn degree_where(&self, f: impl Fn(Var) -> bool) -> Option<i32> {
        self.terms
            .iter()
            .map(|(m, _)| {
                m.factors()
                    .iter()
                    .filter(|x| f(x.0))
                    .map(|x| x.1)
                    .sum::<i32>()
            })
            .max()
    }
}

/// Debug output names variables by index (`v3`, `cos(v2)`, `√3`), since a polynomial carries
/// no symbol table: `Poly(1 + 2*v0^2*v3)`.
impl std::fmt::Debug for Poly {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Poly(")?;
        if self.terms.is_empty() {
            write!(f, "0")?;
        }
        for (k, (m, c)) in self.terms.iter().enumerate() {
            if k > 0 {
                write!(f, " + ")?;
            }
            write!(f, "{c}")?;
            for &(v, e) in m.factors() {
                let name = match v.role() {
                    Role::Real | Role::NonZero => format!("v{}", v.raw()),
                    Role::Cos => format!("cos(v{})", v.raw()),
                    Role::Sin => format!("sin(v{})", v.raw()),
                    Role::Sqrt => format!("√{}", v.raw()),
                };
                if e == 1 {
                    write!(f, "*{name}")?;
                } else {
                    write!(f, "*{name}^{e}")?;
                }
            }
        }
        write!(f, ")")
    }
}

impl Poly {
    /// A conjugate factor that removes one algebraic generator from `self`: for `sin q`, the
    /// image under sin q ↦ −sin q; for square roots, the image under the automorphism √p ↦ −√p
    /// of the smallest prime atom √p. The product
    /// `self · conjugate` is invariant, so it no longer involves that generator. `None` when
    /// `self` has no algebraic atom.
    pub fn rationalizing_conjugate(&self) -> Option<Poly> {
        let atoms: Vec<Var> = self
            .vars()
            .into_iter()
            .filter(|v| v.is_algebraic())
            .collect();
        if let Some(&s) = atoms.iter().find(|v| v.role() == Role::Sin) {
            return Some(self.flip(|m| m.exponent(s) % 2 != 0));
        }
        let root = atoms.iter().copied().find(|v| v.role() == Role::Sqrt)?;
        Some(self.flip(|m| m.exponent(root) % 2 != 0))
    }

    /// Negates the terms whose monomial satisfies the predicate.
    fn flip(&self, f: impl Fn(&Monomial) -> bool) -> Poly {
        Poly {
            terms: self
                .terms
                .iter()
                .map(|(m, c)| (m.clone(), if f(m) { -c } else { c.clone() }))
                .collect(),
        }
    }
}

impl From<Q> for Poly {
    fn from(c: Q) -> Self {
        Poly::constant(c)
    }
}

impl Add for &Poly {
    type Output = Poly;
    fn add(self, o: &Poly) -> Poly {
        if self.is_zero() {
            return o.clone();
        }
        if o.is_zero() {
            return self.clone();
        }
        let (a, b) = (&self.terms, &o.terms);
        // Under a budget (an analysis), the terms merged are its work.
        super::budget::charge_terms((a.len() + b.len()) as u64);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].0.cmp(&b[j].0) {
                std::cmp::Ordering::Less => {
                    out.push(a[i].clone());
                    i += 1;
                }
                std::cmp::Ordering::Greater => {
                    out.push(b[j].clone());
                    j += 1;
                }
                std::cmp::Ordering::Equal => {
                    let c = &a[i].1 + &b[j].1;
                    if !c.is_zero() {
                        out.push((a[i].0.clone(), c));
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend_from_slice(&b[j..]);
        Poly { terms: out }
    }
}

impl Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        Poly {
            terms: self.terms.iter().map(|(m, c)| (m.clone(), -c)).collect(),
        }
    }
}

impl Sub for &Poly {
    type Output = Poly;
    fn sub(self, o: &Poly) -> Poly {
        self + &(-o)
    }
}

/// The most terms a product reserves before it forms them (about 6 MB).
const PRODUCT_RESERVE: usize = 1 << 16;

impl Mul for &Poly {
    type Output = Poly;
    fn mul(self, o: &Poly) -> Poly {
        if self.is_zero() || o.is_zero() {
            return Poly::zero();
        }
        if let Some(c) = o.as_constant() {
            return self.scale(&c);
        }
        if let Some(c) = self.as_constant() {
            return o.scale(&c);
        }
        // Under a budget (an analysis), the products are its work.
        let products = self.terms.len().saturating_mul(o.terms.len());
        super::budget::charge_terms(u64::try_from(products).unwrap_or(u64::MAX));
        // Reserved up to a bound, then grown as the terms come: a product too large to form
        // fails where its terms run out of memory (or, under a budget, before), never on
        // reserving m·n terms at once.
        let mut out = Vec::with_capacity(products.min(PRODUCT_RESERVE));
        for (m1, c1) in &self.terms {
            for (m2, c2) in &o.terms {
                reduce_into(m1.mul(m2), c1 * c2, &mut out);
            }
        }
        Poly::collect(out)
    }
}

macro_rules! forward_owned {
    ($tr:ident, $f:ident, $t:ty) => {
        impl $tr<$t> for $t {
            type Output = $t;
            fn $f(self, o: $t) -> $t {
                (&self).$f(&o)
            }
        }
        impl $tr<&$t> for $t {
            type Output = $t;
            fn $f(self, o: &$t) -> $t {
                (&self).$f(o)
            }
        }
        impl $tr<$t> for &$t {
            type Output = $t;
            fn $f(self, o: $t) -> $t {
                self.$f(&o)
            }
        }
    };
}
pub(crate) use forward_owned;

forward_owned!(Add, add, Poly);
forward_owned!(Sub, sub, Poly);
forward_owned!(Mul, mul, Poly);

impl Neg for Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        -&self
    }
}
