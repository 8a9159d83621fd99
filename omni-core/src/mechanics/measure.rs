//! Invariant measures of the reduced system in the state (s, ν), s the shape coordinates (the
//! coordinates A and F depend on, [`crate::analysis::shape`]):
//!
//! ```text
//! ṡ = V_s(s) ν,   ν̇ = A(s)⁻¹F(s, ν) = N(s, ν)/D(s).
//! ```
//!
//! The ansatz is a density ρ = ∏_j |f_j(s)|^{b_j} · ∏_k |ν_k|^{a_k} with real exponents, the
//! factors f_j drawn from a fixed list of candidates in the shape coordinates:
//!
//! - cos s and sin s of every shape angle s;
//! - the numerator and the denominator of det A(s), and the common denominator D of ν̇;
//! - refined into a coprime base: two candidates with a common factor g (a polynomial gcd) are
//!   replaced by g and their cofactors, until the candidates are pairwise coprime (so that
//!   √det A, det A^{-1/2}, a factor shared by det A and D, … are all products of powers of
//!   the candidates), constants and candidates free of s dropped.
//!
//! The Liouville equation div(ρX) = 0 divided by ρ is linear in the exponents:
//!
//! ```text
//! Σ_j b_j (Σ_i ṡ_i ∂f_j/∂s_i)/f_j + Σ_k a_k ν̇_k/ν_k + div X = 0,
//! div X = Σ_i ∂ṡ_i/∂s_i + Σ_k ∂ν̇_k/∂ν_k,
//! ```
//!
//! an identity in the state (ν and the atoms cos s, sin s in their normal form, whose monomials
//! are linearly independent over the rational functions of the parameters). Over the common
//! denominator its coefficients are a linear system with coefficients in the parameters,
//! solved exactly: a solution is a measure of the ansatz, proved by computing div(ρX)/ρ with
//! its exponents (zero); no solution proves that the ansatz holds none.
//!
//! **Size guard.** The linear system is built from ν̇ = N/D over Cramer's determinant D (det A
//! of the rows cleared of denominators, `Equations::acceleration_common`): the
//! factors' log-derivatives times D divided by the factors, the numerators over ν_k and div X,
//! whose coefficients are then collected over their least common denominator and eliminated
//! with rational-function entries. When det A has products of sines, every such division is
//! rationalized by conjugates, as the canonical ν̇ was, and the cost grows with the size of the
//! canonical ν̇ much faster than linearly: the two-trailer train, whose canonical ν̇ has about
//! 44 000 terms (over det A: 1 873), takes minutes in those divisions and gcds. The search
//! therefore runs only when the canonical ν̇ has at most [`SHAPE_MEASURE_TERMS`] terms
//! ([`acceleration_terms`]: numerators and denominators of all components); past that it ends
//! with [`ShapeMeasureSearch::NotSearched`], which
//! states the size and the bound and claims nothing about a measure.

use super::derive::Equations;
use super::integrals::coefficient_matrix;
use crate::algebra::{div_exact, gcd, Poly, RatFunc, SymbolId, Var};

/// An invariant measure ∏_j |f_j(s)|^{b_j} ∏_k |ν_k|^{a_k} ds dν of the system in (s, ν).
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct ShapeMeasure {
    /// The factors f_j(s) of the ansatz (the coprime base of the candidates).
    pub factors: Vec<Poly>,
    /// Their exponents b_j (a particular solution: free exponents set to zero).
    pub factor_exponents: Vec<RatFunc>,
    /// The exponents a_k of |ν_k|.
    pub exponents: Vec<RatFunc>,
    /// Dimension of the family of solutions (0: the exponents are unique).
    pub free_directions: usize,
    /// div(ρX)/ρ, computed exactly with the exponents: zero.
    pub divergence: RatFunc,
}

/// The size bound of the search: the terms of the canonical ν̇ ([`acceleration_terms`]) up to
/// which [`shape_measure`] searches. The built-ins with shape coordinates have at most a few
/// hundred (`sleigh-train-1`: 168); the two-trailer train has about 44 000 and is not
/// searched. The bound leaves an order of magnitude above the largest built-in while keeping
/// the search to seconds (docs/vehicles.md).
pub const SHAPE_MEASURE_TERMS: usize = 5_000;

/// The outcome of the search for a measure with shape coordinates.
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum ShapeMeasureSearch {
    /// A measure of the ansatz, proved.
    Found(ShapeMeasure),
    /// The ansatz holds no invariant measure: the linear system for the exponents has no
    /// solution. The factors searched are listed.
    Absent {
        /// The factors f_j(s) the ansatz was built on.
        factors: Vec<Poly>,
    },
    /// Not searched: ν̇ is larger than the bound, or was not formed, so nothing is claimed
    /// about a measure.
    NotSearched {
        /// The terms of the canonical ν̇ ([`acceleration_terms`]); `None` when ν̇ was not
        /// formed ([`Equations::acceleration_omitted`]).
        terms: Option<usize>,
        /// The bound the search runs within ([`SHAPE_MEASURE_TERMS`] for [`shape_measure`]).
        bound: usize,
    },
}

/// The symbols (coordinate indices) of the shape coordinates of a model whose system in
/// (s, ν) is closed; `None` when there are none or the system is not closed.
fn shape_symbols(eq: &Equations) -> Option<Vec<SymbolId>> {
    let shape = crate::analysis::shape::closed_shape(eq).ok()?;
    if shape.is_empty() {
        return None;
    }
    Some(shape.iter().map(|&i| eq.spec.coordinates[i]).collect())
}

/// A polynomial up to its rational content and sign, for comparing candidates.
fn primitive(p: &Poly) -> Poly {
    p.primitive_integer().1
}

/// The coprime base of the candidates (see the module documentation), in a deterministic order:
/// pairs are refined by their gcd until every two are coprime; constants and factors free of
/// the shape coordinates are dropped.
fn coprime_base(candidates: Vec<Poly>, on_shape: &dyn Fn(&Poly) -> bool) -> Vec<Poly> {
    let keep = |p: &Poly| !p.is_constant() && on_shape(p);
    let mut base: Vec<Poly> = Vec::new();
    for c in candidates {
        // A monomial content in invertible symbols is a unit: the gcd works on nonnegative
        // exponents, so it is removed first.
        let c = primitive(&c.without_nonzero_monomial_content());
        if keep(&c) && !base.contains(&c) {
            base.push(c);
        }
    }
    'refine: loop {
        for i in 0..base.len() {
            for j in i + 1..base.len() {
                let g = gcd(&base[i], &base[j]);
                if g.is_constant() {
                    continue;
                }
                let (a, b) = (
                    div_exact(&base[i], &g).expect("the gcd divides"),
                    div_exact(&base[j], &g).expect("the gcd divides"),
                );
                let (a, b, g) = (primitive(&a), primitive(&b), primitive(&g));
                base.remove(j);
                base.remove(i);
                for p in [g, a, b] {
                    if keep(&p) && !base.contains(&p) {
                        base.push(p);
                    }
                }
                continue 'refine;
            }
        }
        break;
    }
    base
}

/// Searches an invariant measure ρ(s, ν) = ∏|f_j(s)|^{b_j} ∏|ν_k|^{a_k} of the system in the
/// state (s, ν) (the module documentation states the ansatz). `None` when the model has no
/// shape coordinates (then [`super::integrals::invariant_measure`] is the search), when the
/// system in (s, ν) is not closed, or when the denominator of ν̇ depends on ν. Past
/// [`SHAPE_MEASURE_TERMS`] terms of ν̇ the outcome is [`ShapeMeasureSearch::NotSearched`].
pub fn shape_measure(eq: &Equations) -> Option<ShapeMeasureSearch> {
    shape_measure_within(eq, SHAPE_MEASURE_TERMS)
}

/// The size of ν̇ in its canonical form: the terms of every component's numerator and
/// denominator, summed over the components; `None` when ν̇ was not formed.
pub fn acceleration_terms(eq: &Equations) -> Option<usize> {
    let acceleration = eq.acceleration.as_ref().ok()?;
    Some(
        acceleration
            .iter()
            .map(|a| a.numer().len() + a.denom().len())
            .sum(),
    )
}

/// [`shape_measure`] with the size bound `bound` (terms of the canonical ν̇, see
/// [`acceleration_terms`]) in place of [`SHAPE_MEASURE_TERMS`]: past it, nothing is computed
/// beyond the shape coordinates and the outcome is [`ShapeMeasureSearch::NotSearched`].
pub fn shape_measure_within(eq: &Equations, bound: usize) -> Option<ShapeMeasureSearch> {
    let spec = &eq.spec;
    let shape = shape_symbols(eq)?;
    let shape_rows: Vec<usize> = shape
        .iter()
        .map(|&c| {
            spec.coordinates
                .iter()
                .position(|&x| x == c)
                .expect("a shape coordinate is a coordinate")
        })
        .collect();
    let m = spec.m();
    let terms = acceleration_terms(eq);
    let Some((nums, den)) = eq
        .acceleration_common()
        .filter(|_| terms.is_some_and(|t| t <= bound))
    else {
        return Some(ShapeMeasureSearch::NotSearched { terms, bound });
    };
    if den.contains_where(|v| spec.is_pseudovelocity_var(v)) {
        return None;
    }
    let on_shape = |p: &Poly| p.contains_where(|v| v.symbol().is_some_and(|s| shape.contains(&s)));
    // The candidates: cos s, sin s; det A's numerator and denominator; D.
    let mut candidates = Vec::new();
    for &c in &shape {
        for atom in [Var::cos(c), Var::sin(c)] {
            candidates.push(Poly::var(atom));
        }
    }
    let det = eq.mass_matrix.determinant();
    candidates.push(det.numer().clone());
    candidates.push(det.denom().clone());
    candidates.push(den.clone());
    let factors = coprime_base(candidates, &on_shape);
    let rates: Vec<RatFunc> = shape_rows.iter().map(|&i| spec.velocity_in_nu(i)).collect();
    let d = RatFunc::from(den.clone());
    let cols = liouville_columns(eq, &shape, &rates, &factors, (nums, den));
    let state = |v: Var| !spec.is_parameter_var(v);
    let mat = coefficient_matrix(&cols, &state);
    let unknowns = factors.len() + m;
    let basis = mat.null_space();
    let Some(particular) = basis.iter().find(|v| !v[unknowns].is_zero()) else {
        return Some(ShapeMeasureSearch::Absent { factors });
    };
    let scale = particular[unknowns].recip()?;
    let solution: Vec<RatFunc> = particular[..unknowns].iter().map(|x| x * &scale).collect();
    let mut check = cols[unknowns].clone();
    for (x, col) in solution.iter().zip(&cols) {
        if !x.is_zero() {
            check = &check + &(x * col);
        }
    }
    let check = &check / &d;
    Some(ShapeMeasureSearch::Found(ShapeMeasure {
        factor_exponents: solution[..factors.len()].to_vec(),
        exponents: solution[factors.len()..].to_vec(),
        factors,
        free_directions: basis.len() - 1,
        divergence: check,
    }))
}

/// The columns of the Liouville equation times D (free of ν), one per unknown and the last
/// the inhomogeneous term: the factors' log-derivatives along ṡ (`rates`, the rows of ṡ in ν),
/// the ν̇_k/ν_k terms, and div X.
fn liouville_columns(
    eq: &Equations,
    shape: &[SymbolId],
    rates: &[RatFunc],
    factors: &[Poly],
    (nums, den): (&[Poly], &Poly),
) -> Vec<RatFunc> {
    let spec = &eq.spec;
    let d = RatFunc::from(den.clone());
    let mut cols: Vec<RatFunc> = factors
        .iter()
        .map(|f| {
            let mut acc = RatFunc::zero();
            for (&c, rate) in shape.iter().zip(rates) {
                let df = f.diff_symbol(c);
                if !df.is_zero() {
                    acc = &acc + &(rate * &RatFunc::from(df));
                }
            }
            &(&acc * &d) / &RatFunc::from(f.clone())
        })
        .collect();
    for (k, n) in nums.iter().enumerate() {
        cols.push(&RatFunc::from(n.clone()) / &RatFunc::var(spec.nu(k)));
    }
    let mut divergence = Poly::zero();
    for (k, n) in nums.iter().enumerate() {
        divergence = &divergence + &n.diff_var(spec.nu(k));
    }
    let mut div = RatFunc::from(divergence);
    for (&c, rate) in shape.iter().zip(rates) {
        let dr = rate.diff_symbol(c);
        if !dr.is_zero() {
            div = &div + &(&dr * &d);
        }
    }
    cols.push(div);
    cols
}
