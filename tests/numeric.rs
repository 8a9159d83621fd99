//! Generated `f64` code against exact evaluation of the derived expressions.

use num_bigint::BigInt;

use num_traits::ToPrimitive;
use omni::core::algebra::{RatFunc, Role, SymbolId, SymbolKind, Var, Q};
use omni::NonholonomicModel;

/// A small deterministic generator (tests must be reproducible).
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    /// A dyadic rational k/64 in [-4, 4], exactly representable in f64.
    pub fn dyadic(&mut self) -> Q {
        let k = (self.next() % 513) as i64 - 256;
        Q::new(BigInt::from(k), BigInt::from(64))
    }
}

fn to_f64(q: &Q) -> f64 {
    q.to_f64().expect("finite")
}

/// A random exact state: coordinates whose trig atoms take exact values at rational points of
/// the circle, (cos, sin) = ((1−t²)/(1+t²), 2t/(1+t²)), and dyadic pseudovelocities.
pub struct Point {
    pub exact: Box<dyn Fn(Var) -> Q>,
    pub q: Vec<f64>,
    pub nu: Vec<f64>,
}

pub fn random_point<M: NonholonomicModel>(model: &M, rng: &mut Lcg) -> Point {
    random_state(M::equations(), model.parameter_values().as_ref(), rng)
}

/// A random exact state of any derived model, at the given parameter values.
pub fn random_state(eq: &omni::Equations, params: &[f64], rng: &mut Lcg) -> Point {
    let spec = eq.spec().clone();
    let params: Vec<Q> = params
        .iter()
        .map(|&x| Q::from_float(x).expect("finite parameter"))
        .collect();
    let n = spec.n();
    let ts: Vec<Q> = (0..n).map(|_| rng.dyadic()).collect();
    let one = Q::from_integer(BigInt::from(1));
    let two = Q::from_integer(BigInt::from(2));
    let cos: Vec<Q> = ts.iter().map(|t| (&one - t * t) / (&one + t * t)).collect();
    let sin: Vec<Q> = ts.iter().map(|t| &two * t / (&one + t * t)).collect();
    let angles: Vec<f64> = ts.iter().map(|t| 2.0 * to_f64(t).atan()).collect();
    let nus: Vec<Q> = (0..spec.m()).map(|_| rng.dyadic()).collect();
    // Named input combinations take the values of their definitions in the field inputs.
    let combos: Vec<(SymbolId, Q)> = spec
        .combinations
        .iter()
        .map(|(c, e)| {
            let at = |v: Var| -> Q {
                let k = spec
                    .parameters
                    .iter()
                    .position(|p| Some(p.symbol) == v.symbol())
                    .expect("a combination uses parameters and inputs only");
                params[k].clone()
            };
            (*c, e.eval_exact(&at).expect("no pole"))
        })
        .collect();
    let q: Vec<f64> = angles.clone();
    let nu: Vec<f64> = nus.iter().map(to_f64).collect();
    let exact = move |v: Var| -> Q {
        if let Some(p) = v.radicand() {
            panic!("exact evaluation of √{p} is not rational");
        }
        let kind = spec.symbols.get_var(v).kind;
        match kind {
            SymbolKind::Input if combos.iter().any(|(c, _)| Some(*c) == v.symbol()) => combos
                .iter()
                .find(|(c, _)| Some(*c) == v.symbol())
                .map(|(_, x)| x.clone())
                .expect("found"),
            SymbolKind::Parameter | SymbolKind::Input => {
                let k = spec
                    .parameters
                    .iter()
                    .position(|p| Some(p.symbol) == v.symbol())
                    .expect("param");
                params[k].clone()
            }
            SymbolKind::Coordinate => {
                let i = spec
                    .coordinates
                    .iter()
                    .position(|&c| Some(c) == v.symbol())
                    .expect("coord");
                match v.role() {
                    Role::Cos => cos[i].clone(),
                    Role::Sin => sin[i].clone(),
                    _ => Q::from_float(angles[i]).expect("finite"),
                }
            }
            SymbolKind::Pseudovelocity => {
                let a = spec
                    .pseudovelocities
                    .iter()
                    .position(|&c| Some(c) == v.symbol())
                    .expect("nu");
                nus[a].clone()
            }
            k => panic!("unexpected {k:?} in a state function"),
        }
    };
    Point {
        exact: Box::new(exact),
        q,
        nu,
    }
}

fn close(got: f64, exact: &RatFunc, at: &dyn Fn(Var) -> Q, what: &str) {
    let e = to_f64(&exact.eval_exact(at).expect("no pole at the sample point"));
    assert!(
        (got - e).abs() <= 1e-12 * (1.0 + e.abs()),
        "{what}: generated {got}, exact {e}"
    );
}

/// Checks every generated function against the exact expressions at `count` random points.
pub fn check_generated<M: NonholonomicModel>(model: &M, seed: u64, count: usize) {
    let eq = M::equations();
    let spec = eq.spec();
    let (n, m) = (spec.n(), spec.m());
    let mut rng = Lcg(seed);
    for _ in 0..count {
        let p = random_point(model, &mut rng);
        let q = M::config(&p.q);
        let nu = M::velocity(&p.nu);
        let at = &*p.exact;
        let a = model.mass_matrix(&q);
        for i in 0..m {
            for j in 0..m {
                close(a[(i, j)], &eq.mass_matrix()[(i, j)], at, "mass matrix");
            }
        }
        let f = model.rhs(&q, &nu);
        let acc = model.acceleration(&q, &nu);
        for k in 0..m {
            close(f[k], &eq.rhs()[k], at, "rhs");
            close(
                acc[k],
                &eq.acceleration().expect("ν̇ is formed")[k],
                at,
                "acceleration",
            );
        }
        let qd = model.kinematics(&q, &nu);
        for i in 0..n {
            close(qd[i], &spec.velocity_in_nu(i), at, "kinematics");
        }
        close(model.energy(&q, &nu), eq.energy(), at, "energy");
        // The flat vector field is the two halves, to the bit: the same formulas, one body.
        let state: Vec<f64> = p.q.iter().chain(&p.nu).copied().collect();
        let mut out = vec![f64::NAN; n + m];
        model.state_derivative(&state, &mut out);
        for i in 0..n {
            assert_eq!(out[i].to_bits(), qd[i].to_bits(), "state_derivative: q̇_{i}");
        }
        for k in 0..m {
            assert_eq!(
                out[n + k].to_bits(),
                acc[k].to_bits(),
                "state_derivative: ν̇_{k}"
            );
        }
        // A ν̇ = F holds for the generated values too.
        for i in 0..m {
            let lhs: f64 = (0..m).map(|j| a[(i, j)] * acc[j]).sum();
            assert!((lhs - f[i]).abs() <= 1e-10 * (1.0 + f[i].abs()), "A ν̇ = F");
        }
    }
}
