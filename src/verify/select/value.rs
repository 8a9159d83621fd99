//! Operations on a value: `.upper`, `.at(x = e, …)`, `.times(e)`, `.entries(i, …)`,
//! `.minor(i, …)`, `.coefficient(x, k)`, `.supremum_where_negative(x, y, z)`.

use super::{assignments_in, index_list, parse_in, substitute, three_vars, var_in, Ctx, Node};
use super::{Segment, Table};
use crate::verify::claims::Shape;
use crate::verify::facts::{self, Fact};
use omni_core::algebra::{Matrix, RatFunc, Sign, SymbolKind};

/// An operation on a value, from the segment's arguments (`""` without parentheses).
type Operation = fn(&mut Ctx, Shape<RatFunc>, &str) -> Result<Shape<RatFunc>, String>;

/// The operations on a value, by name.
const OPERATIONS: &Table<Operation> = &[
    ("upper", upper),
    ("at", |cx, v, args| {
        let sub = assignments_in(&cx.symbols, args)?;
        v.try_map(|e| substitute(e, &sub))
    }),
    ("times", |cx, v, args| {
        let k = parse_in(&cx.symbols, args)?;
        v.try_map(|e| Ok::<_, String>(e * &k))
    }),
    ("supremum_where_negative", supremum_where_negative),
    ("entries", |_, v, args| {
        let flat: Vec<RatFunc> = v.entries().into_iter().cloned().collect();
        let k = index_list(args, flat.len())?;
        Ok(Shape::Vector(k.iter().map(|&i| flat[i].clone()).collect()))
    }),
    ("minor", minor),
    ("coefficient", coefficient),
];

/// The segment `s` on the value `v`.
pub(super) fn step(cx: &mut Ctx, v: Shape<RatFunc>, s: &Segment) -> Result<Node, String> {
    let op = super::find(OPERATIONS, &s.name)
        .ok_or_else(|| format!("`{}` does not apply here", s.name))?;
    Ok(Node::Value(op(cx, v, s.args.as_deref().unwrap_or(""))?))
}

/// The entries above the diagonal of a matrix, row by row.
fn upper(_: &mut Ctx, v: Shape<RatFunc>, _: &str) -> Result<Shape<RatFunc>, String> {
    match v {
        Shape::Matrix(rows) => {
            let mut out = Vec::new();
            for i in 0..rows.len() {
                for j in i + 1..rows.len() {
                    out.push(rows[i][j].clone());
                }
            }
            Ok(Shape::Vector(out))
        }
        _ => Err("`upper` needs a matrix".into()),
    }
}

/// A minor of a square block: rows and columns from 1 to the smaller dimension.
fn minor(_: &mut Ctx, v: Shape<RatFunc>, args: &str) -> Result<Shape<RatFunc>, String> {
    match v {
        Shape::Matrix(rows) => {
            let width = rows.first().map_or(0, Vec::len);
            let k = index_list(args, rows.len().min(width))?;
            let sub = Matrix::from_rows(
                k.iter()
                    .map(|&i| k.iter().map(|&j| rows[i][j].clone()).collect())
                    .collect(),
            );
            Ok(Shape::Scalar(sub.determinant()))
        }
        _ => Err("`minor` needs a matrix".into()),
    }
}

/// `coefficient(x, k)`: the coefficient of x^k of an expression polynomial in x.
fn coefficient(cx: &mut Ctx, v: Shape<RatFunc>, args: &str) -> Result<Shape<RatFunc>, String> {
    let (x, k) = args.split_once(',').ok_or("coefficient(x, k)")?;
    let x = var_in(&cx.symbols, x)?;
    let k: i32 = k
        .trim()
        .parse()
        .map_err(|_| "coefficient(x, k): k is a power")?;
    match v {
        Shape::Scalar(e) if !e.denom().contains(x) => {
            let c = RatFunc::from(e.numer().coefficient(x, k));
            Ok(Shape::Scalar(
                c.checked_div(&RatFunc::from(e.denom().clone()))
                    .ok_or("zero denominator")?,
            ))
        }
        _ => Err("`coefficient` needs an expression polynomial in x".into()),
    }
}

/// `supremum_where_negative(x, y, z)`: the supremum of x where the expression is negative, as
/// the minimal polynomial of the bound in a new symbol L (recorded as the selection's fact).
fn supremum_where_negative(
    cx: &mut Ctx,
    v: Shape<RatFunc>,
    args: &str,
) -> Result<Shape<RatFunc>, String> {
    let vars = three_vars(&cx.symbols, args)?;
    let Shape::Scalar(e) = v else {
        return Err("`supremum_where_negative` needs one expression".into());
    };
    let sup = facts::supremum_where_negative(&e, &cx.symbols, vars)?;
    let l = match cx.symbols.var_named("L") {
        Some(l) => l,
        None => {
            let i = cx.symbols.add("L", SymbolKind::Other, Sign::Positive);
            cx.symbols.var(i)
        }
    };
    let value = sup
        .polynomial
        .as_ref()
        .map(|p| RatFunc::from(p.to_poly(l).primitive_integer().1))
        .unwrap_or_else(RatFunc::zero);
    cx.fact = Some(Fact::Supremum(sup));
    Ok(Shape::Scalar(value))
}
