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
//! read exactly (`0.15 = 3/20`). Calls: `sin(x)`, `cos(x)`, `tan(x)` of an integer combination
//! of coordinates and parameters (`sin(theta1 - theta2)`, `cos(2*theta)`), expanded exactly by
//! the angle-addition formulas into the atoms sin q, cos q (`tan = sin/cos`), `sqrt(r)` of a positive rational constant, `dot(q)` (the velocity q̇) and `ddot(q)`.
//!
//! Every input is bounded (see `limits.rs`): nesting depth, literal length, exponents, and the
//! size of every intermediate result, checked before the work it would take is done.

use crate::algebra::parse_limits::{
    MAX_COEFFICIENT_BITS, MAX_DECIMAL_EXPONENT, MAX_DEGREE, MAX_EXPONENT, MAX_GCD_WORK,
    MAX_LIMB_PRODUCTS, MAX_LITERAL_DIGITS, MAX_MULTIPLE_ANGLE, MAX_NESTING, MAX_PRODUCTS,
    MAX_TERMS,
};
use crate::algebra::poly::{Poly, Q};
use crate::algebra::radical::sqrt_rational;
use crate::algebra::ratfunc::{Budget, RatFunc, TooLarge};
use crate::algebra::var::{Role, SymbolId, SymbolKind, Symbols, Var};
use num_bigint::BigInt;
use proc_macro2::Span;
use std::fmt;
use syn::parse::{ParseStream, Parser};
use syn::{Ident, LitFloat, LitInt, Token};

/// Which symbols an expression may use, and what to call it in messages.
pub struct Scope<'a> {
    /// The model's symbol table.
    pub symbols: &'a Symbols,
    /// Named abbreviations (`J = lambda^2*M*R^2`), substituted where used. A use is checked
    /// against [`Scope::allowed`] on the value it stands for, so that an abbreviation cannot
    /// carry a symbol into a place that refuses it.
    pub definitions: &'a [(String, RatFunc)],
    /// The tokens each definition was written with, parallel to `definitions` (shorter or empty
    /// when not known): a use refused by its place is also reported at the token of the
    /// definition where the refused symbol was written.
    pub written: &'a [proc_macro2::TokenStream],
    /// Which kinds of symbols are allowed.
    pub allowed: &'a dyn Fn(SymbolKind) -> bool,
    /// What the expression is, for messages ("the kinetic energy").
    pub what: &'a str,
    /// A rule of the expression's place checked at each division a/d before the quotient's
    /// normal form is computed (which can cost seconds when the rule will refuse it anyway):
    /// an error message, or `Ok`.
    pub quotient_rule: Option<QuotientRule>,
}

/// A rule on a quotient a/d, given a, d and the symbol table (see [`Scope::quotient_rule`]).
pub type QuotientRule = fn(&RatFunc, &RatFunc, &Symbols) -> Result<(), String>;

impl<'a> Scope<'a> {
    /// A scope that accepts every symbol of the table (the ASCII round trip).
    pub fn everything(symbols: &'a Symbols) -> Self {
        Scope {
            symbols,
            definitions: &[],
            written: &[],
            allowed: &|_| true,
            what: "the expression",
            quotient_rule: None,
        }
    }
}

/// What a kind of symbol is called in messages ("a velocity").
pub fn kind_name(k: SymbolKind) -> &'static str {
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

/// An expression given as text that does not parse or is refused: the message and where in
/// the text the offending token is.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct ExprError {
    /// What is wrong, naming the expression (the [`Scope`]'s `what`).
    pub message: String,
    /// The offending token's line (1-based) and column (0-based, in characters) in the text,
    /// when the tokenizer knows them (not inside a procedural macro).
    pub location: Option<(usize, usize)>,
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ExprError {}

impl From<syn::Error> for ExprError {
    fn from(e: syn::Error) -> Self {
        let start = e.span().start();
        ExprError {
            message: e.to_string(),
            location: (start.line > 0).then_some((start.line, start.column)),
        }
    }
}

/// Parses a whole string in the ASCII form.
pub fn parse_str(text: &str, scope: &Scope) -> Result<RatFunc, ExprError> {
    let parser = |input: ParseStream| {
        let e = parse_expr(input, scope)?;
        if !input.is_empty() {
            return Err(input.error("unexpected token after the end of the expression"));
        }
        Ok(e)
    };
    parser.parse_str(text).map_err(ExprError::from)
}

/// Parses one expression from a token stream, stopping before a token that cannot continue it
/// (such as `,`).
pub fn parse_expr(input: ParseStream, scope: &Scope) -> syn::Result<RatFunc> {
    parse_sum(input, scope, 0)
}

/// One level deeper, or an error when the expression is nested past [`MAX_NESTING`].
fn deeper(input: ParseStream, depth: usize) -> syn::Result<usize> {
    if depth >= MAX_NESTING {
        return Err(input.error(format!(
            "expression nested more than {MAX_NESTING} levels deep (parentheses, arguments \
             and signs); omni's limit keeps parsing bounded"
        )));
    }
    Ok(depth + 1)
}

fn parse_sum(input: ParseStream, scope: &Scope, depth: usize) -> syn::Result<RatFunc> {
    let start = input.span();
    let mut acc = parse_product(input, scope, depth)?;
    loop {
        let negate = if input.peek(Token![+]) {
            input.parse::<Token![+]>()?;
            false
        } else if input.peek(Token![-]) {
            input.parse::<Token![-]>()?;
            true
        } else {
            return Ok(acc);
        };
        let t = parse_product(input, scope, depth)?;
        acc = if negate { &acc - &t } else { &acc + &t };
        check_sum(&acc, &t, start, scope)?;
    }
}

/// The limits after `acc = acc ± t`: the number of terms, and the coefficients the sum changed.
/// A sum of polynomials changes only the coefficients of `t`'s monomials, so only those are
/// measured (a long sum stays linear); a sum with denominators is measured whole.
fn check_sum(acc: &RatFunc, t: &RatFunc, span: Span, scope: &Scope) -> syn::Result<()> {
    if acc.numer().len() + acc.denom().len() > MAX_TERMS {
        return Err(too_large(span, scope, Bound::Terms));
    }
    if !(acc.denom().is_one() && t.denom().is_one()) {
        return check_size(acc, span, scope);
    }
    let terms = acc.numer().terms();
    for (m, _) in t.numer().terms() {
        if let Ok(k) = terms.binary_search_by(|x| x.0.cmp(m)) {
            let c = &terms[k].1;
            if c.numer().bits().max(c.denom().bits()) > MAX_COEFFICIENT_BITS {
                return Err(too_large(span, scope, Bound::Bits));
            }
        }
    }
    Ok(())
}

fn parse_product(input: ParseStream, scope: &Scope, depth: usize) -> syn::Result<RatFunc> {
    let start = input.span();
    let mut acc = parse_unary(input, scope, depth)?;
    loop {
        if input.peek(Token![*]) {
            input.parse::<Token![*]>()?;
            let b = parse_unary(input, scope, depth)?;
            acc = checked_mul(&acc, &b, &mut Spent::default(), start, scope)?;
        } else if input.peek(Token![/]) {
            let slash = input.parse::<Token![/]>()?;
            let span = input.span();
            let d = parse_unary(input, scope, depth)?;
            if let Some(rule) = scope.quotient_rule {
                rule(&acc, &d, scope.symbols).map_err(|m| syn::Error::new(start, m))?;
            }
            let zero = span.join(slash.span).unwrap_or(span);
            // 0/d = 0 for every d ≢ 0: no reciprocal to form (its rationalization can pass the
            // bounds for a d whose quotient is trivially 0).
            if acc.is_zero() {
                if d.is_zero() {
                    return Err(syn::Error::new(
                        zero,
                        format!("division by zero in {}", scope.what),
                    ));
                }
                continue;
            }
            // a/d = a·(1/d): the reciprocal's rationalization and the product are bounded.
            let r = reciprocal(&d, start, scope, || {
                syn::Error::new(zero, format!("division by zero in {}", scope.what))
            })?;
            acc = checked_mul(&acc, &r, &mut Spent::default(), start, scope)?;
        } else {
            return Ok(acc);
        }
    }
}

fn parse_unary(input: ParseStream, scope: &Scope, depth: usize) -> syn::Result<RatFunc> {
    if input.peek(Token![-]) {
        input.parse::<Token![-]>()?;
        let depth = deeper(input, depth)?;
        return Ok(-parse_unary(input, scope, depth)?);
    }
    if input.peek(Token![+]) {
        input.parse::<Token![+]>()?;
        let depth = deeper(input, depth)?;
        return parse_unary(input, scope, depth);
    }
    parse_power(input, scope, depth)
}

/// Terms, greatest |exponent| and greatest coefficient size (bits) of a rational function.
fn size(r: &RatFunc) -> (usize, i64, u64) {
    let mut degree = 0i64;
    let mut bits = 0u64;
    for p in [r.numer(), r.denom()] {
        for (m, c) in p.terms() {
            for &(_, e) in m.factors() {
                degree = degree.max(i64::from(e).abs());
            }
            bits = bits.max(c.numer().bits().max(c.denom().bits()));
        }
    }
    (r.numer().len() + r.denom().len(), degree, bits)
}

/// The range [lowest, highest] of the exponents of each symbol in `p`, a term without the
/// symbol counting as exponent 0 (exponents are negative for Laurent symbols).
fn exponent_ranges(p: &Poly) -> std::collections::BTreeMap<Var, (i64, i64)> {
    let mut d: std::collections::BTreeMap<Var, (i64, i64)> = std::collections::BTreeMap::new();
    for (m, _) in p.terms() {
        for &(v, e) in m.factors() {
            let r = d.entry(v).or_insert((0, 0));
            r.0 = r.0.min(i64::from(e));
            r.1 = r.1.max(i64::from(e));
        }
    }
    d
}

/// A bound on the largest |exponent| of a symbol in p·q: the exponents of the product lie in
/// [low_p + low_q, high_p + high_q] (so L^655 · L^(-655) is bounded by 655, not 1310).
fn product_degree(p: &Poly, q: &Poly) -> i64 {
    let (dp, dq) = (exponent_ranges(p), exponent_ranges(q));
    dp.keys()
        .chain(dq.keys())
        .map(|v| {
            let (lp, hp) = dp.get(v).copied().unwrap_or((0, 0));
            let (lq, hq) = dq.get(v).copied().unwrap_or((0, 0));
            (lp + lq).abs().max((hp + hq).abs())
        })
        .max()
        .unwrap_or(0)
}

/// Which bound of `limits.rs` an intermediate result would pass.
enum Bound {
    Terms,
    Degree,
    Bits,
    /// A product of so many by so many terms.
    Products(usize, usize),
    /// Products of coefficients of so many limbs in all.
    Limbs(u64),
    /// Rationalizing a denominator with so many square roots and sines.
    Rationalize(usize),
    /// A gcd of a normal form past the modular gcd's bounds.
    Gcd,
}

fn too_large(span: Span, scope: &Scope, bound: Bound) -> syn::Error {
    let what = match bound {
        Bound::Terms => format!("more than {MAX_TERMS} terms"),
        Bound::Degree => format!("a degree above {MAX_DEGREE}"),
        Bound::Bits => format!("a coefficient of more than {MAX_COEFFICIENT_BITS} bits"),
        Bound::Products(a, b) => format!("a product of {a} by {b} terms"),
        Bound::Limbs(n) => {
            format!("products of large coefficients ({n} limb products, past {MAX_LIMB_PRODUCTS})")
        }
        Bound::Gcd => format!(
            "a quotient whose normal form needs a gcd past the modular gcd's bounds (more \
             than 256 primes, 2·10⁸ terms or {MAX_GCD_WORK} operations of work)"
        ),
        Bound::Rationalize(k) => format!(
            "rationalizing a denominator with {k} square roots and sines takes more than \
             {MAX_PRODUCTS} term products"
        ),
    };
    syn::Error::new(
        span,
        format!(
            "{} is too large: {what}; omni bounds the input's size",
            scope.what
        ),
    )
}

/// The result of an operation within the limits, or an error at the operation's start.
fn check_size(r: &RatFunc, span: Span, scope: &Scope) -> syn::Result<()> {
    let (terms, degree, bits) = size(r);
    if terms > MAX_TERMS {
        return Err(too_large(span, scope, Bound::Terms));
    }
    if degree > MAX_DEGREE {
        return Err(too_large(span, scope, Bound::Degree));
    }
    if bits > MAX_COEFFICIENT_BITS {
        return Err(too_large(span, scope, Bound::Bits));
    }
    Ok(())
}

/// `1/d` within the limits: the normal form rationalizes d's numerator by conjugates, doubling
/// it once per distinct square root and sine (2ᵏ − 1 conjugates for k of them), so the work is
/// bounded by [`MAX_PRODUCTS`] and the result by [`MAX_TERMS`] before each step is formed.
fn reciprocal(
    d: &RatFunc,
    span: Span,
    scope: &Scope,
    zero: impl FnOnce() -> syn::Error,
) -> syn::Result<RatFunc> {
    d.recip_within(Budget::PARSER).map_err(|e| match e {
        TooLarge::Zero => zero(),
        TooLarge::Gcd => too_large(span, scope, Bound::Gcd),
        TooLarge::Limbs(n) => too_large(span, scope, Bound::Limbs(n)),
        TooLarge::Products(_) | TooLarge::Terms(_) => {
            let atoms = d.numer().vars().into_iter().filter(|v| v.is_algebraic());
            too_large(span, scope, Bound::Rationalize(atoms.count()))
        }
    })
}

/// The work an operation of the parser has done so far: term products and limb products.
#[derive(Clone, Copy, Default)]
struct Spent {
    products: usize,
    limbs: u64,
}

/// Refuses a product whose operands would form more than [`MAX_PRODUCTS`] term products or
/// [`MAX_LIMB_PRODUCTS`] limb products (`spent` of them already used by the operation it
/// belongs to), or whose degree or coefficients would pass the limits, before it is formed.
/// Returns the work it will do.
fn check_work(
    a: &RatFunc,
    b: &RatFunc,
    spent: Spent,
    span: Span,
    scope: &Scope,
) -> syn::Result<Spent> {
    let (ta, _, ba) = size(a);
    let (tb, _, bb) = size(b);
    // Numerators multiply with numerators and denominators with denominators.
    let products = (a.numer().len().saturating_mul(b.numer().len()))
        .saturating_add(a.denom().len().saturating_mul(b.denom().len()));
    if products.saturating_add(spent.products) > MAX_PRODUCTS {
        return Err(too_large(span, scope, Bound::Products(ta, tb)));
    }
    // Likewise in limb products: each term product multiplies a coefficient of a's by one of
    // b's and adds it into the result, a cost quadratic in the size of the product.
    let limbs =
        (a.numer().product_limbs(b.numer())).saturating_add(a.denom().product_limbs(b.denom()));
    let limbs_after = limbs.saturating_add(spent.limbs);
    if limbs_after > MAX_LIMB_PRODUCTS {
        return Err(too_large(span, scope, Bound::Limbs(limbs_after)));
    }
    // The degree of each symbol in the product's numerator is at most the sum of its degrees in
    // the numerators, likewise for the denominators (normal forms: the product's denominator is
    // free of sines and roots already, so nothing is rationalized).
    if product_degree(a.numer(), b.numer()).max(product_degree(a.denom(), b.denom())) > MAX_DEGREE {
        return Err(too_large(span, scope, Bound::Degree));
    }
    if ba + bb > 2 * MAX_COEFFICIENT_BITS {
        return Err(too_large(span, scope, Bound::Bits));
    }
    Ok(Spent { products, limbs })
}

/// `a·b` within the limits; `spent` counts the term products of the enclosing operation.
fn checked_mul(
    a: &RatFunc,
    b: &RatFunc,
    spent: &mut Spent,
    span: Span,
    scope: &Scope,
) -> syn::Result<RatFunc> {
    let w = check_work(a, b, *spent, span, scope)?;
    spent.products += w.products;
    spent.limbs += w.limbs;
    let r = a * b;
    check_size(&r, span, scope)?;
    Ok(r)
}

/// `base^e` by repeated squaring, every step within the limits (so `(x+y+a)^100` and
/// `sin(q)^1000·…` are refused as soon as a step would pass them, not after).
fn checked_pow(base: &RatFunc, e: i32, span: Span, scope: &Scope) -> syn::Result<RatFunc> {
    let b = if e >= 0 {
        base.clone()
    } else {
        reciprocal(base, span, scope, || {
            syn::Error::new(span, format!("negative power of zero in {}", scope.what))
        })?
    };
    let mut n = e.unsigned_abs();
    let (_, degree, bits) = size(&b);
    if degree.saturating_mul(i64::from(n)) > MAX_DEGREE {
        return Err(too_large(span, scope, Bound::Degree));
    }
    if bits.saturating_mul(u64::from(n)) > 2 * MAX_COEFFICIENT_BITS {
        return Err(too_large(span, scope, Bound::Bits));
    }
    let mut acc = RatFunc::one();
    let mut sq = b;
    let mut spent = Spent::default();
    while n > 0 {
        if n & 1 == 1 {
            acc = checked_mul(&acc, &sq, &mut spent, span, scope)?;
        }
        n >>= 1;
        if n > 0 {
            sq = checked_mul(&sq, &sq, &mut spent, span, scope)?;
        }
    }
    Ok(acc)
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
    let too_large = || {
        syn::Error::new(
            lit.span(),
            format!("exponent `{lit}` is too large: omni accepts exponents up to {MAX_EXPONENT}"),
        )
    };
    let v: u32 = lit.base10_parse().map_err(|_| too_large())?;
    if v > MAX_EXPONENT {
        return Err(too_large());
    }
    // Within MAX_EXPONENT, so the conversion cannot fail.
    let v = i32::try_from(v).map_err(|_| too_large())?;
    Ok(if neg { -v } else { v })
}

fn parse_power(input: ParseStream, scope: &Scope, depth: usize) -> syn::Result<RatFunc> {
    let start = input.span();
    let base = parse_atom(input, scope, depth)?;
    // A literal is within the coefficient bound like every result.
    check_size(&base, start, scope)?;
    if input.peek(Token![^]) {
        input.parse::<Token![^]>()?;
        let e = parse_exponent(input)?;
        let r = checked_pow(&base, e, start, scope)?;
        if input.peek(Token![^]) {
            return Err(input.error("chained powers are ambiguous: add parentheses, e.g. (x^2)^3"));
        }
        return Ok(r);
    }
    Ok(base)
}

/// Reads a decimal literal exactly; the message says what is wrong with it, quoting `shown`.
fn decimal(text: &str, shown: &str) -> Result<Q, String> {
    let (mant, exp) = match text.find(['e', 'E']) {
        Some(k) => {
            let e = &text[k + 1..];
            let e = e.strip_prefix('+').unwrap_or(e);
            let (neg, digits) = match e.strip_prefix('-') {
                Some(d) => (true, d),
                None => (false, e),
            };
            let v: u32 = digits
                .parse()
                .ok()
                .filter(|v| *v <= MAX_DECIMAL_EXPONENT)
                .ok_or_else(|| {
                    format!(
                        "the exponent of `{shown}` is too large: omni accepts decimal \
                         exponents up to {MAX_DECIMAL_EXPONENT}"
                    )
                })?;
            (&text[..k], if neg { -i64::from(v) } else { i64::from(v) })
        }
        None => (text, 0),
    };
    let (int, frac) = match mant.find('.') {
        Some(k) => (&mant[..k], &mant[k + 1..]),
        None => (mant, ""),
    };
    let digits = format!("{int}{frac}");
    let n: BigInt = digits
        .parse()
        .map_err(|_| format!("decimal literal `{shown}` could not be read"))?;
    // |exp| ≤ MAX_DECIMAL_EXPONENT, and frac.len() ≤ MAX_LITERAL_DIGITS by the check of the raw
    // token in `parse_atom`, so this is small.
    let scale = exp - frac.len() as i64;
    let ten = Q::from_integer(BigInt::from(10));
    let f = num_traits::pow(ten, scale.unsigned_abs() as usize);
    Ok(Q::from_integer(n) * if scale >= 0 { f } else { f.recip() })
}

/// Refuses a literal (quoted as `shown`) of more than [`MAX_LITERAL_DIGITS`] digits.
fn check_digits(digits: usize, shown: &str) -> Result<(), String> {
    if digits > MAX_LITERAL_DIGITS {
        return Err(format!(
            "the literal `{shown}` has {digits} digits: omni accepts literals of up to \
             {MAX_LITERAL_DIGITS} digits"
        ));
    }
    Ok(())
}

fn parse_atom(input: ParseStream, scope: &Scope, depth: usize) -> syn::Result<RatFunc> {
    // syn reads a literal's value when it is peeked, in time quadratic in its length: measure
    // the raw token first (this bounds the digits of every integer and decimal literal).
    if let Some((lit, _)) = input.cursor().literal() {
        let text = lit.to_string();
        // Hexadecimal digits count too: syn converts `0xFF…` to decimal digits as well.
        let digits = text.bytes().filter(u8::is_ascii_hexdigit).count();
        check_digits(digits, &short(&text)).map_err(|e| syn::Error::new(lit.span(), e))?;
    }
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
        let v = decimal(lit.base10_digits(), &short(&lit.to_string()))
            .map_err(|e| syn::Error::new(lit.span(), e))?;
        return Ok(RatFunc::from(v));
    }
    if input.peek(syn::token::Paren) {
        let depth = deeper(input, depth)?;
        let content;
        syn::parenthesized!(content in input);
        let e = parse_sum(&content, scope, depth)?;
        if !content.is_empty() {
            return Err(content.error("unexpected token in parentheses"));
        }
        return Ok(e);
    }
    if input.peek(Ident) {
        let id: Ident = input.parse()?;
        if input.peek(syn::token::Paren) {
            let depth = deeper(input, depth)?;
            let content;
            syn::parenthesized!(content in input);
            return call(&id, &content, scope, depth);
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
    if let Some(k) = scope.definitions.iter().position(|(n, _)| *n == name) {
        let v = &scope.definitions[k].1;
        return match refused_symbol(v, scope) {
            None => Ok(v.clone()),
            Some(bad) => Err(refused_definition(id, k, bad, scope)),
        };
    }
    match scope.symbols.id(&name) {
        Some(i) => {
            let kind = scope.symbols.get(i).kind;
            if !(scope.allowed)(kind) {
                let hint = match kind {
                    SymbolKind::Pseudovelocity if scope.what == "the kinetic energy" => {
                        "; the kinetic energy is written in the velocities, e.g. dot(x)"
                    }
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

/// The first symbol of `v` (in the order of the table) whose kind the scope
/// refuses: a coordinate's sine or cosine counts as the coordinate, an algebraic constant √p
/// as nothing.
fn refused_symbol(v: &RatFunc, scope: &Scope) -> Option<SymbolId> {
    v.symbol_ids()
        .into_iter()
        .find(|&i| !(scope.allowed)(scope.symbols.get(i).kind))
}

/// The error for a use of definition `k` whose value holds `bad`, a symbol its place refuses:
/// at the use, and, when the definition's tokens are known, at the token of the definition
/// (or of an earlier definition it uses) where the symbol was written, found by reading the
/// definition again in the scope of the use.
fn refused_definition(id: &Ident, k: usize, bad: SymbolId, scope: &Scope) -> syn::Error {
    let name = id.to_string();
    let s = scope.symbols.get(bad);
    let mut err = syn::Error::new(
        id.span(),
        format!(
            "`{name}` stands for an expression in `{}`, {}, which cannot appear in {}",
            s.name,
            kind_name(s.kind),
            scope.what
        ),
    );
    let Some(tokens) = scope.written.get(k) else {
        return err;
    };
    let inner = Scope {
        definitions: &scope.definitions[..k],
        written: &scope.written[..k],
        ..*scope
    };
    let parser = |input: ParseStream| parse_expr(input, &inner);
    if let Err(at) = parser.parse2(tokens.clone()) {
        for e in at {
            err.combine(syn::Error::new(
                e.span(),
                format!("{e} (written in `define({name} = ...)`)"),
            ));
        }
    }
    err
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

fn call(f: &Ident, content: ParseStream, scope: &Scope, depth: usize) -> syn::Result<RatFunc> {
    let name = f.to_string();
    match name.as_str() {
        "sin" | "cos" | "tan" => {
            let span = content.span();
            if content.is_empty() {
                return Err(syn::Error::new(
                    span,
                    format!("`{name}` takes one argument, e.g. {name}(theta)"),
                ));
            }
            let arg = parse_sum(content, scope, depth)?;
            if !content.is_empty() {
                return Err(content.error(format!("`{name}` takes one argument")));
            }
            let terms = angle_terms(&name, &arg, scope).map_err(|m| syn::Error::new(span, m))?;
            let (c, s) = cos_sin_of_sum(&terms, span, scope)?;
            match name.as_str() {
                "sin" => Ok(s),
                "cos" => Ok(c),
                _ => {
                    if let Some(rule) = scope.quotient_rule {
                        rule(&s, &c, scope.symbols).map_err(|m| syn::Error::new(span, m))?;
                    }
                    check_work(&s, &c, Spent::default(), span, scope)?;
                    // cos x is never the zero polynomial: a normal form of atoms.
                    let t = s.checked_div(&c).ok_or_else(|| {
                        syn::Error::new(span, format!("tan of a right angle in {}", scope.what))
                    })?;
                    check_size(&t, span, scope)?;
                    Ok(t)
                }
            }
        }
        "dot" | "ddot" => {
            let msg = format!("`{name}` takes one coordinate, e.g. {name}(x)");
            let id = single_ident(content, &msg)?;
            let key = format!("{name}({id})");
            match scope.symbols.id(&key) {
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
            let arg = parse_sum(content, scope, depth)?;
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
            sqrt_rational(&c).map_err(|e| syn::Error::new(span, e.to_string()))
        }
        _ => Err(syn::Error::new(
            f.span(),
            format!(
                "unknown function `{name}`: the functions are sin, cos, tan, sqrt, dot and ddot"
            ),
        )),
    }
}

/// The argument of `sin`/`cos`/`tan` as an integer combination Σ kᵢ·qᵢ of symbols (coordinates,
/// parameters, free symbols), each (the symbol's variable, kᵢ): what the angle-addition and
/// multiple-angle formulas expand exactly into the atoms sin qᵢ, cos qᵢ. Anything else (a
/// fraction of an angle, a product, a constant term) has no exact expansion in those atoms and
/// is refused with what is wrong.
fn angle_terms(name: &str, arg: &RatFunc, scope: &Scope) -> Result<Vec<(Var, i64)>, String> {
    let hint = format!(
        "`{name}` takes an integer combination of coordinates or parameters, e.g. \
         {name}(theta), {name}(theta1 - theta2) or {name}(2*theta)"
    );
    if !arg.denom().is_one() {
        return Err(format!(
            "the argument of `{name}` has a denominator in symbols; {hint}"
        ));
    }
    let mut out = Vec::new();
    for (m, c) in arg.numer().terms() {
        let factors = m.factors();
        if factors.is_empty() {
            return Err(format!(
                "the argument of `{name}` has the constant term {c}: sin and cos of a number are \
                 not exact rationals; {hint}"
            ));
        }
        let &[(v, 1)] = factors else {
            return Err(format!(
                "the argument of `{name}` has a product or power of symbols, which omni cannot \
                 expand into sines and cosines of the symbols; {hint}"
            ));
        };
        if !matches!(v.role(), Role::Real | Role::NonZero) {
            return Err(format!(
                "the argument of `{name}` contains a sine, cosine or square root; {hint}"
            ));
        }
        let kind = scope.symbols.get_var(v).kind;
        if !matches!(
            kind,
            SymbolKind::Coordinate | SymbolKind::Parameter | SymbolKind::Other
        ) {
            return Err(format!(
                "`{}` is {}; {hint}",
                scope.symbols.get_var(v).name,
                kind_name(kind)
            ));
        }
        let bound = i64::from(MAX_MULTIPLE_ANGLE);
        let k = c
            .is_integer()
            .then(|| i64::try_from(c.numer()).ok())
            .flatten()
            .filter(|k| k.abs() <= bound)
            .ok_or_else(|| {
                if c.is_integer() {
                    format!(
                        "the multiple {c} of `{}` in `{name}` is too large: omni expands \
                         multiple angles up to {MAX_MULTIPLE_ANGLE}",
                        scope.symbols.get_var(v).name
                    )
                } else {
                    format!(
                        "the argument of `{name}` has the non-integer multiple {c} of `{}`, \
                         which has no exact expansion in sin and cos of `{}`; {hint}",
                        scope.symbols.get_var(v).name,
                        scope.symbols.get_var(v).name
                    )
                }
            })?;
        out.push((v, k));
    }
    Ok(out)
}

/// (cos x, sin x) of x = Σ kᵢ·qᵢ in the atoms: the rotation e^{ix} = ∏ (cos qᵢ + i sin qᵢ)^{kᵢ}
/// multiplied out as pairs, by repeated squaring for the multiples, every product within the
/// parser's bounds (the normal form reduces sin² = 1 − cos² as it goes).
fn cos_sin_of_sum(
    terms: &[(Var, i64)],
    span: Span,
    scope: &Scope,
) -> syn::Result<(RatFunc, RatFunc)> {
    let mut spent = Spent::default();
    // (a + ib)(c + id) = (ac − bd) + i(ad + bc).
    let mut rotate = |x: &(RatFunc, RatFunc), y: &(RatFunc, RatFunc)| -> syn::Result<_> {
        let ac = checked_mul(&x.0, &y.0, &mut spent, span, scope)?;
        let bd = checked_mul(&x.1, &y.1, &mut spent, span, scope)?;
        let ad = checked_mul(&x.0, &y.1, &mut spent, span, scope)?;
        let bc = checked_mul(&x.1, &y.0, &mut spent, span, scope)?;
        let r = (&ac - &bd, &ad + &bc);
        check_size(&r.0, span, scope)?;
        check_size(&r.1, span, scope)?;
        Ok(r)
    };
    let mut acc = (RatFunc::one(), RatFunc::zero());
    for &(v, k) in terms {
        let atom = |role| RatFunc::var(v.with_role(role));
        // cos(−q) = cos q, sin(−q) = −sin q.
        let mut sq = (atom(Role::Cos), atom(Role::Sin));
        if k < 0 {
            sq.1 = -&sq.1;
        }
        let mut n = k.unsigned_abs();
        let mut power = (RatFunc::one(), RatFunc::zero());
        while n > 0 {
            if n & 1 == 1 {
                power = rotate(&power, &sq)?;
            }
            n >>= 1;
            if n > 0 {
                sq = rotate(&sq, &sq)?;
            }
        }
        acc = rotate(&acc, &power)?;
    }
    Ok(acc)
}

/// A literal as quoted in a message: at most 40 characters, the middle elided.
fn short(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    if chars.len() <= 40 {
        return text.to_string();
    }
    // By characters: a literal's suffix may hold any identifier characters (`1XŽΣ…`).
    let head: String = chars[..20].iter().collect();
    let tail: String = chars[chars.len() - 10..].iter().collect();
    format!("{head}…{tail}")
}
