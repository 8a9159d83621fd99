//! Sign determination from the declared sign assumptions: a sufficient test, never a guess.
//! A polynomial is provably positive when every term is a positive coefficient times a product
//! of factors that are nonnegative (even powers of real symbols and trigonometric atoms, any
//! power of positive symbols and of √n), and at least one term is strictly positive.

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
        let f = match v.role {
            Role::Sqrt => Factor::Positive,
            Role::Cos | Role::Sin => {
                if e % 2 == 0 {
                    Factor::NonNegative
                } else {
                    Factor::Unknown
                }
            }
            Role::Real | Role::NonZero => match symbols.get(v.index).sign {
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

/// Whether `r > 0` follows from the sign assumptions.
pub fn provably_positive(r: &RatFunc, symbols: &Symbols) -> bool {
    let n = poly_nonneg(r.numer(), symbols);
    let d = poly_nonneg(r.denom(), symbols);
    if n == Some(true) && d == Some(true) {
        return true;
    }
    let nn = poly_nonneg(&-r.numer(), symbols);
    let nd = poly_nonneg(&-r.denom(), symbols);
    nn == Some(true) && nd == Some(true)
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
