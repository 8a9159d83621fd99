//! The validated, lowered description of a model as text: what `#[derive(NonholonomicModel)]`
//! embeds in the generated impl, so that `equations()` derives the exact equations at run time
//! from the very [`ModelSpec`] the compiler derived, without the front end (and so without syn).
//!
//! One `key: value` line per part, after a version line; every expression in omni's ASCII
//! syntax ([`Format::Ascii`], the printer's output), every name a quoted string, symbols by
//! their index in the table:
//!
//! ```text
//! omni-model 1
//! name: "cart"
//! type: "Cart"
//! symbol: "m" "m" "m" parameter positive
//! symbol: "x" "x" "x" coordinate real
//! symbol: "v" "v" "v" pseudovelocity real
//! symbol: "dot(x)" "ẋ" "\\dot{x}" velocity 1 real
//! ...
//! parameter: 0 "m"
//! coordinates: 1
//! pseudovelocities: 2
//! velocities: 3
//! ...
//! map: 1 1
//! map_row: v
//! constraint_rows:
//! kinetic_energy: m*dot(x)^2/2
//! ...
//! ```
//!
//! [`write`] and [`read`] are inverse: `read(&write(spec)) == spec` for every spec the front end
//! produces (the derive's tests check it for every built-in model). The reader parses only what
//! the printer writes, a subset of the description language's expressions (integers, the
//! declared names, `+ - * / ^`, parentheses, `sin`, `cos`, `sqrt`, `dot`, `ddot`), by a small
//! recursive descent of its own; it is not an entry point for input written by people, which
//! goes through the front end with its spans, limits and messages.

use crate::algebra::parse_limits::{MAX_EXPONENT, MAX_NESTING};
use crate::algebra::poly::Q;
use crate::algebra::radical::sqrt_rational;
use crate::algebra::{
    Format, Matrix, Printer, RatFunc, Role, Sign, SymbolId, SymbolKind, Symbols, Var,
};
use crate::mechanics::{ModelSpec, Parameter};
use num_bigint::BigInt;
use std::fmt;

/// The first line of the form; a reader of another version refuses the text.
const VERSION: &str = "omni-model 1";

/// Embedded text that does not read back: the line (1-based) and what is wrong with it.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct EmbeddedError {
    /// The line of the text (1-based; 0 when the text ends before a required line).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for EmbeddedError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "embedded model description, line {}: {}",
            self.line, self.message
        )
    }
}

impl std::error::Error for EmbeddedError {}

/// A Rust-style quoted string: `"` and `\` escaped, and the control characters a line cannot
/// hold.
fn quote(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn kind_text(k: SymbolKind) -> String {
    match k {
        SymbolKind::Parameter => "parameter".into(),
        SymbolKind::Coordinate => "coordinate".into(),
        SymbolKind::Velocity(i) => format!("velocity {i}"),
        SymbolKind::Acceleration(i) => format!("acceleration {i}"),
        SymbolKind::Pseudovelocity => "pseudovelocity".into(),
        SymbolKind::PseudoAcceleration(i) => format!("pseudo_acceleration {i}"),
        SymbolKind::Momentum(i) => format!("momentum {i}"),
        SymbolKind::Input => "input".into(),
        SymbolKind::Other => "other".into(),
    }
}

fn sign_text(s: Sign) -> &'static str {
    match s {
        Sign::Real => "real",
        Sign::NonZero => "nonzero",
        Sign::Positive => "positive",
    }
}

fn indices(ids: &[impl fmt::Display]) -> String {
    ids.iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(" ")
}

/// The embedded form of a spec (see the module's documentation). Deterministic: the text
/// depends only on the spec.
pub fn write(spec: &ModelSpec) -> String {
    let p = Printer::new(&spec.symbols);
    let e = |r: &RatFunc| p.print(r, Format::Ascii);
    let mut out = vec![VERSION.to_string()];
    out.push(format!("name: {}", quote(&spec.name)));
    out.push(format!("type: {}", quote(&spec.type_name)));
    for (_, s) in spec.symbols.iter() {
        out.push(format!(
            "symbol: {} {} {} {} {}",
            quote(&s.name),
            quote(&s.unicode),
            quote(&s.latex),
            kind_text(s.kind),
            sign_text(s.sign)
        ));
    }
    for par in &spec.parameters {
        out.push(format!("parameter: {} {}", par.symbol, quote(&par.field)));
    }
    for (key, ids) in [
        ("coordinates", &spec.coordinates),
        ("pseudovelocities", &spec.pseudovelocities),
        ("velocities", &spec.velocities),
        ("accelerations", &spec.accelerations),
        ("momenta", &spec.momenta),
        ("pseudo_accelerations", &spec.pseudo_accelerations),
    ] {
        out.push(format!("{key}: {}", indices(ids)));
    }
    out.push(format!("map: {} {}", spec.map.nrows(), spec.map.ncols()));
    for i in 0..spec.map.nrows() {
        let row: Vec<String> = spec.map.row(i).iter().map(e).collect();
        // A printed expression holds no `;` (the ASCII syntax has none), so it separates them.
        out.push(format!("map_row: {}", row.join("; ")));
    }
    out.push(format!(
        "constraint_rows: {}",
        indices(&spec.constraint_rows)
    ));
    out.push(format!("kinetic_energy: {}", e(&spec.kinetic_energy)));
    out.push(format!("potential_energy: {}", e(&spec.potential_energy)));
    out.push(format!("dissipation: {}", e(&spec.dissipation)));
    for f in &spec.forces {
        out.push(format!("force: {}", e(f)));
    }
    out.push(format!("normalization: {}", e(&spec.normalization)));
    for (name, d) in &spec.definitions {
        out.push(format!("definition: {} {}", quote(name), e(d)));
    }
    out.push(format!("time_scale: {}", e(&spec.time_scale)));
    for (c, d) in &spec.combinations {
        out.push(format!("combination: {c} {}", e(d)));
    }
    for (u, d) in &spec.input_inverse {
        out.push(format!("input_inverse: {u} {}", e(d)));
    }
    // An empty list leaves `key:` alone on its line, without a trailing space.
    let mut text = String::new();
    for line in &out {
        text += line.trim_end();
        text.push('\n');
    }
    text
}

/// Reads the embedded form back into the spec it was written from (see [`write`]).
pub fn read(text: &str) -> Result<ModelSpec, EmbeddedError> {
    let mut r = Reader {
        lines: text.lines().enumerate().peekable(),
        line: 0,
    };
    // A word's error is about the line last read.
    read_lines(&mut r).map_err(|mut e| {
        if e.line == 0 {
            e.line = r.line;
        }
        e
    })
}

fn read_lines(r: &mut Reader) -> Result<ModelSpec, EmbeddedError> {
    let version = r.next_line()?;
    if version != VERSION {
        return Err(r.error(format!("expected `{VERSION}`, found `{version}`")));
    }
    let name = r.string_line("name")?;
    let type_name = r.string_line("type")?;
    let mut symbols = Symbols::new();
    while let Some(rest) = r.optional("symbol")? {
        let mut w = Words::new(rest);
        let (name, unicode, latex) = (w.string()?, w.string()?, w.string()?);
        let kind = w.kind()?;
        let sign = w.sign()?;
        w.end()?;
        let expected = symbols.len();
        let i = symbols.add_with_display(&name, &unicode, &latex, kind, sign);
        if i.index() != expected {
            return Err(r.error(format!("the symbol `{name}` is declared twice")));
        }
    }
    let mut parameters = Vec::new();
    while let Some(rest) = r.optional("parameter")? {
        let mut w = Words::new(rest);
        let symbol = w.index(&symbols)?;
        let field = w.string()?;
        w.end()?;
        parameters.push(Parameter { symbol, field });
    }
    let mut list = |key: &str| -> Result<Vec<SymbolId>, EmbeddedError> {
        let rest = r.required(key)?;
        let mut w = Words::new(rest);
        let mut out = Vec::new();
        while !w.is_empty() {
            out.push(w.index(&symbols)?);
        }
        Ok(out)
    };
    let coordinates = list("coordinates")?;
    let pseudovelocities = list("pseudovelocities")?;
    let velocities = list("velocities")?;
    let accelerations = list("accelerations")?;
    let momenta = list("momenta")?;
    let pseudo_accelerations = list("pseudo_accelerations")?;
    let (rows, cols) = {
        let mut w = Words::new(r.required("map")?);
        let dims = (w.usize()?, w.usize()?);
        w.end()?;
        dims
    };
    let mut map = Vec::with_capacity(rows);
    for _ in 0..rows {
        let row = r.required("map_row")?;
        let entries = row
            .split(';')
            .map(|x| r.expr(x, &symbols))
            .collect::<Result<Vec<_>, _>>()?;
        if entries.len() != cols {
            return Err(r.error(format!(
                "a row of {} entries, expected {cols}",
                entries.len()
            )));
        }
        map.push(entries);
    }
    let constraint_rows = {
        let mut w = Words::new(r.required("constraint_rows")?);
        let mut out = Vec::new();
        while !w.is_empty() {
            out.push(w.usize()?);
        }
        out
    };
    let kinetic_energy = r.expr_line("kinetic_energy", &symbols)?;
    let potential_energy = r.expr_line("potential_energy", &symbols)?;
    let dissipation = r.expr_line("dissipation", &symbols)?;
    let mut forces = Vec::new();
    while let Some(rest) = r.optional("force")? {
        forces.push(r.expr(rest, &symbols)?);
    }
    let normalization = r.expr_line("normalization", &symbols)?;
    let mut definitions = Vec::new();
    while let Some(rest) = r.optional("definition")? {
        let mut w = Words::new(rest);
        let name = w.string()?;
        definitions.push((name, r.expr(w.rest(), &symbols)?));
    }
    let time_scale = r.expr_line("time_scale", &symbols)?;
    let mut pairs = |key: &str| -> Result<Vec<(SymbolId, RatFunc)>, EmbeddedError> {
        let mut out = Vec::new();
        while let Some(rest) = r.optional(key)? {
            let mut w = Words::new(rest);
            let i = w.index(&symbols)?;
            out.push((i, r.expr(w.rest(), &symbols)?));
        }
        Ok(out)
    };
    let combinations = pairs("combination")?;
    let input_inverse = pairs("input_inverse")?;
    if let Some((k, l)) = r.lines.next() {
        return Err(EmbeddedError {
            line: k + 1,
            message: format!("unexpected line `{l}`"),
        });
    }
    Ok(ModelSpec {
        name,
        type_name,
        symbols,
        parameters,
        coordinates,
        pseudovelocities,
        velocities,
        accelerations,
        momenta,
        pseudo_accelerations,
        map: Matrix::from_rows(map),
        constraint_rows,
        kinetic_energy,
        potential_energy,
        dissipation,
        forces,
        normalization,
        definitions,
        time_scale,
        combinations,
        input_inverse,
    })
}

/// The lines of the text, each `key: value`.
struct Reader<'t> {
    lines: std::iter::Peekable<std::iter::Enumerate<std::str::Lines<'t>>>,
    /// The line last read (1-based).
    line: usize,
}

impl<'t> Reader<'t> {
    fn error(&self, message: impl Into<String>) -> EmbeddedError {
        EmbeddedError {
            line: self.line,
            message: message.into(),
        }
    }

    fn next_line(&mut self) -> Result<&'t str, EmbeddedError> {
        match self.lines.next() {
            Some((k, l)) => {
                self.line = k + 1;
                Ok(l)
            }
            None => Err(EmbeddedError {
                line: self.line + 1,
                message: "the text ends early".into(),
            }),
        }
    }

    /// The value of the next line, which must have the key.
    fn required(&mut self, key: &str) -> Result<&'t str, EmbeddedError> {
        let l = self.next_line()?;
        match split_key(l) {
            Some((k, v)) if k == key => Ok(v),
            _ => Err(self.error(format!("expected `{key}: …`, found `{l}`"))),
        }
    }

    /// The value of the next line when it has the key (a repeated part).
    fn optional(&mut self, key: &str) -> Result<Option<&'t str>, EmbeddedError> {
        match self.lines.peek() {
            Some((_, l)) if split_key(l).is_some_and(|(k, _)| k == key) => {
                self.required(key).map(Some)
            }
            _ => Ok(None),
        }
    }

    fn string_line(&mut self, key: &str) -> Result<String, EmbeddedError> {
        let mut w = Words::new(self.required(key)?);
        let s = w.string().map_err(|m| self.error(m.message))?;
        w.end().map_err(|m| self.error(m.message))?;
        Ok(s)
    }

    fn expr(&self, text: &str, symbols: &Symbols) -> Result<RatFunc, EmbeddedError> {
        parse(text, symbols).map_err(|m| self.error(format!("{m} in `{}`", text.trim())))
    }

    fn expr_line(&mut self, key: &str, symbols: &Symbols) -> Result<RatFunc, EmbeddedError> {
        let rest = self.required(key)?;
        self.expr(rest, symbols)
    }
}

fn split_key(line: &str) -> Option<(&str, &str)> {
    let (k, v) = line.split_once(':')?;
    Some((k, v.strip_prefix(' ').unwrap_or(v)))
}

/// The words of one value: quoted strings, integers and bare words, space-separated.
struct Words<'t> {
    rest: &'t str,
}

/// A word that does not read; the caller adds the line.
fn bad(message: impl Into<String>) -> EmbeddedError {
    EmbeddedError {
        line: 0,
        message: message.into(),
    }
}

impl<'t> Words<'t> {
    fn new(text: &'t str) -> Self {
        Words { rest: text }
    }

    fn is_empty(&self) -> bool {
        self.rest.trim().is_empty()
    }

    fn rest(&self) -> &'t str {
        self.rest
    }

    fn end(&self) -> Result<(), EmbeddedError> {
        match self.is_empty() {
            true => Ok(()),
            false => Err(bad(format!("unexpected `{}`", self.rest.trim()))),
        }
    }

    fn word(&mut self) -> Result<&'t str, EmbeddedError> {
        let t = self.rest.trim_start();
        let end = t.find(' ').unwrap_or(t.len());
        if end == 0 {
            return Err(bad("a value is missing"));
        }
        self.rest = &t[end..];
        Ok(&t[..end])
    }

    fn usize(&mut self) -> Result<usize, EmbeddedError> {
        let w = self.word()?;
        w.parse().map_err(|_| bad(format!("`{w}` is not a count")))
    }

    /// A symbol index, which must name a symbol of the table.
    fn index(&mut self, symbols: &Symbols) -> Result<SymbolId, EmbeddedError> {
        let w = self.word()?;
        match w.parse::<u32>() {
            Ok(i) if (i as usize) < symbols.len() => Ok(SymbolId::from_raw(i)),
            _ => Err(bad(format!("`{w}` is not the index of a symbol"))),
        }
    }

    fn string(&mut self) -> Result<String, EmbeddedError> {
        let t = self.rest.trim_start();
        let mut chars = t.char_indices();
        if !matches!(chars.next(), Some((_, '"'))) {
            return Err(bad(format!("expected a quoted string at `{t}`")));
        }
        let mut out = String::new();
        while let Some((k, c)) = chars.next() {
            match c {
                '"' => {
                    self.rest = &t[k + 1..];
                    return Ok(out);
                }
                '\\' => match chars.next().map(|x| x.1) {
                    Some('"') => out.push('"'),
                    Some('\\') => out.push('\\'),
                    Some('n') => out.push('\n'),
                    Some('r') => out.push('\r'),
                    Some('t') => out.push('\t'),
                    other => return Err(bad(format!("unknown escape `\\{other:?}`"))),
                },
                c => out.push(c),
            }
        }
        Err(bad("an unterminated string"))
    }

    fn kind(&mut self) -> Result<SymbolKind, EmbeddedError> {
        let w = self.word()?;
        let mut of = || -> Result<SymbolId, EmbeddedError> {
            let x = self.word()?;
            x.parse()
                .map(SymbolId::from_raw)
                .map_err(|_| bad(format!("`{x}` is not a symbol index")))
        };
        Ok(match w {
            "parameter" => SymbolKind::Parameter,
            "coordinate" => SymbolKind::Coordinate,
            "velocity" => SymbolKind::Velocity(of()?),
            "acceleration" => SymbolKind::Acceleration(of()?),
            "pseudovelocity" => SymbolKind::Pseudovelocity,
            "pseudo_acceleration" => SymbolKind::PseudoAcceleration(of()?),
            "momentum" => SymbolKind::Momentum(of()?),
            "input" => SymbolKind::Input,
            "other" => SymbolKind::Other,
            _ => return Err(bad(format!("unknown kind of symbol `{w}`"))),
        })
    }

    fn sign(&mut self) -> Result<Sign, EmbeddedError> {
        let w = self.word()?;
        Ok(match w {
            "real" => Sign::Real,
            "nonzero" => Sign::NonZero,
            "positive" => Sign::Positive,
            _ => return Err(bad(format!("unknown sign `{w}`"))),
        })
    }
}

/// A token of the printer's ASCII form.
#[derive(Clone, PartialEq, Eq, Debug)]
enum Tok {
    Int(String),
    Ident(String),
    Punct(char),
}

fn lex(text: &str) -> Result<Vec<Tok>, String> {
    let mut out = Vec::new();
    let mut it = text.char_indices().peekable();
    while let Some(&(k, c)) = it.peek() {
        if c.is_whitespace() {
            it.next();
        } else if c.is_ascii_digit() {
            let mut end = k;
            while let Some(&(j, d)) = it.peek().filter(|x| x.1.is_ascii_digit()) {
                end = j + d.len_utf8();
                it.next();
            }
            out.push(Tok::Int(text[k..end].to_string()));
        } else if c == '_' || c.is_alphabetic() {
            let mut end = k;
            while let Some(&(j, d)) = it
                .peek()
                .filter(|x| x.1 == '_' || x.1 == '#' || x.1.is_alphanumeric())
            {
                end = j + d.len_utf8();
                it.next();
            }
            out.push(Tok::Ident(text[k..end].to_string()));
        } else if "+-*/^()".contains(c) {
            out.push(Tok::Punct(c));
            it.next();
        } else {
            return Err(format!("unexpected character `{c}`"));
        }
    }
    Ok(out)
}

/// Parses one expression of the printer's ASCII form over the table's names (the grammar of
/// `front::expr`, less decimals: `^` binds tighter than unary minus).
fn parse(text: &str, symbols: &Symbols) -> Result<RatFunc, String> {
    let toks = lex(text)?;
    let mut p = Parser {
        toks: &toks,
        at: 0,
        symbols,
    };
    let r = p.sum(0)?;
    match p.toks.get(p.at) {
        None => Ok(r),
        Some(t) => Err(format!("unexpected {t:?}")),
    }
}

struct Parser<'a> {
    toks: &'a [Tok],
    at: usize,
    symbols: &'a Symbols,
}

impl Parser<'_> {
    fn eat(&mut self, c: char) -> bool {
        let hit = self.toks.get(self.at) == Some(&Tok::Punct(c));
        if hit {
            self.at += 1;
        }
        hit
    }

    fn expect(&mut self, c: char) -> Result<(), String> {
        match self.eat(c) {
            true => Ok(()),
            false => Err(format!("expected `{c}`")),
        }
    }

    fn deeper(depth: usize) -> Result<usize, String> {
        match depth < MAX_NESTING {
            true => Ok(depth + 1),
            false => Err(format!("nested more than {MAX_NESTING} levels deep")),
        }
    }

    fn sum(&mut self, depth: usize) -> Result<RatFunc, String> {
        let mut acc = self.product(depth)?;
        loop {
            if self.eat('+') {
                acc = &acc + &self.product(depth)?;
            } else if self.eat('-') {
                acc = &acc - &self.product(depth)?;
            } else {
                return Ok(acc);
            }
        }
    }

    fn product(&mut self, depth: usize) -> Result<RatFunc, String> {
        let mut acc = self.unary(depth)?;
        loop {
            if self.eat('*') {
                acc = &acc * &self.unary(depth)?;
            } else if self.eat('/') {
                let d = self.unary(depth)?;
                acc = acc.checked_div(&d).ok_or("division by zero")?;
            } else {
                return Ok(acc);
            }
        }
    }

    fn unary(&mut self, depth: usize) -> Result<RatFunc, String> {
        if self.eat('-') {
            return Ok(-self.unary(Self::deeper(depth)?)?);
        }
        if self.eat('+') {
            return self.unary(Self::deeper(depth)?);
        }
        let base = self.atom(depth)?;
        if !self.eat('^') {
            return Ok(base);
        }
        let paren = self.eat('(');
        let negative = self.eat('-');
        let e = match self.toks.get(self.at) {
            Some(Tok::Int(n)) => n
                .parse::<u32>()
                .ok()
                .filter(|&e| e <= MAX_EXPONENT)
                .ok_or_else(|| format!("exponent `{n}` above {MAX_EXPONENT}"))?,
            _ => return Err("an exponent is an integer".into()),
        };
        self.at += 1;
        if paren {
            self.expect(')')?;
        }
        // e ≤ MAX_EXPONENT, so the conversion holds.
        let e = i32::try_from(e).map_err(|_| "exponent out of range")?;
        base.pow(if negative { -e } else { e })
            .ok_or_else(|| "negative power of zero".into())
    }

    fn atom(&mut self, depth: usize) -> Result<RatFunc, String> {
        let t = self.toks.get(self.at).cloned();
        self.at += 1;
        match t {
            Some(Tok::Int(n)) => {
                let n: BigInt = n.parse().map_err(|_| format!("`{n}` is not an integer"))?;
                Ok(RatFunc::from(Q::from_integer(n)))
            }
            Some(Tok::Punct('(')) => {
                let r = self.sum(Self::deeper(depth)?)?;
                self.expect(')')?;
                Ok(r)
            }
            Some(Tok::Ident(name)) if self.eat('(') => {
                let r = self.call(&name, Self::deeper(depth)?)?;
                self.expect(')')?;
                Ok(r)
            }
            Some(Tok::Ident(name)) => self.symbol(&name),
            other => Err(format!("expected a number, a name or `(`, found {other:?}")),
        }
    }

    fn symbol(&self, name: &str) -> Result<RatFunc, String> {
        match self.symbols.id(name) {
            Some(i) => Ok(RatFunc::var(self.symbols.var(i))),
            None => Err(format!("unknown symbol `{name}`")),
        }
    }

    /// The argument of `sin`, `cos`, `dot` or `ddot`: one name.
    fn name(&mut self) -> Result<String, String> {
        match self.toks.get(self.at) {
            Some(Tok::Ident(n)) => {
                self.at += 1;
                Ok(n.clone())
            }
            _ => Err("expected a name".into()),
        }
    }

    fn call(&mut self, f: &str, depth: usize) -> Result<RatFunc, String> {
        match f {
            "sin" | "cos" => {
                let name = self.name()?;
                let index = self
                    .symbols
                    .id(&name)
                    .ok_or_else(|| format!("unknown symbol `{name}`"))?;
                let role = if f == "sin" { Role::Sin } else { Role::Cos };
                Ok(RatFunc::var(Var::real(index).with_role(role)))
            }
            "dot" | "ddot" => {
                let name = self.name()?;
                self.symbol(&format!("{f}({name})"))
            }
            "sqrt" => {
                let c = self
                    .sum(depth)?
                    .as_constant()
                    .filter(|c| c.numer() > BigInt::from(0))
                    .ok_or("`sqrt` of a positive rational constant")?;
                sqrt_rational(&c).map_err(|e| e.to_string())
            }
            _ => Err(format!("unknown function `{f}`")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::equations_from_source;

    fn spec(source: &str) -> ModelSpec {
        equations_from_source(source).expect("derives").spec
    }

    const SLEIGH: &str = r#"
        #[model(
            name = "strict-sleigh",
            coordinates(x, y, theta, phi),
            pseudovelocities(v, omega),
            kinematics(x = cos(theta)*v, y = sin(theta)*v, theta = omega/k, phi = v/(r + d)),
            kinetic_energy = m/2*((dot(x) - a*sin(theta)*dot(theta))^2
                + (dot(y) + a*cos(theta)*dot(theta))^2) + (I + m*sqrt(6)*sin(theta)^2)/2*dot(theta)^2
                + J/2*dot(phi)^2,
            potential_energy = g*m*sin(theta),
            dissipation = -c/2*omega^2,
            forces(phi = b*U - c*dot(phi)),
            normalize = m,
            time_scale = c/m,
            combine(u = b*U/c),
            define(K = m*a^2),
        )]
        struct StrictSleigh {
            #[param(positive)] m: f64,
            #[param(positive)] a: f64,
            #[param(symbol = "I", positive)] inertia: f64,
            #[param(symbol = "J", positive)] wheel: f64,
            #[param(nonzero)] k: f64,
            r: f64,
            d: f64,
            g: f64,
            #[param(positive)] b: f64,
            #[param(positive)] c: f64,
            #[param(symbol = "U", input)] voltage: f64,
        }
    "#;

    #[test]
    fn the_form_reads_back_into_the_same_spec() {
        let s = spec(SLEIGH);
        let text = write(&s);
        assert_eq!(read(&text), Ok(s.clone()), "{text}");
        // Deterministic, and a fixed point.
        assert_eq!(write(&read(&text).expect("reads")), text);
    }

    /// A table with every role the printer writes: a positive, a nonzero and a real parameter,
    /// coordinates (for sin and cos), a velocity `dot(x)`, and √ atoms from `sqrt`.
    fn table() -> Symbols {
        let mut s = Symbols::new();
        s.add("m", SymbolKind::Parameter, Sign::Positive);
        s.add("k", SymbolKind::Parameter, Sign::NonZero);
        s.add("a", SymbolKind::Parameter, Sign::Real);
        let x = s.add("x", SymbolKind::Coordinate, Sign::Real);
        s.add("theta", SymbolKind::Coordinate, Sign::Real);
        s.add("dot(x)", SymbolKind::Velocity(x), Sign::Real);
        s
    }

    fn expression() -> impl proptest::strategy::Strategy<Value = String> {
        use proptest::prelude::*;
        let leaf = prop_oneof![
            (0u32..40).prop_map(|n| n.to_string()),
            prop::sample::select(vec![
                "m",
                "k",
                "a",
                "x",
                "dot(x)",
                "sin(theta)",
                "cos(theta)",
                "cos(x)",
                "sqrt(2)",
                "sqrt(3)",
                "sqrt(6)",
                "1/k",
                "k^(-2)"
            ])
            .prop_map(str::to_string),
        ];
        leaf.prop_recursive(4, 24, 2, |inner| {
            prop_oneof![
                (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a}) + ({b})")),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a}) - ({b})")),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a})*({b})")),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a})/({b})")),
                (inner.clone(), 0u32..4).prop_map(|(a, e)| format!("({a})^{e}")),
                inner.prop_map(|a| format!("-({a})")),
            ]
        })
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]

        /// The reader agrees with the front end's parser on everything the printer writes: the
        /// printed ASCII form of what the front end reads is read back to the same expression.
        #[test]
        fn the_reader_reads_what_the_printer_writes(text in expression()) {
            let symbols = table();
            let scope = crate::front::Scope::everything(&symbols);
            if let Ok(r) = crate::front::parse_str(&text, &scope) {
                let printed = Printer::new(&symbols).print(&r, Format::Ascii);
                proptest::prop_assert_eq!(parse(&printed, &symbols), Ok(r), "{}", printed);
            }
        }
    }

    #[test]
    fn names_with_quotes_and_escapes_survive() {
        let mut s = spec(SLEIGH);
        s.name = "a \"quoted\" \\ name\nwith a newline".into();
        s.type_name = "T\t".into();
        assert_eq!(read(&write(&s)), Ok(s));
    }

    #[test]
    fn damaged_text_is_a_typed_error_with_its_line() {
        let text = write(&spec(SLEIGH));
        let broken = text.replacen("kinetic_energy: ", "kinetic_energy: 1/(", 1);
        let e = read(&broken).expect_err("unbalanced");
        let line = broken
            .lines()
            .position(|l| l.starts_with("kinetic_energy"))
            .expect("present")
            + 1;
        assert_eq!(e.line, line, "{e}");
        assert!(e.message.contains("expected `)`"), "{e}");
        let e = read(&text.replace("omni-model 1", "omni-model 2")).expect_err("version");
        assert_eq!(e.line, 1);
        let e = read(&text.replacen("dissipation", "dissipation_", 1)).expect_err("a key");
        assert!(e.message.contains("expected `dissipation: …`"), "{e}");
        let e = read(&format!("{text}extra: 1\n")).expect_err("a trailing line");
        assert!(e.message.contains("unexpected line"), "{e}");
        assert!(read("").is_err());
        // Deep nesting is refused, not a stack overflow.
        let deep = text.replacen(
            "normalization: m",
            &format!(
                "normalization: {}m{}",
                "(".repeat(10_000),
                ")".repeat(10_000)
            ),
            1,
        );
        assert!(read(&deep).expect_err("deep").message.contains("nested"));
    }
}
