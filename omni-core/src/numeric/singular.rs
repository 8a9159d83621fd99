//! The singularity test of a mass matrix in f64, shared by the generated code's checked path,
//! `omni simulate` and the numeric eigenvalues: Hadamard's ratio |det A| / ∏ᵢ ‖Aᵢ‖₂ against
//! [`SINGULARITY_TOLERANCE`].

/// Relative tolerance of the singularity test of the mass matrix.
///
/// A is treated as singular when |det A| ≤ `SINGULARITY_TOLERANCE` · ∏ᵢ ‖Aᵢ‖₂, the right-hand
/// side being Hadamard's bound (the largest |det| of a matrix with the row norms of A) scaled
/// by the tolerance. The ratio |det A| / ∏ᵢ ‖Aᵢ‖₂ lies in [0, 1], does not change when a row
/// is scaled (so it does not depend on units), is 1 for orthogonal rows and 0 for dependent
/// ones; below 10⁻¹² the rows are dependent to within about 10⁴ rounding errors of f64 and a
/// solve of A ν̇ = F has lost most of its digits. det A is the exact determinant of the derived
/// A, evaluated in f64, not a floating-point elimination.
pub const SINGULARITY_TOLERANCE: f64 = 1e-12;

/// ‖row‖₂ without overflow or underflow in the squares.
pub fn row_norm(row: impl Iterator<Item = f64> + Clone) -> f64 {
    let big = row.clone().fold(0.0_f64, |a, x| a.max(x.abs()));
    if big == 0.0 || !big.is_finite() {
        return big;
    }
    big * row.map(|x| (x / big) * (x / big)).sum::<f64>().sqrt()
}

/// |det A| / ∏ᵢ ‖Aᵢ‖₂ of a row-major m × m matrix: the determinant of A with its rows scaled
/// to unit norm, by elimination with partial pivoting (0 for a zero row or pivot, NaN for a
/// non-finite entry). Scale-free: the same for A and for A with any row multiplied by any
/// representable factor, however large or small (the norms are taken without squaring the
/// entries, so entries of 10³⁰⁰ or 10⁻³⁰⁰ neither overflow nor underflow).
pub fn hadamard_ratio(a: &[f64], m: usize) -> f64 {
    if a.len() != m * m || a.iter().any(|v| !v.is_finite()) {
        return f64::NAN;
    }
    if m == 0 {
        return 1.0;
    }
    let norms: Vec<f64> = a
        .chunks_exact(m)
        .map(|r| row_norm(r.iter().copied()))
        .collect();
    if norms.contains(&0.0) {
        return 0.0;
    }
    let mut w: Vec<f64> = a
        .chunks_exact(m)
        .zip(&norms)
        .flat_map(|(r, n)| r.iter().map(move |v| v / n))
        .collect();
    let mut det = 1.0_f64;
    for col in 0..m {
        let pivot = (col..m)
            .max_by(|&x, &y| w[x * m + col].abs().total_cmp(&w[y * m + col].abs()))
            .unwrap_or(col);
        let p = w[pivot * m + col];
        if p == 0.0 {
            return 0.0;
        }
        if pivot != col {
            for c in 0..m {
                w.swap(pivot * m + c, col * m + c);
            }
        }
        det *= p;
        for row in col + 1..m {
            let f = w[row * m + col] / p;
            for c in col..m {
                w[row * m + c] -= f * w[col * m + c];
            }
        }
    }
    det.abs()
}

/// Whether Hadamard's bound ∏ᵢ ‖Aᵢ‖₂ (from the row norms `norm`) is so small that a
/// determinant up to 10⁻¹² of it could round to 0 in f64.
pub fn hadamard_underflows(m: usize, norm: impl Fn(usize) -> f64) -> bool {
    let log_bound: f64 = (0..m).map(norm).map(f64::ln).sum();
    log_bound + SINGULARITY_TOLERANCE.ln() < f64::MIN_POSITIVE.ln()
}
