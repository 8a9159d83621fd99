//! Exact tools on one variable: resultants and discriminants (of multivariate polynomials in a
//! chosen variable), square-free factorization, Sturm sequences, real-root isolation and real
//! algebraic numbers with certified enclosures — the tools stability boundaries need, so that
//! a threshold such as 3/2 − √2 comes out exact.

use super::matrix::Matrix;
use super::poly::{Monomial, Poly, Q};
use super::radical::sqrt_rational;
use super::ratfunc::RatFunc;
use super::var::Var;
use num_traits::{One, Zero};
use std::fmt;

/// The Sylvester matrix of two polynomials in `x` (coefficients in the other variables).
fn sylvester(f: &Poly, g: &Poly, x: Var) -> Option<Matrix> {
    let (m, n) = (f.degree(x)?, g.degree(x)?);
    if m < 0 || n < 0 || f.min_degree(x)? < 0 || g.min_degree(x)? < 0 {
        return None;
    }
    let (m, n) = (m as usize, n as usize);
    let size = m + n;
    if size == 0 {
        return Some(Matrix::identity(0));
    }
    let fc: Vec<Poly> = (0..=m).rev().map(|k| f.coefficient(x, k as i32)).collect();
    let gc: Vec<Poly> = (0..=n).rev().map(|k| g.coefficient(x, k as i32)).collect();
    Some(Matrix::from_fn(size, size, |i, j| {
        let (coeffs, shift) = if i < n { (&fc, i) } else { (&gc, i - n) };
        if j >= shift && j - shift < coeffs.len() {
            RatFunc::from(coeffs[j - shift].clone())
        } else {
            RatFunc::zero()
        }
    }))
}

/// The resultant Res_x(f, g), the determinant of the Sylvester matrix (fraction-free).
/// `None` when an operand is zero or has negative powers of `x`.
pub fn resultant(f: &Poly, g: &Poly, x: Var) -> Option<RatFunc> {
    if f.is_zero() || g.is_zero() {
        return None;
    }
    Some(sylvester(f, g, x)?.determinant())
}

/// [`resultant`] within a budget of `work` term products of the fraction-free elimination
/// ([`Matrix::determinant_within`]), decreased by what it spends: `None` also when it would
/// need more.
pub fn resultant_within(f: &Poly, g: &Poly, x: Var, work: &mut u64) -> Option<RatFunc> {
    if f.is_zero() || g.is_zero() {
        return None;
    }
    sylvester(f, g, x)?.determinant_within(work)
}

/// The discriminant (−1)^{n(n−1)/2} Res_x(f, ∂f/∂x) / lc_x(f), for deg_x f = n ≥ 1.
pub fn discriminant(f: &Poly, x: Var) -> Option<RatFunc> {
    let n = f.degree(x)?;
    if n < 1 {
        return None;
    }
    let r = resultant(f, &f.diff_var(x), x)?;
    let lc = RatFunc::from(f.coefficient(x, n));
    let sign = if (n * (n - 1) / 2) % 2 == 0 { 1 } else { -1 };
    r.scale(&Q::int(sign)).checked_div(&lc)
}

/// A univariate polynomial over ℚ, dense, coefficients by ascending degree.
///
/// Invariant: no trailing zero coefficient (zero is the empty vector).
#[derive(Clone, PartialEq, Eq, Debug, Default)]
pub struct UPoly(Vec<Q>);

impl UPoly {
    /// From coefficients by ascending degree.
    pub fn new(mut c: Vec<Q>) -> Self {
        while c.last().map(|x| x.is_zero()).unwrap_or(false) {
            c.pop();
        }
        UPoly(c)
    }

    /// A polynomial in `x` whose coefficients are constants, if it is one.
    pub fn from_poly(p: &Poly, x: Var) -> Option<Self> {
        if p.vars().iter().any(|&v| v != x) || p.min_degree(x).unwrap_or(0) < 0 {
            return None;
        }
        let deg = p.degree(x).unwrap_or(0).max(0) as usize;
        let mut c = vec![Q::zero(); deg + 1];
        for (m, q) in p.terms() {
            c[m.exponent(x) as usize] = q.clone();
        }
        Some(UPoly::new(c))
    }

    /// Back to a polynomial in `x`.
    pub fn to_poly(&self, x: Var) -> Poly {
        Poly::from_terms(
            self.0
                .iter()
                .enumerate()
                .map(|(k, c)| (Monomial::var(x, k as i32), c.clone()))
                .collect(),
        )
    }

    /// Coefficients by ascending degree.
    pub fn coefficients(&self) -> &[Q] {
        &self.0
    }

    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        self.0.is_empty()
    }

    /// The degree (`None` for zero).
    pub fn degree(&self) -> Option<usize> {
        self.0.len().checked_sub(1)
    }

    fn lead(&self) -> Q {
        self.0.last().cloned().unwrap_or_else(Q::zero)
    }

    /// The value at a rational point.
    pub fn eval(&self, x: &Q) -> Q {
        let mut acc = Q::zero();
        for c in self.0.iter().rev() {
            acc = &(&acc * x) + c;
        }
        acc
    }

    /// The derivative.
    pub fn derivative(&self) -> UPoly {
        UPoly::new(
            self.0
                .iter()
                .enumerate()
                .skip(1)
                .map(|(k, c)| c * &Q::int(k as i64))
                .collect(),
        )
    }

    /// Euclidean division: `(q, r)` with `self = q·d + r`, deg r < deg d.
    ///
    /// # Panics
    /// If `d` is zero.
    pub fn div_rem(&self, d: &UPoly) -> (UPoly, UPoly) {
        assert!(!d.is_zero(), "division by the zero polynomial");
        let mut r = self.0.clone();
        let dd = d.0.len() - 1;
        let inv = d.lead().recip();
        if r.len() < d.0.len() {
            return (UPoly::default(), UPoly::new(r));
        }
        let mut q = vec![Q::zero(); r.len() - dd];
        while r.len() > dd && !r.is_empty() {
            let k = r.len() - 1 - dd;
            let f = &r[r.len() - 1] * &inv;
            for (i, c) in d.0.iter().enumerate() {
                r[i + k] = &r[i + k] - &(&f * c);
            }
            q[k] = f;
            r.pop();
            while r.last().map(|x| x.is_zero()).unwrap_or(false) {
                r.pop();
            }
        }
        (UPoly::new(q), UPoly::new(r))
    }

    /// The monic gcd.
    pub fn gcd(&self, o: &UPoly) -> UPoly {
        let (mut a, mut b) = (self.clone(), o.clone());
        while !b.is_zero() {
            let r = a.div_rem(&b).1;
            a = b;
            b = r;
        }
        a.monic()
    }

    /// Divided by its leading coefficient.
    pub fn monic(&self) -> UPoly {
        if self.is_zero() {
            return self.clone();
        }
        let inv = self.lead().recip();
        UPoly(self.0.iter().map(|c| c * &inv).collect())
    }

    /// Square-free factorization (Yun): `[(f₁, 1), (f₂, 2), …]` with `self = c ∏ f_k^k`,
    /// each f_k monic, square-free and pairwise coprime (factors equal to 1 are left out).
    pub fn square_free(&self) -> Vec<(UPoly, u32)> {
        let mut out = Vec::new();
        if self.degree().unwrap_or(0) == 0 {
            return out;
        }
        let d = self.derivative();
        let mut a = self.gcd(&d);
        let mut b = self.div_rem(&a).0;
        let mut c = d.div_rem(&a).0;
        let mut k = 1;
        loop {
            let e = &c - &b.derivative();
            if e.is_zero() {
                if b.degree().unwrap_or(0) > 0 {
                    out.push((b.monic(), k));
                }
                break;
            }
            a = b.gcd(&e);
            if a.degree().unwrap_or(0) > 0 {
                out.push((a.clone(), k));
            }
            b = b.div_rem(&a).0;
            c = e.div_rem(&a).0;
            k += 1;
        }
        out
    }

    /// The square-free part (product of the distinct irreducible factors), monic.
    pub fn square_free_part(&self) -> UPoly {
        if self.degree().unwrap_or(0) == 0 {
            return UPoly::new(vec![Q::one()]);
        }
        self.div_rem(&self.gcd(&self.derivative())).0.monic()
    }

    /// The Sturm sequence p, p′, −rem(p, p′), ….
    pub fn sturm(&self) -> Vec<UPoly> {
        let mut seq = vec![self.clone(), self.derivative()];
        while !seq[seq.len() - 1].is_zero() {
            let n = seq.len();
            let r = seq[n - 2].div_rem(&seq[n - 1]).1;
            if r.is_zero() {
                break;
            }
            seq.push(-&r);
        }
        seq.retain(|p| !p.is_zero());
        seq
    }

    /// The number of distinct real roots in (a, b] (Sturm's theorem), for a < b.
    pub fn count_roots(&self, a: &Q, b: &Q) -> usize {
        let seq = self.square_free_part().sturm();
        let var = |x: &Q| {
            let signs: Vec<bool> = seq
                .iter()
                .map(|p| p.eval(x))
                .filter(|v| !v.is_zero())
                .map(|v| v.is_positive())
                .collect();
            signs.windows(2).filter(|w| w[0] != w[1]).count()
        };
        var(a).saturating_sub(var(b))
    }

    /// The sign of p on the open interval (a, b), a < b, when it is constant there: `Some(1)`,
    /// `Some(-1)`, or `Some(0)` for the zero polynomial; `None` when p has a root in (a, b).
    /// Decided exactly by Sturm's theorem and one evaluation.
    pub fn sign_on(&self, a: &Q, b: &Q) -> Option<i8> {
        if self.is_zero() {
            return Some(0);
        }
        // Roots in (a, b) = roots in (a, b] minus a root at b.
        let at_b = usize::from(self.eval(b).is_zero());
        if self.count_roots(a, b) > at_b {
            return None;
        }
        let mid = (a + b) * Q::from_i128(1, 2);
        Some(if self.eval(&mid).is_positive() { 1 } else { -1 })
    }

    /// A bound B with every real root in (−B, B) (Cauchy).
    pub fn root_bound(&self) -> Q {
        let lead = self.lead();
        let mut m = Q::zero();
        for c in &self.0[..self.0.len().saturating_sub(1)] {
            let r = (c / &lead).abs();
            if r > m {
                m = r;
            }
        }
        &m + &Q::one()
    }

    /// All real roots, isolated and in increasing order.
    pub fn real_roots(&self) -> Vec<RealAlgebraic> {
        if self.degree().unwrap_or(0) == 0 {
            return Vec::new();
        }
        let p = self.square_free_part();
        let b = p.root_bound();
        let mut out = Vec::new();
        // Intervals (lo, hi] with their root counts; p(B) ≠ 0, and a root at a bisection point
        // is found as the upper end of the left half.
        let mut stack = vec![(-&b, b)];
        while let Some((lo, hi)) = stack.pop() {
            match p.count_roots(&lo, &hi) {
                0 => {}
                1 if p.eval(&hi).is_zero() => out.push(RealAlgebraic::rational(&hi, &p)),
                1 => out.push(RealAlgebraic {
                    poly: p.clone(),
                    lo,
                    hi,
                }),
                _ => {
                    let mid = (&lo + &hi) * Q::from_i128(1, 2);
                    stack.push((lo, mid.clone()));
                    stack.push((mid, hi));
                }
            }
        }
        out.sort_by(|a, b| a.hi.cmp(&b.hi));
        out
    }
}

impl std::ops::Sub for &UPoly {
    type Output = UPoly;
    fn sub(self, o: &UPoly) -> UPoly {
        let n = self.0.len().max(o.0.len());
        UPoly::new(
            (0..n)
                .map(|k| {
                    let a = self.0.get(k).cloned().unwrap_or_else(Q::zero);
                    let b = o.0.get(k).cloned().unwrap_or_else(Q::zero);
                    &a - &b
                })
                .collect(),
        )
    }
}

impl std::ops::Neg for &UPoly {
    type Output = UPoly;
    fn neg(self) -> UPoly {
        UPoly(self.0.iter().map(|c| -c).collect())
    }
}

/// A real algebraic number: the only root of a square-free polynomial in (lo, hi], or the
/// rational lo = hi.
///
/// Invariant: `poly` is square-free; either `lo == hi` is a root, or `poly` has exactly one
/// root in (lo, hi].
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct RealAlgebraic {
    /// A square-free polynomial it is a root of.
    pub poly: UPoly,
    /// Lower end of the isolating interval (excluded unless equal to `hi`).
    pub lo: Q,
    /// Upper end (included).
    pub hi: Q,
}

impl RealAlgebraic {
    fn rational(x: &Q, p: &UPoly) -> Self {
        RealAlgebraic {
            poly: p.clone(),
            lo: x.clone(),
            hi: x.clone(),
        }
    }

    /// The value, when rational.
    pub fn as_rational(&self) -> Option<Q> {
        if self.lo == self.hi {
            return Some(self.lo.clone());
        }
        // Rational root theorem on the integer-primitive form: a root p/q has p | a₀, q | aₙ.
        let den_lcm = self.poly.0.iter().fold(num_bigint::BigInt::one(), |l, c| {
            num_integer::Integer::lcm(&l, &c.denom())
        });
        let ints: Vec<num_bigint::BigInt> = self
            .poly
            .0
            .iter()
            .map(|c| c.numer() * (&den_lcm / c.denom()))
            .collect();
        let small = |n: &num_bigint::BigInt| -> Option<u64> {
            use num_traits::{Signed, ToPrimitive};
            n.abs().to_u64().filter(|&v| v <= 1_000_000_000_000)
        };
        let (a0, an) = (small(&ints[0])?, small(&ints[ints.len() - 1])?);
        if a0 == 0 {
            let zero = Q::zero();
            return (zero > self.lo && zero <= self.hi).then_some(zero);
        }
        for p in divisors(a0) {
            for q in divisors(an) {
                for sign in [1i128, -1] {
                    let r = Q::from_i128(sign * p as i128, q as i128);
                    if r > self.lo && r <= self.hi && self.poly.eval(&r).is_zero() {
                        return Some(r);
                    }
                }
            }
        }
        None
    }

    /// Halves the isolating interval until its width is below `width`.
    pub fn refine(&mut self, width: &Q) {
        if self.lo == self.hi {
            return;
        }
        // The root is simple (the polynomial is square-free), so p changes sign across it and
        // one evaluation per halving decides the side (no Sturm sequence needed).
        let at_hi = self.poly.eval(&self.hi);
        if at_hi.is_zero() {
            self.lo = self.hi.clone();
            return;
        }
        let hi_positive = at_hi.is_positive();
        while &self.hi - &self.lo > *width {
            let mid = (&self.lo + &self.hi) * Q::from_i128(1, 2);
            let at_mid = self.poly.eval(&mid);
            if at_mid.is_zero() {
                self.lo = mid.clone();
                self.hi = mid;
                return;
            }
            // Same sign at mid and hi: no root in (mid, hi] (one root in (lo, hi] in all).
            if at_mid.is_positive() == hi_positive {
                self.hi = mid;
            } else {
                self.lo = mid;
            }
        }
    }

    /// A certified decimal enclosure `[lo, hi]` of width below 10^−digits, as strings.
    pub fn enclosure(&self, digits: u32) -> (String, String) {
        let mut r = self.clone();
        let w = Q::from_i128(1, 10i128.pow(digits.min(30)));
        r.refine(&w);
        (decimal(&r.lo, digits, false), decimal(&r.hi, digits, true))
    }

    /// The exact value in radicals when the defining polynomial is of degree ≤ 2 (over the
    /// symbol table's √ atoms): `3/2 − √2`.
    pub fn radical(&self) -> Option<RatFunc> {
        if let Some(r) = self.as_rational() {
            return Some(RatFunc::from(r));
        }
        let factor = self
            .poly
            .square_free()
            .into_iter()
            .map(|(f, _)| f)
            .find(|f| f.degree() == Some(2) && f.count_roots(&self.lo, &self.hi) == 1)
            .or_else(|| (self.poly.degree() == Some(2)).then(|| self.poly.clone()))?;
        let (c, b, a) = (&factor.0[0], &factor.0[1], &factor.0[2]);
        let disc = &(b * b) - &(&Q::int(4) * &(a * c));
        let two_a = a * &Q::int(2);
        let centre = -&(b / &two_a);
        let half = sqrt_rational(&(&disc / &(&two_a * &two_a))).ok()?;
        // The root lies above the centre unless it is in (lo, centre].
        let below = self.lo < centre && factor.count_roots(&self.lo, &centre) == 1;
        let root = if !below {
            &RatFunc::from(centre) + &half
        } else {
            &RatFunc::from(centre) - &half
        };
        Some(root)
    }
}

fn divisors(n: u64) -> Vec<u64> {
    let mut small = Vec::new();
    let mut large = Vec::new();
    let mut d = 1;
    while d * d <= n {
        if n % d == 0 {
            small.push(d);
            if d * d != n {
                large.push(n / d);
            }
        }
        d += 1;
    }
    small.extend(large.into_iter().rev());
    small
}

/// A rational as a decimal with `digits` digits, rounded down (`up = false`) or up.
fn decimal(x: &Q, digits: u32, up: bool) -> String {
    let scale = num_bigint::BigInt::from(10).pow(digits);
    let n = x.numer() * &scale;
    let d = x.denom();
    let (mut q, r) = num_integer::Integer::div_mod_floor(&n, &d);
    if up && !r.is_zero() {
        q += 1;
    }
    let neg = q < num_bigint::BigInt::zero();
    let s = if neg {
        (-&q).to_string()
    } else {
        q.to_string()
    };
    let s = format!("{:0>width$}", s, width = digits as usize + 1);
    let (i, f) = s.split_at(s.len() - digits as usize);
    format!("{}{}.{}", if neg { "-" } else { "" }, i, f)
}

impl fmt::Display for RealAlgebraic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (lo, hi) = self.enclosure(10);
        write!(f, "[{lo}, {hi}]")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algebra::var::Role;

    fn u(c: &[i64]) -> UPoly {
        UPoly::new(c.iter().map(|&x| Q::int(x)).collect())
    }

    #[test]
    fn boundary_three_halves_minus_root_two() {
        // 4x² − 12x + 1 has roots 3/2 ± √2.
        let p = u(&[1, -12, 4]);
        let roots = p.real_roots();
        assert_eq!(roots.len(), 2);
        let small = roots[0].radical().expect("quadratic");
        let expected =
            &RatFunc::from(Q::from_i128(3, 2)) - &RatFunc::var(Var::from_parts(2, Role::Sqrt));
        assert_eq!(small, expected);
        let (lo, hi) = roots[0].enclosure(10);
        assert_eq!((lo.as_str(), hi.as_str()), ("0.0857864376", "0.0857864377"));
    }

    #[test]
    fn sign_on_intervals() {
        // 4x² − 12x + 1 < 0 between its roots 3/2 ± √2, > 0 outside; a root at an end is
        // outside the open interval.
        let p = u(&[1, -12, 4]);
        assert_eq!(p.sign_on(&Q::int(0), &Q::from_i128(1, 20)), Some(1));
        assert_eq!(p.sign_on(&Q::from_i128(1, 10), &Q::int(2)), Some(-1));
        assert_eq!(p.sign_on(&Q::int(0), &Q::int(1)), None);
        let q = u(&[-1, 1]);
        assert_eq!(q.sign_on(&Q::int(1), &Q::int(2)), Some(1));
        assert_eq!(q.sign_on(&Q::int(0), &Q::int(1)), Some(-1));
        assert_eq!(UPoly::new(vec![]).sign_on(&Q::int(0), &Q::int(1)), Some(0));
    }

    #[test]
    fn square_free_and_sturm() {
        // (x − 1)²(x + 2) = x³ − 3x + 2
        let p = u(&[2, -3, 0, 1]);
        let sf = p.square_free();
        assert_eq!(sf, vec![(u(&[2, 1]), 1), (u(&[-1, 1]), 2)]);
        assert_eq!(p.count_roots(&Q::int(-10), &Q::int(10)), 2);
        let roots = p.real_roots();
        let values: Vec<Q> = roots
            .iter()
            .map(|r| r.as_rational().expect("rational"))
            .collect();
        assert_eq!(values, vec![Q::int(-2), Q::int(1)]);
    }

    #[test]
    fn resultant_and_discriminant() {
        let x = Var::from_parts(0, Role::Real);
        let a = Var::from_parts(1, Role::Real);
        // disc_x(x² + a x + 1) = a² − 4
        let f = Poly::from_terms(vec![
            (Monomial::var(x, 2), Q::one()),
            (Monomial::from_factors(vec![(x, 1), (a, 1)]), Q::one()),
            (Monomial::one(), Q::one()),
        ]);
        let d = discriminant(&f, x).expect("degree 2");
        let expected = Poly::from_terms(vec![
            (Monomial::var(a, 2), Q::one()),
            (Monomial::one(), Q::int(-4)),
        ]);
        assert_eq!(d, RatFunc::from(expected));
        // Res_x(x − a, x² − 2) = a² − 2
        let g = Poly::from_terms(vec![
            (Monomial::var(x, 1), Q::one()),
            (Monomial::var(a, 1), Q::int(-1)),
        ]);
        let h = Poly::from_terms(vec![
            (Monomial::var(x, 2), Q::one()),
            (Monomial::one(), Q::int(-2)),
        ]);
        let r = resultant(&g, &h, x).expect("nonzero");
        let expected = Poly::from_terms(vec![
            (Monomial::var(a, 2), Q::one()),
            (Monomial::one(), Q::int(-2)),
        ]);
        assert_eq!(r, RatFunc::from(expected));
    }
}
