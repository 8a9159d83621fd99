//! The system ẏ = f(t, y) as the integrator sees it: plain slices, no allocation per call.

/// A first-order system ẏ = f(t, y) of fixed dimension.
///
/// `rhs` writes f(t, y) into `dy` (both of length [`Self::dim`]); it takes `&mut self` so that
/// an evaluator may keep scratch space. It is called many times per step: it must not allocate
/// and need not check its input (the driver checks every value it returns for NaN and ±∞).
pub trait OdeSystem {
    /// The dimension of y.
    fn dim(&self) -> usize;
    /// f(t, y) into `dy`.
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]);
}

impl<S: OdeSystem + ?Sized> OdeSystem for &mut S {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        (**self).rhs(t, y, dy)
    }
}

/// A system from a closure `f(t, y, dy)` and its dimension.
#[derive(Clone, Debug)]
pub struct FnSystem<F> {
    dim: usize,
    f: F,
}

impl<F: FnMut(f64, &[f64], &mut [f64])> FnSystem<F> {
    /// The system of dimension `dim` whose right-hand side is `f`.
    pub fn new(dim: usize, f: F) -> Self {
        FnSystem { dim, f }
    }
}

impl<F: FnMut(f64, &[f64], &mut [f64])> OdeSystem for FnSystem<F> {
    fn dim(&self) -> usize {
        self.dim
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        (self.f)(t, y, dy)
    }
}
