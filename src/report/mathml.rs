//! Presentation MathML of the display trees (`display.rs`): `<mfrac>` for quotients, `<msup>`
//! and `<msub>` for powers and indices, `<msqrt>` for √n, `<mtable>` for matrices, the
//! symbols' Unicode names (Greek letters, dots, subscripts) as the Unicode printer writes
//! them. No LaTeX is involved, so a browser shows it without any script.

use super::display::{Display, Node};
use super::document::Shown;
use num_traits::One;
use omni_core::algebra::{Monomial, Printer, RatFunc, Role, Q};

/// A whole `<math>` element for a shown expression.
pub fn render(shown: &Shown, p: &Printer) -> String {
    math(&shown_inner(shown, p))
}

/// `<math>` around MathML content.
pub fn math(inner: &str) -> String {
    format!("<math><mrow>{inner}</mrow></math>")
}

/// The content (without `<math>`) of a shown expression.
pub fn shown_inner(shown: &Shown, p: &Printer) -> String {
    match shown {
        Shown::Combination(terms) => combination(terms, p),
        Shown::Matrix(rows) => matrix(rows, p),
        other => match other.node(p.symbols()) {
            Some(n) => node(&n, p),
            None => String::new(),
        },
    }
}

/// The content of a shown expression cut at the signs of its top-level sum, each piece
/// beginning with its operator (the first with `lead`): separate inline `<math>` elements let
/// the page wrap a long formula, which MathML itself does not.
pub fn pieces(shown: &Shown, p: &Printer, lead: &str) -> Vec<String> {
    let tree = match shown {
        Shown::Combination(_) | Shown::Matrix(_) => None,
        other => other.node(p.symbols()),
    };
    let Some(Node::Sum(ts)) = tree else {
        return vec![format!("{lead}{}", shown_inner(shown, p))];
    };
    // A sign opening an element is a binary operator of the formula: infix spacing.
    ts.iter()
        .enumerate()
        .map(|(i, t)| match (i, t) {
            (0, _) => format!("{lead}{}", node(t, p)),
            (_, Node::Neg(b)) => {
                let body = node(b, p);
                let body = if matches!(**b, Node::Sum(_)) {
                    fenced(&body)
                } else {
                    body
                };
                format!("<mo form=\"infix\">−</mo>{body}")
            }
            (_, Node::Sum(_)) => format!("<mo form=\"infix\">+</mo>{}", fenced(&node(t, p))),
            _ => format!("<mo form=\"infix\">+</mo>{}", node(t, p)),
        })
        .collect()
}

/// A matrix; its parentheses are drawn by the page's style (`mtable.matrix`), which does
/// not depend on a stretchy math font being installed.
pub fn matrix(rows: &[Vec<Node>], p: &Printer) -> String {
    let mut o = String::from("<mtable class=\"matrix\">");
    for r in rows {
        o.push_str("<mtr>");
        for e in r {
            o.push_str(&format!("<mtd>{}</mtd>", node(e, p)));
        }
        o.push_str("</mtr>");
    }
    o.push_str("</mtable>");
    o
}

/// A matrix of exact entries, each displayed.
pub fn exact_matrix(rows: &[Vec<RatFunc>], p: &Printer) -> String {
    matrix(&Display::plain(p.symbols()).matrix(rows), p)
}

/// One expression, displayed.
pub fn expr(e: &RatFunc, p: &Printer) -> String {
    node(&Display::plain(p.symbols()).expr(e), p)
}

fn combination(terms: &[(RatFunc, [String; 3])], p: &Printer) -> String {
    let d = Display::plain(p.symbols());
    let mut o = String::new();
    let mut first = true;
    for (c, names) in terms.iter().filter(|t| !t.0.is_zero()) {
        let (neg, body) = match d.expr(c) {
            Node::Neg(b) => (true, *b),
            b => (false, b),
        };
        if neg {
            o.push_str("<mo>−</mo>");
        } else if !first {
            o.push_str("<mo>+</mo>");
        }
        first = false;
        match &body {
            Node::Number(q) if q.is_one() => {}
            Node::Number(_) | Node::Monomial(_) | Node::Abbrev(..) => o.push_str(&node(&body, p)),
            _ => o.push_str(&fenced(&node(&body, p))),
        }
        o.push_str(&name(&names[0]));
    }
    if first {
        o.push_str("<mn>0</mn>");
    }
    o
}

fn fenced(s: &str) -> String {
    format!("<mo>(</mo>{s}<mo>)</mo>")
}

/// MathML of a display tree (a sequence of elements, to be put in an `<mrow>`).
pub fn node(n: &Node, p: &Printer) -> String {
    match n {
        Node::Number(q) => number(q),
        Node::Monomial(m) => monomial(m, p),
        Node::Abbrev(a, e) => power(&ident(&a.name.unicode), *e),
        Node::Neg(b) => negated(b, p),
        Node::Sum(ts) => sum(ts, p),
        Node::Product {
            coeff,
            factors,
            denominator,
        } => product(coeff, factors, denominator, p),
        Node::Quadratic {
            coeff,
            vector,
            matrix,
            ..
        } => {
            let c = match &**coeff {
                Node::Number(q) if q.is_one() => String::new(),
                Node::Sum(_) => fenced(&node(coeff, p)),
                Node::Product { denominator, .. } if !denominator.is_empty() => {
                    fenced(&node(coeff, p))
                }
                c => node(c, p),
            };
            let v = ident(&vector.unicode);
            format!(
                "<mfrac><mn>1</mn><mn>2</mn></mfrac>{c}<msup>{v}<mi mathvariant=\"normal\">T</mi></msup><mi mathvariant=\"bold\">{}</mi>{v}",
                escape(&matrix.unicode)
            )
        }
    }
}

/// −b, with a sum in parentheses.
fn negated(b: &Node, p: &Printer) -> String {
    let inner = node(b, p);
    let inner = if matches!(b, Node::Sum(_)) {
        fenced(&inner)
    } else {
        inner
    };
    format!("<mo>−</mo>{inner}")
}

/// A sum: negated terms with their minus, the others after a plus, an inner sum in
/// parentheses.
fn sum(ts: &[Node], p: &Printer) -> String {
    let mut o = String::new();
    for (i, t) in ts.iter().enumerate() {
        match t {
            Node::Neg(b) => o.push_str(&negated(b, p)),
            _ => {
                if i > 0 {
                    o.push_str("<mo>+</mo>");
                }
                let s = node(t, p);
                o.push_str(&if i > 0 && matches!(t, Node::Sum(_)) {
                    fenced(&s)
                } else {
                    s
                });
            }
        }
    }
    o
}

/// A product with its rational coefficient, over its denominator's factors when there are any.
fn product(coeff: &Q, factors: &[Node], denominator: &[Node], p: &Printer) -> String {
    let side = |k: &Q, nodes: &[Node]| {
        let mut o = String::new();
        if !k.is_one() || nodes.is_empty() {
            o.push_str(&format!("<mn>{k}</mn>"));
        }
        for f in nodes {
            let s = node(f, p);
            o.push_str(&if matches!(f, Node::Sum(_)) {
                fenced(&s)
            } else {
                s
            });
        }
        o
    };
    let num = side(&numer(coeff), factors);
    let kd = denom(coeff);
    if denominator.is_empty() && kd.is_one() {
        return num;
    }
    if denominator.is_empty() {
        let head = format!("<mfrac><mn>{}</mn><mn>{kd}</mn></mfrac>", numer(coeff));
        let one = Q::one();
        return format!("{head}{}", side(&one, factors));
    }
    let den = side(&kd, denominator);
    // A lone sum over or under the bar needs no parentheses.
    let strip = |nodes: &[Node], k: &Q, s: String| {
        if nodes.len() == 1 && k.is_one() && matches!(nodes[0], Node::Sum(_)) {
            node(&nodes[0], p)
        } else {
            s
        }
    };
    let num = strip(factors, &numer(coeff), num);
    let den = strip(denominator, &kd, den);
    format!("<mfrac><mrow>{num}</mrow><mrow>{den}</mrow></mfrac>")
}

/// The numerator and denominator of a rational as integer-valued rationals.
fn numer(q: &Q) -> Q {
    Q::from_integer(q.numer().clone())
}

fn denom(q: &Q) -> Q {
    Q::from_integer(q.denom().clone())
}

fn number(q: &Q) -> String {
    if q.denom().is_one() {
        format!("<mn>{}</mn>", q.numer())
    } else {
        format!(
            "<mfrac><mn>{}</mn><mn>{}</mn></mfrac>",
            q.numer(),
            q.denom()
        )
    }
}

fn power(base: &str, e: i32) -> String {
    match e {
        1 => base.to_string(),
        e if e < 0 => format!(
            "<msup>{base}<mrow><mo>−</mo><mn>{}</mn></mrow></msup>",
            e.unsigned_abs()
        ),
        e => format!("<msup>{base}<mn>{e}</mn></msup>"),
    }
}

fn monomial(m: &Monomial, p: &Printer) -> String {
    let s = p.symbols();
    let mut o = String::new();
    let mut root: Option<u64> = None;
    let flush = |o: &mut String, root: &mut Option<u64>| {
        if let Some(n) = root.take() {
            o.push_str(&format!("<msqrt><mn>{n}</mn></msqrt>"));
        }
    };
    for &(v, e) in m.factors() {
        match (v.radicand(), v.role()) {
            (Some(n), _) if e == 1 => {
                // √2·√3 is written √6, as the printer does.
                root = Some(root.unwrap_or(1).saturating_mul(u64::from(n)));
            }
            (Some(n), _) => {
                flush(&mut o, &mut root);
                o.push_str(&power(&format!("<msqrt><mn>{n}</mn></msqrt>"), e));
            }
            (None, Role::Real | Role::NonZero) => {
                flush(&mut o, &mut root);
                o.push_str(&power(&ident(&s.get_var(v).unicode), e));
            }
            (None, _) => {
                flush(&mut o, &mut root);
                let fun = if v.role() == Role::Cos { "cos" } else { "sin" };
                o.push_str(&power(&format!("<mi>{fun}</mi>"), e));
                o.push_str("<mo>&#x2061;</mo><mspace width=\"0.17em\"></mspace>");
                o.push_str(&ident(&s.get_var(v).unicode));
            }
        }
    }
    flush(&mut o, &mut root);
    o
}

/// A string as HTML or MathML text: [`super::escape::html`].
pub fn escape(s: &str) -> String {
    super::escape::html(s)
}

const SUBSCRIPTS: &str = "₀₁₂₃₄₅₆₇₈₉";

/// A symbol's Unicode display as MathML: `ν₁` → `<msub><mi>ν</mi><mn>1</mn></msub>`,
/// `p_χ₂` → p with the index χ₂, `θ̇` one identifier with its dot.
pub fn ident(u: &str) -> String {
    if let Some(k) = u.find('_') {
        if k > 0 && k + 1 < u.len() {
            return format!("<msub>{}{}</msub>", ident(&u[..k]), ident(&u[k + 1..]));
        }
    }
    let digits: String = u.chars().filter(|c| SUBSCRIPTS.contains(*c)).collect();
    let base: String = u.chars().filter(|c| !SUBSCRIPTS.contains(*c)).collect();
    if !digits.is_empty() && !base.is_empty() && u.ends_with(|c| SUBSCRIPTS.contains(c)) {
        let n: String = digits
            .chars()
            .map(|c| {
                let i = SUBSCRIPTS.chars().position(|d| d == c).unwrap_or(0);
                char::from(b'0' + i as u8)
            })
            .collect();
        return format!("<msub>{}<mn>{n}</mn></msub>", mi(&base));
    }
    mi(u)
}

fn mi(s: &str) -> String {
    format!("<mi>{}</mi>", escape(s))
}

/// A named object of a combination: `dχ₁` (an upright d), `∂L*/∂ν₃` as a fraction.
fn name(u: &str) -> String {
    if let Some(v) = u.strip_prefix("∂L*/∂") {
        return format!(
            "<mfrac><mrow><mo>∂</mo><msup><mi>L</mi><mo>*</mo></msup></mrow><mrow><mo>∂</mo>{}</mrow></mfrac>",
            ident(v)
        );
    }
    if let Some(v) = u.strip_prefix('d') {
        if !v.is_empty() {
            return format!("<mi mathvariant=\"normal\">d</mi>{}", ident(v));
        }
    }
    ident(u)
}
