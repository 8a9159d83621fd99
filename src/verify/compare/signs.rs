//! Comparisons of sign over the declared domain: positive (proved, or refuted at an exact
//! point), a condition proved violated, both signs taken.

use super::{counterexample, ok, Case, Judgement, Search, SAMPLES};
use crate::verify::select::{assignments_in, substitute};
use num_traits::Zero;
use omni_core::algebra::sign::{provably_nonpositive, provably_positive};

/// A derived condition proved violated after a substitution.
pub(super) fn violated(c: &Case, subs: &[(String, String)]) -> Result<Judgement, String> {
    let d = c.d.clone();
    let table = c.table;
    let symbols = c.symbols;
    let text: Vec<String> = subs.iter().map(|(n, v)| format!("{n} = {v}")).collect();
    let sub = assignments_in(table, &text.join(", "))?;
    for (i, c) in d.iter().enumerate() {
        let e = substitute(c, &sub)?;
        if provably_nonpositive(&e, symbols) {
            return ok(
                true,
                format!(
                    "derived condition {} (> 0 needed) is ≤ 0 everywhere after {} (sign machinery)",
                    i + 1,
                    text.join(", ")
                ),
            );
        }
    }
    ok(
        false,
        format!(
            "no derived condition is proved violated after {}",
            text.join(", ")
        ),
    )
}

/// Proved positive over the declared domain, or refuted at an exact point.
pub(super) fn positive(c: &Case) -> Result<Judgement, String> {
    let d = c.d.clone();
    let printed = c.printed;
    let symbols = c.symbols;
    if let Some(p) = printed {
        if p.len() != d.len() || (0..d.len()).any(|i| d[i] != &p[i]) {
            return ok(false, "the printed expression is not the derived one");
        }
    }
    let mut evidence = Vec::new();
    for e in &d {
        if provably_positive(e, symbols) {
            evidence.push("proved > 0 from the declared signs by the sign machinery (termwise, completed squares)".to_string());
            continue;
        }
        return match counterexample(e, symbols) {
            Search::Found(point, value) => ok(
                false,
                format!("not positive: {value} at the exact point {point}"),
            ),
            Search::None(n) => Err(format!(
                "not proved positive by the sign machinery, and no counterexample among {n} exact sample points"
            )),
            Search::Unsupported(why) => Err(format!("not proved positive by the sign machinery; {why}")),
        };
    }
    ok(true, evidence.join("; "))
}

/// The expression takes both signs over the declared domain (exact points).
pub(super) fn both_signs(c: &Case) -> Result<Judgement, String> {
    let d = c.d.clone();
    let symbols = c.symbols;
    let [e] = d.as_slice() else {
        return Err("`takes both signs` needs one derived expression".into());
    };
    let neg = counterexample(e, symbols);
    let pos = counterexample(&-*e, symbols);
    match (neg, pos) {
        (Search::Found(a, va), Search::Found(b, vb)) if !va.is_zero() && !vb.is_zero() => ok(
            true,
            format!("{va} < 0 at the exact point {a}, and {} > 0 at {b}", -vb),
        ),
        (Search::Found(a, va), _) if !va.is_zero() => ok(
            false,
            format!(
                "{va} < 0 at {a}, but no point with a positive value among {SAMPLES} exact points"
            ),
        ),
        (_, Search::Found(b, vb)) if !vb.is_zero() => ok(
            false,
            format!(
                "{} > 0 at {b}, but no point with a negative value among {SAMPLES} exact points",
                -vb
            ),
        ),
        _ => Err(format!("neither sign found among {SAMPLES} exact points")),
    }
}
