//! Shape coordinates: the coordinates on which A and F depend (a trailer's hitch angle, a
//! body's lean), taken into the state of the linearization and of the steady motions.
//!
//! They are found, not declared: the coordinates whose symbol (or its sine or cosine) appears in
//! A or F. With shape coordinates s the state is (s, ν) and the equations are
//!
//! ```text
//! ṡ = V_s(s) ν,   A(s) ν̇ = F(s, ν),
//! ```
//!
//! V_s the rows of q̇ = V(q)ν for s, which must depend on s alone (otherwise the system in
//! (s, ν) is not closed, and omni says which row depends on what). A steady motion is a
//! relative equilibrium: V_s ν = 0 and F = 0, the other coordinates moving uniformly (steady
//! turning at a constant hitch angle). Linearized there (ν̇ = 0, so ∂A/∂s does not enter),
//!
//! ```text
//! diag(1, A) (δṡ, δν̇) = B (δs, δν),   B = [[∂(V_s ν)/∂s, V_s], [∂F/∂s, ∂F/∂ν]],
//! ```
//!
//! and the characteristic polynomial is det(μ·diag(1, A) − B), of degree k + m.
//!
//! A shape angle's value is given as an angle (`psi1 = 0`, `psi1 = p`) and enters through its
//! cosine and sine, computed exactly by the expression language; in the steady-motion solver
//! the cosine and sine are two unknowns `cos_psi1`, `sin_psi1` with cos² + sin² = 1.

use super::InputError;
use super::Linearization;
use super::{hurwitz_determinants, lienard_chipart, without_implied, AnalysisError};
use crate::algebra::Printer;
use crate::algebra::{Format, Matrix, Poly, RatFunc, Role, SymbolId, Symbols, Var};
use crate::mechanics::Equations;

/// The value of a shape coordinate at a point: its cosine and sine.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct ShapeValue {
    /// The coordinate.s symbol.
    pub coordinate: SymbolId,
    /// cos s at the point.
    pub cos: RatFunc,
    /// sin s at the point.
    pub sin: RatFunc,
}

/// The shape coordinates of a model: indices (into the coordinates) of those whose symbol or
/// trigonometric atoms appear in A or F, in the order of the coordinates.
pub fn shape_coordinates(eq: &Equations) -> Vec<usize> {
    let spec = &eq.spec;
    let m = spec.m();
    let mut used = vec![false; spec.n()];
    let mut mark = |e: &RatFunc| {
        for v in e.vars() {
            if v.role() == Role::Sqrt {
                continue;
            }
            if let Some(i) = spec.coordinates.iter().position(|&c| Some(c) == v.symbol()) {
                used[i] = true;
            }
        }
    };
    for i in 0..m {
        mark(&eq.rhs[i]);
        for j in 0..m {
            mark(&eq.mass_matrix[(i, j)]);
        }
    }
    (0..spec.n()).filter(|&i| used[i]).collect()
}

/// The shape coordinates, checked to give a closed system in (s, ν): each row of q̇ = V(q)ν
/// for a shape coordinate depends on shape coordinates only, and the shape coordinates enter
/// through their sines and cosines (angles), not as polynomials.
pub fn closed_shape(eq: &Equations) -> Result<Vec<usize>, AnalysisError> {
    let spec = &eq.spec;
    let shape = shape_coordinates(eq);
    let name = |i: usize| spec.symbols.get(spec.coordinates[i]).name.clone();
    let names: Vec<String> = shape.iter().map(|&i| name(i)).collect();
    let in_shape = |v: Var| {
        shape
            .iter()
            .any(|&i| Some(spec.coordinates[i]) == v.symbol())
    };
    let mut all = Vec::new();
    for i in 0..spec.m() {
        all.push(eq.rhs[i].clone());
        for j in 0..spec.m() {
            all.push(eq.mass_matrix[(i, j)].clone());
        }
    }
    for &i in &shape {
        all.push(spec.velocity_in_nu(i));
    }
    for e in &all {
        for v in e.vars() {
            if !spec.is_coordinate_var(v) {
                continue;
            }
            if !in_shape(v) {
                let row = shape
                    .iter()
                    .copied()
                    .find(|&i| {
                        spec.velocity_in_nu(i)
                            .contains_where(|w| w.symbol() == v.symbol())
                    })
                    .map(name)
                    .unwrap_or_default();
                return Err(AnalysisError::NotClosed {
                    shape: names,
                    row,
                    depends_on: spec.symbols.get_var(v).name.clone(),
                });
            }
            if matches!(v.role(), Role::Real | Role::NonZero) {
                return Err(AnalysisError::ShapeNotAnAngle {
                    coordinate: spec.symbols.get_var(v).name.clone(),
                });
            }
        }
    }
    Ok(shape)
}

/// Substitutes a shape coordinate's cosine and sine in an expression.
pub fn at_shape(e: &RatFunc, shape: &[ShapeValue]) -> RatFunc {
    if shape.is_empty() {
        return e.clone();
    }
    e.subs(&|v| {
        let s = shape.iter().find(|s| Some(s.coordinate) == v.symbol())?;
        match v.role() {
            Role::Cos => Some(s.cos.clone()),
            Role::Sin => Some(s.sin.clone()),
            _ => None,
        }
    })
    .expect("substituting polynomials in a polynomial cannot divide by zero")
}

/// Linearizes ṡ = V_s(s)ν, A(s)ν̇ = F(s, ν) at the point ν = `point`, s = `shape` (one value for
/// each shape coordinate, in the order of [`closed_shape`]; none when A and F are free of q),
/// after substituting `given` for parameters and inputs. The point must be a relative
/// equilibrium: V_s ν = 0 and F = 0 there.
pub fn linearize_state(
    eq: &Equations,
    symbols: Symbols,
    mu: Var,
    point: Vec<RatFunc>,
    shape: Vec<ShapeValue>,
    given: &dyn Fn(Var) -> Option<RatFunc>,
) -> Result<Linearization, AnalysisError> {
    super::error::bounded(|| linearize_state_unbounded(eq, symbols, mu, point, shape, given))
}

fn linearize_state_unbounded(
    eq: &Equations,
    symbols: Symbols,
    mu: Var,
    point: Vec<RatFunc>,
    shape: Vec<ShapeValue>,
    given: &dyn Fn(Var) -> Option<RatFunc>,
) -> Result<Linearization, AnalysisError> {
    let spec = &eq.spec;
    let coordinates = closed_shape(eq)?;
    if coordinates.len() != shape.len() {
        let missing = coordinates
            .iter()
            .map(|&i| spec.coordinates[i])
            .find(|c| !shape.iter().any(|s| s.coordinate == *c))
            .map(|c| spec.symbols.get(c).name.clone())
            .unwrap_or_default();
        return Err(AnalysisError::Point(InputError::Missing { name: missing }));
    }
    let at_point = |e: &RatFunc| {
        at_shape(e, &shape)
            .subs(&|v| {
                (0..spec.m())
                    .find(|&k| spec.nu(k) == v)
                    .map(|k| point[k].clone())
                    .or_else(|| given(v))
            })
            .ok_or_else(|| {
                AnalysisError::Point(InputError::DividesByZero {
                    what: "the point".into(),
                })
            })
    };
    let (k, m) = (coordinates.len(), spec.m());
    // The vector field's rows: ṡ = V_s ν, then F.
    let rows: Vec<RatFunc> = coordinates
        .iter()
        .map(|&i| spec.velocity_in_nu(i))
        .chain(eq.rhs.iter().cloned())
        .collect();
    let residual: Vec<RatFunc> = rows.iter().map(at_point).collect::<Result<_, _>>()?;
    if residual.iter().any(|r| !r.is_zero()) {
        let p = Printer::new(&symbols);
        return Err(AnalysisError::NotSteady {
            residual: residual.iter().map(|r| p.print(r, Format::Ascii)).collect(),
        });
    }
    let n = k + m;
    let mut jacobian = Matrix::zeros(n, n);
    for (a, row) in rows.iter().enumerate() {
        for (b, &i) in coordinates.iter().enumerate() {
            jacobian[(a, b)] = at_point(&row.diff_symbol(spec.coordinates[i]))?;
        }
        for b in 0..m {
            jacobian[(a, k + b)] = at_point(&row.diff_var(spec.nu(b)))?;
        }
    }
    let mut mass = Matrix::zeros(n, n);
    for i in 0..k {
        mass[(i, i)] = RatFunc::one();
    }
    for i in 0..m {
        for j in 0..m {
            mass[(k + i, k + j)] = at_point(&eq.mass_matrix[(i, j)])?;
        }
    }
    let det = Matrix::pencil_determinant(&mass, &jacobian, mu);
    let charpoly = det.numer().clone();
    // The coefficient of μⁿ is det A (up to the row scaling of the elimination).
    if charpoly.degree(mu) != Some(n as i32) {
        return Err(AnalysisError::SingularMass);
    }
    let zero_roots = charpoly.min_degree(mu).unwrap_or(0).max(0) as usize;
    let shifted = charpoly.mul_monomial(&crate::algebra::Monomial::var(mu, -(zero_roots as i32)));
    // The content in μ (gcd of the coefficients), removed when provably positive: it changes no
    // root and no sign condition. (The gcd works on nonnegative exponents: a unit monomial in
    // invertible symbols is set apart and restored.)
    let unit = Poly::monomial_inverse(&shifted.nonzero_monomial_content());
    let polynomial = shifted.mul_monomial(&unit);
    let content = polynomial
        .coefficients_in(mu)
        .iter()
        .fold(Poly::zero(), |g, (_, c)| crate::algebra::gcd(&g, c));
    let (positive_factor, reduced) = if !content.is_constant()
        && crate::algebra::sign::provably_positive(&RatFunc::from(content.clone()), &symbols)
    {
        let r = crate::algebra::div_exact(&polynomial, &content).expect("content divides");
        (content, r.mul_monomial(&Poly::monomial_inverse(&unit)))
    } else {
        (Poly::one(), shifted)
    };
    let hurwitz = hurwitz_determinants(&reduced, mu);
    let kernel_dimension = n - jacobian.rank();
    let moves_shape = jacobian
        .null_space()
        .iter()
        .any(|v| (0..k).any(|i| !v[i].is_zero()));
    let kernel_steady = if k == 0 {
        super::kernel::kernel_is_steady(eq, &symbols, &point, &jacobian, given)
    } else if moves_shape {
        true
    } else {
        // Every kernel direction is (0, w): the columns of ν hold them all (the rows of ṡ are
        // linear in ν, so they vanish along ν₀ + w with the kernel).
        let nu_columns = Matrix::from_fn(n, m, |a, b| jacobian[(a, k + b)].clone());
        super::kernel::kernel_is_steady(eq, &symbols, &point, &nu_columns, &|v| {
            given(v).or_else(|| {
                let s = shape.iter().find(|s| Some(s.coordinate) == v.symbol())?;
                match v.role() {
                    Role::Cos => Some(s.cos.clone()),
                    Role::Sin => Some(s.sin.clone()),
                    _ => None,
                }
            })
        })
    };
    let lc = lienard_chipart(&reduced, mu, &hurwitz, &symbols);
    let conditions = without_implied(lc.conditions, &symbols);
    Ok(Linearization {
        symbols,
        point,
        shape,
        jacobian,
        mu,
        charpoly,
        zero_roots,
        kernel_dimension,
        kernel_steady,
        reduced,
        positive_factor,
        hurwitz,
        conditions,
        violated: lc.violated,
        unstable: lc.unstable,
    })
}
