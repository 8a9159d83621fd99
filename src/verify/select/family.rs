//! Steady motions and a steady family: `steady(…).family(k)`, then the family's parts
//! (`.linearization`, `.equation`, `.solved`, `.curve.input`, `.vertex.parameter`, …) and the
//! derived facts along it (`.lyapunov_sampling(…)`, `.domains(…)`, `.hurwitz_pattern(…)`).

use super::{
    extend, rational_values, rationals, sample_count, single_index, three_vars, Ctx, Node, Segment,
    Table,
};
use crate::verify::claims::{split_top, Shape};
use crate::verify::facts::{self, Fact};
use omni_core::algebra::{RatFunc, Var, Q};
use omni_core::analysis::steady::{Family, SteadyMotions};

/// The segment after `steady(…)`: only `family(k)`.
pub(super) fn steady_step(st: Box<SteadyMotions>, s: &Segment) -> Result<Node, String> {
    match s.name.as_str() {
        "family" => {
            let k = single_index(s.args.as_deref().unwrap_or(""), st.families.len())?;
            Ok(Node::Family(st, "", k))
        }
        other => Err(format!("steady motions have no `{other}` (family(n))")),
    }
}

/// What a segment inside a family derives: the family `k` of the motions, the segment's
/// arguments (`""` without parentheses).
type Part = fn(&mut Ctx, Box<SteadyMotions>, usize, &str) -> Result<Node, String>;

/// The parts of a family, by name.
const FAMILY: &Table<Part> = &[
    ("linearization", |cx, st, k, _| {
        let lin = st
            .linearize(cx.eq, &st.families[k])
            .map_err(|e| e.to_string())?;
        Ok(Node::Lin(Box::new(lin)))
    }),
    ("equation", |_, st, k, _| {
        let e = st.families[k]
            .equations
            .first()
            .ok_or("the family has no equation")?;
        Ok(Node::Value(Shape::Scalar(RatFunc::from(e.clone()))))
    }),
    ("solved", |_, st, k, _| {
        let solved = &st.families[k].solved;
        Ok(Node::Value(Shape::Vector(
            solved.iter().map(|(_, e)| e.clone()).collect(),
        )))
    }),
    ("curve", |_, st, k, _| Ok(Node::Family(st, "curve", k))),
    ("vertex", |_, st, k, _| Ok(Node::Family(st, "vertex", k))),
    ("lyapunov_sampling", lyapunov_sampling),
    ("domains", domains),
    ("hurwitz_pattern", hurwitz_pattern),
];

/// The parts of a family's curve u = g(x), by name.
const CURVE: &Table<Part> = &[
    ("solved", |_, st, k, _| {
        let c = curve(&st.families[k])?;
        Ok(Node::Value(Shape::Vector(
            c.solved.iter().map(|(_, e)| e.clone()).collect(),
        )))
    }),
    ("input", |_, st, k, _| {
        let c = curve(&st.families[k])?;
        Ok(Node::Value(Shape::Scalar(c.input_value.clone())))
    }),
];

fn curve(fam: &Family) -> Result<&omni_core::analysis::steady::Curve, String> {
    fam.curve
        .as_ref()
        .ok_or_else(|| "the family is not a curve".to_string())
}

/// The segment `s` inside family `k` at `path` (`""`, `"curve"`, `"vertex"`).
pub(super) fn step(
    cx: &mut Ctx,
    st: Box<SteadyMotions>,
    path: &'static str,
    k: usize,
    s: &Segment,
) -> Result<Node, String> {
    cx.symbols = extend(&st.symbols, cx.base);
    let args = s.args.as_deref().unwrap_or("");
    let table = match path {
        "" => FAMILY,
        "curve" => CURVE,
        _ => return vertex(&st.families[k], &s.name),
    };
    match super::find(table, &s.name) {
        Some(part) => part(cx, st, k, args),
        None => Err(format!("a family has no `{}`", s.name)),
    }
}

/// A part of the curve's vertex (its first fold): `parameter`, `input`, `curvature`.
fn vertex(fam: &Family, name: &str) -> Result<Node, String> {
    let f = curve(fam)?.folds.first().ok_or("the curve has no vertex")?;
    Ok(Node::Value(Shape::Scalar(match name {
        "parameter" => f.parameter.clone(),
        "input" => f.input.clone(),
        "curvature" => f.curvature.clone(),
        _ => return Err(format!("a vertex has no `{name}`")),
    })))
}

/// A sampling's count, its three variables and the fixed values.
type Sampling = (usize, [Var; 3], Vec<(String, Q)>);

/// `n; x, y, z; p = value, …`: a sampling's arguments.
fn sampling_args(cx: &Ctx, args: &str, usage: &str) -> Result<Sampling, String> {
    let parts = split_top(args, ';').ok_or("unbalanced")?;
    let [n, vars, fixed] = parts.as_slice() else {
        return Err(usage.into());
    };
    Ok((
        sample_count(n)?,
        three_vars(&cx.symbols, vars)?,
        rationals(&cx.symbols, fixed)?,
    ))
}

/// `lyapunov_sampling(n; lambda, rho, sigma; Lambda = 1)`: the sign of l₁ sampled along the
/// family (a sampling, recorded as the selection's fact).
// The table's signature: a part may keep the motions (`curve`, `vertex`).
#[allow(clippy::boxed_local)]
fn lyapunov_sampling(
    cx: &mut Ctx,
    st: Box<SteadyMotions>,
    k: usize,
    args: &str,
) -> Result<Node, String> {
    let (n, vars, fixed) =
        sampling_args(cx, args, "lyapunov_sampling(n; x, y, z; p = value, ...)")?;
    let smp = facts::cached_sampling(cx.eq, &st, k, vars, &fixed, n)?;
    let counts = [smp.points, smp.inside, smp.positive]
        .map(|c| RatFunc::int(i64::try_from(c).unwrap_or(i64::MAX)));
    cx.fact = Some(Fact::Sampling(smp));
    Ok(Node::Value(Shape::Vector(counts.to_vec())))
}

/// `domains(n; lambda, rho, sigma; Lambda = 1)`: the domains I and II, with the sampling of l₁
/// as above.
// The table's signature: a part may keep the motions (`curve`, `vertex`).
#[allow(clippy::boxed_local)]
fn domains(cx: &mut Ctx, st: Box<SteadyMotions>, k: usize, args: &str) -> Result<Node, String> {
    let (n, vars, fixed) = sampling_args(cx, args, "domains(n; x, y, z; p = value, ...)")?;
    let d = facts::domains(cx.eq, &st, k, vars, &fixed, n)?;
    let value = Shape::Vector(vec![d.f.clone(), d.g.clone()]);
    cx.fact = Some(Fact::Domains(d));
    Ok(Node::Value(value))
}

/// `hurwitz_pattern(witness)`: Δₙ₋₁ along the family and its sign pattern about the vertex.
// The table's signature: a part may keep the motions (`curve`, `vertex`).
#[allow(clippy::boxed_local)]
fn hurwitz_pattern(
    cx: &mut Ctx,
    st: Box<SteadyMotions>,
    k: usize,
    args: &str,
) -> Result<Node, String> {
    let fam = &st.families[k];
    let c = curve(fam)?;
    let vertex = c.folds.first().ok_or("the curve has no vertex")?;
    let lin = st.linearize(cx.eq, fam).map_err(|e| e.to_string())?;
    let deg = lin.reduced.degree(lin.mu).unwrap_or(0);
    if deg < 2 {
        return Err("no Hurwitz determinant Δₙ₋₁".into());
    }
    let r = lin.hurwitz[deg as usize - 2].clone();
    let witness = rational_values(&cx.symbols, args)?;
    let p = facts::hurwitz_pattern(
        &r,
        &cx.symbols,
        c.parameter,
        [&vertex.parameter, &RatFunc::zero()],
        &witness,
    )?;
    cx.fact = Some(Fact::Pattern(p));
    Ok(Node::Value(Shape::Scalar(r)))
}
