//! Stability along a one-parameter family of steady motions, decided exactly at a rational
//! parameter point: the critical values of the family's parameter x as real algebraic numbers
//! (isolating intervals with rational ends, refined on demand), and the stability of every
//! interval between them.
//!
//! On the family the characteristic polynomial p(μ) = c₀μⁿ + … + cₙ (c₀ = det A·const ≠ 0) has
//! coefficients and Hurwitz determinants that are rational functions of x. An eigenvalue lies
//! on the imaginary axis exactly where cₙ = 0 (μ = 0) or Δₙ₋₁ = 0 (by Orlando's formula
//! Δₙ₋₁ = ±c₀ⁿ⁻¹ ∏_{i<j}(μ_i + μ_j), which vanishes for a pair ±iω₀ — or for a pair ±a of real
//! roots, a neutral saddle, which the numeric check of a Hopf point tells apart). Between
//! consecutive roots of cₙΔₙ₋₁ no eigenvalue is on the axis, so the stability is constant there
//! and is decided by the Routh–Hurwitz criterion (all Δ_k > 0 with c₀ > 0) at one rational
//! sample point, exactly.

use super::InputError;
use super::{AnalysisError, Linearization};
use crate::algebra::univariate::{RealAlgebraic, UPoly};
use crate::algebra::{Poly, RatFunc, Var, Q};
use num_traits::{One, Zero};

/// Why a parameter value is critical.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum CriticalKind {
    /// cₙ = 0: a real eigenvalue passes through 0.
    ZeroEigenvalue,
    /// Δₙ₋₁ = 0: a pair μ, −μ (a Hopf point when the pair is ±iω₀).
    PairSumZero,
    /// A root of an excluded polynomial (ω = 0 for the rotary motions): not a point of the
    /// family, but the end of an interval.
    NotOnFamily,
}

/// A critical value of the family's parameter.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct CriticalPoint {
    /// Which condition vanishes.
    pub kind: CriticalKind,
    /// The value, a real algebraic number.
    pub value: RealAlgebraic,
}

/// An open interval of the parameter between critical values, with its stability.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct StabilityInterval {
    /// Lower end (`None`: −∞); a critical value's isolating-interval upper end or the value.
    pub from: Option<Q>,
    /// Upper end (`None`: +∞).
    pub to: Option<Q>,
    /// The rational sample where the stability was decided.
    pub sample: Q,
    /// Whether the steady motions of the interval are asymptotically stable (otherwise an
    /// eigenvalue has a positive real part, unless the family is `identically_critical`).
    pub stable: bool,
}

/// The exact stability of a family along its parameter.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct FamilyStability {
    /// The family's parameter x.
    pub parameter: Var,
    /// cₙ as a polynomial in x (numerator).
    pub constant_term: UPoly,
    /// Δₙ₋₁ as a polynomial in x (numerator).
    pub hurwitz: UPoly,
    /// The critical values, increasing.
    pub points: Vec<CriticalPoint>,
    /// The intervals between them, increasing.
    pub intervals: Vec<StabilityInterval>,
    /// cₙ or Δₙ₋₁ vanishes identically on the family (a manifold of equilibria, or a pair ±iω₀
    /// all along it): an eigenvalue stays on the imaginary axis, and an interval's `stable =
    /// false` then means only "not asymptotically stable".
    pub identically_critical: bool,
}

/// The value of a rational function at the rational values, as a polynomial in x (its
/// numerator, denominators that are nonzero constants divided out), or why not.
fn in_x(
    e: &RatFunc,
    x: Var,
    values: &dyn Fn(Var) -> Option<Q>,
    names: &dyn Fn(Var) -> String,
) -> Result<(UPoly, UPoly), AnalysisError> {
    let missing = std::cell::RefCell::new(None);
    let s = e
        .subs(&|v| {
            if v == x {
                return None;
            }
            match values(v) {
                Some(q) => Some(RatFunc::from(q)),
                None => {
                    missing.borrow_mut().get_or_insert(v);
                    None
                }
            }
        })
        .ok_or_else(|| {
            AnalysisError::Point(InputError::DividesByZero {
                what: "the parameter point".into(),
            })
        })?;
    if let Some(v) = missing.into_inner() {
        return Err(AnalysisError::Point(InputError::Missing { name: names(v) }));
    }
    let num = UPoly::from_poly(s.numer(), x);
    let den = UPoly::from_poly(s.denom(), x);
    match (num, den) {
        (Some(n), Some(d)) => Ok((n, d)),
        _ => Err(AnalysisError::Point(InputError::Missing {
            name: "a value for every symbol but the family's parameter".into(),
        })),
    }
}

/// The stability of the family whose linearization `lin` is in the parameter `x`, at the
/// rational values `values` of every other symbol; `excluded` are polynomials that must not
/// vanish on the family (its `nonzero` conditions such as ω ≠ 0), whose roots are removed.
pub fn family_stability(
    lin: &Linearization,
    x: Var,
    values: &dyn Fn(Var) -> Option<Q>,
    excluded: &[Poly],
) -> Result<FamilyStability, AnalysisError> {
    super::error::bounded(|| family_stability_unbounded(lin, x, values, excluded))
}

fn family_stability_unbounded(
    lin: &Linearization,
    x: Var,
    values: &dyn Fn(Var) -> Option<Q>,
    excluded: &[Poly],
) -> Result<FamilyStability, AnalysisError> {
    let names = |v: Var| lin.symbols.get_var(v).name.clone();
    let mu = lin.mu;
    let n = lin.reduced.degree(mu).unwrap_or(0).max(0) as usize;
    let lead = RatFunc::from(lin.reduced.coefficient(mu, n as i32));
    let cn = RatFunc::from(lin.reduced.coefficient(mu, 0));
    let (cn_num, cn_den) = in_x(&cn, x, values, &names)?;
    let hurwitz = if n >= 2 {
        lin.hurwitz[n - 2].clone()
    } else {
        RatFunc::one()
    };
    let (h_num, h_den) = in_x(&hurwitz, x, values, &names)?;
    let mut forbidden = UPoly::new(vec![Q::one()]);
    for p in excluded
        .iter()
        .map(|p| RatFunc::from(p.clone()))
        .chain([lead.clone()])
    {
        let (num, den) = in_x(&p, x, values, &names)?;
        forbidden = mul(&mul(&forbidden, &num), &den);
    }
    forbidden = mul(&mul(&forbidden, &cn_den), &h_den);
    let strip = |p: &UPoly| -> UPoly {
        let mut sf = if p.is_zero() {
            p.clone()
        } else {
            p.square_free_part()
        };
        if !forbidden.is_zero() {
            loop {
                let g = sf.gcd(&forbidden);
                if g.degree().unwrap_or(0) == 0 {
                    break;
                }
                sf = sf.div_rem(&g).0;
            }
        }
        sf
    };
    let mut points: Vec<CriticalPoint> = Vec::new();
    for (kind, p) in [
        (CriticalKind::ZeroEigenvalue, strip(&cn_num)),
        (CriticalKind::PairSumZero, strip(&h_num)),
    ] {
        for r in p.real_roots() {
            points.push(CriticalPoint { kind, value: r });
        }
    }
    for r in forbidden.real_roots() {
        points.push(CriticalPoint {
            kind: CriticalKind::NotOnFamily,
            value: r,
        });
    }
    // Narrow isolating intervals (2⁻⁴⁰), so that the stability intervals end close to the
    // critical values; then separate those of different polynomials (they may meet) and sort.
    for p in points.iter_mut() {
        p.value.refine(&Q::from_i128(1, 1 << 40));
    }
    separate(&mut points);
    points.sort_by(|a, b| a.value.hi.cmp(&b.value.hi));
    let cuts: Vec<(Q, Q)> = points
        .iter()
        .map(|p| (p.value.lo.clone(), p.value.hi.clone()))
        .collect();
    let mut intervals = Vec::new();
    let mut from: Option<Q> = None;
    for k in 0..=cuts.len() {
        let to = cuts.get(k).map(|c| c.0.clone());
        let sample = match (&from, &to) {
            (None, None) => Q::zero(),
            (None, Some(b)) => b - &Q::one(),
            (Some(a), None) => a + &Q::one(),
            (Some(a), Some(b)) => (a + b) * Q::new(1.into(), 2.into()),
        };
        let empty = matches!((&from, &to), (Some(a), Some(b)) if a >= b);
        if !empty {
            let stable = routh_hurwitz_at(lin, x, &sample, values)?;
            intervals.push(StabilityInterval {
                from: from.clone(),
                to: to.clone(),
                sample,
                stable,
            });
        }
        from = cuts.get(k).map(|c| c.1.clone());
    }
    let identically_critical = cn_num.is_zero() || h_num.is_zero();
    Ok(FamilyStability {
        identically_critical,
        parameter: x,
        constant_term: cn_num,
        hurwitz: h_num,
        points,
        intervals,
    })
}

fn mul(a: &UPoly, b: &UPoly) -> UPoly {
    if a.is_zero() || b.is_zero() {
        return UPoly::default();
    }
    let (a, b) = (a.coefficients(), b.coefficients());
    let mut c = vec![Q::zero(); a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            c[i + j] = &c[i + j] + &(x * y);
        }
    }
    UPoly::new(c)
}

/// Refines isolating intervals until no two meet (a value shared by two polynomials keeps
/// meeting: it is one point, and the refinement stops after a bounded number of rounds).
fn separate(points: &mut [CriticalPoint]) {
    for _ in 0..200 {
        let mut changed = false;
        for i in 0..points.len() {
            for j in 0..points.len() {
                if i == j {
                    continue;
                }
                let (a, b) = (&points[i].value, &points[j].value);
                // Closed intervals that meet (touching ends too: an interval between two
                // critical values must not be empty).
                let overlap = a.lo <= b.hi && b.lo <= a.hi;
                if overlap && a.lo != a.hi {
                    let w = (&a.hi - &a.lo) * Q::new(1.into(), 2.into());
                    points[i].value.refine(&w);
                    changed = true;
                }
            }
        }
        if !changed {
            return;
        }
    }
}

/// Routh–Hurwitz at a rational x: all Hurwitz determinants of the reduced polynomial (leading
/// coefficient made positive) are positive.
fn routh_hurwitz_at(
    lin: &Linearization,
    x: Var,
    at: &Q,
    values: &dyn Fn(Var) -> Option<Q>,
) -> Result<bool, AnalysisError> {
    let value = |v: Var| if v == x { Some(at.clone()) } else { values(v) };
    let eval = |e: &RatFunc| -> Result<Q, AnalysisError> {
        if let Some(v) = e.vars().into_iter().find(|&v| value(v).is_none()) {
            return Err(AnalysisError::Point(InputError::Missing {
                name: lin.symbols.get_var(v).name.clone(),
            }));
        }
        e.eval_exact(&|v| value(v).unwrap_or_else(Q::zero))
            .ok_or_else(|| {
                AnalysisError::Point(InputError::DividesByZero {
                    what: "a sample of the family".into(),
                })
            })
    };
    let n = lin.reduced.degree(lin.mu).unwrap_or(0).max(0);
    let lead = eval(&RatFunc::from(lin.reduced.coefficient(lin.mu, n)))?;
    let flip = lead.is_negative();
    // Δ_k for odd k changes sign with the polynomial, for even k it does not: with
    // Δ_k(−p) = (−1)^k Δ_k(p), test (−1)^k Δ_k > 0 when the leading coefficient is negative.
    for (k, d) in lin.hurwitz.iter().enumerate() {
        let v = eval(d)?;
        let v = if flip && k % 2 == 0 { -v } else { v };
        if !v.is_positive() {
            return Ok(false);
        }
    }
    Ok(!lead.is_zero())
}
