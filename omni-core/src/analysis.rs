//! Analysis of steady motions: linearization at a point given exactly, the characteristic
//! polynomial det(μA − B) by fraction-free elimination, zero roots from manifolds of
//! equilibria factored out, and the Hurwitz determinants of what remains.

use crate::algebra::{Matrix, Poly, Printer, RatFunc, Sign, SymbolId, SymbolKind, Symbols, Var};
use crate::front::{parse_str, Scope};
use crate::mechanics::Equations;
use std::fmt;

pub mod critical;
pub mod input;
pub mod kernel;
pub mod lyapunov;
pub mod shape;
pub mod steady;
pub mod taylor;

pub use input::InputError;
use input::{new_identifiers, pairs};

/// Why an analysis failed.
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum AnalysisError {
    /// The point (or the written unknowns) could not be read.
    Point(InputError),
    /// The right-hand side does not vanish at the point.
    NotSteady {
        /// F at the point, ASCII.
        residual: Vec<String>,
    },
    /// A or F depend on the configuration where a system in ν alone is needed.
    NotReduced,
    /// A and F depend on the shape coordinates, but the row of q̇ = V(q)ν of one of them
    /// depends on a coordinate outside them: the system in (shape, ν) is not closed.
    NotClosed {
        /// The shape coordinates (those A and F depend on).
        shape: Vec<String>,
        /// The shape coordinate whose row depends on another coordinate.
        row: String,
        /// That other coordinate.
        depends_on: String,
    },
    /// A shape coordinate enters A or F as a polynomial, not through its sine and cosine.
    ShapeNotAnAngle {
        /// The coordinate.
        coordinate: String,
    },
    /// A given relation could not be read.
    Given(InputError),
    /// The mass matrix is singular at the point (det A = 0 there): A δν̇ = B δν is not an
    /// ordinary differential equation.
    SingularMass,
    /// The polynomial system is beyond the solver (what was left, ASCII).
    TooHard {
        /// The equations left when the solver stopped.
        equations: Vec<String>,
    },
    /// A sign is needed that the declared signs do not decide.
    SignUnknown {
        /// What the sign decides.
        what: String,
        /// The expression whose sign is needed, ASCII.
        expression: String,
        /// Its symbols that have no declared sign.
        undeclared: Vec<String>,
    },
}

impl fmt::Display for AnalysisError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AnalysisError::Point(m) => write!(f, "cannot read the point: {m}"),
            AnalysisError::NotSteady { residual } => write!(
                f,
                "the point is not a steady motion: F = ({}) there, not 0",
                residual.join(", ")
            ),
            AnalysisError::NotReduced => write!(
                f,
                "the equations depend on the coordinates, and this analysis needs A and F free \
                 of q"
            ),
            AnalysisError::NotClosed {
                shape,
                row,
                depends_on,
            } => write!(
                f,
                "A and F depend on the coordinates {}, which join the state; but the row of \
                 `{row}` in q̇ = V(q)ν depends on `{depends_on}`, on which A and F do not \
                 depend, so the equations in ({}, ν) are not closed",
                shape.join(", "),
                shape.join(", ")
            ),
            AnalysisError::ShapeNotAnAngle { coordinate } => write!(
                f,
                "A or F depend on the coordinate `{coordinate}` as a polynomial; omni takes \
                 into the state coordinates that enter through sin and cos (angles) only"
            ),
            AnalysisError::Given(m) => write!(f, "cannot read the given relations: {m}"),
            AnalysisError::SingularMass => write!(
                f,
                "the mass matrix A is singular at the point: det A = 0 there, so A δν̇ = B δν \
                 has no characteristic polynomial of full degree"
            ),
            AnalysisError::TooHard { equations } => write!(
                f,
                "the steady-motion system is beyond the solver (elimination by linear solving, \
                 factor splitting and one resultant); left: {}",
                equations.join(", ")
            ),
            AnalysisError::SignUnknown {
                what,
                expression,
                undeclared,
            } => {
                write!(
                    f,
                    "{what} needs the sign of {expression}, which the declared signs do not decide"
                )?;
                if !undeclared.is_empty() {
                    write!(
                        f,
                        "; declare a sign for {} (#[param(positive)] or `nonzero`)",
                        undeclared
                            .iter()
                            .map(|u| format!("`{u}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for AnalysisError {}

/// The linearization A δν̇ = B δν at a steady motion and its characteristic polynomial.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Linearization {
    /// The model's symbols, extended with the point's new symbols and μ.
    pub symbols: Symbols,
    /// The steady motion, ν_α as expressions.
    pub point: Vec<RatFunc>,
    /// The shape coordinates at the point (empty when A and F are free of q): the state is
    /// then (shape, ν), and `jacobian` and `charpoly` are those of ṡ = V_s ν, A ν̇ = F
    /// ([`shape`]).
    pub shape: Vec<shape::ShapeValue>,
    /// B = ∂F/∂ν at the point (∂(V_s ν, F)/∂(s, ν) with shape coordinates).
    pub jacobian: Matrix,
    /// The variable μ of the characteristic polynomial.
    pub mu: Var,
    /// det(μA − B) (its numerator; the denominator, free of μ, is dropped).
    pub charpoly: Poly,
    /// How many zero roots μ = 0 it has.
    pub zero_roots: usize,
    /// dim ker B: the zero roots that the tangent directions of a manifold of equilibria through
    /// the point account for (equal to `zero_roots` when every zero root comes from one).
    pub kernel_dimension: usize,
    /// Whether F vanishes on ν₀ + ker B, so that the kernel's zero roots are the tangents of a
    /// family of steady motions ([`kernel::kernel_is_steady`]); `false` makes a semisimple
    /// zero root a critical case too (the viscous sleigh at rest). With shape coordinates in the
    /// state, checked only when no kernel direction moves a shape coordinate (F depends on their
    /// sines and cosines, which a straight line in the angle does not keep polynomial); otherwise
    /// `true`, unchecked.
    pub kernel_steady: bool,
    /// det(μA − B) / (μ^zero_roots · positive_factor): the polynomial whose roots decide
    /// stability.
    pub reduced: Poly,
    /// The content of det(μA − B) in μ (a polynomial in the parameters), divided out when it is
    /// provably positive under the declared signs (1 otherwise).
    pub positive_factor: Poly,
    /// The Hurwitz determinants Δ₁ … Δₙ of the reduced polynomial, leading coefficient made
    /// the first.
    pub hurwitz: Vec<RatFunc>,
    /// The Liénard–Chipart conditions for the roots of the reduced polynomial to lie in the
    /// open left half-plane, each `expr > 0`, with provably positive monomial factors removed,
    /// provably true conditions left out, and conditions implied by the others
    /// ([`implied_by`]) left out.
    pub conditions: Vec<RatFunc>,
    /// Whether a condition is provably violated under the declared signs.
    pub violated: bool,
}

impl Linearization {
    /// The zero roots that the kernel of B does not account for: the algebraic multiplicity
    /// of μ = 0 minus its geometric multiplicity dim ker B. When positive, the zero eigenvalue
    /// has a Jordan block: the linear approximation has solutions growing like a power of t
    /// (secular terms), so the linearization alone decides nothing — a critical case, never
    /// "no condition violated".
    pub fn jordan_zero_roots(&self) -> usize {
        self.zero_roots.saturating_sub(self.kernel_dimension)
    }

    /// Whether the linearization leaves stability undecided by a Jordan block at μ = 0.
    pub fn has_jordan_block(&self) -> bool {
        self.jordan_zero_roots() > 0
    }
}

/// Removes from `p` the monomial factor that divides every term when it is provably positive,
/// and makes the numeric content 1 (keeping the sign): `cΔΛ⁻²v` becomes `v` when c, Δ, Λ > 0.
pub fn without_positive_factors(p: &RatFunc, symbols: &Symbols) -> RatFunc {
    use crate::algebra::sign::provably_positive;
    let num = p.numer();
    // The factors of the common monomial that are positive one by one (Δ, c, Λ⁻² …).
    let mut mono = Vec::new();
    for v in num.vars() {
        let e = num.min_degree(v).unwrap_or(0);
        if e == 0 {
            continue;
        }
        let one = <crate::algebra::Q as num_traits::One>::one();
        let f = RatFunc::from(Poly::term(crate::algebra::Monomial::var(v, e), one));
        if provably_positive(&f, symbols) {
            mono.push((v, e));
        }
    }
    let m = crate::algebra::Monomial::from_factors(mono);
    let mut rest = p.clone();
    if !m.is_one() {
        rest = RatFunc::new(
            num.mul_monomial(&Poly::monomial_inverse(&m)),
            p.denom().clone(),
        );
    }
    if provably_positive(&RatFunc::from(rest.denom().clone()), symbols) {
        rest = RatFunc::from(rest.numer().clone());
    }
    let (c, pp) = rest.numer().primitive_integer();
    let pp = if c.is_negative() { -&pp } else { pp };
    RatFunc::new(pp, rest.denom().clone())
}

/// The Liénard–Chipart conditions of p(μ) = c₀μⁿ + … + cₙ with c₀ > 0: cₙ, cₙ₋₂, … > 0 and
/// Δₙ₋₁, Δₙ₋₃, … > 0 — here all coefficients and those Hurwitz determinants, simplified.
fn lienard_chipart(
    p: &Poly,
    mu: Var,
    hurwitz: &[RatFunc],
    symbols: &Symbols,
) -> (Vec<RatFunc>, bool) {
    use crate::algebra::sign::{provably_nonpositive, provably_positive};
    let n = p.degree(mu).unwrap_or(0).max(0) as usize;
    let lead = RatFunc::from(p.coefficient(mu, n as i32));
    let flip = provably_nonpositive(&lead, symbols);
    let sign = |e: RatFunc| if flip { -e } else { e };
    let mut raw: Vec<RatFunc> = (0..=n)
        .map(|k| sign(RatFunc::from(p.coefficient(mu, k as i32))))
        .collect();
    let mut k = n as i64 - 1;
    while k >= 1 {
        raw.push(sign(hurwitz[k as usize - 1].clone()));
        k -= 2;
    }
    let mut out: Vec<RatFunc> = Vec::new();
    let mut violated = false;
    for e in raw {
        let s = without_positive_factors(&e, symbols);
        if provably_positive(&s, symbols) {
            continue;
        }
        if provably_nonpositive(&s, symbols) {
            violated = true;
        }
        if !out.contains(&s) {
            out.push(s);
        }
    }
    (out, violated)
}

/// Adds a new symbol named `base`, or `base_1`, `base_2`, … when the model already has a
/// symbol of that name (a parameter called mu must not become the variable of a polynomial).
pub fn fresh_symbol(symbols: &mut Symbols, base: &str, sign: Sign) -> SymbolId {
    let mut name = base.to_string();
    let mut k = 0;
    while symbols.id(&name).is_some() {
        k += 1;
        name = format!("{base}_{k}");
    }
    symbols.add(&name, SymbolKind::Other, sign)
}

/// Linearizes the reduced equations at `at`, written `"nu1 = 0, nu2 = v, nu3 = 0"`; names the
/// model does not know (such as `v`) become new real symbols.
pub fn linearize(eq: &Equations, at: &str) -> Result<Linearization, AnalysisError> {
    let spec = &eq.spec;
    let shape_coordinates = shape::closed_shape(eq)?;
    let mut symbols = spec.symbols.clone();
    for id in new_identifiers(at, &symbols).map_err(AnalysisError::Point)? {
        symbols.add(&id, SymbolKind::Other, Sign::Real);
    }
    let mu_index = fresh_symbol(&mut symbols, "mu", Sign::Real);
    let mu = symbols.var(mu_index);
    let mut point: Vec<Option<RatFunc>> = vec![None; spec.m()];
    let mut shape_values: Vec<Option<shape::ShapeValue>> = vec![None; shape_coordinates.len()];
    for (name, value) in pairs(at).map_err(AnalysisError::Point)? {
        let name = name.as_str();
        if let Some(s) = shape_coordinates
            .iter()
            .position(|&i| spec.symbols.get(spec.coordinates[i]).name == name)
        {
            let c = spec.coordinates[shape_coordinates[s]];
            shape_values[s] = Some(
                shape::angle_value(&symbols, c, name, value.trim())
                    .map_err(AnalysisError::Point)?,
            );
            continue;
        }
        let k = spec
            .pseudovelocities
            .iter()
            .position(|&i| spec.symbols.get(i).name == name)
            .ok_or_else(|| {
                AnalysisError::Point(InputError::NotAPseudovelocity { name: name.into() })
            })?;
        let v = parse_str(value.trim(), &Scope::everything(&symbols)).map_err(|e| {
            AnalysisError::Point(InputError::Expression {
                name: name.into(),
                message: e.to_string(),
            })
        })?;
        point[k] = Some(v);
    }
    let point: Vec<RatFunc> = point
        .into_iter()
        .enumerate()
        .map(|(k, p)| {
            p.ok_or_else(|| {
                AnalysisError::Point(InputError::Missing {
                    name: spec.symbols.get(spec.pseudovelocities[k]).name.clone(),
                })
            })
        })
        .collect::<Result<_, _>>()?;
    let shape_values: Vec<shape::ShapeValue> = shape_values
        .into_iter()
        .enumerate()
        .map(|(s, v)| {
            v.ok_or_else(|| {
                AnalysisError::Point(InputError::Missing {
                    name: spec
                        .symbols
                        .get(spec.coordinates[shape_coordinates[s]])
                        .name
                        .clone(),
                })
            })
        })
        .collect::<Result<_, _>>()?;
    shape::linearize_state(eq, symbols, mu, point, shape_values, &|_| None)
}

/// Linearizes the reduced equations at an exact point ν = `point` (expressions over
/// `symbols`, which extends the model's table and holds μ), after substituting `given` for
/// parameters and inputs (a relation such as u₃ = −ρu₁, or a family's input as a function of
/// its parameter). The point must be steady under the substitution. When A and F depend on
/// shape coordinates their values are needed: [`shape::linearize_state`].
pub fn linearize_point(
    eq: &Equations,
    symbols: Symbols,
    mu: Var,
    point: Vec<RatFunc>,
    given: &dyn Fn(Var) -> Option<RatFunc>,
) -> Result<Linearization, AnalysisError> {
    shape::linearize_state(eq, symbols, mu, point, Vec::new(), given)
}

/// Whether `c > 0` follows from `by > 0` and the declared signs: `by` is solved for a symbol it
/// is linear in, with a provably nonzero coefficient, as `by = t` with a new positive symbol t,
/// and `c` at that solution is tested for provable positivity. A sufficient test.
pub fn implied_by(c: &RatFunc, by: &RatFunc, symbols: &Symbols) -> bool {
    use crate::algebra::sign::provably_positive;
    let num = by.numer();
    if !provably_positive(&RatFunc::from(by.denom().clone()), symbols) {
        return false;
    }
    let mut ext = symbols.clone();
    let t = fresh_symbol(&mut ext, "slack", Sign::Positive);
    let t = Poly::var(ext.var(t));
    for v in num.vars() {
        if v.role() == crate::algebra::Role::Sqrt
            || num.degree(v) != Some(1)
            || num.min_degree(v) != Some(0)
        {
            continue;
        }
        let an = num.coefficient(v, 1);
        let a = RatFunc::from(an.clone());
        let a_pos = provably_positive(&a, symbols);
        if !a_pos && !provably_positive(&-&a, symbols) {
            continue;
        }
        // by = a·v + b = t  ⇒  v = (t − b)/a; c(v)·a^d = Σ c_k (t − b)^k a^{d−k} in polynomials
        // (d = deg_v c), whose sign is that of c(v) times sign(a)^d over c's denominator.
        let t_minus_b = &t - &num.coefficient(v, 0);
        let (cn, cd) = (c.numer(), c.denom());
        if cd.contains(v) {
            continue;
        }
        let d = cn.degree(v).unwrap_or(0).max(0);
        if cn.min_degree(v).unwrap_or(0) < 0 {
            continue;
        }
        let mut acc = Poly::zero();
        let mut tb_pow = Poly::one();
        let mut a_pows = vec![Poly::one()];
        for _ in 0..d {
            let next = a_pows.last().expect("nonempty") * &an;
            a_pows.push(next);
        }
        for k in 0..=d {
            let ck = cn.coefficient(v, k);
            if !ck.is_zero() {
                acc = &acc + &(&(&ck * &tb_pow) * &a_pows[(d - k) as usize]);
            }
            if k < d {
                tb_pow = &tb_pow * &t_minus_b;
            }
        }
        let flip = !a_pos && d % 2 == 1;
        let at = RatFunc::new(if flip { -&acc } else { acc }, cd.clone());
        if provably_positive(&at, &ext) {
            return true;
        }
    }
    false
}

/// The conditions with those implied by the others removed ([`implied_by`]); the simplest are
/// kept, so an equivalent pair keeps its shorter member.
pub fn without_implied(conditions: Vec<RatFunc>, symbols: &Symbols) -> Vec<RatFunc> {
    let size = |c: &RatFunc| c.numer().len() + c.denom().len();
    let mut order: Vec<usize> = (0..conditions.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(size(&conditions[i])));
    let mut kept = vec![true; conditions.len()];
    for &i in &order {
        let implied = (0..conditions.len())
            .any(|j| j != i && kept[j] && implied_by(&conditions[i], &conditions[j], symbols));
        if implied {
            kept[i] = false;
        }
    }
    conditions
        .into_iter()
        .zip(kept)
        .filter_map(|(c, k)| k.then_some(c))
        .collect()
}

/// The limit of a rational function as a symbol tends to +∞.
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum Limit {
    /// A finite limit (free of the symbol).
    Finite(RatFunc),
    /// +∞.
    PlusInfinity,
    /// −∞.
    MinusInfinity,
    /// ±∞ with the sign of this expression, which the declared signs do not decide.
    Infinite {
        /// The leading ratio whose sign is the sign of the limit.
        sign_of: RatFunc,
    },
}

/// The degrees in x of r's numerator and denominator and the ratio of their leading
/// coefficients: r ~ lead·x^(dn − dd) as x → ∞.
fn leading_ratio(r: &RatFunc, x: Var) -> (i32, i32, RatFunc) {
    let (n, d) = (r.numer(), r.denom());
    let dn = n.degree(x).unwrap_or(0);
    let dd = d.degree(x).unwrap_or(0);
    let lead = &RatFunc::from(n.coefficient(x, dn)) / &RatFunc::from(d.coefficient(x, dd));
    (dn, dd, lead)
}

/// lim_{x→+∞} r: by the degrees in x of numerator and denominator and the ratio of their
/// leading coefficients (a symbol with negative powers is read as a Laurent polynomial).
pub fn limit_at_infinity(r: &RatFunc, x: Var, symbols: &Symbols) -> Limit {
    use crate::algebra::sign::provably_positive;
    if r.is_zero() {
        return Limit::Finite(RatFunc::zero());
    }
    let (dn, dd, lead) = leading_ratio(r, x);
    if dn < dd {
        Limit::Finite(RatFunc::zero())
    } else if dn == dd {
        Limit::Finite(lead)
    } else if provably_positive(&lead, symbols) {
        Limit::PlusInfinity
    } else if provably_positive(&-&lead, symbols) {
        Limit::MinusInfinity
    } else {
        Limit::Infinite { sign_of: lead }
    }
}

/// The conditions `c > 0` as x → +∞: each holds for all large x exactly when the ratio of the
/// leading coefficients in x is positive, so that ratio replaces it (positive factors removed,
/// provably true ones and those implied by the others left out). A condition free of x stays.
pub fn conditions_at_infinity(conditions: &[RatFunc], x: Var, symbols: &Symbols) -> Vec<RatFunc> {
    use crate::algebra::sign::provably_positive;
    let mut out: Vec<RatFunc> = Vec::new();
    for c in conditions {
        let (_, _, lead) = leading_ratio(c, x);
        let s = without_positive_factors(&lead, symbols);
        if provably_positive(&s, symbols) || out.contains(&s) {
            continue;
        }
        out.push(s);
    }
    without_implied(out, symbols)
}

/// The Hurwitz determinants Δ₁ … Δₙ of p(μ) = c₀μⁿ + c₁μⁿ⁻¹ + … + cₙ: the leading principal
/// minors of H_ij = c_{2j−i} (1-based, c_k = 0 outside 0..=n).
pub fn hurwitz_determinants(p: &Poly, mu: Var) -> Vec<RatFunc> {
    let n = p.degree(mu).unwrap_or(0).max(0) as usize;
    if n == 0 {
        return Vec::new();
    }
    let c = |k: i64| -> RatFunc {
        if k < 0 || k > n as i64 {
            RatFunc::zero()
        } else {
            RatFunc::from(p.coefficient(mu, (n as i64 - k) as i32))
        }
    };
    let h = Matrix::from_fn(n, n, |i, j| c(2 * (j as i64 + 1) - (i as i64 + 1)));
    (1..=n).map(|k| h.leading_minor(k)).collect()
}
