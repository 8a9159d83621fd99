//! Printing in three forms: Unicode (for people and snapshots), ASCII (declared identifiers,
//! `+ - * /`, `^` for integer powers, `sin() cos() sqrt()`; parsed back by `parse.rs`) and LaTeX.
//! Output depends only on the expression and the symbol table, so it is deterministic.

use super::poly::{Monomial, Poly, Q};
use super::ratfunc::RatFunc;
use super::var::{Role, Symbols, Var};
use num_bigint::{BigInt, BigUint};
use num_traits::{One, Signed};

/// The three printed forms.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Format {
    /// Unicode: Λ⁻¹ν₂ν₃, cos θ, √3.
    Unicode,
    /// Plain ASCII, parseable back: `nu2*nu3/Lambda`, `cos(theta)`, `sqrt(3)`.
    Ascii,
    /// LaTeX: `\Lambda^{-1} \nu_{2} \nu_{3}`.
    Latex,
}

/// Prints expressions whose variables belong to a symbol table.
#[derive(Clone, Copy)]
pub struct Printer<'a> {
    symbols: &'a Symbols,
}

const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

fn superscript(e: i32) -> String {
    let mut s = String::new();
    if e < 0 {
        s.push('⁻');
    }
    for c in e.unsigned_abs().to_string().chars() {
        s.push(SUPERSCRIPT[c.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

/// Visible width of a display name, ignoring combining marks and subscripts.
fn is_single_glyph(s: &str) -> bool {
    s.chars()
        .filter(|c| !('\u{0300}'..='\u{036f}').contains(c) && !('₀'..='₉').contains(c))
        .count()
        == 1
}

impl<'a> Printer<'a> {
    /// A printer for the given table.
    pub fn new(symbols: &'a Symbols) -> Self {
        Printer { symbols }
    }

    /// The table.
    pub fn symbols(&self) -> &'a Symbols {
        self.symbols
    }

    /// Prints a rational function.
    pub fn print(&self, r: &RatFunc, f: Format) -> String {
        if r.denom().is_one() {
            return self.poly(r.numer(), f);
        }
        // Rational coefficients of the numerator are cleared into the denominator:
        // −ρu₁/(2(ρ² + 2σ²)), not −ρu₁/2/(ρ² + 2σ²).
        let mut l = BigInt::from(1);
        for (_, c) in r.numer().terms() {
            l = num_integer::Integer::lcm(&l, &c.denom());
        }
        let num = if l == BigInt::from(1) {
            r.numer().clone()
        } else {
            r.numer().scale(&Q::from_integer(l.clone()))
        };
        self.fraction(&num, r.denom(), &l, f)
    }

    /// num / (k·den), with the numerator's monomial content in front.
    fn fraction(&self, num: &Poly, den: &Poly, k: &BigInt, f: Format) -> String {
        // Factor the numerator's monomial content out front: Λ⁻¹ν₂ν₃(1 + λ²ρ²)/(1 + 2λ²).
        let content = monomial_content(num);
        if !content.is_one() && num.len() > 1 {
            let rest = num.mul_monomial(&Poly::monomial_inverse(&content));
            let head = self.term(&content, &Q::one(), f);
            let body = self.fraction(&rest, den, k, f);
            return match f {
                Format::Ascii => format!("{head}*{body}"),
                Format::Latex => format!("{head} {body}"),
                Format::Unicode => format!("{head}·{body}"),
            };
        }
        let one = BigInt::from(1);
        let n = self.poly(num, f);
        let d = self.poly(den, f);
        let den_simple =
            den.len() == 1 && den.terms()[0].0.factors().len() <= 1 && den.terms()[0].1.is_one();
        match f {
            Format::Latex => {
                let d = if *k == one {
                    d
                } else if den.len() > 1 {
                    format!("{k} \\left({d}\\right)")
                } else {
                    format!("{k} {d}")
                };
                format!("\\frac{{{n}}}{{{d}}}")
            }
            _ => {
                let n = if num.len() > 1 { format!("({n})") } else { n };
                let d = if *k == one {
                    if den_simple {
                        d
                    } else {
                        format!("({d})")
                    }
                } else {
                    let inner = if den.len() > 1 { format!("({d})") } else { d };
                    match f {
                        Format::Ascii => format!("({k}*{inner})"),
                        _ => {
                            let glyph = den.len() > 1
                                || is_single_glyph(&self.poly(den, f))
                                || den.terms()[0].0.factors().len() > 1;
                            if glyph {
                                format!("({k}{inner})")
                            } else {
                                format!("({k}·{inner})")
                            }
                        }
                    }
                };
                format!("{n}/{d}")
            }
        }
    }

    /// Prints a linear combination Σ c_k·name_k, signs at the joints and unit coefficients
    /// left out: `dφ_R − dφ_L`, `ω₂ − ω₃`, `2dx − (cos θ)dy`. Zero coefficients are skipped; an
    /// empty combination is `0`.
    pub fn combination(&self, terms: &[(&RatFunc, &str)], f: Format) -> String {
        let sep = match f {
            Format::Ascii => "*",
            Format::Latex => " ",
            Format::Unicode => "",
        };
        let parts: Vec<(bool, String)> = terms
            .iter()
            .filter(|(c, _)| !c.is_zero())
            .map(|(c, name)| {
                let single = c.numer().len() == 1;
                let neg = single && c.numer().leading_coefficient().is_negative();
                let c = if neg { -*c } else { (*c).clone() };
                let body = if c.is_one() {
                    name.to_string()
                } else if c.numer().is_constant() && c.denom().is_one() {
                    format!("{}{sep}{name}", self.print(&c, f))
                } else {
                    format!("({}){sep}{name}", self.print(&c, f))
                };
                (neg, body)
            })
            .collect();
        if parts.is_empty() {
            return "0".to_string();
        }
        join_signed(parts, f)
    }

    /// Prints a polynomial; terms in order of increasing total degree, then canonical order.
    pub fn poly(&self, p: &Poly, f: Format) -> String {
        if p.is_zero() {
            return "0".to_string();
        }
        let mut terms: Vec<&(Monomial, Q)> = p.terms().iter().collect();
        terms.sort_by_key(|t| t.0.total_degree());
        let parts = terms
            .into_iter()
            .map(|(m, c)| (c.is_negative(), self.term(m, &c.abs(), f)))
            .collect();
        join_signed(parts, f)
    }

    /// Prints a polynomial collected in the powers of `v`, highest first:
    /// `(…)v² + (…)v + …`.
    pub fn collected(&self, p: &Poly, v: Var, f: Format) -> String {
        if p.is_zero() {
            return "0".to_string();
        }
        let groups = p.coefficients_in(v);
        // (negative, body): a one-term coefficient joins its power of v as one term, so its
        // sign goes to the joint (− u₃ω², not + (−u₃)ω²).
        let mut parts: Vec<(bool, String)> = Vec::new();
        for (e, c) in groups.iter().rev() {
            let vm = Monomial::var(v, *e);
            if c.len() == 1 {
                let (m, k) = &c.terms()[0];
                parts.push((k.is_negative(), self.term(&m.mul(&vm), &k.abs(), f)));
                continue;
            }
            let head = self.poly(c, f);
            if *e == 0 {
                parts.push((false, format!("({head})")));
                continue;
            }
            let vs = self.term(&vm, &Q::one(), f);
            let sep = match f {
                Format::Ascii => "*",
                Format::Latex => " ",
                Format::Unicode => "",
            };
            parts.push((false, format!("({head}){sep}{vs}")));
        }
        join_signed(parts, f)
    }

    fn atom(&self, v: Var, f: Format) -> String {
        match v.role() {
            Role::Real | Role::NonZero => {
                let s = self.symbols.get_var(v);
                match f {
                    Format::Unicode => s.unicode.clone(),
                    Format::Ascii => s.name.clone(),
                    Format::Latex => s.latex.clone(),
                }
            }
            Role::Cos | Role::Sin => {
                let s = self.symbols.get_var(v);
                let fun = if v.role() == Role::Cos { "cos" } else { "sin" };
                match f {
                    Format::Unicode => format!("{fun} {}", s.unicode),
                    Format::Ascii => format!("{fun}({})", s.name),
                    Format::Latex => format!("\\{fun}{{{}}}", s.latex),
                }
            }
            Role::Sqrt => root(&BigUint::from(v.raw()), f),
        }
    }

    /// A factor of a printed monomial: a power of a variable, or the product of its √ atoms.
    fn factor(&self, x: &Factor, f: Format) -> String {
        match x {
            Factor::Power(v, e) => self.power(*v, *e, f),
            Factor::Root(n) => root(n, f),
        }
    }

    fn factor_atom(&self, x: &Factor, f: Format) -> String {
        match x {
            Factor::Power(v, _) => self.atom(*v, f),
            Factor::Root(n) => root(n, f),
        }
    }

    fn power(&self, v: Var, e: i32, f: Format) -> String {
        let a = self.atom(v, f);
        if e == 1 {
            return a;
        }
        match f {
            Format::Unicode => {
                if matches!(v.role(), Role::Cos | Role::Sin) {
                    // cos²θ
                    let s = self.symbols.get_var(v);
                    let fun = if v.role() == Role::Cos { "cos" } else { "sin" };
                    format!("{fun}{} {}", superscript(e), s.unicode)
                } else {
                    format!("{a}{}", superscript(e))
                }
            }
            Format::Ascii => format!("{a}^{e}"),
            Format::Latex => {
                if matches!(v.role(), Role::Cos | Role::Sin) {
                    let s = self.symbols.get_var(v);
                    let fun = if v.role() == Role::Cos { "cos" } else { "sin" };
                    format!("\\{fun}^{{{e}}}{{{}}}", s.latex)
                } else {
                    format!("{a}^{{{e}}}")
                }
            }
        }
    }

    /// One term with a nonnegative coefficient.
    fn term(&self, m: &Monomial, c: &Q, f: Format) -> String {
        let (cn, cd) = (c.numer().clone(), c.denom().clone());
        match f {
            Format::Unicode => {
                // Juxtapose single glyphs (MR²ν₁); separate longer names and atoms by a dot.
                let mut pieces: Vec<(String, bool)> = Vec::new();
                if m.is_one() || !cn.is_one() {
                    pieces.push((cn.to_string(), false));
                }
                for x in factors(m) {
                    let multi = !is_single_glyph(&self.factor_atom(&x, f));
                    pieces.push((self.factor(&x, f), multi));
                }
                let mut s = String::new();
                for (i, (p, multi)) in pieces.iter().enumerate() {
                    if i > 0 && (*multi || pieces[i - 1].1) {
                        s.push('·');
                    }
                    s.push_str(p);
                }
                if !cd.is_one() {
                    s.push('/');
                    s.push_str(&cd.to_string());
                }
                s
            }
            Format::Ascii => {
                let mut num: Vec<String> = Vec::new();
                let mut den: Vec<String> = Vec::new();
                if !cn.is_one() {
                    num.push(cn.to_string());
                }
                if !cd.is_one() {
                    den.push(cd.to_string());
                }
                for x in factors(m) {
                    match x {
                        Factor::Power(v, e) if e < 0 => den.push(self.power(v, -e, f)),
                        x => num.push(self.factor(&x, f)),
                    }
                }
                let n = if num.is_empty() {
                    "1".to_string()
                } else {
                    num.join("*")
                };
                match den.len() {
                    0 => n,
                    1 => format!("{n}/{}", den[0]),
                    _ => format!("{n}/({})", den.join("*")),
                }
            }
            Format::Latex => {
                let mut parts: Vec<String> = Vec::new();
                for x in factors(m) {
                    parts.push(self.factor(&x, f));
                }
                let body = parts.join(" ");
                if cd.is_one() {
                    if m.is_one() {
                        cn.to_string()
                    } else if cn.is_one() {
                        body
                    } else {
                        format!("{cn} {body}")
                    }
                } else if m.is_one() {
                    format!("\\frac{{{cn}}}{{{cd}}}")
                } else {
                    format!("\\frac{{{cn}}}{{{cd}}} {body}")
                }
            }
        }
    }
}

/// A printed factor of a monomial.
enum Factor {
    /// `v^e`.
    Power(Var, i32),
    /// The product of the monomial's √ atoms, `√n` with n square-free.
    Root(BigUint),
}

/// The factors of a monomial in canonical order, its √ atoms (primes, exponent 1 in normal form)
/// merged into one `√n` at the place of the first: √2·√3·x prints as √6·x.
fn factors(m: &Monomial) -> Vec<Factor> {
    let mut out: Vec<Factor> = Vec::with_capacity(m.factors().len());
    let mut at: Option<usize> = None;
    for &(v, e) in m.factors() {
        if v.role() != Role::Sqrt || e != 1 {
            out.push(Factor::Power(v, e));
            continue;
        }
        match at {
            Some(k) => {
                if let Factor::Root(n) = &mut out[k] {
                    *n *= v.raw();
                }
            }
            None => {
                at = Some(out.len());
                out.push(Factor::Root(BigUint::from(v.raw())));
            }
        }
    }
    out
}

fn root(n: &BigUint, f: Format) -> String {
    match f {
        Format::Unicode => format!("√{n}"),
        Format::Ascii => format!("sqrt({n})"),
        Format::Latex => format!("\\sqrt{{{n}}}"),
    }
}

/// The monomial dividing every term (minimal exponents of the plain variables).
fn monomial_content(p: &Poly) -> Monomial {
    let mut f = Vec::new();
    for v in p.vars() {
        if matches!(v.role(), Role::Real | Role::NonZero) {
            let e = p.min_degree(v).unwrap_or(0);
            if e != 0 {
                f.push((v, e));
            }
        }
    }
    Monomial::from_factors(f)
}

/// Prints a rational number in the given form.
pub fn print_rational(c: &Q, f: Format) -> String {
    let (n, d) = (c.numer(), c.denom());
    if d == BigInt::one() {
        return n.to_string();
    }
    match f {
        Format::Latex => {
            if n.is_negative() {
                format!("-\\frac{{{}}}{{{d}}}", -n)
            } else {
                format!("\\frac{{{n}}}{{{d}}}")
            }
        }
        _ => format!("{n}/{d}"),
    }
}

/// Terms joined with their signs at the joints: `a − b + c`, a leading minus on the first.
/// Each part is `(negative, body)`, the body printed without its sign.
pub fn join_signed(parts: Vec<(bool, String)>, f: Format) -> String {
    let minus = if f == Format::Unicode { "−" } else { "-" };
    let mut out = String::new();
    for (i, (neg, body)) in parts.into_iter().enumerate() {
        match (i, neg) {
            (0, false) => {}
            (0, true) => out.push_str(minus),
            (_, false) => out.push_str(" + "),
            (_, true) => {
                out.push(' ');
                out.push_str(minus);
                out.push(' ');
            }
        }
        out.push_str(&body);
    }
    out
}
