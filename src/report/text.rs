//! The Unicode review text of a report document (what people read and snapshots hold). Every
//! string written is passed through [`escape::text`]: an invisible character of a name (a line
//! break, an ANSI escape) is shown as its code.

use super::document::{Document, Fact, Item, Section};
use super::escape;
use omni_core::algebra::{Format, Printer};
use std::fmt::Write;

const F: Format = Format::Unicode;

/// The whole document: its title and first section, then each further section set off by a
/// blank line.
pub fn render(doc: &Document) -> String {
    let p = doc.printer();
    let mut o = String::new();
    let _ = writeln!(o, "{}", escape::text(&doc.title.unicode));
    let mut first = true;
    for s in doc.sections.iter().filter(|s| s.shows()) {
        if !first {
            o.push('\n');
        }
        first = false;
        section_into(&mut o, &p, s, 0);
    }
    o
}

/// One section of a document, as it appears in the whole text (for tests and excerpts).
pub fn section(doc: &Document, s: &Section) -> String {
    let mut o = String::new();
    section_into(&mut o, &doc.printer(), s, 0);
    o
}

fn section_into(o: &mut String, p: &Printer, s: &Section, depth: usize) {
    if !s.shows() {
        return;
    }
    let pad = "  ".repeat(depth);
    let inner = match &s.heading {
        Some(h) => {
            let _ = writeln!(o, "{pad}{}:", escape::text(&h.unicode));
            depth + 1
        }
        None => depth,
    };
    for (k, item) in s.items.iter().enumerate() {
        // Groups listed at the top level (the families of steady motions) are set apart.
        if k > 0 && depth == 0 && s.heading.is_none() && matches!(item, Item::Group(_)) {
            o.push('\n');
        }
        item_into(o, p, item, inner);
    }
}

fn item_into(o: &mut String, p: &Printer, item: &Item, depth: usize) {
    let pad = "  ".repeat(depth);
    match item {
        Item::Formula { label, value, .. } => {
            let _ = writeln!(
                o,
                "{pad}{} = {}",
                escape::text(&label.unicode),
                escape::text(&value.print(p, F))
            );
        }
        Item::Matrix { label, rows, .. } => {
            let _ = writeln!(o, "{pad}{}:", escape::text(&label.unicode));
            for r in rows {
                let r: Vec<String> = r.iter().map(|e| super::display::print(p, e, F)).collect();
                let _ = writeln!(o, "{pad}  [{}]", escape::text(&r.join(", ")));
            }
        }
        Item::Condition(c) => {
            let _ = writeln!(
                o,
                "{pad}{}{}",
                escape::text(&c.expr.print(p, F)),
                c.relation.suffix(F)
            );
        }
        Item::Fact { label, value, .. } => {
            let _ = writeln!(
                o,
                "{pad}{}: {}",
                escape::text(&label.unicode),
                escape::text(&fact(p, value))
            );
        }
        Item::Note(n) => {
            let _ = writeln!(o, "{pad}{}", escape::text(&n.unicode));
        }
        Item::Data { .. } => {}
        Item::Group(s) => section_into(o, p, s, depth),
    }
}

fn fact(p: &Printer, v: &Fact) -> String {
    match v {
        Fact::Count(n) => n.to_string(),
        Fact::Number(x) => number(*x),
        Fact::Flag(b) => if *b { "yes" } else { "no" }.to_string(),
        Fact::Names(ns) => ns
            .iter()
            .map(|n| n.1.clone())
            .collect::<Vec<_>>()
            .join(", "),
        Fact::Words(w) => w.clone(),
        Fact::Exprs(es) => es
            .iter()
            .map(|e| super::display::print(p, e, F))
            .collect::<Vec<_>>()
            .join(", "),
    }
}

/// A number in its shortest round-trip form: plain between 10⁻⁴ and 10¹⁵ (and for 0),
/// in exponent form otherwise.
pub(crate) fn number(x: f64) -> String {
    if x == 0.0 || (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}
