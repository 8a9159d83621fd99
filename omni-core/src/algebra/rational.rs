//! Exact rational numbers with an inline fast path.
//!
//! Coefficients of mechanics are mostly small (1, −2, 1/2 …): they live inline as a pair of
//! machine integers, and only values that do not fit go to `BigRational`. The representation is
//! canonical, so derived equality and hashing are value equality.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// An exact rational number.
///
/// Invariant: `Small(n, d)` with `d > 0`, `gcd(n, d) = 1`, and `n, d ≠ i64::MIN` whenever the
/// reduced value fits; `Big` only for values that do not fit. Hence equal values have equal
/// representations.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Q(Repr);

#[derive(Clone, PartialEq, Eq, Hash)]
enum Repr {
    Small(i64, i64),
    Big(BigRational),
}

fn gcd_i128(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

/// gcd(|a|, |b|), with gcd(0, 0) = 0.
///
/// The longer operand is first reduced modulo the shorter: num-integer's binary gcd removes
/// about one bit per round, so alone it takes time quadratic in the longer operand even when
/// the other is 1 or small, the usual case of a coefficient over its denominator.
pub(crate) fn gcd_big(a: &BigInt, b: &BigInt) -> BigInt {
    use num_integer::Integer;
    let (a, b) = (a.abs(), b.abs());
    let (long, short) = if a.bits() >= b.bits() { (a, b) } else { (b, a) };
    if short.is_zero() {
        return long;
    }
    if short.is_one() {
        return short;
    }
    let r = long % &short;
    if r.is_zero() {
        return short;
    }
    short.gcd(&r)
}

impl Q {
    /// `n/d` from machine integers.
    ///
    /// # Panics
    /// If `d` is zero.
    pub fn from_i128(n: i128, d: i128) -> Q {
        assert!(d != 0, "rational with zero denominator");
        let g = gcd_i128(n, d);
        let (mut n, mut d) = (n / g, d / g);
        if d < 0 {
            n = -n;
            d = -d;
        }
        let fits = |x: i128| x > i64::MIN as i128 && x <= i64::MAX as i128;
        if fits(n) && fits(d) {
            Q(Repr::Small(n as i64, d as i64))
        } else {
            // Already reduced with a positive denominator: num-rational's reduction would run
            // its slow binary gcd again.
            Q(Repr::Big(BigRational::new_raw(
                BigInt::from(n),
                BigInt::from(d),
            )))
        }
    }

    fn from_big(r: BigRational) -> Q {
        // BigRational keeps itself reduced with a positive denominator.
        match (r.numer().to_i64(), r.denom().to_i64()) {
            (Some(n), Some(d)) if n != i64::MIN && d != i64::MIN => Q(Repr::Small(n, d)),
            _ => Q(Repr::Big(r)),
        }
    }

    fn to_big(&self) -> BigRational {
        match &self.0 {
            Repr::Small(n, d) => BigRational::new_raw(BigInt::from(*n), BigInt::from(*d)),
            Repr::Big(r) => r.clone(),
        }
    }

    /// `n/d`.
    ///
    /// # Panics
    /// If `d` is zero.
    pub fn new(n: BigInt, d: BigInt) -> Q {
        match (n.to_i64(), d.to_i64()) {
            (Some(a), Some(b)) => Q::from_i128(a as i128, b as i128),
            _ => Q::reduced(n, d),
        }
    }

    /// `n/d` reduced by [`gcd_big`] (not num-rational's reduction, whose binary gcd is slow on
    /// a long numerator over a short denominator).
    ///
    /// # Panics
    /// If `d` is zero.
    fn reduced(n: BigInt, d: BigInt) -> Q {
        assert!(!d.is_zero(), "rational with zero denominator");
        let (mut n, mut d) = if d.is_negative() { (-n, -d) } else { (n, d) };
        if !d.is_one() {
            let g = gcd_big(&n, &d);
            if !g.is_one() {
                n /= &g;
                d /= &g;
            }
        }
        Q::from_big(BigRational::new_raw(n, d))
    }

    /// An integer.
    pub fn from_integer(n: BigInt) -> Q {
        match n.to_i64() {
            Some(a) if a != i64::MIN => Q(Repr::Small(a, 1)),
            _ => Q(Repr::Big(BigRational::from_integer(n))),
        }
    }

    /// A machine integer.
    pub fn int(n: i64) -> Q {
        Q::from_i128(n as i128, 1)
    }

    /// The exact value of a finite float (`None` for NaN and infinities).
    pub fn from_float(x: f64) -> Option<Q> {
        BigRational::from_float(x).map(Q::from_big)
    }

    /// The numerator (in lowest terms; carries the sign).
    pub fn numer(&self) -> BigInt {
        match &self.0 {
            Repr::Small(n, _) => BigInt::from(*n),
            Repr::Big(r) => r.numer().clone(),
        }
    }

    /// The denominator (positive, in lowest terms).
    pub fn denom(&self) -> BigInt {
        match &self.0 {
            Repr::Small(_, d) => BigInt::from(*d),
            Repr::Big(r) => r.denom().clone(),
        }
    }

    /// The size of the value in the parser's budget: the 64-bit words of the numerator plus
    /// those of the denominator (at least one each), times 8 for a value that is not an
    /// integer. A product of two coefficients costs about `a.limbs() · b.limbs()` word
    /// products; collecting it into a sum of rationals reduces the result by a binary gcd,
    /// which removes about a bit per pass over the words (about 64 = 8² times a product of
    /// that size), and which integers skip.
    pub fn limbs(&self) -> u64 {
        match &self.0 {
            Repr::Small(_, d) => {
                if *d == 1 {
                    2
                } else {
                    16
                }
            }
            Repr::Big(r) => {
                let words =
                    r.numer().bits().div_ceil(64).max(1) + r.denom().bits().div_ceil(64).max(1);
                if r.is_integer() {
                    words
                } else {
                    8 * words
                }
            }
        }
    }

    /// Whether the value is an integer.
    pub fn is_integer(&self) -> bool {
        match &self.0 {
            Repr::Small(_, d) => *d == 1,
            Repr::Big(r) => r.is_integer(),
        }
    }

    /// `1/self`.
    ///
    /// # Panics
    /// If `self` is zero.
    pub fn recip(&self) -> Q {
        match &self.0 {
            Repr::Small(n, d) => Q::from_i128(*d as i128, *n as i128),
            Repr::Big(r) => Q::from_big(r.recip()),
        }
    }

    /// Whether `self < 0`.
    pub fn is_negative(&self) -> bool {
        match &self.0 {
            Repr::Small(n, _) => *n < 0,
            Repr::Big(r) => r.is_negative(),
        }
    }

    /// Whether `self > 0`.
    pub fn is_positive(&self) -> bool {
        match &self.0 {
            Repr::Small(n, _) => *n > 0,
            Repr::Big(r) => r.is_positive(),
        }
    }

    /// `|self|`.
    pub fn abs(&self) -> Q {
        if self.is_negative() {
            -self
        } else {
            self.clone()
        }
    }

    /// `self^e`.
    pub fn pow(&self, e: u32) -> Q {
        num_traits::pow(self.clone(), e as usize)
    }
}

impl Zero for Q {
    fn zero() -> Q {
        Q(Repr::Small(0, 1))
    }
    fn is_zero(&self) -> bool {
        matches!(self.0, Repr::Small(0, _))
    }
}

impl One for Q {
    fn one() -> Q {
        Q(Repr::Small(1, 1))
    }
    fn is_one(&self) -> bool {
        matches!(self.0, Repr::Small(1, 1))
    }
}

impl ToPrimitive for Q {
    fn to_i64(&self) -> Option<i64> {
        match &self.0 {
            Repr::Small(n, 1) => Some(*n),
            Repr::Small(..) => None,
            Repr::Big(r) => r.to_i64(),
        }
    }
    fn to_u64(&self) -> Option<u64> {
        self.to_i64().and_then(|x| u64::try_from(x).ok())
    }
    fn to_f64(&self) -> Option<f64> {
        match &self.0 {
            // Exact when both fit in the 53-bit mantissa; otherwise the correctly rounded path.
            Repr::Small(n, d) if n.unsigned_abs() < (1 << 53) && *d < (1 << 53) => {
                Some(*n as f64 / *d as f64)
            }
            _ => self.to_big().to_f64(),
        }
    }
}

impl Ord for Q {
    fn cmp(&self, o: &Q) -> Ordering {
        match (&self.0, &o.0) {
            (Repr::Small(a, b), Repr::Small(c, d)) => {
                (*a as i128 * *d as i128).cmp(&(*c as i128 * *b as i128))
            }
            _ => self.to_big().cmp(&o.to_big()),
        }
    }
}

impl PartialOrd for Q {
    fn partial_cmp(&self, o: &Q) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl fmt::Display for Q {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Repr::Small(n, 1) => write!(f, "{n}"),
            Repr::Small(n, d) => write!(f, "{n}/{d}"),
            Repr::Big(r) => write!(f, "{r}"),
        }
    }
}

impl fmt::Debug for Q {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl Add for &Q {
    type Output = Q;
    fn add(self, o: &Q) -> Q {
        if let (Repr::Small(a, b), Repr::Small(c, d)) = (&self.0, &o.0) {
            let (a, b, c, d) = (*a as i128, *b as i128, *c as i128, *d as i128);
            if b == d {
                return Q::from_i128(a + c, b);
            }
            return Q::from_i128(a * d + c * b, b * d);
        }
        let (x, y) = (self.to_big(), o.to_big());
        if x.denom() == y.denom() {
            if x.is_integer() {
                return Q::from_big(BigRational::new_raw(
                    x.numer() + y.numer(),
                    x.denom().clone(),
                ));
            }
            return Q::reduced(x.numer() + y.numer(), x.denom().clone());
        }
        // Henrici: with g = gcd(b, d), a/b + c/d = (a·(d/g) + c·(b/g)) / (b·(d/g)), and only g
        // can share a factor with that numerator.
        let g = gcd_big(x.denom(), y.denom());
        let (b1, d1) = (x.denom() / &g, y.denom() / &g);
        let num = x.numer() * &d1 + y.numer() * &b1;
        let den = x.denom() * &d1;
        if g.is_one() {
            return Q::from_big(BigRational::new_raw(num, den));
        }
        Q::reduced(num, den)
    }
}

impl Sub for &Q {
    type Output = Q;
    fn sub(self, o: &Q) -> Q {
        self + &(-o)
    }
}

impl Mul for &Q {
    type Output = Q;
    fn mul(self, o: &Q) -> Q {
        if let (Repr::Small(a, b), Repr::Small(c, d)) = (&self.0, &o.0) {
            if *b == 1 && *d == 1 {
                return Q::from_i128(*a as i128 * *c as i128, 1);
            }
            return Q::from_i128(*a as i128 * *c as i128, *b as i128 * *d as i128);
        }
        let (x, y) = (self.to_big(), o.to_big());
        if x.is_zero() || y.is_zero() {
            return Q::zero();
        }
        // Cross-cancel first (a/b)(c/d) = (a/g₁)(c/g₂) / ((b/g₂)(d/g₁)), g₁ = gcd(a, d),
        // g₂ = gcd(c, b): the result is then reduced.
        let (g1, g2) = (gcd_big(x.numer(), y.denom()), gcd_big(y.numer(), x.denom()));
        let num = (x.numer() / &g1) * (y.numer() / &g2);
        let den = (x.denom() / &g2) * (y.denom() / &g1);
        Q::from_big(BigRational::new_raw(num, den))
    }
}

impl Div for &Q {
    type Output = Q;
    /// # Panics
    /// On division by zero.
    fn div(self, o: &Q) -> Q {
        assert!(!o.is_zero(), "rational division by zero");
        self * &o.recip()
    }
}

impl Neg for &Q {
    type Output = Q;
    fn neg(self) -> Q {
        match &self.0 {
            Repr::Small(n, d) => Q(Repr::Small(-n, *d)),
            Repr::Big(r) => Q::from_big(-r),
        }
    }
}

impl Neg for Q {
    type Output = Q;
    fn neg(self) -> Q {
        -&self
    }
}

macro_rules! owned_ops {
    ($tr:ident, $f:ident, $atr:ident, $af:ident) => {
        impl $tr<Q> for Q {
            type Output = Q;
            fn $f(self, o: Q) -> Q {
                (&self).$f(&o)
            }
        }
        impl $tr<&Q> for Q {
            type Output = Q;
            fn $f(self, o: &Q) -> Q {
                (&self).$f(o)
            }
        }
        impl $tr<Q> for &Q {
            type Output = Q;
            fn $f(self, o: Q) -> Q {
                self.$f(&o)
            }
        }
        impl $atr<Q> for Q {
            fn $af(&mut self, o: Q) {
                *self = (&*self).$f(&o);
            }
        }
        impl $atr<&Q> for Q {
            fn $af(&mut self, o: &Q) {
                *self = (&*self).$f(o);
            }
        }
    };
}

owned_ops!(Add, add, AddAssign, add_assign);
owned_ops!(Sub, sub, SubAssign, sub_assign);
owned_ops!(Mul, mul, MulAssign, mul_assign);
owned_ops!(Div, div, DivAssign, div_assign);

impl From<i64> for Q {
    fn from(n: i64) -> Q {
        Q::int(n)
    }
}

impl From<BigInt> for Q {
    fn from(n: BigInt) -> Q {
        Q::from_integer(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_and_big_agree() {
        let big = Q::int(i64::MAX);
        let s = &big + &big;
        assert_eq!(s.numer(), BigInt::from(i64::MAX) * 2);
        assert_eq!(&s - &big, big);
        assert_eq!(
            &Q::from_i128(1, 3) + &Q::from_i128(1, 6),
            Q::from_i128(1, 2)
        );
        assert_eq!(
            Q::new(BigInt::from(6), BigInt::from(-4)),
            Q::from_i128(-3, 2)
        );
        assert!(Q::from_i128(-1, 2) < Q::zero());
        assert_eq!(Q::int(i64::MIN).numer(), BigInt::from(i64::MIN));
    }
}
