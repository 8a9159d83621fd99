//! Formulas the way a paper writes them: an exact [`RatFunc`] becomes a display tree ([`Node`])
//! with the common factors of a sum taken out (`MR²(…)/2`), terms sharing a parameter factor
//! grouped (`Λ⁻¹ν₂ν₃ − c(ν₁ + ΔΛ⁻¹ν₃)`), a quadratic form written ½c·νᵀAν, the model's named
//! abbreviations used (A₁, A₂, A₃, κ when the model defines them) and a polynomial collected in
//! a variable. Every node has an exact value ([`Node::value`]): the tree is only another way
//! of writing the same rational function, and the tests evaluate each displayed form back.
//! The shape depends only on the expression, the symbol table and the abbreviations, so it is
//! deterministic. The renderers of this file give Unicode, LaTeX and ASCII; `mathml.rs` gives
//! MathML from the same tree.

use num_traits::{One, Zero};
use omni_core::algebra::{Format, Matrix, Monomial, Poly, Printer, RatFunc, Role, SymbolKind};
use omni_core::algebra::{Symbols, Var, Q};
use std::cell::OnceCell;

/// A name shown for a quantity, in the three printed forms.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Name {
    /// Unicode (`A₁`, `κ`).
    pub unicode: String,
    /// LaTeX (`A_{1}`, `\kappa`).
    pub latex: String,
    /// ASCII (`A1`, `kappa`), the identifier a model description uses.
    pub ascii: String,
}

impl Name {
    /// The displays of an identifier (`A1` → A₁, `kappa` → κ).
    pub fn of_identifier(id: &str) -> Name {
        let (unicode, latex) = omni_core::algebra::var::default_display(id);
        Name {
            unicode,
            latex,
            ascii: id.to_string(),
        }
    }
}

/// A named abbreviation of a model (`define(A1 = 1 + lambda^2)`): its name and exact value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Abbreviation {
    /// How it is written.
    pub name: Name,
    /// What it stands for, in the model's symbols.
    pub value: RatFunc,
}

/// A displayed expression.
///
/// Invariants (kept by [`Display`], relied on by the renderers): a [`Node::Product`]'s
/// coefficient is positive and its factors are never [`Node::Neg`] or [`Node::Number`]; a
/// [`Node::Sum`] has at least two terms; a sign is a [`Node::Neg`] at the top or as a term of a
/// sum.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Node {
    /// A nonnegative rational number.
    Number(Q),
    /// A monomial with coefficient 1 (not the empty one), printed as the printer prints it.
    Monomial(Monomial),
    /// A power of a named abbreviation (exponent ≥ 1).
    Abbrev(Abbreviation, i32),
    /// The negative of a node.
    Neg(Box<Node>),
    /// A sum, terms in reading order.
    Sum(Vec<Node>),
    /// `coeff · ∏ factors / ∏ denominator`.
    Product {
        /// A positive rational.
        coeff: Q,
        /// Factors of the numerator.
        factors: Vec<Node>,
        /// Factors of the denominator (empty for none).
        denominator: Vec<Node>,
    },
    /// `½ · coeff · vᵀ M v`, with `form` the exact value of vᵀMv.
    Quadratic {
        /// The factor c.
        coeff: Box<Node>,
        /// The vector's name (ν).
        vector: Name,
        /// The matrix's name (A).
        matrix: Name,
        /// vᵀMv as a rational function.
        form: RatFunc,
    },
}

impl Node {
    /// The exact value; `None` only for a tree with a zero denominator, which [`Display`]
    /// never builds.
    pub fn value(&self) -> Option<RatFunc> {
        Some(match self {
            Node::Number(q) => RatFunc::from(q.clone()),
            Node::Monomial(m) => RatFunc::from(Poly::term(m.clone(), Q::one())),
            Node::Abbrev(a, e) => a.value.pow(*e)?,
            Node::Neg(n) => -n.value()?,
            Node::Sum(ts) => {
                let mut s = RatFunc::zero();
                for t in ts {
                    s = &s + &t.value()?;
                }
                s
            }
            Node::Product {
                coeff,
                factors,
                denominator,
            } => {
                let mut n = RatFunc::from(coeff.clone());
                for f in factors {
                    n = &n * &f.value()?;
                }
                for d in denominator {
                    n = n.checked_div(&d.value()?)?;
                }
                n
            }
            Node::Quadratic { coeff, form, .. } => {
                (&coeff.value()? * form).scale(&Q::new(1.into(), 2.into()))
            }
        })
    }

    fn is_sum(&self) -> bool {
        matches!(self, Node::Sum(_))
    }

    /// The node in a printed form. In ASCII an abbreviation is written by its identifier (the
    /// form parses back with the model's definitions in scope); [`super::document::Shown`]
    /// writes ASCII without abbreviations.
    pub fn render(&self, p: &Printer, f: Format) -> String {
        match self {
            Node::Number(q) => omni_core::algebra::print::print_rational(q, f),
            Node::Monomial(m) => p.poly(&Poly::term(m.clone(), Q::one()), f),
            Node::Abbrev(a, e) => {
                let n = match f {
                    Format::Unicode => &a.name.unicode,
                    Format::Latex => &a.name.latex,
                    Format::Ascii => &a.name.ascii,
                };
                match (e, f) {
                    (1, _) => n.clone(),
                    (_, Format::Unicode) => format!("{n}{}", superscript(*e)),
                    (_, Format::Latex) => format!("{n}^{{{e}}}"),
                    (_, Format::Ascii) => format!("{n}^{e}"),
                }
            }
            Node::Neg(n) => format!("{}{}", minus(f), n.negated_body(p, f)),
            Node::Sum(ts) => {
                let mut o = String::new();
                for (i, t) in ts.iter().enumerate() {
                    match (i, t) {
                        (0, _) => o.push_str(&t.render(p, f)),
                        (_, Node::Neg(n)) => {
                            o.push_str(&format!(" {} {}", minus(f), n.negated_body(p, f)));
                        }
                        // A sum inside a sum keeps its parentheses.
                        (_, Node::Sum(_)) => {
                            o.push_str(" + ");
                            o.push_str(&paren(&t.render(p, f), f));
                        }
                        _ => {
                            o.push_str(" + ");
                            o.push_str(&t.render(p, f));
                        }
                    }
                }
                o
            }
            Node::Product {
                coeff,
                factors,
                denominator,
            } => product(p, f, coeff, factors, denominator),
            Node::Quadratic {
                coeff,
                vector,
                matrix,
                form,
            } => quadratic(p, f, coeff, vector, matrix, form),
        }
    }

    /// The node after a minus sign: a sum in parentheses.
    fn negated_body(&self, p: &Printer, f: Format) -> String {
        let body = self.render(p, f);
        if self.is_sum() {
            paren(&body, f)
        } else {
            body
        }
    }
}

/// ½ c vᵀMv: the quadratic form by its matrix's name in Unicode and LaTeX, written out in
/// ASCII (which has no matrices).
/// The work (units of `omni_core::algebra::budget`, about one machine operation each) the
/// display may spend looking for L* = ½c·νᵀAν + …: about a second here. The built-ins take at
/// most 2·10⁴ (`sleigh-train-1`), the train with three trailers 4.5·10⁷.
pub const QUADRATIC_WORK: u64 = 100_000_000;

fn quadratic(
    p: &Printer,
    f: Format,
    coeff: &Node,
    vector: &Name,
    matrix: &Name,
    form: &RatFunc,
) -> String {
    let c = coeff.render(p, f);
    let simple = matches!(coeff, Node::Monomial(_) | Node::Abbrev(..))
        || matches!(coeff, Node::Product { denominator, factors, .. }
            if denominator.is_empty() && !factors.iter().any(Node::is_sum));
    let one = matches!(coeff, Node::Number(q) if q.is_one());
    match f {
        Format::Unicode => {
            let c = if one {
                String::new()
            } else if simple {
                c
            } else {
                format!("({c})·")
            };
            let dot = if one || c.ends_with('·') { "" } else { "·" };
            format!(
                "½{c}{dot}{v}ᵀ{m}{v}",
                v = vector.unicode,
                m = matrix.unicode
            )
        }
        Format::Latex => {
            let c = if one {
                String::new()
            } else if simple {
                format!("{c} \\, ")
            } else {
                format!("\\left({c}\\right) ")
            };
            format!(
                "\\frac{{1}}{{2}} {c}{v}^{{\\mathsf{{T}}}} {m} {v}",
                v = vector.latex,
                m = matrix.latex
            )
        }
        Format::Ascii => {
            let d = Display::plain(p.symbols());
            let inner = d.expr(form).render(p, f);
            format!("{}*({inner})/2", paren(&c, f))
        }
    }
}

fn minus(f: Format) -> &'static str {
    if f == Format::Unicode {
        "−"
    } else {
        "-"
    }
}

fn paren(s: &str, f: Format) -> String {
    match f {
        Format::Latex => format!("\\left({s}\\right)"),
        _ => format!("({s})"),
    }
}

fn superscript(e: i32) -> String {
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if e < 0 {
        s.push('⁻');
    }
    for c in e.unsigned_abs().to_string().chars() {
        s.push(SUP[c.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

/// Whether a printed Unicode piece is one glyph (ν₁, κ, A₃², MR² count as juxtaposable).
fn juxtaposable(s: &str) -> bool {
    !s.contains(['·', ' ', '(', '/'])
}

/// The pieces of one side of a fraction: the integer, then the factors (sums in parentheses).
fn pieces(p: &Printer, f: Format, k: &Q, nodes: &[Node]) -> Vec<String> {
    let mut out = Vec::new();
    if !k.is_one() || nodes.is_empty() {
        out.push(k.to_string());
    }
    for n in nodes {
        let s = n.render(p, f);
        out.push(if n.is_sum() { paren(&s, f) } else { s });
    }
    out
}

fn join(f: Format, parts: &[String]) -> String {
    match f {
        Format::Ascii => parts.join("*"),
        Format::Latex => parts.join(" "),
        Format::Unicode => {
            let mut o = String::new();
            for (i, s) in parts.iter().enumerate() {
                if i > 0 {
                    let prev = &parts[i - 1];
                    // 2λ², MR²(…), κA₃: juxtaposed; cos θ and longer names set off by a dot.
                    let digit = prev.chars().all(|c| c.is_ascii_digit());
                    let glue = (digit && !s.starts_with(|c: char| c.is_ascii_digit()))
                        || (juxtaposable(prev) && (juxtaposable(s) || s.starts_with('(')))
                        || (prev.ends_with(')') && juxtaposable(s));
                    if !glue {
                        o.push('·');
                    }
                }
                o.push_str(s);
            }
            o
        }
    }
}

fn product(p: &Printer, f: Format, coeff: &Q, factors: &[Node], den: &[Node]) -> String {
    // ASCII has no negative exponents in a product: Λ⁻¹(v − Δc) is (v - Delta*c)/Lambda.
    if f == Format::Ascii {
        if let Some((num, under)) = negative_powers_under(factors, den) {
            return product(p, f, coeff, &num, &under);
        }
    }
    let num = pieces(p, f, &Q::from_integer(coeff.numer().clone()), factors);
    let has_den = !den.is_empty() || !coeff.denom().is_one();
    if !has_den {
        return join(f, &num);
    }
    let dpieces = denominator_pieces(p, f, coeff, den);
    match f {
        Format::Latex => latex_fraction(p, coeff, factors, den, &num, dpieces),
        _ => {
            let n = join(f, &num);
            let d = join(f, &dpieces);
            let wrap = dpieces.len() > 1
                || (den.len() == 1 && den[0].is_sum())
                || d.contains(['*', '/', '·', ' '])
                || (f == Format::Unicode && !juxtaposable(&d))
                || (den.len() == 1
                    && matches!(&den[0], Node::Monomial(m) if m.factors().len() > 1));
            if wrap {
                format!("{n}/({d})")
            } else {
                format!("{n}/{d}")
            }
        }
    }
}

/// The factors with the negative powers of their monomials moved under the bar, when there
/// are any: (numerator factors, denominator factors).
fn negative_powers_under(factors: &[Node], den: &[Node]) -> Option<(Vec<Node>, Vec<Node>)> {
    let negative = |m: &Monomial| m.factors().iter().any(|x| x.1 < 0);
    if !factors
        .iter()
        .any(|n| matches!(n, Node::Monomial(m) if negative(m)))
    {
        return None;
    }
    let mut num = Vec::new();
    let mut under = Vec::new();
    for n in factors {
        match n {
            Node::Monomial(m) if negative(m) => {
                let pos: Vec<_> = m.factors().iter().filter(|x| x.1 > 0).copied().collect();
                let neg: Vec<_> = m
                    .factors()
                    .iter()
                    .filter(|x| x.1 < 0)
                    .map(|x| (x.0, -x.1))
                    .collect();
                if !pos.is_empty() {
                    num.push(Node::Monomial(Monomial::from_factors(pos)));
                }
                under.push(Node::Monomial(Monomial::from_factors(neg)));
            }
            n => num.push(n.clone()),
        }
    }
    under.extend(den.iter().cloned());
    Some((num, under))
}

/// The printed pieces under the bar: the coefficient's denominator, then the factors (a sum
/// in parentheses when it is not alone).
fn denominator_pieces(p: &Printer, f: Format, coeff: &Q, den: &[Node]) -> Vec<String> {
    let mut d = Vec::new();
    if !coeff.denom().is_one() {
        d.push(coeff.denom().to_string());
    }
    for n in den {
        let s = n.render(p, f);
        d.push(
            if n.is_sum() && (f == Format::Latex || den.len() > 1 || !d.is_empty()) {
                paren(&s, f)
            } else {
                s
            },
        );
    }
    d
}

/// A product over a denominator in LaTeX: `\frac{…}{…}`, or a number's fraction in front.
fn latex_fraction(
    p: &Printer,
    coeff: &Q,
    factors: &[Node],
    den: &[Node],
    num: &[String],
    dpieces: Vec<String>,
) -> String {
    let f = Format::Latex;
    if den.is_empty() && !factors.is_empty() {
        // ½ M R² (…): the number as a fraction in front.
        let head = format!("\\frac{{{}}}{{{}}}", coeff.numer(), coeff.denom());
        let rest = pieces(p, f, &Q::one(), factors);
        return format!("{head} {}", join(f, &rest));
    }
    let strip = |v: Vec<String>| -> String {
        // A lone sum needs no parentheses inside \frac.
        if v.len() == 1 {
            v[0].trim_start_matches("\\left(")
                .trim_end_matches("\\right)")
                .to_string()
        } else {
            join(f, &v)
        }
    };
    let n = if num.len() == 1 && factors.len() == 1 && factors[0].is_sum() {
        factors[0].render(p, f)
    } else {
        join(f, num)
    };
    let d = if dpieces.len() == 1 && den.len() == 1 && den[0].is_sum() {
        den[0].render(p, f)
    } else {
        strip(dpieces)
    };
    format!("\\frac{{{n}}}{{{d}}}")
}

/// A rational function printed in its displayed form (no abbreviations): what every renderer
/// writes for a formula, a matrix entry or a list of expressions.
pub fn print(p: &Printer, e: &RatFunc, f: Format) -> String {
    Display::plain(p.symbols()).expr(e).render(p, f)
}

/// Terms of a polynomial: (monomial, coefficient).
type Terms = Vec<(Monomial, Q)>;

/// Builds display trees for the expressions of one symbol table.
pub struct Display<'a> {
    symbols: &'a Symbols,
    abbreviations: Vec<Abbreviation>,
    /// Products ∏ aᵢ^eᵢ of the abbreviations (each eᵢ ≤ 2), in a fixed order: fewer factors
    /// first ([`products`]); a value is formed when first needed ([`Display::product`]).
    products: Vec<Product>,
    /// Whether the products were formed (between 1 and 6 abbreviations).
    has_products: bool,
    /// The symbols the abbreviations are written in.
    abbreviated: Vec<Var>,
}

/// The most abbreviation products a sum is written with (A₁A₃ − κ²A₃² has two).
const MAX_ABBREVIATED_TERMS: usize = 2;

/// A product ∏ aᵢ^eᵢ of the abbreviations (each eᵢ ≤ 2, not all 0), formed when a display
/// first needs it. A display writes only the products that are polynomials, and such a
/// product's degree range in each variable is the sum of its factors' (numerator's less
/// denominator's), known without forming it: the candidates for a polynomial are chosen by
/// degree first, and only those are formed.
struct Product {
    /// (abbreviation index, exponent), in index order.
    factors: Vec<(usize, i32)>,
    /// (variable, highest, lowest exponent) of the value if it is a polynomial, by variable,
    /// without the variables of range (0, 0).
    degrees: Vec<(Var, i32, i32)>,
    /// The value if it is a polynomial, `None` if not; formed on first use.
    value: OnceCell<Option<RatFunc>>,
}

impl Product {
    /// Whether a polynomial value could be written in `pv` with degrees at most `p`'s.
    fn may_fit(&self, p: &Poly, pv: &std::collections::BTreeSet<Var>) -> bool {
        self.degrees
            .iter()
            .all(|&(x, hi, _)| pv.contains(&x) && Some(hi) <= p.degree(x))
    }

    /// Whether a polynomial value could be a multiple of the monomial `m`.
    fn may_be(&self, m: &Monomial) -> bool {
        let f = m.factors();
        self.degrees.len() == f.len()
            && self
                .degrees
                .iter()
                .zip(f)
                .all(|(&(x, hi, lo), &(y, e))| x == y && hi == e && lo == e)
    }
}

/// The products of the abbreviations, fewer factors first (values not yet formed).
fn products(abbreviations: &[Abbreviation]) -> Vec<Product> {
    // Per abbreviation: (variable, highest, lowest) of numerator less denominator.
    let ranges: Vec<Vec<(Var, i32, i32)>> = abbreviations
        .iter()
        .map(|a| {
            let (num, den) = (a.value.numer(), a.value.denom());
            let mut vars: Vec<Var> = num.vars().union(&den.vars()).copied().collect();
            vars.sort();
            vars.into_iter()
                .map(|x| {
                    let d = |p: &Poly, f: fn(&Poly, Var) -> Option<i32>| f(p, x).unwrap_or(0);
                    let hi = d(num, Poly::degree) - d(den, Poly::degree);
                    let lo = d(num, Poly::min_degree) - d(den, Poly::min_degree);
                    (x, hi, lo)
                })
                .collect()
        })
        .collect();
    let n = abbreviations.len();
    let mut all = Vec::new();
    let mut exps = vec![0i32; n];
    let count = (0..n).fold(1usize, |c, _| c.saturating_mul(3));
    for _ in 1..count {
        let mut i = 0;
        while exps[i] == 2 {
            exps[i] = 0;
            i += 1;
        }
        exps[i] += 1;
        let factors: Vec<(usize, i32)> = exps
            .iter()
            .enumerate()
            .filter(|x| *x.1 > 0)
            .map(|(k, e)| (k, *e))
            .collect();
        let mut sums: std::collections::BTreeMap<Var, (i32, i32)> = Default::default();
        for &(k, e) in &factors {
            for &(x, hi, lo) in &ranges[k] {
                let s = sums.entry(x).or_default();
                *s = (s.0 + e * hi, s.1 + e * lo);
            }
        }
        let degrees = sums
            .into_iter()
            .filter(|&(_, r)| r != (0, 0))
            .map(|(x, (hi, lo))| (x, hi, lo))
            .collect();
        all.push(Product {
            factors,
            degrees,
            value: OnceCell::new(),
        });
    }
    all.sort_by_key(|p| {
        (
            p.factors.iter().map(|x| x.1).sum::<i32>(),
            p.factors.clone(),
        )
    });
    all
}

/// The value of a product if it is a polynomial: numerator and denominator multiplied apart,
/// and the denominator divided out exactly when it divides (no gcd is taken).
fn product_value(abbreviations: &[Abbreviation], factors: &[(usize, i32)]) -> Option<RatFunc> {
    let (mut num, mut den) = (Poly::one(), Poly::one());
    for &(k, e) in factors {
        let a = &abbreviations[k].value;
        for _ in 0..e {
            num = &num * a.numer();
            den = &den * a.denom();
        }
    }
    let atoms = |p: &Poly| p.contains_where(|v| v.is_algebraic());
    if den.is_one() {
        Some(RatFunc::from(num))
    } else if atoms(&num) || atoms(&den) {
        Some(RatFunc::new(num, den)).filter(|v| v.denom().is_one())
    } else {
        // A divisor of higher degree in a variable cannot divide.
        let fits = den
            .vars()
            .into_iter()
            .all(|x| den.degree(x) <= num.degree(x));
        fits.then(|| omni_core::algebra::div_exact(&num, &den))
            .flatten()
            .map(RatFunc::from)
    }
}

impl<'a> Display<'a> {
    /// A display without abbreviations.
    pub fn plain(symbols: &'a Symbols) -> Self {
        Display {
            symbols,
            abbreviations: Vec::new(),
            products: Vec::new(),
            has_products: false,
            abbreviated: Vec::new(),
        }
    }

    /// A display that writes the given abbreviations where an expression contains them. An
    /// abbreviation of a single monomial (I_S = Λ²MR²) is not used: it would hide a product.
    pub fn with_abbreviations(symbols: &'a Symbols, abbreviations: &[Abbreviation]) -> Self {
        let mut d = Display::plain(symbols);
        // Rational ones (κ = ρλ²/A₃) first, so that products read κA₃ as the paper writes.
        let (mut rational, polynomial): (Vec<Abbreviation>, Vec<Abbreviation>) = abbreviations
            .iter()
            .filter(|a| !(a.value.denom().is_one() && a.value.numer().len() <= 1))
            .cloned()
            .partition(|a| !a.value.denom().is_one());
        rational.extend(polynomial);
        d.abbreviations = rational;
        let mut vars: Vec<Var> = Vec::new();
        for a in &d.abbreviations {
            vars.extend(a.value.vars());
        }
        vars.sort();
        vars.dedup();
        d.abbreviated = vars;
        let n = d.abbreviations.len();
        if n > 0 && n <= 6 {
            d.products = products(&d.abbreviations);
            d.has_products = true;
        }
        d
    }

    /// The symbol table.
    pub fn symbols(&self) -> &'a Symbols {
        self.symbols
    }

    /// Whether a variable is a parameter or input: not a state variable, a momentum or a
    /// symbol an analysis introduced (μ of a characteristic polynomial, the v of a steady
    /// motion), in whose powers a polynomial is collected.
    fn is_parameter(&self, v: Var) -> bool {
        match v.role() {
            Role::Sqrt => true,
            Role::Real | Role::NonZero => matches!(
                self.symbols.get_var(v).kind,
                SymbolKind::Parameter | SymbolKind::Input
            ),
            Role::Sin | Role::Cos => false,
        }
    }

    fn product_node(&self, factors: &[(usize, i32)]) -> Vec<Node> {
        factors
            .iter()
            .map(|&(k, e)| Node::Abbrev(self.abbreviations[k].clone(), e))
            .collect()
    }

    /// A rational function displayed.
    pub fn expr(&self, e: &RatFunc) -> Node {
        if e.is_zero() {
            return Node::Number(Q::zero());
        }
        let (kn, n) = signed_content(e.numer());
        let (kd, d) = signed_content(e.denom());
        let mut k = kn / kd;
        let mn = common_monomial(n.terms());
        let md = common_monomial(d.terms());
        let mut n = divide_monomial(&n, &mn);
        let mut mn = mn;
        // A one-term rest (cos θ, √n) joins the content: one monomial in canonical order.
        if n.len() == 1 {
            let (m1, c1) = n.terms()[0].clone();
            mn = mn.mul(&m1);
            k *= c1;
            n = Poly::one();
        }
        let d = divide_monomial(&d, &md);
        let mut factors = Vec::new();
        let mut monomial = None;
        // The monomial content: its abbreviated part (ρλ² = κA₃) by name when it is one.
        if !mn.is_one() {
            let (a, rest) = mn.split(|v| self.abbreviated.contains(&v));
            match self.monomial_product(&a) {
                Some((q, nodes)) => {
                    k *= q;
                    factors.extend(nodes);
                    if !rest.is_one() {
                        monomial = Some(Node::Monomial(rest));
                    }
                }
                None => monomial = Some(Node::Monomial(mn)),
            }
        }
        let mut sums = Vec::new();
        if !n.is_one() {
            let (q, node) = self.poly_node(&n, 0);
            k *= q;
            push_factor(&mut sums, node);
        }
        // Abbreviations first, then the monomial, then sums: A₃Λ⁻¹ν₂ν₃, MR²(…).
        let (abbrevs, others): (Vec<Node>, Vec<Node>) = sums
            .into_iter()
            .partition(|n| matches!(n, Node::Abbrev(..)));
        factors.extend(abbrevs);
        factors.extend(monomial);
        factors.extend(others);
        let mut denominator = Vec::new();
        if !md.is_one() {
            denominator.push(Node::Monomial(md));
        }
        if !d.is_one() {
            let (q, node) = self.poly_node(&d, 0);
            k /= q;
            push_factor(&mut denominator, node);
        }
        let neg = k.is_negative();
        let k = k.abs();
        let node = if denominator.is_empty() && factors.len() == 1 && k.is_one() {
            factors.pop().unwrap_or(Node::Number(Q::one()))
        } else if factors.is_empty() && denominator.is_empty() {
            Node::Number(k)
        } else {
            Node::Product {
                coeff: k,
                factors,
                denominator,
            }
        };
        if neg {
            Node::Neg(Box::new(node))
        } else {
            node
        }
    }

    /// A monomial in the abbreviated symbols as q·(product of abbreviations), when it is one.
    fn monomial_product(&self, m: &Monomial) -> Option<(Q, Vec<Node>)> {
        if m.is_one() {
            return None;
        }
        for (i, pr) in self.products.iter().enumerate() {
            if !pr.may_be(m) {
                continue;
            }
            let Some(v) = self.product(i) else { continue };
            if v.numer().len() != 1 {
                continue;
            }
            let (mm, c) = &v.numer().terms()[0];
            if *mm == *m {
                return Some((c.recip(), self.product_node(&pr.factors)));
            }
        }
        None
    }

    /// The value of product `i` if it is a polynomial (formed once, on first use).
    fn product(&self, i: usize) -> Option<&RatFunc> {
        let pr = &self.products[i];
        pr.value
            .get_or_init(|| product_value(&self.abbreviations, &pr.factors))
            .as_ref()
    }

    /// `p = q · value(node)` for a primitive polynomial without monomial content: by
    /// abbreviations when they write it in fewer terms, else as a structured sum.
    fn poly_node(&self, p: &Poly, depth: usize) -> (Q, Node) {
        if p.len() == 1 {
            let (m, c) = &p.terms()[0];
            return (c.clone(), monomial_or_one(m));
        }
        if let Some(r) = self.abbreviated_sum(p) {
            return r;
        }
        if let Some(n) = self.abbreviated_by_monomial(p) {
            return (Q::one(), n);
        }
        (Q::one(), self.sum(p, depth))
    }

    /// p as Σ cᵢ·Pᵢ over at most [`MAX_ABBREVIATED_TERMS`] abbreviation products, fewer terms
    /// than p has.
    fn abbreviated_sum(&self, p: &Poly) -> Option<(Q, Node)> {
        if !self.has_products || !p.vars().iter().all(|v| self.abbreviated.contains(v)) {
            return None;
        }
        let pv = p.vars();
        let fits = |v: &RatFunc| {
            v.denom().is_one()
                && v.numer().vars().is_subset(&pv)
                && v.numer()
                    .vars()
                    .iter()
                    .all(|&x| v.numer().degree(x) <= p.degree(x))
        };
        let cands: Vec<usize> = (0..self.products.len())
            .filter(|&i| self.products[i].may_fit(p, &pv))
            .filter(|&i| self.product(i).is_some_and(fits))
            .collect();
        let max = MAX_ABBREVIATED_TERMS.min(p.len() - 1);
        for size in 1..=max {
            let mut idx: Vec<usize> = (0..size).collect();
            loop {
                let chosen: Vec<usize> = idx
                    .iter()
                    .map(|&i| cands.get(i).copied())
                    .collect::<Option<_>>()?;
                let polys: Vec<&Poly> = chosen
                    .iter()
                    .filter_map(|&i| self.product(i))
                    .map(RatFunc::numer)
                    .collect();
                if let Some(cs) = combination(p, &polys) {
                    return Some(self.abbreviated_node(&chosen, &cs));
                }
                if !next_subset(&mut idx, cands.len()) {
                    break;
                }
            }
        }
        None
    }

    /// A parameter polynomial in abbreviated and other symbols, written Σ (abbreviated
    /// coefficient)·(monomial in the others), when a coefficient of several terms shortens:
    /// Λ⁻²Δ²A₁ + 2Λ⁻¹ΔκA₃ + A₃.
    fn abbreviated_by_monomial(&self, p: &Poly) -> Option<Node> {
        if !self.has_products || !p.vars().iter().all(|&v| self.is_parameter(v)) {
            return None;
        }
        let mut groups: Vec<(Monomial, Vec<(Monomial, Q)>)> = Vec::new();
        for (m, c) in ordered(p) {
            let (a, rest) = m.split(|v| self.abbreviated.contains(&v));
            match groups.iter_mut().find(|g| g.0 == rest) {
                Some(g) => g.1.push((a, c)),
                None => groups.push((rest, vec![(a, c)])),
            }
        }
        if groups.len() < 2 {
            return None;
        }
        let mut shortened = false;
        let mut out = Vec::new();
        for (rest, cs) in groups {
            let c = Poly::from_terms(cs);
            let (k, node) = if c.len() == 1 {
                let (m, q) = &c.terms()[0];
                match self.monomial_product(m) {
                    Some((q2, nodes)) => (q * &q2, product_of(nodes)),
                    None => (q.clone(), monomial_or_one(m)),
                }
            } else {
                let (k, prim) = signed_content(&c);
                match self.abbreviated_sum(&prim) {
                    Some((q, n)) => {
                        shortened = true;
                        (k * q, n)
                    }
                    None => return None,
                }
            };
            let mut factors = Vec::new();
            push_factor(&mut factors, node);
            // The monomial of the other symbols first: Λ⁻²Δ²A₁.
            if !rest.is_one() {
                factors.insert(0, Node::Monomial(rest));
            }
            let body = if factors.is_empty() {
                Node::Number(k.abs())
            } else if factors.len() == 1 && k.abs().is_one() && !factors[0].is_sum() {
                factors.pop().unwrap_or(Node::Number(Q::one()))
            } else {
                Node::Product {
                    coeff: k.abs(),
                    factors,
                    denominator: Vec::new(),
                }
            };
            out.push(if k.is_negative() {
                Node::Neg(Box::new(body))
            } else {
                body
            });
        }
        shortened.then_some(Node::Sum(out))
    }

    fn abbreviated_node(&self, chosen: &[usize], cs: &[Q]) -> (Q, Node) {
        let mut terms: Vec<Node> = chosen
            .iter()
            .zip(cs)
            .map(|(&i, c)| {
                let fs = self.product_node(&self.products[i].factors);
                let body = if c.abs().is_one() && fs.len() == 1 {
                    fs.into_iter().next().unwrap_or(Node::Number(Q::one()))
                } else {
                    Node::Product {
                        coeff: c.abs(),
                        factors: fs,
                        denominator: Vec::new(),
                    }
                };
                if c.is_negative() {
                    Node::Neg(Box::new(body))
                } else {
                    body
                }
            })
            .collect();
        // A positive term first.
        if let Some(k) = terms.iter().position(|t| !matches!(t, Node::Neg(_))) {
            let t = terms.remove(k);
            terms.insert(0, t);
            if terms.len() == 1 {
                return (Q::one(), terms.pop().unwrap_or(Node::Number(Q::one())));
            }
            (Q::one(), Node::Sum(terms))
        } else {
            let terms: Vec<Node> = terms
                .into_iter()
                .map(|t| match t {
                    Node::Neg(b) => *b,
                    t => t,
                })
                .collect();
            if terms.len() == 1 {
                let t = terms.into_iter().next().unwrap_or(Node::Number(Q::one()));
                return (-Q::one(), t);
            }
            (-Q::one(), Node::Sum(terms))
        }
    }

    /// A sum of at least two terms, structured: terms with the same parameter coefficient
    /// grouped (λ²R²(χ̇₁² + χ̇₂² + χ̇₃²)); failing that, the terms containing the parameter
    /// that most of them share (c(ν₁ + ΔΛ⁻¹ν₃)).
    fn sum(&self, p: &Poly, depth: usize) -> Node {
        let terms = ordered(p);
        if depth < 2 {
            if let Some(n) = self.collected_in_state(&terms) {
                return n;
            }
            if let Some(n) = self.grouped_by_coefficient(&terms, depth) {
                return n;
            }
            if let Some(n) = self.grouped_by_parameter(&terms, depth) {
                return n;
            }
        }
        Node::Sum(terms.iter().map(|(m, c)| term_node(m, c)).collect())
    }

    /// Terms with the same monomial in the state variables collected, the coefficient of each
    /// displayed (A₃ν₃ − κA₃ν₁), when some state monomial has several terms.
    fn collected_in_state(&self, terms: &[(Monomial, Q)]) -> Option<Node> {
        let mut groups: Vec<(Monomial, Terms, usize)> = Vec::new();
        for (i, (m, c)) in terms.iter().enumerate() {
            let (par, st) = m.split(|v| self.is_parameter(v));
            match groups.iter_mut().find(|g| g.0 == st) {
                Some(g) => g.1.push((par, c.clone())),
                None => groups.push((st, vec![(par, c.clone())], i)),
            }
        }
        if groups.len() < 2 || groups.iter().all(|g| g.1.len() < 2) {
            return None;
        }
        // Higher powers first, as a polynomial collected in its variable: (…)μ² + (…)μ + ….
        groups.sort_by_key(|g| (-g.0.total_degree(), g.2));
        let out = groups
            .into_iter()
            .map(|(st, cs, _)| {
                let c = self.expr(&RatFunc::from(Poly::from_terms(cs)));
                times_monomial(c, &st)
            })
            .collect();
        Some(Node::Sum(out))
    }

    fn grouped_by_coefficient(&self, terms: &[(Monomial, Q)], depth: usize) -> Option<Node> {
        // key: (parameter monomial, |coefficient|) → positions.
        let mut groups: Vec<((Monomial, Q), Vec<usize>)> = Vec::new();
        for (i, (m, c)) in terms.iter().enumerate() {
            let (par, _) = m.split(|v| self.is_parameter(v));
            let key = (par, c.abs());
            match groups.iter_mut().find(|g| g.0 == key) {
                Some(g) => g.1.push(i),
                None => groups.push((key, vec![i])),
            }
        }
        let useful = |g: &((Monomial, Q), Vec<usize>)| {
            g.1.len() >= 2 && !(g.0 .0.is_one() && g.0 .1.is_one())
        };
        if !groups.iter().any(useful) || groups.len() == 1 {
            return None;
        }
        let mut out = Vec::new();
        for g in &groups {
            if !useful(g) {
                out.extend(
                    g.1.iter()
                        .map(|&i| (i, term_node(&terms[i].0, &terms[i].1))),
                );
                continue;
            }
            let inner: Vec<(Monomial, Q)> =
                g.1.iter()
                    .map(|&i| {
                        let (_, st) = terms[i].0.split(|v| self.is_parameter(v));
                        (st, &terms[i].1 / &g.0 .1)
                    })
                    .collect();
            out.push((g.1[0], self.group_node(&g.0 .0, &g.0 .1, inner, depth)));
        }
        out.sort_by_key(|x| x.0);
        Some(Node::Sum(out.into_iter().map(|x| x.1).collect()))
    }

    fn grouped_by_parameter(&self, terms: &[(Monomial, Q)], depth: usize) -> Option<Node> {
        let mut best: Option<(Var, usize)> = None;
        let mut vars: Vec<Var> = terms
            .iter()
            .flat_map(|t| t.0.factors().iter().map(|x| x.0))
            .filter(|&v| self.is_parameter(v) && v.role() != Role::Sqrt)
            .collect();
        vars.sort();
        vars.dedup();
        for v in vars {
            let count = terms.iter().filter(|t| t.0.exponent(v) > 0).count();
            if count >= 2 && count < terms.len() && best.is_none_or(|b| count > b.1) {
                best = Some((v, count));
            }
        }
        let (v, _) = best?;
        let (with, without): (Vec<usize>, Vec<usize>) =
            (0..terms.len()).partition(|&i| terms[i].0.exponent(v) > 0);
        let group: Vec<(Monomial, Q)> = with.iter().map(|&i| terms[i].clone()).collect();
        let (m, _) = common_monomial(&group).split(|v| self.is_parameter(v));
        let inner_poly = divide_monomial(&Poly::from_terms(group), &m);
        let (q, inner) = signed_content(&inner_poly);
        let inner_terms = ordered(&inner);
        let gnode = self.group_node(&m, &q.abs(), inner_terms, depth);
        let gnode = if q.is_negative() {
            Node::Neg(Box::new(gnode))
        } else {
            gnode
        };
        let mut out: Vec<(usize, Node)> = vec![(with[0], gnode)];
        if without.len() >= 2 && depth + 1 < 2 {
            let rest = Poly::from_terms(without.iter().map(|&i| terms[i].clone()).collect());
            let node = self.sum(&rest, depth + 1);
            let items = match node {
                Node::Sum(ts) => ts,
                n => vec![n],
            };
            // The rest keeps its place: before or after the group by its first term.
            for t in items {
                out.push((without[0], t));
            }
        } else {
            out.extend(
                without
                    .iter()
                    .map(|&i| (i, term_node(&terms[i].0, &terms[i].1))),
            );
        }
        out.sort_by_key(|x| x.0);
        Some(Node::Sum(out.into_iter().map(|x| x.1).collect()))
    }

    /// `c·m·(inner)`, the inner sum structured one level deeper.
    fn group_node(&self, m: &Monomial, c: &Q, inner: Vec<(Monomial, Q)>, depth: usize) -> Node {
        let inner = Poly::from_terms(inner);
        let (q, node) = self.poly_node(&inner, depth + 1);
        let k = c * &q;
        let mut factors = Vec::new();
        if !m.is_one() {
            factors.push(Node::Monomial(m.clone()));
        }
        push_factor(&mut factors, node);
        let node = Node::Product {
            coeff: k.abs(),
            factors,
            denominator: Vec::new(),
        };
        if k.is_negative() {
            Node::Neg(Box::new(node))
        } else {
            node
        }
    }

    /// A polynomial collected in the powers of `x`, highest first, each coefficient displayed.
    pub fn collected(&self, p: &Poly, x: Var) -> Node {
        if p.is_zero() {
            return Node::Number(Q::zero());
        }
        let mut terms = Vec::new();
        for (e, c) in p.coefficients_in(x).iter().rev() {
            let cn = self.expr(&RatFunc::from(c.clone()));
            match times_monomial(cn, &Monomial::var(x, *e)) {
                // The constant coefficient's terms join the sum: … + ρu₁ω − ρu₂ + 4Λσ².
                Node::Sum(ts) => terms.extend(ts),
                n => terms.push(n),
            }
        }
        if terms.len() == 1 {
            return terms.pop().unwrap_or(Node::Number(Q::zero()));
        }
        // A leading minus stays on the first term: −u₃ω² + ….
        Node::Sum(terms)
    }

    /// `e = ½·c·vᵀMv (+ the rest)` when the part of `e` quadratic in `vars` has Hessian c·M;
    /// `None` when it is not so (or M is zero).
    ///
    /// The search is a display's nicety, not part of the derivation: it runs within
    /// [`QUADRATIC_WORK`] units of polynomial arithmetic (`omni_core::algebra::budget`), and
    /// past them the expression is shown as it is (`None`), never an abort or a wait. (A
    /// sleigh towing four trailers once asked it for a product of 685 GB.)
    pub fn quadratic(
        &self,
        e: &RatFunc,
        vars: &[Var],
        m: &Matrix,
        vector: Name,
        matrix: Name,
    ) -> Option<Node> {
        omni_core::algebra::budget::within(QUADRATIC_WORK, || {
            self.quadratic_unbounded(e, vars, m, vector, matrix)
        })
        .ok()
        .flatten()
    }

    fn quadratic_unbounded(
        &self,
        e: &RatFunc,
        vars: &[Var],
        m: &Matrix,
        vector: Name,
        matrix: Name,
    ) -> Option<Node> {
        let n = vars.len();
        if m.nrows() != n || m.ncols() != n || n == 0 {
            return None;
        }
        let hess: Vec<Vec<RatFunc>> = (0..n)
            .map(|i| {
                let di = e.diff_var(vars[i]);
                (0..n).map(|j| di.diff_var(vars[j])).collect()
            })
            .collect();
        if hess
            .iter()
            .flatten()
            .any(|h| vars.iter().any(|&v| h.contains(v)))
        {
            return None;
        }
        let (i0, j0) = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .find(|&(i, j)| !m.row(i)[j].is_zero())?;
        // c = 1 (L* = ½νᵀAν + …, the common case) is seen without a quotient, whose
        // normal form can be far larger than the entries.
        let c = if hess[i0][j0] == m.row(i0)[j0] {
            RatFunc::one()
        } else {
            hess[i0][j0].checked_div(&m.row(i0)[j0])?
        };
        if c.is_zero() {
            return None;
        }
        for i in 0..n {
            for j in 0..n {
                if hess[i][j] != &c * &m.row(i)[j] {
                    return None;
                }
            }
        }
        let v: Vec<RatFunc> = vars.iter().map(|&x| RatFunc::var(x)).collect();
        let mv = m.mul_vec(&v);
        let mut form = RatFunc::zero();
        for (a, b) in v.iter().zip(&mv) {
            form = &form + &(a * b);
        }
        let half = (&c * &form).scale(&Q::new(1.into(), 2.into()));
        let rest = e - &half;
        let (neg, c_node) = match self.expr(&c) {
            Node::Neg(b) => (true, *b),
            b => (false, b),
        };
        let q = Node::Quadratic {
            coeff: Box::new(c_node),
            vector,
            matrix,
            form,
        };
        let q = if neg { Node::Neg(Box::new(q)) } else { q };
        if rest.is_zero() {
            return Some(q);
        }
        let mut terms = vec![q];
        match self.expr(&rest) {
            Node::Sum(ts) => terms.extend(ts),
            r => terms.push(r),
        }
        Some(Node::Sum(terms))
    }

    /// Each entry of a matrix displayed.
    pub fn matrix(&self, rows: &[Vec<RatFunc>]) -> Vec<Vec<Node>> {
        rows.iter()
            .map(|r| r.iter().map(|e| self.expr(e)).collect())
            .collect()
    }
}

/// `node · m`, the sign kept in front: −u₃ω², (…)ω, A₃ν₃.
fn times_monomial(node: Node, m: &Monomial) -> Node {
    if m.is_one() {
        return node;
    }
    let (neg, body) = match node {
        Node::Neg(b) => (true, *b),
        b => (false, b),
    };
    let xe = m.clone();
    let node = match body {
        Node::Number(q) if q.is_one() => Node::Monomial(xe),
        Node::Number(q) => Node::Product {
            coeff: q,
            factors: vec![Node::Monomial(xe)],
            denominator: Vec::new(),
        },
        Node::Monomial(m) => Node::Monomial(m.mul(&xe)),
        Node::Product {
            coeff,
            mut factors,
            denominator,
        } => {
            // The state monomial after the coefficient's factors: κA₃ν₁, λ²R²(…)… stays.
            let at = factors
                .iter()
                .position(|f| f.is_sum())
                .unwrap_or(factors.len());
            factors.insert(at, Node::Monomial(xe));
            if at + 1 < factors.len() {
                // A sum coefficient reads (…)·x: put the monomial last.
                let x = factors.remove(at);
                factors.push(x);
            }
            Node::Product {
                coeff,
                factors,
                denominator,
            }
        }
        other => Node::Product {
            coeff: Q::one(),
            factors: vec![other, Node::Monomial(xe)],
            denominator: Vec::new(),
        },
    };
    if neg {
        Node::Neg(Box::new(node))
    } else {
        node
    }
}

fn push_factor(out: &mut Vec<Node>, node: Node) {
    match node {
        Node::Number(q) if q.is_one() => {}
        Node::Product {
            coeff,
            factors,
            denominator,
        } if coeff.is_one() && denominator.is_empty() => out.extend(factors),
        n => out.push(n),
    }
}

fn product_of(mut nodes: Vec<Node>) -> Node {
    if nodes.len() == 1 {
        return nodes.pop().unwrap_or(Node::Number(Q::one()));
    }
    Node::Product {
        coeff: Q::one(),
        factors: nodes,
        denominator: Vec::new(),
    }
}

fn monomial_or_one(m: &Monomial) -> Node {
    if m.is_one() {
        Node::Number(Q::one())
    } else {
        Node::Monomial(m.clone())
    }
}

/// One term `c·m` with its sign as a [`Node::Neg`].
fn term_node(m: &Monomial, c: &Q) -> Node {
    let a = c.abs();
    let body = if m.is_one() {
        Node::Number(a)
    } else if a.is_one() {
        Node::Monomial(m.clone())
    } else {
        Node::Product {
            coeff: a,
            factors: vec![Node::Monomial(m.clone())],
            denominator: Vec::new(),
        }
    };
    if c.is_negative() {
        Node::Neg(Box::new(body))
    } else {
        body
    }
}

/// The terms in reading order: increasing total degree (as the printer), then fewer factors
/// (ν₁ + ΔΛ⁻¹ν₃), then canonical order.
fn ordered(p: &Poly) -> Vec<(Monomial, Q)> {
    let mut t: Vec<(Monomial, Q)> = p.terms().to_vec();
    t.sort_by_key(|x| {
        let weight: i64 =
            x.0.factors()
                .iter()
                .map(|f| i64::from(f.1.unsigned_abs()))
                .sum();
        (x.0.total_degree(), weight)
    });
    t
}

/// `(q, p/q)` with p/q having coprime integer coefficients, q negative only when every term
/// of p is (−c(ν₁ + ΔΛ⁻¹ν₃), but R(cos θ·ν₁ − sin θ·ν₂)).
fn signed_content(p: &Poly) -> (Q, Poly) {
    let (q, _) = p.primitive_integer();
    let q = q.abs();
    let all_neg = !p.is_zero() && p.terms().iter().all(|t| t.1.is_negative());
    let q = if all_neg { -q } else { q };
    let r = p.scale(&q.recip());
    (q, r)
}

/// The monomial every term shares: for each symbol, the exponent nearest zero when all terms
/// have it with one sign (Λ⁻¹ from Λ⁻¹ and Λ⁻², leaving ν₁ + ΔΛ⁻¹ν₃), none otherwise.
/// Trigonometric and √ atoms are not taken out.
fn common_monomial(terms: &[(Monomial, Q)]) -> Monomial {
    let Some((first, _)) = terms.first() else {
        return Monomial::one();
    };
    let mut out = Vec::new();
    for &(v, e0) in first.factors() {
        if !matches!(v.role(), Role::Real | Role::NonZero) {
            continue;
        }
        let mut e = e0;
        for (m, _) in &terms[1..] {
            let x = m.exponent(v);
            if x == 0 || (x > 0) != (e0 > 0) {
                e = 0;
                break;
            }
            e = if e0 > 0 { e.min(x) } else { e.max(x) };
        }
        if e != 0 {
            out.push((v, e));
        }
    }
    Monomial::from_factors(out)
}

fn divide_monomial(p: &Poly, m: &Monomial) -> Poly {
    if m.is_one() {
        return p.clone();
    }
    p.mul_monomial(&Poly::monomial_inverse(m))
}

/// Rational cᵢ with p = Σ cᵢ·qᵢ, by exact elimination over the monomials; `None` when there are
/// none, or a cᵢ is zero.
fn combination(p: &Poly, qs: &[&Poly]) -> Option<Vec<Q>> {
    let mut monos: Vec<Monomial> = p.terms().iter().map(|t| t.0.clone()).collect();
    for q in qs {
        monos.extend(q.terms().iter().map(|t| t.0.clone()));
    }
    monos.sort();
    monos.dedup();
    let coeff = |poly: &Poly, m: &Monomial| -> Q {
        poly.terms()
            .iter()
            .find(|t| t.0 == *m)
            .map(|t| t.1.clone())
            .unwrap_or_else(Q::zero)
    };
    let k = qs.len();
    // Augmented rows [q₁(m) … q_k(m) | p(m)].
    let mut rows: Vec<Vec<Q>> = monos
        .iter()
        .map(|m| {
            let mut r: Vec<Q> = qs.iter().map(|q| coeff(q, m)).collect();
            r.push(coeff(p, m));
            r
        })
        .collect();
    let mut pivots = Vec::new();
    let mut r0 = 0;
    for col in 0..k {
        let piv = (r0..rows.len()).find(|&r| !rows[r][col].is_zero())?;
        rows.swap(r0, piv);
        let inv = rows[r0][col].recip();
        for x in rows[r0].iter_mut() {
            *x = &*x * &inv;
        }
        for r in 0..rows.len() {
            if r != r0 && !rows[r][col].is_zero() {
                let f = rows[r][col].clone();
                let pivot_row = rows[r0].clone();
                for (x, y) in rows[r].iter_mut().zip(&pivot_row) {
                    *x = &*x - &(&f * y);
                }
            }
        }
        pivots.push(r0);
        r0 += 1;
    }
    if rows[r0..].iter().any(|r| !r[k].is_zero()) {
        return None;
    }
    let cs: Vec<Q> = pivots.iter().map(|&r| rows[r][k].clone()).collect();
    if cs.iter().any(|c| c.is_zero()) {
        return None;
    }
    Some(cs)
}

/// The next k-subset of 0..n in lexicographic order; `false` after the last.
fn next_subset(idx: &mut [usize], n: usize) -> bool {
    let k = idx.len();
    let mut i = k;
    while i > 0 {
        i -= 1;
        if idx[i] < n - k + i {
            idx[i] += 1;
            for j in i + 1..k {
                idx[j] = idx[j - 1] + 1;
            }
            return true;
        }
    }
    false
}
