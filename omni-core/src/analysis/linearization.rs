//! The linearization A δν̇ = B δν at a steady motion given exactly, and its characteristic
//! polynomial with the zero roots that a manifold of equilibria explains set apart.

use super::InputError;
use super::{shape, AnalysisError};
use crate::algebra::sign::provably_nonpositive;
use crate::algebra::{Format, Matrix, Poly, Printer, RatFunc, Role, Sign, Symbols, Var};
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

/// A point of the reduced state, typed: where [`linearize_at`] linearizes. The command line's
/// form (`--at`, `--params`) is read into one by [`crate::front::point::read_point`].
#[derive(Clone, PartialEq, Debug)]
pub struct Point {
    /// The model's symbols, extended with the point's new ones and μ.
    pub symbols: Symbols,
    /// μ, the variable of the characteristic polynomial (a symbol of `symbols`).
    pub mu: Var,
    /// ν at the point, one expression over `symbols` per pseudovelocity.
    pub velocities: Vec<RatFunc>,
    /// The value of each shape coordinate, in the order of [`shape::closed_shape`] (none when A
    /// and F are free of the coordinates).
    pub shape: Vec<shape::ShapeValue>,
    /// Relations substituted for parameters and inputs (symbol, expression in the others),
    /// in the point's values too.
    pub given: Vec<(Var, RatFunc)>,
}

/// The value a symbol's variable (or its sine, cosine) takes under given relations.
pub(crate) fn given_value(given: &[(Var, RatFunc)], v: Var) -> Option<RatFunc> {
    given
        .iter()
        .find(|(g, _)| g.same_symbol(v))
        .map(|(_, e)| e.clone())
}

/// The refusal of a typed point or problem (`what`) whose parts do not fit the model, and why.
pub(crate) fn not_fitting(what: &str, why: &str) -> AnalysisError {
    AnalysisError::Point(InputError::Expression {
        name: what.into(),
        message: why.into(),
    })
}

/// Refuses typed relations that would make an analysis wrong: a relation for a symbol that is
/// not a parameter or an input (`is_param`), a value in anything else, a value in a given
/// symbol (circular: every relation is substituted in the others), or a value against the
/// declared sign of its symbol — what the reader of the text refuses too.
pub(crate) fn check_given(
    symbols: &Symbols,
    given: &[(Var, RatFunc)],
    is_param: &dyn Fn(Var) -> bool,
) -> Result<(), AnalysisError> {
    let refuse = |e: InputError| Err(AnalysisError::Given(e));
    let printer = Printer::new(symbols);
    for (v, e) in given {
        let value = || printer.print(e, Format::Ascii);
        if !matches!(v.role(), Role::Real | Role::NonZero) || !is_param(*v) {
            let name = printer.print(&RatFunc::var(*v), Format::Ascii);
            return refuse(InputError::NotAParameter { name });
        }
        let name = symbols.get_var(*v).name.clone();
        if e.contains_where(|x| !is_param(x)) {
            return refuse(InputError::NotParametersOnly {
                name,
                value: value(),
            });
        }
        if given
            .iter()
            .any(|(g, _)| e.contains_where(|x| x.same_symbol(*g)))
        {
            return refuse(InputError::Circular { name });
        }
        let sign = symbols.get_var(*v).sign;
        let wrong = match sign {
            Sign::Positive => provably_nonpositive(e, symbols),
            Sign::NonZero => e.is_zero(),
            Sign::Real => false,
        };
        if wrong {
            return refuse(InputError::ContradictsSign {
                name,
                value: value(),
                sign,
            });
        }
    }
    Ok(())
}

/// A value of a typed point that would give the state two meanings, described: a
/// pseudovelocity in a value is allowed only when its own value is itself (left free, as
/// `--at "v = v"` writes it), a coordinate's sine or cosine only in the value of that shape
/// coordinate when it is left free.
fn state_in_values(eq: &Equations, point: &Point) -> Option<String> {
    let spec = &eq.spec;
    let free_nu = |k: usize| point.velocities[k] == RatFunc::var(spec.nu(k));
    let name = |v: Var| point.symbols.get_var(v).name.clone();
    let pseudovelocity = |v: Var| (0..spec.m()).find(|&k| spec.nu(k).same_symbol(v));
    let free_shape = |c| {
        point.shape.iter().any(|s| {
            s.coordinate == c
                && s.cos == RatFunc::var(Var::cos(c))
                && s.sin == RatFunc::var(Var::sin(c))
        })
    };
    for e in &point.velocities {
        for v in e.vars() {
            if let Some(k) = pseudovelocity(v).filter(|&k| !free_nu(k)) {
                return Some(format!(
                    "a value is written in `{}`, which has a value of its own",
                    name(spec.nu(k))
                ));
            }
            if v.symbol()
                .is_some_and(|c| spec.coordinates.contains(&c) && !free_shape(c))
            {
                return Some(format!(
                    "a pseudovelocity's value is written in `{}`",
                    name(v)
                ));
            }
        }
    }
    for s in &point.shape {
        for v in s.cos.vars().into_iter().chain(s.sin.vars()) {
            let other_coordinate = v.symbol().is_some_and(|c| {
                spec.coordinates.contains(&c) && (c != s.coordinate || !free_shape(c))
            });
            if pseudovelocity(v).is_some() || other_coordinate {
                return Some(format!(
                    "the angle of `{}` is written in `{}`",
                    point.symbols.get(s.coordinate).name,
                    name(v)
                ));
            }
        }
    }
    None
}

/// Linearizes the reduced equations at `at`, written `"nu1 = 0, nu2 = v, nu3 = 0"`; names the
/// model does not know (such as `v`) become new real symbols.
pub fn linearize(eq: &Equations, at: &str) -> Result<Linearization, AnalysisError> {
    linearize_given(eq, at, "")
}

/// [`linearize`] after substituting `given` for parameters and inputs, written as `omni
/// steady` reads it (`"u3 = -rho*u1, lambda = 1/10"`: each a parameter or input of the model
/// in terms of the others and of numbers; the values of `--params` are such relations). The
/// text is read by [`crate::front::point::read_point`] into the point [`linearize_at`] takes.
pub fn linearize_given(
    eq: &Equations,
    at: &str,
    given: &str,
) -> Result<Linearization, AnalysisError> {
    super::error::bounded(|| {
        linearize_at_unbounded(eq, crate::front::point::read_point(eq, at, given)?)
    })
}

/// Linearizes the reduced equations at a typed point ([`Point`]).
///
/// # Errors
/// As [`linearize_given`]; a point whose parts do not fit the model (not one value per
/// pseudovelocity, a relation for a symbol that is not a parameter or an input, μ not a
/// symbol of its table) is refused as a point or as given relations that cannot be read.
pub fn linearize_at(eq: &Equations, point: Point) -> Result<Linearization, AnalysisError> {
    super::error::bounded(|| linearize_at_unbounded(eq, point))
}

fn linearize_at_unbounded(eq: &Equations, point: Point) -> Result<Linearization, AnalysisError> {
    let spec = &eq.spec;
    let not_fitting = |why: &str| not_fitting("the point", why);
    if point.velocities.len() != spec.m() {
        return Err(not_fitting("it has not one value per pseudovelocity"));
    }
    // μ is a new symbol of the point's table, in none of its values.
    let mu_ok = point.mu.symbol().is_some_and(|s| {
        (spec.symbols.len()..point.symbols.len()).contains(&s.index())
            && point.symbols.var(s) == point.mu
    });
    let values = point
        .velocities
        .iter()
        .chain(point.given.iter().map(|(_, e)| e));
    let shape_values = point.shape.iter().flat_map(|s| [&s.cos, &s.sin]);
    if !mu_ok || values.chain(shape_values).any(|e| e.contains(point.mu)) {
        return Err(not_fitting(
            "its μ is not a new symbol of its table, apart from its values",
        ));
    }
    check_given(&point.symbols, &point.given, &|v| spec.is_parameter_var(v))?;
    if let Some(what) = state_in_values(eq, &point) {
        return Err(not_fitting(&what));
    }
    let given_fn = |v: Var| given_value(&point.given, v);
    // The relations hold in the point's values too (nu2 = v*rho with rho given).
    let holds = |e: &RatFunc| {
        e.subs(&given_fn).ok_or_else(|| {
            AnalysisError::Given(InputError::DividesByZero {
                what: "a value of the point".into(),
            })
        })
    };
    let velocities = point
        .velocities
        .iter()
        .map(holds)
        .collect::<Result<Vec<_>, _>>()?;
    let shape_values = point
        .shape
        .iter()
        .map(|v| {
            Ok(shape::ShapeValue {
                cos: holds(&v.cos)?,
                sin: holds(&v.sin)?,
                coordinate: v.coordinate,
            })
        })
        .collect::<Result<Vec<_>, AnalysisError>>()?;
    shape::linearize_state(
        eq,
        point.symbols,
        point.mu,
        velocities,
        shape_values,
        &given_fn,
    )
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
