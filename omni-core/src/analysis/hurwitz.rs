//! The Hurwitz determinants of a polynomial and the Liénard–Chipart conditions for its roots
//! to lie in the open left half-plane.

use super::implication::without_positive_factors;
use crate::algebra::{Matrix, Poly, RatFunc, Symbols, Var};

/// The Hurwitz determinants Δ₁ … Δₙ of p(μ) = c₀μⁿ + c₁μⁿ⁻¹ + … + cₙ: the leading principal
/// minors of H_ij = c_{2j−i} (1-based, c_k = 0 outside 0..=n).
pub fn hurwitz_determinants(p: &Poly, mu: Var) -> Vec<RatFunc> {
    let n = p.degree(mu).unwrap_or(0).max(0) as usize;
    if n == 0 {
        return Vec::new();
    }
    let c = |k: i64| -> RatFunc {
        if k < 0 || k > n as i64 {
            RatFunc::zero()
        } else {
            RatFunc::from(p.coefficient(mu, (n as i64 - k) as i32))
        }
    };
    let h = Matrix::from_fn(n, n, |i, j| c(2 * (j as i64 + 1) - (i as i64 + 1)));
    (1..=n).map(|k| h.leading_minor(k)).collect()
}

/// What the Liénard–Chipart conditions give ([`lienard_chipart`]).
pub(crate) struct Conditions {
    /// The conditions `expr > 0` not provably true, simplified.
    pub conditions: Vec<RatFunc>,
    /// Some condition is provably ≤ 0: not every root is in the open left half-plane.
    pub violated: bool,
    /// Some coefficient is provably < 0 (c₀ > 0): a root has positive real part, since a
    /// polynomial whose roots all lie in the closed left half-plane is a product of factors
    /// μ + a and μ² + bμ + c with a, b, c ≥ 0, and has no negative coefficient.
    pub unstable: bool,
}

/// The Liénard–Chipart conditions of p(μ) = c₀μⁿ + … + cₙ with c₀ > 0: cₙ, cₙ₋₂, … > 0 and
/// Δₙ₋₁, Δₙ₋₃, … > 0 — here all coefficients and those Hurwitz determinants, simplified.
pub(crate) fn lienard_chipart(
    p: &Poly,
    mu: Var,
    hurwitz: &[RatFunc],
    symbols: &Symbols,
) -> Conditions {
    use crate::algebra::sign::{provably_nonpositive, provably_positive};
    let n = p.degree(mu).unwrap_or(0).max(0) as usize;
    let lead = RatFunc::from(p.coefficient(mu, n as i32));
    let flip = provably_nonpositive(&lead, symbols);
    let sign = |e: RatFunc| if flip { -e } else { e };
    let mut raw: Vec<RatFunc> = (0..=n)
        .map(|k| sign(RatFunc::from(p.coefficient(mu, k as i32))))
        .collect();
    let mut k = n as i64 - 1;
    while k >= 1 {
        raw.push(sign(hurwitz[k as usize - 1].clone()));
        k -= 2;
    }
    let mut out: Vec<RatFunc> = Vec::new();
    let (mut violated, mut unstable) = (false, false);
    for (k, e) in raw.into_iter().enumerate() {
        let s = without_positive_factors(&e, symbols);
        if provably_positive(&s, symbols) {
            continue;
        }
        if provably_nonpositive(&s, symbols) {
            violated = true;
            // The first n + 1 entries are the coefficients.
            unstable |= k <= n && provably_positive(&-&s, symbols);
        }
        if !out.contains(&s) {
            out.push(s);
        }
    }
    Conditions {
        conditions: out,
        violated,
        unstable,
    }
}
