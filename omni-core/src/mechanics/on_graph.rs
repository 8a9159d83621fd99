//! The derivation on the expression graph ([`crate::algebra::graph`]): L*, A and F of a spec as
//! nodes of one graph, by the same steps as [`super::derive`] — L* = (T − V)(q, V(q)ν) by
//! substitution, A = ∂²L*/∂ν² over the normalization, the brackets {P_α, P_β}* and {P_α, L*},
//! the generalized forces, the q-dependent part of d/dt ∂L*/∂ν_α, the declared time scale and
//! input combinations — with nothing expanded. Every built-in's A and F derived here equal
//! the expanded derivation's exactly (`tests/graph.rs`); the derivation itself does not use it
//! yet.

use super::spec::ModelSpec;
use crate::algebra::graph::{Graph, Id, TooManyNodes};
use crate::algebra::{RatFunc, Var};

/// L*, A and F of a model as nodes of [`GraphEquations::graph`].
#[derive(Clone, Debug)]
pub struct GraphEquations {
    /// The graph that holds them.
    pub graph: Graph,
    /// L*(q, ν).
    pub lagrangian: Id,
    /// A = ∂²L*/∂ν², divided by the normalization, by rows.
    pub mass_matrix: Vec<Vec<Id>>,
    /// F, as [`super::Equations::rhs`] states it.
    pub rhs: Vec<Id>,
}

/// Why the derivation on the graph stopped.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum GraphDeriveError {
    /// The graph passed its `u32` node indexes.
    TooManyNodes,
    /// A substitution or the normalization divided by zero.
    DividesByZero,
}

impl From<TooManyNodes> for GraphDeriveError {
    fn from(_: TooManyNodes) -> Self {
        GraphDeriveError::TooManyNodes
    }
}

impl std::fmt::Display for GraphDeriveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GraphDeriveError::TooManyNodes => write!(f, "{TooManyNodes}"),
            GraphDeriveError::DividesByZero => write!(f, "the derivation divides by zero"),
        }
    }
}

impl std::error::Error for GraphDeriveError {}

/// The partial derivatives of a function of (q, p) a bracket reads.
struct Partials {
    /// ∂/∂q_i.
    q: Vec<Id>,
    /// ∂/∂p_i.
    p: Vec<Id>,
}

/// The parts of the derivation on the graph, as the expanded derivation names them.
struct Parts<'s> {
    spec: &'s ModelSpec,
    g: Graph,
    /// q̇ = V(q)ν, by coordinate.
    qdot: Vec<Id>,
}

impl Parts<'_> {
    /// `e` with q̇ replaced by V(q)ν.
    fn on_constraints(&mut self, e: Id) -> Result<Id, GraphDeriveError> {
        let (spec, qdot) = (self.spec, self.qdot.clone());
        let at = |v: Var| {
            (0..spec.n())
                .position(|i| spec.qdot(i) == v)
                .map(|i| qdot[i])
        };
        self.g
            .substitute(e, &at)?
            .ok_or(GraphDeriveError::DividesByZero)
    }

    fn insert(&mut self, e: &RatFunc) -> Result<Id, GraphDeriveError> {
        Ok(self.g.insert(e)?)
    }

    /// ∂f/∂q_i and ∂f/∂p_i for every coordinate, taken once for all the brackets of `f`.
    fn partials(&mut self, f: Id) -> Result<Partials, GraphDeriveError> {
        let spec = self.spec;
        let mut out = Partials {
            q: Vec::with_capacity(spec.n()),
            p: Vec::with_capacity(spec.n()),
        };
        for i in 0..spec.n() {
            out.q.push(self.g.diff(f, spec.coordinates[i])?);
            out.p.push(self.g.diff(f, spec.momenta[i])?);
        }
        Ok(out)
    }

    /// The Poisson bracket {f, h} = Σ_i ∂f/∂q_i ∂h/∂p_i − ∂f/∂p_i ∂h/∂q_i.
    fn poisson(&mut self, f: &Partials, h: &Partials) -> Result<Id, GraphDeriveError> {
        let mut acc = self.insert(&RatFunc::zero())?;
        for i in 0..f.q.len() {
            let plus = self.g.mul(f.q[i], h.p[i])?;
            let minus = self.g.mul(f.p[i], h.q[i])?;
            let term = self.g.sub(plus, minus)?;
            acc = self.g.add(acc, term)?;
        }
        Ok(acc)
    }

    /// Σ_k factors_k · values_k.
    fn dot(&mut self, factors: &[Id], values: &[Id]) -> Result<Id, GraphDeriveError> {
        let mut acc = self.insert(&RatFunc::zero())?;
        for (&x, &y) in factors.iter().zip(values) {
            let t = self.g.mul(x, y)?;
            acc = self.g.add(acc, t)?;
        }
        Ok(acc)
    }

    /// The declared time scale s and input combinations applied to F/norm, as
    /// [`ModelSpec::rescale_rhs`] applies them.
    fn rescale_rhs(&mut self, f: Id) -> Result<Id, GraphDeriveError> {
        let spec = self.spec;
        let s = self.insert(&spec.time_scale)?;
        let inputs: Vec<(crate::algebra::SymbolId, Id)> = spec
            .input_inverse
            .iter()
            .map(|(i, x)| Ok((*i, self.insert(x)?)))
            .collect::<Result<_, GraphDeriveError>>()?;
        let unit = spec.time_scale.is_one();
        let mut scaled: Vec<(Var, Id)> = Vec::new();
        if !unit {
            for a in 0..spec.m() {
                let nu = self.g.atom(spec.nu(a))?;
                scaled.push((spec.nu(a), self.g.mul(s, nu)?));
            }
        }
        let at = |v: Var| {
            use crate::algebra::Role;
            if matches!(v.role(), Role::Real | Role::NonZero) {
                if let Some((_, x)) = inputs.iter().find(|(i, _)| Some(*i) == v.symbol()) {
                    return Some(*x);
                }
            }
            scaled.iter().find(|(w, _)| *w == v).map(|(_, x)| *x)
        };
        let r = self
            .g
            .substitute(f, &at)?
            .ok_or(GraphDeriveError::DividesByZero)?;
        if unit {
            return Ok(r);
        }
        let s2 = self.g.mul(s, s)?;
        let inverse = self.g.inv(s2)?.ok_or(GraphDeriveError::DividesByZero)?;
        Ok(self.g.mul(r, inverse)?)
    }
}

/// L*, A and F of `spec` on the graph (see the module documentation).
///
/// # Errors
/// [`GraphDeriveError`] past the graph's indexes or on a division by zero.
pub fn derive_on_graph(spec: &ModelSpec) -> Result<GraphEquations, GraphDeriveError> {
    let (n, m) = (spec.n(), spec.m());
    let mut w = Parts {
        spec,
        g: Graph::new(),
        qdot: Vec::new(),
    };
    w.qdot = (0..n)
        .map(|i| w.insert(&spec.velocity_in_nu(i)))
        .collect::<Result<_, _>>()?;
    let lag = w.insert(&(&spec.kinetic_energy - &spec.potential_energy))?;
    let lstar = w.on_constraints(lag)?;
    let norm = w.insert(&spec.normalization)?;
    let norm = w.g.inv(norm)?.ok_or(GraphDeriveError::DividesByZero)?;
    let dl_dnu: Vec<Id> = (0..m)
        .map(|a| w.g.diff(lstar, spec.pseudovelocities[a]))
        .collect::<Result<_, _>>()?;
    let mut mass_matrix = Vec::with_capacity(m);
    for &d in &dl_dnu {
        let mut row = Vec::with_capacity(m);
        for b in 0..m {
            let dab = w.g.diff(d, spec.pseudovelocities[b])?;
            row.push(w.g.mul(dab, norm)?);
        }
        mass_matrix.push(row);
    }
    // The momenta on the constraints and the functions P_α = Σ_i V_iα p_i.
    let momenta: Vec<Id> = (0..n)
        .map(|i| {
            let d = w.g.diff(lag, spec.velocities[i])?;
            w.on_constraints(d)
        })
        .collect::<Result<_, _>>()?;
    let p_atoms: Vec<Id> = (0..n)
        .map(|i| w.g.atom(spec.p(i)))
        .collect::<Result<_, _>>()?;
    let p_functions: Vec<Id> = (0..m)
        .map(|a| {
            let column: Vec<Id> = (0..n)
                .map(|i| w.insert(&spec.map[(i, a)]))
                .collect::<Result<_, _>>()?;
            w.dot(&column, &p_atoms)
        })
        .collect::<Result<_, GraphDeriveError>>()?;
    let star = |v: Var| (0..n).position(|i| spec.p(i) == v).map(|i| momenta[i]);
    let nus: Vec<Id> = (0..m)
        .map(|a| w.g.atom(spec.nu(a)))
        .collect::<Result<_, _>>()?;
    let qdot = w.qdot.clone();
    // The brackets {P_α, P_β}* (antisymmetric, each pair once) and {P_α, L*}.
    let p_partials: Vec<Partials> = p_functions
        .iter()
        .map(|&f| w.partials(f))
        .collect::<Result<_, _>>()?;
    let lstar_partials = w.partials(lstar)?;
    let zero = w.insert(&RatFunc::zero())?;
    let mut stars = vec![vec![zero; m]; m];
    for a in 0..m {
        for b in a + 1..m {
            let br = w.poisson(&p_partials[a], &p_partials[b])?;
            let br =
                w.g.substitute(br, &star)?
                    .ok_or(GraphDeriveError::DividesByZero)?;
            stars[a][b] = br;
            stars[b][a] = w.g.neg(br)?;
        }
    }
    // Q_α = ∂Φ/∂ν_α + Σ_i F_i V_iα, the forces on the constraints.
    let phi = w.insert(&spec.dissipation)?;
    let forces: Vec<Id> = spec
        .forces
        .iter()
        .map(|f| {
            let f = w.insert(f)?;
            w.on_constraints(f)
        })
        .collect::<Result<_, _>>()?;
    let mut rhs = Vec::with_capacity(m);
    for a in 0..m {
        let mut q = w.g.diff(phi, spec.pseudovelocities[a])?;
        let column: Vec<Id> = (0..forces.len())
            .map(|i| w.insert(&spec.map[(i, a)]))
            .collect::<Result<_, _>>()?;
        let applied = w.dot(&forces, &column)?;
        q = w.g.add(q, applied)?;
        let lagrangian_bracket = w.poisson(&p_partials[a], &lstar_partials)?;
        let mut f = w.g.sub(q, lagrangian_bracket)?;
        let brackets = w.dot(&nus, &stars[a])?;
        f = w.g.add(f, brackets)?;
        // The q-dependent part of d/dt ∂L*/∂ν_α, moved to the right-hand side.
        let dq: Vec<Id> = (0..n)
            .map(|i| w.g.diff(dl_dnu[a], spec.coordinates[i]))
            .collect::<Result<_, _>>()?;
        let moved = w.dot(&qdot, &dq)?;
        f = w.g.sub(f, moved)?;
        let f = w.g.mul(f, norm)?;
        rhs.push(w.rescale_rhs(f)?);
    }
    Ok(GraphEquations {
        graph: w.g,
        lagrangian: lstar,
        mass_matrix,
        rhs,
    })
}
