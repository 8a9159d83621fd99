//! Hopf points and the first Lyapunov coefficient of ẋ = f(x), from the exact derivatives of
//! the symbolic core ([`crate::analysis::taylor`]): no finite differences.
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
use crate::analysis::taylor::TaylorAt;
use nalgebra::{Complex, DMatrix, DVector};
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
    /// The state is not an equilibrium: the Newton step |J⁻¹f(x₀)| to the nearest one is
    /// above 10⁻⁹ of the state's length scale.
    NotSteady {
        /// max_i |f_i(x₀)|.
        residual: f64,
        /// max_i |(J⁻¹f(x₀))_i|: how far x₀ is from the equilibrium the linear part predicts.
        step: f64,
        /// The length it is compared with: max(max_i |x₀ᵢ|, ‖J‖/‖f''‖, (‖J‖/‖f'''‖)^½), the
        /// last two being the distances at which the quadratic and the cubic terms are as
        /// large as the linear ones (max-norms of the entries).
        length: f64,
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
            HopfError::NotSteady {
                residual,
                step,
                length,
            } => write!(
                f,
                "the state is not steady: |f| = {residual:e}, a Newton step of {step:e} from \
                 an equilibrium against the state's length scale {length:e} (relative \
                 tolerance 1e-9)"
            ),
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

/// max |xᵢ|.
fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Whether x₀ is an equilibrium to within the scale of the problem, in a test that does not
/// depend on the units of the state or of time: the Newton step δ = J⁻¹f(x₀) (invariant under
/// f ↦ kf, scaled with x under x ↦ Λx) against max(|x₀|, ‖J‖/‖f''‖, (‖J‖/‖f'''‖)^½) (likewise
/// scaled). The last two are the distances at which the quadratic and cubic terms of f reach
/// the linear ones; a linear field has only |x₀|, and at x₀ = 0 then only f(x₀) = 0 passes.
fn steady_within_scale(t: &TaylorAt, jr: &DMatrix<f64>, state: &[f64]) -> Result<(), HopfError> {
    let residual = max_abs(&t.value);
    if !residual.is_finite() {
        return Err(HopfError::NotSteady {
            residual,
            step: f64::NAN,
            length: f64::NAN,
        });
    }
    if residual == 0.0 {
        return Ok(());
    }
    let f = DVector::from_column_slice(&t.value);
    let step = jr
        .clone()
        .lu()
        .solve(&f)
        .map(|d| max_abs(d.as_slice()))
        .unwrap_or(f64::INFINITY);
    let linear = max_abs(jr.as_slice());
    let (second, third) = (max_abs(&t.second), max_abs(&t.third));
    let quadratic = if second > 0.0 { linear / second } else { 0.0 };
    let cubic = if third > 0.0 {
        (linear / third).sqrt()
    } else {
        0.0
    };
    let length = max_abs(state).max(quadratic).max(cubic);
    if step.is_finite() && step <= 1e-9 * length {
        Ok(())
    } else {
        Err(HopfError::NotSteady {
            residual,
            step,
            length,
        })
    }
}

/// The pair ±iω₀ of `spectrum` nearest the imaginary axis (ω₀ > 0), within `tol` of it, and
/// the other eigenvalues, every one off the axis.
fn imaginary_pair(spectrum: &[C64], tol: f64) -> Result<(C64, Vec<C64>), HopfError> {
    let pick = spectrum
        .iter()
        .enumerate()
        .filter(|(_, z)| z.im > tol)
        .min_by(|a, b| a.1.re.abs().total_cmp(&b.1.re.abs()));
    let (k, mu) = match pick {
        Some((k, z)) if z.re.abs() <= tol => (k, *z),
        _ => {
            return Err(HopfError::NoImaginaryPair {
                eigenvalues: pairs(spectrum),
            })
        }
    };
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
            eigenvalues: pairs(spectrum),
        });
    }
    Ok((mu, others))
}

/// The Hopf point and L₁ at an equilibrium x₀ whose Taylor data is `t` (from
/// `BoundTaylor::at`), with `state` = x₀ recorded in the result.
///
/// The pair ±iω₀ is the eigenvalue pair with ω₀ > 0 nearest the imaginary axis; it must be
/// within [`AXIS_TOLERANCE`] (relative to max|μ|) of the axis, and every other eigenvalue must
/// be off it. x₀ must be an equilibrium to within 10⁻⁹ of the problem's length scale (see
/// [`HopfError::NotSteady`]).
pub fn first_lyapunov(t: &TaylorAt, state: &[f64]) -> Result<HopfPoint, HopfError> {
    let n = t.n;
    let jr = DMatrix::from_row_slice(n, n, &t.jacobian);
    steady_within_scale(t, &jr, state)?;
    let spectrum = eigenvalues(&jr)?;
    // Relative to the spectrum alone: J and kJ (another unit of time) get the same verdict.
    let big = spectrum.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let tol = AXIS_TOLERANCE * big;
    let (mu, others) = imaginary_pair(&spectrum, tol)?;
    let omega0 = mu.im;
    // The rest in the unit of time where the spectrum has size about 1 (a power of two:
    // exact), so that complex division and the shifted solves neither overflow nor underflow;
    // l₁ = Re c₁/ω₀ does not depend on the unit of time, and ω₀ is kept in the given one.
    let (down, _) = super::eigen::unit_scale(big);
    let scaled = TaylorAt {
        n,
        value: Vec::new(),
        jacobian: t.jacobian.iter().map(|x| x * down).collect(),
        second: t.second.iter().map(|x| x * down).collect(),
        third: t.third.iter().map(|x| x * down).collect(),
    };
    let t = &scaled;
    let omega = omega0 * down;
    let i = C64::new(0.0, 1.0);
    let j = jr.map(|x| C64::new(x * down, 0.0));
    let q = null_vector(&j, i * omega, 1.0).ok_or(HopfError::Singular)?;
    let pt = null_vector(&j.transpose(), -i * omega, 1.0).ok_or(HopfError::Singular)?;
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
    let m = DMatrix::<C64>::identity(n, n) * (i * (2.0 * omega)) - &j;
    let h20 = m.lu().solve(&b_qq).ok_or(HopfError::Singular)?;
    let total =
        dot(&p, &c_term) - dot(&p, &bilinear(t, &q, &h11)) * 2.0 + dot(&p, &bilinear(t, &qb, &h20));
    let l1 = total.re / (2.0 * omega);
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
