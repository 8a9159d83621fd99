//! The exact Taylor data of the reduced vector field ν̇ = f(ν) = A⁻¹F up to third order — f,
//! its Jacobian, and the symmetric second and third derivative tensors — by exact
//! differentiation of `Equations::acceleration`, and their compilation to `f64` polynomials in
//! the state once the parameters are bound.
//!
//! The local bifurcation analysis (Hopf points, the first Lyapunov coefficient) needs
//! B(x, y) = Σ ∂²f/∂ν_j∂ν_k x_j y_k and C(x, y, z) at a point. They come from the symbolic core
//! (no finite differences): derived once per model ([`TaylorData::new`]), bound to numeric
//! parameter values once per parameter point ([`TaylorData::bind`]), and evaluated per state
//! ([`BoundTaylor::at`]) by straight-line loops over `f64` coefficients.

use crate::algebra::{Poly, RatFunc, Var};
use crate::mechanics::Equations;
use num_traits::ToPrimitive;
use std::fmt;

/// Why the Taylor data could not be built or bound.
#[derive(Clone, PartialEq, Debug)]
pub enum TaylorError {
    /// The acceleration depends on coordinates, which are not part of the state ν: the reduced
    /// system ν̇ = f(ν) is not closed.
    DependsOnCoordinates {
        /// The coordinates it depends on.
        coordinates: Vec<String>,
    },
    /// ν̇ = A⁻¹F was not formed (the reason, in words:
    /// [`crate::mechanics::AccelerationOmitted`]).
    NoAcceleration(String),
    /// A symbol of the field (a parameter or an input) has no value.
    Unbound {
        /// The symbol.
        name: String,
    },
    /// A value is NaN or infinite.
    NotFinite {
        /// The symbol.
        name: String,
        /// Its value.
        value: f64,
    },
    /// A coefficient does not fit an `f64` (after binding the parameters).
    Overflow {
        /// Which quantity, ASCII.
        what: String,
    },
}

impl fmt::Display for TaylorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TaylorError::DependsOnCoordinates { coordinates } => write!(
                f,
                "the acceleration depends on the coordinates {}; the reduced system in the \
                 pseudovelocities is not closed",
                coordinates.join(", ")
            ),
            TaylorError::NoAcceleration(why) => write!(f, "no vector field to expand: {why}"),
            TaylorError::Unbound { name } => write!(f, "no value given for `{name}`"),
            TaylorError::NotFinite { name, value } => {
                write!(f, "the value of `{name}` is {value}, not a finite number")
            }
            TaylorError::Overflow { what } => {
                write!(f, "a coefficient of {what} does not fit a 64-bit float")
            }
        }
    }
}

impl std::error::Error for TaylorError {}

/// The packed index of the unordered pair j ≤ k among n variables (row-major upper triangle).
fn pair_index(n: usize, j: usize, k: usize) -> usize {
    let (j, k) = if j <= k { (j, k) } else { (k, j) };
    j * n - j * (j + 1) / 2 + k
}

/// All j ≤ k ≤ l in lexicographic order (the packing of the third derivatives).
fn triples(n: usize) -> Vec<(usize, usize, usize)> {
    let mut out = Vec::new();
    for j in 0..n {
        for k in j..n {
            for l in k..n {
                out.push((j, k, l));
            }
        }
    }
    out
}

/// The exact Taylor data of ν̇ = f(ν), f = `Equations::acceleration`.
///
/// Invariant: `second[i]` holds ∂²f_i/∂ν_j∂ν_k for j ≤ k packed by [`pair_index`], `third[i]`
/// holds ∂³f_i/∂ν_j∂ν_k∂ν_l for j ≤ k ≤ l in the order of [`triples`].
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct TaylorData {
    /// The state variables ν₁ … ν_m.
    pub state: Vec<Var>,
    /// f.
    pub field: Vec<RatFunc>,
    /// ∂f_i/∂ν_j, row i.
    pub jacobian: Vec<Vec<RatFunc>>,
    /// ∂²f_i/∂ν_j∂ν_k, j ≤ k packed.
    pub second: Vec<Vec<RatFunc>>,
    /// ∂³f_i/∂ν_j∂ν_k∂ν_l, j ≤ k ≤ l packed.
    pub third: Vec<Vec<RatFunc>>,
    /// The other variables of the field (parameters, inputs, √ atoms), in canonical order:
    /// what [`TaylorData::bind`] needs values for.
    pub parameters: Vec<Var>,
    names: Vec<String>,
}

impl TaylorData {
    /// Differentiates the model's acceleration exactly up to third order in the
    /// pseudovelocities. A typed error when the acceleration involves coordinates.
    pub fn new(eq: &Equations) -> Result<TaylorData, TaylorError> {
        let spec = &eq.spec;
        let acceleration = eq
            .acceleration
            .as_ref()
            .map_err(|why| TaylorError::NoAcceleration(why.to_string()))?;
        let mut coords = std::collections::BTreeSet::new();
        for a in acceleration {
            for v in a.vars() {
                if spec.is_coordinate_var(v) {
                    coords.insert(spec.symbols.get_var(v).name.clone());
                }
            }
        }
        if !coords.is_empty() {
            return Err(TaylorError::DependsOnCoordinates {
                coordinates: coords.into_iter().collect(),
            });
        }
        let n = spec.m();
        let state: Vec<Var> = (0..n).map(|a| spec.nu(a)).collect();
        let field = acceleration.clone();
        let jacobian: Vec<Vec<RatFunc>> = field
            .iter()
            .map(|fi| state.iter().map(|&v| fi.diff_var(v)).collect())
            .collect();
        let second: Vec<Vec<RatFunc>> = jacobian
            .iter()
            .map(|row| {
                let mut out = Vec::with_capacity(n * (n + 1) / 2);
                for j in 0..n {
                    for k in j..n {
                        out.push(row[j].diff_var(state[k]));
                    }
                }
                out
            })
            .collect();
        let third: Vec<Vec<RatFunc>> = second
            .iter()
            .map(|row| {
                triples(n)
                    .into_iter()
                    .map(|(j, k, l)| row[pair_index(n, j, k)].diff_var(state[l]))
                    .collect()
            })
            .collect();
        let mut parameters = std::collections::BTreeSet::new();
        for e in field.iter() {
            parameters.extend(e.vars().into_iter().filter(|v| !state.contains(v)));
        }
        let parameters: Vec<Var> = parameters.into_iter().collect();
        let names = parameters
            .iter()
            .map(|&v| match v.radicand() {
                Some(p) => format!("sqrt({p})"),
                None => spec.symbols.get_var(v).name.clone(),
            })
            .collect();
        Ok(TaylorData {
            state,
            field,
            jacobian,
            second,
            third,
            parameters,
            names,
        })
    }

    /// The dimension m of the state.
    pub fn dim(&self) -> usize {
        self.state.len()
    }

    /// The parameters' names (a √ atom as `sqrt(n)`), in the order of `parameters`.
    pub fn parameter_names(&self) -> &[String] {
        &self.names
    }

    /// Binds numeric values of the parameters and inputs (`value(name)`; √ atoms are computed):
    /// every expression becomes an `f64` rational function of the state alone.
    pub fn bind(&self, value: &dyn Fn(&str) -> Option<f64>) -> Result<BoundTaylor, TaylorError> {
        let mut vals = Vec::with_capacity(self.parameters.len());
        for (v, name) in self.parameters.iter().zip(&self.names) {
            let x = match v.radicand() {
                Some(p) => f64::from(p).sqrt(),
                None => value(name).ok_or_else(|| TaylorError::Unbound { name: name.clone() })?,
            };
            if !x.is_finite() {
                return Err(TaylorError::NotFinite {
                    name: name.clone(),
                    value: x,
                });
            }
            vals.push(x);
        }
        let lookup = |v: Var| -> Option<f64> {
            self.parameters
                .iter()
                .position(|p| *p == v)
                .map(|i| vals[i])
        };
        let bind_all =
            |rows: &[Vec<RatFunc>], what: &str| -> Result<Vec<Vec<F64Ratio>>, TaylorError> {
                rows.iter()
                    .map(|row| {
                        row.iter()
                            .map(|e| F64Ratio::bind(e, &self.state, &lookup, what))
                            .collect()
                    })
                    .collect()
            };
        let field = self
            .field
            .iter()
            .map(|e| F64Ratio::bind(e, &self.state, &lookup, "the field"))
            .collect::<Result<_, _>>()?;
        Ok(BoundTaylor {
            n: self.dim(),
            field,
            jacobian: bind_all(&self.jacobian, "the Jacobian")?,
            second: bind_all(&self.second, "the second derivatives")?,
            third: bind_all(&self.third, "the third derivatives")?,
        })
    }
}

/// A polynomial in the state with `f64` coefficients: terms (coefficient, exponents by state
/// index). Invariant: `exps[t]` has one entry per state variable.
#[derive(Clone, Debug, PartialEq)]
struct F64Poly {
    coef: Vec<f64>,
    exps: Vec<Vec<i32>>,
    constant: bool,
}

impl F64Poly {
    fn bind(
        p: &Poly,
        state: &[Var],
        value: &dyn Fn(Var) -> Option<f64>,
        what: &str,
    ) -> Result<F64Poly, TaylorError> {
        // Collect terms by their state exponents, parameters multiplied in.
        let mut terms: Vec<(Vec<i32>, f64)> = Vec::new();
        for (m, c) in p.terms() {
            let mut x = c.to_f64().unwrap_or(f64::INFINITY);
            let mut e = vec![0i32; state.len()];
            for &(v, k) in m.factors() {
                if let Some(i) = state.iter().position(|s| *s == v) {
                    e[i] = k;
                } else {
                    let val = value(v).expect("every non-state variable is a parameter");
                    x *= val.powi(k);
                }
            }
            if !x.is_finite() {
                return Err(TaylorError::Overflow { what: what.into() });
            }
            match terms.iter_mut().find(|(f, _)| *f == e) {
                Some(t) => t.1 += x,
                None => terms.push((e, x)),
            }
        }
        terms.retain(|(_, c)| *c != 0.0);
        let constant = terms.iter().all(|(e, _)| e.iter().all(|&k| k == 0));
        Ok(F64Poly {
            coef: terms.iter().map(|t| t.1).collect(),
            exps: terms.into_iter().map(|t| t.0).collect(),
            constant,
        })
    }

    fn eval(&self, x: &[f64]) -> f64 {
        let mut acc = 0.0;
        for (c, e) in self.coef.iter().zip(&self.exps) {
            let mut t = *c;
            if !self.constant {
                for (xi, &k) in x.iter().zip(e) {
                    if k != 0 {
                        t *= xi.powi(k);
                    }
                }
            }
            acc += t;
        }
        acc
    }
}

/// A rational function of the state with `f64` coefficients.
#[derive(Clone, Debug, PartialEq)]
struct F64Ratio {
    num: F64Poly,
    den: F64Poly,
}

impl F64Ratio {
    fn bind(
        e: &RatFunc,
        state: &[Var],
        value: &dyn Fn(Var) -> Option<f64>,
        what: &str,
    ) -> Result<F64Ratio, TaylorError> {
        Ok(F64Ratio {
            num: F64Poly::bind(e.numer(), state, value, what)?,
            den: F64Poly::bind(e.denom(), state, value, what)?,
        })
    }

    fn eval(&self, x: &[f64]) -> f64 {
        if self.num.coef.is_empty() {
            return 0.0;
        }
        self.num.eval(x) / self.den.eval(x)
    }
}

/// The Taylor data with the parameters bound: `f64` rational functions of the state.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundTaylor {
    n: usize,
    field: Vec<F64Ratio>,
    jacobian: Vec<Vec<F64Ratio>>,
    second: Vec<Vec<F64Ratio>>,
    third: Vec<Vec<F64Ratio>>,
}

/// The numeric Taylor data of f at one state x₀: f(x₀), J = Df(x₀), and the tensors of the
/// second and third derivatives, full (not packed): `b[i][j][k]`, `c[i][j][k][l]` flattened as
/// `b[(i·n + j)·n + k]`, `c[((i·n + j)·n + k)·n + l]`.
#[derive(Clone, Debug, PartialEq)]
pub struct TaylorAt {
    /// The dimension n.
    pub n: usize,
    /// f(x₀).
    pub value: Vec<f64>,
    /// J row-major: `jacobian[i·n + j]` = ∂f_i/∂x_j.
    pub jacobian: Vec<f64>,
    /// ∂²f_i/∂x_j∂x_k, flattened.
    pub second: Vec<f64>,
    /// ∂³f_i/∂x_j∂x_k∂x_l, flattened.
    pub third: Vec<f64>,
}

impl BoundTaylor {
    /// The dimension n of the state.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// f, J and the second and third derivatives at the state `x`.
    ///
    /// # Panics
    /// If `x` does not have n entries.
    pub fn at(&self, x: &[f64]) -> TaylorAt {
        let n = self.n;
        assert_eq!(x.len(), n, "a state of dimension {n}");
        let value = self.field.iter().map(|e| e.eval(x)).collect();
        let mut jacobian = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                jacobian[i * n + j] = self.jacobian[i][j].eval(x);
            }
        }
        let mut second = vec![0.0; n * n * n];
        for i in 0..n {
            for j in 0..n {
                for k in j..n {
                    let v = self.second[i][pair_index(n, j, k)].eval(x);
                    second[(i * n + j) * n + k] = v;
                    second[(i * n + k) * n + j] = v;
                }
            }
        }
        let mut third = vec![0.0; n * n * n * n];
        for i in 0..n {
            for (t, (j, k, l)) in triples(n).into_iter().enumerate() {
                let v = self.third[i][t].eval(x);
                // All permutations of (j, k, l) share the value.
                for (a, b, c) in [
                    (j, k, l),
                    (j, l, k),
                    (k, j, l),
                    (k, l, j),
                    (l, j, k),
                    (l, k, j),
                ] {
                    third[((i * n + a) * n + b) * n + c] = v;
                }
            }
        }
        TaylorAt {
            n,
            value,
            jacobian,
            second,
            third,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packing_is_a_bijection() {
        for n in 1..5 {
            let mut seen = vec![false; n * (n + 1) / 2];
            for j in 0..n {
                for k in j..n {
                    let i = pair_index(n, j, k);
                    assert!(!seen[i]);
                    seen[i] = true;
                    assert_eq!(pair_index(n, k, j), i);
                }
            }
            assert!(seen.iter().all(|&s| s));
            assert_eq!(triples(n).len(), n * (n + 1) * (n + 2) / 6);
        }
    }
}
