//! Composition: a variant's description (`extends(Base)`, `with(...)`, `replace(...)`,
//! `substitute(...)`) applied to its base's ast, giving one ordinary description that the
//! validate and lower stages read as if it had been written out. The derive, the file reader
//! and the builder all compose here, so a variant means the same at each.
//!
//! The rules, each reported at the variant's token:
//! - the variant's own top level gives only `name`, `crate` and the composition keys, so that
//!   every change to the base is under `with` or `replace`;
//! - `with(key ...)` adds what the base lacks, `replace(key ...)` changes what it has; for the
//!   keyed lists (`kinematics`, `define`, `forces`, `combine`) the rule is per entry, so
//!   `with(forces(chi2 = ...))` adds a force beside the base's;
//! - `substitute(p = expr)` takes a base parameter out of the parameters and makes it the
//!   abbreviation `define(p = expr)`, before the base's definitions;
//! - parameters map to fields by field name: a variant's field named as a base field is that
//!   parameter, with the base's `#[param(...)]` unless it gives its own (which then redeclares
//!   the sign assumption, keeping the symbol); any other field is a new parameter; every base
//!   parameter that is not substituted needs its field.

use super::ast::{Assign, Attrs, Entry, Expr, Key, List, Model, Param, Xi};
use super::Ctxt;
use proc_macro2::Span;

/// One part of a description, whatever its key's form.
enum Part {
    Expr(Entry<Expr>),
    Assigns(Entry<Vec<Assign>>),
    List(Entry<List>),
    Xi(Entry<Xi>),
}

/// The keys with `name = expr` entries, composed entry by entry.
fn keyed(key: Key) -> bool {
    matches!(
        key,
        Key::Kinematics | Key::Define | Key::Forces | Key::Combine
    )
}

fn get(a: &Attrs, key: Key) -> Option<Part> {
    let e = |x: &Option<Entry<Expr>>| x.clone().map(Part::Expr);
    let l = |x: &Option<Entry<Vec<Assign>>>| x.clone().map(Part::Assigns);
    match key {
        Key::Coordinates => a.coordinates.clone().map(Part::List),
        Key::Pseudovelocities => a.pseudovelocities.clone().map(Part::List),
        Key::Kinematics => l(&a.kinematics),
        Key::ConstraintMatrix => a.constraint_matrix.clone().map(Part::Xi),
        Key::Define => l(&a.define),
        Key::KineticEnergy => e(&a.kinetic_energy),
        Key::PotentialEnergy => e(&a.potential_energy),
        Key::Dissipation => e(&a.dissipation),
        Key::Forces => l(&a.forces),
        Key::Normalize => e(&a.normalize),
        Key::TimeScale => e(&a.time_scale),
        Key::Combine => l(&a.combine),
        _ => None,
    }
}

fn set(a: &mut Attrs, key: Key, part: Part) {
    match (key, part) {
        (Key::Coordinates, Part::List(x)) => a.coordinates = Some(x),
        (Key::Pseudovelocities, Part::List(x)) => a.pseudovelocities = Some(x),
        (Key::Kinematics, Part::Assigns(x)) => a.kinematics = Some(x),
        (Key::ConstraintMatrix, Part::Xi(x)) => a.constraint_matrix = Some(x),
        (Key::Define, Part::Assigns(x)) => a.define = Some(x),
        (Key::KineticEnergy, Part::Expr(x)) => a.kinetic_energy = Some(x),
        (Key::PotentialEnergy, Part::Expr(x)) => a.potential_energy = Some(x),
        (Key::Dissipation, Part::Expr(x)) => a.dissipation = Some(x),
        (Key::Forces, Part::Assigns(x)) => a.forces = Some(x),
        (Key::Normalize, Part::Expr(x)) => a.normalize = Some(x),
        (Key::TimeScale, Part::Expr(x)) => a.time_scale = Some(x),
        (Key::Combine, Part::Assigns(x)) => a.combine = Some(x),
        _ => unreachable!("a part is stored under its own key"),
    }
}

fn span_of(part: &Part) -> Span {
    match part {
        Part::Expr(e) => e.key,
        Part::Assigns(e) => e.key,
        Part::List(e) => e.key,
        Part::Xi(e) => e.key,
    }
}

/// The parts of a description keys (everything but name, crate and composition).
fn part_keys() -> impl Iterator<Item = Key> {
    Key::ATTRIBUTES.into_iter().filter(|k| k.is_part())
}

/// A variant applied to its base: the description it stands for. `base` has no composition
/// keys of its own (a chain is composed from its root).
pub(crate) fn compose(base: &Model, variant: &Model, cx: &mut Ctxt) -> Model {
    let from = &base.type_name.text;
    let v = &variant.attrs;
    for key in part_keys() {
        if let Some(part) = get(v, key) {
            let msg = format!(
                "a variant says what it changes: write `with({key} ...)` for a part its base \
                 `{from}` lacks, or `replace({key} ...)` for one it has"
            );
            cx.at(key, span_of(&part), msg);
        }
    }
    let mut a = base.attrs.clone();
    a.name = v.name.clone();
    if v.krate.is_some() {
        a.krate = v.krate.clone();
    }
    a.extends = None;
    a.with = None;
    a.replace = None;
    a.substitute = None;
    a.inherit_unread(v);
    if let Some(w) = &v.with {
        a.inherit_unread(&w.value);
        add(&mut a, &w.value, from, cx);
    }
    if let Some(r) = &v.replace {
        a.inherit_unread(&r.value);
        change(&mut a, &r.value, from, cx);
    }
    let substituted = substitute(&mut a, base, v.substitute.as_ref(), cx);
    Model {
        type_name: variant.type_name.clone(),
        params: params(base, variant, &substituted, cx),
        attrs: a,
    }
}

/// `with(...)`: parts, or entries of keyed lists, the base does not have.
fn add(a: &mut Attrs, with: &Attrs, from: &str, cx: &mut Ctxt) {
    for key in part_keys() {
        let Some(part) = get(with, key) else { continue };
        match (get(a, key), part) {
            (Some(Part::Assigns(mut mine)), Part::Assigns(new)) if keyed(key) => {
                for entry in new.value {
                    let n = &entry.name.text;
                    if mine.value.iter().any(|x| x.name.text == *n) {
                        let msg = format!(
                            "the base `{from}` already has `{key}({n} = ...)`: change it with \
                             `replace({key}({n} = ...))`"
                        );
                        cx.at(key, entry.name.span, msg);
                    } else {
                        mine.value.push(entry);
                    }
                }
                set(a, key, Part::Assigns(mine));
            }
            (Some(_), part) => {
                let msg = format!(
                    "the base `{from}` already has `{key}`: change it with `replace({key} ...)`"
                );
                cx.at(key, span_of(&part), msg);
            }
            (None, part) => set(a, key, part),
        }
    }
}

/// `replace(...)`: parts, or entries of keyed lists, the base has.
fn change(a: &mut Attrs, replace: &Attrs, from: &str, cx: &mut Ctxt) {
    for key in part_keys() {
        let Some(part) = get(replace, key) else {
            continue;
        };
        match (get(a, key), part) {
            (Some(Part::Assigns(mut mine)), Part::Assigns(new)) if keyed(key) => {
                for entry in new.value {
                    let n = &entry.name.text;
                    match mine.value.iter_mut().find(|x| x.name.text == *n) {
                        Some(old) => *old = entry,
                        None => {
                            let msg = format!(
                                "the base `{from}` has no `{key}({n} = ...)` to replace: add it \
                                 with `with({key}({n} = ...))`"
                            );
                            cx.at(key, entry.name.span, msg);
                        }
                    }
                }
                set(a, key, Part::Assigns(mine));
            }
            (Some(_), part) => set(a, key, part),
            (None, part) => {
                let msg = format!(
                    "the base `{from}` has no `{key}` to replace: add it with `with({key} ...)`"
                );
                cx.at(key, span_of(&part), msg);
            }
        }
    }
}

/// `substitute(p = expr, ...)`: each a parameter of the base (not an input), turned into a
/// definition ahead of the base's own. The names substituted.
fn substitute(
    a: &mut Attrs,
    base: &Model,
    subs: Option<&Entry<Vec<Assign>>>,
    cx: &mut Ctxt,
) -> Vec<String> {
    let Some(subs) = subs else { return Vec::new() };
    let from = &base.type_name.text;
    let mut done: Vec<String> = Vec::new();
    let mut defs: Vec<Assign> = Vec::new();
    for s in &subs.value {
        let n = &s.name.text;
        let is_param = base.params.iter().any(|p| p.symbol.text == *n && !p.input);
        if !is_param {
            let msg = format!(
                "`{n}` is not a parameter of the base `{from}`: `substitute` replaces a base \
                 parameter by an expression"
            );
            cx.at(Key::Substitute, s.name.span, msg);
        } else if done.contains(n) {
            cx.at(
                Key::Substitute,
                s.name.span,
                format!("`{n}` is substituted twice"),
            );
        } else {
            done.push(n.clone());
            defs.push(s.clone());
        }
    }
    if !defs.is_empty() {
        let entry = a.define.get_or_insert_with(|| Entry {
            key: subs.key,
            value: Vec::new(),
        });
        defs.append(&mut entry.value);
        entry.value = defs;
    }
    done
}

/// The variant's parameters, in its field order: a field named as a base field is that base
/// parameter (its symbol, sign and displays), any other a new one.
fn params(base: &Model, variant: &Model, substituted: &[String], cx: &mut Ctxt) -> Vec<Param> {
    let from = &base.type_name.text;
    let gone = |p: &Param| substituted.contains(&p.symbol.text);
    let mut out = Vec::new();
    for p in &variant.params {
        let Some(b) = base.params.iter().find(|b| b.field_name == p.field_name) else {
            out.push(p.clone());
            continue;
        };
        if gone(b) {
            let msg = format!(
                "`{}` is substituted, so it is no longer a parameter: remove this field",
                b.symbol.text
            );
            cx.at(Key::Param, p.symbol.span, msg);
            continue;
        }
        // A `#[param(...)]` on the field of a base parameter redeclares its assumptions (the
        // controlled vehicle's ρ > 0); the symbol stays the base's, which its parts use.
        let mut inherited = Param {
            field: p.field.clone(),
            ..b.clone()
        };
        if p.attributed {
            if p.symbol.text != p.field_name && p.symbol.text != b.symbol.text {
                let msg = format!(
                    "`{}` is the base `{from}`'s parameter `{}`, whose symbol its parts use: \
                     a variant cannot rename it",
                    p.field_name, b.symbol.text
                );
                cx.at(Key::Param, p.symbol.span, msg);
            }
            inherited.sign = p.sign;
            inherited.input = p.input;
            inherited.display = p.display.clone().or(inherited.display);
            inherited.latex = p.latex.clone().or(inherited.latex);
        }
        out.push(inherited);
    }
    for b in &base.params {
        if !gone(b) && !variant.params.iter().any(|p| p.field_name == b.field_name) {
            let msg = format!(
                "the variant has no field for the parameter `{}` of its base `{from}`: declare \
                 `{}: f64`, or replace the parameter with `substitute({} = ...)`",
                b.symbol.text, b.field_name, b.symbol.text
            );
            cx.at(Key::Param, variant.type_name.span, msg);
            // Kept, so that the base's uses of it are not a second error.
            out.push(b.clone());
        }
    }
    out
}

impl Attrs {
    /// Keys the variant gave but could not read are not reported missing in the composition.
    fn inherit_unread(&mut self, other: &Attrs) {
        match other.unread_keys() {
            None => self.set_unread_all(),
            Some(keys) => {
                for k in keys {
                    self.mark_unread(k);
                }
            }
        }
    }
}
