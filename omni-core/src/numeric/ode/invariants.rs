//! First integrals along the run: their drift, and projection back onto their level set.

/// Functions I_j(t, y) that are constant along exact solutions (the energy, linear integrals),
/// with their gradients, for monitoring and projection.
pub trait Invariants {
    /// How many (k).
    fn count(&self) -> usize;
    /// I_j(t, y) into `values` (length k).
    fn values(&mut self, t: f64, y: &[f64], values: &mut [f64]);
    /// ∂I_j/∂y_i into `gradients[j * dim + i]` (length k · dim).
    fn gradients(&mut self, t: f64, y: &[f64], gradients: &mut [f64]);
}

/// The running drift and the projection's scratch space (allocated once per run).
pub(crate) struct Monitor {
    k: usize,
    dim: usize,
    pub(crate) initial: Vec<f64>,
    pub(crate) last: Vec<f64>,
    pub(crate) max_drift: Vec<f64>,
    values: Vec<f64>,
    gradients: Vec<f64>,
    gram: Vec<f64>,
    rhs: Vec<f64>,
}

/// |I − I0| / |I0|, or |I − I0| when I0 = 0.
pub(crate) fn relative_drift(value: f64, initial: f64) -> f64 {
    let d = (value - initial).abs();
    if initial == 0.0 {
        d
    } else {
        d / initial.abs()
    }
}

impl Monitor {
    /// `None` when an initial value is not finite.
    pub(crate) fn new(inv: &mut dyn Invariants, t0: f64, y0: &[f64]) -> Option<Monitor> {
        let k = inv.count();
        let dim = y0.len();
        let mut initial = vec![0.0; k];
        inv.values(t0, y0, &mut initial);
        if initial.iter().any(|v| !v.is_finite()) {
            return None;
        }
        Some(Monitor {
            k,
            dim,
            last: initial.clone(),
            initial,
            max_drift: vec![0.0; k],
            values: vec![0.0; k],
            gradients: vec![0.0; k * dim],
            gram: vec![0.0; k * k],
            rhs: vec![0.0; k],
        })
    }

    /// Records I at an accepted state; `false` if a value is not finite.
    pub(crate) fn record(&mut self, inv: &mut dyn Invariants, t: f64, y: &[f64]) -> bool {
        inv.values(t, y, &mut self.last);
        for j in 0..self.k {
            if !self.last[j].is_finite() {
                return false;
            }
            let d = relative_drift(self.last[j], self.initial[j]);
            self.max_drift[j] = self.max_drift[j].max(d);
        }
        true
    }

    /// Gauss–Newton onto {I(y) = I(y0)}: y ← y − Gᵀ(GGᵀ)⁻¹(I(y) − I(y0)) with G = ∂I/∂y, the
    /// smallest correction (in the Euclidean norm) to first order, repeated until the residual
    /// is at rounding level (quadratic convergence: two iterations in practice). `false` on a
    /// non-finite value or dependent gradients.
    pub(crate) fn project(&mut self, inv: &mut dyn Invariants, t: f64, y: &mut [f64]) -> bool {
        let (k, dim) = (self.k, self.dim);
        for _ in 0..4 {
            inv.values(t, y, &mut self.values);
            let mut done = true;
            for j in 0..k {
                self.rhs[j] = self.values[j] - self.initial[j];
                if !self.rhs[j].is_finite() {
                    return false;
                }
                if self.rhs[j].abs()
                    > 4.0 * f64::EPSILON * self.initial[j].abs().max(f64::MIN_POSITIVE)
                {
                    done = false;
                }
            }
            if done {
                return true;
            }
            inv.gradients(t, y, &mut self.gradients);
            if self.gradients.iter().any(|g| !g.is_finite()) {
                return false;
            }
            let g = &self.gradients;
            for a in 0..k {
                for b in 0..k {
                    self.gram[a * k + b] = (0..dim).map(|i| g[a * dim + i] * g[b * dim + i]).sum();
                }
            }
            if !solve_in_place(&mut self.gram, &mut self.rhs, k) {
                return false;
            }
            for j in 0..k {
                for i in 0..dim {
                    y[i] -= self.gradients[j * dim + i] * self.rhs[j];
                }
            }
        }
        // Four Gauss–Newton steps that did not reach rounding level still leave the state
        // closer to the level set than it was; accept it (the drift reports the rest).
        y.iter().all(|v| v.is_finite())
    }
}

/// Solves the k×k system `m x = r` in place (x into `r`) by elimination with partial
/// pivoting; `false` when a pivot vanishes relative to the matrix's scale.
fn solve_in_place(m: &mut [f64], r: &mut [f64], k: usize) -> bool {
    let scale = m.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return false;
    }
    for col in 0..k {
        let pivot = (col..k)
            .max_by(|&a, &b| m[a * k + col].abs().total_cmp(&m[b * k + col].abs()))
            .unwrap_or(col);
        if m[pivot * k + col].abs() <= 1e-14 * scale {
            return false;
        }
        if pivot != col {
            for c in 0..k {
                m.swap(pivot * k + c, col * k + c);
            }
            r.swap(pivot, col);
        }
        for row in col + 1..k {
            let f = m[row * k + col] / m[col * k + col];
            for c in col..k {
                m[row * k + c] -= f * m[col * k + c];
            }
            r[row] -= f * r[col];
        }
    }
    for row in (0..k).rev() {
        let mut s = r[row];
        for c in row + 1..k {
            s -= m[row * k + c] * r[c];
        }
        r[row] = s / m[row * k + row];
    }
    true
}
