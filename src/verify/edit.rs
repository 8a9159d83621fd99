//! The search for the smallest change to a printed formula that makes it agree with the
//! derivation: one edit of a kind a typesetter or a slip makes (a sign, a number, an exponent,
//! a lost dot, a missing or extra factor, a symbol rescaled throughout, two entries swapped),
//! each candidate checked exactly by the claim's own comparison. Nothing here knows a
//! correction: candidates are generated from the printed text alone.

/// One candidate change.
#[derive(Clone, Debug, PartialEq)]
pub struct Edit {
    /// What was changed, in words (ASCII formulas).
    pub description: String,
    /// The new texts: (target index, text).
    pub texts: Vec<(usize, String)>,
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    Num(String),
    Op(char),
}

/// Tokens with their byte ranges.
fn tokens(s: &str) -> Vec<(Tok, usize, usize)> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i] as char;
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_alphabetic() || c == '_' {
            let j = (i..b.len())
                .find(|&j| !((b[j] as char).is_ascii_alphanumeric() || b[j] == b'_'))
                .unwrap_or(b.len());
            out.push((Tok::Ident(s[i..j].to_string()), i, j));
            i = j;
        } else if c.is_ascii_digit() {
            let j = (i..b.len())
                .find(|&j| !((b[j] as char).is_ascii_digit() || b[j] == b'.'))
                .unwrap_or(b.len());
            out.push((Tok::Num(s[i..j].to_string()), i, j));
            i = j;
        } else {
            out.push((Tok::Op(c), i, i + c.len_utf8()));
            i += c.len_utf8();
        }
    }
    out
}

/// The term of `s` that starts at byte `p`: up to the next sign, comma, `=` or closing
/// parenthesis at its own depth (for the descriptions).
fn term_at(s: &str, p: usize) -> String {
    let mut depth = 0i32;
    let mut end = s.len();
    for (i, c) in s[p..].char_indices() {
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' if depth == 0 => {
                end = p + i;
                break;
            }
            ')' | ']' => depth -= 1,
            '+' | '-' | ',' | '='
                if depth == 0
                    && i > 0
                    && !s[..p + i].trim_end().ends_with(['^', '*', '/', '(']) =>
            {
                end = p + i;
                break;
            }
            _ => {}
        }
    }
    s[p..end].trim().to_string()
}

fn splice(s: &str, from: usize, to: usize, with: &str) -> String {
    format!("{}{}{}", &s[..from], with, &s[to..])
}

/// Whether the token ends an operand (so a following `+`/`-` is binary).
fn ends_operand(t: &Tok) -> bool {
    matches!(t, Tok::Ident(_) | Tok::Num(_) | Tok::Op(')'))
}

/// The factors tried for a missing or extra factor: each name to the powers 1, −1, 2, −2.
pub fn factor_forms(names: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    for n in names {
        for p in ["", "^(-1)", "^2", "^(-2)"] {
            out.push(format!("{n}{p}"));
        }
    }
    out
}

/// An edit of one text: what was changed, in words, and the new text.
type Change = (String, String);

/// A printed text read for edits: its tokens and where its terms start.
struct Printed<'a> {
    /// The text.
    s: &'a str,
    /// Its tokens with their byte ranges.
    toks: Vec<(Tok, usize, usize)>,
    /// The byte offsets where its terms start.
    starts: Vec<usize>,
}

impl<'a> Printed<'a> {
    /// The text tokenized, with its term starts: the text's start, after `(`, `=`, `,` and
    /// before a binary sign.
    fn new(s: &'a str) -> Self {
        let toks = tokens(s);
        let mut p = Printed {
            s,
            starts: vec![toks.first().map_or(0, |x| x.1)],
            toks,
        };
        for (k, (tok, _, _)) in p.toks.iter().enumerate() {
            if let Tok::Op(c) = tok {
                let after = p.toks.get(k + 1).map(|n| n.1);
                if matches!(c, '(' | '=') {
                    p.starts.extend(after);
                }
                if matches!(c, '+' | '-') && p.prev(k).is_some_and(ends_operand) {
                    p.starts.extend(after);
                }
            }
        }
        p
    }

    /// The token before token `k`.
    fn prev(&self, k: usize) -> Option<&Tok> {
        if k == 0 {
            None
        } else {
            Some(&self.toks[k - 1].0)
        }
    }

    /// Whether token `k` is the operator `c`.
    fn is_op(&self, k: usize, c: char) -> bool {
        matches!(self.toks.get(k), Some((Tok::Op(x), _, _)) if *x == c)
    }

    /// 1. Signs: a binary sign flipped, a unary minus dropped or added.
    fn signs(&self, out: &mut Vec<Change>) {
        let s = self.s;
        for (k, (tok, a, b)) in self.toks.iter().enumerate() {
            if let Tok::Op(c @ ('+' | '-')) = tok {
                let binary = self.prev(k).is_some_and(ends_operand);
                if binary {
                    let o = if *c == '+' { "-" } else { "+" };
                    out.push((
                        format!("the sign before `{}`: {c} → {o}", term_at(s, *b)),
                        splice(s, *a, *b, o),
                    ));
                } else if *c == '-' && !matches!(self.prev(k), Some(Tok::Op('^'))) {
                    out.push((
                        format!("the minus before `{}` dropped", term_at(s, *b)),
                        splice(s, *a, *b, ""),
                    ));
                }
            }
        }
        for &p in &self.starts {
            if !s[p..].starts_with('-') {
                out.push((
                    format!("a minus before `{}`", term_at(s, p)),
                    splice(s, p, p, "-"),
                ));
            }
        }
    }

    /// 2. Numbers (not exponents): N → N ± 1, 2N, N/2.
    fn numbers(&self, out: &mut Vec<Change>) {
        let toks = &self.toks;
        for (k, (tok, a, b)) in toks.iter().enumerate() {
            if let Tok::Num(n) = tok {
                let in_exponent = matches!(self.prev(k), Some(Tok::Op('^')))
                    || (k >= 2 && matches!(toks[k - 2].0, Tok::Op('^')))
                    || (k >= 3 && matches!(toks[k - 3].0, Tok::Op('^')));
                let Ok(v) = n.parse::<i64>() else { continue };
                if in_exponent {
                    continue;
                }
                // Checked: a printed integer near i64::MAX has no N + 1 or 2N among the edits.
                let mut alts: Vec<i64> = [v.checked_add(1), v.checked_mul(2)]
                    .into_iter()
                    .flatten()
                    .collect();
                if v > 1 {
                    alts.push(v - 1);
                }
                if v % 2 == 0 && v > 0 {
                    alts.push(v / 2);
                }
                for w in alts {
                    out.push((
                        format!("the number {v} → {w}"),
                        splice(self.s, *a, *b, &w.to_string()),
                    ));
                }
            }
        }
    }

    /// The integer exponent after the `^` at token `k` (`^N`, `^-N`, `^(N)`, `^(-N)`) and the
    /// byte where it ends.
    fn exponent_after(&self, k: usize) -> Option<(i64, usize)> {
        let (value, end) = match &self.toks[k + 1..] {
            [(Tok::Num(n), _, e), ..] => (n.parse::<i64>().ok(), *e),
            [(Tok::Op('-'), _, _), (Tok::Num(n), _, e), ..] => {
                (n.parse::<i64>().ok().map(|x| -x), *e)
            }
            [(Tok::Op('('), _, _), (Tok::Op('-'), _, _), (Tok::Num(n), _, _), (Tok::Op(')'), _, e), ..] => {
                (n.parse::<i64>().ok().map(|x| -x), *e)
            }
            [(Tok::Op('('), _, _), (Tok::Num(n), _, _), (Tok::Op(')'), _, e), ..] => {
                (n.parse::<i64>().ok(), *e)
            }
            _ => (None, 0),
        };
        value.map(|v| (v, end))
    }

    /// 3. Exponents: ^N changed or dropped.
    fn exponents(&self, out: &mut Vec<Change>) {
        for (k, (tok, a, _)) in self.toks.iter().enumerate() {
            if *tok != Tok::Op('^') {
                continue;
            }
            let Some((v, end)) = self.exponent_after(k) else {
                continue;
            };
            out.push((
                format!("the exponent {v} dropped"),
                splice(self.s, *a, end, ""),
            ));
            for w in [-3i64, -2, -1, 2, 3, 4] {
                if w != v {
                    out.push((
                        format!("the exponent {v} → {w}"),
                        splice(self.s, *a, end, &format!("^({w})")),
                    ));
                }
            }
        }
    }

    /// The text of the atom that ends at token k: an identifier, or a call or parenthesis
    /// with the name before it.
    fn atom_text(&self, k: usize) -> String {
        let toks = &self.toks;
        let end = toks[k].2;
        let mut j = k;
        if toks[k].0 == Tok::Op(')') {
            let mut depth = 0i32;
            loop {
                match toks[j].0 {
                    Tok::Op(')') => depth += 1,
                    Tok::Op('(') => depth -= 1,
                    _ => {}
                }
                if depth == 0 || j == 0 {
                    break;
                }
                j -= 1;
            }
            if j > 0 && matches!(toks[j - 1].0, Tok::Ident(_)) {
                j -= 1;
            }
        }
        self.s[toks[j].1..end].chars().take(40).collect()
    }

    /// 3. Exponents: ^2 or ^(-1) added after an atom (not a function's name).
    fn added_exponents(&self, functions: &[&str], out: &mut Vec<Change>) {
        for (k, (tok, _, b)) in self.toks.iter().enumerate() {
            let atom = match tok {
                Tok::Ident(n) => !functions.contains(&n.as_str()),
                Tok::Op(')') => true,
                _ => false,
            };
            if atom && !self.is_op(k + 1, '^') && !self.is_op(k + 1, '(') {
                for (w, text) in [(2, "^2"), (-1, "^(-1)")] {
                    out.push((
                        format!("the exponent {w} added to `{}`", self.atom_text(k)),
                        splice(self.s, *b, *b, text),
                    ));
                }
            }
        }
    }

    /// 4. A lost dot: a coordinate read as its velocity.
    fn lost_dots(&self, coordinates: &[String], out: &mut Vec<Change>) {
        let toks = &self.toks;
        for (k, (tok, a, b)) in toks.iter().enumerate() {
            if let Tok::Ident(n) = tok {
                let inside_dot =
                    k >= 2 && matches!(&toks[k - 2].0, Tok::Ident(d) if d == "dot" || d == "ddot");
                if coordinates.contains(n) && !inside_dot {
                    out.push((
                        format!("`{n}` → `dot({n})` (a lost dot)"),
                        splice(self.s, *a, *b, &format!("dot({n})")),
                    ));
                }
            }
        }
    }

    /// The end of the atom that starts with the identifier at token `k`, with its exponent
    /// (`None` when a `^` is followed by neither a number nor a parenthesis).
    fn atom_end(&self, k: usize) -> Option<usize> {
        let toks = &self.toks;
        let mut end = toks[k].2;
        let mut j = k + 1;
        if matches!(toks.get(j), Some((Tok::Op('^'), _, _))) {
            j += 1;
            match toks.get(j) {
                Some((Tok::Num(_), _, e)) => end = *e,
                Some((Tok::Op('('), _, _)) => {
                    while j < toks.len() && toks[j].0 != Tok::Op(')') {
                        j += 1;
                    }
                    if j < toks.len() {
                        end = toks[j].2;
                    }
                }
                _ => return None,
            }
        }
        Some(end)
    }

    /// 5. An extra factor: a symbol with its exponent removed from a product.
    fn extra_factors(&self, functions: &[&str], out: &mut Vec<Change>) {
        let (s, toks) = (self.s, &self.toks);
        for (k, (tok, a, _)) in toks.iter().enumerate() {
            let Tok::Ident(n) = tok else { continue };
            if functions.contains(&n.as_str()) || self.is_op(k + 1, '(') {
                continue;
            }
            let Some(end) = self.atom_end(k) else {
                continue;
            };
            match self.prev(k) {
                Some(Tok::Op('*' | '/')) => {
                    let op = toks[k - 1].1;
                    out.push((
                        format!("an extra factor `{}`", &s[*a..end]),
                        splice(s, op, end, ""),
                    ));
                }
                _ => {
                    let after = toks.iter().find(|x| x.1 >= end);
                    if let Some((Tok::Op('*'), _, e)) = after {
                        out.push((
                            format!("an extra factor `{}`", &s[*a..end]),
                            splice(s, *a, *e, ""),
                        ));
                    }
                }
            }
        }
    }

    /// 6. A missing factor of the whole formula, then of one term.
    fn missing_factors(&self, factors: &[String], out: &mut Vec<Change>) {
        let s = self.s;
        for f in factors {
            out.push((format!("a missing factor {f}"), format!("({s})*{f}")));
        }
        for &p in &self.starts {
            for f in factors {
                out.push((
                    format!("a missing factor {f} in the term `{}`", term_at(s, p)),
                    splice(s, p, p, &format!("{f}*")),
                ));
            }
        }
    }
}

/// Single-target edits of `s` (target index `t`), cheapest kinds first.
pub fn edits_of(
    t: usize,
    s: &str,
    factors: &[String],
    coordinates: &[String],
    functions: &[&str],
) -> Vec<Edit> {
    let p = Printed::new(s);
    let mut out: Vec<Change> = Vec::new();
    p.signs(&mut out);
    p.numbers(&mut out);
    p.exponents(&mut out);
    p.added_exponents(functions, &mut out);
    p.lost_dots(coordinates, &mut out);
    p.extra_factors(functions, &mut out);
    p.missing_factors(factors, &mut out);
    out.into_iter()
        .map(|(description, text)| Edit {
            description,
            texts: vec![(t, text)],
        })
        .collect()
}

/// Edits that change every target at once: one symbol read as the symbol times a factor
/// throughout.
pub fn rescalings(targets: &[String], names: &[String], factors: &[String]) -> Vec<Edit> {
    let mut out = Vec::new();
    for n in names {
        if !targets
            .iter()
            .any(|t| tokens(t).iter().any(|x| x.0 == Tok::Ident(n.clone())))
        {
            continue;
        }
        for f in factors {
            if f == n || f.starts_with(&format!("{n}^")) {
                continue;
            }
            let texts = targets
                .iter()
                .enumerate()
                .map(|(i, t)| {
                    let mut s = t.clone();
                    for (tok, a, b) in tokens(t).into_iter().rev() {
                        if tok == Tok::Ident(n.clone()) {
                            s = splice(&s, a, b, &format!("({n}*{f})"));
                        }
                    }
                    (i, s)
                })
                .collect();
            out.push(Edit {
                description: format!("`{n}` read as `{n}*{f}` throughout"),
                texts,
            });
        }
    }
    out
}

/// Swaps of two entries.
pub fn swaps(entries: &[String]) -> Vec<Edit> {
    let mut out = Vec::new();
    for i in 0..entries.len() {
        for j in i + 1..entries.len() {
            if entries[i] != entries[j] {
                out.push(Edit {
                    description: format!("entries {} and {} swapped", i + 1, j + 1),
                    texts: vec![(i, entries[j].clone()), (j, entries[i].clone())],
                });
            }
        }
    }
    out
}
