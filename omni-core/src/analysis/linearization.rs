//! The linearization A δν̇ = B δν at a steady motion given exactly, and its characteristic
//! polynomial with the zero roots that a manifold of equilibria explains set apart.

use super::fresh::fresh_symbol;
use super::input::{new_identifiers, pairs, parse_value, InputError};
use super::{shape, AnalysisError};
use crate::algebra::{Matrix, Poly, RatFunc, Sign, SymbolId, SymbolKind, Symbols, Var};
use crate::mechanics::Equations;

/// The linearization A δν̇ = B δν at a steady motion and its characteristic polynomial.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Linearization {
    /// The model's symbols, extended with the point's new symbols and μ.
    pub symbols: Symbols,
    /// The steady motion, ν_α as expressions.
    pub point: Vec<RatFunc>,
    /// The shape coordinates at the point (empty when A and F are free of q): the state is
    /// then (shape, ν), and `jacobian` and `charpoly` are those of ṡ = V_s ν, A ν̇ = F
    /// ([`shape`]).
    pub shape: Vec<shape::ShapeValue>,
    /// B = ∂F/∂ν at the point (∂(V_s ν, F)/∂(s, ν) with shape coordinates).
    pub jacobian: Matrix,
    /// The variable μ of the characteristic polynomial.
    pub mu: Var,
    /// det(μA − B) (its numerator; the denominator, free of μ, is dropped).
    pub charpoly: Poly,
    /// How many zero roots μ = 0 it has.
    pub zero_roots: usize,
    /// dim ker B: the zero roots that the tangent directions of a manifold of equilibria through
    /// the point account for (equal to `zero_roots` when every zero root comes from one).
    pub kernel_dimension: usize,
    /// Whether F vanishes on ν₀ + ker B, so that the kernel's zero roots are the tangents of a
    /// family of steady motions ([`kernel::kernel_is_steady`]); `false` makes a semisimple
    /// zero root a critical case too (the viscous sleigh at rest). With shape coordinates in the
    /// state, checked only when no kernel direction moves a shape coordinate (F depends on their
    /// sines and cosines, which a straight line in the angle does not keep polynomial); otherwise
    /// `true`, unchecked.
    pub kernel_steady: bool,
    /// det(μA − B) / (μ^zero_roots · positive_factor): the polynomial whose roots decide
    /// stability.
    pub reduced: Poly,
    /// The content of det(μA − B) in μ (a polynomial in the parameters), divided out when it is
    /// provably positive under the declared signs (1 otherwise).
    pub positive_factor: Poly,
    /// The Hurwitz determinants Δ₁ … Δₙ of the reduced polynomial, leading coefficient made
    /// the first.
    pub hurwitz: Vec<RatFunc>,
    /// The Liénard–Chipart conditions for the roots of the reduced polynomial to lie in the
    /// open left half-plane, each `expr > 0`, with provably positive monomial factors removed,
    /// provably true conditions left out, and conditions implied by the others
    /// ([`implied_by`]) left out.
    pub conditions: Vec<RatFunc>,
    /// Whether a condition is provably violated (≤ 0) under the declared signs: the roots
    /// are not all in the open left half-plane, so the linearization proves no asymptotic
    /// stability. With roots on the imaginary axis (a conservative system's neutral motions,
    /// a zero coefficient) that is not instability.
    pub violated: bool,
    /// Whether a coefficient of the reduced polynomial is provably negative (its leading one
    /// made positive): then a root has positive real part and the steady motion is unstable
    /// (Lyapunov's theorem on instability in the first approximation).
    pub unstable: bool,
}

impl Linearization {
    /// The zero roots that the kernel of B does not account for: the algebraic multiplicity
    /// of μ = 0 minus its geometric multiplicity dim ker B. When positive, the zero eigenvalue
    /// has a Jordan block: the linear approximation has solutions growing like a power of t
    /// (secular terms), so the linearization alone decides nothing — a critical case, never
    /// "no condition violated".
    pub fn jordan_zero_roots(&self) -> usize {
        self.zero_roots.saturating_sub(self.kernel_dimension)
    }

    /// Whether the linearization leaves stability undecided by a Jordan block at μ = 0.
    pub fn has_jordan_block(&self) -> bool {
        self.jordan_zero_roots() > 0
    }
}

/// Linearizes the reduced equations at `at`, written `"nu1 = 0, nu2 = v, nu3 = 0"`; names the
/// model does not know (such as `v`) become new real symbols.
pub fn linearize(eq: &Equations, at: &str) -> Result<Linearization, AnalysisError> {
    linearize_given(eq, at, "")
}

/// [`linearize`] after substituting `given` for parameters and inputs, written as `omni
/// steady` reads it (`"u3 = -rho*u1, lambda = 1/10"`: each a parameter or input of the model
/// in terms of the others and of numbers; the values of `--params` are such relations).
pub fn linearize_given(
    eq: &Equations,
    at: &str,
    given: &str,
) -> Result<Linearization, AnalysisError> {
    super::error::bounded(|| linearize_given_unbounded(eq, at, given))
}

fn linearize_given_unbounded(
    eq: &Equations,
    at: &str,
    given: &str,
) -> Result<Linearization, AnalysisError> {
    let spec = &eq.spec;
    let shape_coordinates = shape::closed_shape(eq)?;
    let mut symbols = spec.symbols.clone();
    let pairs = pairs(at).map_err(AnalysisError::Point)?;
    let is_shape = |name: &str| {
        shape_coordinates
            .iter()
            .position(|&i| spec.symbols.get(spec.coordinates[i]).name == name)
    };
    // The new symbols of the values (in an angle, `pi` is π).
    for (name, value) in &pairs {
        let ids = match is_shape(name) {
            Some(_) => super::input::new_angle_identifiers(value, &symbols),
            None => {
                super::input::refuse_pi(name, value, &symbols).map_err(AnalysisError::Point)?;
                new_identifiers(value, &symbols)
            }
        };
        for id in ids.map_err(AnalysisError::Point)? {
            symbols.add(&id, SymbolKind::Other, Sign::Real);
        }
    }
    // The state variables left free at the point (`v = v`): their symbols mean their values.
    let free: Vec<SymbolId> = pairs
        .iter()
        .filter(|(name, value)| name == value)
        .filter_map(|(name, _)| spec.symbols.id(name))
        .collect();
    let given = super::input::given_relations(given, &symbols, &|v| spec.is_parameter_var(v))
        .map_err(AnalysisError::Given)?;
    let mu_index = fresh_symbol(&mut symbols, "mu", Sign::Real);
    let mu = symbols.var(mu_index);
    let mut point: Vec<Option<RatFunc>> = vec![None; spec.m()];
    let mut shape_values: Vec<Option<shape::ShapeValue>> = vec![None; shape_coordinates.len()];
    for (name, value) in &pairs {
        if let Some(s) = is_shape(name) {
            let c = spec.coordinates[shape_coordinates[s]];
            let v = shape::angle_value(&symbols, c, name, value).map_err(AnalysisError::Point)?;
            shape_values[s] = Some(v);
            continue;
        }
        let k = spec
            .pseudovelocities
            .iter()
            .position(|&i| spec.symbols.get(i).name == *name)
            .ok_or_else(|| {
                AnalysisError::Point(InputError::NotAPseudovelocity { name: name.clone() })
            })?;
        let v = parse_value(name, value, &symbols, &free).map_err(AnalysisError::Point)?;
        point[k] = Some(v);
    }
    let missing = |id: SymbolId| {
        AnalysisError::Point(InputError::Missing {
            name: spec.symbols.get(id).name.clone(),
        })
    };
    let point: Vec<RatFunc> = point
        .into_iter()
        .enumerate()
        .map(|(k, p)| p.ok_or_else(|| missing(spec.pseudovelocities[k])))
        .collect::<Result<_, _>>()?;
    let shape_values: Vec<shape::ShapeValue> = shape_values
        .into_iter()
        .enumerate()
        .map(|(s, v)| v.ok_or_else(|| missing(spec.coordinates[shape_coordinates[s]])))
        .collect::<Result<_, _>>()?;
    let given_fn = |v: Var| super::input::given_value(&given, v);
    // The relations hold in the point's values too (nu2 = v*rho with rho given).
    let holds = |e: &RatFunc| {
        e.subs(&given_fn).ok_or_else(|| {
            AnalysisError::Given(InputError::DividesByZero {
                what: "a value of the point".into(),
            })
        })
    };
    let point = point.iter().map(holds).collect::<Result<Vec<_>, _>>()?;
    let shape_values = shape_values
        .into_iter()
        .map(|v| {
            Ok(shape::ShapeValue {
                cos: holds(&v.cos)?,
                sin: holds(&v.sin)?,
                ..v
            })
        })
        .collect::<Result<Vec<_>, AnalysisError>>()?;
    shape::linearize_state(eq, symbols, mu, point, shape_values, &given_fn)
}

/// Linearizes the reduced equations at an exact point ν = `point` (expressions over
/// `symbols`, which extends the model's table and holds μ), after substituting `given` for
/// parameters and inputs (a relation such as u₃ = −ρu₁, or a family's input as a function of
/// its parameter). The point must be steady under the substitution. When A and F depend on
/// shape coordinates their values are needed: [`shape::linearize_state`].
pub fn linearize_point(
    eq: &Equations,
    symbols: Symbols,
    mu: Var,
    point: Vec<RatFunc>,
    given: &dyn Fn(Var) -> Option<RatFunc>,
) -> Result<Linearization, AnalysisError> {
    shape::linearize_state(eq, symbols, mu, point, Vec::new(), given)
}
