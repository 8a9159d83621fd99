//! Iterated brackets at a point mod p without computing them symbolically.
//!
//! The pullback of a field Y along the flow φ_t of a field X has the Taylor series
//!
//! ```text
//! (φ_t)*Y(q₀) = Dφ_t(q₀)⁻¹ Y(φ_t(q₀)) = Σ_k t^k/k! ad_X^k Y(q₀),   ad_X Y = [X, Y],
//! ```
//!
//! since d/dt (φ_t)*Y = (φ_t)*[X, Y]. Everything here is a truncated power series in t with
//! coefficients mod p = 2⁶¹ − 1: the flow q(t) from q̇ = X(q), the atoms cos qⱼ(t), sin qⱼ(t)
//! from c' = −s q̇ⱼ, s' = c q̇ⱼ (so c² + s² = 1 holds for the series, as the normal form of
//! [`RatFunc`] assumes), Dφ_t from Ṁ = DX(q(t)) M, M(0) = I, and W = M⁻¹ Y(q(t)) by forward
//! substitution. Substituting the series is a differential ring map, so k! W_k is exactly the
//! residue of the rational function ad_X^k Y at the sample point of [`modp::sample`]: a
//! bracket of length k + 1 costs O(k²) series products instead of a symbolic expression whose
//! size grows geometrically with k (by about 2.8 per length for the sleigh with trailers).

use crate::algebra::modp::{self, P};
#[cfg(test)]
use crate::algebra::Q;
use crate::algebra::{Poly, RatFunc, Role, Var};
use crate::mechanics::spec::ModelSpec;
use std::collections::{BTreeMap, BTreeSet, HashMap};

type Series = Vec<u64>;

/// a·b mod 2⁶¹ − 1, by the Mersenne fold (a, b < p).
fn mul(a: u64, b: u64) -> u64 {
    let x = a as u128 * b as u128;
    let r = (x as u64 & P) + (x >> 61) as u64;
    let r = (r & P) + (r >> 61);
    if r >= P {
        r - P
    } else {
        r
    }
}

fn add(a: u64, b: u64) -> u64 {
    let r = a + b;
    if r >= P {
        r - P
    } else {
        r
    }
}

fn sub(a: u64, b: u64) -> u64 {
    if a >= b {
        a - b
    } else {
        a + P - b
    }
}

/// a^e mod p.
fn pow(mut a: u64, mut e: u64) -> u64 {
    let mut r = 1;
    while e > 0 {
        if e & 1 == 1 {
            r = mul(r, a);
        }
        a = mul(a, a);
        e >>= 1;
    }
    r
}

/// 1/a mod p by Fermat, `None` for 0 (the Mersenne product makes it ~20× faster than
/// [`modp::inv`], which matters in the inner loops).
fn inv(a: u64) -> Option<u64> {
    (a % P != 0).then(|| pow(a % P, P - 2))
}

/// 1/1, 1/2, …, 1/len (index k holds 1/k; index 0 is unused).
fn reciprocals(len: usize) -> Vec<u64> {
    (0..=len as u64).map(|k| inv(k).unwrap_or(0)).collect()
}

/// Rows reduced to echelon form mod p, one row at a time.
#[derive(Default)]
struct Echelon {
    /// (pivot column, row with 1 at the pivot).
    rows: Vec<(usize, Vec<u64>)>,
}

impl Echelon {
    /// Adds a row; whether it raised the rank.
    fn push(&mut self, mut row: Vec<u64>) -> bool {
        for (c, basis) in &self.rows {
            let f = row[*c];
            if f != 0 {
                for (x, b) in row.iter_mut().zip(basis) {
                    *x = sub(*x, mul(f, *b));
                }
            }
        }
        let Some(c) = row.iter().position(|&x| x != 0) else {
            return false;
        };
        let i = inv(row[c]).expect("nonzero pivot");
        row.iter_mut().for_each(|x| *x = mul(*x, i));
        self.rows.push((c, row));
        true
    }
}

fn series_mul(a: &[u64], b: &[u64], len: usize) -> Series {
    let mut out = vec![0; len];
    for (i, &x) in a.iter().enumerate().take(len) {
        if x == 0 {
            continue;
        }
        for (j, &y) in b.iter().enumerate().take(len - i) {
            out[i + j] = add(out[i + j], mul(x, y));
        }
    }
    out
}

/// 1/a, `None` when a(0) = 0 (a pole at the point).
fn series_inv(a: &[u64], len: usize) -> Option<Series> {
    let i0 = inv(a[0])?;
    let mut out = vec![0; len];
    out[0] = i0;
    for k in 1..len {
        let mut s = 0;
        for j in 1..=k.min(a.len() - 1) {
            s = add(s, mul(a[j], out[k - j]));
        }
        out[k] = mul(neg(s), i0);
    }
    Some(out)
}

/// √n mod p when n is a square mod p (p ≡ 3 mod 4, so √n = n^((p+1)/4)).
fn sqrt_mod(n: u64) -> Option<u64> {
    let (mut r, mut b, mut e) = (1, n % P, (P + 1) / 4);
    while e > 0 {
        if e & 1 == 1 {
            r = mul(r, b);
        }
        b = mul(b, b);
        e >>= 1;
    }
    (mul(r, r) == n % P).then_some(r)
}

/// acc += a·v, entry by entry.
fn combine(acc: &mut [Series], a: u64, v: &[Series]) {
    if a == 0 {
        return;
    }
    for (o, s) in acc.iter_mut().zip(v) {
        for (x, y) in o.iter_mut().zip(s) {
            *x = add(*x, mul(a, *y));
        }
    }
}

fn neg(a: u64) -> u64 {
    if a == 0 {
        0
    } else {
        P - a
    }
}

/// The atoms of rational functions as series along a curve q(t), with a cache of powers.
struct Atoms {
    len: usize,
    values: BTreeMap<Var, Series>,
    powers: HashMap<(Var, i32), Series>,
}

impl Atoms {
    /// `q[j]` is the series of coordinate j, of length at least `len`; other symbols take
    /// their sample value. `None` when a value cannot be taken.
    fn along(point: &Point, q: &[Series], len: usize) -> Atoms {
        let mut values = BTreeMap::new();
        for (&v, &(value, coordinate)) in &point.values {
            let series = match (v.role(), coordinate) {
                (Role::Cos | Role::Sin, Some(j)) => {
                    let (c, s) = trig(
                        &q[j],
                        point.circle[&v.with_role(Role::Cos)],
                        len,
                        &point.reciprocals,
                    );
                    if v.role() == Role::Cos {
                        c
                    } else {
                        s
                    }
                }
                (_, Some(j)) => q[j][..len].to_vec(),
                (_, None) => {
                    let mut s = vec![0; len];
                    s[0] = value;
                    s
                }
            };
            values.insert(v, series);
        }
        Atoms {
            len,
            values,
            powers: HashMap::new(),
        }
    }

    fn power(&mut self, v: Var, e: i32) -> Option<Series> {
        if let Some(s) = self.powers.get(&(v, e)) {
            return Some(s.clone());
        }
        let base = self.values.get(&v)?.clone();
        let base = if e < 0 {
            series_inv(&base, self.len)?
        } else {
            base
        };
        let mut acc = base.clone();
        for _ in 1..e.unsigned_abs() {
            acc = series_mul(&acc, &base, self.len);
        }
        self.powers.insert((v, e), acc.clone());
        Some(acc)
    }

    fn poly(&mut self, p: &Poly) -> Option<Series> {
        let mut out = vec![0; self.len];
        for (m, c) in p.terms() {
            let mut term = vec![0; self.len];
            term[0] = modp::rational(c)?;
            for &(v, e) in m.factors() {
                let pw = self.power(v, e)?;
                term = series_mul(&term, &pw, self.len);
            }
            for (o, t) in out.iter_mut().zip(&term) {
                *o = add(*o, *t);
            }
        }
        Some(out)
    }

    fn eval(&mut self, r: &RatFunc) -> Option<Series> {
        if r.is_zero() {
            return Some(vec![0; self.len]);
        }
        let n = self.poly(r.numer())?;
        if r.denom().is_one() {
            return Some(n);
        }
        let d = series_inv(&self.poly(r.denom())?, self.len)?;
        Some(series_mul(&n, &d, self.len))
    }
}

/// cos q(t), sin q(t) from c' = −s q', s' = c q' and the point (c₀, s₀) of the circle.
fn trig(q: &[u64], (c0, s0): (u64, u64), len: usize, reciprocals: &[u64]) -> (Series, Series) {
    let (mut c, mut s) = (vec![0; len], vec![0; len]);
    c[0] = c0;
    s[0] = s0;
    for k in 0..len - 1 {
        let (mut dc, mut ds) = (0, 0);
        for i in 0..=k {
            // (k + 1 − i) q_{k+1−i}: the coefficient of t^{k−i} in q'.
            let dq = mul((k + 1 - i) as u64, q[k + 1 - i]);
            dc = add(dc, mul(s[i], dq));
            ds = add(ds, mul(c[i], dq));
        }
        let ik = reciprocals[k + 1];
        c[k + 1] = mul(neg(dc), ik);
        s[k + 1] = mul(ds, ik);
    }
    (c, s)
}

/// The sample point: the value of every atom, with the coordinate it belongs to, and the
/// circle point (cos, sin) of every angle.
struct Point {
    values: BTreeMap<Var, (u64, Option<usize>)>,
    circle: HashMap<Var, (u64, u64)>,
    reciprocals: Vec<u64>,
}

impl Point {
    fn new(spec: &ModelSpec, vars: &BTreeSet<Var>, salt: u64, order: usize) -> Option<Point> {
        let mut values = BTreeMap::new();
        let mut circle = HashMap::new();
        let mut all = vars.clone();
        // The flow needs every coordinate's value, whether or not it occurs.
        all.extend(spec.coordinates.iter().map(|&c| Var::real(c)));
        for v in all {
            let coordinate = spec.coordinates.iter().position(|&c| Some(c) == v.symbol());
            let value = match v.radicand() {
                Some(p) => sqrt_mod(u64::from(p))?,
                None => modp::sample(v, salt)?,
            };
            if matches!(v.role(), Role::Cos | Role::Sin) {
                let at = |role| modp::sample(v.with_role(role), salt);
                circle.insert(v.with_role(Role::Cos), (at(Role::Cos)?, at(Role::Sin)?));
            }
            values.insert(v, (value, coordinate));
        }
        Some(Point {
            values,
            circle,
            reciprocals: reciprocals(order + 1),
        })
    }
}

/// The fields of a distribution prepared for evaluation along flows.
pub struct Fields<'a> {
    spec: &'a ModelSpec,
    fields: &'a [Vec<RatFunc>],
    /// ∂X_i/∂q_j of each field.
    jacobians: Vec<Vec<Vec<RatFunc>>>,
    point: Point,
}

impl<'a> Fields<'a> {
    /// The fields and their Jacobians, at the sample point of `salt`, for series up to
    /// `order`; `None` when the point cannot be taken (an algebraic constant that is not a
    /// square mod p).
    pub fn new(
        spec: &'a ModelSpec,
        fields: &'a [Vec<RatFunc>],
        salt: u64,
        order: usize,
    ) -> Option<Self> {
        let n = spec.n();
        let jacobians: Vec<Vec<Vec<RatFunc>>> = fields
            .iter()
            .map(|x| {
                (0..n)
                    .map(|i| {
                        (0..n)
                            .map(|j| x[i].diff_symbol(spec.coordinates[j]))
                            .collect()
                    })
                    .collect()
            })
            .collect();
        let mut vars = BTreeSet::new();
        for e in fields.iter().flatten() {
            vars.extend(e.vars());
        }
        for e in jacobians.iter().flatten().flatten() {
            vars.extend(e.vars());
        }
        Some(Fields {
            spec,
            fields,
            jacobians,
            point: Point::new(spec, &vars, salt, order)?,
        })
    }

    /// The values at the point of ad_X^k Y for k = 0..=order and each field Y, with X = Σ a_i
    /// X_i (each up to the nonzero factor 1/k!); `None` when a value cannot be taken (a pole
    /// along the flow's expansion at the point, an algebraic constant without a value mod p).
    pub fn ad_chains(&self, a: &[u64], order: usize) -> Option<Vec<Vec<u64>>> {
        let spec = self.spec;
        let n = spec.n();
        let len = order + 1;
        let vector = |atoms: &mut Atoms, x: &Vec<RatFunc>| {
            x.iter().map(|e| atoms.eval(e)).collect::<Option<Vec<_>>>()
        };
        // The flow q(t), one coefficient at a time: q_{k+1} = [X(q(t))]_k / (k + 1).
        let mut q: Vec<Series> = Vec::with_capacity(n);
        for &c in &spec.coordinates {
            let mut s = vec![0; len];
            s[0] = self.point.values[&Var::real(c)].0;
            q.push(s);
        }
        let reciprocals = &self.point.reciprocals;
        for k in 0..order {
            let mut atoms = Atoms::along(&self.point, &q, k + 1);
            let mut x = vec![vec![0; k + 1]; n];
            for (field, &ai) in self.fields.iter().zip(a) {
                combine(&mut x, ai, &vector(&mut atoms, field)?);
            }
            for j in 0..n {
                q[j][k + 1] = mul(x[j][k], reciprocals[k + 1]);
            }
        }
        let mut atoms = Atoms::along(&self.point, &q, len);
        // DX(q(t)), row-major.
        let mut jac = vec![vec![0; len]; n * n];
        for (jacobian, &ai) in self.jacobians.iter().zip(a) {
            let mut entries = Vec::with_capacity(n * n);
            for row in jacobian {
                entries.extend(vector(&mut atoms, row)?);
            }
            combine(&mut jac, ai, &entries);
        }
        // M(t) = Dφ_t(q₀): M_{k+1} = Σ_{i≤k} J_i M_{k−i} / (k + 1), M_0 = I.
        let mut m: Vec<Vec<u64>> = Vec::with_capacity(len);
        m.push((0..n * n).map(|e| u64::from(e / n == e % n)).collect());
        for k in 0..order {
            let mut next = vec![0u64; n * n];
            for i in 0..=k {
                let mk = &m[k - i];
                for r in 0..n {
                    for s in 0..n {
                        let j = jac[r * n + s][i];
                        if j == 0 {
                            continue;
                        }
                        for c in 0..n {
                            let v = mk[s * n + c];
                            if v != 0 {
                                next[r * n + c] = add(next[r * n + c], mul(j, v));
                            }
                        }
                    }
                }
            }
            m.push(
                next.into_iter()
                    .map(|x| mul(x, reciprocals[k + 1]))
                    .collect(),
            );
        }
        let mut rows = Vec::new();
        for y in self.fields {
            // M W = Y(q(t)): W_k = Y_k − Σ_{j=1..k} M_j W_{k−j}.
            let yt = vector(&mut atoms, y)?;
            let mut w: Vec<Vec<u64>> = Vec::with_capacity(len);
            for k in 0..len {
                let mut wk: Vec<u64> = (0..n).map(|r| yt[r][k]).collect();
                for j in 1..=k {
                    for r in 0..n {
                        for c in 0..n {
                            let mj = m[j][r * n + c];
                            if mj != 0 {
                                wk[r] = sub(wk[r], mul(mj, w[k - j][c]));
                            }
                        }
                    }
                }
                w.push(wk);
            }
            rows.extend(w);
        }
        Some(rows)
    }
}

/// A lower bound of the rank of the Lie closure of `fields`, and a proof of rank n when it
/// reaches n: the rank mod p at the point of `salt` of the chains ad_X^k Y (k ≤ n, Y a field)
/// for one X = Σ a_i X_i with pseudorandom integer coefficients a_i. Every vector is the value
/// of a bracket of the fields with integer coefficients, so the rank at the point is at most
/// the generic rank of the closure. Brackets that are not in the span of such chains (the
/// symmetrised brackets, by polarization in the a_i) are left to the symbolic flag. `None`
/// when the point cannot be taken.
pub fn chain_rank(spec: &ModelSpec, fields: &[Vec<RatFunc>], salt: u64) -> Option<usize> {
    let (n, m) = (spec.n(), fields.len());
    if m == 0 {
        return Some(0);
    }
    let prepared = Fields::new(spec, fields, salt, n)?;
    let mut echelon = Echelon::default();
    let a: Vec<u64> = (0..m as u32)
        .map(|i| modp::sample(Var::from_parts(i, Role::Real), salt ^ 0x5EED).unwrap_or(1))
        .collect();
    for row in prepared.ad_chains(&a, n)? {
        echelon.push(row);
        if echelon.rows.len() == n {
            return Some(n);
        }
    }
    Some(echelon.rows.len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::constraints::lie_bracket;

    /// The sleigh with two trailers (see the integration tests' generator).
    const TRAILERS: &str = "
        #[model(
            coordinates(x, y, theta, phi1, phi2),
            pseudovelocities(v, omega),
            kinematics(x = cos(theta)*v, y = sin(theta)*v, theta = omega,
                phi1 = omega - sin(phi1)/l*v,
                phi2 = sin(phi1)/l*v - cos(phi1)*sin(phi2)/l*v),
            kinetic_energy = m/2*(dot(x)^2 + dot(y)^2) + I/2*dot(theta)^2
                + J/2*(dot(theta) - dot(phi1))^2 + J/2*(dot(theta) - dot(phi1) - dot(phi2))^2,
        )]
        struct T { #[param(positive)] m: f64, #[param(positive)] l: f64,
            #[param(symbol = \"I\", positive)] i: f64, #[param(symbol = \"J\", positive)] j: f64 }";

    #[test]
    fn pullback_coefficients_are_the_symbolic_brackets_at_the_point() {
        let spec = crate::syntax::equations_from_source(TRAILERS)
            .expect("derives")
            .spec;
        let fields: Vec<Vec<RatFunc>> = (0..spec.m()).map(|a| spec.map.column(a)).collect();
        let (salt, order) = (3, 4);
        let a = [5u64, 7];
        let chains = Fields::new(&spec, &fields, salt, order)
            .expect("the point is regular")
            .ad_chains(&a, order)
            .expect("the point is regular");
        let x: Vec<RatFunc> = (0..spec.n())
            .map(|i| {
                &fields[0][i].scale(&Q::from_integer(5.into()))
                    + &fields[1][i].scale(&Q::from_integer(7.into()))
            })
            .collect();
        let mut factorial = 1u64;
        for (y, field) in fields.iter().enumerate() {
            let mut ad = field.clone();
            for k in 0..=order {
                if k > 0 {
                    ad = lie_bracket(&spec, &x, &ad);
                    factorial *= k as u64;
                }
                let expected = modp::residues(std::slice::from_ref(&ad), salt).expect("regular");
                let got: Vec<u64> = chains[y * (order + 1) + k]
                    .iter()
                    .map(|&w| mul(w, factorial % P))
                    .collect();
                assert_eq!(got, expected[0], "ad_X^{k} of field {y}");
            }
            factorial = 1;
        }
    }

    #[test]
    fn square_roots_mod_p() {
        let r = sqrt_mod(2).expect("2 is a square mod 2^61 - 1");
        assert_eq!(mul(r, r), 2);
    }
}
