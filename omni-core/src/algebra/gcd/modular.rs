//! Brown's dense modular gcd of multivariate polynomials over ℤ (W. S. Brown, "On Euclid's
//! algorithm and the computation of polynomial greatest common divisors", J. ACM 18 (1971);
//! Geddes, Czapor and Labahn, *Algorithms for Computer Algebra*, ch. 7, algorithms MGCD and
//! PGCD).
//!
//! The operands' images modulo word-size primes p < 2⁶² are reduced to univariate gcds by
//! evaluating all variables but the main one at points of ℤ_p, and the gcd is rebuilt by Newton
//! interpolation in each variable and by Chinese remaindering over the primes. Integer
//! coefficients never grow beyond those of the gcd (times the gcd of the leading
//! coefficients), where a remainder sequence over ℚ[other variables] lets them grow
//! exponentially.
//!
//! Unlucky primes and points are detected by degrees: the image of the gcd has at least the
//! leading monomial of the true gcd (for a prime or point where the leading coefficient of the
//! gcd survives), so an image with a larger leading monomial than another one is discarded, a
//! smaller one restarts the interpolation. In each variable the gcd (not the cofactors) is
//! interpolated, at as many points as a bound on its degree needs: the degree of the gcd of
//! univariate images at a point of the other variables (Geddes–Czapor–Labahn's PGCD with a
//! tighter degree bound), so that a small gcd of large operands costs the product of its own
//! degrees. Each image mod p is then proved by trial division: a common divisor whose leading
//! monomial is at least the gcd's is the gcd. When one operand divides the other, that is
//! tried first (one division, however many variables). The result over ℤ is accepted only
//! when it divides both operands exactly over ℚ, and then it is the gcd (it is a common
//! divisor whose leading monomial is at least that of the gcd).
//!
//! The path refuses (`None`, the caller falls back to the remainder sequence) when an operand
//! has a negative exponent or a degree above [`MAX_DEGREE`], when more than [`MAX_PRIMES`] primes or more than [`MAX_WORK`]
//! units of work (terms evaluated) would be needed — dense interpolation costs the product of
//! the degrees, so many variables of high degree are refused rather than left to run.

use super::super::poly::{Monomial, Poly, Q};
use super::super::var::Var;
use num_bigint::BigInt;
use num_traits::{ToPrimitive, Zero};
use std::cmp::Ordering;

/// The most primes one gcd may use: 256 primes of 61–62 bits bound the coefficients of the
/// gcd (scaled by the gcd of the leading coefficients) by about 15 000 bits.
pub const MAX_PRIMES: usize = 256;

/// The most work (terms evaluated or interpolated, summed over all levels) one gcd may do
/// before the modular path refuses.
pub const MAX_WORK: u64 = 200_000_000;

/// The work of one modular gcd: terms evaluated or interpolated (what [`MAX_WORK`] bounds), and,
/// for a charged gcd ([`gcd_charged`]), its arithmetic too.
struct Work {
    /// What is left of the budget.
    left: u64,
    /// Whether word operations are charged as well as terms.
    charged: bool,
}

impl Work {
    /// Charges `n` terms; `None` when the budget runs out.
    fn terms(&mut self, n: usize) -> Option<()> {
        self.left = self.left.checked_sub(u64::try_from(n).ok()?)?;
        Some(())
    }

    /// Charges `n` word operations (arithmetic mod p, words of big integers reduced or
    /// multiplied) when the gcd is charged; `None` when the budget runs out.
    fn ops(&mut self, n: usize) -> Option<()> {
        if self.charged {
            self.terms(n)?;
        }
        Some(())
    }
}

/// Word operations a univariate gcd and the two exact divisions by it cost, at most.
fn ugcd_ops(f: &[u64], g: &[u64]) -> usize {
    3usize
        .saturating_mul(f.len() + 1)
        .saturating_mul(g.len() + 1)
}

/// Dense size of a grouped polynomial: the univariate coefficients' lengths, summed.
fn dense_len(g: &Grouped) -> usize {
    g.iter().map(|(_, u)| u.len()).sum()
}

/// 64-bit words of the coefficients of an integer polynomial.
fn zlimbs(p: &Zpoly) -> usize {
    p.iter()
        .map(|(_, c)| usize::try_from(c.bits().div_ceil(64).max(1)).unwrap_or(usize::MAX))
        .fold(0, usize::saturating_add)
}

/// The largest degree in one variable the dense representation accepts (a univariate image
/// is a vector of that length).
pub const MAX_DEGREE: i32 = 1 << 16;

/// Primes are taken downwards from here: p < 2⁶², so a sum of two residues fits a `u64`.
const PRIME_START: u64 = 1 << 62;

// ---------------------------------------------------------------------------------------------
// ℤ_p

#[derive(Clone, Copy)]
struct Zp {
    p: u64,
}

impl Zp {
    fn add(self, a: u64, b: u64) -> u64 {
        // a, b < p < 2⁶²: the sum does not wrap.
        let s = a + b;
        if s >= self.p {
            s - self.p
        } else {
            s
        }
    }

    fn sub(self, a: u64, b: u64) -> u64 {
        if a >= b {
            a - b
        } else {
            a + (self.p - b)
        }
    }

    fn mul(self, a: u64, b: u64) -> u64 {
        mulmod(a, b, self.p)
    }

    /// The inverse of a nonzero residue (extended Euclid).
    fn inv(self, a: u64) -> Option<u64> {
        let (mut r0, mut r1) = (i128::from(self.p), i128::from(a % self.p));
        let (mut t0, mut t1) = (0i128, 1i128);
        while r1 != 0 {
            let q = r0 / r1;
            (r0, r1) = (r1, r0 - q * r1);
            (t0, t1) = (t1, t0 - q * t1);
        }
        if r0 != 1 {
            return None;
        }
        u64::try_from(t0.rem_euclid(i128::from(self.p))).ok()
    }

    fn of_big(self, n: &BigInt) -> u64 {
        if let Some(x) = n.to_i64() {
            return i128::from(x).rem_euclid(i128::from(self.p)) as u64;
        }
        let p = BigInt::from(self.p);
        let r = ((n % &p) + &p) % &p;
        r.to_u64().expect("a residue is below p")
    }
}

fn mulmod(a: u64, b: u64, p: u64) -> u64 {
    ((u128::from(a) * u128::from(b)) % u128::from(p)) as u64
}

fn powmod(mut a: u64, mut e: u64, p: u64) -> u64 {
    let mut r = 1 % p;
    while e > 0 {
        if e & 1 == 1 {
            r = mulmod(r, a, p);
        }
        a = mulmod(a, a, p);
        e >>= 1;
    }
    r
}

/// Deterministic Miller–Rabin for 64-bit integers (these seven bases are a proof below 2⁶⁴).
fn is_prime(n: u64) -> bool {
    if n < 2 {
        return false;
    }
    for small in [2u64, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37] {
        if n % small == 0 {
            return n == small;
        }
    }
    let (mut d, mut s) = (n - 1, 0u32);
    while d % 2 == 0 {
        d /= 2;
        s += 1;
    }
    'bases: for a in [2u64, 325, 9375, 28178, 450775, 9780504, 1795265022] {
        let a = a % n;
        if a == 0 {
            continue;
        }
        let mut x = powmod(a, d, n);
        if x == 1 || x == n - 1 {
            continue;
        }
        for _ in 1..s {
            x = mulmod(x, x, n);
            if x == n - 1 {
                continue 'bases;
            }
        }
        return false;
    }
    true
}

/// The largest prime below `n`.
fn prime_below(n: u64) -> Option<u64> {
    let mut m = n.checked_sub(1)?;
    while m >= 2 {
        if is_prime(m) {
            return Some(m);
        }
        m -= 1;
    }
    None
}

// ---------------------------------------------------------------------------------------------
// Dense univariate polynomials mod p: coefficients by ascending degree, no trailing zeros, the
// zero polynomial empty.

type Uni = Vec<u64>;

fn utrim(mut f: Uni) -> Uni {
    while f.last() == Some(&0) {
        f.pop();
    }
    f
}

fn ueval(z: Zp, f: &[u64], x: u64) -> u64 {
    f.iter().rev().fold(0, |acc, &c| z.add(z.mul(acc, x), c))
}

fn uscale(z: Zp, f: &[u64], c: u64) -> Uni {
    utrim(f.iter().map(|&x| z.mul(x, c)).collect())
}

fn umul(z: Zp, f: &[u64], g: &[u64]) -> Uni {
    if f.is_empty() || g.is_empty() {
        return Vec::new();
    }
    let mut out = vec![0; f.len() + g.len() - 1];
    for (i, &a) in f.iter().enumerate() {
        if a == 0 {
            continue;
        }
        for (j, &b) in g.iter().enumerate() {
            out[i + j] = z.add(out[i + j], z.mul(a, b));
        }
    }
    utrim(out)
}

fn uadd(z: Zp, f: &[u64], g: &[u64]) -> Uni {
    let mut out = vec![0; f.len().max(g.len())];
    for (i, o) in out.iter_mut().enumerate() {
        *o = z.add(*f.get(i).unwrap_or(&0), *g.get(i).unwrap_or(&0));
    }
    utrim(out)
}

/// (quotient, remainder) of f by a nonzero g.
fn udivrem(z: Zp, f: &[u64], g: &[u64]) -> (Uni, Uni) {
    let dg = g.len() - 1;
    let ig = z.inv(g[dg]).expect("a leading coefficient is nonzero");
    let mut r = f.to_vec();
    if r.len() <= dg {
        return (Vec::new(), r);
    }
    let mut q = vec![0; r.len() - dg];
    for top in (dg..r.len()).rev() {
        let c = z.mul(r[top], ig);
        if c == 0 {
            continue;
        }
        let shift = top - dg;
        q[shift] = c;
        for (i, &gc) in g.iter().enumerate() {
            r[shift + i] = z.sub(r[shift + i], z.mul(c, gc));
        }
    }
    r.truncate(dg);
    (utrim(q), utrim(r))
}

/// The exact quotient f / g, `None` when g does not divide f.
fn udiv_exact(z: Zp, f: &[u64], g: &[u64]) -> Option<Uni> {
    let (q, r) = udivrem(z, f, g);
    r.is_empty().then_some(q)
}

fn umonic(z: Zp, f: Uni) -> Uni {
    match f.last() {
        None => f,
        Some(&l) => uscale(z, &f, z.inv(l).expect("nonzero")),
    }
}

/// The monic gcd (zero for two zeros).
fn ugcd(z: Zp, f: &[u64], g: &[u64]) -> Uni {
    let (mut a, mut b) = (f.to_vec(), g.to_vec());
    while !b.is_empty() {
        let r = udivrem(z, &a, &b).1;
        a = b;
        b = r;
    }
    umonic(z, a)
}

fn udeg(f: &[u64]) -> usize {
    f.len().saturating_sub(1)
}

// ---------------------------------------------------------------------------------------------
// Sparse multivariate polynomials mod p in k variables: terms sorted by exponent vector in
// lexicographic order (variable 0 most significant), nonzero coefficients.

type Exps = Vec<u32>;
type Mp = Vec<(Exps, u64)>;

/// A polynomial in k variables viewed in the last one: (exponents of the first k − 1, the
/// coefficient as a univariate polynomial in variable k − 1), sorted by the exponents.
type Grouped = Vec<(Exps, Uni)>;

fn group(p: &Mp, k: usize) -> Grouped {
    let mut out: Grouped = Vec::new();
    for (e, c) in p {
        let (pre, last) = (&e[..k - 1], e[k - 1] as usize);
        if out.last().map(|g| g.0.as_slice() != pre).unwrap_or(true) {
            out.push((pre.to_vec(), Vec::new()));
        }
        let u = &mut out.last_mut().expect("pushed").1;
        if u.len() <= last {
            u.resize(last + 1, 0);
        }
        u[last] = *c;
    }
    out
}

fn ungroup(g: &Grouped) -> Mp {
    let mut out = Vec::new();
    for (pre, u) in g {
        for (i, &c) in u.iter().enumerate() {
            if c != 0 {
                let mut e = pre.clone();
                e.push(u32::try_from(i).expect("degrees are bounded by the operands'"));
                out.push((e, c));
            }
        }
    }
    out
}

/// The gcd of the coefficients in the first k − 1 variables (a monic univariate polynomial).
fn content(z: Zp, g: &Grouped) -> Uni {
    let mut c: Uni = Vec::new();
    for (_, u) in g {
        c = ugcd(z, &c, u);
        if c.len() == 1 {
            break;
        }
    }
    c
}

fn map_groups(g: &Grouped, f: impl Fn(&Uni) -> Option<Uni>) -> Option<Grouped> {
    let mut out = Vec::with_capacity(g.len());
    for (pre, u) in g {
        let v = f(u)?;
        if !v.is_empty() {
            out.push((pre.clone(), v));
        }
    }
    Some(out)
}

fn is_unit(p: &Mp) -> bool {
    p.len() == 1 && p[0].0.iter().all(|&e| e == 0)
}

fn mscale(z: Zp, p: &Mp, c: u64) -> Mp {
    p.iter()
        .map(|(e, x)| (e.clone(), z.mul(*x, c)))
        .filter(|t| t.1 != 0)
        .collect()
}

/// Newton's step: the interpolant `h` (degree < n in the last variable, `q` = ∏ (x − αᵢ))
/// updated to take the values `v` at `alpha` too.
fn newton(z: Zp, h: &Grouped, q: &[u64], alpha: u64, v: &Mp) -> Grouped {
    let iq = z.inv(ueval(z, q, alpha)).expect("the points are distinct");
    let step = |u: &[u64], target: u64| -> Uni {
        let delta = z.sub(target, ueval(z, u, alpha));
        if delta == 0 {
            return u.to_vec();
        }
        uadd(z, u, &uscale(z, q, z.mul(delta, iq)))
    };
    let mut out: Grouped = Vec::with_capacity(h.len().max(v.len()));
    let (mut i, mut j) = (0, 0);
    while i < h.len() || j < v.len() {
        let ord = match (h.get(i), v.get(j)) {
            (Some(a), Some(b)) => a.0.cmp(&b.0),
            (Some(_), None) => Ordering::Less,
            _ => Ordering::Greater,
        };
        let (pre, u) = match ord {
            Ordering::Less => {
                i += 1;
                (h[i - 1].0.clone(), step(&h[i - 1].1, 0))
            }
            Ordering::Greater => {
                j += 1;
                (v[j - 1].0.clone(), step(&[], v[j - 1].1))
            }
            Ordering::Equal => {
                i += 1;
                j += 1;
                (h[i - 1].0.clone(), step(&h[i - 1].1, v[j - 1].1))
            }
        };
        if !u.is_empty() {
            out.push((pre, u));
        }
    }
    out
}

fn max_degree(g: &Grouped) -> usize {
    g.iter().map(|(_, u)| udeg(u)).max().unwrap_or(0)
}

/// A deterministic sequence of distinct evaluation points in ℤ_p, away from small integers
/// (roots of structured leading coefficients such as 1 − x² are often small).
struct Points {
    next: u64,
    step: u64,
}

impl Points {
    fn new(z: Zp, level: usize) -> Self {
        // A step coprime to p (any nonzero residue is), so the first p points are distinct.
        let step = (0x9E37_79B9_7F4A_7C15u64 % z.p).max(1);
        Points {
            next: (12_345 + 1_000 * level as u64) % z.p,
            step,
        }
    }

    fn take(&mut self, z: Zp) -> u64 {
        let x = self.next;
        self.next = z.add(self.next, self.step);
        x
    }
}

/// gcd(a, b) of two nonzero polynomials in ℤ_p[x₀, …, x_{k−1}] with cofactors: (g, a/g, b/g),
/// g monic in the lexicographic order. `None` when the work budget is exhausted or the point
/// sequence runs out (p is far larger than any degree, so only for a budget).
fn pgcd(z: Zp, a: &Mp, b: &Mp, k: usize, work: &mut Work) -> Option<(Mp, Mp, Mp)> {
    work.terms(a.len() + b.len())?;
    if k == 1 {
        let dense = |p: &Mp| -> Uni {
            let top = p.last().map(|t| t.0[0] as usize).unwrap_or(0);
            let mut u = vec![0; top + 1];
            for (e, c) in p {
                u[e[0] as usize] = *c;
            }
            utrim(u)
        };
        let (ua, ub) = (dense(a), dense(b));
        work.ops(ugcd_ops(&ua, &ub))?;
        let g = ugcd(z, &ua, &ub);
        let ca = udiv_exact(z, &ua, &g)?;
        let cb = udiv_exact(z, &ub, &g)?;
        let sparse = |u: &Uni| -> Mp {
            u.iter()
                .enumerate()
                .filter(|t| *t.1 != 0)
                .map(|(i, &c)| (vec![u32::try_from(i).expect("bounded degree")], c))
                .collect()
        };
        return Some((sparse(&g), sparse(&ca), sparse(&cb)));
    }
    let (ga, gb) = (group(a, k), group(b, k));
    // The contents: a chain of univariate gcds and exact divisions over the groups.
    let width = (max_degree(&ga) + 1).max(max_degree(&gb) + 1);
    work.ops(
        3usize
            .saturating_mul(dense_len(&ga) + dense_len(&gb))
            .saturating_mul(width),
    )?;
    let (ca, cb) = (content(z, &ga), content(z, &gb));
    let cg = ugcd(z, &ca, &cb);
    let ga = map_groups(&ga, |u| udiv_exact(z, u, &ca))?;
    let gb = map_groups(&gb, |u| udiv_exact(z, u, &cb))?;
    // The cofactors of the contents, applied to the cofactors of the primitive parts at the end.
    let (ka, kb) = (udiv_exact(z, &ca, &cg)?, udiv_exact(z, &cb, &cg)?);
    let (lca, lcb) = (&ga.last()?.1, &gb.last()?.1);
    let gamma = ugcd(z, lca, lcb);
    // H = γ·G/lc(G), the gcd G of the primitive parts scaled to the leading coefficient γ, has
    // degree at most deg γ + e in the last variable: `need` points determine it.
    let (pa, pb) = (ungroup(&ga), ungroup(&gb));
    let (ia, ib) = images(z, &ga, &gb, k, work)?;
    // The gcd of the contents times the gcd of the primitive parts, with the cofactors.
    let whole = |g: &Mp, qa: &Mp, qb: &Mp| {
        let g = map_groups(&group(g, k), |u| Some(umul(z, u, &cg)))?;
        let cof = |q: &Mp, kx: &Uni| map_groups(&group(q, k), |u| Some(umul(z, u, kx)));
        finish(z, &g, &cof(qa, &ka)?, &cof(qb, &kb)?)
    };
    if let Some((g, qa, qb)) = one_divides_other(z, (&pa, &pb), (&ia, &ib), k, work)? {
        return whole(&g, &qa, &qb);
    }
    let need = degree_bound(z, (&ga, &gb), (&ia, &ib), work)? + udeg(&gamma) + 1;
    let mut points = Points::new(z, k);
    // (leading exponents of the images, the interpolant, ∏ (x − αᵢ) over its points).
    let mut state: Option<(Exps, Grouped, Uni)> = None;
    let mut tried: u64 = 0;
    loop {
        tried += 1;
        if tried > z.p {
            return None;
        }
        let alpha = points.take(z);
        if ueval(z, lca, alpha) == 0 || ueval(z, lcb, alpha) == 0 {
            continue;
        }
        let eval = |g: &Grouped| -> Mp {
            g.iter()
                .map(|(pre, u)| (pre.clone(), ueval(z, u, alpha)))
                .filter(|t| t.1 != 0)
                .collect()
        };
        let (aa, ba) = (eval(&ga), eval(&gb));
        work.terms(ga.len() + gb.len())?;
        work.ops(dense_len(&ga) + dense_len(&gb))?;
        let (h, _, _) = pgcd(z, &aa, &ba, k - 1, work)?;
        if is_unit(&h) {
            // The primitive parts are coprime: the gcd is the gcd of the contents.
            let cofactor = |g: &Grouped, kx: &Uni| map_groups(g, |u| Some(umul(z, u, kx)));
            let g: Grouped = vec![(vec![0; k - 1], cg.clone())];
            return finish(z, &g, &cofactor(&ga, &ka)?, &cofactor(&gb, &kb)?);
        }
        // The image of H: h is monic, so H(α) = γ(α)·h. An image with a larger leading
        // monomial than G's comes from an unlucky point; one with G's is G(α) times a unit.
        let h = mscale(z, &h, ueval(z, &gamma, alpha));
        let lm = h.last()?.0.clone();
        let restart = match &state {
            None => true,
            Some((best, ..)) => match lm.cmp(best) {
                Ordering::Less => true,
                Ordering::Greater => continue,
                Ordering::Equal => false,
            },
        };
        let (hh, q, stable) = if restart {
            let one: Uni = vec![1];
            let hh = newton(z, &Vec::new(), &one, alpha, &h);
            (hh, vec![z.sub(0, alpha), 1], false)
        } else {
            let (_, h0, q0) = state.as_ref().expect("not a restart");
            let hh = newton(z, h0, q0, alpha, &h);
            let stable = hh == *h0;
            (hh, umul(z, q0, &[z.sub(0, alpha), 1]), stable)
        };
        let n = udeg(&q);
        // Newton's step: an evaluation and a scaled q per group of the interpolant.
        work.ops(2usize.saturating_mul(hh.len()).saturating_mul(n + 1))?;
        // Past the bound the interpolant is H when the images were G's; the trial division
        // proves it (and again whenever another point leaves the interpolant unchanged).
        if n == need || (n > need && stable) {
            if let Some((g, qa, qb)) = divides_both(z, &hh, (&pa, &pb), work)? {
                return whole(&g, &qa, &qb);
            }
        }
        state = Some((lm, hh, q));
    }
}

/// The images of `ga` and `gb` (in k variables) at a point of the first k − 1 variables: two
/// univariate polynomials in the last one. `None` when the work runs out.
fn images(z: Zp, ga: &Grouped, gb: &Grouped, k: usize, work: &mut Work) -> Option<(Uni, Uni)> {
    let mut points = Points::new(z, k + 1024);
    let beta: Vec<u64> = (1..k).map(|_| points.take(z)).collect();
    let words = dense_len(ga) + dense_len(gb) + (ga.len() + gb.len()) * (k - 1) * 64;
    work.ops(words)?;
    let image = |g: &Grouped| -> Uni {
        let mut out: Uni = vec![0; max_degree(g) + 1];
        for (pre, u) in g {
            let w = pre
                .iter()
                .zip(&beta)
                .fold(1, |acc, (&e, &b)| z.mul(acc, powmod(b, u64::from(e), z.p)));
            for (o, &c) in out.iter_mut().zip(u) {
                *o = z.add(*o, z.mul(c, w));
            }
        }
        utrim(out)
    };
    Some((image(ga), image(gb)))
}

/// An upper bound on the degree in the last variable of the gcd of `ga` and `gb`, from their
/// images `ia`, `ib` at a point of the other variables: the smaller of their degrees, and the
/// degree of the gcd of the images where both keep their degree (the image of the gcd then
/// keeps its degree too, and divides both images). `None` when the work runs out.
fn degree_bound(
    z: Zp,
    (ga, gb): (&Grouped, &Grouped),
    (ia, ib): (&Uni, &Uni),
    work: &mut Work,
) -> Option<usize> {
    let (da, db) = (max_degree(ga), max_degree(gb));
    let mut bound = da.min(db);
    if !ia.is_empty() && !ib.is_empty() && udeg(ia) == da && udeg(ib) == db {
        work.ops(ugcd_ops(ia, ib))?;
        bound = bound.min(udeg(&ugcd(z, ia, ib)));
    }
    Some(bound)
}

/// When one of the primitive operands divides the other it is their gcd (a common divisor
/// with the leading monomial of an operand, the largest a gcd can have): `Some(Some((g, a/g,
/// b/g)))`, tried only when its image divides the other's (as it must); `Some(None)` when
/// neither divides, `None` when the work runs out.
fn one_divides_other(
    z: Zp,
    (pa, pb): (&Mp, &Mp),
    (ia, ib): (&Uni, &Uni),
    k: usize,
    work: &mut Work,
) -> Option<Option<(Mp, Mp, Mp)>> {
    let one: Mp = vec![(vec![0; k], 1)];
    let image_divides = |d: &Uni, a: &Uni| !d.is_empty() && udiv_exact(z, a, d).is_some();
    if pb.len() <= pa.len() && image_divides(ib, ia) {
        work.ops(ugcd_ops(ia, ib))?;
        if let Some(q) = mdiv_exact(z, pa, pb, work)? {
            return Some(Some((pb.clone(), q, one)));
        }
    }
    if pa.len() <= pb.len() && image_divides(ia, ib) {
        work.ops(ugcd_ops(ia, ib))?;
        if let Some(q) = mdiv_exact(z, pb, pa, work)? {
            return Some(Some((pa.clone(), one, q)));
        }
    }
    Some(None)
}

/// Whether the primitive part g of the interpolant `hh` divides both primitive operands:
/// `Some(Some((g, a/g, b/g)))` when it does, `Some(None)` when not, `None` when the work runs
/// out. A common divisor whose leading monomial in the first k − 1 variables is at least the
/// gcd's (as an interpolant of images is) is the gcd, up to a unit: the quotient has leading
/// monomial 1, so it is free of those variables, and it divides a primitive polynomial.
fn divides_both(
    z: Zp,
    hh: &Grouped,
    (pa, pb): (&Mp, &Mp),
    work: &mut Work,
) -> Option<Option<(Mp, Mp, Mp)>> {
    let ch = content(z, hh);
    let g = map_groups(hh, |u| udiv_exact(z, u, &ch))?;
    let gm = ungroup(&g);
    let Some(qa) = mdiv_exact(z, pa, &gm, work)? else {
        return Some(None);
    };
    let Some(qb) = mdiv_exact(z, pb, &gm, work)? else {
        return Some(None);
    };
    Some(Some((gm, qa, qb)))
}

/// The exact quotient a / d of two polynomials mod p in the lexicographic order:
/// `Some(Some(q))` when d divides a, `Some(None)` when it does not, `None` when the work runs
/// out (each term of the quotient charges d's terms).
///
/// When d divides a, every term of a partial product (a prefix of the quotient) · d has at most
/// a's degree in each variable (degrees add in an exact product), so a remainder term past
/// them proves that d does not divide a: the division stops there, and exponents stay within
/// a's (an inexact division's remainder could otherwise grow its trailing exponents without a
/// bound, such as x₀ᴺ by x₀ − x₁ᴹ).
fn mdiv_exact(z: Zp, a: &Mp, d: &Mp, work: &mut Work) -> Option<Option<Mp>> {
    use std::collections::btree_map::Entry;
    let (de, dc) = d.last()?;
    let inv = z.inv(*dc)?;
    let mut top: Exps = vec![0; de.len()];
    for (e, _) in a {
        for (t, &x) in top.iter_mut().zip(e) {
            *t = (*t).max(x);
        }
    }
    let mut r: std::collections::BTreeMap<Exps, u64> = a.iter().cloned().collect();
    let mut q: Mp = Vec::new();
    while let Some((e, &c)) = r.last_key_value() {
        let Some(qe) = e
            .iter()
            .zip(de)
            .map(|(&x, &y)| x.checked_sub(y))
            .collect::<Option<Exps>>()
        else {
            return Some(None);
        };
        let qc = z.mul(c, inv);
        work.terms(d.len())?;
        work.ops(d.len().saturating_mul(8))?;
        for (te, tc) in d {
            let key: Exps = te.iter().zip(&qe).map(|(&x, &y)| x + y).collect();
            if key.iter().zip(&top).any(|(x, t)| x > t) {
                return Some(None);
            }
            let s = z.mul(qc, *tc);
            match r.entry(key) {
                Entry::Occupied(mut o) => {
                    let v = z.sub(*o.get(), s);
                    if v == 0 {
                        o.remove();
                    } else {
                        *o.get_mut() = v;
                    }
                }
                Entry::Vacant(v) => {
                    v.insert(z.sub(0, s));
                }
            }
        }
        q.push((qe, qc));
    }
    q.reverse();
    Some(Some(q))
}

/// The gcd made monic (leading coefficient 1 in the lexicographic order), the cofactors scaled
/// to match.
fn finish(z: Zp, g: &Grouped, a: &Grouped, b: &Grouped) -> Option<(Mp, Mp, Mp)> {
    let (g, a, b) = (ungroup(g), ungroup(a), ungroup(b));
    let lc = g.last()?.1;
    let il = z.inv(lc)?;
    Some((mscale(z, &g, il), mscale(z, &a, lc), mscale(z, &b, lc)))
}

// ---------------------------------------------------------------------------------------------
// Over ℤ

/// An integer polynomial: terms sorted by exponent vector (lexicographic).
type Zpoly = Vec<(Exps, BigInt)>;

/// gcd(a, b) of two nonzero polynomials with nonnegative exponents, normalized to coprime
/// integer coefficients and a positive leading coefficient, or `None` when the modular path
/// refuses (see the module's documentation). Accepted only when it divides both operands.
pub(super) fn gcd(a: &Poly, b: &Poly) -> Option<Poly> {
    let mut work = Work {
        left: MAX_WORK,
        charged: false,
    };
    gcd_with_primes_below(a, b, PRIME_START, &mut work)
}

/// [`gcd`] charged with its arithmetic, not only its terms: every operation mod p, every word
/// of the operands' coefficients reduced mod a prime, every word of the candidate's exact
/// divisions, taken from `budget` (in place of [`MAX_WORK`]); `None` when it runs out, with
/// `budget` then at zero. What a bounded normal form uses: the terms alone do not see
/// univariate gcds of high degree or coefficients of thousands of bits.
pub(super) fn gcd_charged(a: &Poly, b: &Poly, budget: &std::cell::Cell<u64>) -> Option<Poly> {
    let mut work = Work {
        left: budget.get(),
        charged: true,
    };
    let r = gcd_with_primes_below(a, b, PRIME_START, &mut work);
    budget.set(if r.is_some() { work.left } else { 0 });
    r
}

/// [`gcd`] with the primes taken downwards from `start` (small ones in tests, to meet unlucky
/// primes).
fn gcd_with_primes_below(a: &Poly, b: &Poly, start: u64, work: &mut Work) -> Option<Poly> {
    if a.is_zero() || b.is_zero() {
        return None;
    }
    let vars = variable_order(a, b)?;
    if vars.is_empty() {
        return Some(Poly::one());
    }
    let (fa, fb) = (a.primitive_integer().1, b.primitive_integer().1);
    let (za, zb) = (to_z(&fa, &vars)?, to_z(&fb, &vars)?);
    let k = vars.len();
    let (lca, lcb) = (&za.last()?.1, &zb.last()?.1);
    let gamma = super::super::rational::gcd_big(lca, lcb);
    let words = zlimbs(&za).saturating_add(zlimbs(&zb));
    let mut prime = start.min(PRIME_START);
    // (leading exponents, the combined image in symmetric residues, the modulus).
    let mut acc: Option<(Exps, Zpoly, BigInt)> = None;
    for _ in 0..MAX_PRIMES {
        prime = prime_below(prime)?;
        let z = Zp { p: prime };
        if z.of_big(lca) == 0 || z.of_big(lcb) == 0 {
            continue;
        }
        work.ops(words)?;
        let (g, _, _) = pgcd(z, &reduce(z, &za), &reduce(z, &zb), k, work)?;
        if is_unit(&g) {
            // The image of the gcd has at least its degree (p divides neither leading
            // coefficient), so the gcd is a constant.
            return Some(Poly::one());
        }
        let g = mscale(z, &g, z.of_big(&gamma));
        let lm = g.last()?.0.clone();
        match &mut acc {
            Some((best, _, _)) if lm > *best => continue, // an unlucky prime
            Some((best, h, m)) if lm == *best => {
                let mw = usize::try_from(m.bits().div_ceil(64)).unwrap_or(usize::MAX);
                work.ops(h.len().max(g.len()).saturating_mul(mw.saturating_add(1)))?;
                if combine(z, h, m, &g) {
                    // The exact divisions of the operands by the candidate.
                    work.ops(words.saturating_mul(zlimbs(h)))?;
                    // Stable over one more prime: try the candidate.
                    if let Some(c) = accept(h, &vars, &fa, &fb) {
                        return Some(c);
                    }
                }
            }
            _ => {
                let h = g
                    .iter()
                    .map(|(e, c)| (e.clone(), symmetric(*c, z.p)))
                    .collect();
                acc = Some((lm, h, BigInt::from(z.p)));
            }
        }
    }
    None
}

/// The image mod p of an integer polynomial.
fn reduce(z: Zp, p: &Zpoly) -> Mp {
    p.iter()
        .map(|(e, c)| (e.clone(), z.of_big(c)))
        .filter(|t| t.1 != 0)
        .collect()
}

/// The residue in (−p/2, p/2].
fn symmetric(c: u64, p: u64) -> BigInt {
    if c > p / 2 {
        -BigInt::from(p - c)
    } else {
        BigInt::from(c)
    }
}

/// Chinese remaindering of `h` (symmetric residues mod m) with `g` (mod p), in place; `true`
/// when `h` already agreed with `g` mod p (the combination left it unchanged).
fn combine(z: Zp, h: &mut Zpoly, m: &mut BigInt, g: &Mp) -> bool {
    let im = z.inv(z.of_big(m)).expect("distinct primes are coprime");
    let mut out: Zpoly = Vec::with_capacity(h.len().max(g.len()));
    let mut stable = true;
    let new_m = &*m * z.p;
    let half = &new_m / 2u32;
    let mut put = |e: &Exps, old: BigInt, r: u64| {
        let delta = z.mul(z.sub(r, z.of_big(&old)), im);
        if delta == 0 {
            if !old.is_zero() {
                out.push((e.clone(), old));
            }
            return;
        }
        stable = false;
        let mut v = old + &*m * delta;
        // v = old + m·δ lies in (−m/2, m·p): one subtraction brings it to (−m·p/2, m·p/2].
        if v > half {
            v -= &new_m;
        }
        if !v.is_zero() {
            out.push((e.clone(), v));
        }
    };
    let old = std::mem::take(h);
    let (mut i, mut j) = (0, 0);
    while i < old.len() || j < g.len() {
        let ord = match (old.get(i), g.get(j)) {
            (Some(a), Some(b)) => a.0.cmp(&b.0),
            (Some(_), None) => Ordering::Less,
            _ => Ordering::Greater,
        };
        match ord {
            Ordering::Less => {
                put(&old[i].0, old[i].1.clone(), 0);
                i += 1;
            }
            Ordering::Greater => {
                put(&g[j].0, BigInt::zero(), g[j].1);
                j += 1;
            }
            Ordering::Equal => {
                put(&old[i].0, old[i].1.clone(), g[j].1);
                i += 1;
                j += 1;
            }
        }
    }
    *h = out;
    *m = new_m;
    stable
}

/// The primitive part of the candidate when it divides both operands over ℚ.
fn accept(h: &Zpoly, vars: &[Var], a: &Poly, b: &Poly) -> Option<Poly> {
    let terms = h
        .iter()
        .map(|(e, c)| {
            let f = vars
                .iter()
                .zip(e)
                .filter(|t| *t.1 != 0)
                .map(|(&v, &x)| Some((v, i32::try_from(x).ok()?)))
                .collect::<Option<Vec<_>>>()?;
            Some((Monomial::from_factors(f), Q::from(c.clone())))
        })
        .collect::<Option<Vec<_>>>()?;
    let c = Poly::from_terms(terms).primitive_integer().1;
    (super::div_exact_free(a, &c).is_some() && super::div_exact_free(b, &c).is_some()).then_some(c)
}

/// The variables of both operands, the main one (Euclid's, left by the evaluations) first: the
/// one of the highest degree, as the univariate gcds are the cheap part. `None` when an
/// exponent is negative.
fn variable_order(a: &Poly, b: &Poly) -> Option<Vec<Var>> {
    let all: std::collections::BTreeSet<Var> = a.vars().union(&b.vars()).copied().collect();
    let mut vars: Vec<(i32, Var)> = Vec::with_capacity(all.len());
    for v in all {
        for p in [a, b] {
            if p.min_degree(v).unwrap_or(0) < 0 {
                return None;
            }
        }
        let d = a.degree(v).unwrap_or(0).max(b.degree(v).unwrap_or(0));
        if d > MAX_DEGREE {
            return None;
        }
        vars.push((d, v));
    }
    // Highest degree first, ties by the variable: a deterministic order.
    vars.sort_by(|x, y| y.0.cmp(&x.0).then(x.1.cmp(&y.1)));
    Some(vars.into_iter().map(|t| t.1).collect())
}

fn to_z(p: &Poly, vars: &[Var]) -> Option<Zpoly> {
    let mut out: Zpoly = Vec::with_capacity(p.len());
    for (m, c) in p.terms() {
        let mut e = vec![0u32; vars.len()];
        for &(v, x) in m.factors() {
            let i = vars.iter().position(|w| *w == v)?;
            e[i] = u32::try_from(x).ok()?;
        }
        if !c.is_integer() {
            return None;
        }
        out.push((e, c.numer()));
    }
    out.sort_by(|x, y| x.0.cmp(&y.0));
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primes_and_inverses() {
        let p = prime_below(PRIME_START).unwrap();
        assert!(p < PRIME_START && is_prime(p));
        assert!(!is_prime(p - 2) || prime_below(p).unwrap() == p - 2);
        let z = Zp { p };
        for a in [1u64, 2, 3, p - 1, 123_456_789_012_345] {
            assert_eq!(z.mul(a, z.inv(a).unwrap()), 1);
        }
        assert!(z.inv(0).is_none());
        // Carmichael numbers and a square of a prime are composite.
        assert!(!is_prime(561) && !is_prime(3_215_031_751) && !is_prime(4_294_967_311u64 * 3));
        assert!(is_prime(4_294_967_311));
    }

    fn terms_only() -> Work {
        Work {
            left: MAX_WORK,
            charged: false,
        }
    }

    fn v(i: u32) -> Poly {
        Poly::var(Var::from_parts(i, super::super::super::var::Role::Real))
    }

    /// The image mod p of a polynomial in the variables 0 and 1.
    fn image(z: Zp, p: &Poly) -> Mp {
        let vars = [v(0), v(1)].map(|p| *p.vars().iter().next().unwrap());
        reduce(z, &to_z(p, &vars).unwrap())
    }

    fn normalized(p: &Poly) -> Poly {
        p.primitive_integer().1
    }

    /// Over ℤ_5 every point is met: the evaluations at y = 0 (gcd(x, x) = x for x + y and
    /// x − y) and other unlucky points must be detected by degrees.
    #[test]
    fn unlucky_points_mod_a_small_prime() {
        let z = Zp { p: 5 };
        // a = (x + y)(x + 2y + 1), b = (x + y)(x + 3y), in ℤ_5[x, y] (x = variable 0).
        let (a, b) = (
            &(&v(0) + &v(1)) * &(&(&v(0) + &(&Poly::int(2) * &v(1))) + &Poly::int(1)),
            &(&v(0) + &v(1)) * &(&v(0) + &(&Poly::int(3) * &v(1))),
        );
        let reduce = |p: &Poly| image(z, p);
        let mut work = Work {
            left: MAX_WORK,
            charged: true,
        };
        let (g, ca, cb) = pgcd(z, &reduce(&a), &reduce(&b), 2, &mut work).unwrap();
        assert_eq!(g, reduce(&(&v(0) + &v(1))));
        assert_eq!(
            ca,
            reduce(&(&(&v(0) + &(&Poly::int(2) * &v(1))) + &Poly::int(1)))
        );
        assert_eq!(cb, reduce(&(&v(0) + &(&Poly::int(3) * &v(1)))));
        // Coprime operands whose images at y = 0 share x.
        let (a, b) = (&v(0) + &v(1), &v(0) - &v(1));
        let (g, _, _) = pgcd(z, &reduce(&a), &reduce(&b), 2, &mut work).unwrap();
        assert_eq!(g, vec![(vec![0, 0], 1)]);
    }

    /// Primes taken from 8 down: 7 is unlucky for g·(x + 7) and g·x (both are g·x mod 7), so
    /// its image has the larger degree and the next primes replace it.
    #[test]
    fn unlucky_primes_are_discarded() {
        let g = &(&v(0) + &(&Poly::int(3) * &v(1))) + &Poly::int(2);
        let (a, b) = (&g * &(&v(0) + &Poly::int(7)), &g * &v(0));
        assert_eq!(
            gcd_with_primes_below(&a, &b, 8, &mut terms_only()),
            Some(normalized(&g))
        );
        // A gcd with coefficients far beyond one prime: several primes and the CRT.
        let big = BigInt::from(3u32).pow(200u32);
        let g =
            &(&v(0).scale(&Q::from(big.clone())) + &v(1)) - &Poly::constant(Q::from(big + 1u32));
        let (a, b) = (&g * &(&v(0) + &v(1)), &g * &(&v(0) - &v(1)));
        assert_eq!(gcd(&a, &b), Some(normalized(&g)));
        // Out of primes: a refusal, not a wrong answer.
        assert_eq!(gcd_with_primes_below(&a, &b, 30, &mut terms_only()), None);
    }

    /// Exact division mod p, and a refusal of a non-divisor at the dividend's degrees: x^N by
    /// x − y^M would grow the remainder's exponent of y by M at each of N steps.
    #[test]
    fn trial_division_mod_p() {
        let z = Zp { p: 101 };
        let reduce = |p: &Poly| image(z, p);
        let mut work = terms_only();
        let (d, q) = (
            &v(0) + &v(1),
            &(&v(0) - &(&Poly::int(2) * &v(1))) + &Poly::int(3),
        );
        let a = &d * &q;
        assert_eq!(
            mdiv_exact(z, &reduce(&a), &reduce(&d), &mut work),
            Some(Some(reduce(&q)))
        );
        assert_eq!(
            mdiv_exact(z, &reduce(&(&a + &Poly::int(1))), &reduce(&d), &mut work),
            Some(None)
        );
        let (a, d) = (v(0).pow(40_000), &v(0) - &v(1).pow(40_000));
        let before = work.left;
        assert_eq!(
            mdiv_exact(z, &reduce(&a), &reduce(&d), &mut work),
            Some(None)
        );
        assert!(before - work.left < 100, "{}", before - work.left);
    }

    #[test]
    fn univariate_gcd_mod_p() {
        let z = Zp { p: 101 };
        // (x + 1)(x + 2) and (x + 1)(x + 3).
        let g = ugcd(z, &[2, 3, 1], &[3, 4, 1]);
        assert_eq!(g, vec![1, 1]);
        assert_eq!(udiv_exact(z, &[2, 3, 1], &g), Some(vec![2, 1]));
        assert_eq!(udiv_exact(z, &[2, 3, 2], &g), None);
    }
}
