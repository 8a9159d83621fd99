//! The parts of a linearization (`linearization(point).B`, `.charpoly`, `.hurwitz(k)`, …):
//! each a value in the linearization's symbol table, extended by the claim's symbols.

use super::{extend, matrix_shape, single_index, var_in, Ctx, Node, Segment, Table};
use crate::verify::claims::Shape;
use omni_core::algebra::RatFunc;
use omni_core::analysis::{conditions_at_infinity, Linearization};

/// A part of a linearization, from the segment's arguments (`""` without parentheses).
type Part = fn(&Linearization, &str) -> Result<Shape<RatFunc>, String>;

/// The parts of a linearization by name.
const PARTS: &Table<Part> = &[
    ("B", |lin, _| Ok(matrix_shape(&lin.jacobian))),
    ("charpoly", |lin, _| {
        Ok(Shape::Scalar(RatFunc::from(lin.charpoly.clone())))
    }),
    ("reduced", |lin, _| {
        Ok(Shape::Scalar(RatFunc::from(lin.reduced.clone())))
    }),
    ("conditions", |lin, _| {
        Ok(Shape::Vector(lin.conditions.clone()))
    }),
    ("zero_roots", |lin, _| {
        Ok(Shape::Scalar(RatFunc::int(count(lin.zero_roots))))
    }),
    ("stability", stability),
    ("hurwitz", |lin, args| {
        let k = single_index(args, lin.hurwitz.len())?;
        Ok(Shape::Scalar(lin.hurwitz[k].clone()))
    }),
    ("conditions_at_infinity", |lin, args| {
        let x = var_in(&lin.symbols, args)?;
        Ok(Shape::Vector(conditions_at_infinity(
            &lin.conditions,
            x,
            &lin.symbols,
        )))
    }),
    ("coefficient", |lin, args| {
        let k: i32 = args
            .trim()
            .parse()
            .map_err(|_| "coefficient(k) needs a power of mu")?;
        Ok(Shape::Scalar(RatFunc::from(
            lin.charpoly.coefficient(lin.mu, k),
        )))
    }),
];

/// A count as an integer of the algebra.
fn count(k: usize) -> i64 {
    i64::try_from(k).unwrap_or(i64::MAX)
}

/// The stability class as four counts, read by `compare: asymptotically stable`: the zero
/// roots, dim ker B, whether a condition is violated (0 or 1), and the conditions left that
/// the sign machinery did not decide.
fn stability(lin: &Linearization, _: &str) -> Result<Shape<RatFunc>, String> {
    Ok(Shape::Vector(
        [
            lin.zero_roots,
            lin.kernel_dimension,
            usize::from(lin.violated),
            lin.conditions.len(),
        ]
        .map(|k| RatFunc::int(count(k)))
        .to_vec(),
    ))
}

/// The segment `s` after a linearization.
pub(super) fn step(cx: &mut Ctx, lin: &Linearization, s: &Segment) -> Result<Node, String> {
    let part = super::find(PARTS, &s.name)
        .ok_or_else(|| format!("a linearization has no `{}`", s.name))?;
    let v = part(lin, s.args.as_deref().unwrap_or(""))?;
    cx.symbols = extend(&lin.symbols, cx.base);
    Ok(Node::Value(v))
}
