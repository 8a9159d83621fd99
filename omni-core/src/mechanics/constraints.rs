//! The structure of the constraints: the constraint one-forms, their integrable combinations
//! (the paper's χ₁ + χ₃ relation after eq. (1)) and the rank of the Lie closure of the
//! constraint distribution, which counts the genuinely nonholonomic constraints.

use super::integrals::{coefficient_matrix, normalize_vector};
use super::spec::ModelSpec;
use crate::algebra::{Matrix, RatFunc, Var};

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

/// The Lie closure of a distribution: brackets are added while they raise the rank. A rise
/// seen at a sample point is proved (the point rank is a lower bound of the generic rank);
/// when no bracket raises the point rank, one symbolic rank of the set with all its brackets
/// proves that the span is involutive, else the search continues symbolically.
pub fn lie_closure(spec: &ModelSpec, mut fields: Vec<Vec<RatFunc>>) -> (Vec<Vec<RatFunc>>, usize) {
    let n = spec.n();
    let mut rank = rank_of(&fields);
    let mut done: Vec<(usize, usize)> = Vec::new();
    let mut symbolic = false;
    loop {
        let count = fields.len();
        let mut pending: Vec<Vec<RatFunc>> = Vec::new();
        let mut added = false;
        for a in 0..count {
            for b in a + 1..count {
                if rank == n || done.contains(&(a, b)) {
                    continue;
                }
                done.push((a, b));
                let br = lie_bracket(spec, &fields[a], &fields[b]);
                if br.iter().all(|e| e.is_zero()) {
                    continue;
                }
                let mut trial = fields.clone();
                trial.push(br.clone());
                let rises = if symbolic {
                    rank_of(&trial) > rank
                } else {
                    crate::algebra::modp::rank_lower_bound(&trial, 0)
                        .map(|r| r > rank)
                        .unwrap_or(false)
                };
                if rises {
                    fields = trial;
                    rank += 1;
                    added = true;
                } else {
                    pending.push(br);
                }
            }
        }
        if rank == n {
            break;
        }
        if !added {
            if symbolic || pending.is_empty() {
                break;
            }
            let mut all = fields.clone();
            all.extend(pending.iter().cloned());
            if rank_of(&all) == rank {
                break;
            }
            // An unlucky sample point: redo the tests symbolically.
            symbolic = true;
            done.clear();
        }
    }
    (fields, rank)
}

fn rank_of(fields: &[Vec<RatFunc>]) -> usize {
    if fields.is_empty() {
        return 0;
    }
    Matrix::from_rows(fields.to_vec()).rank()
}

/// Analyses the constraint distribution spanned by the columns of V(q).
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

    let (_, rank) = lie_closure(spec, (0..m).map(|a| v.column(a)).collect());
    ConstraintStructure {
        independent,
        forms,
        dependent,
        integrable,
        distribution_rank: m,
        closure_rank: rank,
        holonomic: n - rank,
        nonholonomic: rank - m,
    }
}
