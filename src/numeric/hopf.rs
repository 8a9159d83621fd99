//! Hopf points and the first Lyapunov coefficient of ẋ = f(x), from the exact derivatives of
//! the symbolic core ([`omni_core::analysis::taylor`]): no finite differences.
//!
//! # Normalization
//!
//! With J = Df(x₀), B and C the second and third derivatives of f at x₀ (B(x, y) =
//! Σ ∂²f/∂x_j∂x_k x_j y_k), Jq = iω₀q, Jᵀp = −iω₀p (ω₀ > 0), ⟨u, v⟩ = ūᵀv, and
//!
//! * **⟨q, q⟩ = 1** and **⟨p, q⟩ = 1**,
//!
//! [`HopfPoint::l1`] is Kuznetsov's first Lyapunov coefficient (Elements of Applied Bifurcation
//! Theory, 3rd ed., eq. (3.20)):
//!
//! l₁ = (1/(2ω₀)) Re[⟨p, C(q, q, q̄)⟩ − 2⟨p, B(q, J⁻¹B(q, q̄))⟩ + ⟨p, B(q̄, (2iω₀I − J)⁻¹B(q, q))⟩].
//!
//! On the centre manifold, x = x₀ + zq + z̄q̄ + …, the normal form is ż = iω₀z + c₁z|z|² + …
//! with Re c₁ = ω₀·l₁; in polar form ṙ = βr + ω₀l₁r³. Conversions:
//!
//! * Re c₁ (the r³ coefficient of ṙ, Guckenheimer–Holmes' `a` in the coordinates
//!   (2 Re z, 2 Im z) times 4) = ω₀·l₁;
//! * other tools report Re c₁ (= ω₀·l₁), or l₁ with a differently normalized q: convert by
//!   the factor ω₀ and by the scaling rule below;
//! * the value scales with the normalization of q: with ⟨q, q⟩ = s instead of 1, l₁ is s times
//!   this value (the sign never changes). The textbook normal form ẋ = βx − ωy + ax(x² + y²),
//!   ẏ = ωx + βy + ay(x² + y²) has l₁ = 2a/ω here, and a/ω with z = x + iy, i.e.
//!   q = (1, −i)/2, ⟨q, q⟩ = 1/2.
//!
//! With ⟨q, q⟩ = 1 the value does not change under orthogonal changes of coordinates; under
//! x = k·x̃ it changes by 1/k².

use super::eigen::{eigenvalues, EigenError, AXIS_TOLERANCE};
use nalgebra::{Complex, DMatrix, DVector};
use omni_core::analysis::taylor::TaylorAt;
use std::fmt;

type C64 = Complex<f64>;

/// Why a state is not a (nondegenerate) Hopf point, or L₁ could not be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum HopfError {
    /// The eigenvalues could not be computed.
    Eigen(EigenError),
    /// No pair ±iω₀ (ω₀ > 0) within the tolerance: the eigenvalues.
    NoImaginaryPair {
        /// The spectrum of J, as (re, im).
        eigenvalues: Vec<(f64, f64)>,
    },
    /// Another eigenvalue is on the imaginary axis too (a codimension-two point, or a
    /// manifold of equilibria): l₁ alone does not decide the bifurcation.
    Degenerate {
        /// The spectrum of J, as (re, im).
        eigenvalues: Vec<(f64, f64)>,
    },
    /// A linear solve of the formula failed (J or 2iω₀I − J singular to working precision).
    Singular,
    /// The state is not an equilibrium: |f(x₀)| relative to the Jacobian's scale.
    NotSteady {
        /// max_i |f_i(x₀)|.
        residual: f64,
    },
}

impl fmt::Display for HopfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let show = |e: &[(f64, f64)]| {
            e.iter()
                .map(|(r, i)| format!("{r:e}{i:+e}i"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        match self {
            HopfError::Eigen(e) => write!(f, "{e}"),
            HopfError::NoImaginaryPair { eigenvalues } => write!(
                f,
                "no pair of eigenvalues ±iω₀ on the imaginary axis: {}",
                show(eigenvalues)
            ),
            HopfError::Degenerate { eigenvalues } => write!(
                f,
                "more than one pair on the imaginary axis (a degenerate point): {}",
                show(eigenvalues)
            ),
            HopfError::Singular => f.write_str("J or 2iω₀I − J is singular to working precision"),
            HopfError::NotSteady { residual } => {
                write!(f, "the state is not steady: |f| = {residual:e}")
            }
        }
    }
}

impl std::error::Error for HopfError {}

impl From<EigenError> for HopfError {
    fn from(e: EigenError) -> Self {
        HopfError::Eigen(e)
    }
}

/// A Hopf point: the state, the frequency, the eigenvectors and L₁ (normalization in the module
/// documentation) — what a simulation near the point needs.
#[derive(Clone, Debug, PartialEq)]
pub struct HopfPoint {
    /// The equilibrium x₀.
    pub state: Vec<f64>,
    /// ω₀ > 0: J has the eigenvalues ±iω₀.
    pub omega0: f64,
    /// q, Jq = iω₀q, ⟨q, q⟩ = 1.
    pub q: Vec<C64>,
    /// p, Jᵀp = −iω₀p, ⟨p, q⟩ = 1.
    pub p: Vec<C64>,
    /// The other eigenvalues of J (off the imaginary axis).
    pub others: Vec<C64>,
    /// Kuznetsov's first Lyapunov coefficient l₁ (⟨q, q⟩ = 1).
    pub l1: f64,
}

impl HopfPoint {
    /// Re c₁ = ω₀·l₁, the coefficient of r³ in ṙ = βr + Re c₁·r³ with r = |z|.
    pub fn re_c1(&self) -> f64 {
        self.omega0 * self.l1
    }

    /// Subcritical (l₁ > 0: an unstable cycle exists on the side where x₀ is stable),
    /// supercritical (l₁ < 0), or `None` when l₁ = 0.
    pub fn subcritical(&self) -> Option<bool> {
        (self.l1 != 0.0).then_some(self.l1 > 0.0)
    }
}

fn pairs(e: &[C64]) -> Vec<(f64, f64)> {
    e.iter().map(|z| (z.re, z.im)).collect()
}

/// A vector v with (J − σI)v ≈ 0: two steps of inverse iteration with the shift perturbed by
/// a relative 1e-10 (so that the LU does not meet an exact zero pivot); each step shrinks the
/// other components by about 1e-10 relative to the spectral gap.
fn null_vector(j: &DMatrix<C64>, sigma: C64, scale: f64) -> Option<DVector<C64>> {
    let n = j.nrows();
    let shift = sigma + C64::new(1e-10 * scale, 1e-10 * scale);
    let m = j - DMatrix::<C64>::identity(n, n) * shift;
    let lu = m.lu();
    // A start with no special structure (all components, incommensurate).
    let mut v = DVector::<C64>::from_fn(n, |i, _| C64::new(1.0 + 0.37 * i as f64, 0.11 * i as f64));
    for _ in 0..2 {
        v = lu.solve(&v)?;
        let norm = v.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        v /= C64::new(norm, 0.0);
    }
    Some(v)
}

/// ⟨u, v⟩ = ūᵀv.
fn dot(u: &DVector<C64>, v: &DVector<C64>) -> C64 {
    u.iter().zip(v.iter()).map(|(a, b)| a.conj() * b).sum()
}

/// B(x, y)_i = Σ_jk b_ijk x_j y_k.
fn bilinear(t: &TaylorAt, x: &DVector<C64>, y: &DVector<C64>) -> DVector<C64> {
    let n = t.n;
    DVector::from_fn(n, |i, _| {
        let mut acc = C64::new(0.0, 0.0);
        for j in 0..n {
            if x[j] == C64::new(0.0, 0.0) {
                continue;
            }
            let mut inner = C64::new(0.0, 0.0);
            for k in 0..n {
                let b = t.second[(i * n + j) * n + k];
                if b != 0.0 {
                    inner += y[k] * b;
                }
            }
            acc += x[j] * inner;
        }
        acc
    })
}

/// C(x, y, z)_i = Σ_jkl c_ijkl x_j y_k z_l.
fn trilinear(t: &TaylorAt, x: &DVector<C64>, y: &DVector<C64>, z: &DVector<C64>) -> DVector<C64> {
    let n = t.n;
    DVector::from_fn(n, |i, _| {
        let mut acc = C64::new(0.0, 0.0);
        for j in 0..n {
            for k in 0..n {
                let xy = x[j] * y[k];
                if xy == C64::new(0.0, 0.0) {
                    continue;
                }
                let mut inner = C64::new(0.0, 0.0);
                for l in 0..n {
                    inner += z[l] * t.third[((i * n + j) * n + k) * n + l];
                }
                acc += xy * inner;
            }
        }
        acc
    })
}

/// The Hopf point and L₁ at an equilibrium x₀ whose Taylor data is `t` (from
/// `BoundTaylor::at`), with `state` = x₀ recorded in the result.
///
/// The pair ±iω₀ is the eigenvalue pair with ω₀ > 0 nearest the imaginary axis; it must be
/// within [`AXIS_TOLERANCE`] (relative to max(1, max|μ|)) of the axis, and every other
/// eigenvalue must be off it.
pub fn first_lyapunov(t: &TaylorAt, state: &[f64]) -> Result<HopfPoint, HopfError> {
    let n = t.n;
    let jr = DMatrix::from_row_slice(n, n, &t.jacobian);
    let scale = jr.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    let residual = t.value.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if residual.is_nan() || residual > 1e-9 * scale {
        return Err(HopfError::NotSteady { residual });
    }
    let spectrum = eigenvalues(&jr)?;
    let big = spectrum.iter().map(|z| z.norm()).fold(1.0, f64::max);
    let tol = AXIS_TOLERANCE * big;
    let pick = spectrum
        .iter()
        .enumerate()
        .filter(|(_, z)| z.im > tol)
        .min_by(|a, b| a.1.re.abs().total_cmp(&b.1.re.abs()));
    let (k, mu) = match pick {
        Some((k, z)) if z.re.abs() <= tol => (k, *z),
        _ => {
            return Err(HopfError::NoImaginaryPair {
                eigenvalues: pairs(&spectrum),
            })
        }
    };
    let omega0 = mu.im;
    // The partner −iω₀ is the conjugate; the rest must be off the axis.
    let partner = spectrum
        .iter()
        .enumerate()
        .filter(|&(i, _)| i != k)
        .min_by(|a, b| {
            (a.1 - mu.conj())
                .norm()
                .total_cmp(&(b.1 - mu.conj()).norm())
        })
        .map(|(i, _)| i);
    let others: Vec<C64> = spectrum
        .iter()
        .enumerate()
        .filter(|&(i, _)| i != k && Some(i) != partner)
        .map(|(_, z)| *z)
        .collect();
    if others.iter().any(|z| z.re.abs() <= tol) {
        return Err(HopfError::Degenerate {
            eigenvalues: pairs(&spectrum),
        });
    }
    let i = C64::new(0.0, 1.0);
    let j = jr.map(|x| C64::new(x, 0.0));
    let q = null_vector(&j, i * omega0, big).ok_or(HopfError::Singular)?;
    let pt = null_vector(&j.transpose(), -i * omega0, big).ok_or(HopfError::Singular)?;
    // ⟨q, q⟩ = 1 already; ⟨p, q⟩ = 1 with p = p̃ / conj⟨p̃, q⟩.
    let s = dot(&pt, &q);
    if s.norm() == 0.0 {
        return Err(HopfError::Singular);
    }
    let p = pt / s.conj();
    let qb = q.map(|z| z.conj());
    // Quadratic fields (the vehicles' ν-equations) have C = 0: skip the n⁴ contraction.
    let c_term = if t.third.iter().all(|&c| c == 0.0) {
        DVector::zeros(n)
    } else {
        trilinear(t, &q, &q, &qb)
    };
    let b_qqb = bilinear(t, &q, &qb);
    let h11 = j.clone().lu().solve(&b_qqb).ok_or(HopfError::Singular)?;
    let b_qq = bilinear(t, &q, &q);
    let m = DMatrix::<C64>::identity(n, n) * (i * (2.0 * omega0)) - &j;
    let h20 = m.lu().solve(&b_qq).ok_or(HopfError::Singular)?;
    let total =
        dot(&p, &c_term) - dot(&p, &bilinear(t, &q, &h11)) * 2.0 + dot(&p, &bilinear(t, &qb, &h20));
    let l1 = total.re / (2.0 * omega0);
    if !l1.is_finite() {
        return Err(HopfError::Singular);
    }
    Ok(HopfPoint {
        state: state.to_vec(),
        omega0,
        q: q.iter().copied().collect(),
        p: p.iter().copied().collect(),
        others,
        l1,
    })
}
