//! Comparisons with the derived facts that are not a formula: a supremum, a sampling, a sign
//! pattern, the domains.

use super::{ok, Case, Judgement};
use crate::verify::facts::{upoly_text, Fact};
use num_traits::ToPrimitive;
use omni_core::algebra::Q;

/// The supremum of `supremum_where_negative` below the printed bound, exactly.
pub(super) fn supremum_below(c: &Case) -> Result<Judgement, String> {
    let fact = c.fact;
    let p = c.printed()?;
    let Some(Fact::Supremum(sup)) = fact else {
        return Err("`supremum below` needs the selector `supremum_where_negative`".into());
    };
    let bound = p
        .first()
        .and_then(|b| b.as_constant())
        .ok_or("the printed bound is not a number")?;
    let Some(value) = &sup.value else {
        return ok(false, format!("sup {} = +∞ ({})", sup.variable, sup.how));
    };
    let mut r = value.clone();
    // Refine until the bound is outside the isolating interval (or is the value).
    for _ in 0..400 {
        if r.hi < bound || r.lo >= bound {
            break;
        }
        let w = (&r.hi - &r.lo) * Q::from_i128(1, 2);
        r.refine(&w);
    }
    let below = r.hi < bound;
    let (lo, hi) = r.enclosure(10);
    let poly = sup
        .polynomial
        .as_ref()
        .map(|p| upoly_text(p, "L", true))
        .unwrap_or_default();
    let kind = if sup.minimal {
        "minimal polynomial"
    } else {
        "a defining polynomial"
    };
    ok(
        below,
        format!(
            "sup {} over the domain = the root of {poly} ({kind}) in [{lo}, {hi}], \
             {} the printed {} exactly; {}",
            sup.variable,
            if below { "below" } else { "not below" },
            bound.to_f64().map_or(bound.to_string(), |b| b.to_string()),
            sup.how
        ),
    )
}

/// Positive at every sample point of a sampling, each sign certified.
pub(super) fn certified_positive(c: &Case) -> Result<Judgement, String> {
    let fact = c.fact;
    let Some(Fact::Sampling(s)) = fact else {
        return Err("`certified positive at every sample` needs a sampling selector".into());
    };
    if s.inside == 0 {
        return Err(format!("no sample point inside the domain: {}", s.how));
    }
    if s.failures.is_empty() {
        ok(
            true,
            format!("positive at every sample, each sign certified: {}", s.how),
        )
    } else {
        ok(
            false,
            format!(
                "not certified positive at {} (first at {}): {}",
                s.failures.len(),
                s.failures[0],
                s.how
            ),
        )
    }
}

/// The sign pattern of `hurwitz_pattern`, at the witness and in general.
pub(super) fn sign_pattern(c: &Case) -> Result<Judgement, String> {
    let fact = c.fact;
    let Some(Fact::Pattern(p)) = fact else {
        return Err("`sign pattern` needs the selector `hurwitz_pattern`".into());
    };
    match (p.witness_holds, p.universal) {
        (false, _) => ok(
            false,
            format!("the pattern fails at the witness: {}", p.witness),
        ),
        (true, Some(false)) => ok(false, format!("{}; but {}", p.witness, p.general)),
        (true, Some(true)) => ok(true, format!("{}; {}", p.witness, p.general)),
        (true, None) => Err(format!(
            "the pattern holds at the witness ({}), but {}",
            p.witness, p.general
        )),
    }
}

/// Every step of `domains` decided.
pub(super) fn domains(c: &Case) -> Result<Judgement, String> {
    let fact = c.fact;
    let Some(Fact::Domains(dm)) = fact else {
        return Err("`domains` needs the selector `domains`".into());
    };
    if dm.holds {
        ok(true, dm.how.clone())
    } else {
        Err(format!("not every step is decided: {}", dm.how))
    }
}
