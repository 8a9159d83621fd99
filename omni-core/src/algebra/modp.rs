//! Evaluation modulo the prime p = 2⁶¹ − 1: a fast exact certificate for lower bounds.
//!
//! A rank computed from values mod p at any point is a lower bound of the generic rank over ℚ
//! (a minor that is nonzero mod p is a nonzero rational function), and a nonzero value proves a
//! nonzero expression. Trigonometric atoms take a point of the circle c² + s² = 1 mod p, so the
//! normal-form relations hold at the point.

use super::poly::{Poly, Q};
use super::ratfunc::RatFunc;
use super::var::{Role, Var};
use num_bigint::BigInt;
use num_traits::ToPrimitive;

/// The modulus, 2⁶¹ − 1.
pub const P: u64 = (1 << 61) - 1;

fn mul(a: u64, b: u64) -> u64 {
    // p = 2⁶¹ − 1 is a Mersenne prime: 2⁶¹ ≡ 1, so x = hi·2⁶¹ + lo ≡ hi + lo (two folds and
    // one subtraction instead of a 128-bit division, the hot spot of the coprimality proofs).
    let x = a as u128 * b as u128;
    let fold = |x: u128| (x & P as u128) + (x >> 61);
    let r = fold(fold(x)) as u64;
    if r >= P {
        r - P
    } else {
        r
    }
}

fn add(a: u64, b: u64) -> u64 {
    (a + b) % P
}

fn pow(mut a: u64, mut e: u64) -> u64 {
    let mut r = 1;
    while e > 0 {
        if e & 1 == 1 {
            r = mul(r, a);
        }
        a = mul(a, a);
        e >>= 1;
    }
    r
}

/// The inverse mod p (`None` for 0).
pub fn inv(a: u64) -> Option<u64> {
    if a % P == 0 {
        None
    } else {
        Some(pow(a, P - 2))
    }
}

fn residue(n: &BigInt) -> u64 {
    let p = BigInt::from(P);
    let r = ((n % &p) + &p) % &p;
    r.to_u64().unwrap_or(0)
}

fn small_residue(n: &BigInt) -> u64 {
    match n.to_i64() {
        Some(x) if x >= 0 => x as u64 % P,
        Some(x) => (P - (x.unsigned_abs() % P)) % P,
        None => residue(n),
    }
}

/// A rational mod p (`None` when p divides the denominator).
pub fn rational(c: &Q) -> Option<u64> {
    let d = small_residue(&c.denom());
    let n = small_residue(&c.numer());
    if d == 1 {
        return Some(n);
    }
    Some(mul(n, inv(d)?))
}

/// A sample point: a value mod p for every variable, derived from the index and a salt.
/// (cos q, sin q) = ((1 − t²)/(1 + t²), 2t/(1 + t²)) for the same t, so c² + s² = 1.
/// `None` for √n (no value is chosen for algebraic constants).
pub fn sample(v: Var, salt: u64) -> Option<u64> {
    let h = |x: u64| {
        let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) % P
    };
    let t = h((u64::from(v.raw())) << 8 ^ salt.wrapping_mul(0x1000_0001)) | 1;
    match v.role() {
        Role::Real | Role::NonZero => Some(t),
        Role::Cos | Role::Sin => {
            let t2 = mul(t, t);
            let d = inv(add(1, t2))?;
            if v.role() == Role::Cos {
                Some(mul(add(1, P - t2), d))
            } else {
                Some(mul(mul(2, t), d))
            }
        }
        Role::Sqrt => None,
    }
}

/// The value of a polynomial mod p (`None` when a coefficient or a negative power has no value).
pub fn eval_poly(p: &Poly, at: &dyn Fn(Var) -> Option<u64>) -> Option<u64> {
    let mut acc = 0;
    for (m, c) in p.terms() {
        let mut x = rational(c)?;
        for &(v, e) in m.factors() {
            let val = at(v)?;
            let val = if e < 0 { inv(val)? } else { val };
            x = mul(x, pow(val, e.unsigned_abs() as u64));
        }
        acc = add(acc, x);
    }
    Some(acc)
}

/// The image mod p of `p` as a univariate polynomial in `x` (coefficients by ascending degree),
/// the other variables at `at`; `x` must occur with nonnegative exponents only. `None` when a
/// coefficient or another variable has no value.
pub fn univariate_image(p: &Poly, x: Var, at: &dyn Fn(Var) -> Option<u64>) -> Option<Vec<u64>> {
    let mut out: Vec<u64> = Vec::new();
    for (m, c) in p.terms() {
        let mut y = rational(c)?;
        let mut degree = 0usize;
        for &(v, e) in m.factors() {
            if v == x {
                degree = usize::try_from(e).ok()?;
                continue;
            }
            let val = at(v)?;
            let val = if e < 0 { inv(val)? } else { val };
            y = mul(y, pow(val, e.unsigned_abs() as u64));
        }
        if out.len() <= degree {
            out.resize(degree + 1, 0);
        }
        out[degree] = add(out[degree], y);
    }
    Some(out)
}

/// The value of a rational function mod p (`None` at a pole mod p).
pub fn eval(r: &RatFunc, at: &dyn Fn(Var) -> Option<u64>) -> Option<u64> {
    let n = eval_poly(r.numer(), at)?;
    let d = eval_poly(r.denom(), at)?;
    Some(mul(n, inv(d)?))
}

/// The rank of a matrix of residues.
pub fn rank(mut m: Vec<Vec<u64>>) -> usize {
    let rows = m.len();
    let cols = m.first().map(|r| r.len()).unwrap_or(0);
    let mut r = 0;
    for c in 0..cols {
        let Some(p) = (r..rows).find(|&i| m[i][c] != 0) else {
            continue;
        };
        m.swap(p, r);
        let ip = inv(m[r][c]).expect("nonzero pivot");
        for i in r + 1..rows {
            if m[i][c] == 0 {
                continue;
            }
            let f = mul(m[i][c], ip);
            for j in c..cols {
                let sub = mul(f, m[r][j]);
                m[i][j] = add(m[i][j], P - sub);
            }
        }
        r += 1;
        if r == rows {
            break;
        }
    }
    r
}

/// The degree of the gcd of two univariate polynomials mod p (coefficients by ascending degree).
pub fn univariate_gcd_degree(mut a: Vec<u64>, mut b: Vec<u64>) -> usize {
    let trim = |v: &mut Vec<u64>| {
        while v.len() > 1 && v.last() == Some(&0) {
            v.pop();
        }
    };
    trim(&mut a);
    trim(&mut b);
    loop {
        if b.len() == 1 && b[0] == 0 {
            return a.len() - 1;
        }
        if a.len() < b.len() {
            std::mem::swap(&mut a, &mut b);
            continue;
        }
        // a ← a mod b
        let ib = inv(*b.last().expect("nonempty")).expect("nonzero leading coefficient");
        while a.len() >= b.len() && !(a.len() == 1 && a[0] == 0) {
            let shift = a.len() - b.len();
            let f = mul(*a.last().expect("nonempty"), ib);
            for (i, &bc) in b.iter().enumerate() {
                let sub = mul(f, bc);
                a[i + shift] = add(a[i + shift], P - sub);
            }
            a.pop();
            if a.is_empty() {
                a.push(0);
            }
            trim(&mut a);
        }
        std::mem::swap(&mut a, &mut b);
    }
}

/// Residues of a matrix of rational functions at a sample point; `None` at a pole or when an
/// algebraic constant occurs.
pub fn residues(rows: &[Vec<RatFunc>], salt: u64) -> Option<Vec<Vec<u64>>> {
    let mut vars = std::collections::BTreeSet::new();
    for e in rows.iter().flatten() {
        vars.extend(e.vars());
    }
    let values: Vec<(Var, Option<u64>)> = vars.into_iter().map(|v| (v, sample(v, salt))).collect();
    let at = |v: Var| {
        values
            .binary_search_by_key(&v, |x| x.0)
            .ok()
            .and_then(|i| values[i].1)
    };
    let mut m = Vec::with_capacity(rows.len());
    for r in rows {
        let mut out = Vec::with_capacity(r.len());
        for e in r {
            out.push(if e.is_zero() { 0 } else { eval(e, &at)? });
        }
        m.push(out);
    }
    Some(m)
}

/// A lower bound of the generic rank of rows of rational functions, from values mod p at a
/// sample point; `None` when the point cannot be taken (a pole, an algebraic constant).
pub fn rank_lower_bound(rows: &[Vec<RatFunc>], salt: u64) -> Option<usize> {
    residues(rows, salt).map(rank)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mersenne_reduction_is_the_remainder() {
        let edge = [
            0,
            1,
            2,
            P - 1,
            P - 2,
            1 << 60,
            (1 << 61) - 3,
            0x0123_4567_89AB_CDEF,
        ];
        for &a in &edge {
            for &b in &edge {
                assert_eq!(mul(a, b) as u128, (a as u128 * b as u128) % P as u128);
            }
        }
        let mut z = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..10_000 {
            z = z
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let (a, b) = (z % P, z.rotate_left(17) % P);
            assert_eq!(mul(a, b) as u128, (a as u128 * b as u128) % P as u128);
        }
    }

    #[test]
    fn circle_points_satisfy_the_relation() {
        let c = sample(Var::from_parts(3, Role::Cos), 7).unwrap();
        let s = sample(Var::from_parts(3, Role::Sin), 7).unwrap();
        assert_eq!(add(mul(c, c), mul(s, s)), 1);
    }
}
