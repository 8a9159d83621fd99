//! The first Lyapunov coefficient at a Hopf point given exactly: the point is ν(x) on a
//! family at a real algebraic value x of its parameter (with rational parameters), and l₁ is
//! computed in exact arithmetic over ℚ[x, ω₀, i] with ω₀² = v(x), i² = −1, then enclosed
//! between rationals with certified bounds (interval evaluation at a refined isolating
//! interval of x). Its sign is decided, not estimated.
//!
//! Kuznetsov's formula (normalization as in the facade's `numeric::hopf`: ⟨q, q⟩ = 1,
//! ⟨p, q⟩ = 1) is rewritten without divisions: with any q ≠ 0 in ker(J − iω₀I) and p ≠ 0 in
//! ker(Jᵀ + iω₀I), the adjugates adj J and adj M of J and M = 2iω₀I − J,
//!
//! l₁ = Re[N·conj(s)] / (2ω₀ · det J · |det M|² · |s|² · ⟨q, q⟩), s = ⟨p, q⟩,
//!
//! N = ⟨p, C(q, q, q̄)⟩ det J |det M|² − 2⟨p, B(q, adj J·B(q, q̄))⟩ |det M|²
//!     + ⟨p, B(q̄, adj M·B(q, q))⟩ det J conj(det M),
//!
//! which is the formula with q/‖q‖ and p/conj(s) (l₁ is homogeneous of degree 0 in p and in q
//! under this quotient). The eigenvectors are columns of adj(J − iω₀I) and adj(Jᵀ + iω₀I). For
//! n = 3, ω₀² is the sum of the principal 2×2 minors of J (at a Hopf point μ³ − tr J μ² + E₂μ
//! − det J = (μ² + E₂)(μ − tr J)); for n = 2 it is det J.

use super::taylor::TaylorData;
use crate::algebra::univariate::{RealAlgebraic, UPoly};
use crate::algebra::{Monomial, Poly, RatFunc, Role, Sign, Symbols, Var, Q};
use num_traits::{One, ToPrimitive, Zero};
use std::fmt;

/// Why the exact coefficient could not be computed.
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum ExactL1Error {
    /// Only two- and three-dimensional states are handled.
    Dimension(usize),
    /// After substitution an entry of J, B or C has a denominator that depends on x, or a
    /// symbol other than x remains.
    NotPolynomialInX {
        /// The symbol left or "the denominator".
        what: String,
    },
    /// ω₀² = v(x) is not positive at the point: no pair ±iω₀.
    NoImaginaryPair,
    /// The sign is not decided at the finest enclosure tried (l₁ may be 0, or det J = 0).
    Undecided,
    /// Every column of an adjugate vanishes at the point (a multiple eigenvalue).
    Degenerate,
    /// The exact arithmetic used up its budget of work.
    TooLarge(crate::algebra::budget::Exhausted),
}

impl fmt::Display for ExactL1Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExactL1Error::Dimension(n) => write!(
                f,
                "the exact first Lyapunov coefficient handles 2 or 3 state variables, not {n}"
            ),
            ExactL1Error::NotPolynomialInX { what } => write!(
                f,
                "after substituting the parameters, {what} is not a polynomial in the family's \
                 parameter"
            ),
            ExactL1Error::NoImaginaryPair => {
                f.write_str("ω₀² is not positive at the point: no pair ±iω₀")
            }
            ExactL1Error::Undecided => {
                f.write_str("the sign of l₁ is not decided at the finest enclosure tried")
            }
            ExactL1Error::Degenerate => f.write_str("the adjugate vanishes at the point"),
            ExactL1Error::TooLarge(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ExactL1Error {}

/// l₁ enclosed between rationals, and its sign.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct ExactL1 {
    /// −1, or 1.
    pub sign: i8,
    /// lo ≤ l₁ ≤ hi.
    pub lo: Q,
    /// Upper bound.
    pub hi: Q,
    /// ω₀² = v(x), as a polynomial in x.
    pub omega0_squared: UPoly,
}

impl ExactL1 {
    /// The midpoint of the enclosure as a float.
    pub fn value(&self) -> f64 {
        ((&self.lo + &self.hi) * Q::from_i128(1, 2))
            .to_f64()
            .unwrap_or(f64::NAN)
    }
}

/// The arithmetic of ℚ[x, Z, I] with Z² = v(x), I² = −1, on `Poly` in three variables.
struct Ring {
    x: Var,
    /// The root's square-free polynomial: x is reduced modulo it (only values at the root
    /// matter), so products stay of low degree in x.
    modulus: UPoly,
    z: Var,
    i: Var,
    v: Poly,
}

impl Ring {
    /// The normal form: Z and I at exponent 0 or 1.
    fn reduce(&self, p: &Poly) -> Poly {
        self.reduce_x(&self.reduce_zi(p))
    }
    fn reduce_x(&self, p: &Poly) -> Poly {
        let d = self.modulus.degree().unwrap_or(0) as i32;
        if d == 0 || p.degree(self.x).unwrap_or(0) < d {
            return p.clone();
        }
        let mut acc = Poly::zero();
        for (k, c) in p.coefficients_in(self.x) {
            let xk = UPoly::new(
                (0..=k)
                    .map(|j| if j == k { Q::one() } else { Q::zero() })
                    .collect(),
            );
            let r = xk.div_rem(&self.modulus).1.to_poly(self.x);
            acc = &acc + &(&c * &r);
        }
        acc
    }
    fn reduce_zi(&self, p: &Poly) -> Poly {
        if p.degree(self.z).unwrap_or(0) <= 1 && p.degree(self.i).unwrap_or(0) <= 1 {
            return p.clone();
        }
        let mut acc = Poly::zero();
        for (m, c) in p.terms() {
            let ez = m.exponent(self.z);
            let ei = m.exponent(self.i);
            let rest = m
                .with_exponent(self.z, ez % 2)
                .with_exponent(self.i, ei % 2);
            let sign = if (ei / 2) % 2 == 1 {
                -c.clone()
            } else {
                c.clone()
            };
            let t = &Poly::term(rest, sign) * &self.v.pow((ez / 2) as u32);
            acc = &acc + &t;
        }
        acc
    }
    fn mul(&self, a: &Poly, b: &Poly) -> Poly {
        self.reduce(&(a * b))
    }
    fn conj(&self, a: &Poly) -> Poly {
        a.subs(self.i, &-&Poly::var(self.i))
    }
    fn re(&self, a: &Poly) -> Poly {
        a.coefficient(self.i, 0)
    }
    fn iz(&self) -> Poly {
        Poly::term(
            Monomial::from_factors(vec![(self.z, 1), (self.i, 1)]),
            Q::one(),
        )
    }
    fn det(&self, m: &[Vec<Poly>]) -> Poly {
        match m.len() {
            0 => Poly::one(),
            1 => m[0][0].clone(),
            2 => &self.mul(&m[0][0], &m[1][1]) - &self.mul(&m[0][1], &m[1][0]),
            n => {
                let mut acc = Poly::zero();
                for j in 0..n {
                    let minor: Vec<Vec<Poly>> = m[1..]
                        .iter()
                        .map(|r| (0..n).filter(|&k| k != j).map(|k| r[k].clone()).collect())
                        .collect();
                    let t = self.mul(&m[0][j], &self.det(&minor));
                    acc = if j % 2 == 0 { &acc + &t } else { &acc - &t };
                }
                acc
            }
        }
    }
    /// adj(m)[i][j] = (−1)^{i+j} det(m without row j and column i).
    fn adjugate(&self, m: &[Vec<Poly>]) -> Vec<Vec<Poly>> {
        let n = m.len();
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let minor: Vec<Vec<Poly>> = (0..n)
                            .filter(|&r| r != j)
                            .map(|r| {
                                (0..n)
                                    .filter(|&c| c != i)
                                    .map(|c| m[r][c].clone())
                                    .collect()
                            })
                            .collect();
                        let d = self.det(&minor);
                        if (i + j) % 2 == 0 {
                            d
                        } else {
                            -&d
                        }
                    })
                    .collect()
            })
            .collect()
    }
    fn mat_vec(&self, m: &[Vec<Poly>], v: &[Poly]) -> Vec<Poly> {
        m.iter()
            .map(|r| {
                r.iter()
                    .zip(v)
                    .fold(Poly::zero(), |acc, (a, b)| &acc + &self.mul(a, b))
            })
            .collect()
    }
    /// ⟨u, w⟩ = Σ conj(u_k) w_k.
    fn dot(&self, u: &[Poly], w: &[Poly]) -> Poly {
        u.iter().zip(w).fold(Poly::zero(), |acc, (a, b)| {
            &acc + &self.mul(&self.conj(a), b)
        })
    }
}

/// A rational interval [lo, hi].
#[derive(Clone, Debug)]
struct Iv(Q, Q);

impl Iv {
    fn add(&self, o: &Iv) -> Iv {
        Iv(&self.0 + &o.0, &self.1 + &o.1)
    }
    fn mul(&self, o: &Iv) -> Iv {
        let c = [
            &self.0 * &o.0,
            &self.0 * &o.1,
            &self.1 * &o.0,
            &self.1 * &o.1,
        ];
        let lo = c.iter().min().cloned().unwrap_or_else(Q::zero);
        let hi = c.iter().max().cloned().unwrap_or_else(Q::zero);
        Iv(lo, hi)
    }
    fn point(q: &Q) -> Iv {
        Iv(q.clone(), q.clone())
    }
    fn horner(p: &UPoly, x: &Iv) -> Iv {
        let mut acc = Iv::point(&Q::zero());
        for c in p.coefficients().iter().rev() {
            acc = acc.mul(x).add(&Iv::point(c));
        }
        acc
    }
}

/// Rational bounds a ≤ √lo, √hi ≤ b (0 ≤ lo ≤ hi), dyadic with `bits` fractional bits.
fn sqrt_bounds(iv: &Iv, bits: u32) -> Iv {
    let scale = Q::from_integer(num_bigint::BigInt::one() << bits);
    let floor_sqrt = |v: &Q| -> num_bigint::BigInt {
        // ⌊√(v·4^bits)⌋ = ⌊√⌊v·4^bits⌋⌋.
        let t = v * &(&scale * &scale);
        let n = t.numer() / t.denom();
        if n.sign() == num_bigint::Sign::Minus {
            num_bigint::BigInt::zero()
        } else {
            n.sqrt()
        }
    };
    let lo = Q::from_integer(floor_sqrt(&iv.0)) / scale.clone();
    let hi = (Q::from_integer(floor_sqrt(&iv.1)) + Q::one()) / scale;
    Iv(lo, hi)
}

/// The exact l₁ at the point `state` (ν as functions of `x` and the other symbols), with
/// `values` substituting every symbol but x and the state (rational constants, or functions of
/// x such as u₂ = g(ω)), at the real algebraic x = `root`. `symbols` must contain x.
pub fn exact_first_lyapunov(
    taylor: &TaylorData,
    symbols: &Symbols,
    x: Var,
    state: &[RatFunc],
    values: &dyn Fn(Var) -> Option<RatFunc>,
    root: &RealAlgebraic,
) -> Result<ExactL1, ExactL1Error> {
    let work = crate::algebra::budget::ANALYSIS;
    crate::algebra::budget::within(work, || {
        exact_first_lyapunov_unbounded(taylor, symbols, x, state, values, root)
    })
    .map_err(ExactL1Error::TooLarge)?
}

fn exact_first_lyapunov_unbounded(
    taylor: &TaylorData,
    symbols: &Symbols,
    x: Var,
    state: &[RatFunc],
    values: &dyn Fn(Var) -> Option<RatFunc>,
    root: &RealAlgebraic,
) -> Result<ExactL1, ExactL1Error> {
    let n = taylor.dim();
    if !(2..=3).contains(&n) {
        return Err(ExactL1Error::Dimension(n));
    }
    let mut table = symbols.clone();
    let zi = super::fresh_symbol(&mut table, "omega0", Sign::Positive);
    let ii = super::fresh_symbol(&mut table, "imaginary_unit", Sign::Real);
    let (z, i) = (table.var(zi), table.var(ii));
    let at = |e: &RatFunc| -> Result<Poly, ExactL1Error> {
        let s = e
            .subs(&|v| {
                if v == x || v.role() == Role::Sqrt {
                    return None;
                }
                taylor
                    .state
                    .iter()
                    .position(|s| *s == v)
                    .map(|k| state[k].clone())
                    .or_else(|| values(v))
            })
            .ok_or(ExactL1Error::NotPolynomialInX {
                what: "an entry (division by zero)".into(),
            })?;
        // Values may themselves contain symbols that `values` knows (u₃ = −ρu₁).
        let mut s = s;
        for _ in 0..3 {
            if s.vars().into_iter().all(|v| v == x) {
                break;
            }
            s = s.subs(&|v| if v == x { None } else { values(v) }).ok_or(
                ExactL1Error::NotPolynomialInX {
                    what: "an entry (division by zero)".into(),
                },
            )?;
        }
        if let Some(v) = s.vars().into_iter().find(|&v| v != x) {
            return Err(ExactL1Error::NotPolynomialInX {
                what: format!("the symbol {}", symbols.get_var(v).name),
            });
        }
        let d = s
            .denom()
            .as_constant()
            .ok_or(ExactL1Error::NotPolynomialInX {
                what: "the denominator".into(),
            })?;
        Ok(s.numer().scale(&d.recip()))
    };
    let jac: Vec<Vec<Poly>> = taylor
        .jacobian
        .iter()
        .map(|r| r.iter().map(&at).collect::<Result<_, _>>())
        .collect::<Result<_, _>>()?;
    let pair = |j: usize, k: usize| {
        let (j, k) = if j <= k { (j, k) } else { (k, j) };
        j * n - j * (j + 1) / 2 + k
    };
    let second: Vec<Vec<Poly>> = taylor
        .second
        .iter()
        .map(|r| r.iter().map(&at).collect::<Result<_, _>>())
        .collect::<Result<_, _>>()?;
    let third: Vec<Vec<Poly>> = taylor
        .third
        .iter()
        .map(|r| r.iter().map(&at).collect::<Result<_, _>>())
        .collect::<Result<_, _>>()?;
    let triple = |a: usize, b: usize, c: usize| {
        let mut t = [a, b, c];
        t.sort_unstable();
        let mut k = 0;
        for j in 0..n {
            for kk in j..n {
                for l in kk..n {
                    if [j, kk, l] == t {
                        return k;
                    }
                    k += 1;
                }
            }
        }
        unreachable!("a sorted triple of indices below n")
    };
    let v = if n == 3 {
        let m = |a: usize, b: usize| &(&jac[a][a] * &jac[b][b]) - &(&jac[a][b] * &jac[b][a]);
        &(&m(0, 1) + &m(0, 2)) + &m(1, 2)
    } else {
        &(&jac[0][0] * &jac[1][1]) - &(&jac[0][1] * &jac[1][0])
    };
    let modulus = if root.poly.degree().unwrap_or(0) >= 1 {
        root.poly.clone()
    } else {
        UPoly::default()
    };
    let ring = Ring {
        x,
        modulus: modulus.clone(),
        z,
        i,
        v: UPoly::from_poly(&v, x)
            .map(|u| {
                if modulus.is_zero() {
                    u
                } else {
                    u.div_rem(&modulus).1
                }
            })
            .map(|u| u.to_poly(x))
            .unwrap_or(v),
    };
    // Float approximations at the root, to choose nonvanishing adjugate columns.
    let xf = ((&root.lo + &root.hi) * Q::from_i128(1, 2))
        .to_f64()
        .unwrap_or(f64::NAN);
    let vf = UPoly::from_poly(&ring.v, x)
        .map(|u| u.eval(&Q::from_float(xf).unwrap_or_else(Q::zero)))
        .and_then(|q| q.to_f64())
        .unwrap_or(f64::NAN);
    if vf.is_nan() || vf <= 0.0 {
        return Err(ExactL1Error::NoImaginaryPair);
    }
    let zf = vf.sqrt();
    let absf = |p: &Poly| -> f64 {
        let (mut re, mut im) = (0.0, 0.0);
        for (m, c) in p.terms() {
            let mut t = c.to_f64().unwrap_or(f64::NAN) * xf.powi(m.exponent(x));
            t *= zf.powi(m.exponent(z));
            if m.exponent(i) == 1 {
                im += t;
            } else {
                re += t;
            }
        }
        (re * re + im * im).sqrt()
    };
    let best_column = |adj: &[Vec<Poly>]| -> Result<Vec<Poly>, ExactL1Error> {
        let norms: Vec<f64> = (0..n)
            .map(|c| (0..n).map(|r| absf(&adj[r][c]).powi(2)).sum::<f64>())
            .collect();
        let c = (0..n)
            .max_by(|&a, &b| norms[a].total_cmp(&norms[b]))
            .filter(|&c| norms[c] > 0.0)
            .ok_or(ExactL1Error::Degenerate)?;
        Ok((0..n).map(|r| adj[r][c].clone()).collect())
    };
    let iz = ring.iz();
    let shifted = |sign: bool, transpose: bool| -> Vec<Vec<Poly>> {
        (0..n)
            .map(|r| {
                (0..n)
                    .map(|c| {
                        let e = if transpose { &jac[c][r] } else { &jac[r][c] };
                        if r == c {
                            if sign {
                                e + &iz
                            } else {
                                e - &iz
                            }
                        } else {
                            e.clone()
                        }
                    })
                    .collect()
            })
            .collect()
    };
    let q = best_column(&ring.adjugate(&shifted(false, false)))?;
    let p = best_column(&ring.adjugate(&shifted(true, true)))?;
    let qb: Vec<Poly> = q.iter().map(|e| ring.conj(e)).collect();
    let bil = |a: &[Poly], b: &[Poly]| -> Vec<Poly> {
        (0..n)
            .map(|r| {
                let mut acc = Poly::zero();
                for j in 0..n {
                    for k in 0..n {
                        let s = &second[r][pair(j, k)];
                        if !s.is_zero() {
                            acc = &acc + &ring.mul(&ring.mul(&a[j], &b[k]), s);
                        }
                    }
                }
                acc
            })
            .collect()
    };
    let tri = |a: &[Poly], b: &[Poly], c: &[Poly]| -> Vec<Poly> {
        (0..n)
            .map(|r| {
                let mut acc = Poly::zero();
                for j in 0..n {
                    for k in 0..n {
                        for l in 0..n {
                            let s = &third[r][triple(j, k, l)];
                            if !s.is_zero() {
                                let t = ring.mul(&ring.mul(&a[j], &b[k]), &ring.mul(&c[l], s));
                                acc = &acc + &t;
                            }
                        }
                    }
                }
                acc
            })
            .collect()
    };
    let det_j = ring.det(&jac);
    let adj_j = ring.adjugate(&jac);
    let two_iz = &iz + &iz;
    let m: Vec<Vec<Poly>> = (0..n)
        .map(|r| {
            (0..n)
                .map(|c| {
                    let e = -&jac[r][c];
                    if r == c {
                        &e + &two_iz
                    } else {
                        e
                    }
                })
                .collect()
        })
        .collect();
    let det_m = ring.det(&m);
    let adj_m = ring.adjugate(&m);
    let det_m_bar = ring.conj(&det_m);
    let det_m_abs2 = ring.re(&ring.mul(&det_m, &det_m_bar));
    let h11 = ring.mat_vec(&adj_j, &bil(&q, &qb));
    let h20 = ring.mat_vec(&adj_m, &bil(&q, &q));
    let t1 = ring.mul(
        &ring.dot(&p, &tri(&q, &q, &qb)),
        &ring.mul(&det_j, &det_m_abs2),
    );
    let t2 = ring.mul(&ring.dot(&p, &bil(&q, &h11)), &det_m_abs2);
    let t3 = ring.mul(
        &ring.dot(&p, &bil(&qb, &h20)),
        &ring.mul(&det_j, &det_m_bar),
    );
    let nn = &(&t1 - &(&t2 + &t2)) + &t3;
    let s = ring.dot(&p, &q);
    let numer = ring.re(&ring.mul(&nn, &ring.conj(&s)));
    let s_abs2 = ring.re(&ring.mul(&s, &ring.conj(&s)));
    let qq = ring.re(&ring.dot(&q, &q));
    let two_z = Poly::term(Monomial::var(z, 1), Q::int(2));
    let denom = ring.mul(
        &ring.mul(&two_z, &det_j),
        &ring.mul(&det_m_abs2, &ring.mul(&s_abs2, &qq)),
    );
    // α + βZ over rational intervals of x, refined until numerator and denominator exclude 0.
    let split = |p: &Poly| -> Result<(UPoly, UPoly), ExactL1Error> {
        let part = |k| {
            UPoly::from_poly(&p.coefficient(z, k), x).ok_or(ExactL1Error::NotPolynomialInX {
                what: "the coefficient".into(),
            })
        };
        Ok((part(0)?, part(1)?))
    };
    // Only the values at the root matter: reduce modulo its (square-free) polynomial, which
    // keeps the interval evaluation short (degree below that of the root's polynomial).
    let modp = |u: UPoly| {
        if root.poly.degree().unwrap_or(0) >= 1 {
            u.div_rem(&root.poly).1
        } else {
            u
        }
    };
    let (na, nb) = split(&numer)?;
    let (da, db) = split(&denom)?;
    let (na, nb, da, db) = (modp(na), modp(nb), modp(da), modp(db));
    let v_u = modp(
        UPoly::from_poly(&ring.v, x).ok_or(ExactL1Error::NotPolynomialInX {
            what: "ω₀²".into(),
        })?,
    );
    let mut r = root.clone();
    for bits in [32u32, 64, 128, 256, 512] {
        let w = Q::from_integer(num_bigint::BigInt::one())
            / Q::from_integer(num_bigint::BigInt::one() << bits);
        r.refine(&w);
        let xi = Iv(r.lo.clone(), r.hi.clone());
        let vi = Iv::horner(&v_u, &xi);
        if !vi.0.is_positive() {
            continue;
        }
        let zi = sqrt_bounds(&vi, bits + 8);
        let num = Iv::horner(&na, &xi).add(&Iv::horner(&nb, &xi).mul(&zi));
        let den = Iv::horner(&da, &xi).add(&Iv::horner(&db, &xi).mul(&zi));
        let excludes = |iv: &Iv| iv.0.is_positive() || iv.1.is_negative();
        if excludes(&num) && excludes(&den) {
            // num/den over intervals that exclude 0.
            let c = [
                &num.0 / &den.0,
                &num.0 / &den.1,
                &num.1 / &den.0,
                &num.1 / &den.1,
            ];
            let lo = c.iter().min().cloned().unwrap_or_else(Q::zero);
            let hi = c.iter().max().cloned().unwrap_or_else(Q::zero);
            let sign = if lo.is_positive() { 1 } else { -1 };
            return Ok(ExactL1 {
                sign,
                lo,
                hi,
                omega0_squared: v_u,
            });
        }
    }
    Err(ExactL1Error::Undecided)
}
