//! Stage 2, validate: every rule of the description language, once, with one wording, for the
//! derive, the file reader and the builder alike. The rules are grouped by the key they are
//! about and named after it: the rule rejecting a kinetic energy of degree 3 is
//! [`kinetic_energy`], the one rejecting a second row for a coordinate is in [`kinematics`].
//!
//! Rules on the description as written (names, which coordinate has which row, counts) run on
//! the ast in [`check`]. Rules that need the exact algebra (linearity, degrees, signs, ranks)
//! are the functions after it, which the lowering calls on each quantity as it builds it; it
//! reports their message on the attribute that introduced the quantity. The two rules on the
//! derived mass matrix (singular, not positive definite) are `mechanics::derive`'s, reported on
//! the kinetic energy by `front::parse_and_derive`.

use super::ast::{Assign, Expr, Key, List, Model, Name};
use super::Ctxt;
use crate::algebra::{
    sign::provably_positive, Matrix, Poly, RatFunc, Role, SymbolKind, Symbols, Var,
};
use crate::mechanics::spec::{linear_in, RESERVED_NAMES};
use proc_macro2::Span;

/// A description that passed the rules on the ast: the parts the lowering reads, each checked.
pub(crate) struct Valid<'a> {
    pub model: &'a Model,
    pub coordinates: &'a [Name],
    pub pseudovelocities: &'a [Name],
    /// `define(...)`, in order, each name new.
    pub definitions: Vec<&'a Assign>,
    /// `kinematics(...)` rows: (coordinate index, row).
    pub kinematics: Vec<(usize, &'a Assign)>,
    /// The Ξ block when well formed: (coordinate index of each row, the rows).
    pub xi: Option<(Vec<usize>, Vec<&'a [Expr]>)>,
    /// `forces(...)`: (coordinate index, force).
    pub forces: Vec<(usize, &'a Assign)>,
    /// `combine(...)`, in order, each name new.
    pub combinations: Vec<&'a Assign>,
}

/// Checks the description as written. `None` when the symbols themselves are wrong (then
/// nothing else can be checked); the other mistakes are reported and their parts left out.
pub(crate) fn check<'a>(model: &'a Model, cx: &mut Ctxt) -> Option<Valid<'a>> {
    shown_as_written(model, cx);
    let (coordinates, pseudovelocities) = symbols(model, cx)?;
    let a = &model.attrs;
    let mut covered = vec![false; coordinates.len()];
    let kinematics = self::kinematics(model, coordinates, &mut covered, cx);
    let xi = constraint_matrix(model, coordinates, pseudovelocities.len(), &mut covered, cx);
    pseudovelocity_map(model, coordinates, &covered, cx);
    kinetic_energy_given(model, cx);
    let taken = |n: &str| taken(model, n);
    Some(Valid {
        model,
        coordinates,
        pseudovelocities,
        definitions: new_names(Key::Define, a.define.as_ref().map(|e| &e.value), &taken, cx),
        kinematics,
        xi,
        forces: forces(model, coordinates, cx),
        combinations: new_names(
            Key::Combine,
            a.combine.as_ref().map(|e| &e.value),
            &taken,
            cx,
        ),
    })
}

/// The strings the reports show as written: the model's name and each parameter's Unicode
/// display have no invisible character, each LaTeX display is of the small math-mode language
/// of [`super::names::latex_display`].
fn shown_as_written(model: &Model, cx: &mut Ctxt) {
    if let Some(e) = &model.attrs.name {
        if let Err(msg) = super::names::printable("the model name", &e.value) {
            cx.at(Key::Name, e.key, msg);
        }
    }
    for p in &model.params {
        let display = p
            .display
            .as_deref()
            .map(|d| super::names::printable("the display", d));
        let latex = p.latex.as_deref().map(super::names::latex_display);
        for msg in [display, latex]
            .into_iter()
            .flatten()
            .filter_map(Result::err)
        {
            cx.at(Key::Param, p.symbol.span, msg);
        }
    }
}

/// `coordinates(...)` and `pseudovelocities(...)`: given, not empty, at most one pseudovelocity
/// per coordinate; with the parameters, every symbol a valid name, not a function name, and
/// declared once.
fn symbols<'a>(model: &'a Model, cx: &mut Ctxt) -> Option<(&'a [Name], &'a [Name])> {
    let before = cx.len();
    let list = |key: Key, entry: &'a Option<super::ast::Entry<List>>, cx: &mut Ctxt| match entry {
        None => {
            if model.attrs.missing_reported(key) {
                let msg = format!("missing `{}` in #[model(...)]", key.example());
                cx.at(key, model.type_name.span, msg);
            }
            None
        }
        Some(e) if e.value.names.is_empty() => {
            cx.at(
                key,
                e.value.span,
                format!("`{key}` lists at least one name"),
            );
            None
        }
        Some(e) => Some(&e.value.names[..]),
    };
    let coords = list(Key::Coordinates, &model.attrs.coordinates, cx);
    let nus = list(Key::Pseudovelocities, &model.attrs.pseudovelocities, cx);
    let (coords, nus) = (coords?, nus?);
    for p in &model.params {
        if !is_valid_symbol(&p.symbol.text) {
            let msg = format!(
                "`{}` is not a valid symbol name: use an identifier such as `Lambda`",
                p.symbol.text
            );
            cx.at(Key::Param, p.symbol.span, msg);
        }
    }
    let declared = model.params.iter().map(|p| (Key::Param, &p.symbol));
    let declared = declared
        .chain(coords.iter().map(|c| (Key::Coordinates, c)))
        .chain(nus.iter().map(|v| (Key::Pseudovelocities, v)));
    let mut seen: Vec<&str> = Vec::new();
    for (key, name) in declared {
        if let Err(msg) = new_symbol(&name.text, seen.contains(&name.text.as_str())) {
            cx.at(key, name.span, msg);
        }
        seen.push(&name.text);
    }
    if nus.len() > coords.len() {
        let msg = format!(
            "{} pseudovelocities for {} coordinates: there can be at most one per coordinate",
            nus.len(),
            coords.len()
        );
        let at = model.attrs.pseudovelocities.as_ref().map(|e| e.key);
        cx.at(
            Key::Pseudovelocities,
            at.unwrap_or(model.type_name.span),
            msg,
        );
    }
    (cx.len() == before).then_some((coords, nus))
}

fn is_valid_symbol(s: &str) -> bool {
    let mut c = s.chars();
    matches!(c.next(), Some(ch) if ch.is_alphabetic() || ch == '_')
        && c.all(|ch| ch.is_alphanumeric() || ch == '_')
}

/// A declared name (a symbol, a definition, a combination) is not a function name of the
/// expression language and not taken.
fn new_symbol(name: &str, taken: bool) -> Result<(), String> {
    if RESERVED_NAMES.contains(&name) {
        return Err(format!(
            "`{name}` is a function name and cannot name a symbol"
        ));
    }
    if taken {
        return Err(format!("the symbol `{name}` is declared twice"));
    }
    Ok(())
}

/// Whether a name is a symbol of the model: a parameter, a coordinate, a pseudovelocity, or a
/// momentum `p_q` the derivation declares.
fn taken(model: &Model, n: &str) -> bool {
    let a = &model.attrs;
    let lists = [&a.coordinates, &a.pseudovelocities];
    let names = lists.into_iter().flatten().flat_map(|e| &e.value.names);
    model.params.iter().any(|p| p.symbol.text == n)
        || names.clone().any(|c| c.text == n)
        || names.clone().any(|c| n.strip_prefix("p_") == Some(&c.text))
}

/// `define(...)` and `combine(...)` declare new names, each once: not a function name, not a
/// symbol, not an earlier definition or combination.
fn new_names<'a>(
    key: Key,
    list: Option<&'a Vec<Assign>>,
    taken: &dyn Fn(&str) -> bool,
    cx: &mut Ctxt,
) -> Vec<&'a Assign> {
    let mut out: Vec<&Assign> = Vec::new();
    for a in list.into_iter().flatten() {
        let n = &a.name.text;
        if RESERVED_NAMES.contains(&n.as_str()) {
            cx.at(
                key,
                a.name.span,
                new_symbol(n, false).expect_err("reserved"),
            );
            continue;
        }
        if taken(n) || out.iter().any(|d| d.name.text == *n) {
            cx.at(
                key,
                a.name.span,
                format!("`{n}` is already a symbol or definition"),
            );
            continue;
        }
        out.push(a);
    }
    out
}

/// `kinematics(...)`: one row per coordinate, for coordinates only.
fn kinematics<'a>(
    model: &'a Model,
    coords: &[Name],
    covered: &mut [bool],
    cx: &mut Ctxt,
) -> Vec<(usize, &'a Assign)> {
    let mut out = Vec::new();
    for a in model.attrs.kinematics.iter().flat_map(|e| &e.value) {
        let id = &a.name.text;
        let Some(ci) = coords.iter().position(|c| c.text == *id) else {
            let msg =
                format!("`{id}` is not a coordinate: kinematics(...) gives q̇ for coordinates");
            cx.at(Key::Kinematics, a.name.span, msg);
            continue;
        };
        if covered[ci] {
            let msg = format!("a second row for coordinate `{id}` in kinematics(...)");
            cx.at(Key::Kinematics, a.name.span, msg);
            continue;
        }
        covered[ci] = true;
        out.push((ci, a));
    }
    out
}

/// `constraint_matrix(...) = [...]`: rows for coordinates that have none in kinematics(...),
/// each listed once, one row of Ξ per listed coordinate, one entry per pseudovelocity.
fn constraint_matrix<'a>(
    model: &'a Model,
    coords: &[Name],
    m: usize,
    covered: &mut [bool],
    cx: &mut Ctxt,
) -> Option<(Vec<usize>, Vec<&'a [Expr]>)> {
    let key = Key::ConstraintMatrix;
    let xi = &model.attrs.constraint_matrix.as_ref()?.value;
    let names = &xi.rows_of.names;
    let mut ok = !names.is_empty();
    if names.is_empty() {
        cx.at(
            key,
            xi.rows_of.span,
            format!("`{key}` lists at least one name"),
        );
    }
    let mut rows_of = Vec::new();
    for id in names {
        let Some(ci) = coords.iter().position(|c| c.text == id.text) else {
            cx.at(key, id.span, format!("`{}` is not a coordinate", id.text));
            ok = false;
            continue;
        };
        if covered[ci] {
            let msg = match rows_of.contains(&ci) {
                true => format!(
                    "coordinate `{}` is listed twice in constraint_matrix(...)",
                    id.text
                ),
                false => format!(
                    "coordinate `{}` already has a row in kinematics(...)",
                    id.text
                ),
            };
            cx.at(key, id.span, msg);
            ok = false;
            continue;
        }
        covered[ci] = true;
        rows_of.push(ci);
    }
    let plural = |n: usize| if n == 1 { "" } else { "s" };
    if xi.rows.len() != names.len() && !names.is_empty() {
        let listed: Vec<&str> = names.iter().map(|n| n.text.as_str()).collect();
        let msg = format!(
            "Ξ has {} row{} but constraint_matrix({}) lists {} coordinate{}",
            xi.rows.len(),
            plural(xi.rows.len()),
            listed.join(", "),
            names.len(),
            plural(names.len()),
        );
        cx.at(key, xi.span, msg);
        ok = false;
    }
    for (k, (row, span)) in xi.rows.iter().enumerate() {
        if row.len() != m {
            let msg = format!(
                "row {} of Ξ has {} entries; it needs one per pseudovelocity ({m})",
                k + 1,
                row.len()
            );
            cx.at(key, *span, msg);
            ok = false;
        }
    }
    ok.then(|| (rows_of, xi.rows.iter().map(|(r, _)| &r[..]).collect()))
}

/// The pseudovelocity map q̇ = V(q)ν is given (by `kinematics(...)`, Ξ or both) and has a row
/// for every coordinate.
fn pseudovelocity_map(model: &Model, coords: &[Name], covered: &[bool], cx: &mut Ctxt) {
    let a = &model.attrs;
    if a.kinematics.is_none() && a.constraint_matrix.is_none() {
        if a.missing_reported(Key::Kinematics) && a.missing_reported(Key::ConstraintMatrix) {
            let msg = "missing `kinematics(...)`: the pseudovelocity map q̇ = V(q)ν";
            cx.at(Key::Kinematics, model.type_name.span, msg);
        }
        return;
    }
    if a.unread(Key::Kinematics) || a.unread(Key::ConstraintMatrix) {
        // The rows may be in the part that could not be read.
        return;
    }
    for (c, _) in coords.iter().zip(covered).filter(|(_, &done)| !done) {
        let id = &c.text;
        let msg = format!(
            "the pseudovelocity map gives no row for coordinate `{id}`: add `{id} = ...` to \
             kinematics(...) or list it in constraint_matrix(...)"
        );
        cx.at(Key::Kinematics, c.span, msg);
    }
}

/// `kinetic_energy = ...` is given.
fn kinetic_energy_given(model: &Model, cx: &mut Ctxt) {
    let a = &model.attrs;
    if a.kinetic_energy.is_none() && a.missing_reported(Key::KineticEnergy) {
        let msg = "missing `kinetic_energy = ...` in #[model(...)]: T(q, q̇) with velocities \
                   written dot(q)";
        cx.at(Key::KineticEnergy, model.type_name.span, msg);
    }
}

/// `forces(...)`: on coordinates, at most one each.
fn forces<'a>(model: &'a Model, coords: &[Name], cx: &mut Ctxt) -> Vec<(usize, &'a Assign)> {
    let mut out: Vec<(usize, &Assign)> = Vec::new();
    for a in model.attrs.forces.iter().flat_map(|e| &e.value) {
        let id = &a.name.text;
        let Some(ci) = coords.iter().position(|c| c.text == *id) else {
            let msg = format!("`{id}` is not a coordinate: forces(...) act on coordinates");
            cx.at(Key::Forces, a.name.span, msg);
            continue;
        };
        if out.iter().any(|(i, _)| *i == ci) {
            let msg = format!("a second force on coordinate `{id}`");
            cx.at(Key::Forces, a.name.span, msg);
            continue;
        }
        out.push((ci, a));
    }
    out
}

// Rules on the lowered algebra. Each returns what is wrong; the lowering reports it on the
// attribute that introduced the quantity.

/// A row of `kinematics(...)` is linear and homogeneous in the pseudovelocities: its
/// coefficients, the row of V(q).
pub(crate) fn kinematics_row(
    coord: &str,
    row: &RatFunc,
    nus: &[Var],
    names: &[Name],
) -> Result<Vec<RatFunc>, String> {
    linear_in(row, nus).ok_or_else(|| {
        let names: Vec<&str> = names.iter().map(|n| n.text.as_str()).collect();
        format!(
            "the row for `{coord}` must be linear and homogeneous in the pseudovelocities ({}): \
             q̇ = V(q)ν",
            names.join(", ")
        )
    })
}

/// The pseudovelocities are independent: V(q) has full column rank.
pub(crate) fn pseudovelocity_rank(map: &Matrix, m: usize) -> Result<(), String> {
    let rank = map.rank();
    if rank < m {
        return Err(format!(
            "the pseudovelocity map has rank {rank} < {m}: the pseudovelocities are not independent"
        ));
    }
    Ok(())
}

const QUADRATIC: &str = "the kinetic energy must be quadratic in the velocities dot(q)";

fn is_velocity(v: Var, symbols: &Symbols) -> bool {
    v.role() != Role::Sqrt && matches!(symbols.get_var(v).kind, SymbolKind::Velocity(_))
}

fn velocity_in_denominator() -> String {
    format!("{QUADRATIC}; a velocity appears in a denominator")
}

/// The lowest and the highest total degree in the velocities over the terms of a nonzero
/// polynomial (exponents may be negative), in i64 so that no sum of exponents can wrap.
fn velocity_orders(p: &crate::algebra::Poly, symbols: &Symbols) -> Option<(i64, i64)> {
    let degrees = p.terms().iter().map(|(m, _)| {
        m.factors()
            .iter()
            .filter(|x| is_velocity(x.0, symbols))
            .map(|x| i64::from(x.1))
            .sum::<i64>()
    });
    degrees.fold(None, |acc, d| match acc {
        None => Some((d, d)),
        Some((lo, hi)) => Some((lo.min(d), hi.max(d))),
    })
}

/// `kinetic_energy`, at each division a/d while it is parsed: refuses a quotient whose
/// normal form must have a velocity in its denominator, before the normal form is formed (it
/// can take a minute: the denominator is rationalized against its conjugates).
///
/// The coefficients (parameters, coordinates and their sin, cos and √ atoms) form an integral
/// domain R, so over R[velocities] the lowest and the highest total degree in the velocities
/// are valuations: ord(xy) = ord x + ord y and deg(xy) = deg x + deg y, and for a quotient
/// ord(a/d) = ord a − ord d, deg(a/d) = deg a − deg d, whatever cancels. A quotient whose
/// denominator is free of velocities is a polynomial in them, with 0 ≤ ord ≤ deg; so
/// ord(a/d) < 0 or deg(a/d) < 0 means a velocity stays in the denominator, and
/// [`kinetic_energy`] would refuse the result. (`dot(x)^3/dot(x)` passes: ord = deg = 2.)
pub(crate) fn kinetic_energy_quotient(
    a: &RatFunc,
    d: &RatFunc,
    symbols: &Symbols,
) -> Result<(), String> {
    let orders = |p| velocity_orders(p, symbols);
    let (Some(an), Some(ad), Some(dn), Some(dd)) = (
        orders(a.numer()),
        orders(a.denom()),
        orders(d.numer()),
        orders(d.denom()),
    ) else {
        // a = 0 or d = 0: nothing to cancel, or the division by zero is reported by the caller.
        return Ok(());
    };
    let ord = an.0 - ad.0 - dn.0 + dd.0;
    let deg = an.1 - ad.1 - dn.1 + dd.1;
    if ord < 0 || deg < 0 {
        return Err(velocity_in_denominator());
    }
    Ok(())
}

/// `kinetic_energy`: a polynomial of degree at most 2 in the velocities dot(q).
pub(crate) fn kinetic_energy(t: &RatFunc, symbols: &Symbols) -> Result<(), String> {
    let is_vel = |v: Var| is_velocity(v, symbols);
    let quadratic = QUADRATIC;
    if t.denom().contains_where(is_vel) {
        return Err(velocity_in_denominator());
    }
    let deg = t.numer().degree_where(is_vel).unwrap_or(0);
    if deg > 2 {
        return Err(format!("{quadratic}; it has degree {deg}"));
    }
    let negative = |(mm, _): &(crate::algebra::Monomial, _)| {
        mm.factors().iter().any(|&(v, e)| is_vel(v) && e < 0)
    };
    if t.numer().terms().iter().any(negative) {
        return Err(quadratic.into());
    }
    Ok(())
}

/// `normalize`: the factor the equations are divided by is not zero.
pub(crate) fn normalize(factor: &RatFunc) -> Result<(), String> {
    match factor.is_zero() {
        true => Err("the normalization factor is zero".into()),
        false => Ok(()),
    }
}

/// `time_scale`: s of τ = s·t is provably positive.
pub(crate) fn time_scale(s: &RatFunc, symbols: &Symbols) -> Result<(), String> {
    if !provably_positive(s, symbols) {
        return Err(
            "the time scale s of τ = s·t must be positive under the declared signs \
                    (declare its parameters `positive`)"
                .into(),
        );
    }
    Ok(())
}

/// A `combine(...)` entry is linear and homogeneous in the inputs: its coefficients.
pub(crate) fn combination(name: &str, e: &RatFunc, inputs: &[Var]) -> Result<Vec<RatFunc>, String> {
    linear_in(e, inputs).ok_or_else(|| {
        format!(
            "`{name}` must be linear and homogeneous in the inputs, with parameter coefficients"
        )
    })
}

/// `combine(...)` determines every input: as many combinations as inputs, with a nonsingular
/// coefficient matrix K. Returns U = K⁻¹u over a common denominator.
pub(crate) fn combinations_invert(
    k: Vec<Vec<RatFunc>>,
    inputs: usize,
    u: &[RatFunc],
) -> Result<(Vec<Poly>, Poly), String> {
    if k.len() != inputs {
        return Err(format!(
            "{} combinations for {inputs} inputs: the equations are rewritten in the \
             combinations, so they must determine every input",
            k.len(),
        ));
    }
    // Column j of K⁻¹ solves K x = e_j; Cramer over a common denominator.
    Matrix::from_rows(k).solve_common(u).ok_or_else(|| {
        "the combinations do not determine the inputs: their coefficient matrix is singular".into()
    })
}

/// Where a rule on a quantity is reported: the key of the first of the attributes that
/// introduced it that is given, else `fallback` (the struct).
pub(crate) fn key_span(keys: &[Option<Span>], fallback: Span) -> Span {
    keys.iter().flatten().next().copied().unwrap_or(fallback)
}
