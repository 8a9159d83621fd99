//! The limit cycle born at a Hopf point, located as a fixed point of a Poincaré return map,
//! and its amplitude against the first Lyapunov coefficient's prediction.
//!
//! Near a Hopf point x₀(α*) with eigenvectors q, p (⟨q, q⟩ = ⟨p, q⟩ = 1, [`super::hopf`]),
//! z = ⟨p, x − x₀⟩ follows the normal form ż = (β + iω₀)z + c₁z|z|² + … with β the real part of
//! the critical pair at the parameter α and Re c₁ = ω₀·l₁. A cycle has |z|² = −β/(ω₀l₁) at
//! leading order: on the stable side (β < 0) of a subcritical point (l₁ > 0) it is unstable,
//! with amplitude **r = √(−β/(ω₀ l₁))**, and β ≈ β'(α*)(α − α*), so r ∝ |α − α*|^(1/2).
//!
//! Such a cycle repels along the centre manifold and, for the vehicles, attracts along the
//! remaining real eigenvector: it is a saddle cycle in both directions of time, so neither
//! forward nor backward integration settles on it. It is found instead as the fixed point of
//! the return map to the section Im z = 0 (crossed upwards, located by the ODE layer's events
//! on the interpolant), by Newton's method with a finite-difference Jacobian of the map, from
//! the predicted amplitude. The measured amplitude is the root mean square of |z| over one
//! period at equally spaced times: the quadratic terms of the normal-form transformation add
//! harmonics e^{±iθ}, e^{±3iθ} to |z|² that average out, so it equals r(1 + O(r²)).

use crate::numeric::ode::{Direction, Event, FnSystem, Options, Output, Problem};
use nalgebra::{Complex, DMatrix, DVector};
use std::fmt;

type C64 = Complex<f64>;

/// Why no cycle was found.
#[derive(Clone, Debug, PartialEq)]
pub enum CycleError {
    /// The integration failed or never returned to the section.
    Integration(String),
    /// Newton's method did not converge within its iterations: the last correction.
    NoConvergence {
        /// |Δs| of the last iteration.
        correction: f64,
    },
    /// The inputs are inconsistent (dimensions, non-finite values).
    Input(&'static str),
}

impl fmt::Display for CycleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CycleError::Integration(e) => write!(f, "the return map failed: {e}"),
            CycleError::NoConvergence { correction } => {
                write!(
                    f,
                    "Newton's method did not converge (last correction {correction:e})"
                )
            }
            CycleError::Input(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for CycleError {}

/// A located cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct Cycle {
    /// The cycle's point on the section.
    pub point: Vec<f64>,
    /// The period (the return time).
    pub period: f64,
    /// √(mean |z|²) over one period, z = ⟨p, x − x₀⟩.
    pub amplitude: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// |P(s) − s| at the cycle.
    pub residual: f64,
}

/// The coordinates: the equilibrium x₀ at the current parameter and p, q from the Hopf point.
#[derive(Clone, Debug)]
pub struct CycleSetup {
    /// The equilibrium at the parameter of the search.
    pub equilibrium: Vec<f64>,
    /// q (⟨q, q⟩ = 1), at or near the Hopf point.
    pub q: Vec<C64>,
    /// p (⟨p, q⟩ = 1).
    pub p: Vec<C64>,
    /// The first guess of |z| (e.g. √(−β/(ω₀l₁))).
    pub guess: f64,
    /// The period near the Hopf point, 2π/ω₀: crossings of the section before 3/4 of it are
    /// ignored (the start lies on the section, and rounding can put it just below).
    pub period: f64,
    /// An upper bound of the period (the integration time of one return).
    pub max_period: f64,
}

struct Section {
    x0: DVector<f64>,
    p: DVector<C64>,
    /// Orthonormal basis of the hyperplane Im z = 0 (⊥ Im p), the first along Re q.
    basis: Vec<DVector<f64>>,
    /// The absolute tolerance of the integrations: 10⁻¹⁴ of the state's scale
    /// max(|x₀|, guess), so that the cycle is found alike in any unit of the state.
    atol: f64,
}

impl Section {
    fn z(&self, x: &[f64]) -> C64 {
        self.p
            .iter()
            .zip(x.iter().zip(self.x0.iter()))
            .map(|(p, (x, x0))| p.conj() * (x - x0))
            .sum()
    }

    fn point(&self, s: &[f64]) -> Vec<f64> {
        let mut x = self.x0.clone();
        for (b, si) in self.basis.iter().zip(s) {
            x += b * *si;
        }
        x.iter().copied().collect()
    }

    fn coords(&self, x: &[f64]) -> Vec<f64> {
        let d = DVector::from_column_slice(x) - &self.x0;
        self.basis.iter().map(|b| b.dot(&d)).collect()
    }
}

fn section(setup: &CycleSetup) -> Result<Section, CycleError> {
    let n = setup.equilibrium.len();
    if n < 2 || setup.q.len() != n || setup.p.len() != n {
        return Err(CycleError::Input("x₀, p and q must have one length ≥ 2"));
    }
    let x0 = DVector::from_column_slice(&setup.equilibrium);
    let p = DVector::from_column_slice(&setup.p);
    let normal = DVector::from_fn(n, |i, _| setup.p[i].im);
    let nn = normal.norm();
    if !(nn > 0.0 && nn.is_finite()) || x0.iter().any(|v| !v.is_finite()) {
        return Err(CycleError::Input("Im p must be a nonzero finite vector"));
    }
    let normal = normal / nn;
    let mut basis: Vec<DVector<f64>> = Vec::new();
    let candidates = std::iter::once(DVector::from_fn(n, |i, _| setup.q[i].re))
        .chain((0..n).map(|k| DVector::from_fn(n, |i, _| f64::from(u8::from(i == k)))));
    for mut v in candidates {
        // Kept when at least 10⁻⁸ of it is left after the projections (relative: Re q is not
        // of unit length).
        let before = v.norm();
        v -= &normal * normal.dot(&v);
        for b in &basis {
            v -= b * b.dot(&v);
        }
        let m = v.norm();
        if m > 1e-8 * before && basis.len() < n - 1 {
            basis.push(v / m);
        }
    }
    if basis.len() != n - 1 {
        return Err(CycleError::Input("no basis of the section"));
    }
    let scale = x0.amax().max(setup.guess);
    Ok(Section {
        x0,
        p,
        basis,
        atol: 1e-14 * scale,
    })
}

/// One return to the section from x: (the state there, the return time).
fn ret<F: Fn(&[f64], &mut [f64])>(
    rhs: &F,
    sec: &Section,
    x: &[f64],
    gate: f64,
    t_max: f64,
) -> Result<(Vec<f64>, f64), CycleError> {
    let n = x.len();
    let sys = FnSystem::new(n, |_t, y: &[f64], dy: &mut [f64]| rhs(y, dy));
    let opts = Options {
        rtol: 1e-12,
        atol: sec.atol,
        output: Output::Final,
        max_step: Some(t_max / 16.0),
        ..Options::default()
    };
    let sol = Problem::new(sys, 0.0, t_max, x)
        .options(opts)
        .event(
            // Below zero until the gate (where Im z < 0, three quarters of a turn on), so the
            // first rising crossing counted is the return.
            Event::new(move |t, y: &[f64]| if t < gate { -1.0 } else { sec.z(y).im })
                .direction(Direction::Rising)
                .terminal(),
        )
        .solve()
        .map_err(|e| CycleError::Integration(e.to_string()))?;
    match sol.events.last() {
        Some(hit) if sol.terminated_by_event => Ok((hit.y.clone(), hit.t)),
        _ => Err(CycleError::Integration(format!(
            "no return to the section within t = {t_max}"
        ))),
    }
}

/// Locates the cycle of ẋ = rhs(x) near the equilibrium of `setup` (see the module
/// documentation) and measures its amplitude.
pub fn find_cycle<F: Fn(&[f64], &mut [f64])>(
    rhs: F,
    setup: &CycleSetup,
) -> Result<Cycle, CycleError> {
    check_setup(setup)?;
    let gate = 0.75 * setup.period;
    let sec = section(setup)?;
    // The guess: z = guess on the section, x = x₀ + guess·(q + q̄).
    let start: Vec<f64> = (0..setup.equilibrium.len())
        .map(|i| setup.equilibrium[i] + 2.0 * setup.guess * setup.q[i].re)
        .collect();
    let map = |s: &[f64]| -> Result<(Vec<f64>, f64), CycleError> {
        let (y, t) = ret(&rhs, &sec, &sec.point(s), gate, setup.max_period)?;
        Ok((sec.coords(&y), t))
    };
    let (s, iterations) = fixed_point(&map, sec.coords(&start), setup.guess)?;
    let x = sec.point(&s);
    let (y, period) = ret(&rhs, &sec, &x, gate, setup.max_period)?;
    let residual = sec
        .coords(&y)
        .iter()
        .zip(&s)
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        .sqrt();
    Ok(Cycle {
        amplitude: rms_amplitude(&rhs, &sec, &x, period)?,
        point: x,
        period,
        iterations,
        residual,
    })
}

/// The guess, the period estimate and its bound: finite, positive, the estimate below the
/// bound.
fn check_setup(setup: &CycleSetup) -> Result<(), CycleError> {
    if !(setup.guess.is_finite() && setup.guess > 0.0) {
        return Err(CycleError::Input(
            "the amplitude guess must be finite and positive",
        ));
    }
    if !(setup.max_period.is_finite() && setup.max_period > 0.0) {
        return Err(CycleError::Input(
            "the period bound must be finite and positive",
        ));
    }
    if !(setup.period.is_finite() && setup.period > 0.0 && setup.period < setup.max_period) {
        return Err(CycleError::Input(
            "the period estimate must be in (0, max_period)",
        ));
    }
    Ok(())
}

/// The return map on the section's coordinates: the image and the return time.
type ReturnMap<'a> = dyn Fn(&[f64]) -> Result<(Vec<f64>, f64), CycleError> + 'a;

/// Newton's method on P(s) − s = 0 for the return map P on the section's coordinates, its
/// Jacobian by forward differences of step 10⁻⁷·guess: the fixed point and the iterations
/// (at most 30, converged when the correction is below 10⁻¹⁰·guess, accepted below 10⁻⁸·guess).
fn fixed_point(
    map: &ReturnMap<'_>,
    mut s: Vec<f64>,
    guess: f64,
) -> Result<(Vec<f64>, usize), CycleError> {
    let m = s.len();
    let mut iterations = 0;
    let mut correction = f64::INFINITY;
    while iterations < 30 {
        iterations += 1;
        let (ps, _) = map(&s)?;
        let g: Vec<f64> = ps.iter().zip(&s).map(|(a, b)| a - b).collect();
        let h = 1e-7 * guess;
        let mut jac = DMatrix::<f64>::zeros(m, m);
        for k in 0..m {
            let mut sk = s.clone();
            sk[k] += h;
            let (pk, _) = map(&sk)?;
            for i in 0..m {
                jac[(i, k)] = ((pk[i] - sk[i]) - g[i]) / h;
            }
        }
        let step = jac
            .lu()
            .solve(&DVector::from_column_slice(&g))
            .ok_or(CycleError::Input("the return map's Jacobian is singular"))?;
        for (si, di) in s.iter_mut().zip(step.iter()) {
            *si -= di;
        }
        correction = step.norm();
        if correction < 1e-10 * guess {
            break;
        }
    }
    if correction >= 1e-8 * guess {
        return Err(CycleError::NoConvergence { correction });
    }
    Ok((s, iterations))
}

/// √(mean |z|²) over one period from `x`, at 256 equally spaced times.
fn rms_amplitude<F: Fn(&[f64], &mut [f64])>(
    rhs: &F,
    sec: &Section,
    x: &[f64],
    period: f64,
) -> Result<f64, CycleError> {
    let samples = 256;
    let times: Vec<f64> = (0..samples)
        .map(|i| period * i as f64 / samples as f64)
        .collect();
    let sys = FnSystem::new(x.len(), |_t, y: &[f64], dy: &mut [f64]| rhs(y, dy));
    let opts = Options {
        rtol: 1e-12,
        atol: sec.atol,
        output: Output::Times(times),
        ..Options::default()
    };
    let sol = Problem::new(sys, 0.0, period, x)
        .options(opts)
        .solve()
        .map_err(|e| CycleError::Integration(e.to_string()))?;
    let mean_sq = sol.samples().map(|(_, y)| sec.z(y).norm_sqr()).sum::<f64>() / sol.len() as f64;
    Ok(mean_sq.sqrt())
}

/// Least-squares fit of log y = log c + p log x: (p, c).
pub fn power_fit(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    for &(x, y) in points {
        let (lx, ly) = (x.ln(), y.ln());
        sx += lx;
        sy += ly;
        sxx += lx * lx;
        sxy += lx * ly;
    }
    let p = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    let c = ((sy - p * sx) / n).exp();
    (p, c)
}
