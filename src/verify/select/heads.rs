//! The first segment of a selector: a quantity of the derived model (`mass_matrix`, `rhs`,
//! `integrals`, …, or one that [`crate::verify::facts`] computes) or an analysis
//! (`linearization(point)`, `steady(unknowns; given)`) that later segments read.

use super::{
    acceleration, exprs, matrix_shape, no_acceleration, no_args, parse_in, substitute, var_in, Ctx,
    Motions, Node, Segment, Table,
};
use crate::verify::claims::{split_top, Shape};
use crate::verify::facts;
use omni_core::algebra::{Matrix, RatFunc, Var};
use omni_core::analysis::linearize;
use omni_core::analysis::steady::steady;
use omni_core::mechanics::IntegralKind;

/// What a first segment derives, from its arguments (`None` without parentheses).
type Derive = fn(&mut Ctx, Option<&str>) -> Result<Node, String>;

/// The first segments that take arguments.
const WITH_ARGUMENTS: &Table<Derive> = &[
    ("linearization", linearization),
    ("steady", steady_motions),
    ("rhs_at", rhs_at),
    ("level", level),
    ("point_velocity", point_velocity),
    ("wheel_rows", wheel_rows),
    ("energy_on_level", energy_on_level),
    ("lyapunov_scaling", lyapunov_scaling),
];

/// The first segments without arguments: the model's derived formulas. (One given arguments
/// is refused after it is derived, so that a quantity the model lacks says so first.)
const WITHOUT_ARGUMENTS: &Table<Derive> = &[
    ("mass_matrix", |cx, _| {
        value(matrix_shape(cx.eq.mass_matrix()))
    }),
    ("rhs", |cx, _| value(Shape::Vector(cx.eq.rhs().to_vec()))),
    ("acceleration", |cx, _| {
        value(Shape::Vector(acceleration(cx.eq)?.to_vec()))
    }),
    ("p_functions", |cx, _| {
        value(Shape::Vector(cx.eq.p_functions().to_vec()))
    }),
    ("momenta", |cx, _| {
        value(Shape::Vector(cx.eq.momenta().to_vec()))
    }),
    ("lagrangian_brackets", |cx, _| {
        value(Shape::Vector(cx.eq.lagrangian_brackets().to_vec()))
    }),
    ("lagrangian", |cx, _| {
        value(Shape::Scalar(cx.eq.lagrangian().clone()))
    }),
    ("brackets", |cx, _| value(matrix_shape(cx.eq.brackets()))),
    ("brackets_star", |cx, _| {
        value(matrix_shape(cx.eq.brackets_star()))
    }),
    ("dt_momenta", dt_momenta),
    ("integrals", integrals),
    ("measure", measure),
    ("xi", xi),
    ("xi_nu", xi_nu),
    ("integrable", integrable),
    ("nonholonomic", |cx, _| {
        let k = i64::try_from(cx.eq.constraints().nonholonomic).unwrap_or(i64::MAX);
        value(Shape::Scalar(RatFunc::int(k)))
    }),
    ("inverse_kinematics", inverse_kinematics),
    ("rhs_in_inputs", rhs_in_inputs),
];

/// Evaluates the first segment.
pub(super) fn head(cx: &mut Ctx, s: &Segment) -> Result<Node, String> {
    let args = s.args.as_deref();
    if let Some(f) = super::find(WITH_ARGUMENTS, &s.name) {
        return f(cx, args);
    }
    let f = super::find(WITHOUT_ARGUMENTS, &s.name)
        .ok_or_else(|| format!("unknown quantity `{}`", s.name))?;
    let node = f(cx, args)?;
    no_args(s)?;
    Ok(node)
}

fn value(v: Shape<RatFunc>) -> Result<Node, String> {
    Ok(Node::Value(v))
}

/// The pseudovelocities as expressions.
fn nu(cx: &Ctx) -> Vec<RatFunc> {
    let spec = cx.eq.spec();
    (0..spec.m()).map(|a| RatFunc::var(spec.nu(a))).collect()
}

fn linearization(cx: &mut Ctx, args: Option<&str>) -> Result<Node, String> {
    let at = args.ok_or("linearization(point) needs the point")?;
    let lin = linearize(cx.eq, at).map_err(|e| e.to_string())?;
    Ok(Node::Lin(Box::new(lin)))
}

fn steady_motions(cx: &mut Ctx, args: Option<&str>) -> Result<Node, String> {
    let args = args.unwrap_or("");
    let (unknowns, given) = args.split_once(';').unwrap_or((args, ""));
    let st = steady(cx.eq, unknowns.trim(), given.trim()).map_err(|e| e.to_string())?;
    Ok(Node::Steady(Box::new(st)))
}

/// d/dt ∂L*/∂ν_α along the equations.
fn dt_momenta(cx: &mut Ctx, _: Option<&str>) -> Result<Node, String> {
    let (eq, spec) = (cx.eq, cx.eq.spec());
    let v = (0..spec.m())
        .map(|a| {
            eq.time_derivative(&eq.lagrangian().diff_var(spec.nu(a)))
                .ok_or_else(|| no_acceleration(eq))
        })
        .collect::<Result<_, _>>()?;
    value(Shape::Vector(v))
}

/// The first integrals: the energy first, then the linear integrals, as a paper lists them.
fn integrals(cx: &mut Ctx, _: Option<&str>) -> Result<Node, String> {
    let mut v: Vec<RatFunc> = Vec::new();
    for kind in [IntegralKind::Energy, IntegralKind::Linear] {
        v.extend(
            cx.eq
                .first_integrals()
                .iter()
                .filter(|i| i.kind == kind)
                .map(|i| i.expr.clone()),
        );
    }
    value(Shape::Vector(v))
}

/// The invariant measure's density ∏ ν_k^{a_k}.
fn measure(cx: &mut Ctx, _: Option<&str>) -> Result<Node, String> {
    let nu = nu(cx);
    let mu = cx
        .eq
        .invariant_measure()
        .ok_or("the derivation found no invariant measure")?;
    let mut density = RatFunc::one();
    for (a, e) in mu.exponents.iter().enumerate() {
        let k = e
            .as_constant()
            .filter(|q| q.is_integer())
            .and_then(|q| i32::try_from(q.numer()).ok())
            .ok_or("the measure's exponents are not small integers")?;
        let p = nu[a].pow(k).ok_or("the measure's density is singular")?;
        density = &density * &p;
    }
    value(Shape::Scalar(density))
}

/// Ξ: the constraint rows of V.
fn xi(cx: &mut Ctx, _: Option<&str>) -> Result<Node, String> {
    let spec = cx.eq.spec();
    value(Shape::Matrix(
        spec.constraint_rows
            .iter()
            .map(|&i| spec.map.row(i).to_vec())
            .collect(),
    ))
}

/// Ξν.
fn xi_nu(cx: &mut Ctx, _: Option<&str>) -> Result<Node, String> {
    let (spec, nu) = (cx.eq.spec(), nu(cx));
    value(Shape::Vector(
        spec.constraint_rows
            .iter()
            .map(|&i| {
                spec.map
                    .row(i)
                    .iter()
                    .zip(&nu)
                    .fold(RatFunc::zero(), |s, (x, n)| &s + &(x * n))
            })
            .collect(),
    ))
}

/// The first integrable combination of the constraints.
fn integrable(cx: &mut Ctx, _: Option<&str>) -> Result<Node, String> {
    let structure = cx.eq.constraints();
    let c = structure
        .integrable
        .first()
        .ok_or("no integrable combination of the constraints")?;
    value(Shape::Vector(c.coefficients.clone()))
}

/// ν from the rows of q̇ = V(q)ν that are not constraints.
fn inverse_kinematics(cx: &mut Ctx, _: Option<&str>) -> Result<Node, String> {
    let spec = cx.eq.spec();
    let free: Vec<usize> = (0..spec.n())
        .filter(|i| !spec.constraint_rows.contains(i))
        .collect();
    if free.len() != spec.m() {
        return Err("the kinematic rows are not square".into());
    }
    let v = Matrix::from_rows(free.iter().map(|&i| spec.map.row(i).to_vec()).collect());
    let inv = v.inverse().ok_or("the kinematic rows are singular")?;
    let qdot: Vec<RatFunc> = free.iter().map(|&i| RatFunc::var(spec.qdot(i))).collect();
    value(Shape::Vector(inv.mul_vec(&qdot)))
}

/// F with the named input combinations written out.
fn rhs_in_inputs(cx: &mut Ctx, _: Option<&str>) -> Result<Node, String> {
    let c = &cx.eq.spec().combinations;
    let sub = |v: Var| {
        c.iter()
            .find(|(i, _)| Some(*i) == v.symbol())
            .map(|(_, e)| e.clone())
    };
    value(Shape::Vector(
        cx.eq
            .rhs()
            .iter()
            .map(|e| e.subs(&sub).ok_or("a combination is singular"))
            .collect::<Result<_, _>>()?,
    ))
}

/// F at a point: `rhs_at(x = e, …)`.
fn rhs_at(cx: &mut Ctx, args: Option<&str>) -> Result<Node, String> {
    let args = args.ok_or("rhs_at(point) needs the point")?;
    let sub = super::assignments_in(&cx.symbols, args)?;
    value(Shape::Vector(
        cx.eq
            .rhs()
            .iter()
            .map(|e| substitute(e, &sub))
            .collect::<Result<_, _>>()?,
    ))
}

/// `level(kind = value; nu)`: ν̇ on a level of a first integral, the velocity `nu` eliminated
/// by it (recorded as the selection's motions).
fn level(cx: &mut Ctx, args: Option<&str>) -> Result<Node, String> {
    let (eq, spec) = (cx.eq, cx.eq.spec());
    let args = args.ok_or("level(kind = value; nu) needs arguments")?;
    let (lhs, var) = args.split_once(';').ok_or("level(kind = value; nu)")?;
    let (kind, level) = lhs.split_once('=').ok_or("level(kind = value; nu)")?;
    let kind = match kind.trim() {
        "energy" => IntegralKind::Energy,
        "linear" => IntegralKind::Linear,
        k => return Err(format!("`{k}` is not an integral kind (energy, linear)")),
    };
    let integral = eq
        .first_integrals()
        .iter()
        .find(|i| i.kind == kind)
        .ok_or("the derivation found no such integral")?;
    let level = parse_in(&cx.symbols, level.trim())?;
    let x = var_in(&cx.symbols, var)?;
    // I = a·x + b with a, b free of x: x = (level − b)/a.
    let zero = |v: Var| (v == x).then(RatFunc::zero);
    let b = integral
        .expr
        .subs(&zero)
        .ok_or("the integral is singular")?;
    let a = integral.expr.diff_var(x);
    if a.is_zero() || a.contains(x) || !(&(&a * &RatFunc::var(x)) + &b).eq(&integral.expr) {
        return Err("the integral is not linear in the eliminated velocity".into());
    }
    let value = (&level - &b).checked_div(&a).ok_or("division by zero")?;
    let on = |v: Var| (v == x).then(|| value.clone());
    let mut acc = Vec::new();
    for a in 0..spec.m() {
        if spec.nu(a) == x {
            continue;
        }
        let e = acceleration(eq)?[a]
            .subs(&on)
            .ok_or("singular on the level")?;
        acc.push((spec.nudot(a), e));
    }
    cx.motions = Some(Motions {
        accelerations: acc.clone(),
        eliminated: (x, value),
    });
    Ok(Node::Value(Shape::Vector(
        acc.into_iter().map(|(_, e)| e).collect(),
    )))
}

/// `point_velocity(xi, eta)`: a body point's velocity from the kinematics.
fn point_velocity(cx: &mut Ctx, args: Option<&str>) -> Result<Node, String> {
    let args = args.ok_or("point_velocity(xi, eta) needs the point")?;
    let p = exprs(&cx.symbols, args, 2)?;
    let v = facts::point_velocity(cx.eq, &cx.symbols, &p[0], &p[1])?;
    value(Shape::Vector(v.to_vec()))
}

/// `wheel_rows(xi, eta, e_xi, e_eta; …)`: the constraint rows of wheels placed in the body.
fn wheel_rows(cx: &mut Ctx, args: Option<&str>) -> Result<Node, String> {
    let args = args.ok_or("wheel_rows(xi, eta, e_xi, e_eta; ...) needs the wheels")?;
    let rows = split_top(args, ';')
        .ok_or("the parentheses do not balance")?
        .iter()
        .map(|w| {
            let p = exprs(&cx.symbols, w, 4)?;
            let w = [p[0].clone(), p[1].clone(), p[2].clone(), p[3].clone()];
            facts::wheel_row(cx.eq, &cx.symbols, &w)
        })
        .collect::<Result<Vec<_>, String>>()?;
    value(Shape::Matrix(rows))
}

/// `energy_on_level(linear = value; nu)`: the energy with `nu` eliminated by the linear
/// integral.
fn energy_on_level(cx: &mut Ctx, args: Option<&str>) -> Result<Node, String> {
    let args = args.ok_or("energy_on_level(linear = value; nu) needs arguments")?;
    let (lhs, var) = args
        .split_once(';')
        .ok_or("energy_on_level(linear = value; nu)")?;
    let (kind, level) = lhs
        .split_once('=')
        .ok_or("energy_on_level(linear = value; nu)")?;
    if kind.trim() != "linear" {
        return Err("energy_on_level eliminates a velocity by the linear integral".into());
    }
    let level = parse_in(&cx.symbols, level.trim())?;
    let x = var_in(&cx.symbols, var)?;
    value(Shape::Scalar(facts::energy_on_level(cx.eq, &level, x)?))
}

/// `lyapunov_scaling(p)`: L₁(p)/L₁(1), with how it was found.
fn lyapunov_scaling(cx: &mut Ctx, args: Option<&str>) -> Result<Node, String> {
    let p = var_in(&cx.symbols, args.unwrap_or(""))?;
    let (factor, ev) = facts::lyapunov_scaling(cx.eq, p)?;
    cx.how.push(ev);
    value(Shape::Scalar(factor))
}
