//! Comparisons of a printed formula with a derived quantity, exact: equality, equality up to a
//! positive or a constant factor, after a substitution, a sign over the declared domain, sets
//! of stability conditions, roots, exponents, equations on the motions.

mod derived;
mod entrywise;
mod signs;

use super::claims::{split_top, Comparison, Shape};
use super::facts::Fact;
use super::select::Motions;
use omni_core::algebra::sign::provably_positive;
use omni_core::algebra::{Format, Printer, RatFunc, Role, Sign, Symbols, Var, Q};
use omni_core::front::{parse_str, Scope};

/// The printed side, parsed: entries (and for `holds`, each equation as lhs − rhs).
pub fn parse_entries(
    symbols: &Symbols,
    defs: &[(String, String)],
    entries: &[String],
) -> Result<Vec<RatFunc>, String> {
    let mut parsed: Vec<(String, RatFunc)> = Vec::new();
    for (n, v) in defs {
        let e =
            parse_one(symbols, &parsed, v).map_err(|m| format!("in the definition of {n}: {m}"))?;
        parsed.push((n.clone(), e));
    }
    entries
        .iter()
        .map(|t| parse_one(symbols, &parsed, t))
        .collect()
}

fn parse_one(symbols: &Symbols, defs: &[(String, RatFunc)], text: &str) -> Result<RatFunc, String> {
    let scope = Scope {
        symbols,
        definitions: defs,
        written: &[],
        allowed: &|_| true,
        what: "the printed formula",
        quotient_rule: None,
    };
    // An equation `lhs = rhs` is read as lhs − rhs.
    let sides = split_top(text, '=').ok_or("the parentheses do not balance")?;
    match sides.as_slice() {
        [e] => parse_str(e, &scope).map_err(|e| format!("`{text}`: {e}")),
        [l, r] => {
            let l = parse_str(l, &scope).map_err(|e| format!("`{text}`: {e}"))?;
            let r = parse_str(r, &scope).map_err(|e| format!("`{text}`: {e}"))?;
            Ok(&l - &r)
        }
        _ => Err(format!("`{text}` has more than one `=`")),
    }
}

/// The result of one comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct Judgement {
    /// Whether the claim holds.
    pub holds: bool,
    /// Why, in one line.
    pub evidence: String,
}

fn ok(holds: bool, evidence: impl Into<String>) -> Result<Judgement, String> {
    Ok(Judgement {
        holds,
        evidence: evidence.into(),
    })
}

/// derived / printed when it is a nonzero quotient (both nonzero).
fn ratio(d: &RatFunc, p: &RatFunc) -> Option<RatFunc> {
    if d.is_zero() || p.is_zero() {
        return None;
    }
    d.checked_div(p)
}

/// Whether the pair agrees under an entrywise comparison.
fn entry_agrees(kind: &Comparison, d: &RatFunc, p: &RatFunc, s: &Symbols) -> bool {
    match kind {
        Comparison::PositiveFactor => {
            d == p || ratio(d, p).is_some_and(|r| provably_positive(&r, s))
        }
        Comparison::ConstantFactor => {
            d == p || ratio(d, p).is_some_and(|r| r.as_constant().is_some())
        }
        _ => d == p,
    }
}

/// One comparison's inputs: the derived quantity (and its entries), the printed side, the
/// tables, and what the selector recorded beside the value.
pub(super) struct Case<'a> {
    derived: &'a Shape<RatFunc>,
    d: Vec<&'a RatFunc>,
    printed: Option<&'a [RatFunc]>,
    table: &'a Symbols,
    symbols: &'a Symbols,
    motions: Option<&'a Motions>,
    fact: Option<&'a Fact>,
}

impl Case<'_> {
    /// The printed side, which every comparison but a few needs.
    fn printed(&self) -> Result<&[RatFunc], String> {
        self.printed
            .ok_or_else(|| "the claim prints no formula".to_string())
    }
}

/// The judgement when the derivation and the print have different numbers of entries.
fn counts_differ(derived: usize, printed: usize) -> Result<Judgement, String> {
    ok(
        false,
        format!("the derivation has {derived} entries, the print {printed}"),
    )
}

/// Decides the comparison of printed (parsed) against derived: one function per kind of
/// comparison, in `compare/entrywise.rs` (entry by entry: equality, factors, substitutions,
/// equations on motions, condition sets, roots, exponents, rows), `compare/signs.rs` (signs
/// over the declared domain) and `compare/derived.rs` (the derived facts that are not a formula:
/// a supremum, a sampling, a sign pattern, the domains). `table` is the table the
/// expressions were parsed in; `symbols` is the same table with the claim's sign assumptions
/// (only signs are read from it, so the variables of both sides stay the same).
pub fn judge(
    kind: &Comparison,
    derived: &Shape<RatFunc>,
    printed: Option<&[RatFunc]>,
    table: &Symbols,
    symbols: &Symbols,
    motions: Option<&Motions>,
    fact: Option<&Fact>,
) -> Result<Judgement, String> {
    let c = Case {
        derived,
        d: derived.entries(),
        printed,
        table,
        symbols,
        motions,
        fact,
    };
    match kind {
        Comparison::Equal | Comparison::PositiveFactor | Comparison::ConstantFactor => {
            entrywise::factor(&c, kind)
        }
        Comparison::Substitution(subs) => entrywise::substitution(&c, subs),
        Comparison::Holds => entrywise::holds(&c),
        Comparison::Conditions => entrywise::conditions(&c),
        Comparison::Violated(subs) => signs::violated(&c, subs),
        Comparison::Roots(x) => entrywise::roots(&c, x),
        Comparison::Exponents(x) => entrywise::exponents(&c, x),
        Comparison::Positive => signs::positive(&c),
        Comparison::AsymptoticallyStable { global } => stability_class(&c.d, *global),
        Comparison::RowSigns(subs) => entrywise::row_signs(&c, subs),
        Comparison::Ellipses { vars, centre } => {
            let [e] = c.d.as_slice() else {
                return Err("`ellipses` needs one derived expression".into());
            };
            ellipses(e, table, symbols, vars, centre)
        }
        Comparison::SupremumBelow => derived::supremum_below(&c),
        Comparison::CertifiedPositive => derived::certified_positive(&c),
        Comparison::SignPattern => derived::sign_pattern(&c),
        Comparison::Domains => derived::domains(&c),
        Comparison::BothSigns => signs::both_signs(&c),
        Comparison::Unverifiable => Err("unverifiable".into()),
    }
}

/// Decides an asymptotic-stability claim from the four counts of `linearization(…).stability`.
fn stability_class(d: &[&RatFunc], global: bool) -> Result<Judgement, String> {
    let counts: Option<Vec<usize>> = d
        .iter()
        .map(|e| {
            e.as_constant()
                .filter(|q| q.is_integer())
                .and_then(|q| q.to_string().parse().ok())
        })
        .collect();
    let [zero, kernel, violated, open] = counts.as_deref().unwrap_or(&[]) else {
        return Err(
            "`asymptotically stable` needs the selector `linearization(…).stability`".into(),
        );
    };
    if *violated == 1 {
        return ok(
            false,
            "a stability condition of the linearization is violated under the declared signs: \
             not asymptotically stable",
        );
    }
    if zero > kernel {
        return ok(
            false,
            format!(
                "not asymptotically stable: a critical case, the zero root has multiplicity \
                 {zero} but dim ker B = {kernel} (a Jordan block: the linear approximation grows \
                 secularly)"
            ),
        );
    }
    if *zero > 0 {
        return ok(
            false,
            format!(
                "not asymptotically stable: {zero} zero root(s), from a manifold of steady \
                 motions of dimension {kernel} through the point (nearby steady motions do not \
                 approach it)"
            ),
        );
    }
    if *open > 0 {
        return Err(format!(
            "asymptotically stable only under {open} condition(s) the sign machinery does not \
             decide"
        ));
    }
    if global {
        return Err(
            "locally asymptotically stable (every root of det(μA − B) proved in the open left \
             half-plane); the linearization does not decide global stability"
                .into(),
        );
    }
    ok(
        true,
        "every root of det(μA − B) lies in the open left half-plane (Liénard–Chipart, proved \
         under the declared signs)",
    )
}

fn entries(n: usize) -> String {
    if n == 1 {
        "1 entry".into()
    } else {
        format!("{n} entries")
    }
}

fn list(v: &[usize]) -> String {
    v.iter()
        .map(|i| (i + 1).to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The outcome of a search for a point where an expression is ≤ 0.
pub enum Search {
    /// A point (as text) and the value there.
    Found(String, Q),
    /// None among this many points.
    None(usize),
    /// The expression cannot be sampled exactly (trigonometric atoms, radicals).
    Unsupported(String),
}

/// How many sample points a sign claim is tried at.
pub const SAMPLES: usize = 4096;

/// The radical inverse of k in base b (the Halton sequence), in [0, 1).
fn halton(mut k: usize, b: usize) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while k > 0 {
        f /= b as f64;
        r += f * (k % b) as f64;
        k /= b;
    }
    r
}

/// Looks for a point of the declared domain where `e ≤ 0`: the Halton sequence (bases the
/// first primes, from index 1) picks each symbol's value from a fixed list of rationals of its
/// declared sign; the value is exact.
pub fn counterexample(e: &RatFunc, symbols: &Symbols) -> Search {
    let vars: Vec<Var> = e.vars().into_iter().collect();
    if let Some(v) = vars
        .iter()
        .find(|v| !matches!(v.role(), Role::Real | Role::NonZero))
    {
        return Search::Unsupported(format!(
            "it contains a non-polynomial atom ({:?})",
            v.role()
        ));
    }
    const PRIMES: [usize; 16] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53];
    if vars.len() > PRIMES.len() {
        return Search::Unsupported("too many symbols to sample".into());
    }
    let q = |n: i64, d: i64| Q::new(n.into(), d.into());
    let positive: Vec<Q> = vec![
        q(1, 1),
        q(2, 1),
        q(1, 2),
        q(3, 1),
        q(1, 10),
        q(10, 1),
        q(1, 3),
        q(5, 1),
    ];
    let real: Vec<Q> = vec![
        q(0, 1),
        q(1, 1),
        q(-1, 1),
        q(2, 1),
        q(-2, 1),
        q(1, 2),
        q(-1, 2),
        q(10, 1),
        q(-10, 1),
        q(3, 1),
        q(-3, 1),
    ];
    let nonzero: Vec<Q> = real.iter().filter(|x| !x.is_zero_q()).cloned().collect();
    for k in 1..=SAMPLES {
        let values: Vec<Q> = vars
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let list = match symbols.get_var(*v).sign {
                    Sign::Positive => &positive,
                    Sign::NonZero => &nonzero,
                    Sign::Real => &real,
                };
                let h = halton(k, PRIMES[i]);
                list[((h * list.len() as f64) as usize).min(list.len() - 1)].clone()
            })
            .collect();
        let at = |v: Var| {
            vars.iter()
                .position(|w| *w == v)
                .map(|i| values[i].clone())
                .unwrap_or_else(|| Q::int(0))
        };
        if let Some(x) = e.eval_exact(&at) {
            if !x.is_positive() {
                let p = Printer::new(symbols);
                let point: Vec<String> = vars
                    .iter()
                    .zip(&values)
                    .map(|(v, x)| format!("{} = {}", p.print(&RatFunc::var(*v), Format::Ascii), x))
                    .collect();
                return Search::Found(format!("({})", point.join(", ")), x);
            }
        }
    }
    Search::None(SAMPLES)
}

trait IsZeroQ {
    fn is_zero_q(&self) -> bool;
}

impl IsZeroQ for Q {
    fn is_zero_q(&self) -> bool {
        !self.is_positive() && !self.is_negative()
    }
}

/// The table with the claim's sign assumptions (indices kept).
pub fn with_signs(t: &Symbols, assume: &[(String, Sign)]) -> Result<Symbols, String> {
    for (n, _) in assume {
        if t.id(n).is_none() {
            return Err(format!(
                "the assumption names `{n}`, which is not a symbol here"
            ));
        }
    }
    let mut out = Symbols::new();
    for (_, s) in t.iter() {
        let sign = assume
            .iter()
            .find(|(n, _)| *n == s.name)
            .map_or(s.sign, |(_, g)| *g);
        out.add_with_display(&s.name, &s.unicode, &s.latex, s.kind, sign);
    }
    Ok(out)
}

/// Whether the level sets of the quadratic `e` in `vars` are concentric ellipses with the
/// printed centre coordinate: e = a x² + b xy + c y² + d x + f y + h (times a factor free of
/// x, y) with a, c and 4ac − b² proved positive (or −e's), the centre the solution of ∇e = 0.
fn ellipses(
    e: &RatFunc,
    table: &Symbols,
    symbols: &Symbols,
    vars: &(String, String),
    centre: &(String, String),
) -> Result<Judgement, String> {
    let v = |n: &str| table.var_named(n).ok_or_else(|| format!("no symbol `{n}`"));
    let (x, y) = (v(&vars.0)?, v(&vars.1)?);
    if e.denom().contains(x) || e.denom().contains(y) {
        return Err("the expression is not a polynomial in the plane's variables".into());
    }
    let num = e.numer();
    let den = RatFunc::from(e.denom().clone());
    let c = |i: i32, j: i32| -> Result<RatFunc, String> {
        RatFunc::from(num.coefficient(x, i).coefficient(y, j))
            .checked_div(&den)
            .ok_or_else(|| "zero denominator".to_string())
    };
    let total = num
        .terms()
        .iter()
        .map(|(m, _)| m.exponent(x) + m.exponent(y))
        .max()
        .unwrap_or(0);
    if total != 2 {
        return ok(
            false,
            format!(
                "not a quadratic in ({}, {}): degree {total}",
                vars.0, vars.1
            ),
        );
    }
    let (a, b, cc, dx, dy) = (c(2, 0)?, c(1, 1)?, c(0, 2)?, c(1, 0)?, c(0, 1)?);
    let det = &(&a * &cc).scale(&Q::int(4)) - &(&b * &b);
    let definite = provably_positive(&det, symbols)
        && ((provably_positive(&a, symbols) && provably_positive(&cc, symbols))
            || (provably_positive(&-&a, symbols) && provably_positive(&-&cc, symbols)));
    if !definite {
        return Err("the quadratic part is not proved definite by the sign machinery".into());
    }
    // ∇e = 0: 2a x + b y = −dx, b x + 2c y = −dy.
    let two = Q::int(2);
    let xc = (&(&b * &dy) - &(&dx * &cc).scale(&two))
        .checked_div(&det)
        .ok_or("singular")?;
    let yc = (&(&b * &dx) - &(&dy * &a).scale(&two))
        .checked_div(&det)
        .ok_or("singular")?;
    let want = parse_str(&centre.1, &Scope::everything(table)).map_err(|m| m.to_string())?;
    let got = if centre.0 == vars.0 {
        &xc
    } else if centre.0 == vars.1 {
        &yc
    } else {
        return Err(format!("`{}` is not a variable of the plane", centre.0));
    };
    let p = Printer::new(table);
    let shown = format!(
        "({}, {}) = ({}, {})",
        vars.0,
        vars.1,
        p.print(&xc, Format::Ascii),
        p.print(&yc, Format::Ascii)
    );
    ok(
        got == &want,
        format!(
            "the integral on the plane is a quadratic in ({}, {}) with definite quadratic part (a, c, \
             4ac − b² proved of one sign): its levels are concentric ellipses (one centre for \
             every level), centred at {shown}",
            vars.0, vars.1
        ),
    )
}
