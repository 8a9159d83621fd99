//! The LaTeX form of a report document: one `align*` block per top-level section (per group,
//! for a section of groups such as the families of steady motions), headings as comments.
//! Every string of words is escaped by [`super::escape`]: a heading or title by
//! [`latex_comment`], a sentence by [`latex_text`].

use super::document::{Document, Fact, Item, Section};
use super::escape::{latex_comment, latex_text};
use omni_core::algebra::{Format, Printer};
use std::fmt::Write;

const F: Format = Format::Latex;

/// The whole document.
pub fn render(doc: &Document) -> String {
    let p = doc.printer();
    let mut o = String::new();
    let _ = writeln!(o, "% omni: {}", latex_comment(&doc.title.unicode));
    for s in doc.sections.iter().filter(|s| s.shows()) {
        let groups = s.items.iter().all(|i| matches!(i, Item::Group(_)));
        if groups && s.heading.is_none() {
            for i in &s.items {
                if let Item::Group(g) = i {
                    block(&mut o, &p, g);
                }
            }
        } else {
            block(&mut o, &p, s);
        }
    }
    o
}

/// One `align*` block.
fn block(o: &mut String, p: &Printer, s: &Section) {
    if !s.shows() {
        return;
    }
    if let Some(h) = &s.heading {
        let _ = writeln!(o, "% {}", latex_comment(&h.unicode));
    }
    let _ = writeln!(o, "\\begin{{align*}}");
    for item in &s.items {
        item_into(o, p, item);
    }
    let _ = writeln!(o, "\\end{{align*}}");
}

fn nested(o: &mut String, p: &Printer, s: &Section) {
    if s.items.is_empty() {
        return;
    }
    if let Some(h) = &s.heading {
        let _ = writeln!(o, "% {}", latex_comment(&h.unicode));
    }
    for item in &s.items {
        item_into(o, p, item);
    }
}

fn item_into(o: &mut String, p: &Printer, item: &Item) {
    match item {
        Item::Formula { label, value, .. } => {
            let _ = writeln!(o, "{} &= {} \\\\", label.latex, value.print(p, F));
        }
        Item::Matrix { label, rows, .. } => {
            let rows: Vec<String> = rows
                .iter()
                .map(|r| {
                    r.iter()
                        .map(|e| super::display::print(p, e, F))
                        .collect::<Vec<_>>()
                        .join(" & ")
                })
                .collect();
            let _ = writeln!(
                o,
                "{} &= \\begin{{pmatrix}} {} \\end{{pmatrix}} \\\\",
                label.latex,
                rows.join(" \\\\ ")
            );
        }
        Item::Condition(c) => {
            let _ = writeln!(o, "&{}{} \\\\", c.expr.print(p, F), c.relation.suffix(F));
        }
        Item::Fact { label, value, .. } => {
            let v = match value {
                Fact::Count(n) => n.to_string(),
                Fact::Number(x) => super::text::number(*x),
                Fact::Flag(b) => if *b { "yes" } else { "no" }.into(),
                Fact::Names(ns) => ns
                    .iter()
                    .map(|n| n.2.clone())
                    .collect::<Vec<_>>()
                    .join(", "),
                Fact::Words(w) => format!("\\text{{{}}}", latex_text(w)),
                Fact::Exprs(es) => es
                    .iter()
                    .map(|e| super::display::print(p, e, F))
                    .collect::<Vec<_>>()
                    .join(", "),
            };
            let _ = writeln!(o, "&{}\\colon {v} \\\\", label.latex);
        }
        Item::Note(n) => {
            let _ = writeln!(o, "&{} \\\\", n.latex);
        }
        Item::Data { .. } => {}
        Item::Group(s) => nested(o, p, s),
    }
}
