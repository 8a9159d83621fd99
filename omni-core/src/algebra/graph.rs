//! An expression graph: a hash-consed DAG (a straight-line program) over ℚ with omni's atoms,
//! the first piece of the exact layer that does not expand.
//!
//! A [`Graph`] holds nodes — a rational constant, an atom (a [`Var`]: a symbol, cos q, sin q,
//! √n), a sum, a product, a negation, a reciprocal — each made once: building the same node twice
//! returns the same [`Id`], so a common subexpression is shared by construction and a graph's
//! size is its number of distinct operations, not the number of terms of its expansion. Nodes
//! are numbered in the order they are made, children first, so one pass in that order evaluates
//! every node.
//!
//! What the graph gives, each with how it is established:
//!
//! - [`Graph::expand`]: the node's normal form as a [`RatFunc`], within a work budget
//!   ([`crate::algebra::budget`]): the expanded form is a view, computed when it fits.
//! - [`Graph::eval_mod`]: the node's value modulo p = 2⁶¹ − 1 at a point given by the caller
//!   (such as [`crate::algebra::modp::sample`]'s, with angles on the circle
//!   c = (1 − t²)/(1 + t²), s = 2t/(1 + t²), so that c² + s² = 1 holds there).
//! - [`Graph::zero_test`]: whether the node is the zero rational function, at k points, the
//!   j-th modulo the j-th prime below 2⁶¹ (descending) in which every radicand of the node has a
//!   square root. A nonzero value at a point proves it nonzero. Zero at k points is an identity
//!   with error probability at most ∏ d/p_j, d a bound on the degree of its numerator
//!   ([`Graph::degree_bound`]) in the variables drawn at random (Schwartz–Zippel: a nonzero
//!   polynomial of degree d over F_p vanishes at a uniformly random point with probability at
//!   most d/p). A symbol and the angle t of its cosine and sine are drawn apart (they are
//!   independent atoms of the ring). The points are drawn by a fixed hash of the variable and
//!   of the point's index, so the answer is deterministic;
//!   the statement is the probabilistic one, and the result says so
//!   ([`Identity::ZeroWithError`]), never that it is proved. (One more way to be wrong is
//!   independent of the points: p divides every coefficient of the numerator; for an identity
//!   that matters, [`Graph::expand`] decides it exactly when the expansion fits.)
//! - [`Graph::diff`]: the derivative by a symbol (a coordinate through its cos and sin), as new
//!   nodes of the same graph, each rule applied once per node of the operand's cone (memoized).
//!
//! Nothing here is yet the derivation's form: this is the graph the exact layer is to be built
//! on (A, F, ν̇ and their derivatives without expansion), tested against the expanded layer on
//! every built-in (`tests/graph.rs`).

use super::budget::{self, Exhausted};
use super::modp;
use super::poly::Q;
use super::ratfunc::RatFunc;
use super::var::{Role, SymbolId, Var};
use num_traits::{One, ToPrimitive, Zero};
use std::collections::HashMap;

/// A node of a [`Graph`], by its index.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct Id(u32);

impl Id {
    /// The node's index in the graph (the order it was made in).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One operation. A sum's and a product's operands are ordered (the smaller id first), so the
/// two orders of a commutative operation are one node.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Node {
    /// A rational constant.
    Const(Q),
    /// A variable: a symbol, cos q, sin q, or √n.
    Atom(Var),
    /// a + b.
    Add(Id, Id),
    /// a · b.
    Mul(Id, Id),
    /// −a.
    Neg(Id),
    /// 1/a.
    Inv(Id),
}

/// A graph past the `u32` node indexes.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct TooManyNodes;

impl std::fmt::Display for TooManyNodes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the expression graph has more than 2³² nodes")
    }
}

impl std::error::Error for TooManyNodes {}

/// What [`Graph::zero_test`] established about a node.
#[derive(Clone, Copy, PartialEq, Debug)]
pub enum Identity {
    /// A point at which the value is nonzero mod p: the node is not the zero function (a proof).
    NonZero {
        /// The index of the point.
        point: u64,
    },
    /// Zero at `points` random points: the node is zero with error probability at most
    /// `error`, the product of d/p over the points (Schwartz–Zippel, see the module
    /// documentation).
    ZeroWithError {
        /// The number of points at which the value was 0.
        points: u32,
        /// The bound (d/p)^points.
        error: f64,
    },
    /// No point gave a value: every one was a pole mod its prime, or no prime among a thousand
    /// candidates had a square root of every radicand.
    Undecided,
}

/// A hash-consed DAG of expressions over ℚ (see the module documentation).
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, Id>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Graph {
        Graph::default()
    }

    /// The number of nodes (distinct operations and leaves).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the graph has no node.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node `id`.
    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.index()]
    }

    /// Which nodes up to `id` the node `id` reads (itself included): the nodes an evaluation,
    /// an expansion or a derivative of `id` visits, and no other.
    pub fn cone(&self, id: Id) -> Vec<bool> {
        let mut reached = vec![false; id.index() + 1];
        reached[id.index()] = true;
        for i in (0..=id.index()).rev() {
            if !reached[i] {
                continue;
            }
            match &self.nodes[i] {
                Node::Add(a, b) | Node::Mul(a, b) => {
                    reached[a.index()] = true;
                    reached[b.index()] = true;
                }
                Node::Neg(a) | Node::Inv(a) => reached[a.index()] = true,
                Node::Const(_) | Node::Atom(_) => {}
            }
        }
        reached
    }

    fn make(&mut self, node: Node) -> Result<Id, TooManyNodes> {
        if let Some(&id) = self.index.get(&node) {
            return Ok(id);
        }
        let id = Id(u32::try_from(self.nodes.len()).map_err(|_| TooManyNodes)?);
        self.nodes.push(node.clone());
        self.index.insert(node, id);
        Ok(id)
    }

    /// The constant `c`.
    pub fn constant(&mut self, c: Q) -> Result<Id, TooManyNodes> {
        self.make(Node::Const(c))
    }

    /// The atom `v`.
    pub fn atom(&mut self, v: Var) -> Result<Id, TooManyNodes> {
        self.make(Node::Atom(v))
    }

    fn as_constant(&self, id: Id) -> Option<&Q> {
        match self.node(id) {
            Node::Const(c) => Some(c),
            _ => None,
        }
    }

    /// a + b (constants folded, 0 dropped).
    pub fn add(&mut self, a: Id, b: Id) -> Result<Id, TooManyNodes> {
        match (self.as_constant(a), self.as_constant(b)) {
            (Some(x), Some(y)) => return self.constant(x + y),
            (Some(x), _) if x.is_zero() => return Ok(b),
            (_, Some(y)) if y.is_zero() => return Ok(a),
            _ => {}
        }
        self.make(Node::Add(a.min(b), a.max(b)))
    }

    /// a · b (constants folded, 0 and 1 simplified).
    pub fn mul(&mut self, a: Id, b: Id) -> Result<Id, TooManyNodes> {
        match (self.as_constant(a), self.as_constant(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(x), _) | (_, Some(x)) if x.is_zero() => return self.constant(Q::int(0)),
            (Some(x), _) if x.is_one() => return Ok(b),
            (_, Some(y)) if y.is_one() => return Ok(a),
            _ => {}
        }
        self.make(Node::Mul(a.min(b), a.max(b)))
    }

    /// −a.
    pub fn neg(&mut self, a: Id) -> Result<Id, TooManyNodes> {
        match self.node(a) {
            Node::Const(x) => {
                let x = -x;
                self.constant(x)
            }
            Node::Neg(b) => Ok(*b),
            _ => self.make(Node::Neg(a)),
        }
    }

    /// a − b.
    pub fn sub(&mut self, a: Id, b: Id) -> Result<Id, TooManyNodes> {
        let nb = self.neg(b)?;
        self.add(a, nb)
    }

    /// 1/a (a constant folded; the reciprocal of the constant 0 is refused as `None`).
    pub fn inv(&mut self, a: Id) -> Result<Option<Id>, TooManyNodes> {
        match self.node(a) {
            Node::Const(x) if x.is_zero() => Ok(None),
            Node::Const(x) => {
                let x = x.recip();
                self.constant(x).map(Some)
            }
            Node::Inv(b) => Ok(Some(*b)),
            _ => self.make(Node::Inv(a)).map(Some),
        }
    }

    /// aⁿ by repeated squaring (n ≥ 0).
    pub fn pow(&mut self, a: Id, n: u32) -> Result<Id, TooManyNodes> {
        let (mut result, mut base, mut e) = (self.constant(Q::int(1))?, a, n);
        while e > 0 {
            if e & 1 == 1 {
                result = self.mul(result, base)?;
            }
            e >>= 1;
            if e > 0 {
                base = self.mul(base, base)?;
            }
        }
        Ok(result)
    }

    /// A rational function as a graph: its numerator and denominator term by term, powers by
    /// repeated squaring, atoms and their powers shared.
    pub fn insert(&mut self, r: &RatFunc) -> Result<Id, TooManyNodes> {
        let n = self.insert_poly(r.numer())?;
        if r.denom().is_one() {
            return Ok(n);
        }
        let d = self.insert_poly(r.denom())?;
        let inverse = self
            .inv(d)?
            .expect("a rational function's denominator is not zero");
        self.mul(n, inverse)
    }

    fn insert_poly(&mut self, p: &super::poly::Poly) -> Result<Id, TooManyNodes> {
        let mut sum = self.constant(Q::int(0))?;
        for (m, c) in p.terms() {
            let mut term = self.constant(c.clone())?;
            for &(v, e) in m.factors() {
                let x = self.atom(v)?;
                let power = self.pow(x, e.unsigned_abs())?;
                let power = match e < 0 {
                    true => self
                        .inv(power)?
                        .expect("an atom's power is not the constant 0"),
                    false => power,
                };
                term = self.mul(term, power)?;
            }
            sum = self.add(sum, term)?;
        }
        Ok(sum)
    }

    /// `id` with atoms replaced (`map(v)`: the node that stands for `v`, or `None` to keep
    /// it), as nodes of this graph: the composition without expanding (L* = T(q, V(q)ν) is T
    /// with each q̇ replaced by its row of V(q)ν). `Ok(None)` when a reciprocal's operand
    /// becomes the constant 0.
    ///
    /// # Errors
    /// [`TooManyNodes`] past the `u32` indexes.
    pub fn substitute(
        &mut self,
        id: Id,
        map: &dyn Fn(Var) -> Option<Id>,
    ) -> Result<Option<Id>, TooManyNodes> {
        let cone = self.cone(id);
        let mut image: HashMap<Id, Id> = HashMap::new();
        for i in (0..=id.index()).filter(|&i| cone[i]) {
            let me = Id(i as u32);
            let node = self.nodes[i].clone();
            let to = |j: &Id| image[j];
            let new = match node {
                Node::Const(_) => me,
                Node::Atom(v) => map(v).unwrap_or(me),
                Node::Add(a, b) => self.add(to(&a), to(&b))?,
                Node::Mul(a, b) => self.mul(to(&a), to(&b))?,
                Node::Neg(a) => self.neg(to(&a))?,
                Node::Inv(a) => match self.inv(to(&a))? {
                    Some(x) => x,
                    None => return Ok(None),
                },
            };
            image.insert(me, new);
        }
        Ok(Some(image[&id]))
    }

    /// The normal form of `id` as a rational function, within `work` units of the polynomial
    /// arithmetic's budget (the expanded form may be exponentially larger than the graph).
    ///
    /// # Errors
    /// [`Exhausted`] past the budget; `Ok(None)` when a reciprocal's operand is zero.
    pub fn expand(&self, id: Id, work: u64) -> Result<Option<RatFunc>, Exhausted> {
        let cone = self.cone(id);
        budget::within(work, || {
            self.fold(id, &cone, |node, v| match node {
                Node::Const(c) => Some(RatFunc::from(c.clone())),
                Node::Atom(x) => Some(RatFunc::var(*x)),
                Node::Add(a, b) => at(v, a).zip(at(v, b)).map(|(x, y)| x + y),
                Node::Mul(a, b) => at(v, a).zip(at(v, b)).map(|(x, y)| x * y),
                Node::Neg(a) => at(v, a).map(|x| -x),
                Node::Inv(a) => at(v, a).and_then(RatFunc::recip),
            })
        })
    }

    /// One pass over the cone of `id` ([`Graph::cone`]), children first: `rule` gives a node's
    /// value from the values so far (`None`: undefined, and for the nodes outside the cone);
    /// the value of `id`.
    fn fold<T>(
        &self,
        id: Id,
        cone: &[bool],
        rule: impl Fn(&Node, &[Option<T>]) -> Option<T>,
    ) -> Option<T> {
        let mut values: Vec<Option<T>> = Vec::with_capacity(id.index() + 1);
        for (node, &needed) in self.nodes[..=id.index()].iter().zip(cone) {
            let value = if needed { rule(node, &values) } else { None };
            values.push(value);
        }
        values.pop().flatten()
    }

    /// The value of `id` mod p at the point `at`; `None` at a pole mod p or where an atom has
    /// no value.
    pub fn eval_mod(&self, id: Id, at: &dyn Fn(Var) -> Option<u64>) -> Option<u64> {
        let field = Field {
            p: modp::P,
            roots: Vec::new(),
        };
        self.values_in(id, &self.cone(id), &field, at)
    }

    /// The value of `id` in `f64` at `at` (each node once, in order).
    pub fn eval_f64(&self, id: Id, point: &dyn Fn(Var) -> f64) -> f64 {
        let value = self.fold(id, &self.cone(id), |node, v| {
            let x = |i: &Id| at(v, i).copied().unwrap_or(f64::NAN);
            Some(match node {
                Node::Const(c) => c.to_f64().unwrap_or(f64::NAN),
                Node::Atom(y) => point(*y),
                Node::Add(a, b) => x(a) + x(b),
                Node::Mul(a, b) => x(a) * x(b),
                Node::Neg(a) => -x(a),
                Node::Inv(a) => 1.0 / x(a),
            })
        });
        value.unwrap_or(f64::NAN)
    }

    /// A bound on the degree of the numerator of `id` (as a reduced fraction, over the
    /// variables drawn at a point: each symbol, and each angle's t, of which cos and sin are
    /// rational of degree 2), saturating at `u64::MAX`.
    pub fn degree_bound(&self, id: Id) -> u64 {
        // (numerator, denominator) degree bounds of each node.
        let bound = self.fold(id, &self.cone(id), |node, d| {
            let g = |i: &Id| -> (u64, u64) { at(d, i).copied().unwrap_or((0, 0)) };
            Some(match node {
                Node::Const(_) => (0, 0),
                Node::Atom(v) => match v.role() {
                    Role::Real | Role::NonZero => (1, 0),
                    Role::Cos | Role::Sin => (2, 2),
                    Role::Sqrt => (0, 0),
                },
                Node::Add(a, b) => {
                    let ((n1, d1), (n2, d2)) = (g(a), g(b));
                    (
                        n1.saturating_add(d2).max(n2.saturating_add(d1)),
                        d1.saturating_add(d2),
                    )
                }
                Node::Mul(a, b) => {
                    let ((n1, d1), (n2, d2)) = (g(a), g(b));
                    (n1.saturating_add(n2), d1.saturating_add(d2))
                }
                Node::Neg(a) => g(a),
                Node::Inv(a) => (g(a).1, g(a).0),
            })
        });
        bound.map_or(0, |(n, _)| n)
    }

    /// Whether `id` is the zero function, decided at up to `points` points, the k-th modulo
    /// the k-th prime below 2⁶¹ that has a square root of every radicand of the node (see
    /// [`Identity`] and the module documentation for what each answer means).
    pub fn zero_test(&self, id: Id, points: u32) -> Identity {
        let degree = self.degree_bound(id) as f64;
        let cone = self.cone(id);
        let radicands: Vec<u64> = self.nodes[..=id.index()]
            .iter()
            .zip(&cone)
            .filter(|(_, &c)| c)
            .filter_map(|(n, _)| match n {
                Node::Atom(v) => v.radicand().map(u64::from),
                _ => None,
            })
            .collect();
        let mut primes = Primes::below(1 << 61);
        let (mut zeros, mut error) = (0u32, 1.0f64);
        for k in 0..u64::from(points) {
            let Some(field) = primes.next_with_roots(&radicands) else {
                break;
            };
            let at = |v: Var| field.value(v, k);
            match self.values_in(id, &cone, &field, &at) {
                Some(0) => {
                    zeros += 1;
                    error *= (degree / field.p as f64).min(1.0);
                }
                Some(_) => return Identity::NonZero { point: k },
                None => {}
            }
        }
        match zeros {
            0 => Identity::Undecided,
            _ => Identity::ZeroWithError {
                points: zeros,
                error,
            },
        }
    }

    /// The value of `id` in `field` at `at`, over the cone's nodes.
    fn values_in(
        &self,
        id: Id,
        cone: &[bool],
        field: &Field,
        point: &dyn Fn(Var) -> Option<u64>,
    ) -> Option<u64> {
        self.fold(id, cone, |node, v| {
            let x = |i: &Id| at(v, i).copied();
            match node {
                Node::Const(c) => field.rational(c),
                Node::Atom(y) => point(*y),
                Node::Add(a, b) => x(a).zip(x(b)).map(|(p, q)| field.add(p, q)),
                Node::Mul(a, b) => x(a).zip(x(b)).map(|(p, q)| field.mul(p, q)),
                Node::Neg(a) => x(a).map(|p| field.sub(0, p)),
                Node::Inv(a) => x(a).and_then(|p| field.inv(p)),
            }
        })
    }

    /// ∂/∂s of `id` for the symbol `s` (a coordinate enters through its cos and sin, and by
    /// itself), as nodes of this graph.
    ///
    /// # Errors
    /// [`TooManyNodes`] past the `u32` indexes.
    pub fn diff(&mut self, id: Id, s: SymbolId) -> Result<Id, TooManyNodes> {
        let zero = self.constant(Q::int(0))?;
        let one = self.constant(Q::int(1))?;
        let mut memo: HashMap<Id, Id> = HashMap::new();
        let cone = self.cone(id);
        for i in (0..=id.index()).filter(|&i| cone[i]) {
            let me = Id(i as u32);
            let node = self.nodes[i].clone();
            let d = |j: &Id| memo[j];
            let derivative = match node {
                Node::Const(_) => zero,
                Node::Atom(v) if v.symbol() != Some(s) => zero,
                Node::Atom(v) => match v.role() {
                    Role::Real | Role::NonZero => one,
                    Role::Cos => {
                        let sin = self.atom(Var::sin(s))?;
                        self.neg(sin)?
                    }
                    Role::Sin => self.atom(Var::cos(s))?,
                    Role::Sqrt => zero,
                },
                Node::Add(a, b) => self.add(d(&a), d(&b))?,
                Node::Mul(a, b) => {
                    let (da, db) = (d(&a), d(&b));
                    let x = self.mul(da, b)?;
                    let y = self.mul(a, db)?;
                    self.add(x, y)?
                }
                Node::Neg(a) => self.neg(d(&a))?,
                Node::Inv(a) => {
                    // (1/a)' = −a'·(1/a)².
                    let square = self.mul(me, me)?;
                    let t = self.mul(d(&a), square)?;
                    self.neg(t)?
                }
            };
            memo.insert(me, derivative);
        }
        Ok(memo[&id])
    }
}

/// The value of node `i` in a [`Graph::fold`]'s values so far.
fn at<'v, T>(values: &'v [Option<T>], i: &Id) -> Option<&'v T> {
    values[i.index()].as_ref()
}

/// The prime field F_p, p < 2⁶², in `u128` arithmetic.
struct Field {
    p: u64,
    /// A square root of each radicand the point needs, mod p.
    roots: Vec<(u64, u64)>,
}

impl Field {
    fn add(&self, a: u64, b: u64) -> u64 {
        ((u128::from(a) + u128::from(b)) % u128::from(self.p)) as u64
    }

    fn sub(&self, a: u64, b: u64) -> u64 {
        ((u128::from(a) + u128::from(self.p) - u128::from(b)) % u128::from(self.p)) as u64
    }

    fn mul(&self, a: u64, b: u64) -> u64 {
        ((u128::from(a) * u128::from(b)) % u128::from(self.p)) as u64
    }

    fn pow(&self, mut a: u64, mut e: u64) -> u64 {
        let mut r = 1;
        while e > 0 {
            if e & 1 == 1 {
                r = self.mul(r, a);
            }
            a = self.mul(a, a);
            e >>= 1;
        }
        r
    }

    fn inv(&self, a: u64) -> Option<u64> {
        (a % self.p != 0).then(|| self.pow(a, self.p - 2))
    }

    fn residue(&self, n: &num_bigint::BigInt) -> u64 {
        let p = num_bigint::BigInt::from(self.p);
        (((n % &p) + &p) % &p).to_u64().unwrap_or(0)
    }

    /// A rational mod p (`None` when p divides its denominator).
    fn rational(&self, c: &Q) -> Option<u64> {
        let n = self.residue(&c.numer());
        let d = self.inv(self.residue(&c.denom()))?;
        Some(self.mul(n, d))
    }

    /// A square root of n mod p (Tonelli–Shanks), or `None` when n is not a square mod p.
    fn sqrt(&self, n: u64) -> Option<u64> {
        let (p, n) = (self.p, n % self.p);
        if n == 0 {
            return Some(0);
        }
        if self.pow(n, (p - 1) / 2) != 1 {
            return None;
        }
        let (mut q, mut s) = (p - 1, 0u32);
        while q % 2 == 0 {
            q /= 2;
            s += 1;
        }
        let z = (2..p).find(|&z| self.pow(z, (p - 1) / 2) == p - 1)?;
        let (mut m, mut c, mut t, mut r) = (
            s,
            self.pow(z, q),
            self.pow(n, q),
            self.pow(n, q.div_ceil(2)),
        );
        while t != 1 {
            let mut i = 0;
            let mut t2 = t;
            while t2 != 1 {
                t2 = self.mul(t2, t2);
                i += 1;
                if i == m {
                    return None;
                }
            }
            let b = self.pow(c, 1u64 << (m - i - 1));
            m = i;
            c = self.mul(b, b);
            t = self.mul(t, c);
            r = self.mul(r, b);
        }
        Some(r)
    }

    /// The value of a variable at the k-th point: a symbol uniform by a fixed hash of the
    /// variable and k, an angle's cosine and sine from one t on the circle
    /// ((1 − t²)/(1 + t²), 2t/(1 + t²)), √n its square root mod p.
    fn value(&self, v: Var, k: u64) -> Option<u64> {
        if let Some(n) = v.radicand() {
            let n = u64::from(n);
            return self.roots.iter().find(|(m, _)| *m == n).map(|(_, r)| *r);
        }
        let h = |x: u64| {
            let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        // cos q and sin q of one symbol share their t; the symbol q itself (an atom of its own,
        // independent of cos q and sin q in the ring) takes another value, so that no relation
        // between them holds at the point that does not hold in the ring.
        let symbol = v.symbol().map_or(u64::MAX, |s| s.index() as u64);
        let angle = u64::from(matches!(v.role(), Role::Cos | Role::Sin));
        let t = h(symbol.wrapping_mul(0x1_0000_0001) ^ h(k) ^ h(angle + 2)) % self.p;
        match v.role() {
            Role::Real | Role::NonZero => Some(t),
            Role::Cos | Role::Sin => {
                let t2 = self.mul(t, t);
                let d = self.inv(self.add(1, t2))?;
                match v.role() {
                    Role::Cos => Some(self.mul(self.sub(1, t2), d)),
                    _ => Some(self.mul(self.mul(2, t), d)),
                }
            }
            Role::Sqrt => None,
        }
    }
}

/// The primes below a bound, descending (Miller–Rabin, deterministic for 64 bits).
struct Primes {
    next: u64,
}

impl Primes {
    fn below(bound: u64) -> Primes {
        Primes { next: bound - 1 }
    }

    /// The next prime (descending) at which every radicand has a square root, its field with
    /// the roots; `None` after 1000 candidates without one.
    fn next_with_roots(&mut self, radicands: &[u64]) -> Option<Field> {
        for _ in 0..1000 {
            let p = self.next;
            self.next = self.next.checked_sub(1)?;
            if !super::radical::is_prime_u64(p) {
                continue;
            }
            let mut field = Field {
                p,
                roots: Vec::new(),
            };
            let roots: Option<Vec<(u64, u64)>> = radicands
                .iter()
                .map(|&n| field.sqrt(n).map(|r| (n, r)))
                .collect();
            if let Some(roots) = roots {
                field.roots = roots;
                return Some(field);
            }
        }
        None
    }
}
