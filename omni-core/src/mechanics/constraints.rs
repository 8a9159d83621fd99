//! The structure of the constraints: the constraint one-forms, their integrable combinations
//! (the paper's χ₁ + χ₃ relation after eq. (1)) and the rank of the Lie closure of the
//! constraint distribution, which counts the genuinely nonholonomic constraints. The rank is
//! certified at a point mod p first (`constraints/pullback.rs`), and brackets are computed
//! symbolically only when the closure is not the whole tangent space (see [`lie_closure`]).

mod pullback;

use super::integrals::{coefficient_matrix, normalize_vector};
use super::spec::ModelSpec;
use crate::algebra::{modp, Matrix, RatFunc, Var};

/// An integrable combination Σ c_j ω_j of the constraint forms.
#[derive(Clone, PartialEq, Eq, Debug, Default)]
pub struct IntegrableCombination {
    /// Coefficients c_j over the constraint forms.
    pub coefficients: Vec<RatFunc>,
    /// The combined one-form, n coefficients of dq_i.
    pub form: Vec<RatFunc>,
    /// A function Φ(q) with dΦ = the form, when the form has constant coefficients.
    pub integral: Option<RatFunc>,
}

/// Integrable combinations and ranks of the constraints.
#[derive(Clone, PartialEq, Eq, Debug, Default)]
pub struct ConstraintStructure {
    /// Coordinates (indices into the spec's coordinates) whose velocities are independent.
    pub independent: Vec<usize>,
    /// The constraint one-forms ω_j = dq_j − Σ W_jk dq_k, one per dependent coordinate.
    pub forms: Vec<Vec<RatFunc>>,
    /// Dependent coordinate of each form.
    pub dependent: Vec<usize>,
    /// Integrable combinations with constant coefficients.
    pub integrable: Vec<IntegrableCombination>,
    /// Rank m of the constraint distribution.
    pub distribution_rank: usize,
    /// Rank of its Lie closure (generic rank).
    pub closure_rank: usize,
    /// What proves the closure rank (every variant is a proof).
    pub closure_proof: ClosureProof,
    /// n − closure rank: constraints that integrate to relations between coordinates.
    pub holonomic: usize,
    /// closure rank − m: constraints that are genuinely nonholonomic.
    pub nonholonomic: usize,
}

/// The Lie bracket [X, Y]_i = Σ_j X_j ∂_j Y_i − Y_j ∂_j X_i of vector fields on Q.
pub fn lie_bracket(spec: &ModelSpec, x: &[RatFunc], y: &[RatFunc]) -> Vec<RatFunc> {
    let n = spec.n();
    (0..n)
        .map(|i| {
            let mut acc = RatFunc::zero();
            for j in 0..n {
                let qj = spec.coordinates[j];
                if !x[j].is_zero() {
                    let d = y[i].diff_symbol(qj);
                    if !d.is_zero() {
                        acc = &acc + &(&x[j] * &d);
                    }
                }
                if !y[j].is_zero() {
                    let d = x[i].diff_symbol(qj);
                    if !d.is_zero() {
                        acc = &acc - &(&y[j] * &d);
                    }
                }
            }
            acc
        })
        .collect()
}

/// How the rank of the Lie closure was established. Each variant is a proof: a sample point
/// only chooses which brackets to look at, it never decides a reported rank on its own, so
/// no reported rank is probabilistic.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default)]
pub enum ClosureProof {
    /// Rank n: n brackets of the fields whose values at a point mod p have a nonzero n × n
    /// minor, so their determinant is a nonzero rational function (see
    /// [`crate::algebra::modp`]: the rank at any point is at most the generic rank).
    FullAtPoint,
    /// Rank r < n: r brackets independent at a point mod p (the lower bound), and an exact
    /// rank r over the rational functions of those r fields together with the fields of the
    /// distribution and every bracket [X_i, f] of a field X_i of the distribution with one of
    /// the r (the upper bound: the span of the r fields is then closed under [X_i, ·], so it
    /// contains every bracket).
    ExactlyClosed,
    /// Every rank computed over the rational functions (no sample point could be taken, or
    /// the exact check found the point unlucky).
    #[default]
    Symbolic,
}

/// The rank of a Lie closure and its proof, as [`lie_closure`] computes them.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct LieClosure {
    /// The generic rank of the closure.
    pub rank: usize,
    /// What proves it.
    pub proof: ClosureProof,
}

/// The generic rank of the Lie closure of the distribution spanned by `fields`.
///
/// 1. A certificate at a point mod p, before any symbolic bracket: the chains ad_X^k Y
///    (Y a field, X an integer combination of the fields, k ≤ n) are evaluated at the point
///    from the Taylor series of the pullback of Y along the flow of X (`pullback.rs`), at a
///    cost polynomial in n. Rank n there proves rank n ([`ClosureProof::FullAtPoint`]): for
///    the sleigh with 17 trailers (n = 20, brackets of length 19) this takes milliseconds,
///    where the symbolic brackets grow by about 2.8 times per length.
/// 2. Otherwise the flag D₁ = span(fields), D_{k+1} = D_k + [D₁, D_k] is grown symbolically
///    one bracket length at a time. By the Jacobi identity the brackets [X_i, f] of a field
///    X_i with a frame field f of the previous length span the next length, so only those are
///    computed, and only those that raise the rank at the point are kept (at a generic point
///    the kept fields are a local frame of D_k, which makes dropping the others exact there).
///    The growth stops as soon as the rank is n (again [`ClosureProof::FullAtPoint`]), or
///    when a whole length raises no rank at the point. The point may be unlucky, so that is
///    checked exactly: the frame with every bracket computed and dropped and the dropped fields
///    must still have rank r over the rational functions, by one fraction-free elimination
///    ([`ClosureProof::ExactlyClosed`]). Should the check fail, the flag is grown again with
///    exact ranks ([`ClosureProof::Symbolic`]), as it is when no point can be taken (poles at
///    every salt tried, an algebraic constant such as √3).
///
/// A closure of rank below n therefore always costs symbolic brackets up to the length where
/// the flag stabilises, which is the price of proving the upper bound.
pub fn lie_closure(spec: &ModelSpec, fields: Vec<Vec<RatFunc>>) -> LieClosure {
    // A point where every field of the distribution has a value (no pole, no algebraic
    // constant); the salts are tried in order, so the result is reproducible.
    let salt = (0..8).find(|&s| modp::residues(&fields, s).is_some());
    if let Some(salt) = salt {
        if pullback::chain_rank(spec, &fields, salt) == Some(spec.n()) {
            return LieClosure {
                rank: spec.n(),
                proof: ClosureProof::FullAtPoint,
            };
        }
        if let Some(closure) = grow(spec, &fields, Some(salt)) {
            return closure;
        }
    }
    grow(spec, &fields, None).expect("exact ranks need no check")
}

/// The flag grown with rank tests at the point of `salt`, or exact ranks for `None`. `None`
/// when the exact check of a point result fails.
fn grow(spec: &ModelSpec, generators: &[Vec<RatFunc>], salt: Option<u64>) -> Option<LieClosure> {
    let n = spec.n();
    let mut frame: Vec<Vec<RatFunc>> = Vec::new();
    // Values of the frame at the point, one row per field.
    let mut rows: Vec<Vec<u64>> = Vec::new();
    // Fields computed but not kept, which the exact check must show to lie in span(frame).
    let mut dropped: Vec<Vec<RatFunc>> = Vec::new();
    let mut keep = |field: Vec<RatFunc>, frame: &mut Vec<Vec<RatFunc>>| {
        if field.iter().all(RatFunc::is_zero) {
            return false;
        }
        let rises = match salt {
            Some(s) => match modp::residues(std::slice::from_ref(&field), s) {
                Some(mut value) => {
                    let mut trial = rows.clone();
                    trial.append(&mut value);
                    let rises = modp::rank(trial.clone()) > rows.len();
                    if rises {
                        rows = trial;
                    }
                    rises
                }
                // A pole at the point: left for the exact check.
                None => false,
            },
            None => {
                let mut trial = frame.clone();
                trial.push(field.clone());
                rank_of(&trial) > frame.len()
            }
        };
        if rises {
            frame.push(field);
        } else {
            dropped.push(field);
        }
        rises
    };
    let mut kept_generators: Vec<bool> = Vec::new();
    for g in generators {
        kept_generators.push(keep(g.clone(), &mut frame));
    }
    // Frame fields of the last bracket length: (index into frame, generator index if any).
    let mut last: Vec<(usize, Option<usize>)> = (0..generators.len())
        .filter(|&j| kept_generators[j])
        .enumerate()
        .map(|(k, j)| (k, Some(j)))
        .collect();
    while frame.len() < n && !last.is_empty() {
        let mut next = Vec::new();
        'length: for &(k, generator) in &last {
            for (i, x) in generators.iter().enumerate() {
                // [X_i, X_i] = 0, and [X_i, X_j] = −[X_j, X_i] is computed once.
                if let Some(j) = generator {
                    if i == j || (kept_generators[i] && i > j) {
                        continue;
                    }
                }
                let br = lie_bracket(spec, x, &frame[k]);
                let index = frame.len();
                if keep(br, &mut frame) {
                    next.push((index, None));
                    if frame.len() == n {
                        break 'length;
                    }
                }
            }
        }
        last = next;
    }
    let rank = frame.len();
    let proof = match salt {
        None => ClosureProof::Symbolic,
        Some(_) if rank == n => ClosureProof::FullAtPoint,
        Some(_) => {
            // One exact rank (fraction-free elimination) of the frame with everything
            // dropped: r means every dropped field lies in the span of the frame.
            let mut all = frame.clone();
            all.extend(dropped);
            if rank_of(&all) > rank {
                return None;
            }
            ClosureProof::ExactlyClosed
        }
    };
    Some(LieClosure { rank, proof })
}

fn rank_of(fields: &[Vec<RatFunc>]) -> usize {
    if fields.is_empty() {
        return 0;
    }
    Matrix::from_rows(fields.to_vec()).rank()
}

/// Analyses the constraint distribution spanned by the columns of V(q).
///
/// [`crate::mechanics::derive`] calls it eagerly rather than on demand: the text, JSON and LaTeX
/// reports all print its result, the derive macro derives at compile time where a result
/// should be final, and with the certificate of [`lie_closure`] it costs milliseconds even at
/// n = 20 when the closure is full. (A closure of rank below n still costs symbolic brackets up
/// to the length where its flag stabilises.)
pub fn analyze(spec: &ModelSpec) -> ConstraintStructure {
    let (n, m) = (spec.n(), spec.m());
    let v = &spec.map;
    // Independent rows: the kinematics rows when they form an invertible block, otherwise
    // the first rows that raise the rank.
    let kin: Vec<usize> = (0..n)
        .filter(|i| !spec.constraint_rows.contains(i))
        .collect();
    let block =
        |rows: &[usize]| Matrix::from_rows(rows.iter().map(|&i| v.row(i).to_vec()).collect());
    let independent = if kin.len() == m && block(&kin).rank() == m {
        kin
    } else {
        let mut chosen: Vec<usize> = Vec::new();
        for i in 0..n {
            let mut trial = chosen.clone();
            trial.push(i);
            if block(&trial).rank() == trial.len() {
                chosen = trial;
            }
            if chosen.len() == m {
                break;
            }
        }
        chosen
    };
    let dependent: Vec<usize> = (0..n).filter(|i| !independent.contains(i)).collect();
    let kinv = block(&independent)
        .inverse()
        .expect("independent rows form an invertible block");
    let w = if dependent.is_empty() {
        Matrix::zeros(0, m)
    } else {
        block(&dependent).mul(&kinv)
    };
    let forms: Vec<Vec<RatFunc>> = dependent
        .iter()
        .enumerate()
        .map(|(j, &dj)| {
            let mut f = vec![RatFunc::zero(); n];
            f[dj] = RatFunc::one();
            for (k, &ik) in independent.iter().enumerate() {
                f[ik] = -&w[(j, k)];
            }
            f
        })
        .collect();

    // d(Σ c_j ω_j) = 0 for constant c: one linear condition per pair (i, l) and q-monomial.
    let r = forms.len();
    let mut conditions: Vec<Vec<RatFunc>> = Vec::new();
    let coord_state = |v: Var| spec.is_coordinate_var(v);
    for i in 0..n {
        for l in i + 1..n {
            let exprs: Vec<RatFunc> = forms
                .iter()
                .map(|f| {
                    &f[l].diff_symbol(spec.coordinates[i]) - &f[i].diff_symbol(spec.coordinates[l])
                })
                .collect();
            if exprs.iter().all(|e| e.is_zero()) {
                continue;
            }
            let mat = coefficient_matrix(&exprs, &coord_state);
            conditions.extend(mat.to_rows());
        }
    }
    let basis: Vec<Vec<RatFunc>> = if conditions.is_empty() {
        (0..r)
            .map(|k| {
                (0..r)
                    .map(|j| {
                        if j == k {
                            RatFunc::one()
                        } else {
                            RatFunc::zero()
                        }
                    })
                    .collect()
            })
            .collect()
    } else {
        Matrix::from_rows(conditions).null_space()
    };
    let integrable = basis
        .into_iter()
        .map(|c| {
            let c = normalize_vector(c);
            let mut form = vec![RatFunc::zero(); n];
            for (cj, f) in c.iter().zip(&forms) {
                for i in 0..n {
                    if !cj.is_zero() && !f[i].is_zero() {
                        form[i] = &form[i] + &(cj * &f[i]);
                    }
                }
            }
            let constant = form
                .iter()
                .all(|e| !e.contains_where(|v| spec.is_coordinate_var(v)));
            let integral = constant.then(|| {
                let mut phi = RatFunc::zero();
                for i in 0..n {
                    phi = &phi + &(&form[i] * &RatFunc::var(spec.q(i)));
                }
                phi
            });
            IntegrableCombination {
                coefficients: c,
                form,
                integral,
            }
        })
        .collect();

    let closure = lie_closure(spec, (0..m).map(|a| v.column(a)).collect());
    let rank = closure.rank;
    ConstraintStructure {
        independent,
        forms,
        dependent,
        integrable,
        distribution_rank: m,
        closure_rank: rank,
        closure_proof: closure.proof,
        holonomic: n - rank,
        nonholonomic: rank - m,
    }
}
