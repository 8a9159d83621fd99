//! A report document as one self-contained HTML page: inline CSS, formulas as MathML
//! (`mathml.rs`), no script and nothing fetched from the network. [`page`] is the skeleton
//! (any report can fill its body); [`render`] fills it with a document's sections.

use super::document::{Condition, Document, Fact, Item, Label, Section, Status};
use super::mathml;
use omni_core::algebra::{Format, Printer};
use std::fmt::Write;

const STYLE: &str =
    "body{font-family:'DejaVu Serif',Georgia,serif;max-width:60rem;margin:2rem auto;\
padding:0 1rem;color:#111;line-height:1.5}\
h1{font-size:1.5rem;border-bottom:1px solid #999}h2{font-size:1.15rem;margin-top:1.6rem}\
h3{font-size:1rem;margin:.6rem 0 .2rem}\
section section{margin-left:1.2rem}\
.item{margin:.35rem 0}.label{color:#333}\
math{font-size:1.1em;math-style:normal}math[display=block]{margin:.3rem 0 .3rem 1.5rem}\
mtable.matrix{border-left:1.5px solid #222;border-right:1.5px solid #222;border-radius:.7em;\
padding:.1em .35em}mtable.matrix mtd{padding:.15em .6em}\
.item{overflow-x:auto}\
.status{font-size:.85em;color:#555;margin-left:.6rem}.violated{color:#a00}\
.note{color:#333}\
table td,table th{padding:.15rem .5rem;vertical-align:top}\
figure svg{max-width:100%;height:auto}";

/// A whole page: the title in `<title>` and `<h1>`, then `body` (HTML) as given.
pub fn page(title: &str, body: &str) -> String {
    let t = mathml::escape(title);
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{t}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{t}</h1>\n{body}</body>\n</html>\n"
    )
}

/// The document as a page.
pub fn render(doc: &Document) -> String {
    let p = doc.printer();
    let mut body = String::new();
    for s in doc.sections.iter().filter(|s| s.shows()) {
        section(&mut body, &p, s, 2);
    }
    page(&doc.title.unicode, &body)
}

/// A label as HTML: `_x` becomes a subscript (I_S, p_χ₂*, P_α = Σ p_i V_iα).
fn text(l: &Label) -> String {
    let u = mathml::escape(&l.unicode);
    let mut o = String::new();
    let mut chars = u.chars().peekable();
    while let Some(c) = chars.next() {
        let next_is_word = chars.peek().is_some_and(|n| n.is_alphanumeric());
        if c == '_' && next_is_word {
            o.push_str("<sub>");
            while let Some(&n) = chars.peek() {
                if !(n.is_alphanumeric() || ('\u{0300}'..='\u{036f}').contains(&n)) {
                    break;
                }
                o.push(n);
                chars.next();
            }
            o.push_str("</sub>");
        } else {
            o.push(c);
        }
    }
    o
}

fn section(o: &mut String, p: &Printer, s: &Section, level: usize) {
    if !s.shows() {
        return;
    }
    o.push_str("<section>\n");
    if let Some(h) = &s.heading {
        let _ = writeln!(o, "<h{level}>{}</h{level}>", text(h));
    }
    for item in &s.items {
        self::item(o, p, item, (level + 1).min(6));
    }
    o.push_str("</section>\n");
}

fn item(o: &mut String, p: &Printer, item: &Item, level: usize) {
    match item {
        Item::Formula { label, value, .. } => {
            let _ = writeln!(
                o,
                "<div class=\"item\"><span class=\"label\">{}</span> {}</div>",
                text(label),
                wrapped(&mathml::pieces(value, p, "<mo>=</mo>"))
            );
        }
        Item::Matrix { label, rows, .. } => {
            let _ = writeln!(
                o,
                "<div class=\"item\"><span class=\"label\">{}</span>\n<math display=\"block\"><mrow>{}</mrow></math></div>",
                text(label),
                mathml::exact_matrix(rows, p)
            );
        }
        Item::Condition(c) => condition(o, p, c),
        Item::Fact { label, value, .. } => {
            let _ = writeln!(
                o,
                "<div class=\"item\"><span class=\"label\">{}:</span> {}</div>",
                text(label),
                fact(p, value)
            );
        }
        Item::Note(n) => {
            let _ = writeln!(o, "<p class=\"note\">{}</p>", text(n));
        }
        Item::Data { .. } => {}
        Item::Group(s) => section(o, p, s, level),
    }
}

/// Pieces of one formula as inline `<math>` elements the line may break between.
fn wrapped(pieces: &[String]) -> String {
    pieces
        .iter()
        .map(|x| mathml::math(x))
        .collect::<Vec<_>>()
        .join(" ")
}

fn condition(o: &mut String, p: &Printer, c: &Condition) {
    let rel = match c.relation.suffix(Format::Unicode).trim() {
        "> 0" => "<mo>&gt;</mo><mn>0</mn>",
        "= 0" => "<mo>=</mo><mn>0</mn>",
        _ => "<mo>≠</mo><mn>0</mn>",
    };
    let (class, status) = match c.status {
        Status::Needed => ("status", "needed"),
        Status::Assumed => ("status", "assumed"),
        Status::Violated => ("status violated", "violated"),
    };
    let _ = writeln!(
        o,
        "<div class=\"item\">{}<span class=\"{class}\">{status}</span></div>",
        {
            let mut pieces = mathml::pieces(&c.expr, p, "");
            if let Some(last) = pieces.last_mut() {
                last.push_str(rel);
            }
            wrapped(&pieces)
        }
    );
}

fn fact(p: &Printer, v: &Fact) -> String {
    match v {
        Fact::Count(n) => n.to_string(),
        Fact::Number(x) => super::text::number(*x),
        Fact::Flag(b) => if *b { "yes" } else { "no" }.to_string(),
        Fact::Names(ns) => mathml::escape(
            &ns.iter()
                .map(|n| n.1.clone())
                .collect::<Vec<_>>()
                .join(", "),
        ),
        Fact::Words(w) => mathml::escape(w),
        Fact::Exprs(es) => es
            .iter()
            .map(|e| mathml::math(&mathml::expr(e, p)))
            .collect::<Vec<_>>()
            .join(", "),
    }
}
