//! The JSON form of a report document: expressions in omni's ASCII form, which parses back.
//! Every key is documented in `docs/json.md`.

use super::document::{Condition, Document, Fact, Item, Layout, Section};
use omni_core::algebra::{Format, Printer};
use serde_json::{Map, Value};

const F: Format = Format::Ascii;

/// The document as one JSON object: each section under its key (or, for an inline section,
/// its items' keys at the top level).
pub fn render(doc: &Document) -> Value {
    let p = doc.printer();
    let mut obj = Map::new();
    for s in &doc.sections {
        insert(&mut obj, &p, s);
    }
    Value::Object(obj)
}

fn insert(obj: &mut Map<String, Value>, p: &Printer, s: &Section) {
    match s.layout {
        Layout::Inline => {
            for item in &s.items {
                match item {
                    Item::Group(g) if g.layout == Layout::Inline => insert(obj, p, g),
                    _ => {
                        if let Some((k, v)) = keyed(p, item) {
                            obj.insert(k, v);
                        }
                    }
                }
            }
        }
        _ => {
            obj.insert(s.key.clone(), section(p, s));
        }
    }
}

/// A section as a value: an object (by the items' keys) or an array (in order).
fn section(p: &Printer, s: &Section) -> Value {
    match s.layout {
        Layout::List => Value::Array(s.items.iter().filter_map(|i| value(p, i)).collect()),
        Layout::Object | Layout::Inline => {
            let mut obj = Map::new();
            for item in &s.items {
                match item {
                    Item::Group(g) if g.layout == Layout::Inline => insert(&mut obj, p, g),
                    _ => {
                        if let Some((k, v)) = keyed(p, item) {
                            obj.insert(k, v);
                        }
                    }
                }
            }
            Value::Object(obj)
        }
    }
}

fn keyed(p: &Printer, item: &Item) -> Option<(String, Value)> {
    let key = match item {
        Item::Formula { key, .. }
        | Item::Matrix { key, .. }
        | Item::Fact { key, .. }
        | Item::Data { key, .. } => key.clone(),
        Item::Group(g) => g.key.clone(),
        Item::Condition(c) if !c.key.is_empty() => c.key.clone(),
        Item::Condition(_) | Item::Note(_) => return None,
    };
    // An item without a key is for people only (a formula restating another in words).
    if key.is_empty() {
        return None;
    }
    value(p, item).map(|v| (key, v))
}

fn value(p: &Printer, item: &Item) -> Option<Value> {
    Some(match item {
        Item::Formula { value, .. } => Value::String(value.print(p, F)),
        Item::Matrix { rows, .. } => Value::Array(
            rows.iter()
                .map(|r| {
                    Value::Array(
                        r.iter()
                            .map(|e| Value::String(super::display::print(p, e, F)))
                            .collect(),
                    )
                })
                .collect(),
        ),
        Item::Condition(c) => condition(p, c),
        Item::Fact { value, .. } | Item::Data { value, .. } => fact(p, value),
        Item::Note(_) => return None,
        Item::Group(g) => section(p, g),
    })
}

fn fact(p: &Printer, value: &Fact) -> Value {
    match value {
        Fact::Count(n) => Value::from(*n),
        Fact::Number(x) => Value::from(*x),
        Fact::Flag(b) => Value::Bool(*b),
        Fact::Names(ns) => Value::Array(ns.iter().map(|n| Value::String(n.0.clone())).collect()),
        Fact::Words(w) => Value::String(w.clone()),
        Fact::Exprs(es) => Value::Array(
            es.iter()
                .map(|e| Value::String(super::display::print(p, e, F)))
                .collect(),
        ),
    }
}

/// `{"text": "a > 0", "expr": "a", "relation": ">", "status": "needed"}`.
fn condition(p: &Printer, c: &Condition) -> Value {
    let expr = c.expr.print(p, F);
    let suffix = c.relation.suffix(F);
    let mut o = Map::new();
    o.insert("text".into(), Value::String(format!("{expr}{suffix}")));
    o.insert("expr".into(), Value::String(expr));
    o.insert(
        "relation".into(),
        Value::String(suffix.trim().trim_end_matches('0').trim().to_string()),
    );
    o.insert("status".into(), Value::String(c.status.key().into()));
    Value::Object(o)
}
