//! Eigenvalues of the linearization A δν̇ = B δν at a numeric steady motion — the roots of
//! det(μA − B) = 0 with A nonsingular, i.e. the eigenvalues of A⁻¹B — and the stability label
//! they give.
//!
//! nalgebra's plain `complex_eigenvalues()` runs its QR iteration without a bound and never
//! returns on some matrices (cyclic permutation matrices, about one random 3×3 matrix in
//! 20 000); the Schur decomposition here is `try_schur` with an iteration cap, and a run that
//! does not converge is a typed error.

use nalgebra::{Complex, DMatrix};
use std::fmt;

/// The iteration cap of the Schur decomposition (total QR sweeps).
pub const MAX_ITERATIONS: usize = 10_000;

/// The relative tolerance of the stability label: an eigenvalue with
/// |Re μ| ≤ `AXIS_TOLERANCE` · max |μ_k| counts as on the imaginary axis: relative to the
/// spectrum, so that the verdict does not depend on the unit of time.
pub const AXIS_TOLERANCE: f64 = 1e-9;

/// Why the eigenvalues could not be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum EigenError {
    /// The matrices are not square of one size.
    Shape {
        /// Rows and columns of A.
        a: (usize, usize),
        /// Rows and columns of B.
        b: (usize, usize),
    },
    /// An entry is NaN or infinite.
    NotFinite,
    /// A is singular (|det A| / ∏ᵢ‖Aᵢ‖₂ ≤ [`super::singular::SINGULARITY_TOLERANCE`]): det(μA − B) has
    /// fewer than n roots.
    SingularMass {
        /// |det A| / ∏ᵢ‖Aᵢ‖₂.
        relative: f64,
    },
    /// The QR iteration did not converge within [`MAX_ITERATIONS`].
    NoConvergence {
        /// The cap.
        iterations: usize,
    },
}

impl fmt::Display for EigenError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EigenError::Shape { a, b } => write!(
                f,
                "A is {}×{} and B is {}×{}: not square matrices of one size",
                a.0, a.1, b.0, b.1
            ),
            EigenError::NotFinite => f.write_str("a matrix entry is NaN or infinite"),
            EigenError::SingularMass { relative } => write!(
                f,
                "the mass matrix is singular (|det A| / Hadamard bound = {relative:e}): \
                 det(μA − B) has fewer roots than the dimension"
            ),
            EigenError::NoConvergence { iterations } => write!(
                f,
                "the Schur decomposition did not converge in {iterations} iterations"
            ),
        }
    }
}

impl std::error::Error for EigenError {}

/// The stability a spectrum gives a steady motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stability {
    /// Every eigenvalue has Re μ < 0 (beyond the tolerance): asymptotically stable.
    AsymptoticallyStable,
    /// Some eigenvalue has Re μ > 0: unstable.
    Unstable,
    /// No eigenvalue in the right half-plane, some on the imaginary axis (within the
    /// tolerance): linearization does not decide.
    Critical,
}

impl fmt::Display for Stability {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Stability::AsymptoticallyStable => "asymptotically stable",
            Stability::Unstable => "unstable",
            Stability::Critical => "critical",
        })
    }
}

/// The factors (2⁻ᵏ, 2ᵏ) with 2ᵏ the power of two nearest `size` (k within ±1000, so both are
/// normal f64): multiplying by 2⁻ᵏ brings a quantity of that size to about 1 exactly, and 2ᵏ
/// brings the result back. `size` must be positive and finite.
pub(crate) fn unit_scale(size: f64) -> (f64, f64) {
    let k = size.log2().round().clamp(-1000.0, 1000.0) as i32;
    (2f64.powi(-k), 2f64.powi(k))
}

/// The eigenvalues of a square matrix, by a Schur decomposition with the iteration cap, sorted
/// by decreasing real part, then increasing imaginary part.
pub fn eigenvalues(m: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, EigenError> {
    if !m.is_square() {
        return Err(EigenError::Shape {
            a: m.shape(),
            b: m.shape(),
        });
    }
    if m.iter().any(|x| !x.is_finite()) {
        return Err(EigenError::NotFinite);
    }
    if m.nrows() == 0 {
        return Ok(Vec::new());
    }
    // Scaled by a power of two near 1/max|mᵢⱼ| (exact in f64), and the eigenvalues scaled back:
    // the QR iteration's norms then neither overflow nor underflow, whatever the unit of time.
    let big = m.iter().fold(0.0_f64, |b, x| b.max(x.abs()));
    if big == 0.0 {
        return Ok(vec![Complex::new(0.0, 0.0); m.nrows()]);
    }
    let (down, up) = unit_scale(big);
    let schur =
        (m * down)
            .try_schur(f64::EPSILON, MAX_ITERATIONS)
            .ok_or(EigenError::NoConvergence {
                iterations: MAX_ITERATIONS,
            })?;
    let mut e: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().map(|z| z * up).collect();
    e.sort_by(|a, b| b.re.total_cmp(&a.re).then(a.im.total_cmp(&b.im)));
    Ok(e)
}

/// The roots of det(μA − B) = 0: the eigenvalues of A⁻¹B, for A nonsingular.
pub fn generalized_eigenvalues(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
) -> Result<Vec<Complex<f64>>, EigenError> {
    if !a.is_square() || a.shape() != b.shape() {
        return Err(EigenError::Shape {
            a: a.shape(),
            b: b.shape(),
        });
    }
    if a.iter().chain(b.iter()).any(|x| !x.is_finite()) {
        return Err(EigenError::NotFinite);
    }
    // |det A| over Hadamard's bound, rows scaled to unit norm, as the checked path of the
    // generated code measures singularity: the same for A and ΛA at any representable Λ.
    let n = a.nrows();
    let rows: Vec<f64> = (0..n)
        .flat_map(|i| (0..n).map(move |j| a[(i, j)]))
        .collect();
    let relative = super::singular::hadamard_ratio(&rows, n);
    if relative.is_nan() || relative <= super::singular::SINGULARITY_TOLERANCE {
        return Err(EigenError::SingularMass { relative });
    }
    let m = a
        .clone()
        .lu()
        .solve(b)
        .ok_or(EigenError::SingularMass { relative })?;
    eigenvalues(&m)
}

/// The stability label of a spectrum, with the relative tolerance [`AXIS_TOLERANCE`].
pub fn stability(eigenvalues: &[Complex<f64>]) -> Stability {
    // Relative to the spectrum alone (no floor at 1): μ and Λμ get the same label.
    let scale = eigenvalues.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let tol = AXIS_TOLERANCE * scale;
    if eigenvalues.iter().any(|z| z.re > tol) {
        Stability::Unstable
    } else if eigenvalues.iter().any(|z| z.re >= -tol) {
        Stability::Critical
    } else {
        Stability::AsymptoticallyStable
    }
}

/// Where the stability label changes on [a, b], by bisection on the numeric label to the
/// width `tol`: the interval (lo, hi) with `label(lo) ≠ label(hi)`, or `None` when the labels
/// at the ends agree. For families the algebra does not solve; exact families use
/// `omni::core::analysis::critical`.
pub fn bisect_label(
    label: &dyn Fn(f64) -> Result<Stability, EigenError>,
    a: f64,
    b: f64,
    tol: f64,
) -> Result<Option<(f64, f64)>, EigenError> {
    let (mut lo, mut hi) = (a, b);
    let l_lo = label(lo)?;
    if label(hi)? == l_lo {
        return Ok(None);
    }
    // Bounded: each step halves the interval (at most ~2100 halvings of an f64 interval).
    while (hi - lo).abs() > tol {
        let mid = 0.5 * (lo + hi);
        if mid <= lo.min(hi) || mid >= lo.max(hi) {
            break;
        }
        if label(mid)? == l_lo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Some((lo, hi)))
}
