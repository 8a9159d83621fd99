//! Stability and Hopf points along an exact one-parameter family of steady motions (a curve
//! u = g(x) of `omni steady`), at rational values of the other parameters: the critical values
//! of x exactly (`crate::analysis::critical`), and at each root of Δₙ₋₁ the numeric Hopf
//! point with l₁ from the exact derivatives, optionally with l₁ enclosed exactly
//! (`crate::analysis::lyapunov`).

use super::hopf::{first_lyapunov, HopfError, HopfPoint};
use crate::algebra::{RatFunc, Role, Var, Q};
use crate::analysis::critical::{family_stability, CriticalKind, CriticalPoint, FamilyStability};
use crate::analysis::lyapunov::{exact_first_lyapunov, ExactL1, ExactL1Error};
use crate::analysis::steady::SteadyMotions;
use crate::analysis::taylor::{TaylorData, TaylorError};
use crate::analysis::{AnalysisError, Linearization};
use crate::mechanics::Equations;
use num_traits::ToPrimitive;
use std::fmt;

/// Why a family could not be analysed.
#[derive(Clone, Debug, PartialEq)]
pub enum FamilyError {
    /// The family is not a curve u = g(x) in one parameter.
    NotACurve,
    /// The exact analysis failed.
    Analysis(AnalysisError),
    /// The Taylor data could not be bound.
    Taylor(TaylorError),
}

impl fmt::Display for FamilyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FamilyError::NotACurve => {
                f.write_str("the family is not a curve u = g(x) of one free unknown")
            }
            FamilyError::Analysis(e) => write!(f, "{e}"),
            FamilyError::Taylor(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for FamilyError {}

/// A root of Δₙ₋₁ on the family and what is there.
#[derive(Clone, Debug, PartialEq)]
pub struct HopfOnFamily {
    /// The exact critical value.
    pub critical: CriticalPoint,
    /// x as a float (the nearest to the exact value).
    pub parameter: f64,
    /// The model's parameters and inputs there (name, value), as bound.
    pub values: Vec<(String, f64)>,
    /// The Hopf point with l₁, or why the point is not one (a neutral saddle ±a).
    pub hopf: Result<HopfPoint, HopfError>,
    /// l₁ enclosed exactly, when asked for.
    pub exact: Option<Result<ExactL1, ExactL1Error>>,
}

/// Stability along the family and its Hopf points.
#[derive(Clone, Debug, PartialEq)]
pub struct FamilyAnalysis {
    /// The exact stability along x.
    pub stability: FamilyStability,
    /// At each root of Δₙ₋₁.
    pub hopf: Vec<HopfOnFamily>,
}

/// A family prepared for analysis at many parameter points: its exact linearization along
/// the curve (parameter-generic, computed once) and the model's exact Taylor data.
#[derive(Clone, Debug)]
pub struct PreparedFamily<'a> {
    taylor: &'a TaylorData,
    st: &'a SteadyMotions,
    index: usize,
    lin: Linearization,
}

impl<'a> PreparedFamily<'a> {
    /// Prepares `st.families[index]`, which must be a curve u = g(x).
    pub fn new(
        eq: &'a Equations,
        taylor: &'a TaylorData,
        st: &'a SteadyMotions,
        index: usize,
    ) -> Result<Self, FamilyError> {
        let family = &st.families[index];
        if family.curve.is_none() {
            return Err(FamilyError::NotACurve);
        }
        let lin = st.linearize(eq, family).map_err(FamilyError::Analysis)?;
        Ok(PreparedFamily {
            taylor,
            st,
            index,
            lin,
        })
    }

    /// The family at the rational `values`: see [`analyse_family`].
    pub fn analyse(
        &self,
        values: &[(&str, Q)],
        exact: bool,
    ) -> Result<FamilyAnalysis, FamilyError> {
        analyse_prepared(self, values, exact)
    }
}

/// Analyses the family `st.families[index]` at the rational `values` (by name) of the
/// parameters and inputs that the given relations and the curve do not fix. `taylor` is the
/// model's exact Taylor data (prepared once); `exact` also encloses l₁ exactly.
pub fn analyse_family(
    eq: &Equations,
    taylor: &TaylorData,
    st: &SteadyMotions,
    index: usize,
    values: &[(&str, Q)],
    exact: bool,
) -> Result<FamilyAnalysis, FamilyError> {
    PreparedFamily::new(eq, taylor, st, index)?.analyse(values, exact)
}

/// The family as exact functions of its parameter x: the point, and every other symbol.
struct Along<'a> {
    x: Var,
    /// The steady state along the family.
    state: &'a [RatFunc],
    /// A symbol's value (a user value, a given relation, a relation of the family or the
    /// curve's input), `None` for x and the free ones.
    fixed: &'a dyn Fn(Var) -> Option<RatFunc>,
    /// An expression with `fixed` substituted to a fixed point (at most four rounds).
    resolve: &'a dyn Fn(&RatFunc) -> Option<RatFunc>,
}

/// The Hopf point at the root `c` of Δₙ₋₁: x to 2⁻⁸⁰, the parameters there, l₁ from the
/// Taylor data bound at those values, and with `exact` the exact enclosure of l₁.
fn hopf_on_family(
    c: &CriticalPoint,
    along: &Along<'_>,
    taylor: &TaylorData,
    symbols: &crate::algebra::Symbols,
    exact: bool,
) -> Result<HopfOnFamily, FamilyError> {
    let x = along.x;
    let mut r = c.value.clone();
    r.refine(&Q::from_i128(1, 1 << 80));
    let xf = ((&r.lo + &r.hi) * Q::from_i128(1, 2))
        .to_f64()
        .unwrap_or(f64::NAN);
    let at_x = |e: &RatFunc| e.eval_f64(&|v| if v == x { xf } else { f64::NAN });
    let mut bound_values = Vec::new();
    for (v, n) in taylor.parameters.iter().zip(taylor.parameter_names()) {
        if v.role() == Role::Sqrt {
            continue;
        }
        let e = (along.resolve)(&RatFunc::var(*v)).unwrap_or_else(|| RatFunc::var(*v));
        bound_values.push((n.clone(), at_x(&e)));
    }
    let bound = taylor
        .bind(&|n| bound_values.iter().find(|(k, _)| k == n).map(|(_, v)| *v))
        .map_err(FamilyError::Taylor)?;
    let nu: Vec<f64> = along.state.iter().map(at_x).collect();
    let h = first_lyapunov(&bound.at(&nu), &nu);
    let ex = exact.then(|| exact_first_lyapunov(taylor, symbols, x, along.state, along.fixed, &r));
    Ok(HopfOnFamily {
        critical: CriticalPoint {
            kind: c.kind,
            value: r,
        },
        parameter: xf,
        values: bound_values,
        hopf: h,
        exact: ex,
    })
}

fn analyse_prepared(
    prep: &PreparedFamily<'_>,
    values: &[(&str, Q)],
    exact: bool,
) -> Result<FamilyAnalysis, FamilyError> {
    let (st, taylor, lin) = (prep.st, prep.taylor, &prep.lin);
    let family = &st.families[prep.index];
    let curve = family.curve.as_ref().ok_or(FamilyError::NotACurve)?;
    let name = |v: Var| st.symbols.get_var(v).name.clone();
    let user = |v: Var| -> Option<Q> {
        if v.role() == Role::Sqrt {
            return None;
        }
        let n = name(v);
        values.iter().find(|(k, _)| *k == n).map(|(_, q)| q.clone())
    };
    let x = curve.parameter;
    let stability =
        family_stability(lin, x, &user, &family.nonzero).map_err(FamilyError::Analysis)?;
    // Every symbol as an exact function of x: a user value, a given relation, a relation of
    // the family, or the curve's input.
    let fixed = |v: Var| -> Option<RatFunc> {
        if v == x || v.role() == Role::Sqrt {
            return None;
        }
        if let Some(q) = user(v) {
            return Some(RatFunc::from(q));
        }
        st.given
            .iter()
            .chain(family.relations.iter())
            .chain(std::iter::once(&(curve.input, curve.input_value.clone())))
            .find(|(g, _)| g.same_symbol(v))
            .map(|(_, e)| e.clone())
    };
    let resolve = |e: &RatFunc| -> Option<RatFunc> {
        let mut e = e.clone();
        for _ in 0..4 {
            e = e.subs(&fixed)?;
        }
        Some(e)
    };
    let state: Vec<RatFunc> = curve
        .point
        .iter()
        .map(&resolve)
        .collect::<Option<_>>()
        .ok_or(FamilyError::Analysis(AnalysisError::Point(
            crate::analysis::InputError::DividesByZero {
                what: "the family's point".into(),
            },
        )))?;
    let along = Along {
        x,
        state: &state,
        fixed: &fixed,
        resolve: &resolve,
    };
    let hopf = stability
        .points
        .iter()
        .filter(|c| c.kind == CriticalKind::PairSumZero)
        .map(|c| hopf_on_family(c, &along, taylor, &st.symbols, exact))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(FamilyAnalysis { stability, hopf })
}
