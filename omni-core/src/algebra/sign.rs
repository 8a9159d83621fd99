//! Sign determination from the declared sign assumptions: a sufficient test, never a guess.
//! A polynomial is provably positive when every term is a positive coefficient times a product
//! of factors that are nonnegative (even powers of real symbols and trigonometric atoms, any
//! power of positive symbols and of √n), and at least one term is strictly positive; or, failing
//! that, when it is a quadratic a·x² + b·x + c in some symbol x with a > 0 and 4ac − b² > 0
//! provably (completing the square, to a bounded depth): this proves quadratic forms of a
//! positive-definite matrix such as Δ²Λ⁻²A₁ + 2ΔΛ⁻¹κA₃ + A₃ positive.

use super::poly::{Monomial, Poly};
use super::ratfunc::RatFunc;
use super::var::{Role, Sign, Symbols};

#[derive(Clone, Copy, PartialEq, Eq)]
enum Factor {
    Positive,
    NonNegative,
    Unknown,
}

fn monomial_sign(m: &Monomial, symbols: &Symbols) -> Factor {
    let mut out = Factor::Positive;
    for &(v, e) in m.factors() {
        let f = match v.role() {
            Role::Sqrt => Factor::Positive,
            Role::Cos | Role::Sin => {
                if e % 2 == 0 {
                    Factor::NonNegative
                } else {
                    Factor::Unknown
                }
            }
            Role::Real | Role::NonZero => match symbols.get_var(v).sign {
                Sign::Positive => Factor::Positive,
                Sign::NonZero if e % 2 == 0 => Factor::Positive,
                Sign::Real if e % 2 == 0 => Factor::NonNegative,
                _ => Factor::Unknown,
            },
        };
        out = match (out, f) {
            (Factor::Unknown, _) | (_, Factor::Unknown) => Factor::Unknown,
            (Factor::NonNegative, _) | (_, Factor::NonNegative) => Factor::NonNegative,
            _ => Factor::Positive,
        };
    }
    out
}

/// `Some(true)` if `p > 0` everywhere, `Some(false)` if `p ≥ 0` (not provably strict),
/// `None` if no sign is proved.
fn poly_nonneg(p: &Poly, symbols: &Symbols) -> Option<bool> {
    if p.is_zero() {
        return Some(false);
    }
    let mut strict = false;
    for (m, c) in p.terms() {
        if !c.is_positive() {
            return None;
        }
        match monomial_sign(m, symbols) {
            Factor::Unknown => return None,
            Factor::Positive => strict = true,
            Factor::NonNegative => {}
        }
    }
    Some(strict)
}

/// How many nested square completions a proof may use.
const SQUARE_DEPTH: u32 = 3;
/// The largest polynomial a square completion is tried on (the test is a heuristic search).
const SQUARE_TERMS: usize = 200;

/// `p > 0` everywhere: termwise, or by completing the square in one symbol.
fn poly_positive(p: &Poly, symbols: &Symbols, depth: u32) -> bool {
    if poly_nonneg(p, symbols) == Some(true) {
        return true;
    }
    if depth == 0 || p.len() < 3 || p.len() > SQUARE_TERMS {
        return false;
    }
    for x in p.vars() {
        if x.role() == Role::Sqrt || p.degree(x) != Some(2) || p.min_degree(x) != Some(0) {
            continue;
        }
        let a = p.coefficient(x, 2);
        if !poly_positive(&a, symbols, depth - 1) {
            continue;
        }
        let b = p.coefficient(x, 1);
        if b.is_zero() {
            // a·x² + c with a > 0: positive when c > 0.
            if poly_positive(&p.coefficient(x, 0), symbols, depth - 1) {
                return true;
            }
            continue;
        }
        let c = p.coefficient(x, 0);
        // a(x + b/2a)² + (4ac − b²)/4a.
        let disc = &(&a * &c).scale(&super::poly::Q::int(4)) - &(&b * &b);
        if poly_positive(&disc, symbols, depth - 1) {
            return true;
        }
    }
    false
}

/// Whether `r > 0` follows from the sign assumptions.
pub fn provably_positive(r: &RatFunc, symbols: &Symbols) -> bool {
    let (n, d) = (r.numer(), r.denom());
    if poly_positive(n, symbols, SQUARE_DEPTH) && poly_positive(d, symbols, SQUARE_DEPTH) {
        return true;
    }
    poly_positive(&-n, symbols, SQUARE_DEPTH) && poly_positive(&-d, symbols, SQUARE_DEPTH)
}

/// Whether `r ≤ 0` follows from the sign assumptions.
pub fn provably_nonpositive(r: &RatFunc, symbols: &Symbols) -> bool {
    if r.is_zero() {
        return true;
    }
    let den_pos = poly_nonneg(r.denom(), symbols) == Some(true);
    let den_neg = poly_nonneg(&-r.denom(), symbols) == Some(true);
    (den_pos && poly_nonneg(&-r.numer(), symbols).is_some())
        || (den_neg && poly_nonneg(r.numer(), symbols).is_some())
}
