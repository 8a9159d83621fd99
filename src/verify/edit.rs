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

/// Single-target edits of `s` (target index `t`), cheapest kinds first.
pub fn edits_of(
    t: usize,
    s: &str,
    factors: &[String],
    coordinates: &[String],
    functions: &[&str],
) -> Vec<Edit> {
    let toks = tokens(s);
    let mut out: Vec<Edit> = Vec::new();
    let mut push = |d: String, text: String| {
        out.push(Edit {
            description: d,
            texts: vec![(t, text)],
        })
    };
    let prev = |k: usize| if k == 0 { None } else { Some(&toks[k - 1].0) };
    // Term starts: the text's start, after `(`, `=`, `,` and before a binary sign.
    let mut starts: Vec<usize> = vec![toks.first().map_or(0, |x| x.1)];
    for (k, (tok, _, _)) in toks.iter().enumerate() {
        if let Tok::Op(c) = tok {
            if matches!(c, '(' | '=') {
                if let Some(n) = toks.get(k + 1) {
                    starts.push(n.1);
                }
            }
            if matches!(c, '+' | '-') && prev(k).is_some_and(ends_operand) {
                if let Some(n) = toks.get(k + 1) {
                    starts.push(n.1);
                }
            }
        }
    }
    // 1. Signs: a binary sign flipped, a unary minus dropped or added.
    for (k, (tok, a, b)) in toks.iter().enumerate() {
        if let Tok::Op(c @ ('+' | '-')) = tok {
            let binary = prev(k).is_some_and(ends_operand);
            if binary {
                let o = if *c == '+' { "-" } else { "+" };
                push(
                    format!("the sign before `{}`: {c} → {o}", term_at(s, *b)),
                    splice(s, *a, *b, o),
                );
            } else if *c == '-' && !matches!(prev(k), Some(Tok::Op('^'))) {
                push(
                    format!("the minus before `{}` dropped", term_at(s, *b)),
                    splice(s, *a, *b, ""),
                );
            }
        }
    }
    for &p in &starts {
        if !s[p..].starts_with('-') {
            push(
                format!("a minus before `{}`", term_at(s, p)),
                splice(s, p, p, "-"),
            );
        }
    }
    // 2. Numbers (not exponents): N → N ± 1, 2N, N/2.
    for (k, (tok, a, b)) in toks.iter().enumerate() {
        if let Tok::Num(n) = tok {
            let in_exponent = matches!(prev(k), Some(Tok::Op('^')))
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
                push(
                    format!("the number {v} → {w}"),
                    splice(s, *a, *b, &w.to_string()),
                );
            }
        }
    }
    // 3. Exponents: ^N changed or dropped; ^2 or ^(-1) added after an atom.
    for (k, (tok, a, _)) in toks.iter().enumerate() {
        if *tok != Tok::Op('^') {
            continue;
        }
        // ^N, ^-N, ^(N), ^(-N)
        let rest = &toks[k + 1..];
        let (value, end) = match rest {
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
        let Some(v) = value else { continue };
        push(format!("the exponent {v} dropped"), splice(s, *a, end, ""));
        for w in [-3i64, -2, -1, 2, 3, 4] {
            if w != v {
                push(
                    format!("the exponent {v} → {w}"),
                    splice(s, *a, end, &format!("^({w})")),
                );
            }
        }
    }
    // The text of the atom that ends at token k: an identifier, or a call or parenthesis
    // with the name before it.
    let atom_text = |k: usize| -> String {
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
        s[toks[j].1..end].chars().take(40).collect()
    };
    for (k, (tok, _, b)) in toks.iter().enumerate() {
        let atom = match tok {
            Tok::Ident(n) => !functions.contains(&n.as_str()),
            Tok::Op(')') => true,
            _ => false,
        };
        let next_is = |c: char| matches!(toks.get(k + 1), Some((Tok::Op(x), _, _)) if *x == c);
        if atom && !next_is('^') && !next_is('(') {
            for (w, text) in [(2, "^2"), (-1, "^(-1)")] {
                push(
                    format!("the exponent {w} added to `{}`", atom_text(k)),
                    splice(s, *b, *b, text),
                );
            }
        }
    }
    // 4. A lost dot: a coordinate read as its velocity.
    for (k, (tok, a, b)) in toks.iter().enumerate() {
        if let Tok::Ident(n) = tok {
            let inside_dot =
                k >= 2 && matches!(&toks[k - 2].0, Tok::Ident(d) if d == "dot" || d == "ddot");
            if coordinates.contains(n) && !inside_dot {
                push(
                    format!("`{n}` → `dot({n})` (a lost dot)"),
                    splice(s, *a, *b, &format!("dot({n})")),
                );
            }
        }
    }
    // 5. An extra factor: a symbol with its exponent removed from a product.
    for (k, (tok, a, b)) in toks.iter().enumerate() {
        let Tok::Ident(n) = tok else { continue };
        if functions.contains(&n.as_str()) || matches!(toks.get(k + 1), Some((Tok::Op('('), _, _)))
        {
            continue;
        }
        // The atom's end, with its exponent.
        let mut end = *b;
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
                _ => continue,
            }
        }
        match prev(k) {
            Some(Tok::Op('*' | '/')) => {
                let op = toks[k - 1].1;
                push(
                    format!("an extra factor `{}`", &s[*a..end]),
                    splice(s, op, end, ""),
                );
            }
            _ => {
                let after = toks.iter().find(|x| x.1 >= end);
                if let Some((Tok::Op('*'), _, e)) = after {
                    push(
                        format!("an extra factor `{}`", &s[*a..end]),
                        splice(s, *a, *e, ""),
                    );
                }
            }
        }
    }
    // 6. A missing factor of the whole formula, then of one term.
    for f in factors {
        push(format!("a missing factor {f}"), format!("({s})*{f}"));
    }
    for &p in &starts {
        for f in factors {
            push(
                format!("a missing factor {f} in the term `{}`", term_at(s, p)),
                splice(s, p, p, &format!("{f}*")),
            );
        }
    }
    out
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
