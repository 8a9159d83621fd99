//! Limits as a symbol tends to +∞, of one expression and of a list of conditions `c > 0`.

use super::implication::{without_implied, without_positive_factors};
use crate::algebra::{RatFunc, Symbols, Var};

/// The limit of a rational function as a symbol tends to +∞.
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum Limit {
    /// A finite limit (free of the symbol).
    Finite(RatFunc),
    /// +∞.
    PlusInfinity,
    /// −∞.
    MinusInfinity,
    /// ±∞ with the sign of this expression, which the declared signs do not decide.
    Infinite {
        /// The leading ratio whose sign is the sign of the limit.
        sign_of: RatFunc,
    },
}

/// The degrees in x of r's numerator and denominator and the ratio of their leading
/// coefficients: r ~ lead·x^(dn − dd) as x → ∞.
fn leading_ratio(r: &RatFunc, x: Var) -> (i32, i32, RatFunc) {
    let (n, d) = (r.numer(), r.denom());
    let dn = n.degree(x).unwrap_or(0);
    let dd = d.degree(x).unwrap_or(0);
    let lead = &RatFunc::from(n.coefficient(x, dn)) / &RatFunc::from(d.coefficient(x, dd));
    (dn, dd, lead)
}

/// lim_{x→+∞} r: by the degrees in x of numerator and denominator and the ratio of their
/// leading coefficients (a symbol with negative powers is read as a Laurent polynomial).
pub fn limit_at_infinity(r: &RatFunc, x: Var, symbols: &Symbols) -> Limit {
    use crate::algebra::sign::provably_positive;
    if r.is_zero() {
        return Limit::Finite(RatFunc::zero());
    }
    let (dn, dd, lead) = leading_ratio(r, x);
    if dn < dd {
        Limit::Finite(RatFunc::zero())
    } else if dn == dd {
        Limit::Finite(lead)
    } else if provably_positive(&lead, symbols) {
        Limit::PlusInfinity
    } else if provably_positive(&-&lead, symbols) {
        Limit::MinusInfinity
    } else {
        Limit::Infinite { sign_of: lead }
    }
}

/// The conditions `c > 0` as x → +∞: each holds for all large x exactly when the ratio of the
/// leading coefficients in x is positive, so that ratio replaces it (positive factors removed,
/// provably true ones and those implied by the others left out). A condition free of x stays.
pub fn conditions_at_infinity(conditions: &[RatFunc], x: Var, symbols: &Symbols) -> Vec<RatFunc> {
    use crate::algebra::sign::provably_positive;
    let mut out: Vec<RatFunc> = Vec::new();
    for c in conditions {
        let (_, _, lead) = leading_ratio(c, x);
        let s = without_positive_factors(&lead, symbols);
        if provably_positive(&s, symbols) || out.contains(&s) {
            continue;
        }
        out.push(s);
    }
    without_implied(out, symbols)
}
