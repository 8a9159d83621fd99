//! Comparisons of a printed formula with a derived quantity, exact: equality, equality up to a
//! positive or a constant factor, after a substitution, a sign over the declared domain, sets
//! of stability conditions, roots, exponents, equations on the motions.

use super::claims::{split_top, Comparison, Shape};
use super::facts::{upoly_text, Fact};
use super::select::{assignments_in, substitute, Motions};
use num_traits::{ToPrimitive, Zero};
use omni_core::algebra::sign::{provably_nonpositive, provably_positive};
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

/// Decides the comparison of printed (parsed) against derived. `table` is the table the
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
    let d = derived.entries();
    let need_printed = || printed.ok_or_else(|| "the claim prints no formula".to_string());
    match kind {
        Comparison::Equal | Comparison::PositiveFactor | Comparison::ConstantFactor => {
            let p = need_printed()?;
            if p.len() != d.len() {
                return ok(
                    false,
                    format!(
                        "the derivation has {} entries, the print {}",
                        d.len(),
                        p.len()
                    ),
                );
            }
            let bad: Vec<usize> = (0..d.len())
                .filter(|&i| !entry_agrees(kind, d[i], &p[i], symbols))
                .collect();
            let how = match kind {
                Comparison::Equal => "exactly equal",
                Comparison::PositiveFactor => {
                    "equal up to a factor proved positive by the sign machinery"
                }
                _ => "equal up to a nonzero rational factor",
            };
            if bad.is_empty() {
                ok(true, format!("{how} ({})", entries(d.len())))
            } else {
                ok(false, format!("not {how}: entries {} differ", list(&bad)))
            }
        }
        Comparison::Substitution(subs) => {
            let p = need_printed()?;
            let text: Vec<String> = subs.iter().map(|(n, v)| format!("{n} = {v}")).collect();
            let sub = assignments_in(table, &text.join(", "))?;
            if p.len() != d.len() {
                return ok(
                    false,
                    format!(
                        "the derivation has {} entries, the print {}",
                        d.len(),
                        p.len()
                    ),
                );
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
        Comparison::Holds => {
            let p = need_printed()?;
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
                ok(true, format!("each printed equation is an identity on the derived motions ({} equations)", p.len()))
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
        Comparison::Conditions => {
            let p = need_printed()?;
            // A bijection: each printed condition equals a distinct derived one up to a positive
            // factor.
            let mut used = vec![false; d.len()];
            let mut unmatched = Vec::new();
            for (i, c) in p.iter().enumerate() {
                let hit = (0..d.len()).find(|&j| {
                    !used[j] && entry_agrees(&Comparison::PositiveFactor, d[j], c, symbols)
                });
                match hit {
                    Some(j) => used[j] = true,
                    None => unmatched.push(i),
                }
            }
            if unmatched.is_empty() && used.iter().all(|u| *u) {
                ok(true, format!("the printed conditions ({}) are the derived ones up to factors proved positive", p.len()))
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
        Comparison::Violated(subs) => {
            let text: Vec<String> = subs.iter().map(|(n, v)| format!("{n} = {v}")).collect();
            let sub = assignments_in(table, &text.join(", "))?;
            for (i, c) in d.iter().enumerate() {
                let e = substitute(c, &sub)?;
                if provably_nonpositive(&e, symbols) {
                    return ok(true, format!(
                        "derived condition {} (> 0 needed) is ≤ 0 everywhere after {} (sign machinery)",
                        i + 1,
                        text.join(", ")
                    ));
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
        Comparison::Roots(x) => {
            let p = need_printed()?;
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
        Comparison::Exponents(x) => {
            let p = need_printed()?;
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
        Comparison::Positive => {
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
        Comparison::AsymptoticallyStable { global } => stability_class(&d, *global),
        Comparison::RowSigns(subs) => {
            let p = need_printed()?;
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
        Comparison::Ellipses { vars, centre } => {
            let [e] = d.as_slice() else {
                return Err("`ellipses` needs one derived expression".into());
            };
            ellipses(e, table, symbols, vars, centre)
        }
        Comparison::SupremumBelow => {
            let p = need_printed()?;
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
        Comparison::CertifiedPositive => {
            let Some(Fact::Sampling(s)) = fact else {
                return Err(
                    "`certified positive at every sample` needs a sampling selector".into(),
                );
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
        Comparison::SignPattern => {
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
        Comparison::Domains => {
            let Some(Fact::Domains(dm)) = fact else {
                return Err("`domains` needs the selector `domains`".into());
            };
            if dm.holds {
                ok(true, dm.how.clone())
            } else {
                Err(format!("not every step is decided: {}", dm.how))
            }
        }
        Comparison::BothSigns => {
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
                    format!("{va} < 0 at {a}, but no point with a positive value among {SAMPLES} exact points"),
                ),
                (_, Search::Found(b, vb)) if !vb.is_zero() => ok(
                    false,
                    format!("{} > 0 at {b}, but no point with a negative value among {SAMPLES} exact points", -vb),
                ),
                _ => Err(format!("neither sign found among {SAMPLES} exact points")),
            }
        }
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
