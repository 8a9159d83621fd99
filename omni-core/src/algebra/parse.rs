//! The one expression parser of omni: model attributes, model files and the ASCII form all go
//! through it. It reads tokens with syn (so errors carry spans) and builds exact expressions
//! directly. Grammar, loosest first:
//!
//! ```text
//! sum     := product (('+' | '-') product)*
//! product := unary (('*' | '/') unary)*
//! unary   := ('-' | '+') unary | power
//! power   := atom ('^' exponent)?          exponent := '-'? INT | '(' '-'? INT ')'
//! atom    := INT | DECIMAL | IDENT | IDENT '(' args ')' | '(' sum ')'
//! ```
//!
//! `^` binds tighter than unary minus (`-x^2 = -(x^2)`), unlike Rust's `^`. Decimal literals are
//! read exactly (`0.15 = 3/20`). Calls: `sin(q)`, `cos(q)` of a coordinate or parameter,
//! `sqrt(r)` of a positive rational constant, `dot(q)` (the velocity q̇) and `ddot(q)`.

use super::poly::{Monomial, Poly, Q};
use super::ratfunc::RatFunc;
use super::var::{Role, SymbolKind, Symbols, Var};
use num_bigint::BigInt;
use num_traits::{One, ToPrimitive};
use syn::parse::{ParseStream, Parser};
use syn::{Ident, LitFloat, LitInt, Token};

/// Which symbols an expression may use, and what to call it in messages.
pub struct Scope<'a> {
    /// The model's symbol table.
    pub symbols: &'a Symbols,
    /// Named abbreviations (`J = lambda^2*M*R^2`), substituted where used.
    pub definitions: &'a [(String, RatFunc)],
    /// Which kinds of symbols are allowed.
    pub allowed: &'a dyn Fn(SymbolKind) -> bool,
    /// What the expression is, for messages ("the kinetic energy").
    pub what: &'a str,
}

impl<'a> Scope<'a> {
    /// A scope that accepts every symbol of the table (the ASCII round trip).
    pub fn everything(symbols: &'a Symbols) -> Self {
        Scope {
            symbols,
            definitions: &[],
            allowed: &|_| true,
            what: "the expression",
        }
    }
}

fn kind_name(k: SymbolKind) -> &'static str {
    match k {
        SymbolKind::Parameter => "a parameter",
        SymbolKind::Coordinate => "a coordinate",
        SymbolKind::Velocity(_) => "a velocity",
        SymbolKind::Acceleration(_) => "an acceleration",
        SymbolKind::Pseudovelocity => "a pseudovelocity",
        SymbolKind::PseudoAcceleration(_) => "a pseudoacceleration",
        SymbolKind::Momentum(_) => "a momentum",
        SymbolKind::Input => "an input",
        SymbolKind::Other => "a symbol",
    }
}

/// Parses a whole string in the ASCII form.
pub fn parse_str(text: &str, scope: &Scope) -> syn::Result<RatFunc> {
    let parser = |input: ParseStream| {
        let e = parse_expr(input, scope)?;
        if !input.is_empty() {
            return Err(input.error("unexpected token after the end of the expression"));
        }
        Ok(e)
    };
    parser.parse_str(text)
}

/// Parses one expression from a token stream, stopping before a token that cannot continue it
/// (such as `,`).
pub fn parse_expr(input: ParseStream, scope: &Scope) -> syn::Result<RatFunc> {
    let mut acc = parse_product(input, scope)?;
    loop {
        if input.peek(Token![+]) {
            input.parse::<Token![+]>()?;
            acc = &acc + &parse_product(input, scope)?;
        } else if input.peek(Token![-]) {
            input.parse::<Token![-]>()?;
            acc = &acc - &parse_product(input, scope)?;
        } else {
            return Ok(acc);
        }
    }
}

fn parse_product(input: ParseStream, scope: &Scope) -> syn::Result<RatFunc> {
    let mut acc = parse_unary(input, scope)?;
    loop {
        if input.peek(Token![*]) {
            input.parse::<Token![*]>()?;
            acc = &acc * &parse_unary(input, scope)?;
        } else if input.peek(Token![/]) {
            let slash = input.parse::<Token![/]>()?;
            let span = input.span();
            let d = parse_unary(input, scope)?;
            acc = acc.checked_div(&d).ok_or_else(|| {
                syn::Error::new(
                    span.join(slash.span).unwrap_or(span),
                    format!("division by zero in {}", scope.what),
                )
            })?;
        } else {
            return Ok(acc);
        }
    }
}

fn parse_unary(input: ParseStream, scope: &Scope) -> syn::Result<RatFunc> {
    if input.peek(Token![-]) {
        input.parse::<Token![-]>()?;
        return Ok(-parse_unary(input, scope)?);
    }
    if input.peek(Token![+]) {
        input.parse::<Token![+]>()?;
        return parse_unary(input, scope);
    }
    parse_power(input, scope)
}

fn parse_exponent(input: ParseStream) -> syn::Result<i32> {
    if input.peek(syn::token::Paren) {
        let content;
        syn::parenthesized!(content in input);
        let e = parse_exponent(&content)?;
        if !content.is_empty() {
            return Err(content.error("an exponent is an integer, e.g. x^2 or x^(-1)"));
        }
        return Ok(e);
    }
    let neg = if input.peek(Token![-]) {
        input.parse::<Token![-]>()?;
        true
    } else {
        false
    };
    if !input.peek(LitInt) {
        return Err(input.error("an exponent is an integer, e.g. x^2 or x^(-1)"));
    }
    let lit: LitInt = input.parse()?;
    if !lit.suffix().is_empty() {
        return Err(syn::Error::new(
            lit.span(),
            "an exponent has no type suffix",
        ));
    }
    let v: i32 = lit
        .base10_parse()
        .map_err(|_| syn::Error::new(lit.span(), "exponent too large"))?;
    Ok(if neg { -v } else { v })
}

fn parse_power(input: ParseStream, scope: &Scope) -> syn::Result<RatFunc> {
    let start = input.span();
    let base = parse_atom(input, scope)?;
    if input.peek(Token![^]) {
        input.parse::<Token![^]>()?;
        let e = parse_exponent(input)?;
        let r = base.pow(e).ok_or_else(|| {
            syn::Error::new(start, format!("negative power of zero in {}", scope.what))
        })?;
        if input.peek(Token![^]) {
            return Err(input.error("chained powers are ambiguous: add parentheses, e.g. (x^2)^3"));
        }
        return Ok(r);
    }
    Ok(base)
}

/// Reads a decimal literal exactly.
fn decimal(text: &str) -> Option<Q> {
    let (mant, exp) = match text.find(['e', 'E']) {
        Some(k) => (&text[..k], text[k + 1..].parse::<i32>().ok()?),
        None => (text, 0),
    };
    let (int, frac) = match mant.find('.') {
        Some(k) => (&mant[..k], &mant[k + 1..]),
        None => (mant, ""),
    };
    let digits = format!("{int}{frac}");
    let n: BigInt = digits.parse().ok()?;
    let scale = exp - frac.len() as i32;
    let ten = Q::from_integer(BigInt::from(10));
    let f = if scale >= 0 {
        num_traits::pow(ten, scale as usize)
    } else {
        num_traits::pow(ten, (-scale) as usize).recip()
    };
    Some(Q::from_integer(n) * f)
}

fn parse_atom(input: ParseStream, scope: &Scope) -> syn::Result<RatFunc> {
    if input.peek(LitInt) {
        let lit: LitInt = input.parse()?;
        if !lit.suffix().is_empty() {
            return Err(syn::Error::new(
                lit.span(),
                format!(
                    "`{lit}` is not a number: write a product with `*`, e.g. 2*x, and no type suffix"
                ),
            ));
        }
        let n: BigInt = lit
            .base10_digits()
            .parse()
            .map_err(|_| syn::Error::new(lit.span(), "integer literal could not be read"))?;
        return Ok(RatFunc::from(Q::from_integer(n)));
    }
    if input.peek(LitFloat) {
        let lit: LitFloat = input.parse()?;
        if !lit.suffix().is_empty() {
            return Err(syn::Error::new(lit.span(), "a decimal has no type suffix"));
        }
        let v = decimal(lit.base10_digits())
            .ok_or_else(|| syn::Error::new(lit.span(), "decimal literal could not be read"))?;
        return Ok(RatFunc::from(v));
    }
    if input.peek(syn::token::Paren) {
        let content;
        syn::parenthesized!(content in input);
        let e = parse_expr(&content, scope)?;
        if !content.is_empty() {
            return Err(content.error("unexpected token in parentheses"));
        }
        return Ok(e);
    }
    if input.peek(Ident) {
        let id: Ident = input.parse()?;
        if input.peek(syn::token::Paren) {
            let content;
            syn::parenthesized!(content in input);
            return call(&id, &content, scope);
        }
        return lookup(&id, scope);
    }
    Err(input.error(format!(
        "expected a number, a symbol or a parenthesized expression in {}",
        scope.what
    )))
}

fn lookup(id: &Ident, scope: &Scope) -> syn::Result<RatFunc> {
    let name = id.to_string();
    if let Some((_, v)) = scope.definitions.iter().find(|(n, _)| *n == name) {
        return Ok(v.clone());
    }
    match scope.symbols.index(&name) {
        Some(i) => {
            let kind = scope.symbols.get(i).kind;
            if !(scope.allowed)(kind) {
                let hint = match kind {
                    SymbolKind::Pseudovelocity => {
                        "; the kinetic energy is written in the velocities, e.g. dot(x)"
                    }
                    SymbolKind::Coordinate => "",
                    _ => "",
                };
                return Err(syn::Error::new(
                    id.span(),
                    format!(
                        "`{name}` is {} and cannot appear in {}{hint}",
                        kind_name(kind),
                        scope.what
                    ),
                ));
            }
            Ok(RatFunc::var(scope.symbols.var(i)))
        }
        None => Err(syn::Error::new(
            id.span(),
            format!(
                "unknown symbol `{name}` in {}: declare it as a parameter (an f64 field), \
                 a coordinate, a pseudovelocity or a definition in `define(...)`",
                scope.what
            ),
        )),
    }
}

fn single_ident(content: ParseStream, what: &str) -> syn::Result<Ident> {
    let id: Ident = content
        .parse()
        .map_err(|e| syn::Error::new(e.span(), what.to_string()))?;
    if !content.is_empty() {
        return Err(content.error(what.to_string()));
    }
    Ok(id)
}

fn call(f: &Ident, content: ParseStream, scope: &Scope) -> syn::Result<RatFunc> {
    let name = f.to_string();
    match name.as_str() {
        "sin" | "cos" => {
            let msg = format!(
                "`{name}` takes one coordinate or parameter, e.g. {name}(theta); \
                 expand multiple angles (sin 2θ = 2 sin θ cos θ)"
            );
            let id = single_ident(content, &msg)?;
            let i = scope.symbols.index(&id.to_string()).ok_or_else(|| {
                syn::Error::new(
                    id.span(),
                    format!("unknown symbol `{id}` in {}", scope.what),
                )
            })?;
            match scope.symbols.get(i).kind {
                SymbolKind::Coordinate | SymbolKind::Parameter | SymbolKind::Other => {}
                k => {
                    return Err(syn::Error::new(
                        id.span(),
                        format!("`{id}` is {}; {msg}", kind_name(k)),
                    ))
                }
            }
            if !(scope.allowed)(scope.symbols.get(i).kind) {
                return Err(syn::Error::new(
                    id.span(),
                    format!("`{id}` cannot appear in {}", scope.what),
                ));
            }
            let role = if name == "sin" { Role::Sin } else { Role::Cos };
            Ok(RatFunc::var(Var { index: i, role }))
        }
        "dot" | "ddot" => {
            let msg = format!("`{name}` takes one coordinate, e.g. {name}(x)");
            let id = single_ident(content, &msg)?;
            let key = format!("{name}({id})");
            match scope.symbols.index(&key) {
                Some(i) if (scope.allowed)(scope.symbols.get(i).kind) => {
                    Ok(RatFunc::var(scope.symbols.var(i)))
                }
                Some(_) => Err(syn::Error::new(
                    f.span(),
                    format!("`{key}` cannot appear in {}", scope.what),
                )),
                None => Err(syn::Error::new(
                    id.span(),
                    format!("`{id}` is not a coordinate, so `{key}` is not defined"),
                )),
            }
        }
        "sqrt" => {
            let span = content.span();
            let arg = parse_expr(content, scope)?;
            if !content.is_empty() {
                return Err(content.error("`sqrt` takes one argument"));
            }
            let c = arg
                .as_constant()
                .filter(|c| c.is_positive())
                .ok_or_else(|| {
                    syn::Error::new(
                        span,
                        "`sqrt` takes a positive rational constant, e.g. sqrt(3)",
                    )
                })?;
            sqrt_rational(&c)
                .ok_or_else(|| syn::Error::new(span, "the radicand of `sqrt` is too large"))
        }
        _ => Err(syn::Error::new(
            f.span(),
            format!("unknown function `{name}`: the functions are sin, cos, sqrt, dot and ddot"),
        )),
    }
}

/// `√c` for a positive rational: `√(p/q) = √(pq)/q`, as a rational multiple of an algebraic atom.
pub fn sqrt_rational(c: &Q) -> Option<RatFunc> {
    let n = c.numer() * c.denom();
    let n = n.to_u64()?;
    if n > u32::MAX as u64 {
        return None;
    }
    let scale = Q::new(BigInt::one(), c.denom().clone());
    let m = Monomial::var(
        Var {
            index: n as u32,
            role: Role::Sqrt,
        },
        1,
    );
    // Reduction inside `Poly::term` extracts the square part (√12 = 2√3) and resolves √1 = 1.
    if n == 0 {
        return Some(RatFunc::zero());
    }
    Some(RatFunc::from(Poly::term(m, scale)))
}
