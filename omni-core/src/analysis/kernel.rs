//! What the zero roots of a linearization are: whether the kernel of B is a family of steady
//! motions through the point.
//!
//! A zero root of det(μA − B) whose eigenvector is the tangent of a manifold of steady motions
//! through ν₀ is neutral: moving along the manifold is again a steady motion (the Chaplygin
//! sleigh's straight motions v = v₀). A zero root without such a manifold is a critical case
//! of Lyapunov: the nonlinear terms decide (the viscous sleigh at rest, whose kernel direction
//! ω carries v̇ = aω²). The test here is exact and one-sided: F is substituted on the affine
//! space ν₀ + ker B with symbolic coefficients; if it vanishes identically, ν₀ + ker B is a
//! family of steady motions (a linear one) and every semisimple zero root is explained. If it
//! does not, no *linear* family is tangent to the kernel; a curved one still could be, which
//! `omni steady` finds, so the report says "not a family along the kernel", never "no family".

use crate::algebra::{Matrix, RatFunc, Sign, Symbols, Var};
use crate::mechanics::Equations;

/// Whether F vanishes identically on ν₀ + ker B (`point` is ν₀ over `symbols`, `given` the
/// substitution of parameters that made the point steady). `true` when the kernel is zero.
pub fn kernel_is_steady(
    eq: &Equations,
    symbols: &Symbols,
    point: &[RatFunc],
    jacobian: &Matrix,
    given: &dyn Fn(Var) -> Option<RatFunc>,
) -> bool {
    let spec = &eq.spec;
    let basis = jacobian.null_space();
    if basis.is_empty() {
        return true;
    }
    let mut symbols = symbols.clone();
    let coefficients: Vec<RatFunc> = (0..basis.len())
        .map(|i| {
            let s = super::fresh_symbol(&mut symbols, &format!("s{}", i + 1), Sign::Real);
            RatFunc::var(symbols.var(s))
        })
        .collect();
    let along: Vec<RatFunc> = (0..spec.m())
        .map(|a| {
            basis
                .iter()
                .zip(&coefficients)
                .fold(point[a].clone(), |acc, (k, s)| &acc + &(&k[a] * s))
        })
        .collect();
    let on_kernel = |v: Var| {
        (0..spec.m())
            .find(|&a| spec.nu(a) == v)
            .map(|a| along[a].clone())
            .or_else(|| given(v))
    };
    // A denominator that vanishes on the kernel leaves F undefined there: not a family.
    eq.rhs
        .iter()
        .all(|f| f.subs(&on_kernel).is_some_and(|r| r.is_zero()))
}
