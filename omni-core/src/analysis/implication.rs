//! Sign proofs between conditions: positive factors removed, one condition implied by another
//! under the declared signs, and a list of conditions without those the others imply.

use super::fresh::fresh_symbol;
use crate::algebra::{Poly, RatFunc, Sign, Symbols};

/// Removes from `p` the monomial factor that divides every term when it is provably positive,
/// and makes the numeric content 1 (keeping the sign): `cΔΛ⁻²v` becomes `v` when c, Δ, Λ > 0.
pub fn without_positive_factors(p: &RatFunc, symbols: &Symbols) -> RatFunc {
    use crate::algebra::sign::provably_positive;
    let num = p.numer();
    // The factors of the common monomial that are positive one by one (Δ, c, Λ⁻² …).
    let mut mono = Vec::new();
    for v in num.vars() {
        let e = num.min_degree(v).unwrap_or(0);
        if e == 0 {
            continue;
        }
        let one = <crate::algebra::Q as num_traits::One>::one();
        let f = RatFunc::from(Poly::term(crate::algebra::Monomial::var(v, e), one));
        if provably_positive(&f, symbols) {
            mono.push((v, e));
        }
    }
    let m = crate::algebra::Monomial::from_factors(mono);
    let mut rest = p.clone();
    if !m.is_one() {
        rest = RatFunc::new(
            num.mul_monomial(&Poly::monomial_inverse(&m)),
            p.denom().clone(),
        );
    }
    if provably_positive(&RatFunc::from(rest.denom().clone()), symbols) {
        rest = RatFunc::from(rest.numer().clone());
    }
    let (c, pp) = rest.numer().primitive_integer();
    let pp = if c.is_negative() { -&pp } else { pp };
    RatFunc::new(pp, rest.denom().clone())
}

/// Whether `c > 0` follows from `by > 0` and the declared signs: `by` is solved for a symbol it
/// is linear in, with a provably nonzero coefficient, as `by = t` with a new positive symbol t,
/// and `c` at that solution is tested for provable positivity. A sufficient test.
pub fn implied_by(c: &RatFunc, by: &RatFunc, symbols: &Symbols) -> bool {
    use crate::algebra::sign::provably_positive;
    let num = by.numer();
    if !provably_positive(&RatFunc::from(by.denom().clone()), symbols) {
        return false;
    }
    let mut ext = symbols.clone();
    let t = fresh_symbol(&mut ext, "slack", Sign::Positive);
    let t = Poly::var(ext.var(t));
    for v in num.vars() {
        if v.role() == crate::algebra::Role::Sqrt
            || num.degree(v) != Some(1)
            || num.min_degree(v) != Some(0)
        {
            continue;
        }
        let an = num.coefficient(v, 1);
        let a = RatFunc::from(an.clone());
        let a_pos = provably_positive(&a, symbols);
        if !a_pos && !provably_positive(&-&a, symbols) {
            continue;
        }
        // by = a·v + b = t  ⇒  v = (t − b)/a; c(v)·a^d = Σ c_k (t − b)^k a^{d−k} in polynomials
        // (d = deg_v c), whose sign is that of c(v) times sign(a)^d over c's denominator.
        let t_minus_b = &t - &num.coefficient(v, 0);
        let (cn, cd) = (c.numer(), c.denom());
        if cd.contains(v) {
            continue;
        }
        let d = cn.degree(v).unwrap_or(0).max(0);
        if cn.min_degree(v).unwrap_or(0) < 0 {
            continue;
        }
        let mut acc = Poly::zero();
        let mut tb_pow = Poly::one();
        let mut a_pows = vec![Poly::one()];
        for _ in 0..d {
            let next = a_pows.last().expect("nonempty") * &an;
            a_pows.push(next);
        }
        for k in 0..=d {
            let ck = cn.coefficient(v, k);
            if !ck.is_zero() {
                acc = &acc + &(&(&ck * &tb_pow) * &a_pows[(d - k) as usize]);
            }
            if k < d {
                tb_pow = &tb_pow * &t_minus_b;
            }
        }
        let flip = !a_pos && d % 2 == 1;
        let at = RatFunc::new(if flip { -&acc } else { acc }, cd.clone());
        if provably_positive(&at, &ext) {
            return true;
        }
    }
    false
}

/// The conditions with those implied by the others removed ([`implied_by`]); the simplest are
/// kept, so an equivalent pair keeps its shorter member.
pub fn without_implied(conditions: Vec<RatFunc>, symbols: &Symbols) -> Vec<RatFunc> {
    let size = |c: &RatFunc| c.numer().len() + c.denom().len();
    let mut order: Vec<usize> = (0..conditions.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(size(&conditions[i])));
    let mut kept = vec![true; conditions.len()];
    for &i in &order {
        let implied = (0..conditions.len())
            .any(|j| j != i && kept[j] && implied_by(&conditions[i], &conditions[j], symbols));
        if implied {
            kept[i] = false;
        }
    }
    conditions
        .into_iter()
        .zip(kept)
        .filter_map(|(c, k)| k.then_some(c))
        .collect()
}
