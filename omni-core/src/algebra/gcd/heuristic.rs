//! The heuristic GCD (GCDHEU, Char, Geddes and Gonnet 1989): evaluate one variable at a large
//! integer ξ, take the gcd of the images recursively (integers at the bottom), and read the
//! candidate back from its ξ-adic digits (symmetric remainders).
//!
//! Remainder sequences over ℚ[other variables] let the coefficients grow, so a gcd of degree 1
//! between two polynomials of degree 4 and 9 in four variables could take minutes; the images
//! here are integers of a few thousand bits instead. The candidate proves nothing by itself:
//! the caller accepts it only when it divides both operands and the cofactors are provably
//! coprime (see `gcd.rs`), and otherwise falls back to the remainder sequence.

use super::super::poly::{Monomial, Poly, Q};
use super::super::var::Var;
use num_bigint::BigInt;
use num_traits::{One, Signed, Zero};

/// The largest image, in bits, that an evaluation may produce; past it the heuristic gives
/// up (the integers would cost more than the remainder sequence).
const MAX_IMAGE_BITS: u64 = 1 << 16;

/// How many evaluation points are tried at each level.
const ATTEMPTS: usize = 6;

/// The total size, in bits, of all the images one heuristic gcd may form over its recursion
/// and retries: each level multiplies the bits of its images and retries up to [`ATTEMPTS`]
/// times, so in many variables (six or seven atoms and symbols) the heuristic alone could take
/// seconds where the modular gcd that follows it takes milliseconds.
const WORK_BITS: u64 = 1 << 23;

/// A candidate for gcd(f, g) of two polynomials with integer coefficients and nonnegative
/// exponents, or `None` when the heuristic fails or passes its work bound. Not verified at the
/// top level.
pub(super) fn candidate(f: &Poly, g: &Poly) -> Option<Poly> {
    let mut work = WORK_BITS;
    candidate_within(f, g, &mut work)
}

/// The bits of all coefficients of `p`, charged against `work`; `None` when it runs out.
fn charge(p: &Poly, work: &mut u64) -> Option<()> {
    let bits: u64 = p.terms().iter().map(|(_, c)| c.numer().bits()).sum();
    *work = work.checked_sub(bits)?;
    Some(())
}

fn candidate_within(f: &Poly, g: &Poly, work: &mut u64) -> Option<Poly> {
    if f.is_zero() || g.is_zero() {
        return None;
    }
    let vars: std::collections::BTreeSet<Var> = f.vars().union(&g.vars()).copied().collect();
    let Some(&x) = vars.iter().next() else {
        // Two integers.
        let (a, b) = (f.as_constant()?.numer(), g.as_constant()?.numer());
        return Some(Poly::constant(Q::from(super::super::rational::gcd_big(
            &a, &b,
        ))));
    };
    if !f.contains(x) || !g.contains(x) {
        // The gcd is free of x: fold over the coefficients in x of the operand holding it.
        let (with, without) = if f.contains(x) { (f, g) } else { (g, f) };
        let mut h = without.clone();
        for (_, c) in with.coefficients_in(x) {
            h = candidate_within(&h, &c, work)?;
            if h.is_constant() {
                break;
            }
        }
        return Some(h);
    }
    let norm = max_norm(f).min(max_norm(g));
    let mut xi: BigInt = norm * 2u32 + 29u32;
    for _ in 0..ATTEMPTS {
        let deg = f.degree(x)?.max(g.degree(x)?);
        if xi.bits().checked_mul(u64::try_from(deg).ok()?)? > MAX_IMAGE_BITS {
            return None;
        }
        let (ff, gg) = (evaluate(f, x, &xi), evaluate(g, x, &xi));
        charge(&ff, work)?;
        charge(&gg, work)?;
        if !ff.is_zero() && !gg.is_zero() {
            if let Some(h) = candidate_within(&ff, &gg, work) {
                let h = interpolate(&h, x, &xi).primitive_integer().1;
                // The exact divisions below cost about as much as the operands' images.
                charge(f, work)?;
                charge(g, work)?;
                if !h.is_zero()
                    && super::div_exact_free(f, &h).is_some()
                    && super::div_exact_free(g, &h).is_some()
                {
                    return Some(h);
                }
            }
        }
        // The next point, as GCDHEU chooses it: about ξ^(5/4), away from simple ratios.
        xi = &xi * 73794u32 * xi.sqrt().sqrt() / 27011u32;
    }
    None
}

/// The largest absolute value of a coefficient (integer coefficients).
fn max_norm(p: &Poly) -> BigInt {
    p.terms()
        .iter()
        .map(|(_, c)| c.numer().abs())
        .max()
        .unwrap_or_default()
}

/// p with x = ξ.
fn evaluate(p: &Poly, x: Var, xi: &BigInt) -> Poly {
    let mut powers: Vec<BigInt> = vec![BigInt::one()];
    let terms = p
        .terms()
        .iter()
        .map(|(m, c)| {
            let e = usize::try_from(m.exponent(x)).expect("nonnegative exponents");
            while powers.len() <= e {
                let next = powers.last().expect("nonempty") * xi;
                powers.push(next);
            }
            let rest = m.with_exponent(x, 0);
            (rest, c * &Q::from(powers[e].clone()))
        })
        .collect();
    Poly::from_terms(terms)
}

/// The polynomial in x whose value at ξ is `h`, coefficient by coefficient, from the digits of
/// each integer in base ξ with remainders in (−ξ/2, ξ/2].
fn interpolate(h: &Poly, x: Var, xi: &BigInt) -> Poly {
    let half: BigInt = xi / 2u32;
    let mut terms = Vec::new();
    for (m, c) in h.terms() {
        let mut n = c.numer();
        let mut e: i32 = 0;
        while !n.is_zero() {
            let mut r = &n % xi;
            if r.is_negative() {
                r += xi;
            }
            if r > half {
                r -= xi;
            }
            if !r.is_zero() {
                terms.push((m.mul(&Monomial::var(x, e)), Q::from(r.clone())));
            }
            n = (n - r) / xi;
            e = e.checked_add(1).expect("degree bounded by MAX_IMAGE_BITS");
        }
    }
    Poly::from_terms(terms)
}
