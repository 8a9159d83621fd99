//! Tatarinov's equations in their general form (the paper's §1, after [2, 3]):
//!
//! ```text
//! d/dt ∂L*/∂ν_α + {P_α, L*} = Σ_β ν_β {P_α, P_β}*,
//! ```
//!
//! with L*(q, ν) = L(q, V(q)ν), P_α = Σ_i p_i V_iα(q), {·,·} the canonical Poisson bracket over
//! formal (q, p) and * the evaluation on p = ∂L/∂q̇ at q̇ = V(q)ν. Writing
//! d/dt ∂L*/∂ν_α = Σ_β A_αβ ν̇_β + Σ_i (Vν)_i ∂²L*/∂q_i∂ν_α gives A ν̇ = F.

use super::constraints::{self, ConstraintStructure};
use super::integrals::{self, FirstIntegral, InvariantMeasure};
use super::spec::ModelSpec;
use crate::algebra::{budget, Budget, Matrix, Poly, RatFunc, TooLarge, Var};
use std::fmt;
use std::sync::OnceLock;

/// The exact equations of motion of a model and everything derived on the way, built by
/// [`derive`] and read through one accessor per part.
///
/// [`derive`] forms what every use needs (L*, A, the brackets, F, ν̇ when it fits, the
/// energy); the first integrals, the invariant measure and the structure of the constraints
/// are derived on first request and cached, outside any work budget of the caller
/// ([`crate::algebra::budget::outside`]), so their value never depends on who asked first.
/// Equality and `Debug` read them through their accessors.
#[derive(Clone)]
pub struct Equations {
    /// The model. See [`Equations::spec`].
    pub(crate) spec: ModelSpec,
    /// L*. See [`Equations::lagrangian`].
    pub(crate) lagrangian: RatFunc,
    /// p_i*. See [`Equations::momenta`].
    pub(crate) momenta: Vec<RatFunc>,
    /// P_α. See [`Equations::p_functions`].
    pub(crate) p_functions: Vec<RatFunc>,
    /// {P_α, P_β}. See [`Equations::brackets`].
    pub(crate) brackets: Matrix,
    /// {P_α, P_β}*. See [`Equations::brackets_star`].
    pub(crate) brackets_star: Matrix,
    /// {P_α, L*}. See [`Equations::lagrangian_brackets`].
    pub(crate) lagrangian_brackets: Vec<RatFunc>,
    /// Q_α. See [`Equations::generalized_forces`].
    pub(crate) generalized_forces: Vec<RatFunc>,
    /// A, normalized. See [`Equations::mass_matrix`].
    pub(crate) mass_matrix: Matrix,
    /// F, normalized, in the declared time scale. See [`Equations::rhs`].
    pub(crate) rhs: Vec<RatFunc>,
    /// ν̇ = A⁻¹F, or why it was not formed. See [`Equations::acceleration`].
    pub(crate) acceleration: Result<Vec<RatFunc>, AccelerationOmitted>,
    /// ν̇ as (N, D), when formed. See [`Equations::acceleration_common`].
    pub(crate) acceleration_common: Option<(Vec<Poly>, Poly)>,
    /// The Jacobi integral. See [`Equations::energy`].
    pub(crate) energy: RatFunc,
    /// Proved first integrals, on first request. See [`Equations::first_integrals`].
    first_integrals: OnceLock<Vec<FirstIntegral>>,
    /// The invariant measure, if any, on first request. See [`Equations::invariant_measure`].
    invariant_measure: OnceLock<Option<InvariantMeasure>>,
    /// Integrable combinations and the rank, on first request. See [`Equations::constraints`].
    constraints: OnceLock<ConstraintStructure>,
}

impl PartialEq for Equations {
    fn eq(&self, o: &Self) -> bool {
        self.spec == o.spec
            && self.lagrangian == o.lagrangian
            && self.momenta == o.momenta
            && self.p_functions == o.p_functions
            && self.brackets == o.brackets
            && self.brackets_star == o.brackets_star
            && self.lagrangian_brackets == o.lagrangian_brackets
            && self.generalized_forces == o.generalized_forces
            && self.mass_matrix == o.mass_matrix
            && self.rhs == o.rhs
            && self.acceleration == o.acceleration
            && self.acceleration_common == o.acceleration_common
            && self.energy == o.energy
            && self.first_integrals() == o.first_integrals()
            && self.invariant_measure() == o.invariant_measure()
            && self.constraints() == o.constraints()
    }
}

impl Eq for Equations {}

impl fmt::Debug for Equations {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Equations")
            .field("spec", &self.spec)
            .field("lagrangian", &self.lagrangian)
            .field("momenta", &self.momenta)
            .field("p_functions", &self.p_functions)
            .field("brackets", &self.brackets)
            .field("brackets_star", &self.brackets_star)
            .field("lagrangian_brackets", &self.lagrangian_brackets)
            .field("generalized_forces", &self.generalized_forces)
            .field("mass_matrix", &self.mass_matrix)
            .field("rhs", &self.rhs)
            .field("acceleration", &self.acceleration)
            .field("acceleration_common", &self.acceleration_common)
            .field("energy", &self.energy)
            .field("first_integrals", &self.first_integrals())
            .field("invariant_measure", &self.invariant_measure())
            .field("constraints", &self.constraints())
            .finish()
    }
}

/// The bound on the canonical form of ν̇ = A⁻¹F ([`RatFunc::new_within`]): about 50 times
/// what the sleigh with two trailers needs (75 000 term products, 24 000 terms), and a few
/// hundred megabytes at most (a product's terms are allocated at once), well under what one
/// more trailer asks (docs/benchmarks.md).
pub const ACCELERATION_BUDGET: Budget = Budget {
    products: 4_000_000,
    terms: 1_000_000,
    limbs: u64::MAX,
    gcd_work: u64::MAX,
};

/// The bound on Cramer's rule for ν̇ = A⁻¹F ([`Matrix::solve_common_within`]), in term
/// products: the train with two trailers needs about 2·10⁴, the train with three 4·10⁵ (1.7 s
/// in release, for numerators of 8 000 terms that nothing in the derivation needs).
pub const CRAMER_WORK: u64 = 200_000;

/// Why ν̇ = A⁻¹F was not formed explicitly. A, F and everything else of the derivation are
/// there: the linearization needs only A and F, and the first integrals are proved without
/// A⁻¹ ([`Equations::time_derivative`]).
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum AccelerationOmitted {
    /// Cramer's rule over det A would pass [`CRAMER_WORK`] term products.
    Cramer {
        /// Terms of det A's numerator.
        determinant_terms: usize,
        /// Terms of the largest component of F's numerator.
        rhs_terms: usize,
    },
    /// The canonical form of ν̇ is out of reach: det A has sines, and rationalizing it by
    /// conjugates passes [`ACCELERATION_BUDGET`].
    Canonical {
        /// Terms of det A (the denominator of Cramer's rule, before the rationalization).
        denominator_terms: usize,
        /// What the refused rationalization step would have formed.
        refused: String,
    },
}

impl fmt::Display for AccelerationOmitted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AccelerationOmitted::Cramer {
                determinant_terms,
                rhs_terms,
            } => write!(
                f,
                "ν̇ = A⁻¹F not formed: Cramer's rule over det A ({determinant_terms} terms) with F \
                 (up to {rhs_terms} terms) passes {CRAMER_WORK} term products"
            ),
            AccelerationOmitted::Canonical {
                denominator_terms,
                refused,
            } => write!(
                f,
                "ν̇ = A⁻¹F not formed: det A ({denominator_terms} terms) has sines, and its \
                 denominator free of sines (the product of det A's conjugates under sin ↦ −sin) \
                 would pass {refused}"
            ),
        }
    }
}

/// Why a derivation failed.
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum DeriveError {
    /// A quantity holds a symbol its place does not allow (a spec not built by the front end,
    /// which refuses it where it is written).
    OutOfScope(crate::mechanics::spec::ScopeViolation),
    /// det A = 0 identically.
    SingularMassMatrix,
    /// A leading principal minor of A is provably not positive.
    NotPositiveDefinite {
        /// Order of the minor.
        order: usize,
        /// The minor, ASCII form.
        minor: String,
    },
}

impl fmt::Display for DeriveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DeriveError::OutOfScope(v) => write!(f, "{v}"),
            DeriveError::SingularMassMatrix => write!(
                f,
                "the mass matrix A = ∂²L*/∂ν² is singular (det A = 0): the kinetic energy does \
                 not depend on every pseudovelocity; check the kinetic energy and the map"
            ),
            DeriveError::NotPositiveDefinite { order, minor } => write!(
                f,
                "the mass matrix is not positive definite: its leading minor of order {order} is \
                 `{minor}`, which is not positive under the declared signs"
            ),
        }
    }
}

impl std::error::Error for DeriveError {}

/// The canonical Poisson bracket {f, g} = Σ_i ∂f/∂q_i ∂g/∂p_i − ∂f/∂p_i ∂g/∂q_i.
pub fn poisson(spec: &ModelSpec, f: &RatFunc, g: &RatFunc) -> RatFunc {
    let mut acc = RatFunc::zero();
    for i in 0..spec.n() {
        let qi = spec.coordinates[i];
        let pi = spec.p(i);
        let fp = f.diff_var(pi);
        let gp = g.diff_var(pi);
        if !gp.is_zero() {
            let fq = f.diff_symbol(qi);
            if !fq.is_zero() {
                acc = &acc + &(&fq * &gp);
            }
        }
        if !fp.is_zero() {
            let gq = g.diff_symbol(qi);
            if !gq.is_zero() {
                acc = &acc - &(&fp * &gq);
            }
        }
    }
    acc
}

/// Substitutes q̇ = V(q)ν.
pub fn on_constraints(spec: &ModelSpec, e: &RatFunc, qdot: &[RatFunc]) -> RatFunc {
    let vel: Vec<Var> = (0..spec.n()).map(|i| spec.qdot(i)).collect();
    e.subs(&|v| vel.iter().position(|&w| w == v).map(|i| qdot[i].clone()))
        .expect("substituting polynomials cannot divide by zero")
}

/// The forces on the pseudovelocities Q_α(q, ν) from a spec and q̇ = V(q)ν, in physical time.
pub type PseudovelocityForces = fn(&ModelSpec, &[RatFunc]) -> Vec<RatFunc>;

/// Derives the equations of motion by Tatarinov's method.
pub fn derive(spec: &ModelSpec) -> Result<Equations, DeriveError> {
    derive_with_forces(spec, generalized_forces)
}

/// [`derive`] with the generalized forces computed by `forces` instead of
/// [`generalized_forces`]: the hook by which a test shows that the cross-check with the
/// multiplier method ([`super::lagrange`]) sees a wrong force.
pub fn derive_with_forces(
    spec: &ModelSpec,
    forces: PseudovelocityForces,
) -> Result<Equations, DeriveError> {
    if let Some(v) = spec.scope_violation() {
        return Err(DeriveError::OutOfScope(v));
    }
    let (n, m) = (spec.n(), spec.m());
    let qdot: Vec<RatFunc> = (0..n).map(|i| spec.velocity_in_nu(i)).collect();
    let lag = &spec.kinetic_energy - &spec.potential_energy;
    let lstar = on_constraints(spec, &lag, &qdot);
    let norm = &spec.normalization;

    let dl_dnu: Vec<RatFunc> = (0..m).map(|a| lstar.diff_var(spec.nu(a))).collect();
    let a_raw = Matrix::from_fn(m, m, |a, b| dl_dnu[a].diff_var(spec.nu(b)));
    let mass_matrix = a_raw.map(|e| e / norm);
    check_mass_matrix(spec, &mass_matrix)?;

    let momenta: Vec<RatFunc> = (0..n)
        .map(|i| on_constraints(spec, &lag.diff_var(spec.qdot(i)), &qdot))
        .collect();
    let p_functions: Vec<RatFunc> = (0..m)
        .map(|a| {
            let mut acc = RatFunc::zero();
            for i in 0..n {
                let v = &spec.map[(i, a)];
                if !v.is_zero() {
                    acc = &acc + &(v * &RatFunc::var(spec.p(i)));
                }
            }
            acc
        })
        .collect();
    let mut brackets = Matrix::zeros(m, m);
    for a in 0..m {
        for b in a + 1..m {
            let br = poisson(spec, &p_functions[a], &p_functions[b]);
            brackets[(b, a)] = -&br;
            brackets[(a, b)] = br;
        }
    }
    let pvars: Vec<Var> = (0..n).map(|i| spec.p(i)).collect();
    let star = |e: &RatFunc| {
        e.subs(&|v| {
            pvars
                .iter()
                .position(|&w| w == v)
                .map(|i| momenta[i].clone())
        })
        .expect("substituting polynomials cannot divide by zero")
    };
    let brackets_star = brackets.map(star);
    let lagrangian_brackets: Vec<RatFunc> = p_functions
        .iter()
        .map(|pa| poisson(spec, pa, &lstar))
        .collect();

    let generalized_forces = forces(spec, &qdot);
    let rhs_raw: Vec<RatFunc> = (0..m)
        .map(|a| {
            let mut f = &generalized_forces[a] - &lagrangian_brackets[a];
            for b in 0..m {
                let br = &brackets_star[(a, b)];
                if !br.is_zero() {
                    f = &f + &(&RatFunc::var(spec.nu(b)) * br);
                }
            }
            // Move the q-dependent part of d/dt ∂L*/∂ν_α to the right-hand side.
            for i in 0..n {
                if !qdot[i].is_zero() {
                    let d = dl_dnu[a].diff_symbol(spec.coordinates[i]);
                    if !d.is_zero() {
                        f = &f - &(&qdot[i] * &d);
                    }
                }
            }
            f
        })
        .collect();
    // Divided by the normalization, then stated in the declared time scale and input
    // combinations.
    let rhs: Vec<RatFunc> = rhs_raw
        .iter()
        .map(|e| spec.rescale_rhs(&(e / norm)))
        .collect();
    let (acceleration_common, acceleration) = accelerations(&mass_matrix, &rhs)?;

    let mut energy = RatFunc::zero();
    for i in 0..n {
        energy = &energy + &(&qdot[i] * &momenta[i]);
    }
    let energy = spec.rescale(&(&energy - &lstar));

    Ok(Equations {
        spec: spec.clone(),
        lagrangian: lstar,
        momenta,
        p_functions,
        brackets,
        brackets_star,
        lagrangian_brackets,
        generalized_forces,
        mass_matrix,
        rhs,
        acceleration,
        acceleration_common,
        energy,
        first_integrals: OnceLock::new(),
        invariant_measure: OnceLock::new(),
        constraints: OnceLock::new(),
    })
}

/// ν̇ = A⁻¹F over Cramer's common denominator and in its canonical form, each formed within
/// its bound ([`CRAMER_WORK`], [`ACCELERATION_BUDGET`]) or omitted with the reason.
type Accelerations = (
    Option<(Vec<Poly>, Poly)>,
    Result<Vec<RatFunc>, AccelerationOmitted>,
);

/// [`Accelerations`] of A ν̇ = F; an error only when A is singular.
fn accelerations(a: &Matrix, rhs: &[RatFunc]) -> Result<Accelerations, DeriveError> {
    let mut work = CRAMER_WORK;
    let (nums, den) = match a.solve_common_within(rhs, &mut work) {
        Ok(Some(cramer)) => cramer,
        Ok(None) => return Err(DeriveError::SingularMassMatrix),
        Err(_) => {
            let omitted = AccelerationOmitted::Cramer {
                determinant_terms: a.determinant().numer().len(),
                rhs_terms: rhs.iter().map(|f| f.numer().len()).max().unwrap_or(0),
            };
            return Ok((None, Err(omitted)));
        }
    };
    // The canonical form of ν̇ has a denominator free of sines: when det A has sines (a train
    // with two or more trailers: sin ψᵢ sin ψⱼ terms), it is rationalized by conjugates, each
    // doubling its degree. Bounded, so that a model whose canonical ν̇ is out of reach keeps
    // the rest of its derivation instead of exhausting the memory.
    let canonical = nums
        .iter()
        .map(|n| {
            RatFunc::new_within(n.clone(), den.clone(), ACCELERATION_BUDGET).map_err(|e| {
                AccelerationOmitted::Canonical {
                    denominator_terms: den.len(),
                    refused: match e {
                        TooLarge::Products(p) => format!("{p} term products"),
                        TooLarge::Terms(t) => format!("{t} terms"),
                        TooLarge::Limbs(l) => format!("{l} limb products"),
                        TooLarge::Gcd => {
                            "the modular gcd's bounds in a gcd of its normal form".into()
                        }
                        TooLarge::Zero => "a division by zero".into(),
                    },
                }
            })
        })
        .collect();
    Ok((Some((nums, den)), canonical))
}

/// Q_α = ∂Φ/∂ν_α + Σ_i F_i(q, V(q)ν) V_iα, the forces acting on the pseudovelocities.
pub fn generalized_forces(spec: &ModelSpec, qdot: &[RatFunc]) -> Vec<RatFunc> {
    let forces: Vec<RatFunc> = spec
        .forces
        .iter()
        .map(|f| on_constraints(spec, f, qdot))
        .collect();
    (0..spec.m())
        .map(|a| {
            let mut q = spec.dissipation.diff_var(spec.nu(a));
            for (i, f) in forces.iter().enumerate() {
                let v = &spec.map[(i, a)];
                if !f.is_zero() && !v.is_zero() {
                    q = &q + &(f * v);
                }
            }
            q
        })
        .collect()
}

fn check_mass_matrix(spec: &ModelSpec, a: &Matrix) -> Result<(), DeriveError> {
    let m = a.nrows();
    let det = a.determinant();
    if det.is_zero() {
        return Err(DeriveError::SingularMassMatrix);
    }
    for k in 1..=m {
        // The minor of order m is the determinant just computed.
        let minor = if k == m {
            det.clone()
        } else {
            a.leading_minor(k)
        };
        if crate::algebra::sign::provably_nonpositive(&minor, &spec.symbols) {
            return Err(DeriveError::NotPositiveDefinite {
                order: k,
                minor: crate::algebra::Printer::new(&spec.symbols)
                    .print(&minor, crate::algebra::Format::Ascii),
            });
        }
    }
    Ok(())
}

impl Equations {
    /// The model.
    pub fn spec(&self) -> &ModelSpec {
        &self.spec
    }

    /// L*(q, ν) = L(q, V(q)ν), not normalized.
    pub fn lagrangian(&self) -> &RatFunc {
        &self.lagrangian
    }

    /// p_i* = ∂L/∂q̇_i at q̇ = V(q)ν.
    pub fn momenta(&self) -> &[RatFunc] {
        &self.momenta
    }

    /// P_α = Σ_i p_i V_iα(q), in the formal momenta.
    pub fn p_functions(&self) -> &[RatFunc] {
        &self.p_functions
    }

    /// Formal brackets {P_α, P_β}.
    pub fn brackets(&self) -> &Matrix {
        &self.brackets
    }

    /// Starred brackets {P_α, P_β}*.
    pub fn brackets_star(&self) -> &Matrix {
        &self.brackets_star
    }

    /// {P_α, L*}.
    pub fn lagrangian_brackets(&self) -> &[RatFunc] {
        &self.lagrangian_brackets
    }

    /// The generalized forces on the pseudovelocities, Q_α = ∂Φ/∂ν_α + Σ_i F_i V_iα (not
    /// normalized; part of F).
    pub fn generalized_forces(&self) -> &[RatFunc] {
        &self.generalized_forces
    }

    /// The mass matrix A = ∂²L*/∂ν², divided by the normalization.
    pub fn mass_matrix(&self) -> &Matrix {
        &self.mass_matrix
    }

    /// The right-hand side F of A ν̇ = F, divided by the normalization, in the declared time
    /// scale and input combinations (ν̇ then means dν̃/dτ; see [`ModelSpec::time_scale`]).
    /// The intermediates above (L*, momenta, brackets, forces) stay in physical time.
    pub fn rhs(&self) -> &[RatFunc] {
        &self.rhs
    }

    /// ν̇ = A⁻¹F in its canonical form (denominators free of sines), `None` when it was not
    /// formed ([`Equations::acceleration_omitted`] says why).
    pub fn acceleration(&self) -> Option<&[RatFunc]> {
        self.acceleration.as_deref().ok()
    }

    /// Why ν̇ = A⁻¹F was not formed, `None` when it was.
    pub fn acceleration_omitted(&self) -> Option<&AccelerationOmitted> {
        self.acceleration.as_ref().err()
    }

    /// ν̇ over one common denominator, `(N, D)` with ν̇_k = N_k / D (not reduced): the form
    /// the exact time derivatives use. D is the determinant of the row-scaled system A ν̇ = F
    /// (Cramer's rule) and may have sines, which the canonical denominators of
    /// [`Equations::acceleration`] never have. `None` past [`CRAMER_WORK`].
    pub fn acceleration_common(&self) -> Option<(&[Poly], &Poly)> {
        self.acceleration_common
            .as_ref()
            .map(|(n, d)| (n.as_slice(), d))
    }

    /// The energy (Jacobi integral) Σ q̇ ∂L/∂q̇ − L at q̇ = V(q)ν, not normalized (in the
    /// rescaled pseudovelocities when a time scale is declared: E(q, sν̃)).
    pub fn energy(&self) -> &RatFunc {
        &self.energy
    }

    /// First integrals proved along the equations (derived on first request).
    pub fn first_integrals(&self) -> &[FirstIntegral] {
        self.first_integrals
            .get_or_init(|| budget::outside(|| integrals::first_integrals(self)))
    }

    /// An invariant measure ∏|ν_k|^{a_k} dν, when the reduced system admits one (derived on
    /// first request).
    pub fn invariant_measure(&self) -> Option<&InvariantMeasure> {
        self.invariant_measure
            .get_or_init(|| budget::outside(|| integrals::invariant_measure(self)))
            .as_ref()
    }

    /// Integrable combinations of the constraints and the nonholonomic rank (derived on first
    /// request).
    pub fn constraints(&self) -> &ConstraintStructure {
        self.constraints
            .get_or_init(|| budget::outside(|| constraints::analyze(&self.spec)))
    }

    /// d/dt of a function of (q, ν) along the equations: ∇_ν f · A⁻¹F + ∇_q f · V(q)ν.
    ///
    /// The first way that applies: without A⁻¹ when ∇_ν f = A w for w = s²·norm·ν (the
    /// energy's gradient, s the time scale and norm the normalization; see
    /// [`Equations::time_derivative_along`]); over Cramer's common denominator of ν̇,
    /// accumulated and reduced once, when ∇_ν f and ∇_q f · V(q)ν are polynomials; with the
    /// canonical ν̇. `None` when none applies: ν̇ was not formed
    /// ([`Equations::acceleration_omitted`]) and no witness is known.
    pub fn time_derivative(&self, f: &RatFunc) -> Option<RatFunc> {
        let spec = &self.spec;
        let grads: Vec<RatFunc> = (0..spec.m()).map(|a| f.diff_var(spec.nu(a))).collect();
        let scale = &(&spec.time_scale * &spec.time_scale) * &spec.normalization;
        let energy_witness: Vec<RatFunc> = (0..spec.m())
            .map(|a| &scale * &RatFunc::var(spec.nu(a)))
            .collect();
        if let Some(d) = self.along(f, &grads, &energy_witness) {
            return Some(d);
        }
        let q_part = self.q_part(f);
        if let Some((nums, den)) = &self.acceleration_common {
            if grads.iter().all(|g| g.denom().is_one()) && q_part.denom().is_one() {
                // Σ_a ∂f/∂ν_a N_a + D (∇_q f · Vν), over D.
                let mut num = q_part.numer() * den;
                for (g, n) in grads.iter().zip(nums) {
                    if !g.is_zero() && !n.is_zero() {
                        num = &num + &(g.numer() * n);
                    }
                }
                return Some(RatFunc::new(num, den.clone()));
            }
        }
        let acceleration = self.acceleration.as_ref().ok()?;
        let mut acc = q_part;
        for (g, a) in grads.iter().zip(acceleration) {
            if !g.is_zero() {
                acc = &acc + &(g * a);
            }
        }
        Some(acc)
    }

    /// d/dt of f along the equations given a witness w with A w = ∇_ν f, checked exactly:
    /// ∇_q f · V(q)ν + w · F, with no A⁻¹ (A is symmetric, so ∇_ν f · A⁻¹F = wᵀA A⁻¹F = w · F).
    /// For a linear integral Σ c_k ∂L*/∂ν_k the witness is norm·c, for the energy
    /// s²·norm·ν. `None` when A w ≠ ∇_ν f.
    pub fn time_derivative_along(&self, f: &RatFunc, w: &[RatFunc]) -> Option<RatFunc> {
        let spec = &self.spec;
        let grads: Vec<RatFunc> = (0..spec.m()).map(|a| f.diff_var(spec.nu(a))).collect();
        self.along(f, &grads, w)
    }

    /// [`Equations::time_derivative_along`] with ∇_ν f computed.
    fn along(&self, f: &RatFunc, grads: &[RatFunc], w: &[RatFunc]) -> Option<RatFunc> {
        let m = self.spec.m();
        if w.len() != m {
            return None;
        }
        for (a, g) in grads.iter().enumerate() {
            let mut aw = RatFunc::zero();
            for (b, wb) in w.iter().enumerate() {
                let e = &self.mass_matrix[(a, b)];
                if !e.is_zero() && !wb.is_zero() {
                    aw = &aw + &(e * wb);
                }
            }
            if aw != *g {
                return None;
            }
        }
        let mut acc = self.q_part(f);
        for (wa, fa) in w.iter().zip(&self.rhs) {
            if !wa.is_zero() && !fa.is_zero() {
                acc = &acc + &(wa * fa);
            }
        }
        Some(acc)
    }

    /// The gradient of `e` over the flat state y = (q, ν): ∂e/∂q_i (reaching each coordinate's
    /// sin/cos atoms), then ∂e/∂ν_α. The first integrals' gradients of the tape and of the
    /// generated code, which project a trajectory back onto their level sets.
    pub fn state_gradient(&self, e: &RatFunc) -> Vec<RatFunc> {
        let spec = &self.spec;
        let dq = spec.coordinates.iter().map(|&c| e.diff_symbol(c));
        let dnu = (0..spec.m()).map(|a| e.diff_var(spec.nu(a)));
        dq.chain(dnu).collect()
    }

    /// ∇_q f · V(q)ν.
    fn q_part(&self, f: &RatFunc) -> RatFunc {
        let spec = &self.spec;
        let mut q_part = RatFunc::zero();
        for i in 0..spec.n() {
            let d = f.diff_symbol(spec.coordinates[i]);
            if !d.is_zero() {
                q_part = &q_part + &(&d * &spec.velocity_in_nu(i));
            }
        }
        q_part
    }
}
