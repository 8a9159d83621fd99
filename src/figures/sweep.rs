//! Parameter sweeps: the domains I and II of the paper's Fig. 4, classified from the exact
//! conditions at every point of a grid, in parallel.
//!
//! For u₁ = u₃ = 0 the Hurwitz determinant of the rotary family of `omniwheel-controlled` is
//! R = f(λ, ρ, σ)ω² + g(λ, ρ, σ) with g > 0 (proved, `tests/section3.rs`), so critical points
//! ω± exist iff f < 0: **domain II is f < 0, domain I is f ≥ 0** (f = 0 leaves R = g > 0, no
//! critical point). f is derived once, exactly, from the model (`omni steady` + linearize), and
//! its terms are kept as rationals and as floats.
//!
//! The sign at a grid point is certified: the point is the floats (λ, ρ, σ) themselves (each an
//! exact rational); f is evaluated term by term in f64 together with A = Σ|term|, and with K the
//! operations per term plus the number of terms, the rounding error is at most γ_K·A
//! (γ_K = Ku/(1 − Ku), u = 2⁻⁵³; Higham, Accuracy and Stability, §3.1; taken 1% larger for the
//! rounding of A, plus an absolute 1e-300 for underflow). When |f| exceeds that bound the float
//! sign is the exact sign; otherwise f is evaluated exactly in ℚ at the same point (counted in
//! [`Grid::exact_fallbacks`]).

use crate::core::algebra::{Poly, Q};
use crate::core::analysis::steady::steady;
use crate::core::analysis::AnalysisError;
use crate::models::OmniVehicleControlled;
use crate::NonholonomicModel;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use num_traits::ToPrimitive;
use rayon::prelude::*;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Why a sweep could not run.
#[derive(Clone, Debug, PartialEq)]
pub enum SweepError {
    /// The exact derivation of f failed (a bug, or a changed model).
    Derivation(AnalysisError),
    /// f is not a polynomial in (λ, ρ, σ) of the expected form.
    Form(&'static str),
    /// A grid or point value is unusable.
    Value {
        /// Which value.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The requirement.
        reason: &'static str,
    },
}

impl std::fmt::Display for SweepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SweepError::Derivation(e) => write!(f, "deriving f(λ, ρ, σ): {e}"),
            SweepError::Form(what) => write!(f, "f(λ, ρ, σ): {what}"),
            SweepError::Value {
                what,
                value,
                reason,
            } => write!(f, "{what} = {value}: {reason}"),
        }
    }
}

impl std::error::Error for SweepError {}

/// The two domains of Fig. 4.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Domain {
    /// f ≥ 0: no critical point, the rotary motions are stable for every u₂.
    I,
    /// f < 0: critical points ω± (subcritical Hopf points, unstable cycles).
    II,
}

/// One term c·λ^a ρ^b σ^c of f.
#[derive(Clone, Debug, PartialEq)]
struct Term {
    exponents: [u32; 3],
    exact: Q,
    float: f64,
}

/// f(λ, ρ, σ), the ω² coefficient of R on the rotary family (u₁ = u₃ = 0).
#[derive(Clone, Debug, PartialEq)]
pub struct DomainConditions {
    terms: Vec<Term>,
    /// γ_K for the float evaluation (see the module documentation), with a margin.
    gamma: f64,
    /// An absolute bound for underflow: K·(number of terms)·2⁻¹⁰⁷⁴, rounded up.
    tiny: f64,
}

/// How a point's sign was decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Certificate {
    /// The float value exceeds its rounding bound.
    Float,
    /// The exact rational evaluation.
    Exact,
}

impl DomainConditions {
    /// f, derived from `omniwheel-controlled` once per process (the derivation is exact and
    /// takes a fraction of a second).
    pub fn get() -> Result<&'static DomainConditions, SweepError> {
        static CELL: OnceLock<Result<DomainConditions, SweepError>> = OnceLock::new();
        CELL.get_or_init(DomainConditions::derive)
            .as_ref()
            .map_err(Clone::clone)
    }

    /// Derives f: steady rotary family with u₃ = −ρu₁, u₁ = 0, its Hurwitz determinant
    /// Δ₂ = R, the coefficient of ω².
    pub fn derive() -> Result<DomainConditions, SweepError> {
        let eq = OmniVehicleControlled::equations();
        let st = steady(
            eq,
            "nu1 = p, nu2 = r, nu3 = Lambda*omega",
            "u3 = -rho*u1, u1 = 0",
        )
        .map_err(SweepError::Derivation)?;
        let family = st
            .families
            .iter()
            .find(|f| f.curve.is_some())
            .ok_or(SweepError::Form("no rotary family"))?;
        let lin = st.linearize(eq, family).map_err(SweepError::Derivation)?;
        let r = lin
            .hurwitz
            .get(1)
            .ok_or(SweepError::Form("no second Hurwitz determinant"))?;
        if !r.denom().is_one() {
            return Err(SweepError::Form("R is not a polynomial"));
        }
        let var = |n| {
            st.symbols
                .var_named(n)
                .ok_or(SweepError::Form("a symbol is missing"))
        };
        let (omega, l, rho, sigma) = (var("omega")?, var("lambda")?, var("rho")?, var("sigma")?);
        let f: Poly = r.numer().coefficient(omega, 2);
        let mut terms = Vec::new();
        let mut degree = 0;
        for (m, c) in f.terms() {
            let e = [m.exponent(l), m.exponent(rho), m.exponent(sigma)];
            if m.total_degree() != e.iter().sum::<i32>() || e.iter().any(|&k| k < 0) {
                return Err(SweepError::Form("f depends on more than λ, ρ, σ"));
            }
            degree = degree.max(m.total_degree());
            let float = c
                .to_f64()
                .filter(|x| x.is_finite())
                .ok_or(SweepError::Form("a coefficient is out of the float range"))?;
            terms.push(Term {
                exponents: e.map(|k| k as u32),
                exact: c.clone(),
                float,
            });
        }
        // Per term: the coefficient's rounding, at most `degree` multiplications for the
        // monomial and one for the product; then the sum of the terms.
        let k = (degree as usize + 2 + terms.len()) as f64;
        let u = f64::EPSILON / 2.0;
        // The margin 1.01 covers the rounding of A itself (A is summed in floats too).
        let tiny = 1e-300_f64.max(k * terms.len() as f64 * f64::from_bits(1));
        Ok(DomainConditions {
            terms,
            gamma: 1.01 * k * u / (1.0 - k * u),
            tiny,
        })
    }

    /// The number of terms of f.
    pub fn term_count(&self) -> usize {
        self.terms.len()
    }

    /// f at the floats (λ, ρ, σ), in f64, with the bound on its rounding error.
    pub fn eval_f64(&self, lambda: f64, rho: f64, sigma: f64) -> (f64, f64) {
        // Powers by repeated multiplication (the error count assumes it).
        let mut pw = [[1.0f64; 8]; 3];
        for (i, x) in [lambda, rho, sigma].into_iter().enumerate() {
            for k in 1..8 {
                pw[i][k] = pw[i][k - 1] * x;
            }
        }
        let (mut s, mut a) = (0.0, 0.0);
        for t in &self.terms {
            let [i, j, k] = t.exponents.map(|e| e as usize);
            let v = if i < 8 && j < 8 && k < 8 {
                t.float * (pw[0][i] * pw[1][j] * pw[2][k])
            } else {
                t.float * lambda.powi(i as i32) * rho.powi(j as i32) * sigma.powi(k as i32)
            };
            s += v;
            a += v.abs();
        }
        (s, self.gamma * a + self.tiny)
    }

    /// f at the point, exactly.
    pub fn eval_exact(&self, lambda: f64, rho: f64, sigma: f64) -> Result<Q, SweepError> {
        let q = |what, x: f64| {
            Q::from_float(x).ok_or(SweepError::Value {
                what,
                value: x,
                reason: "must be finite",
            })
        };
        let xs = [q("λ", lambda)?, q("ρ", rho)?, q("σ", sigma)?];
        let mut s = Q::int(0);
        for t in &self.terms {
            let mut v = t.exact.clone();
            for (x, &e) in xs.iter().zip(&t.exponents) {
                v = &v * &x.pow(e);
            }
            s = &s + &v;
        }
        Ok(s)
    }

    /// The domain of (λ, ρ, σ) and how its sign was decided. λ > 0, ρ > 0 (the model's
    /// declared signs) and finite σ are required.
    pub fn classify(
        &self,
        lambda: f64,
        rho: f64,
        sigma: f64,
    ) -> Result<(Domain, Certificate), SweepError> {
        check_positive("λ", lambda)?;
        check_positive("ρ", rho)?;
        if !sigma.is_finite() {
            return Err(SweepError::Value {
                what: "σ",
                value: sigma,
                reason: "must be finite",
            });
        }
        Ok(self.classify_unchecked(lambda, rho, sigma))
    }

    fn classify_unchecked(&self, lambda: f64, rho: f64, sigma: f64) -> (Domain, Certificate) {
        let (v, bound) = self.eval_f64(lambda, rho, sigma);
        let domain = |negative| if negative { Domain::II } else { Domain::I };
        if v.is_finite() && v.abs() > bound {
            return (domain(v < 0.0), Certificate::Float);
        }
        let exact = self
            .eval_exact(lambda, rho, sigma)
            .map(|q| q.is_negative())
            .unwrap_or(false);
        (domain(exact), Certificate::Exact)
    }
}

fn check_positive(what: &'static str, x: f64) -> Result<(), SweepError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(SweepError::Value {
            what,
            value: x,
            reason: "must be finite and positive",
        })
    }
}

/// A section σ/ρ = tan φ of the parameter space, in the paper's axes: λ and r = √(σ² + ρ²),
/// so ρ = r cos φ, σ = r sin φ. The grid's points are the centres of `n_lambda × n_r` cells
/// of [λ₀, λ₁] × [r₀, r₁].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// σ/ρ (≥ 0).
    pub ratio: f64,
    /// [λ₀, λ₁], λ₀ ≥ 0.
    pub lambda: (f64, f64),
    /// [r₀, r₁], r₀ ≥ 0.
    pub r: (f64, f64),
    /// Cells along λ.
    pub n_lambda: usize,
    /// Cells along r.
    pub n_r: usize,
}

impl Section {
    /// λ at column i (a cell centre).
    pub fn lambda_at(&self, i: usize) -> f64 {
        let (a, b) = self.lambda;
        a + (b - a) * (i as f64 + 0.5) / self.n_lambda as f64
    }

    /// r at row j (a cell centre).
    pub fn r_at(&self, j: usize) -> f64 {
        let (a, b) = self.r;
        a + (b - a) * (j as f64 + 0.5) / self.n_r as f64
    }

    /// (ρ, σ) at radius r.
    pub fn rho_sigma(&self, r: f64) -> (f64, f64) {
        let c = 1.0 / (1.0 + self.ratio * self.ratio).sqrt();
        (r * c, r * self.ratio * c)
    }

    fn check(&self) -> Result<(), SweepError> {
        let v = |what, value: f64, ok: bool, reason| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(SweepError::Value {
                    what,
                    value,
                    reason,
                })
            }
        };
        v(
            "σ/ρ",
            self.ratio,
            self.ratio >= 0.0,
            "must be finite and ≥ 0",
        )?;
        v("λ₀", self.lambda.0, self.lambda.0 >= 0.0, "must be ≥ 0")?;
        v(
            "λ₁",
            self.lambda.1,
            self.lambda.1 > self.lambda.0,
            "must exceed λ₀",
        )?;
        v("r₀", self.r.0, self.r.0 >= 0.0, "must be ≥ 0")?;
        v("r₁", self.r.1, self.r.1 > self.r.0, "must exceed r₀")?;
        v(
            "n_λ",
            self.n_lambda as f64,
            self.n_lambda > 0,
            "must be ≥ 1",
        )?;
        v("n_r", self.n_r as f64, self.n_r > 0, "must be ≥ 1")
    }
}

/// The classified grid: row-major, row j is r_at(j), column i is lambda_at(i).
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// The section swept.
    pub section: Section,
    /// `n_r` rows of `n_lambda` domains.
    pub cells: Vec<Domain>,
    /// Points whose sign needed the exact evaluation.
    pub exact_fallbacks: usize,
}

impl Grid {
    /// The domain at column i, row j.
    pub fn at(&self, i: usize, j: usize) -> Domain {
        self.cells[j * self.section.n_lambda + i]
    }

    /// How many points are in domain II.
    pub fn count_ii(&self) -> usize {
        self.cells.iter().filter(|d| **d == Domain::II).count()
    }
}

/// Whether to show a progress bar: [`Progress::Auto`] shows one on a terminal (stderr) once the
/// sweep has run for a second, and none when stderr is not a terminal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Progress {
    /// A bar after one second, on a terminal only.
    #[default]
    Auto,
    /// Never.
    Hidden,
}

/// Classifies every point of the section, rows in parallel (rayon).
pub fn sweep(
    cond: &DomainConditions,
    section: &Section,
    progress: Progress,
) -> Result<Grid, SweepError> {
    section.check()?;
    let (n_l, n_r) = (section.n_lambda, section.n_r);
    let lambdas: Vec<f64> = (0..n_l).map(|i| section.lambda_at(i)).collect();
    let bar = ProgressBar::with_draw_target(Some(n_r as u64), ProgressDrawTarget::hidden());
    let terminal = progress == Progress::Auto && std::io::stderr().is_terminal();
    let shown = AtomicBool::new(false);
    let start = Instant::now();
    let fallbacks = AtomicUsize::new(0);
    let mut cells = vec![Domain::I; n_l * n_r];
    cells.par_chunks_mut(n_l).enumerate().for_each(|(j, row)| {
        let (rho, sigma) = section.rho_sigma(section.r_at(j));
        let mut exact = 0;
        for (cell, &l) in row.iter_mut().zip(&lambdas) {
            // λ > 0 at every cell centre unless λ₀ = 0 and the cells underflow; such a
            // point (and ρ = 0 at r = 0) is outside the model and counted as domain I.
            if !(l > 0.0 && rho > 0.0) {
                continue;
            }
            let (d, c) = cond.classify_unchecked(l, rho, sigma);
            *cell = d;
            exact += usize::from(c == Certificate::Exact);
        }
        fallbacks.fetch_add(exact, Ordering::Relaxed);
        if terminal
            && start.elapsed() > Duration::from_secs(1)
            && !shown.swap(true, Ordering::Relaxed)
        {
            bar.set_style(
                ProgressStyle::with_template("sweep {bar:40} {pos}/{len} rows, {eta} left")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        bar.inc(1);
    });
    bar.finish_and_clear();
    Ok(Grid {
        section: *section,
        cells,
        exact_fallbacks: fallbacks.into_inner(),
    })
}

/// The boundary of domain II along a column: the values of r in [r₀, r₁] where f changes
/// sign at fixed λ, from the exact quadratic in r² (f is a quadratic in (ρ², σ²), so along a
/// ray it is a₀ + a₁r² + a₂r⁴). Returns the sorted positive roots r (zero, one or two).
pub fn boundary_r(cond: &DomainConditions, ratio: f64, lambda: f64) -> Vec<f64> {
    // Three samples of r² ↦ f determine the quadratic (in f64: for drawing).
    let c = 1.0 / (1.0 + ratio * ratio).sqrt();
    let at = |r2: f64| {
        let r = r2.sqrt();
        cond.eval_f64(lambda, r * c, r * ratio * c).0
    };
    let (f0, f1, f2) = (at(0.0), at(1.0), at(2.0));
    let a2 = (f2 - 2.0 * f1 + f0) / 2.0;
    let a1 = f1 - f0 - a2;
    let a0 = f0;
    let mut roots = Vec::new();
    if a2 == 0.0 {
        if a1 != 0.0 {
            roots.push(-a0 / a1);
        }
    } else {
        let disc = a1 * a1 - 4.0 * a2 * a0;
        if disc >= 0.0 {
            let s = disc.sqrt();
            // The stable pair of formulas.
            let q = -0.5 * (a1 + a1.signum() * s);
            roots.push(q / a2);
            if q != 0.0 {
                roots.push(a0 / q);
            }
        }
    }
    let mut rs: Vec<f64> = roots
        .into_iter()
        .filter(|x| x.is_finite() && *x > 0.0)
        .map(f64::sqrt)
        .collect();
    rs.sort_by(f64::total_cmp);
    rs
}
