//! The claims file: a paper's formulas and statements as data, one `key: value` per line.
//!
//! ```text
//! # a comment
//! paper: Free and Controlled Motions of an Omniwheel Vehicle
//! source: shared/paper/000_08401f07d5d24000.txt
//! define: A1 = 1 + lambda^2          # the paper's abbreviations, for every claim
//!
//! claim S1.eq3
//! section: 1
//! words: the equations of motion (3)
//! model: omniwheel
//! select: rhs
//! printed_text: \mathbf{A}\dot{\nu}=\Lambda^{-1}\mathbf{a}
//! printed: [nu2*nu3/Lambda, -nu1*nu3/Lambda, 0]
//! compare: equal
//! ```
//!
//! A line that starts with white space continues the value of the line before it (joined with
//! one space). Every error names the file and the line.

use omni_core::algebra::Sign;
use std::fmt;

/// A claims file, parsed.
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimFile {
    /// The paper's title.
    pub paper: String,
    /// Where the transcribed text is.
    pub source: String,
    /// Abbreviations every claim may use (`name = ASCII expression`), in order.
    pub defines: Vec<Definition>,
    /// The claims, in file order.
    pub claims: Vec<Claim>,
}

/// A named abbreviation and the line it is written on.
#[derive(Clone, Debug, PartialEq)]
pub struct Definition {
    /// Its name.
    pub name: String,
    /// Its value, in omni's ASCII syntax.
    pub value: String,
    /// The line of the file.
    pub line: usize,
}

/// How a printed formula is compared with the derived quantity.
#[derive(Clone, Debug, PartialEq)]
pub enum Comparison {
    /// Exact equality, entry by entry.
    Equal,
    /// derived = k · printed with k provably positive under the declared signs.
    PositiveFactor,
    /// derived = k · printed with k a nonzero rational number (an equation `… = 0`).
    ConstantFactor,
    /// Equality after the printed variables are substituted (`x = expr`, in order).
    Substitution(Vec<(String, String)>),
    /// The derived value is positive over the declared domain (and equal to the printed one,
    /// when one is printed).
    Positive,
    /// Stability conditions `e > 0`: each printed one equals a derived one up to a positive
    /// factor, and no derived one is left over.
    Conditions,
    /// Some derived condition `e > 0` is false everywhere after the substitution (an
    /// instability claim).
    Violated(Vec<(String, String)>),
    /// The derived expression vanishes at each printed value of the named variable.
    Roots(String),
    /// The derived and printed expressions have the same exponents in the named variable.
    Exponents(String),
    /// Each printed equation `lhs = rhs` holds on the motions the selector describes.
    Holds,
    /// The linearization is asymptotically stable: every root of det(μA − B) in the open left
    /// half-plane, proved under the declared signs (the selector is
    /// `linearization(…).stability`). With `global`, the claim is of global asymptotic
    /// stability: the linearization can refute it (global implies local) but not prove it.
    AsymptoticallyStable {
        /// Whether the claim is of global asymptotic stability.
        global: bool,
    },
    /// Each row of the derived matrix equals the printed row or its negative, after the
    /// substitution (a sign per row: the sense in which a wheel angle is counted).
    RowSigns(Vec<(String, String)>),
    /// The level sets of the derived quadratic in the two named variables are concentric
    /// ellipses whose centre has the printed coordinate (`x = value`).
    Ellipses {
        /// The two variables of the plane.
        vars: (String, String),
        /// The printed coordinate of the centre.
        centre: (String, String),
    },
    /// The derived supremum (a real algebraic number) is below the printed number.
    SupremumBelow,
    /// Every sign of a sampling is certified positive.
    CertifiedPositive,
    /// The sign pattern of a Hurwitz polynomial along a family: at the witness, and its sign
    /// on the interval over every parameter value.
    SignPattern,
    /// The domains I and II of a family's parameters, as classified.
    Domains,
    /// The derived expression takes both signs at exact points of the declared domain.
    BothSigns,
    /// Not decided by the engine; the claim's `reason` says why.
    Unverifiable,
}

/// One claim of the paper.
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    /// Its id (`S1.A`, `S2.B`, `S3.eq7`, `Fig2`).
    pub id: String,
    /// The section of the paper (`1`, `2`, `3`, or a figure's).
    pub section: String,
    /// What the paper says, in words.
    pub words: String,
    /// The built-in model it is about.
    pub model: Option<String>,
    /// The derived quantity (see `select.rs`).
    pub select: Option<String>,
    /// The formula as printed in the source text, character for character (garbling kept).
    pub printed_text: String,
    /// The printed formula re-typed in omni's ASCII syntax: an expression, `[a, b]` or
    /// `[[a, b], [c, d]]`.
    pub printed: Option<String>,
    /// The comparison.
    pub compare: Comparison,
    /// Symbols the claim introduces, with their signs.
    pub symbols: Vec<(String, Sign)>,
    /// Sign assumptions the text makes for this claim (`rho positive`).
    pub assume: Vec<(String, Sign)>,
    /// Abbreviations of this claim only (`name = expr`), in order, after the file's.
    pub definitions: Vec<Definition>,
    /// Why the claim is not decided (for `compare: unverifiable`).
    pub reason: Option<String>,
    /// The line of its `claim` header.
    pub line: usize,
}

/// A claims file that does not parse: where and what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ClaimError {
    /// The file's name as given.
    pub file: String,
    /// The line (1-based).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ClaimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.file, self.line, self.message)
    }
}

impl std::error::Error for ClaimError {}

/// The printed shape of a value: an expression, a vector or a matrix of entries.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape<T> {
    /// One entry.
    Scalar(T),
    /// A row of entries.
    Vector(Vec<T>),
    /// Rows of entries.
    Matrix(Vec<Vec<T>>),
}

impl<T> Shape<T> {
    /// The entries in reading order.
    pub fn entries(&self) -> Vec<&T> {
        match self {
            Shape::Scalar(x) => vec![x],
            Shape::Vector(v) => v.iter().collect(),
            Shape::Matrix(m) => m.iter().flatten().collect(),
        }
    }

    /// The same shape with each entry mapped (failing on the first error).
    pub fn try_map<U, E>(&self, mut f: impl FnMut(&T) -> Result<U, E>) -> Result<Shape<U>, E> {
        Ok(match self {
            Shape::Scalar(x) => Shape::Scalar(f(x)?),
            Shape::Vector(v) => Shape::Vector(v.iter().map(&mut f).collect::<Result<_, _>>()?),
            Shape::Matrix(m) => Shape::Matrix(
                m.iter()
                    .map(|r| r.iter().map(&mut f).collect::<Result<_, _>>())
                    .collect::<Result<_, _>>()?,
            ),
        })
    }

    /// The dimensions: (0, 0) for a scalar, (1, n) for a vector, (rows, columns) otherwise.
    pub fn dims(&self) -> (usize, usize) {
        match self {
            Shape::Scalar(_) => (0, 0),
            Shape::Vector(v) => (1, v.len()),
            Shape::Matrix(m) => (m.len(), m.first().map_or(0, |r| r.len())),
        }
    }

    /// The dimensions in words (`a scalar`, `a vector of 4 entries`, `a 2 × 2 matrix`), equal
    /// for two shapes exactly when their kinds and dimensions are.
    pub fn dimensions(&self) -> String {
        match self {
            Shape::Scalar(_) => "a scalar".into(),
            Shape::Vector(v) => format!("a vector of {} entries", v.len()),
            Shape::Matrix(m) => {
                let widths: Vec<usize> = m.iter().map(Vec::len).collect();
                match widths.first() {
                    Some(&w) if widths.iter().all(|&x| x == w) => {
                        format!("a {} × {w} matrix", m.len())
                    }
                    _ => format!("a matrix of rows of {widths:?} entries"),
                }
            }
        }
    }

    /// The shape rebuilt from entries in reading order (the same dimensions as `self`).
    pub fn rebuild<U: Clone>(&self, flat: &[U]) -> Shape<U> {
        match self {
            Shape::Scalar(_) => Shape::Scalar(flat[0].clone()),
            Shape::Vector(_) => Shape::Vector(flat.to_vec()),
            Shape::Matrix(m) => {
                let mut k = 0;
                Shape::Matrix(
                    m.iter()
                        .map(|r| {
                            let row = flat[k..k + r.len()].to_vec();
                            k += r.len();
                            row
                        })
                        .collect(),
                )
            }
        }
    }
}

/// Splits `text` at the separator `sep` outside brackets and parentheses; `None` when the
/// brackets do not balance.
pub fn split_top(text: &str, sep: char) -> Option<Vec<String>> {
    let mut out = Vec::new();
    let mut depth: i64 = 0;
    let mut cur = String::new();
    for ch in text.chars() {
        match ch {
            '(' | '[' => depth += 1,
            ')' | ']' => {
                depth -= 1;
                if depth < 0 {
                    return None;
                }
            }
            _ => {}
        }
        if ch == sep && depth == 0 {
            out.push(cur.trim().to_string());
            cur.clear();
        } else {
            cur.push(ch);
        }
    }
    if depth != 0 {
        return None;
    }
    out.push(cur.trim().to_string());
    Some(out)
}

/// The bracket structure of a printed value: `[[a, b], [c, d]]`, `[a, b]` or `a`.
pub fn parse_shape(text: &str) -> Result<Shape<String>, String> {
    let t = text.trim();
    let inner = |s: &str| -> Option<String> {
        let s = s.trim();
        (s.starts_with('[') && s.ends_with(']')).then(|| s[1..s.len() - 1].to_string())
    };
    let unbalanced = || "the brackets of the printed value do not balance".to_string();
    if split_top(t, ',').is_none() {
        return Err(unbalanced());
    }
    let Some(body) = inner(t) else {
        if t.is_empty() {
            return Err("the printed value is empty".into());
        }
        if t.contains('[') || t.contains(']') {
            return Err("a printed scalar contains a bracket".into());
        }
        return Ok(Shape::Scalar(t.to_string()));
    };
    // `[a, b]` is a vector only when its brackets close at the very end.
    if split_top(&body, ',').is_none() {
        return Err(unbalanced());
    }
    let items = split_top(&body, ',').ok_or_else(unbalanced)?;
    if items.iter().any(|i| i.is_empty()) {
        return Err("an empty entry in the printed value".into());
    }
    if items.iter().all(|i| i.starts_with('[')) {
        let rows: Vec<Vec<String>> = items
            .iter()
            .map(|r| {
                let b = inner(r).ok_or_else(unbalanced)?;
                let cells = split_top(&b, ',').ok_or_else(unbalanced)?;
                if cells.iter().any(|c| c.is_empty() || c.contains('[')) {
                    return Err("a matrix entry is empty or nested".to_string());
                }
                Ok(cells)
            })
            .collect::<Result<_, String>>()?;
        let n = rows[0].len();
        if rows.iter().any(|r| r.len() != n) {
            return Err("the rows of the printed matrix have different lengths".into());
        }
        return Ok(Shape::Matrix(rows));
    }
    if items.iter().any(|i| i.contains('[')) {
        return Err("a vector entry contains a bracket (a matrix needs every row in [ ])".into());
    }
    Ok(Shape::Vector(items))
}

fn sign_word(w: &str) -> Option<Sign> {
    match w {
        "real" => Some(Sign::Real),
        "nonzero" => Some(Sign::NonZero),
        "positive" => Some(Sign::Positive),
        _ => None,
    }
}

fn is_name(s: &str) -> bool {
    let mut c = s.chars();
    matches!(c.next(), Some(ch) if ch.is_ascii_alphabetic() || ch == '_')
        && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
}

fn assignments(text: &str) -> Result<Vec<(String, String)>, String> {
    let parts = split_top(text, ',').ok_or("the parentheses do not balance")?;
    parts
        .iter()
        .map(|p| {
            let (n, v) = p
                .split_once('=')
                .ok_or_else(|| format!("`{p}` is not `name = expression`"))?;
            let (n, v) = (n.trim(), v.trim());
            if !(is_name(n) || n.starts_with("dot(") && n.ends_with(')')) {
                return Err(format!("`{n}` is not a name"));
            }
            if v.is_empty() {
                return Err(format!("`{n} =` has no value"));
            }
            Ok((n.to_string(), v.to_string()))
        })
        .collect()
}

/// How a comparison's keyword is followed in a claims file.
enum Reading {
    /// The keyword is the whole text.
    Alone(Comparison),
    /// The keyword, then its arguments in parentheses (`roots in (omega)`): their form as the
    /// list of comparisons shows it (`x`), and their reader.
    Arguments(&'static str, fn(&str) -> Result<Comparison, String>),
    /// The keyword, then the rest of the text (`ellipses in (x, y) centred on (x = e)`): its
    /// form as the list shows it, and its reader.
    Rest(&'static str, fn(&str) -> Result<Comparison, String>),
}

/// Every comparison a claims file names, by its keyword, with how the rest of the text is
/// read. No text matches two entries (no keyword begins with a keyword that is followed by
/// more), so their order decides nothing; the list of comparisons an unknown one is answered
/// with is this table's. A new comparison is its variant of [`Comparison`], one entry here, one
/// line of the dispatch of `compare::judge` and its function in `compare/`.
const COMPARISONS: &[(&str, Reading)] = &[
    ("equal", Reading::Alone(Comparison::Equal)),
    (
        "equal up to a positive factor",
        Reading::Alone(Comparison::PositiveFactor),
    ),
    (
        "equal up to a constant factor",
        Reading::Alone(Comparison::ConstantFactor),
    ),
    (
        "equal after substitution",
        Reading::Arguments("x = e, ...", |a| {
            Ok(Comparison::Substitution(assignments(a)?))
        }),
    ),
    (
        "equal up to a sign per row after substitution",
        Reading::Arguments("x = e, ...", |a| Ok(Comparison::RowSigns(assignments(a)?))),
    ),
    ("positive", Reading::Alone(Comparison::Positive)),
    ("conditions", Reading::Alone(Comparison::Conditions)),
    (
        "violated after substitution",
        Reading::Arguments("x = e, ...", |a| Ok(Comparison::Violated(assignments(a)?))),
    ),
    (
        "roots in",
        Reading::Arguments("x", |v| Ok(Comparison::Roots(variable(v)?))),
    ),
    (
        "exponents in",
        Reading::Arguments("x", |v| Ok(Comparison::Exponents(variable(v)?))),
    ),
    ("holds", Reading::Alone(Comparison::Holds)),
    (
        "asymptotically stable",
        Reading::Alone(Comparison::AsymptoticallyStable { global: false }),
    ),
    (
        "globally asymptotically stable",
        Reading::Alone(Comparison::AsymptoticallyStable { global: true }),
    ),
    (
        "ellipses in",
        Reading::Rest(" (x, y) centred on (x = e)", ellipses),
    ),
    ("supremum below", Reading::Alone(Comparison::SupremumBelow)),
    (
        "certified positive at every sample",
        Reading::Alone(Comparison::CertifiedPositive),
    ),
    ("sign pattern", Reading::Alone(Comparison::SignPattern)),
    ("domains", Reading::Alone(Comparison::Domains)),
    ("takes both signs", Reading::Alone(Comparison::BothSigns)),
    ("unverifiable", Reading::Alone(Comparison::Unverifiable)),
];

/// The argument of `roots in (x)` and `exponents in (x)`: a variable's name.
fn variable(v: &str) -> Result<String, String> {
    if !is_name(v) {
        return Err(format!("`{v}` is not a variable name"));
    }
    Ok(v.to_string())
}

/// The rest of `ellipses in (x, y) centred on (x = value)`, after `ellipses in`.
fn ellipses(rest: &str) -> Result<Comparison, String> {
    let (vars, centre) = rest
        .split_once("centred on")
        .ok_or("ellipses in (x, y) centred on (x = value)")?;
    let strip = |s: &str| -> Option<String> {
        s.trim()
            .strip_prefix('(')
            .and_then(|r| r.strip_suffix(')'))
            .map(|r| r.trim().to_string())
    };
    let vars = strip(vars).ok_or("ellipses in (x, y) centred on (x = value)")?;
    let (x, y) = vars.split_once(',').ok_or("ellipses in (x, y)")?;
    let centre = strip(centre).ok_or("centred on (x = value)")?;
    let c = assignments(&centre)?;
    let [c] = c.as_slice() else {
        return Err("centred on (x = value): one coordinate".into());
    };
    let (x, y) = (x.trim(), y.trim());
    if !is_name(x) || !is_name(y) {
        return Err(format!("`{vars}` are not two variable names"));
    }
    Ok(Comparison::Ellipses {
        vars: (x.to_string(), y.to_string()),
        centre: c.clone(),
    })
}

/// The comparison a `compare:` value names, read by its entry of [`COMPARISONS`].
fn comparison(text: &str) -> Result<Comparison, String> {
    let t = text.trim();
    for (keyword, reading) in COMPARISONS {
        match reading {
            Reading::Alone(c) if t == *keyword => return Ok(c.clone()),
            Reading::Alone(_) => {}
            Reading::Arguments(_, read) => {
                let arguments = t
                    .strip_prefix(keyword)
                    .map(str::trim)
                    .and_then(|r| r.strip_prefix('('))
                    .and_then(|r| r.strip_suffix(')'));
                if let Some(a) = arguments {
                    return read(a);
                }
            }
            Reading::Rest(_, read) => {
                if let Some(rest) = t.strip_prefix(keyword) {
                    return read(rest);
                }
            }
        }
    }
    let known: Vec<String> = COMPARISONS
        .iter()
        .map(|(keyword, reading)| match reading {
            Reading::Alone(_) => keyword.to_string(),
            Reading::Arguments(form, _) => format!("{keyword} ({form})"),
            Reading::Rest(form, _) => format!("{keyword}{form}"),
        })
        .collect();
    Err(format!("unknown comparison `{t}` ({})", known.join(", ")))
}

fn definition(text: &str, line: usize) -> Result<Definition, String> {
    let (n, v) = text
        .split_once('=')
        .ok_or_else(|| format!("`{}` is not `name = expression`", text.trim()))?;
    let (n, v) = (n.trim(), v.trim());
    if !is_name(n) {
        return Err(format!("`{n}` is not a name"));
    }
    if v.is_empty() {
        return Err(format!("`{n} =` has no value"));
    }
    Ok(Definition {
        name: n.to_string(),
        value: v.to_string(),
        line,
    })
}

fn signed_names(text: &str) -> Result<Vec<(String, Sign)>, String> {
    text.split(',')
        .map(|p| {
            let w: Vec<&str> = p.split_whitespace().collect();
            match w.as_slice() {
                [n, s] if is_name(n) => sign_word(s)
                    .map(|s| (n.to_string(), s))
                    .ok_or_else(|| format!("`{s}` is not a sign (real, nonzero, positive)")),
                _ => Err(format!("`{}` is not `name sign`", p.trim())),
            }
        })
        .collect()
}

/// Logical lines: (line number of the key, text), continuation lines joined.
fn logical_lines(text: &str) -> Vec<(usize, String)> {
    let mut out: Vec<(usize, String)> = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        if raw.starts_with(' ') || raw.starts_with('\t') {
            if let Some(last) = out.last_mut() {
                last.1.push(' ');
                last.1.push_str(trimmed);
                continue;
            }
        }
        out.push((line, raw.trim_end().to_string()));
    }
    out
}

/// Whether a claim with this comparison may print no formula (the derivation alone decides it).
fn print_optional(c: &Comparison) -> bool {
    matches!(
        c,
        Comparison::Positive
            | Comparison::Violated(_)
            | Comparison::AsymptoticallyStable { .. }
            | Comparison::Ellipses { .. }
            | Comparison::CertifiedPositive
            | Comparison::SignPattern
            | Comparison::Domains
            | Comparison::BothSigns
    )
}

/// The keys a claim gives at most once.
const ONCE: [&str; 9] = [
    "section",
    "words",
    "model",
    "select",
    "printed_text",
    "printed",
    "compare",
    "reason",
    "assume",
];

/// The claim a header `claim ID` begins: only its id (letters, digits, `.`, `_`, `-`) and the
/// line.
fn header(id: &str, line: usize) -> Result<Claim, String> {
    let id = id.trim();
    let ok = !id.is_empty()
        && id
            .chars()
            .all(|ch| ch.is_ascii_alphanumeric() || "._-".contains(ch));
    if !ok {
        return Err(format!("`{id}` is not a claim id (letters, digits, . _ -)"));
    }
    Ok(Claim {
        id: id.to_string(),
        section: String::new(),
        words: String::new(),
        model: None,
        select: None,
        printed_text: String::new(),
        printed: None,
        compare: Comparison::Unverifiable,
        symbols: Vec::new(),
        assume: Vec::new(),
        definitions: Vec::new(),
        reason: None,
        line,
    })
}

/// A key before the first claim (on `line`): the paper, its source, an abbreviation.
fn file_key(out: &mut ClaimFile, key: &str, value: String, line: usize) -> Result<(), String> {
    match key {
        "paper" => out.paper = value,
        "source" => out.source = value,
        "define" => out.defines.push(definition(&value, line)?),
        _ => {
            return Err(format!(
                "`{key}` before the first claim (paper, source, define)"
            ))
        }
    }
    Ok(())
}

/// A key of the claim `c` (on `line`): given once when it is one of [`ONCE`] (`seen` holds
/// those given so far), with a value (but `printed_text`).
fn claim_key(
    c: &mut Claim,
    seen: &mut Vec<&'static str>,
    key: &str,
    value: String,
    line: usize,
) -> Result<(), String> {
    if let Some(k) = ONCE.iter().find(|k| **k == key) {
        if seen.contains(k) {
            return Err(format!("`{key}` is given twice in claim {}", c.id));
        }
        seen.push(k);
    }
    if value.is_empty() && key != "printed_text" {
        return Err(format!("`{key}` has no value"));
    }
    match key {
        "section" => c.section = value,
        "words" => c.words = value,
        "model" => c.model = Some(value),
        "select" => c.select = Some(value),
        "printed_text" => c.printed_text = value,
        "printed" => {
            parse_shape(&value)?;
            c.printed = Some(value)
        }
        "compare" => c.compare = comparison(&value)?,
        "symbols" => c.symbols.extend(signed_names(&value)?),
        "assume" => c.assume = signed_names(&value)?,
        "where" => c.definitions.push(definition(&value, line)?),
        "reason" => c.reason = Some(value),
        _ => {
            return Err(format!(
                "unknown key `{key}` (section, words, model, select, printed_text, printed, \
                 compare, symbols, assume, where, reason)"
            ))
        }
    }
    Ok(())
}

/// The parser's state: the file read so far, the claim being read and the keys it has given
/// that are allowed once.
struct Reader<'a> {
    /// The file's name, for the errors.
    file: &'a str,
    /// The file read so far (its finished claims).
    out: ClaimFile,
    /// The claim being read.
    current: Option<Claim>,
    /// The keys of [`ONCE`] the current claim has given.
    seen: Vec<&'static str>,
}

impl Reader<'_> {
    /// An error at `line` of the file.
    fn err(&self, line: usize, message: String) -> ClaimError {
        ClaimError {
            file: self.file.to_string(),
            line,
            message,
        }
    }

    /// Ends the current claim: every key it needs is given and its id is new.
    fn finish(&mut self) -> Result<(), ClaimError> {
        let Some(c) = self.current.take() else {
            return Ok(());
        };
        let need = |ok: bool, what: &str| {
            if ok {
                Ok(())
            } else {
                Err(self.err(c.line, format!("claim {} has no `{what}`", c.id)))
            }
        };
        need(!c.section.is_empty(), "section")?;
        need(!c.words.is_empty(), "words")?;
        if c.compare == Comparison::Unverifiable {
            need(c.reason.is_some(), "reason")?;
        } else {
            need(c.model.is_some(), "model")?;
            need(c.select.is_some(), "select")?;
            need(print_optional(&c.compare) || c.printed.is_some(), "printed")?;
        }
        if self.out.claims.iter().any(|d| d.id == c.id) {
            return Err(self.err(c.line, format!("claim {} is defined twice", c.id)));
        }
        self.out.claims.push(c);
        Ok(())
    }

    /// A logical line of the file: a claim's header (the claim before it ends), or a
    /// `key: value` of the file or of the current claim.
    fn line(&mut self, line: usize, text: &str) -> Result<(), ClaimError> {
        if let Some(id) = text.strip_prefix("claim ") {
            self.finish()?;
            self.current = Some(header(id, line).map_err(|m| self.err(line, m))?);
            self.seen.clear();
            return Ok(());
        }
        let Some((key, value)) = text.split_once(':') else {
            return Err(self.err(
                line,
                format!("`{}` is neither `claim ID` nor `key: value`", text.trim()),
            ));
        };
        let (key, value) = (key.trim(), value.trim().to_string());
        let read = match self.current.as_mut() {
            None => file_key(&mut self.out, key, value, line),
            Some(c) => claim_key(c, &mut self.seen, key, value, line),
        };
        read.map_err(|m| self.err(line, m))
    }
}

/// Parses a claims file; `file` names it in errors.
pub fn parse(file: &str, text: &str) -> Result<ClaimFile, ClaimError> {
    let mut r = Reader {
        file,
        out: ClaimFile {
            paper: String::new(),
            source: String::new(),
            defines: Vec::new(),
            claims: Vec::new(),
        },
        current: None,
        seen: Vec::new(),
    };
    for (line, text) in logical_lines(text) {
        r.line(line, &text)?;
    }
    r.finish()?;
    if r.out.claims.is_empty() {
        return Err(r.err(1, "the file has no claim".into()));
    }
    Ok(r.out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every comparison of the table is read back from its keyword (with arguments where it
    /// takes them), and the list an unknown comparison is answered with names every one.
    #[test]
    fn every_comparison_reads_back_and_is_listed_for_an_unknown_one() {
        let Err(unknown) = comparison("roughly") else {
            panic!("`roughly` is no comparison")
        };
        for (keyword, reading) in COMPARISONS {
            assert!(
                unknown.contains(keyword),
                "{keyword} is not listed: {unknown}"
            );
            let text = match reading {
                Reading::Alone(c) => {
                    assert_eq!(comparison(keyword).as_ref(), Ok(c), "{keyword}");
                    continue;
                }
                Reading::Arguments(form, _) => format!("{keyword} ({})", form.replace(", ...", "")),
                Reading::Rest(form, _) => format!("{keyword}{form}"),
            };
            let text = text.replace("x = e", "x = 1");
            assert!(comparison(&text).is_ok(), "{text}: {:?}", comparison(&text));
        }
        // The two stability comparisons were once missing from the list.
        assert!(
            unknown.contains("globally asymptotically stable"),
            "{unknown}"
        );
    }
}
