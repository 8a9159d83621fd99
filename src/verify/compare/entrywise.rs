//! Comparisons entry by entry: exact equality, equality up to a positive or a constant factor,
//! after a substitution, up to a sign per row, equations on the derived motions, a set of
//! stability conditions, roots and exponents.

use super::{counts_differ, entries, entry_agrees, list, ok, Case, Judgement};
use crate::verify::claims::{Comparison, Shape};
use crate::verify::select::{assignments_in, substitute};
use omni_core::algebra::{RatFunc, Var};

/// Equal, or equal up to a positive or a nonzero constant factor, entry by entry.
pub(super) fn factor(c: &Case, kind: &Comparison) -> Result<Judgement, String> {
    let d = c.d.clone();
    let symbols = c.symbols;
    let p = c.printed()?;
    if p.len() != d.len() {
        return counts_differ(d.len(), p.len());
    }
    let bad: Vec<usize> = (0..d.len())
        .filter(|&i| !entry_agrees(kind, d[i], &p[i], symbols))
        .collect();
    let how = match kind {
        Comparison::Equal => "exactly equal",
        Comparison::PositiveFactor => "equal up to a factor proved positive by the sign machinery",
        _ => "equal up to a nonzero rational factor",
    };
    if bad.is_empty() {
        ok(true, format!("{how} ({})", entries(d.len())))
    } else {
        ok(false, format!("not {how}: entries {} differ", list(&bad)))
    }
}

/// Equal after a substitution in both sides.
pub(super) fn substitution(c: &Case, subs: &[(String, String)]) -> Result<Judgement, String> {
    let d = c.d.clone();
    let table = c.table;
    let p = c.printed()?;
    let text: Vec<String> = subs.iter().map(|(n, v)| format!("{n} = {v}")).collect();
    let sub = assignments_in(table, &text.join(", "))?;
    if p.len() != d.len() {
        return counts_differ(d.len(), p.len());
    }
    let mut bad = Vec::new();
    for i in 0..d.len() {
        let ps = substitute(&p[i], &sub)?;
        let ds = substitute(d[i], &sub)?;
        if ps != ds {
            bad.push(i);
        }
    }
    let what = format!("after {}", text.join(", "));
    if bad.is_empty() {
        ok(true, format!("exactly equal {what}"))
    } else {
        ok(false, format!("{what}, entries {} differ", list(&bad)))
    }
}

/// Each printed equation an identity on the derived motions.
pub(super) fn holds(c: &Case) -> Result<Judgement, String> {
    let motions = c.motions;
    let p = c.printed()?;
    let m = motions.ok_or("`holds` needs a selector of motions (level(...))")?;
    let on = |v: Var| {
        m.accelerations
            .iter()
            .find(|(x, _)| *x == v)
            .map(|(_, e)| e.clone())
            .or_else(|| (v == m.eliminated.0).then(|| m.eliminated.1.clone()))
    };
    let mut bad = Vec::new();
    for (i, e) in p.iter().enumerate() {
        // ν̇ of the eliminated velocity follows from the integral: substitute the others
        // first, then the eliminated one (its derivative never appears on its own).
        let r = e
            .subs(&on)
            .ok_or("the equation is singular on the motions")?;
        let r = r
            .subs(&on)
            .ok_or("the equation is singular on the motions")?;
        if !r.is_zero() {
            bad.push(i);
        }
    }
    if bad.is_empty() {
        ok(
            true,
            format!(
                "each printed equation is an identity on the derived motions ({} equations)",
                p.len()
            ),
        )
    } else {
        ok(
            false,
            format!(
                "equations {} are not identities on the derived motions",
                list(&bad)
            ),
        )
    }
}

/// The printed stability conditions are the derived ones up to positive factors (a bijection).
pub(super) fn conditions(c: &Case) -> Result<Judgement, String> {
    let d = c.d.clone();
    let symbols = c.symbols;
    let p = c.printed()?;
    // A bijection: each printed condition equals a distinct derived one up to a positive
    // factor.
    let mut used = vec![false; d.len()];
    let mut unmatched = Vec::new();
    for (i, c) in p.iter().enumerate() {
        let hit = (0..d.len())
            .find(|&j| !used[j] && entry_agrees(&Comparison::PositiveFactor, d[j], c, symbols));
        match hit {
            Some(j) => used[j] = true,
            None => unmatched.push(i),
        }
    }
    if unmatched.is_empty() && used.iter().all(|u| *u) {
        ok(
            true,
            format!(
                "the printed conditions ({}) are the derived ones up to factors proved positive",
                p.len()
            ),
        )
    } else if !unmatched.is_empty() {
        ok(
            false,
            format!(
                "printed conditions {} match no derived condition up to a positive factor",
                list(&unmatched)
            ),
        )
    } else {
        ok(
            false,
            format!(
                "the derivation has {} conditions, the print {}",
                d.len(),
                p.len()
            ),
        )
    }
}

/// The derived expression vanishes at each printed value of x.
pub(super) fn roots(c: &Case, x: &str) -> Result<Judgement, String> {
    let d = c.d.clone();
    let table = c.table;
    let p = c.printed()?;
    let x = table
        .var_named(x)
        .ok_or_else(|| format!("no symbol `{x}`"))?;
    let [e] = d.as_slice() else {
        return Err("`roots in` needs one derived expression".into());
    };
    let mut bad = Vec::new();
    for (i, r) in p.iter().enumerate() {
        let at = e
            .subs(&|v| (v == x).then(|| r.clone()))
            .ok_or("singular at the root")?;
        if !at.is_zero() {
            bad.push(i);
        }
    }
    if bad.is_empty() {
        ok(
            true,
            format!(
                "the derived expression vanishes exactly at each of the {} printed values",
                p.len()
            ),
        )
    } else {
        ok(
            false,
            format!(
                "the derived expression does not vanish at printed values {}",
                list(&bad)
            ),
        )
    }
}

/// The same exponents of x in the derived and the printed polynomial.
pub(super) fn exponents(c: &Case, x: &str) -> Result<Judgement, String> {
    let d = c.d.clone();
    let table = c.table;
    let p = c.printed()?;
    let x = table
        .var_named(x)
        .ok_or_else(|| format!("no symbol `{x}`"))?;
    let exps = |e: &RatFunc| -> Option<Vec<i32>> {
        (!e.denom().contains(x)).then(|| {
            e.numer()
                .coefficients_in(x)
                .iter()
                .map(|(k, _)| *k)
                .collect()
        })
    };
    let (Some(de), Some(pe)) = (exps(d[0]), exps(&p[0])) else {
        return Err("`exponents in` needs polynomials in the variable".into());
    };
    let show = |v: &[i32]| {
        v.iter()
            .map(|k| k.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    ok(
        de == pe,
        format!(
            "exponents in the derived: {{{}}}, in the print: {{{}}}",
            show(&de),
            show(&pe)
        ),
    )
}

/// Each row the printed one up to its sign, after a substitution.
pub(super) fn row_signs(c: &Case, subs: &[(String, String)]) -> Result<Judgement, String> {
    let derived = c.derived;
    let table = c.table;
    let p = c.printed()?;
    let Shape::Matrix(rows) = derived else {
        return Err("`equal up to a sign per row` needs a matrix".into());
    };
    let text: Vec<String> = subs.iter().map(|(n, v)| format!("{n} = {v}")).collect();
    let sub = assignments_in(table, &text.join(", "))?;
    let width = rows.first().map_or(0, |r| r.len());
    if p.len() != rows.len() * width {
        return ok(false, "the derived and printed matrices differ in shape");
    }
    let mut signs = Vec::new();
    let mut bad = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let dr: Vec<RatFunc> = row
            .iter()
            .map(|e| substitute(e, &sub))
            .collect::<Result<_, _>>()?;
        let pr: Vec<RatFunc> = p[i * width..(i + 1) * width]
            .iter()
            .map(|e| substitute(e, &sub))
            .collect::<Result<_, _>>()?;
        if dr == pr {
            signs.push("+");
        } else if dr.iter().zip(&pr).all(|(a, b)| &-a == b) {
            signs.push("−");
        } else {
            bad.push(i);
        }
    }
    if bad.is_empty() {
        ok(
            true,
            format!(
                "each row equals the printed one after {} up to its sign ({}: the sense \
                 in which each wheel angle is counted, which the text does not fix)",
                text.join(", "),
                signs.join(", ")
            ),
        )
    } else {
        ok(
            false,
            format!(
                "after {}, rows {} differ from the printed ones by more than a sign",
                text.join(", "),
                list(&bad)
            ),
        )
    }
}
