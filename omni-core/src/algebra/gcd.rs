//! Multivariate polynomial GCD over ℚ and exact division.
//!
//! A gcd goes down a ladder: cheap proofs first (a monomial operand, coprime images mod p in
//! every shared variable, contents, coprime images in the main variable), then the heuristic
//! gcd (`heuristic.rs`, accepted with a proof), then Brown's dense modular gcd (`modular.rs`:
//! images mod word-size primes, evaluation and interpolation, Chinese remaindering, accepted
//! when it divides both operands), and the primitive remainder sequence only when the modular
//! path refuses (past its bounds on primes and work, see
//! [`MAX_DEGREE`], [`MAX_PRIMES`] and [`MAX_WORK`]).
//!
//! These routines work in the free polynomial ring: every variable, atoms included, is an
//! independent indeterminate, and exponents are nonnegative. The arithmetic of [`Poly`] is that
//! of the normal-form ring (sin² = 1 − cos², (√p)² = p), whose products would break a remainder
//! sequence over operands with such atoms; so the public entry points rename every algebraic
//! atom to a fresh plain variable first and rename back after (see [`FreeAtoms`]). The result
//! divides both operands in the free ring, hence in the normal-form ring too. The
//! rational-function layer only calls them on operands free of algebraic atoms (see
//! `ratfunc.rs`), where the free-ring GCD is the GCD of the normal-form ring.

mod heuristic;
mod modular;

pub use modular::{MAX_DEGREE, MAX_PRIMES, MAX_WORK};

use super::poly::{Monomial, Poly, Q};
use super::var::{Role, Var};
use num_traits::{One, Zero};

/// Coefficients of `p` as a polynomial in `x`, index = exponent (exponents must be ≥ 0).
fn univariate(p: &Poly, x: Var) -> Vec<Poly> {
    let groups = p.coefficients_in(x);
    let deg = groups.last().map(|g| g.0).unwrap_or(0);
    debug_assert!(groups.first().map(|g| g.0 >= 0).unwrap_or(true));
    let mut v = vec![Poly::zero(); deg as usize + 1];
    for (e, c) in groups {
        v[e as usize] = c;
    }
    v
}

fn from_univariate(c: &[Poly], x: Var) -> Poly {
    let mut acc = Poly::zero();
    for (e, ce) in c.iter().enumerate() {
        if !ce.is_zero() {
            acc = &acc + &ce.mul_monomial(&Monomial::var(x, e as i32));
        }
    }
    acc
}

fn trim(c: &mut Vec<Poly>) {
    while c.len() > 1 && c.last().map(|p| p.is_zero()).unwrap_or(false) {
        c.pop();
    }
}

fn max_var(a: &Poly, b: &Poly) -> Option<Var> {
    let va = a.vars().into_iter().next_back();
    let vb = b.vars().into_iter().next_back();
    va.max(vb)
}

/// Normalizes a GCD: coprime integer coefficients, positive leading coefficient.
fn normalize(p: Poly) -> Poly {
    p.primitive_integer().1
}

/// The greatest common divisor of two polynomials with nonnegative exponents, normalized to
/// coprime integer coefficients and a positive leading coefficient; `gcd(0, 0) = 0`.
///
/// The gcd of the free ring, where every atom (sin θ, cos θ, √p) is an indeterminate: it
/// divides both operands (in the free ring and in the normal-form ring) and every common
/// divisor of the free ring divides it. A factor that exists only through the relations
/// sin² = 1 − cos² or (√p)² = p is not found (gcd(x² − 2, x − √2) = 1).
///
/// Under a [`budget`](super::budget) the gcd is [`gcd_within`] what is left of it (the
/// remainder sequence, whose coefficients can grow without a useful bound, is not used), and a
/// refusal ends the computation under the budget.
pub fn gcd(a: &Poly, b: &Poly) -> Poly {
    if super::budget::active() {
        // The cheap proofs before the modular gcd (coprime images in each variable, contents,
        // deflation) read each operand once per variable.
        let vars = a.vars().len().max(b.vars().len()) as u64 + 1;
        super::budget::charge_terms(((a.len() + b.len()) as u64).saturating_mul(vars));
        let left = super::budget::left().unwrap_or(0);
        let cell = std::cell::Cell::new(left);
        let g = gcd_within(a, b, &cell);
        super::budget::settle(cell.get());
        return g.unwrap_or_else(|| super::budget::exhaust());
    }
    gcd_by(a, b, Method::Auto).expect("the automatic ladder ends in the remainder sequence")
}

/// How [`gcd_by`] computes the gcds that the cheap proofs (a monomial operand, contents,
/// coprime images mod p) leave open.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Method {
    /// What [`gcd`] does: a proof of coprimality by images in every variable first, then the
    /// heuristic gcd (accepted with a proof), else Brown's modular gcd,
    /// else (when the modular path refuses, see [`MAX_DEGREE`], [`MAX_PRIMES`], [`MAX_WORK`])
    /// the primitive remainder sequence.
    Auto,
    /// Brown's modular gcd alone: `None` when it refuses.
    Modular,
    /// The primitive remainder sequence alone (slow: its coefficients can grow exponentially).
    RemainderSequence,
    /// What [`gcd`] does without the remainder sequence: the proof of coprimality by images,
    /// the heuristic gcd, else the modular gcd, `None` when that refuses. What a bounded normal
    /// form uses, so that it ends.
    Bounded,
}

/// [`gcd`] by a chosen method, to compare the methods; `None` only when [`Method::Modular`]
/// refuses. Every method gives the same normalized gcd.
pub fn gcd_by(a: &Poly, b: &Poly, method: Method) -> Option<Poly> {
    gcd_mode(a, b, Mode { method, work: None })
}

/// [`gcd_by`] with [`Method::Bounded`] and its work charged to `budget`: every modular gcd on
/// the way takes its arithmetic (operations mod p, words of coefficients reduced) from it, and
/// the gcd is refused (`None`) when it runs out. The heuristic gcd keeps its own bound. What
/// the parser's normal forms use, all the gcds of one normal form sharing one budget.
pub fn gcd_within(a: &Poly, b: &Poly, budget: &std::cell::Cell<u64>) -> Option<Poly> {
    let mode = Mode {
        method: Method::Bounded,
        work: Some(budget),
    };
    gcd_mode(a, b, mode)
}

/// A method, and for a charged bounded gcd the budget its modular gcds take their work from.
#[derive(Clone, Copy)]
struct Mode<'a> {
    method: Method,
    work: Option<&'a std::cell::Cell<u64>>,
}

fn gcd_mode(a: &Poly, b: &Poly, mode: Mode) -> Option<Poly> {
    match FreeAtoms::of(&[a, b]) {
        None => gcd_free(a, b, mode),
        // Renamed back, the leading term may be another one: normalize again.
        Some(atoms) => Some(normalize(atoms.back(&gcd_free(
            &atoms.out(a),
            &atoms.out(b),
            mode,
        )?))),
    }
}

fn gcd_free(a: &Poly, b: &Poly, mode: Mode) -> Option<Poly> {
    let m = mode.method;
    if a.is_zero() {
        return Some(normalize(b.clone()));
    }
    if b.is_zero() {
        return Some(normalize(a.clone()));
    }
    if a.is_constant() || b.is_constant() {
        return Some(Poly::one());
    }
    if a == b {
        return Some(normalize(a.clone()));
    }
    // A monomial operand: the gcd is the monomial of minimal exponents.
    if a.len() == 1 || b.len() == 1 {
        let (m, other) = if a.len() == 1 { (a, b) } else { (b, a) };
        let mono = &m.terms()[0].0;
        let f: Vec<(Var, i32)> = mono
            .factors()
            .iter()
            .map(|&(v, e)| (v, e.min(other.min_degree(v).unwrap_or(0))))
            .filter(|x| x.1 > 0)
            .collect();
        return Some(Poly::term(Monomial::from_factors(f), Q::one()));
    }
    // Monomial contents apart: gcd_free(m·a', n·b') = gcd_free(m, n)·gcd_free(a', b') for monomials m, n
    // dividing every term, which lowers the degrees the recursion sees.
    let (ca, cb) = (monomial_content(a), monomial_content(b));
    if !ca.is_one() || !cb.is_one() {
        let common: Vec<(Var, i32)> = ca
            .factors()
            .iter()
            .map(|&(v, e)| (v, e.min(cb.exponent(v))))
            .filter(|x| x.1 > 0)
            .collect();
        let a1 = a.mul_monomial(&Poly::monomial_inverse(&ca));
        let b1 = b.mul_monomial(&Poly::monomial_inverse(&cb));
        return Some(normalize(
            gcd_free(&a1, &b1, mode)?.mul_monomial(&Monomial::from_factors(common)),
        ));
    }
    // Exponents that are all multiples of k in a variable: the gcd of the deflated operands,
    // inflated back, at a fraction of the degrees the modular gcd would interpolate.
    let ks = deflation(a, b);
    if !ks.is_empty() {
        let g = gcd_free(
            &rescale(a, &ks, Scale::Deflate),
            &rescale(b, &ks, Scale::Deflate),
            mode,
        )?;
        return Some(normalize(rescale(&g, &ks, Scale::Inflate)));
    }
    let (va, vb) = (a.vars(), b.vars());
    // Most gcds are trivial, and proving it variable by variable costs one evaluation of each
    // operand per shared variable, where the recursion below first computes the contents (gcds
    // of many large coefficients: minutes on the Cramer numerators of a train with two
    // trailers, docs/benchmarks.md).
    let proves_coprime = matches!(m, Method::Auto | Method::Bounded);
    if proves_coprime && coprime_in_every_variable(a, b, &va, &vb) {
        return Some(Poly::one());
    }
    // A common factor only involves the shared variables: reduce each operand to the gcd of its
    // coefficients with respect to the others.
    if va.iter().any(|v| !vb.contains(v)) {
        return gcd_over(a, &vb, b, mode);
    }
    if vb.iter().any(|v| !va.contains(v)) {
        return gcd_over(b, &va, a, mode);
    }
    let x = max_var(a, b).expect("nonconstant operands have variables");
    let (ina, inb) = (a.contains(x), b.contains(x));
    if !ina {
        return gcd_free(a, &content(&univariate(b, x), mode)?, mode);
    }
    if !inb {
        return gcd_free(&content(&univariate(a, x), mode)?, b, mode);
    }
    let ua = univariate(a, x);
    let ub = univariate(b, x);
    let ca = content(&ua, mode)?;
    let cb = content(&ub, mode)?;
    let c = gcd_free(&ca, &cb, mode)?;
    let pa = divide_coeffs(&ua, &ca);
    let pb = divide_coeffs(&ub, &cb);
    // Most gcds are trivial: coprime images mod p at a point where both leading coefficients
    // survive prove that the gcd has degree 0 in x (the image of the gcd divides both images
    // and keeps its degree), so it is the gcd of the contents.
    if coprime_images(&pa, &pb) {
        return Some(normalize(c));
    }
    if m == Method::Auto || m == Method::Bounded {
        if let Some(g) = certified_heuristic(&pa, &pb, x) {
            return Some(normalize(&g * &c));
        }
    }
    if m != Method::RemainderSequence {
        let (fa, fb) = (from_univariate(&pa, x), from_univariate(&pb, x));
        let g = match mode.work {
            Some(budget) => modular::gcd_charged(&fa, &fb, budget),
            None => modular::gcd(&fa, &fb),
        };
        match g {
            Some(g) => return Some(normalize(&g * &c)),
            None if m == Method::Modular || m == Method::Bounded => return None,
            // Refused (past the bounds on primes and work): the remainder sequence, which
            // always ends, however slowly.
            None => {}
        }
    }
    let g = prs_gcd(pa, pb, mode)?;
    Some(normalize(&from_univariate(&g, x) * &c))
}

/// gcd(a, b) of two primitive polynomials in x (coefficients in the other variables) by the
/// heuristic gcd, when its candidate is proved: it divides both, and the cofactors have coprime
/// images mod p in x (so their gcd is free of x, hence a constant, the operands being
/// primitive). `None` when the heuristic fails or the proof does not go through.
fn certified_heuristic(a: &[Poly], b: &[Poly], x: Var) -> Option<Poly> {
    let (fa, fb) = (
        from_univariate(a, x).primitive_integer().1,
        from_univariate(b, x).primitive_integer().1,
    );
    let h = heuristic::candidate(&fa, &fb)?;
    let (ca, cb) = (div_exact_free(&fa, &h)?, div_exact_free(&fb, &h)?);
    coprime_images(&univariate(&ca, x), &univariate(&cb, x)).then_some(h)
}

/// The variables x whose exponents in `a` and `b` (exponents ≥ 0) have a common divisor
/// k > 1, with that k: both operands are then polynomials F(xᵏ), G(xᵏ), and
/// gcd(F(xᵏ), G(xᵏ)) = gcd(F, G)(xᵏ). (gcd(F, G)(xᵏ) divides both. Conversely, write
/// F = H·F₁, G = H·G₁ with F₁, G₁ coprime; an irreducible common factor p(x) of F₁(xᵏ) and
/// G₁(xᵏ) gives, with ζ a primitive k-th root of unity, the common factor
/// N(x) = lcm_j p(ζʲx), defined over ℚ and invariant under x ↦ ζx up to a constant, so
/// N = xʳ·M(xᵏ): a nonconstant M(y) divides F₁ and G₁, and r > 0 makes y divide both; either
/// contradicts their coprimality.) The variables one at a time give the same for several.
/// SymPy's gcd deflates the same way (`dmp_deflate`).
fn deflation(a: &Poly, b: &Poly) -> Vec<(Var, i32)> {
    use num_integer::Integer;
    let mut k: std::collections::BTreeMap<Var, i32> = Default::default();
    for (m, _) in a.terms().iter().chain(b.terms()) {
        for &(v, e) in m.factors() {
            let g = k.entry(v).or_insert(0);
            *g = g.gcd(&e);
        }
    }
    // A variable absent from some term has exponent 0 there, which every k divides.
    k.into_iter().filter(|&(_, g)| g > 1).collect()
}

/// Which way [`rescale`] maps the exponents.
#[derive(Clone, Copy)]
enum Scale {
    /// e ↦ e / k (every e a multiple of k).
    Deflate,
    /// e ↦ e·k.
    Inflate,
}

/// `p` with the exponent of each variable of `ks` divided (or multiplied) by its k. Inflation
/// is applied only to a gcd of deflated operands, whose exponents are at most theirs, so the
/// products stay at most the original exponents.
fn rescale(p: &Poly, ks: &[(Var, i32)], scale: Scale) -> Poly {
    let map = |v: Var, e: i32| -> i32 {
        match ks.iter().find(|x| x.0 == v) {
            None => e,
            Some(&(_, k)) => match scale {
                Scale::Deflate => e / k,
                Scale::Inflate => e
                    .checked_mul(k)
                    .expect("a gcd's exponents are at most its operands'"),
            },
        }
    };
    Poly::from_terms(
        p.terms()
            .iter()
            .map(|(m, c)| {
                let f = m.factors().iter().map(|&(v, e)| (v, map(v, e))).collect();
                (Monomial::from_factors(f), c.clone())
            })
            .collect(),
    )
}

/// The monomial dividing every term (minimal exponent of each variable; exponents ≥ 0).
fn monomial_content(p: &Poly) -> Monomial {
    let mut f = Vec::new();
    for v in p.vars() {
        let e = p.min_degree(v).unwrap_or(0);
        if e > 0 {
            f.push((v, e));
        }
    }
    Monomial::from_factors(f)
}

/// gcd_free(p, other), where `keep` holds the variables of `other`: a common factor lies in those
/// variables, so it is the gcd of `other` with every coefficient of `p` viewed as a polynomial
/// in the remaining variables.
fn gcd_over(
    p: &Poly,
    keep: &std::collections::BTreeSet<Var>,
    other: &Poly,
    mode: Mode,
) -> Option<Poly> {
    let mut groups: std::collections::BTreeMap<Monomial, Vec<(Monomial, Q)>> = Default::default();
    for (m, c) in p.terms() {
        let (inside, outside) = m.split(|v| keep.contains(&v));
        groups.entry(outside).or_default().push((inside, c.clone()));
    }
    let mut coeffs: Vec<Poly> = groups.into_values().map(Poly::from_terms).collect();
    // Small coefficients first: they end the search soonest; `other` (often the larger
    // operand) enters last, unless the coefficients share a factor.
    coeffs.sort_by_key(|c| c.len());
    let mut g = Poly::zero();
    for c in &coeffs {
        g = gcd_free(&g, c, mode)?;
        if g.is_one() {
            return Some(g);
        }
    }
    gcd_free(&g, other, mode)
}

/// Whether `a` and `b` (nonconstant, exponents ≥ 0, variables `va` and `vb`) are proved
/// coprime: for every shared variable x, their images in x mod p, at a sample point where both
/// leading coefficients in x survive, are coprime. A common factor g has lc_x(g) dividing
/// lc_x(a) (Gauss's lemma, up to the integer content), so its image keeps its degree in x and
/// divides both images: coprime images prove deg_x g = 0. A g of degree 0 in every variable
/// is a constant. `false` proves nothing (an unlucky point, or a common factor).
fn coprime_in_every_variable(
    a: &Poly,
    b: &Poly,
    va: &std::collections::BTreeSet<Var>,
    vb: &std::collections::BTreeSet<Var>,
) -> bool {
    use super::modp;
    // The point, drawn once: a sine or cosine's value costs an inversion mod p.
    let values: Vec<(Var, Option<u64>)> =
        va.union(vb).map(|&v| (v, modp::sample(v, 101))).collect();
    let at = |v: Var| {
        values
            .binary_search_by_key(&v, |x| x.0)
            .ok()
            .and_then(|i| values[i].1)
    };
    va.intersection(vb).all(|&x| {
        let (Some(ia), Some(ib)) = (
            modp::univariate_image(a, x, &at),
            modp::univariate_image(b, x, &at),
        ) else {
            return false;
        };
        // The images have the operands' degrees in x unless a leading coefficient vanishes.
        let survives = |i: &[u64]| i.last().is_some_and(|&c| c != 0);
        survives(&ia) && survives(&ib) && modp::univariate_gcd_degree(ia, ib) == 0
    })
}

/// Whether two univariate polynomials (coefficients in the other variables) have coprime images
/// mod p at a sample point where both leading coefficients are nonzero. `true` proves that
/// their gcd is free of the main variable; `false` proves nothing.
fn coprime_images(a: &[Poly], b: &[Poly]) -> bool {
    use super::modp;
    for salt in 0..2u64 {
        let at = |v: Var| modp::sample(v, 101 + salt);
        let image = |c: &[Poly]| -> Option<Vec<u64>> {
            c.iter().map(|p| modp::eval_poly(p, &at)).collect()
        };
        let (Some(ia), Some(ib)) = (image(a), image(b)) else {
            return false;
        };
        if ia.last() == Some(&0) || ib.last() == Some(&0) {
            continue;
        }
        return modp::univariate_gcd_degree(ia, ib) == 0;
    }
    false
}

fn content(c: &[Poly], m: Mode) -> Option<Poly> {
    let mut g = Poly::zero();
    for p in c {
        if p.is_zero() {
            continue;
        }
        g = gcd_free(&g, p, m)?;
        if g.is_one() {
            break;
        }
    }
    Some(g)
}

fn divide_coeffs(c: &[Poly], d: &Poly) -> Vec<Poly> {
    c.iter()
        .map(|p| div_exact_free(p, d).expect("content divides every coefficient"))
        .collect()
}

/// The primitive part of a univariate polynomial over the ring of the other variables: divided
/// by the gcd of its coefficients, and by its numeric content, so that the integers of a
/// remainder sequence stay small.
fn primitive(c: Vec<Poly>, m: Mode) -> Option<Vec<Poly>> {
    let g = content(&c, m)?;
    let c = if g.is_one() || g.is_zero() {
        c
    } else {
        divide_coeffs(&c, &g)
    };
    // The numeric content: one rational dividing every coefficient of every term.
    let mut all = Vec::new();
    for p in &c {
        all.extend(p.terms().iter().cloned());
    }
    let (k, _) = Poly::from_terms(all).primitive_integer();
    if k.is_zero() || k.is_one() {
        return Some(c);
    }
    let inv = k.recip();
    Some(c.iter().map(|p| p.scale(&inv)).collect())
}

/// GCD of two primitive univariate polynomials (coefficients in the ring of the other
/// variables) by the primitive PRS.
fn prs_gcd(mut a: Vec<Poly>, mut b: Vec<Poly>, m: Mode) -> Option<Vec<Poly>> {
    trim(&mut a);
    trim(&mut b);
    if a.len() < b.len() {
        std::mem::swap(&mut a, &mut b);
    }
    loop {
        if b.len() == 1 {
            return Some(if b[0].is_zero() { a } else { vec![Poly::one()] });
        }
        let r = prem(&a, &b);
        if r.len() == 1 && r[0].is_zero() {
            return Some(b);
        }
        if r.len() == 1 {
            return Some(vec![Poly::one()]);
        }
        a = b;
        b = primitive(r, m)?;
    }
}

/// A pseudo-remainder: lc(b)^k · a mod b for some k ≥ 0.
fn prem(a: &[Poly], b: &[Poly]) -> Vec<Poly> {
    let mut r: Vec<Poly> = a.to_vec();
    let db = b.len() - 1;
    let lb = &b[db];
    while r.len() > db && !(r.len() == 1 && r[0].is_zero()) {
        let dr = r.len() - 1;
        let lr = r[dr].clone();
        let shift = dr - db;
        for c in r.iter_mut() {
            *c = &*c * lb;
        }
        for (i, bc) in b.iter().enumerate() {
            r[i + shift] = &r[i + shift] - &(&lr * bc);
        }
        debug_assert!(r[dr].is_zero());
        r.pop();
        if r.is_empty() {
            r.push(Poly::zero());
        }
        trim(&mut r);
        if r.len() <= db {
            break;
        }
    }
    trim(&mut r);
    r
}

/// Exact quotient `a / b` when `b` divides `a` in the free ring; `None` otherwise.
///
/// # Panics
/// If `b` is zero.
pub fn div_exact(a: &Poly, b: &Poly) -> Option<Poly> {
    assert!(!b.is_zero(), "division by the zero polynomial");
    // A divisor without algebraic atoms never meets a reduction (a reduced monomial times an
    // atom-free one is reduced), so only a divisor with atoms needs the free renaming.
    if !b.contains_where(|v| v.is_algebraic()) {
        return div_exact_free(a, b);
    }
    let atoms = FreeAtoms::of(&[a, b]).expect("the divisor has an atom");
    div_exact_free(&atoms.out(a), &atoms.out(b)).map(|q| atoms.back(&q))
}

fn div_exact_free(a: &Poly, b: &Poly) -> Option<Poly> {
    assert!(!b.is_zero(), "division by the zero polynomial");
    if a.is_zero() {
        return Some(Poly::zero());
    }
    if let Some(c) = b.as_constant() {
        return Some(a.scale(&c.recip()));
    }
    if a == b {
        return Some(Poly::one());
    }
    let x = max_var(a, b)?;
    if !b.contains(x) {
        let mut acc = Poly::zero();
        for (e, ce) in a.coefficients_in(x) {
            let qd = div_exact_free(&ce, b)?;
            acc = &acc + &qd.mul_monomial(&Monomial::var(x, e));
        }
        return Some(acc);
    }
    if !a.contains(x) {
        return None;
    }
    let mut r = univariate(a, x);
    let ub = univariate(b, x);
    let db = ub.len() - 1;
    if r.len() - 1 < db {
        return None;
    }
    let mut quot = vec![Poly::zero(); r.len() - db];
    while r.len() > db && !(r.len() == 1 && r[0].is_zero()) {
        let dr = r.len() - 1;
        if r[dr].is_zero() {
            r.pop();
            continue;
        }
        let qc = div_exact_free(&r[dr], &ub[db])?;
        let shift = dr - db;
        for (i, bc) in ub.iter().enumerate() {
            r[i + shift] = &r[i + shift] - &(&qc * bc);
        }
        quot[shift] = qc;
        r.pop();
    }
    if r.iter().any(|c| !c.is_zero()) {
        return None;
    }
    Some(from_univariate(&quot, x))
}

/// Exact quotient `a / b` in the ring of normal forms (Laurent in the `NonZero` variables,
/// sin² = 1 − cos², (√n)² = n), when `b` divides `a` there; `None` otherwise.
///
/// Algebraic atoms are removed from the divisor by multiplying both operands by its
/// conjugates; the divisor is then atom-free, so the free-ring quotient is the ring quotient.
///
/// # Panics
/// If `b` is zero.
pub fn divide(a: &Poly, b: &Poly) -> Option<Poly> {
    assert!(!b.is_zero(), "division by the zero polynomial");
    if a.is_zero() {
        return Some(Poly::zero());
    }
    if let Some(c) = b.as_constant() {
        return Some(a.scale(&c.recip()));
    }
    // Often the free-ring quotient already is the ring quotient: try it before conjugating.
    if b.contains_where(|v| v.is_algebraic()) {
        if let Some(q) = divide_free(a, b) {
            return Some(q);
        }
    }
    let (mut a, mut b) = (a.clone(), b.clone());
    while let Some(conj) = b.rationalizing_conjugate() {
        a = &a * &conj;
        b = &b * &conj;
    }
    divide_free(&a, &b)
}

/// The free-ring quotient of Laurent polynomials: both are shifted to nonnegative exponents by
/// units (monomials in invertible variables) and divided exactly.
fn divide_free(a: &Poly, b: &Poly) -> Option<Poly> {
    let ma = Poly::monomial_inverse(&a.nonzero_monomial_content());
    let mb = Poly::monomial_inverse(&b.nonzero_monomial_content());
    let q = div_exact(&a.mul_monomial(&ma), &b.mul_monomial(&mb))?;
    let q = q
        .mul_monomial(&mb)
        .mul_monomial(&Poly::monomial_inverse(&ma));
    // The free-ring product must reproduce `a` in normal form (it does unless a reduction
    // sin² → 1 − cos² was involved, in which case the ring quotient is found by conjugates).
    if b.contains_where(|v| v.is_algebraic()) && &(&q * b) != a {
        return None;
    }
    Some(q)
}

/// The least common multiple, normalized as [`gcd`].
pub fn lcm(a: &Poly, b: &Poly) -> Poly {
    if a.is_zero() || b.is_zero() {
        return Poly::zero();
    }
    let g = gcd(a, b);
    normalize(&div_exact(a, &g).expect("gcd divides") * b)
}

/// The algebraic atoms of some operands, each paired with a fresh plain variable: the free
/// ring's view of them, in which products never reduce.
///
/// The fresh variables are `Real` symbols with the largest indices not used by a `Real`
/// variable of the operands, so they differ from every variable there. The free images of
/// reduced polynomials are reduced after renaming back, since a free divisor of a polynomial
/// has no higher degree in any atom than the polynomial (0 or 1).
struct FreeAtoms {
    /// (atom, fresh variable), sorted by atom.
    pairs: Vec<(Var, Var)>,
}

impl FreeAtoms {
    /// `None` when no operand has an algebraic atom.
    fn of(ps: &[&Poly]) -> Option<FreeAtoms> {
        let mut vars = std::collections::BTreeSet::new();
        for p in ps {
            vars.extend(p.vars());
        }
        let atoms: Vec<Var> = vars.iter().copied().filter(|v| v.is_algebraic()).collect();
        if atoms.is_empty() {
            return None;
        }
        let used: std::collections::BTreeSet<u32> = vars
            .iter()
            .filter(|v| v.role() == Role::Real)
            .map(|v| v.raw())
            .collect();
        let fresh = (0..=u32::MAX).rev().filter(|i| !used.contains(i));
        let pairs = atoms
            .into_iter()
            .zip(fresh)
            .map(|(a, index)| (a, Var::from_parts(index, Role::Real)))
            .collect();
        Some(FreeAtoms { pairs })
    }

    fn rename(p: &Poly, f: impl Fn(Var) -> Var) -> Poly {
        let terms = p
            .terms()
            .iter()
            .map(|(m, c)| {
                let f = m.factors().iter().map(|&(v, e)| (f(v), e)).collect();
                (Monomial::from_factors(f), c.clone())
            })
            .collect();
        Poly::from_terms(terms)
    }

    /// The free image: atoms replaced by their fresh variables.
    fn out(&self, p: &Poly) -> Poly {
        Self::rename(p, |v| {
            self.pairs
                .binary_search_by_key(&v, |x| x.0)
                .map_or(v, |k| self.pairs[k].1)
        })
    }

    /// Back from the free ring: fresh variables replaced by their atoms.
    fn back(&self, p: &Poly) -> Poly {
        Self::rename(p, |v| {
            self.pairs.iter().find(|x| x.1 == v).map_or(v, |x| x.0)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(i: u32) -> Poly {
        Poly::var(Var::from_parts(i, Role::Real))
    }

    #[test]
    fn gcd_of_products() {
        let (x, y, z) = (v(0), v(1), v(2));
        let g = &(&x * &y) + &Poly::int(1);
        let a = &g * &(&x + &z);
        let b = &g * &(&y - &z);
        assert_eq!(gcd(&a, &b), g);
        assert!(gcd(&(&x + &y), &(&x - &y)).is_one());
        assert!(Q::zero().is_zero());
    }
}
