//! Steady motions: the exact solution of F(ν) = 0 in families, by elimination with case splits.
//!
//! The unknowns are the pseudovelocities, or new symbols they are written in (`nu3 =
//! Lambda*omega`). Relations among the parameters and inputs may be given (`u3 = -rho*u1`).
//! The solver keeps a list of branches. In each it
//!
//! 1. reduces every equation: numerator, numeric content, factors known to be nonzero (declared
//!    signs, earlier branch conditions) removed, and each repeated factor in an unknown taken
//!    once (u(d₁cos φ + d₂)³ is u(d₁cos φ + d₂): the same zeros);
//! 2. turns an equation free of the unknowns into a condition on the parameters, solved for an
//!    input (or a parameter) when one appears linearly — or drops the branch when the
//!    condition is provably false;
//! 3. splits on a monomial factor of the unknowns (ω·Q = 0: ω = 0 or ω ≠ 0, Q = 0; b²ω³ = 0:
//!    ω = 0, or ω ≠ 0 and b = 0), on a common factor of two equations and, when nothing is
//!    linear, on a common factor of an equation's coefficients (b·(v² + ω²) = 0: b = 0, or
//!    b ≠ 0 and v² + ω² = 0); a relation that is a product of symbols splits the same way;
//! 4. solves an equation that is linear in an unknown, x = −rest/c: directly when c is provably
//!    nonzero, and otherwise with a split: c ≠ 0 (recorded), or c = 0 added, with e = rest on
//!    that branch; a c in the parameters only becomes a relation among them (step 2), so that a
//!    special value of a parameter at which the pivot vanishes keeps its own solutions (and a
//!    relation that cannot be solved for a parameter removes the coefficients it divides);
//! 5. when nothing is linear, adds the resultant of two equations with respect to an unknown
//!    they share (at most three times in a branch), so that what follows can split or solve
//!    it; a resultant free of the unknowns is a condition on the parameters (a nonzero
//!    constant drops the branch).
//!
//! Steady motions are real: a branch with an equation of one strict sign (1 + ω² = 0) is
//! dropped. A branch that ends with several equations in common unknowns that are not a
//! triangular set is reported as beyond the solver rather than returned.
//!
//! What remains in a branch is a family: unknowns solved as rational functions of the free
//! ones, and the equations the free ones satisfy. A family with such equations (or with
//! relations among the parameters not solved for one) is implicit: it is not linearized at a
//! generic point of its free unknowns, where its equations would not hold
//! ([`AnalysisError::ImplicitFamily`]). A family given by one equation that is
//! linear in an input (u₂) is also a curve u₂ = g(ω) of a bifurcation diagram, with its fold
//! points (the vertex of a parabola) and the side its branches open to.

use super::shape::{linearize_state, ShapeValue};
use super::{AnalysisError, Linearization};
use crate::algebra::sign::{provably_nonpositive, provably_positive};
use crate::algebra::{
    div_exact, gcd, Format, Monomial, Poly, Printer, RatFunc, Role, Sign, SymbolId, SymbolKind,
    Symbols, Var,
};
use crate::mechanics::{Equations, ModelSpec};

/// The largest equation (in terms) whose repeated factors are taken out before solving.
const SQUAREFREE_TERMS: usize = 200;

/// The gcd of the coefficients of `p` as a polynomial in `unknowns` (a polynomial in the other
/// symbols), with a positive leading coefficient and integer content 1.
fn content_in(p: &Poly, unknowns: &[Var]) -> Poly {
    fn leaves(p: &Poly, unknowns: &[Var], out: &mut Vec<Poly>) {
        match unknowns.split_first() {
            None => out.push(p.clone()),
            Some((&u, rest)) if p.contains(u) => {
                for (_, c) in p.coefficients_in(u) {
                    leaves(&c, rest, out);
                }
            }
            Some((_, rest)) => leaves(p, rest, out),
        }
    }
    let mut cs = Vec::new();
    leaves(p, unknowns, &mut cs);
    let mut g = Poly::zero();
    for c in cs {
        g = if g.is_zero() { c } else { gcd(&g, &c) };
        if g.is_constant() {
            return Poly::one();
        }
    }
    g.primitive_integer().1
}

/// `p` with each repeated factor in one of `vars` taken once (the zeros are the same): for
/// each v, the primitive part of p in v divided by its gcd with its derivative in v, the
/// content in v kept (b²ω³ in ω is b²ω, so that b = 0 stays a branch). Polynomials of more
/// than [`SQUAREFREE_TERMS`] terms are left as they are.
fn squarefree_in(mut p: Poly, vars: &[Var]) -> Poly {
    if p.len() > SQUAREFREE_TERMS {
        return p;
    }
    for &u in vars {
        if p.degree(u).unwrap_or(0) < 2 {
            continue;
        }
        let content = content_in(&p, &[u]);
        let Some(primitive) = div_exact(&p, &content) else {
            continue;
        };
        let g = gcd(&primitive, &primitive.diff_var(u));
        if !g.contains(u) {
            continue;
        }
        if let Some(q) = div_exact(&primitive, &g) {
            p = (&content * &q).primitive_integer().1;
        }
    }
    p
}

/// How many branch steps the solver takes before it reports the system as beyond it.
const STEP_LIMIT: usize = 400;
/// How many resultants a branch may add.
const ELIMINATIONS: u8 = 3;
/// The largest number of terms an equation may reach before the system is beyond the solver.
const TERM_LIMIT: usize = 2000;
/// The largest product of the numbers of terms of two equations whose resultant is formed.
const RESULTANT_LIMIT: usize = 2500;
/// The most term products the Sylvester determinants of all the resultants of one solution
/// may form (about a second of work): past it a resultant is refused, and a system that needs
/// it is beyond the solver. Two equations of 29 and 22 terms in nine symbols, of degrees 5 and
/// 4 in the unknown, need far more (`sleigh-train-1` without `--given`: a 9 × 9 Sylvester
/// matrix whose determinant has 1232 terms, a minute, and more resultants after it).
const RESULTANT_WORK: u64 = 2_000_000;

/// The steady motions of a model: the families of solutions of F(ν) = 0.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct SteadyMotions {
    /// The model's symbols, extended with the unknowns and μ.
    pub symbols: Symbols,
    /// The shape coordinates (those A and F depend on; [`super::shape`]), each with its value:
    /// fixed by `--unknowns`, or the two unknowns `cos_s`, `sin_s`.
    pub shape: Vec<ShapeUnknown>,
    /// The unknowns, in the order they were introduced.
    pub unknowns: Vec<Var>,
    /// ν_α in the unknowns.
    pub point: Vec<RatFunc>,
    /// The given relations, symbol = expression, substituted before solving.
    pub given: Vec<(Var, RatFunc)>,
    /// The families, in a deterministic order (the order of the branches).
    pub families: Vec<Family>,
    /// The variable μ for linearizations.
    pub mu: Var,
}

/// A shape coordinate of a steady-motion problem and its value in the unknowns.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct ShapeUnknown {
    /// The coordinate.s symbol.
    pub coordinate: SymbolId,
    /// Its cosine and sine: fixed values, or the unknowns `cos_s`, `sin_s`.
    pub value: ShapeValue,
}

/// A family on which a shape angle's cosine (or sine) is left free with the equation X² = 1
/// (the other solved to 0) is two: X = 1 and X = −1 (ψ = 0 and ψ = π, or ±π/2), each a point
/// at which the equations vanish exactly.
fn on_the_axes(fam: Family, shape: &[ShapeUnknown]) -> Vec<Family> {
    let mut out = Vec::new();
    let mut work = vec![fam];
    'next: while let Some(fam) = work.pop() {
        for s in shape {
            for x in [&s.value.cos, &s.value.sin] {
                let Some(&u) = fam.free.iter().find(|&&u| RatFunc::var(u) == *x) else {
                    continue;
                };
                let unit = &(&Poly::var(u) * &Poly::var(u)) - &Poly::one();
                let Some(k) = fam
                    .equations
                    .iter()
                    .position(|e| *e == unit || *e == -&unit)
                else {
                    continue;
                };
                // X = −1 first in the output (popped last): ψ = 0 before ψ = π.
                for sign in [-1, 1] {
                    let value = RatFunc::int(sign);
                    let at = |e: &RatFunc| e.subs(&|v| (v == u).then(|| value.clone()));
                    let mut f = fam.clone();
                    f.equations.remove(k);
                    let (Some(solved), Some(point), Some(equations)) = (
                        f.solved
                            .iter()
                            .map(|(v, e)| at(e).map(|e| (*v, e)))
                            .collect::<Option<Vec<_>>>(),
                        f.point.iter().map(at).collect::<Option<Vec<_>>>(),
                        f.equations
                            .iter()
                            .map(|e| at(&RatFunc::from(e.clone())).map(|r| r.numer().clone()))
                            .collect::<Option<Vec<_>>>(),
                    ) else {
                        continue;
                    };
                    if equations.iter().any(|e| e.is_constant() && !e.is_zero()) {
                        continue;
                    }
                    f.solved = solved;
                    f.solved.push((u, value));
                    f.point = point;
                    f.equations = equations.into_iter().filter(|e| !e.is_zero()).collect();
                    f.free.retain(|&w| w != u);
                    work.push(f);
                }
                continue 'next;
            }
        }
        out.push(fam);
    }
    out
}

/// The shape values on a family; an angle left free by the solution (its cosine and sine both
/// free, on the unit circle and in no other equation) becomes the angle itself, its unknowns
/// replaced by the atoms cos s, sin s and the circle dropped.
fn on_the_circle(fam: &mut Family, shape: &[ShapeUnknown], circles: &[Poly], spec: &ModelSpec) {
    let solved = |x: &RatFunc| -> RatFunc {
        match x.numer().terms() {
            [(m, _)] if x.numer().len() == 1 && m.factors().len() == 1 => {
                let v = m.factors()[0].0;
                fam.solved
                    .iter()
                    .find(|(u, _)| *u == v)
                    .map(|(_, e)| e.clone())
                    .unwrap_or_else(|| x.clone())
            }
            _ => x.clone(),
        }
    };
    let mut values: Vec<ShapeValue> = shape
        .iter()
        .map(|s| ShapeValue {
            coordinate: s.coordinate,
            cos: solved(&s.value.cos),
            sin: solved(&s.value.sin),
        })
        .collect();
    for (s, value) in shape.iter().zip(values.iter_mut()) {
        let (Some(c), Some(sn)) = (
            fam.free
                .iter()
                .copied()
                .find(|&u| RatFunc::var(u) == s.value.cos),
            fam.free
                .iter()
                .copied()
                .find(|&u| RatFunc::var(u) == s.value.sin),
        ) else {
            continue;
        };
        let Some(circle) = circles.iter().find(|p| p.contains(c) && p.contains(sn)) else {
            continue;
        };
        let same = |e: &Poly| {
            let (_, e) = e.primitive_integer();
            let (_, k) = circle.primitive_integer();
            e == k || e == -&k
        };
        let elsewhere = fam
            .equations
            .iter()
            .any(|e| !same(e) && (e.contains(c) || e.contains(sn)));
        if elsewhere {
            continue;
        }
        fam.equations.retain(|e| !same(e));
        let atom = |role| RatFunc::var(Var::real(s.coordinate).with_role(role));
        let back = |e: &RatFunc| {
            e.subs(&|v| {
                if v == c {
                    Some(atom(Role::Cos))
                } else if v == sn {
                    Some(atom(Role::Sin))
                } else {
                    None
                }
            })
            .expect("substituting atoms for symbols cannot divide by zero")
        };
        for (_, e) in fam.solved.iter_mut() {
            *e = back(e);
        }
        for e in fam.point.iter_mut() {
            *e = back(e);
        }
        fam.free.retain(|&u| u != c && u != sn);
        fam.free.push(spec.symbols.var(s.coordinate));
        value.cos = atom(Role::Cos);
        value.sin = atom(Role::Sin);
        fam.equations = fam
            .equations
            .iter()
            .map(|e| back(&RatFunc::from(e.clone())).numer().clone())
            .collect();
    }
    fam.shape = values;
}

/// One family of steady motions.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Family {
    /// Unknowns solved, as rational functions of the free unknowns, parameters and inputs.
    pub solved: Vec<(Var, RatFunc)>,
    /// Unknowns left free (constrained by `equations`).
    pub free: Vec<Var>,
    /// Equations the free unknowns satisfy, each `= 0`.
    pub equations: Vec<Poly>,
    /// Relations the parameters and inputs must satisfy for the family to exist, solved for a
    /// symbol (`u3 = -rho*u1`), beyond the given ones.
    pub relations: Vec<(Var, RatFunc)>,
    /// Relations that could not be solved for a symbol, each `= 0`.
    pub implicit_relations: Vec<Poly>,
    /// What must be nonzero in this family: branch conditions (ω ≠ 0) and generic assumptions
    /// on the parameters.
    pub nonzero: Vec<Poly>,
    /// ν on the family.
    pub point: Vec<RatFunc>,
    /// The shape coordinates on the family (cos s, sin s), parallel to
    /// [`SteadyMotions::shape`]: a free angle is its own atoms cos s, sin s.
    pub shape: Vec<ShapeValue>,
    /// The family as a curve of a bifurcation diagram, when it is one.
    pub curve: Option<Curve>,
}

/// A one-parameter family read as a curve u = g(x) in the plane of an input u and a free
/// unknown x.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Curve {
    /// The input u.
    pub input: Var,
    /// The free unknown x.
    pub parameter: Var,
    /// g(x).
    pub input_value: RatFunc,
    /// The solved unknowns on the curve, in x alone.
    pub solved: Vec<(Var, RatFunc)>,
    /// ν on the curve, in x alone.
    pub point: Vec<RatFunc>,
    /// The numerator of dg/dx: its roots are the fold points.
    pub fold_equation: Poly,
    /// The fold points found exactly (when dg/dx is linear in x: the vertex of a parabola).
    pub folds: Vec<Fold>,
}

/// A fold point of a curve u = g(x).
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Fold {
    /// x at the fold.
    pub parameter: RatFunc,
    /// u = g(x) at the fold.
    pub input: RatFunc,
    /// g''(x) at the fold: its sign is the side the branches open to.
    pub curvature: RatFunc,
    /// The side, or why it is not known.
    pub opens: Result<Opening, AnalysisError>,
}

/// The side a curve u = g(x) opens to at a fold.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Opening {
    /// Both branches go towards larger u (g'' > 0).
    TowardsLarger,
    /// Both branches go towards smaller u (g'' < 0).
    TowardsSmaller,
}

/// One branch of the solution of a polynomial system: the unknowns solved, the equations left
/// (each `= 0`) and the conditions the branch needs.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Branch {
    /// Equations left, in the unknowns not solved.
    pub eqs: Vec<Poly>,
    /// Unknowns solved, in the order they were solved (each expression is in the unknowns left).
    pub solved: Vec<(Var, RatFunc)>,
    /// What must be nonzero on the branch.
    pub nonzero: Vec<Poly>,
    /// Relations among the other symbols that the branch needs, solved for a symbol.
    pub relations: Vec<(Var, RatFunc)>,
    /// Relations among the other symbols that could not be solved for one, each `= 0`.
    pub implicit: Vec<Poly>,
    eliminations: u8,
    /// The resultants already formed or refused in this branch, (equation, equation, unknown):
    /// each is attempted once (one can take a second).
    tried: Vec<(Poly, Poly, Var)>,
}

/// Solves the polynomial system `equations = 0` for `unknowns` over the field of rational
/// functions of the other symbols (parameters, inputs), by the elimination with case splits
/// described in the module documentation. Every branch returned satisfies the system; together
/// they cover every solution at which their generic assumptions hold.
pub fn solve_system(
    symbols: &Symbols,
    unknowns: &[Var],
    equations: Vec<Poly>,
) -> Result<Vec<Branch>, AnalysisError> {
    solve_on_circles(symbols, unknowns, equations, &[])
}

/// [`solve_system`] where some pairs of unknowns (c, s) are the cosine and sine of an angle:
/// `equations` must hold c² + s² − 1 for each pair. While both of a pair are unknown, every
/// other equation is kept in its normal form modulo the circle (s² replaced by 1 − c², so
/// that s enters to the first power at most); the circle itself stays as written. The ideal,
/// and so the set of solutions, is unchanged.
pub fn solve_on_circles(
    symbols: &Symbols,
    unknowns: &[Var],
    equations: Vec<Poly>,
    circles: &[(Var, Var)],
) -> Result<Vec<Branch>, AnalysisError> {
    super::error::bounded(|| solve_unbounded(symbols, unknowns, equations, circles))
}

fn solve_unbounded(
    symbols: &Symbols,
    unknowns: &[Var],
    equations: Vec<Poly>,
    circles: &[(Var, Var)],
) -> Result<Vec<Branch>, AnalysisError> {
    Solver {
        symbols,
        unknowns,
        circles,
        work: std::cell::Cell::new(RESULTANT_WORK),
    }
    .solve(Branch {
        eqs: equations,
        solved: Vec::new(),
        nonzero: Vec::new(),
        relations: Vec::new(),
        implicit: Vec::new(),
        eliminations: 0,
        tried: Vec::new(),
    })
}

use super::InputError;

/// A steady-motion problem, typed: what [`steady_motions`] solves. The command line's form
/// (`--unknowns`, `--given`) is read into one by [`crate::front::point::read_steady`].
#[derive(Clone, PartialEq, Debug)]
pub struct SteadyProblem {
    /// The model's symbols, extended with the unknowns, the cosine and sine unknowns of the
    /// free shape angles, and μ.
    pub symbols: Symbols,
    /// ν_α in the unknowns, one per pseudovelocity.
    pub point: Vec<RatFunc>,
    /// The unknowns, in the order they were introduced.
    pub unknowns: Vec<Var>,
    /// Each shape coordinate ([`super::shape::closed_shape`], in its order) with its value:
    /// fixed, or its two unknowns ([`shape_unknowns`]).
    pub shape: Vec<ShapeUnknown>,
    /// The variable μ for linearizations.
    pub mu: Var,
    /// Relations substituted for parameters and inputs (symbol, expression in the others).
    pub given: Vec<(Var, RatFunc)>,
}

/// The shape coordinates of a steady-motion problem: each fixed one with its value, and each
/// one not fixed (`None` in `fixed`, in the order of `shape_coordinates`) as two unknowns
/// `cos_s`, `sin_s`, added to `symbols` and to `unknowns`, on the unit circle.
pub fn shape_unknowns(
    spec: &ModelSpec,
    shape_coordinates: &[usize],
    fixed: Vec<Option<ShapeValue>>,
    symbols: &mut Symbols,
    unknowns: &mut Vec<Var>,
) -> Vec<ShapeUnknown> {
    let mut shape: Vec<ShapeUnknown> = Vec::new();
    for (&i, fixed) in shape_coordinates.iter().zip(fixed) {
        let c = spec.coordinates[i];
        let value = match fixed {
            Some(v) => v,
            None => {
                let sym = spec.symbols.get(c);
                let mut atom = |f: &str| {
                    let k = symbols.add_with_display(
                        &format!("{f}_{}", sym.name),
                        &format!("{f} {}", sym.unicode),
                        &format!("\\{f} {}", sym.latex),
                        SymbolKind::Other,
                        Sign::Real,
                    );
                    symbols.var(k)
                };
                let (cos, sin) = (atom("cos"), atom("sin"));
                unknowns.push(cos);
                unknowns.push(sin);
                ShapeValue {
                    coordinate: c,
                    cos: RatFunc::var(cos),
                    sin: RatFunc::var(sin),
                }
            }
        };
        shape.push(ShapeUnknown {
            coordinate: c,
            value,
        });
    }
    shape
}

/// The steady motions of the reduced equations A ν̇ = F(ν).
///
/// `unknowns` writes the pseudovelocities in new symbols (`"nu1 = p, nu2 = r, nu3 =
/// Lambda*omega"`; empty: the pseudovelocities themselves); `given` substitutes relations for
/// parameters or inputs (`"u3 = -rho*u1"`; may be empty). The text is read by
/// [`crate::front::point::read_steady`] into the problem [`steady_motions`] solves.
pub fn steady(eq: &Equations, unknowns: &str, given: &str) -> Result<SteadyMotions, AnalysisError> {
    super::error::bounded(|| {
        steady_unbounded(eq, crate::front::point::read_steady(eq, unknowns, given)?)
    })
}

/// The steady motions of a typed problem ([`SteadyProblem`]).
///
/// # Errors
/// As [`steady`]; a problem whose parts do not fit the model (a point of the wrong length,
/// shape coordinates other than the model's, a relation for a symbol that is not a parameter
/// or an input) is refused as a point or as given relations that cannot be read.
pub fn steady_motions(
    eq: &Equations,
    problem: SteadyProblem,
) -> Result<SteadyMotions, AnalysisError> {
    super::error::bounded(|| steady_unbounded(eq, problem))
}

/// Whether `v` may be given a relation in a steady-motion problem: a radical, or a parameter
/// or an input among the model's own symbols (the first `spec.symbols.len()` of the table).
pub fn is_given_parameter(spec: &ModelSpec, v: Var) -> bool {
    let own = spec.symbols.len();
    let is_own = v.symbol().is_some_and(|s| s.index() < own);
    v.role() == Role::Sqrt || (is_own && spec.is_parameter_var(v))
}

/// Refuses a typed problem whose parts do not fit the model; the model's shape coordinates
/// ([`super::shape::closed_shape`]) otherwise.
fn check_problem(eq: &Equations, p: &SteadyProblem) -> Result<Vec<usize>, AnalysisError> {
    let spec = &eq.spec;
    let shape_coordinates = super::shape::closed_shape(eq)?;
    let not_fitting =
        |why: &str| super::linearization::not_fitting("the steady-motion problem", why);
    if p.point.len() != spec.m() {
        return Err(not_fitting("it has not one value per pseudovelocity"));
    }
    let coordinates = shape_coordinates.iter().map(|&i| spec.coordinates[i]);
    if !p.shape.iter().map(|s| s.coordinate).eq(coordinates) {
        return Err(not_fitting(
            "its shape coordinates are not the model's, in the model's order",
        ));
    }
    super::linearization::check_given(&p.symbols, &p.given, &|v| is_given_parameter(spec, v))?;
    // A pseudovelocity in a value is one of the unknowns (left free), never one with a value.
    let is_nu = |v: Var| (0..spec.m()).any(|k| spec.nu(k).same_symbol(v));
    let fixed_nu = p
        .point
        .iter()
        .flat_map(|e| e.vars())
        .find(|&v| is_nu(v) && !p.unknowns.iter().any(|u| u.same_symbol(v)));
    if let Some(v) = fixed_nu {
        return Err(not_fitting(&format!(
            "a value is written in `{}`, which is not an unknown",
            p.symbols.get_var(v).name
        )));
    }
    Ok(shape_coordinates)
}

fn steady_unbounded(
    eq: &Equations,
    problem: SteadyProblem,
) -> Result<SteadyMotions, AnalysisError> {
    let shape_coordinates = check_problem(eq, &problem)?;
    let spec = &eq.spec;
    let m = spec.m();
    let SteadyProblem {
        symbols,
        mut point,
        unknowns: unknown_vars,
        shape,
        mu,
        given: given_subs,
    } = problem;
    let shape_values: Vec<ShapeValue> = shape.iter().map(|s| s.value.clone()).collect();
    let given_fn = |v: Var| super::linearization::given_value(&given_subs, v);
    // The given relations hold in the written pseudovelocities too (nu3 = Lambda*omega).
    for x in point.iter_mut() {
        *x = x.subs(&given_fn).ok_or_else(|| {
            AnalysisError::Given(InputError::DividesByZero {
                what: "a given value".into(),
            })
        })?;
    }
    // F = 0 and, for the shape coordinates, ṡ = V_s ν = 0 (a relative equilibrium).
    let rows: Vec<RatFunc> = eq
        .rhs
        .iter()
        .cloned()
        .chain(shape_coordinates.iter().map(|&i| spec.velocity_in_nu(i)))
        .map(|e| super::shape::at_shape(&e, &shape_values))
        .collect();
    let mut eqs: Vec<Poly> = rows
        .iter()
        .map(|f| {
            f.subs(&|v| {
                (0..m)
                    .find(|&k| spec.nu(k) == v)
                    .map(|k| point[k].clone())
                    .or_else(|| given_fn(v))
            })
            .map(|r| r.numer().clone())
            .ok_or_else(|| {
                AnalysisError::Point(InputError::DividesByZero {
                    what: "F at the point".into(),
                })
            })
        })
        .collect::<Result<_, _>>()?;
    // The shape angles left free: their cosine and sine are unknowns, on the unit circle.
    let circle_pairs: Vec<(Var, Var)> = shape
        .iter()
        .filter_map(|s| {
            let (c, sn) = (s.value.cos.numer(), s.value.sin.numer());
            let single = |p: &Poly| {
                (p.len() == 1)
                    .then(|| unknown_vars.iter().copied().find(|&u| Poly::var(u) == *p))
                    .flatten()
            };
            Some((single(c)?, single(sn)?))
        })
        .collect();
    let circles: Vec<Poly> = circle_pairs
        .iter()
        .map(|&(c, sn)| unit_circle(c, sn))
        .collect();
    eqs.extend(circles.iter().cloned());
    let system = eqs.clone();
    let branches = solve_on_circles(&symbols, &unknown_vars, eqs, &circle_pairs)?;
    let inputs: Vec<Var> = symbols
        .iter()
        .filter(|(_, s)| s.kind == SymbolKind::Input)
        .map(|(i, _)| symbols.var(i))
        .filter(|v| given_fn(*v).is_none())
        .collect();
    let mut families = Vec::new();
    for b in branches {
        let subs_solved = |e: &RatFunc| -> Option<RatFunc> {
            e.subs(&|v| {
                b.solved
                    .iter()
                    .find(|(x, _)| *x == v)
                    .map(|(_, e)| e.clone())
                    .or_else(|| {
                        b.relations
                            .iter()
                            .find(|(x, _)| *x == v)
                            .map(|(_, e)| e.clone())
                    })
            })
        };
        // A branch where the written pseudovelocities are undefined (nu1 = 1/p at p = 0) is
        // no steady motion.
        let Some(fam_point) = point.iter().map(subs_solved).collect::<Option<Vec<_>>>() else {
            continue;
        };
        // A family in explicit form (no equation left in the unknowns) is checked against the
        // system it solves: each equation vanishes at the family's solution, modulo the circles
        // of the angles left free and on its implicit relations. A branch the solver did not
        // resolve is never shown as a steady motion. (A family with equations left would need
        // a test of membership in their ideal; those are not checked here.)
        let vanishes = |e: &Poly| {
            let Some(r) = subs_solved(&RatFunc::from(e.clone())) else {
                return false;
            };
            let n = circle_pairs
                .iter()
                .fold(r.numer().clone(), |n, &(c, sn)| modulo_circle(&n, c, sn));
            let n = n.without_nonzero_monomial_content();
            n.is_zero() || b.implicit.iter().any(|rel| div_exact(&n, rel).is_some())
        };
        let explicit = b
            .eqs
            .iter()
            .all(|e| circles.iter().any(|circle| e == circle || *e == -circle));
        if let Some(e) = system.iter().find(|e| explicit && !vanishes(e)) {
            let p = Printer::new(&symbols);
            return Err(AnalysisError::TooHard {
                equations: std::iter::once(e)
                    .chain(&b.eqs)
                    .map(|e| p.poly(e, Format::Ascii))
                    .collect(),
            });
        }
        let free: Vec<Var> = unknown_vars
            .iter()
            .copied()
            .filter(|v| !b.solved.iter().any(|(x, _)| x == v))
            .collect();
        let fam = Family {
            solved: order_like(&b.solved, &unknown_vars),
            free,
            equations: b
                .eqs
                .iter()
                .map(|e| oriented(e, &unknown_vars, &symbols))
                .collect(),
            relations: b.relations,
            implicit_relations: b.implicit,
            nonzero: b.nonzero,
            point: fam_point,
            shape: Vec::new(),
            curve: None,
        };
        for mut fam in on_the_axes(fam, &shape) {
            on_the_circle(&mut fam, &shape, &circles, spec);
            fam.curve = curve(&fam, &inputs, &unknown_vars, &symbols);
            families.push(fam);
        }
    }
    Ok(SteadyMotions {
        symbols,
        shape,
        unknowns: unknown_vars,
        point,
        given: given_subs,
        families,
        mu,
    })
}

/// Solutions listed in the order of the unknowns.
fn order_like(solved: &[(Var, RatFunc)], order: &[Var]) -> Vec<(Var, RatFunc)> {
    let mut out: Vec<(Var, RatFunc)> = order
        .iter()
        .filter_map(|u| solved.iter().find(|(x, _)| x == u).cloned())
        .collect();
    for s in solved {
        if !out.iter().any(|(x, _)| *x == s.0) {
            out.push(s.clone());
        }
    }
    out
}

/// An equation with its sign chosen so that the coefficient of the highest power of the first
/// unknown it contains is provably positive when one sign makes it so.
fn oriented(e: &Poly, unknowns: &[Var], symbols: &Symbols) -> Poly {
    let Some(&x) = unknowns.iter().find(|&&u| e.contains(u)) else {
        return e.clone();
    };
    let d = e.degree(x).unwrap_or(0);
    let lead = RatFunc::from(e.coefficient(x, d));
    if provably_nonpositive(&lead, symbols) && !lead.is_zero() {
        -e
    } else {
        e.clone()
    }
}

/// c² + s² − 1, the unit circle of a cosine c and a sine s.
fn unit_circle(c: Var, sn: Var) -> Poly {
    &(&Poly::var(c).pow(2) + &Poly::var(sn).pow(2)) - &Poly::one()
}

/// `e` modulo c² + s² − 1: every s^k with k ≥ 2 becomes s^(k mod 2)·(1 − c²)^⌊k/2⌋, so that
/// s enters to the first power at most (a sine is a real unknown, without negative powers;
/// an `e` with one is returned as it is).
fn modulo_circle(e: &Poly, c: Var, sn: Var) -> Poly {
    if e.degree(sn).unwrap_or(0) < 2 || e.min_degree(sn).unwrap_or(0) < 0 {
        return e.clone();
    }
    let one_minus = &Poly::one() - &Poly::var(c).pow(2);
    let mut out = Poly::zero();
    for (k, coefficient) in e.coefficients_in(sn) {
        let odd = Monomial::var(sn, k % 2);
        let half = u32::try_from(k / 2).expect("k ≥ 0");
        out = &out + &(&coefficient * &one_minus.pow(half)).mul_monomial(&odd);
    }
    out
}

struct Solver<'a> {
    symbols: &'a Symbols,
    unknowns: &'a [Var],
    /// Pairs (cos, sin) of unknowns on the unit circle ([`solve_on_circles`]).
    circles: &'a [(Var, Var)],
    /// The term products left for resultants ([`RESULTANT_WORK`]).
    work: std::cell::Cell<u64>,
}

enum Coefficient {
    /// Provably nonzero.
    Sure,
    /// Parameters only, not provably nonzero: assumed nonzero (generic), recorded.
    Generic,
    /// Involves unknowns: split.
    Split,
}

impl Solver<'_> {
    fn has_unknown(&self, p: &Poly) -> bool {
        self.unknowns.iter().any(|&u| p.contains(u))
    }

    /// A symbol known to be nonzero: declared so, or a branch condition.
    fn nonzero_var(v: Var, nonzero: &[Poly]) -> bool {
        v.role() == Role::NonZero || v.role() == Role::Sqrt || nonzero.contains(&Poly::var(v))
    }

    fn provably_nonzero(&self, p: &Poly, nonzero: &[Poly]) -> bool {
        if p.is_zero() {
            return false;
        }
        if p.is_constant() {
            return true;
        }
        let r = RatFunc::from(p.clone());
        if provably_positive(&r, self.symbols) || provably_positive(&-&r, self.symbols) {
            return true;
        }
        if p.len() == 1 {
            // A monomial: nonzero when each factor is (invertible symbols, nonzero unknowns).
            let (m, _) = &p.terms()[0];
            return m
                .factors()
                .iter()
                .all(|&(v, _)| Self::nonzero_var(v, nonzero));
        }
        nonzero.iter().any(|n| n == p || *n == -p)
    }

    /// `e` modulo c² + s² − 1 for each circle of the branch whose cosine and sine are both
    /// still unknown ([`modulo_circle`]). The circle equations themselves are left as they are.
    fn on_circles(&self, e: &Poly, b: &Branch) -> Poly {
        let mut e = e.clone();
        for &(c, sn) in self.circles {
            if b.solved.iter().any(|(x, _)| *x == c || *x == sn) {
                continue;
            }
            let circle = unit_circle(c, sn);
            if e != circle && e != -&circle {
                e = modulo_circle(&e, c, sn);
            }
        }
        e
    }

    /// A relation among the parameters with every factor it shares with a polynomial known
    /// nonzero on the branch divided out: such a factor is nonzero there too, so the relation
    /// holds exactly where the quotient vanishes ((l² − b²)(mal − b·m_t·c) = 0 where
    /// b(mal − b·m_t·c) ≠ 0 is l² − b² = 0).
    fn without_nonzero_factors(mut rel: Poly, nonzero: &[Poly]) -> Poly {
        rel = rel.without_nonzero_monomial_content();
        for n in nonzero {
            let n = n.without_nonzero_monomial_content();
            if n.is_constant() || rel.is_constant() {
                continue;
            }
            loop {
                let g = gcd(&rel, &n);
                if g.is_constant() {
                    break;
                }
                rel = div_exact(&rel, &g).expect("the gcd divides");
            }
        }
        rel.primitive_integer().1
    }

    /// Numerator, numeric content and known-nonzero factors removed; `None` when the equation
    /// vanishes identically.
    fn reduce(&self, e: &Poly, nonzero: &[Poly]) -> Option<Poly> {
        if e.is_zero() {
            return None;
        }
        let mut p = e.without_nonzero_monomial_content();
        // Monomial factors in invertible symbols and in unknowns known nonzero.
        let mut strip = Vec::new();
        for v in p.vars() {
            let k = p.min_degree(v).unwrap_or(0);
            if k > 0 && v.role() != Role::Sqrt && Self::nonzero_var(v, nonzero) {
                strip.push((v, -k));
            }
        }
        if !strip.is_empty() {
            p = p.mul_monomial(&Monomial::from_factors(strip));
        }
        for n in nonzero {
            if n.is_constant() {
                continue;
            }
            while let Some(q) = div_exact(&p, n) {
                p = q;
            }
        }
        let (_, pp) = p.primitive_integer();
        Some(self.squarefree(pp))
    }

    /// `p` with each repeated factor in an unknown taken once ([`squarefree_in`]).
    fn squarefree(&self, p: Poly) -> Poly {
        squarefree_in(p, self.unknowns)
    }

    /// `e` with every coefficient (a polynomial in the parameters, at one monomial of the
    /// unknowns) that a relation `rel = 0` of the branch divides left out: those coefficients
    /// vanish on the branch, and a pivot among them must not be chosen again.
    fn vanish_on(&self, e: &Poly, rel: &Poly) -> Poly {
        fn go(e: &Poly, rel: &Poly, unknowns: &[Var]) -> Poly {
            match unknowns.split_first() {
                None => {
                    if !e.is_zero() && div_exact(e, rel).is_some() {
                        Poly::zero()
                    } else {
                        e.clone()
                    }
                }
                Some((&u, rest)) if e.contains(u) => {
                    let mut out = Poly::zero();
                    for (k, c) in e.coefficients_in(u) {
                        let c = go(&c, rel, rest);
                        out = &out + &c.mul_monomial(&Monomial::var(u, k));
                    }
                    out
                }
                Some((_, rest)) => go(e, rel, rest),
            }
        }
        if rel.is_constant() {
            return e.clone();
        }
        go(e, rel, self.unknowns)
    }

    /// Substitutes x = value everywhere in the branch and records it; `false` when a
    /// denominator vanishes identically, which makes the branch inconsistent.
    #[must_use]
    fn substitute(b: &mut Branch, x: Var, value: &RatFunc) -> bool {
        let sub = |e: &RatFunc| e.subs(&|v| (v == x).then(|| value.clone()));
        let poly = |e: &Poly| sub(&RatFunc::from(e.clone())).map(|r| r.numer().clone());
        let (Some(eqs), Some(implicit)) = (
            b.eqs.iter().map(poly).collect::<Option<Vec<_>>>(),
            b.implicit.iter().map(poly).collect::<Option<Vec<_>>>(),
        ) else {
            return false;
        };
        b.eqs = eqs;
        b.implicit = implicit;
        for s in b.solved.iter_mut().chain(b.relations.iter_mut()) {
            match sub(&s.1) {
                Some(r) => s.1 = r,
                None => return false,
            }
        }
        b.solved.push((x, value.clone()));
        true
    }

    fn too_hard(&self, eqs: &[Poly]) -> AnalysisError {
        let p = Printer::new(self.symbols);
        AnalysisError::TooHard {
            equations: eqs.iter().map(|e| p.poly(e, Format::Ascii)).collect(),
        }
    }

    fn solve(&self, start: Branch) -> Result<Vec<Branch>, AnalysisError> {
        let mut stack = vec![start];
        let mut done = Vec::new();
        let mut steps = 0;
        while let Some(mut b) = stack.pop() {
            steps += 1;
            if steps > STEP_LIMIT {
                return Err(self.too_hard(&b.eqs));
            }
            // 1. Reduce.
            let mut eqs = Vec::new();
            for e in &b.eqs {
                let e = b
                    .implicit
                    .iter()
                    .fold(self.on_circles(e, &b), |e, rel| self.vanish_on(&e, rel));
                if let Some(r) = self.reduce(&e, &b.nonzero) {
                    if r.len() > TERM_LIMIT {
                        return Err(self.too_hard(&b.eqs));
                    }
                    if !eqs.contains(&r) {
                        eqs.push(r);
                    }
                }
            }
            b.eqs = eqs;
            // An equation of one strict sign for all real values has no real zero: the branch
            // holds no (real) steady motion.
            if b.eqs.iter().any(|e| {
                let r = RatFunc::from(e.clone());
                provably_positive(&r, self.symbols) || provably_positive(&-&r, self.symbols)
            }) {
                continue;
            }
            // 2. Conditions on the parameters.
            if let Some(k) = b.eqs.iter().position(|e| !self.has_unknown(e)) {
                let rel = Self::without_nonzero_factors(b.eqs.remove(k), &b.nonzero);
                let own: Vec<Var> = rel
                    .vars()
                    .into_iter()
                    .filter(|v| v.role() != Role::Sqrt)
                    .collect();
                let rel = squarefree_in(rel, &own);
                if self.provably_nonzero(&rel, &b.nonzero) {
                    continue; // inconsistent branch
                }
                // A monomial factor v·g = 0: v = 0, or v ≠ 0 and g = 0.
                if let Some(v) = Self::relation_monomial_factor(&rel, &b.nonzero) {
                    let mut zero = b.clone();
                    zero.eqs.push(Poly::var(v));
                    let mut nonzero = b;
                    nonzero.nonzero.push(Poly::var(v));
                    nonzero.eqs.push(rel);
                    stack.push(nonzero);
                    stack.push(zero);
                    continue;
                }
                // Two relations in one and the same parameter hold where their gcd vanishes.
                let rel = match Self::univariate_in(&rel).and_then(|v| {
                    let k = b
                        .implicit
                        .iter()
                        .position(|i| Self::univariate_in(i) == Some(v))?;
                    Some(b.implicit.remove(k))
                }) {
                    Some(other) => {
                        let g = gcd(&rel, &other);
                        if g.is_constant() {
                            continue; // no common root: inconsistent branch
                        }
                        g.primitive_integer().1
                    }
                    None => rel,
                };
                match self.solve_relation(&rel, &b.nonzero) {
                    Some((v, value)) => {
                        if !Self::substitute(&mut b, v, &value) {
                            continue;
                        }
                        let (v, value) = b.solved.pop().expect("just pushed");
                        b.relations.push((v, value));
                    }
                    None => b.implicit.push(rel),
                }
                stack.push(b);
                continue;
            }
            if b.eqs.is_empty() {
                done.push(b);
                continue;
            }
            // 3a. A monomial factor in an unknown: x = 0, or x ≠ 0.
            if let Some((k, x)) = self.monomial_factor(&b) {
                let mut zero = b.clone();
                zero.eqs[k] = Poly::var(x);
                let mut nonzero = b;
                nonzero.nonzero.push(Poly::var(x));
                // The ω ≠ 0 branch first in the output (it is popped last).
                stack.push(nonzero);
                stack.push(zero);
                continue;
            }
            // 4. Linear in an unknown.
            if let Some((k, x, c, kind)) = self.linear_pick(&b) {
                let e = b.eqs.remove(k);
                let rest = e.coefficient(x, 0);
                let value = &RatFunc::from(-&rest) / &RatFunc::from(c.clone());
                match kind {
                    Coefficient::Sure => {
                        if Self::substitute(&mut b, x, &value) {
                            stack.push(b);
                        }
                    }
                    Coefficient::Generic | Coefficient::Split => {
                        // c = 0 (then e = rest; for a c in the parameters only, a relation
                        // among them, so that no special value of a parameter loses its
                        // solutions) or c ≠ 0 and x = −rest/c.
                        let mut vanishing = b.clone();
                        vanishing.eqs.push(rest);
                        vanishing.eqs.push(c.clone());
                        let mut generic = b;
                        generic.nonzero.push(c);
                        stack.push(vanishing);
                        if Self::substitute(&mut generic, x, &value) {
                            stack.push(generic);
                        }
                    }
                }
                continue;
            }
            // 3b. A common factor of two equations.
            if let Some((i, j, g)) = self.common_factor(&b) {
                let mut on_g = b.clone();
                on_g.eqs[i] = g.clone();
                on_g.eqs.remove(j);
                let mut off_g = b;
                off_g.eqs[i] = div_exact(&off_g.eqs[i], &g).expect("g divides");
                off_g.eqs[j] = div_exact(&off_g.eqs[j], &g).expect("g divides");
                off_g.nonzero.push(g);
                stack.push(off_g);
                stack.push(on_g);
                continue;
            }
            // 3c. A common factor of an equation's coefficients: g = 0, or g ≠ 0.
            if let Some((k, g)) = self.content_factor(&b) {
                let mut zero = b.clone();
                zero.eqs[k] = g.clone();
                let mut nonzero = b;
                nonzero.eqs[k] = div_exact(&nonzero.eqs[k], &g).expect("the content divides");
                nonzero.nonzero.push(g);
                stack.push(nonzero);
                stack.push(zero);
                continue;
            }
            // 5. One elimination by a resultant.
            if b.eqs.len() >= 2 && b.eliminations < ELIMINATIONS {
                if let Some(r) = self.eliminate(&mut b) {
                    // The resultant joins the equations; it replaces none of them, since its
                    // zeros include x where the two share a root in y only over ℂ, or where
                    // both leading coefficients vanish.
                    b.eqs.push(r);
                    b.eliminations += 1;
                    stack.push(b);
                    continue;
                }
            }
            if b.eqs.len() >= 2 && self.shares_unknowns(&b) {
                // Two or more equations in common unknowns after an elimination: a triangular
                // set only if each introduces an unknown of its own.
                if !self.triangular(&b) {
                    return Err(self.too_hard(&b.eqs));
                }
            }
            done.push(b);
        }
        Ok(done)
    }

    fn shares_unknowns(&self, b: &Branch) -> bool {
        for (i, e) in b.eqs.iter().enumerate() {
            for f in &b.eqs[i + 1..] {
                if self
                    .unknowns
                    .iter()
                    .any(|&u| e.contains(u) && f.contains(u))
                {
                    return true;
                }
            }
        }
        false
    }

    fn triangular(&self, b: &Branch) -> bool {
        let mut eqs: Vec<&Poly> = b.eqs.iter().collect();
        eqs.sort_by_key(|e| self.unknowns.iter().filter(|&&u| e.contains(u)).count());
        let mut used: Vec<Var> = Vec::new();
        for e in eqs {
            let new: Vec<Var> = self
                .unknowns
                .iter()
                .copied()
                .filter(|&u| e.contains(u) && !used.contains(&u))
                .collect();
            if new.is_empty() {
                return false;
            }
            used.extend(new);
        }
        true
    }

    /// The one symbol a relation contains, if it contains exactly one.
    fn univariate_in(rel: &Poly) -> Option<Var> {
        let vars = rel.vars();
        if vars.len() == 1 {
            vars.into_iter().next()
        } else {
            None
        }
    }

    /// A symbol (not known nonzero) that divides a relation of two or more terms.
    fn relation_monomial_factor(rel: &Poly, nonzero: &[Poly]) -> Option<Var> {
        // A single symbol (u = 0) is solved; a product of symbols (d₂u = 0) splits.
        let product = rel.len() == 1 && rel.terms()[0].0.factors().len() > 1;
        if rel.len() < 2 && !product {
            return None;
        }
        rel.vars().into_iter().find(|&v| {
            v.role() != Role::Sqrt
                && !Self::nonzero_var(v, nonzero)
                && rel.min_degree(v).unwrap_or(0) > 0
        })
    }

    /// A relation among parameters solved for an input (preferred) or a parameter that appears
    /// linearly with a provably nonzero coefficient.
    fn solve_relation(&self, rel: &Poly, nonzero: &[Poly]) -> Option<(Var, RatFunc)> {
        let mut best: Option<(bool, usize, Var, RatFunc)> = None;
        for v in rel.vars() {
            if v.role() == Role::Sqrt || v.role() == Role::Cos || v.role() == Role::Sin {
                continue;
            }
            if rel.degree(v) != Some(1)
                || rel.min_degree(v) != Some(0) && rel.min_degree(v) != Some(1)
            {
                continue;
            }
            if rel.terms().iter().any(|(m, _)| m.exponent(v) < 0) {
                continue;
            }
            let c = rel.coefficient(v, 1);
            if !self.provably_nonzero(&c, nonzero) {
                continue;
            }
            let value = &RatFunc::from(-&rel.coefficient(v, 0)) / &RatFunc::from(c.clone());
            let input = self.symbols.get_var(v).kind == SymbolKind::Input;
            let key = (!input, c.len());
            if best.as_ref().map(|b| key < (b.0, b.1)).unwrap_or(true) {
                best = Some((key.0, key.1, v, value));
            }
        }
        best.map(|(_, _, v, e)| (v, e))
    }

    /// An equation with a factor u (an unknown not known nonzero) besides itself: a sum with
    /// a monomial factor (ω·Q), or a product of unknowns and parameters (b²ω³, bω).
    fn monomial_factor(&self, b: &Branch) -> Option<(usize, Var)> {
        for (k, e) in b.eqs.iter().enumerate() {
            // A product linear in an unknown (u = 0 itself, r·ω) is step 4's to solve.
            if e.len() < 2 && self.unknowns.iter().any(|&u| e.degree(u) == Some(1)) {
                continue;
            }
            for &u in self.unknowns {
                if e.min_degree(u).unwrap_or(0) > 0 && !b.nonzero.contains(&Poly::var(u)) {
                    return Some((k, u));
                }
            }
        }
        None
    }

    /// An equation whose coefficients in the unknowns have a common factor g in the
    /// parameters that is not known nonzero (b·(v² + ω²)): g = 0, or g ≠ 0 and the quotient.
    fn content_factor(&self, b: &Branch) -> Option<(usize, Poly)> {
        b.eqs.iter().enumerate().find_map(|(k, e)| {
            if !self.has_unknown(e) {
                return None;
            }
            let g = content_in(e, self.unknowns);
            (!g.is_constant() && !self.provably_nonzero(&g, &b.nonzero)).then_some((k, g))
        })
    }

    fn linear_pick(&self, b: &Branch) -> Option<(usize, Var, Poly, Coefficient)> {
        // (rank of the coefficient, its size, the equation's size), equation, unknown, c.
        type Pick = ((u8, usize, usize), usize, Var, Poly);
        let mut best: Option<Pick> = None;
        for (k, e) in b.eqs.iter().enumerate() {
            for &u in self.unknowns {
                if e.degree(u) != Some(1) {
                    continue;
                }
                let c = e.coefficient(u, 1);
                let rank = if self.provably_nonzero(&c, &b.nonzero) {
                    0
                } else if !self.has_unknown(&c) {
                    1
                } else {
                    2
                };
                let key = (rank, c.len(), e.len());
                if best.as_ref().map(|b| key < b.0).unwrap_or(true) {
                    best = Some((key, k, u, c));
                }
            }
        }
        best.map(|((rank, _, _), k, u, c)| {
            let kind = match rank {
                0 => Coefficient::Sure,
                1 => Coefficient::Generic,
                _ => Coefficient::Split,
            };
            (k, u, c, kind)
        })
    }

    fn common_factor(&self, b: &Branch) -> Option<(usize, usize, Poly)> {
        for i in 0..b.eqs.len() {
            for j in i + 1..b.eqs.len() {
                let g = gcd(&b.eqs[i], &b.eqs[j]);
                if !g.is_constant() && self.has_unknown(&g) {
                    let (_, g) = g.primitive_integer();
                    return Some((i, j, g));
                }
            }
        }
        None
    }

    /// A resultant of two equations with respect to an unknown they share that is not already
    /// an equation of the branch.
    fn eliminate(&self, b: &mut Branch) -> Option<Poly> {
        for i in 0..b.eqs.len() {
            for j in i + 1..b.eqs.len() {
                for &u in self.unknowns {
                    if !(b.eqs[i].contains(u) && b.eqs[j].contains(u)) {
                        continue;
                    }
                    // The Sylvester determinant of two large equations can take hours: such a
                    // system is reported as beyond the solver instead.
                    if b.eqs[i].len().saturating_mul(b.eqs[j].len()) > RESULTANT_LIMIT {
                        continue;
                    }
                    let key = (b.eqs[i].clone(), b.eqs[j].clone(), u);
                    if b.tried.contains(&key) {
                        continue;
                    }
                    b.tried.push(key);
                    let mut work = self.work.get();
                    let r = crate::algebra::univariate::resultant_within(
                        &b.eqs[i], &b.eqs[j], u, &mut work,
                    );
                    self.work.set(work);
                    let Some(r) = r else {
                        continue;
                    };
                    if r.is_zero() {
                        continue;
                    }
                    let r = self.reduce(r.numer(), &b.nonzero)?;
                    if !b.eqs.contains(&r) {
                        return Some(r);
                    }
                }
            }
        }
        None
    }
}

/// The family as a curve u = g(x), when it is one equation in one free unknown x that is linear
/// in an input u with a coefficient free of x.
fn curve(fam: &Family, inputs: &[Var], unknowns: &[Var], symbols: &Symbols) -> Option<Curve> {
    if fam.equations.len() != 1 || fam.free.len() != 1 {
        return None;
    }
    let e = &fam.equations[0];
    let x = fam.free[0];
    if !e.contains(x) {
        return None;
    }
    let u = inputs.iter().copied().find(|&u| {
        e.degree(u) == Some(1)
            && e.min_degree(u) == Some(0)
            && !unknowns.iter().any(|&w| e.coefficient(u, 1).contains(w))
    })?;
    let g = &RatFunc::from(-&e.coefficient(u, 0)) / &RatFunc::from(e.coefficient(u, 1));
    let on = |r: &RatFunc| -> Option<RatFunc> { r.subs(&|v| (v == u).then(|| g.clone())) };
    let solved: Vec<(Var, RatFunc)> = fam
        .solved
        .iter()
        .map(|(v, r)| on(r).map(|x| (*v, x)))
        .collect::<Option<_>>()?;
    let point: Vec<RatFunc> = fam.point.iter().map(on).collect::<Option<_>>()?;
    let dg = g.diff_var(x);
    let fold_equation = {
        let (_, p) = dg.numer().primitive_integer();
        p
    };
    let mut folds = Vec::new();
    if fold_equation.degree(x) == Some(1) {
        let x0 = &RatFunc::from(-&fold_equation.coefficient(x, 0))
            / &RatFunc::from(fold_equation.coefficient(x, 1));
        let at = |r: &RatFunc| -> Option<RatFunc> { r.subs(&|v| (v == x).then(|| x0.clone())) };
        if let (Some(u0), Some(k)) = (at(&g), at(&g.diff_var(x).diff_var(x))) {
            let opens = if provably_positive(&k, symbols) {
                Ok(Opening::TowardsLarger)
            } else if provably_positive(&-&k, symbols) {
                Ok(Opening::TowardsSmaller)
            } else {
                Err(sign_unknown(
                    &format!(
                        "the side the curve {} = g({}) opens to",
                        symbols.get_var(u).name,
                        symbols.get_var(x).name
                    ),
                    &k,
                    symbols,
                ))
            };
            folds.push(Fold {
                parameter: x0,
                input: u0,
                curvature: k,
                opens,
            });
        }
    }
    Some(Curve {
        input: u,
        parameter: x,
        input_value: g,
        solved,
        point,
        fold_equation,
        folds,
    })
}

/// The error for a sign that the declared signs do not decide: names the symbols whose sign
/// is not declared.
pub fn sign_unknown(what: &str, e: &RatFunc, symbols: &Symbols) -> AnalysisError {
    let p = Printer::new(symbols);
    // Symbols of undeclared sign that appear to an odd power somewhere: their sign matters.
    let odd = |v: Var| {
        [e.numer(), e.denom()]
            .iter()
            .any(|p| p.terms().iter().any(|(m, _)| m.exponent(v) % 2 != 0))
    };
    let undeclared: Vec<String> = e
        .vars()
        .into_iter()
        .filter(|&v| v.role() != Role::Sqrt && symbols.get_var(v).sign == Sign::Real && odd(v))
        .map(|v| symbols.get_var(v).name.clone())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    AnalysisError::SignUnknown {
        what: what.to_string(),
        expression: p.print(e, Format::Ascii),
        undeclared,
    }
}

impl SteadyMotions {
    /// Linearizes at a family: on its curve when it has one (the input replaced by g(x)),
    /// otherwise at its point with its relations substituted.
    pub fn linearize(
        &self,
        eq: &Equations,
        family: &Family,
    ) -> Result<Linearization, AnalysisError> {
        let (point, extra): (Vec<RatFunc>, Option<(Var, RatFunc)>) = match &family.curve {
            Some(c) => (c.point.clone(), Some((c.input, c.input_value.clone()))),
            None => {
                if !family.equations.is_empty() || !family.implicit_relations.is_empty() {
                    let p = Printer::new(&self.symbols);
                    let equations = family.equations.iter().chain(&family.implicit_relations);
                    return Err(AnalysisError::ImplicitFamily {
                        equations: equations.map(|e| p.poly(e, Format::Ascii)).collect(),
                    });
                }
                (family.point.clone(), None)
            }
        };
        let given = |v: Var| -> Option<RatFunc> {
            if v.role() == Role::Sqrt {
                return None;
            }
            self.given
                .iter()
                .chain(family.relations.iter())
                .find(|(g, _)| g.same_symbol(v))
                .map(|(_, e)| e.clone())
                .or_else(|| {
                    extra
                        .as_ref()
                        .filter(|(u, _)| u.same_symbol(v))
                        .map(|(_, e)| e.clone())
                })
        };
        linearize_state(
            eq,
            self.symbols.clone(),
            self.mu,
            point,
            family.shape.clone(),
            &given,
        )
    }
}
