//! Tests of the exact algebra: ring laws, normal forms, derivatives, GCD, printing and parsing,
//! matrices and sign proofs.

use omni::core::algebra::{
    div_exact, divide, gcd, lcm, parse_str, q, Format, Matrix, Monomial, Poly, Printer, RatFunc,
    Role, Scope, Sign, SymbolId, SymbolKind, Symbols, Var, Q,
};
use omni_core::algebra::gcd::{gcd_by, Method};
use omni_core::algebra::radical::sqrt_rational;
use omni_core::algebra::sign::{provably_nonpositive, provably_positive};
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------------
// Variables of the ring tests (the ring works on bare `Var`s; their handles come from `id`).
// ---------------------------------------------------------------------------------------------

/// Symbol index of the real variable `x`.
const X: u32 = 0;
/// Symbol index of the real variable `y`.
const Y: u32 = 1;
/// Symbol index of the nonzero variable `Λ` (same index as the atom √2, on purpose).
const LAMBDA: u32 = 2;
/// Symbol index of the angle `θ` (same index as the atom √3, on purpose).
const THETA: u32 = 3;
/// Symbol index of the real variable `z` of the GCD tests.
const Z: u32 = 4;

/// The handle of the symbol at a position: the ring needs no table, but handles come from one,
/// so these are the handles of a table of ten anonymous symbols.
fn id(index: u32) -> SymbolId {
    thread_local! {
        static IDS: Vec<SymbolId> = {
            let mut t = Symbols::new();
            (0..10)
                .map(|k| t.add(&format!("s{k}"), SymbolKind::Other, Sign::Real))
                .collect()
        };
    }
    IDS.with(|ids| ids[index as usize])
}

fn real(index: u32) -> Var {
    Var::real(id(index))
}

fn nonzero(index: u32) -> Var {
    Var::nonzero(id(index))
}

fn cos(index: u32) -> Var {
    Var::cos(id(index))
}

fn sin(index: u32) -> Var {
    Var::sin(id(index))
}

/// The atom √p of a prime p.
fn sqrt(p: u32) -> Var {
    Var::sqrt(p).expect("√ atoms are primes")
}

/// √n of any positive integer, in normal form (a rational times prime atoms).
fn root(n: i64) -> Poly {
    sqrt_rational(&q(n, 1))
        .expect("small radicand")
        .numer()
        .clone()
}

/// The polynomial `v`.
fn var(v: Var) -> Poly {
    Poly::var(v)
}

/// The polynomial `v^e` (any exponent the role allows).
fn pw(v: Var, e: i32) -> Poly {
    Poly::term(Monomial::var(v, e), q(1, 1))
}

/// The constant `n/d`.
fn rat(n: i64, d: i64) -> Poly {
    Poly::constant(q(n, d))
}

fn int(n: i64) -> Poly {
    Poly::int(n)
}

fn rf(p: Poly) -> RatFunc {
    RatFunc::from(p)
}

fn frac(n: Poly, d: Poly) -> RatFunc {
    RatFunc::new(n, d)
}

// ---------------------------------------------------------------------------------------------
// Strategies.
// ---------------------------------------------------------------------------------------------

fn coefficient() -> impl Strategy<Value = Q> {
    (-6i64..=6, 1i64..=4).prop_map(|(n, d)| q(n, d))
}

/// One raw (unreduced) term over x, y, Λ (negative exponents allowed), cos θ, sin θ (squares
/// allowed, so that reduction is exercised) and optionally √2 or √3 (squares allowed).
fn raw_term() -> impl Strategy<Value = (Monomial, Q)> {
    (
        coefficient(),
        [0i32..=2, 0..=2, -2..=2, 0..=2, 0..=2, 0..=2],
        0usize..3,
    )
        .prop_map(|(c, [ex, ey, el, ec, es, er], root)| {
            let mut f = vec![
                (real(X), ex),
                (real(Y), ey),
                (nonzero(LAMBDA), el),
                (cos(THETA), ec),
                (sin(THETA), es),
            ];
            if root > 0 {
                f.push((sqrt([2, 3][root - 1]), er));
            }
            (Monomial::from_factors(f), c)
        })
}

/// A raw term of low degree (exponents −1..=1 for Λ, 0..=1 otherwise), for the rational-function
/// tests where sums of fractions multiply denominators together.
fn small_raw_term() -> impl Strategy<Value = (Monomial, Q)> {
    (
        coefficient(),
        [0i32..=1, 0..=1, -1..=1, 0..=1, 0..=1],
        0usize..3,
    )
        .prop_map(|(c, [ex, ey, el, ec, es], root)| {
            let mut f = vec![
                (real(X), ex),
                (real(Y), ey),
                (nonzero(LAMBDA), el),
                (cos(THETA), ec),
                (sin(THETA), es),
            ];
            if root > 0 {
                f.push((sqrt([2, 3][root - 1]), 1));
            }
            (Monomial::from_factors(f), c)
        })
}

fn raw_terms(max: usize) -> impl Strategy<Value = Vec<(Monomial, Q)>> {
    prop::collection::vec(raw_term(), 0..=max)
}

/// A random polynomial of the ring tests, in normal form.
fn poly() -> impl Strategy<Value = Poly> {
    raw_terms(4).prop_map(Poly::from_terms)
}

/// A random nonzero polynomial of low degree with at most two terms, with any atoms (so that
/// building a fraction over it rationalizes sin and √).
fn small_nonzero_poly() -> impl Strategy<Value = Poly> {
    prop::collection::vec(small_raw_term(), 1..=2)
        .prop_map(Poly::from_terms)
        .prop_filter("nonzero", |p| !p.is_zero())
}

/// A random rational function whose denominator may hold any atom (for tests that only build
/// fractions).
fn general_ratfunc() -> impl Strategy<Value = RatFunc> {
    (
        prop::collection::vec(small_raw_term(), 0..=3).prop_map(Poly::from_terms),
        small_nonzero_poly(),
    )
        .prop_map(|(n, d)| frac(n, d))
}

/// A random simple denominator: at most two terms, each of degree ≤ 1 in x, Λ and cos θ.
///
/// Denominators are kept this small (no sin, no √, which rationalization would square) so that
/// the proptest cases stay fast in debug builds; larger ones once took minutes, before the gcd
/// set monomial contents apart (the regression test is
/// `gcd_laws::derivative_of_a_product_with_trig_denominators_terminates`).
fn simple_denominator() -> impl Strategy<Value = Poly> {
    let term = (coefficient(), [0i32..=1, 0..=1, 0..=1]).prop_map(|(c, [ex, el, ec])| {
        let f = vec![(real(X), ex), (nonzero(LAMBDA), el), (cos(THETA), ec)];
        (Monomial::from_factors(f), c)
    });
    prop::collection::vec(term, 1..=2)
        .prop_map(Poly::from_terms)
        .prop_filter("nonzero", |p| !p.is_zero())
}

/// A random rational function for arithmetic: numerator with every atom, simple denominator.
fn ratfunc() -> impl Strategy<Value = RatFunc> {
    (
        prop::collection::vec(small_raw_term(), 0..=3).prop_map(Poly::from_terms),
        simple_denominator(),
    )
        .prop_map(|(n, d)| frac(n, d))
}

/// A random atom-free polynomial in the plain real variables x, y, z (for the GCD).
fn plain_poly() -> impl Strategy<Value = Poly> {
    prop::collection::vec((coefficient(), [0i32..=2, 0..=2, 0..=1]), 0..=3).prop_map(|ts| {
        Poly::from_terms(
            ts.into_iter()
                .map(|(c, [a, b, d])| {
                    let m = Monomial::from_factors(vec![(real(X), a), (real(Y), b), (real(Z), d)]);
                    (m, c)
                })
                .collect(),
        )
    })
}

fn nonzero_plain_poly() -> impl Strategy<Value = Poly> {
    plain_poly().prop_filter("nonzero", |p| !p.is_zero())
}

/// Numeric values of the ring variables (θ = 0.7).
fn value(v: Var) -> f64 {
    if let Some(n) = v.radicand() {
        return f64::from(n).sqrt();
    }
    let index = v.symbol().map(|s| s.index() as u32);
    match (index.expect("a symbol or √p"), v.role()) {
        (X, Role::Real) => 0.3,
        (Y, Role::Real) => -1.1,
        (LAMBDA, Role::NonZero) => 1.7,
        (THETA, Role::Real) => 0.7,
        (THETA, Role::Cos) => 0.7f64.cos(),
        (THETA, Role::Sin) => 0.7f64.sin(),
        _ => panic!("no test value for {v:?}"),
    }
}

/// Runs `f` on a helper thread; `None` if it has not finished after `secs` seconds (the thread
/// is then abandoned, so that a hang fails the test instead of stalling the suite).
fn within<T: Send + 'static>(secs: u64, f: impl FnOnce() -> T + Send + 'static) -> Option<T> {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(std::time::Duration::from_secs(secs)).ok()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

// ---------------------------------------------------------------------------------------------
// 1. Ring laws.
// ---------------------------------------------------------------------------------------------

mod ring {
    use super::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn addition_is_commutative_and_associative(a in poly(), b in poly(), c in poly()) {
            prop_assert_eq!(&a + &b, &b + &a);
            prop_assert_eq!(&(&a + &b) + &c, &a + &(&b + &c));
        }

        #[test]
        fn multiplication_is_commutative_and_associative(a in poly(), b in poly(), c in poly()) {
            prop_assert_eq!(&a * &b, &b * &a);
            prop_assert_eq!(&(&a * &b) * &c, &a * &(&b * &c));
        }

        #[test]
        fn multiplication_distributes(a in poly(), b in poly(), c in poly()) {
            prop_assert_eq!(&a * &(&b + &c), &(&a * &b) + &(&a * &c));
            prop_assert_eq!(&(&a - &b) * &c, &(&a * &c) - &(&b * &c));
        }

        #[test]
        fn neutral_elements_and_inverse(a in poly()) {
            prop_assert_eq!(&a + &Poly::zero(), a.clone());
            prop_assert_eq!(&a * &Poly::one(), a.clone());
            prop_assert!((&a * &Poly::zero()).is_zero());
            prop_assert!((&a + &(-&a)).is_zero());
            prop_assert_eq!(&a - &a, Poly::zero());
            prop_assert_eq!(-(-a.clone()), a.clone());
        }

        #[test]
        fn powers_are_repeated_products(a in poly(), n in 0u32..4) {
            let mut acc = Poly::one();
            for _ in 0..n {
                acc = &acc * &a;
            }
            prop_assert_eq!(a.pow(n), acc);
        }

        #[test]
        fn reduction_preserves_the_value(raw in raw_terms(4)) {
            let direct: f64 = raw
                .iter()
                .map(|(m, c)| {
                    let c: f64 = c.numer().to_string().parse::<f64>().unwrap()
                        / c.denom().to_string().parse::<f64>().unwrap();
                    m.factors().iter().fold(c, |acc, &(v, e)| acc * value(v).powi(e))
                })
                .sum();
            let p = Poly::from_terms(raw);
            prop_assert!(close(p.eval_f64(&value), direct), "{} vs {}", p.eval_f64(&value), direct);
        }

        #[test]
        fn normal_form_invariants(a in poly(), b in poly()) {
            let p = &a * &b;
            let mut last: Option<&Monomial> = None;
            for (m, c) in p.terms() {
                prop_assert!(*c != q(0, 1));
                if let Some(l) = last {
                    prop_assert!(l < m, "terms not strictly increasing");
                }
                last = Some(m);
                for &(v, e) in m.factors() {
                    prop_assert!(e != 0);
                    match v.role() {
                        Role::Sin | Role::Sqrt => prop_assert_eq!(e, 1),
                        Role::Real | Role::Cos => prop_assert!(e > 0),
                        Role::NonZero => {}
                    }
                    if v.role() == Role::Sqrt {
                        // Each √ atom is the root of a prime (several may occur: √2·√3).
                        let n = v.radicand().expect("the radicand of a √ atom");
                        prop_assert!(n >= 2 && (2..n).all(|k| n % k != 0), "√{} not prime", n);
                    }
                }
            }
        }

        #[test]
        fn product_value_is_product_of_values(a in poly(), b in poly()) {
            let (va, vb) = (a.eval_f64(&value), b.eval_f64(&value));
            prop_assert!(close((&a * &b).eval_f64(&value), va * vb));
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]

        #[test]
        fn ratfunc_field_laws(a in ratfunc(), b in ratfunc(), c in ratfunc()) {
            prop_assert_eq!(&a + &b, &b + &a);
            prop_assert_eq!(&a * &b, &b * &a);
            prop_assert_eq!(&(&a + &b) + &c, &a + &(&b + &c));
            prop_assert_eq!(&(&a * &b) * &c, &a * &(&b * &c));
            prop_assert_eq!(&a * &(&b + &c), &(&a * &b) + &(&a * &c));
            prop_assert!((&a - &a).is_zero());
            prop_assert_eq!(&a * &RatFunc::one(), a.clone());
            prop_assert_eq!(&a + &RatFunc::zero(), a.clone());
            if !a.is_zero() {
                prop_assert!((&a / &a).is_one());
                prop_assert_eq!(a.recip().unwrap().recip().unwrap(), a.clone());
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 2. Normal form: equal values are equal structures.
// ---------------------------------------------------------------------------------------------

mod normal_form {
    use super::*;

    #[test]
    fn pythagoras_is_one() {
        let (s, c) = (var(sin(THETA)), var(cos(THETA)));
        assert_eq!(&(&s * &s) + &(&c * &c), Poly::one());
        assert_eq!(pw(sin(THETA), 2), &int(1) - &(&c * &c));
        // sin³θ = sinθ − sinθ·cos²θ.
        assert_eq!(pw(sin(THETA), 3), &s - &(&s * &(&c * &c)));
    }

    #[test]
    fn square_roots() {
        let (r2, r3, r6) = (var(sqrt(2)), var(sqrt(3)), root(6));
        assert_eq!(&r3 * &r3, int(3));
        assert_eq!(&r2 * &r3, r6);
        assert_eq!(&r2 * &r6, &int(2) * &r3);
        assert_eq!(&r6 * &r6, int(6));
        // √2⁻¹ = √2/2 (the transient negative exponent is reduced away).
        assert_eq!(pw(sqrt(2), -1), &rat(1, 2) * &r2);
        assert_eq!(pw(sqrt(3), 3), &int(3) * &r3);
    }

    #[test]
    fn sqrt_of_squarefree_and_rational_radicands() {
        let symbols = Symbols::new();
        let scope = Scope::everything(&symbols);
        let p = |s: &str| parse_str(s, &scope).unwrap();
        assert_eq!(p("sqrt(3)"), rf(var(sqrt(3))));
        assert_eq!(p("sqrt(1/2)"), rf(&rat(1, 2) * &var(sqrt(2))));
        assert_eq!(p("sqrt(2)*sqrt(6)"), rf(&int(2) * &var(sqrt(3))));
        assert_eq!(p("sqrt(3)^2"), RatFunc::int(3));
        assert_eq!(p("1/sqrt(2)"), rf(&rat(1, 2) * &var(sqrt(2))));
        assert_eq!(p("1/(1 + sqrt(2))"), rf(&var(sqrt(2)) - &int(1)));
    }

    #[test]
    fn sqrt_of_non_squarefree_radicand_is_reduced() {
        let symbols = Symbols::new();
        let scope = Scope::everything(&symbols);
        let p = |s: &str| parse_str(s, &scope).unwrap();
        assert_eq!(p("sqrt(12)"), rf(&int(2) * &var(sqrt(3))));
        assert_eq!(p("sqrt(4)"), RatFunc::int(2));
        assert_eq!(p("sqrt(1)"), RatFunc::one());
        assert_eq!(p("sqrt(3/4)"), rf(&rat(1, 2) * &var(sqrt(3))));
        assert_eq!(sqrt_rational(&q(8, 1)), Ok(rf(&int(2) * &var(sqrt(2)))));
        assert!((&p("sqrt(12)") - &p("2*sqrt(3)")).is_zero());
    }

    #[test]
    fn trig_fraction_cancels() {
        let (s, c) = (var(sin(THETA)), var(cos(THETA)));
        let one_minus_c2 = &int(1) - &(&c * &c);
        assert_eq!(frac(one_minus_c2, s.clone()), rf(s.clone()));
        let lhs = frac(s.clone(), &int(1) - &c);
        let rhs = frac(&int(1) + &c, s.clone());
        assert_eq!(lhs, rhs);
        // The canonical denominator is free of sin and normalized: −1 + cos θ.
        assert_eq!(lhs.denom(), &(&c - &int(1)));
        assert_eq!(lhs.numer(), &(-&s));
        // tan θ · cot θ = 1.
        assert!((&frac(s.clone(), c.clone()) * &frac(c, s)).is_one());
    }

    #[test]
    fn polynomial_fraction_cancels() {
        let (x, y) = (var(real(X)), var(real(Y)));
        let n = &(&x * &x) - &(&y * &y);
        assert_eq!(frac(n, &x - &y), rf(&x + &y));
        assert_eq!(
            frac(&(&x * &y) + &x, &(&int(2) * &y) + &int(2)),
            rf(&rat(1, 2) * &x)
        );
        // Denominators are made primitive with a positive leading coefficient.
        let r = frac(x.clone(), &(&rat(-2, 3) * &y) + &rat(4, 3));
        assert_eq!(r.denom(), &(&y - &int(2)));
        assert_eq!(r.numer(), &(&rat(-3, 2) * &x));
    }

    #[test]
    fn nonzero_monomials_move_to_the_numerator() {
        let l = var(nonzero(LAMBDA));
        assert_eq!(frac(l.clone(), &l * &l), rf(pw(nonzero(LAMBDA), -1)));
        let x = var(real(X));
        let r = frac(x.clone(), &(&l * &l) + &(&l * &x));
        assert_eq!(r.numer(), &(&x * &pw(nonzero(LAMBDA), -1)));
        assert_eq!(r.denom(), &(&l + &x));
        // A Real variable is not invertible: x/x² keeps x in the denominator.
        assert_eq!(frac(x.clone(), &x * &x), frac(int(1), x));
    }

    #[test]
    fn radicals_leave_the_denominator() {
        let x = var(real(X));
        let r = frac(x.clone(), &x + &var(sqrt(2)));
        assert_eq!(r.denom(), &(&(&x * &x) - &int(2)));
        assert_eq!(r.numer(), &(&(&x * &x) - &(&x * &var(sqrt(2)))));
        assert_eq!(frac(int(1), var(sqrt(3))), rf(&rat(1, 3) * &var(sqrt(3))));
        // Several radicals: 1/(√2 + √3) = √3 − √2, 1/(1 + √2 + √3) = (2 + √2 − √6)/4.
        let (r2, r3, r6) = (var(sqrt(2)), var(sqrt(3)), root(6));
        assert_eq!(frac(int(1), &r2 + &r3), rf(&r3 - &r2));
        let d = &(&int(1) + &r2) + &r3;
        let r = frac(int(1), d.clone());
        assert_eq!(r, rf(&(&(&int(2) + &r2) - &r6) * &rat(1, 4)));
        assert!((&r * &rf(d)).is_one());
        // sin and √ together: 1/(sin θ + √2) = (√2 − sin θ)/(1 + cos²θ).
        let (s, c) = (var(sin(THETA)), var(cos(THETA)));
        let r = frac(int(1), &s + &r2);
        assert_eq!(r.denom(), &(&int(1) + &(&c * &c)));
        assert_eq!(r.numer(), &(&r2 - &s));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn product_over_factor_is_the_polynomial(p in poly(), d in small_nonzero_poly()) {
            prop_assert_eq!(frac(&p * &d, d), rf(p));
        }

        #[test]
        fn ratfunc_canonical_invariants(r in general_ratfunc()) {
            let d = r.denom();
            prop_assert!(d.is_polynomial());
            prop_assert!(!d.contains_where(|v| v.is_algebraic()));
            prop_assert!(d.nonzero_monomial_content().is_one());
            prop_assert_eq!(&d.primitive_integer().1, d);
            if r.numer().is_zero() {
                prop_assert!(r.denom().is_one());
            }
        }

        #[test]
        fn ratfunc_value_is_preserved(p in poly(), d in small_nonzero_poly()) {
            let dv = d.eval_f64(&value);
            prop_assume!(dv.abs() > 1e-3);
            let r = frac(p.clone(), d);
            prop_assert!(close(r.eval_f64(&value), p.eval_f64(&value) / dv));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 3. Derivatives.
// ---------------------------------------------------------------------------------------------

mod derivative {
    use super::*;

    /// d/dθ of the symbol θ (its plain variable and its sin/cos atoms).
    fn dt(p: &Poly) -> Poly {
        p.diff_symbol(id(THETA))
    }

    /// A polynomial that also contains θ itself next to its trigonometric atoms.
    fn with_theta() -> impl Strategy<Value = Poly> {
        (poly(), poly()).prop_map(|(a, b)| &a + &(&b * &var(real(THETA))))
    }

    #[test]
    fn trig_rules() {
        let (s, c) = (var(sin(THETA)), var(cos(THETA)));
        assert_eq!(dt(&s), c.clone());
        assert_eq!(dt(&c), -&s);
        // d/dθ sin²θ = 2 sinθ cosθ, although sin²θ is stored as 1 − cos²θ.
        assert_eq!(dt(&(&s * &s)), &int(2) * &(&s * &c));
        // d/dθ (θ sinθ) = sinθ + θ cosθ.
        let t = var(real(THETA));
        assert_eq!(dt(&(&t * &s)), &s + &(&t * &c));
        // Other angles and plain variables are constants.
        assert!(var(sin(X)).diff_symbol(id(THETA)).is_zero());
        assert!(var(real(X)).diff_symbol(id(THETA)).is_zero());
    }

    #[test]
    fn laurent_and_radical_rules() {
        let l = nonzero(LAMBDA);
        assert_eq!(pw(l, -1).diff_var(l), -&pw(l, -2));
        assert_eq!(pw(l, -1).diff_symbol(id(LAMBDA)), -&pw(l, -2));
        // √2 shares the index 2 with Λ but is a constant.
        let p = &var(sqrt(2)) * &var(l);
        assert_eq!(p.diff_symbol(id(LAMBDA)), var(sqrt(2)));
        assert_eq!(p.diff_var(l), var(sqrt(2)));
        // √3 shares the index 3 with θ but is a constant.
        assert!(var(sqrt(3)).diff_symbol(id(THETA)).is_zero());
    }

    #[test]
    fn quotient_rule_examples() {
        let c = var(cos(THETA));
        let s = var(sin(THETA));
        // d/dθ 1/(1 − cosθ) = −sinθ/(1 − cosθ)².
        let r = frac(int(1), &int(1) - &c);
        let expected = frac(-&s, (&int(1) - &c).pow(2));
        assert_eq!(r.diff_symbol(id(THETA)), expected);
        // d/dθ tanθ = 1/cos²θ.
        assert_eq!(
            frac(s, c.clone()).diff_symbol(id(THETA)),
            frac(int(1), &c * &c)
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn linearity(p in with_theta(), r in with_theta(), a in coefficient(), b in coefficient()) {
            let combo = &p.scale(&a) + &r.scale(&b);
            prop_assert_eq!(dt(&combo), &dt(&p).scale(&a) + &dt(&r).scale(&b));
            let x = real(X);
            prop_assert_eq!(combo.diff_var(x), &p.diff_var(x).scale(&a) + &r.diff_var(x).scale(&b));
        }

        #[test]
        fn product_rule(p in with_theta(), r in with_theta()) {
            prop_assert_eq!(dt(&(&p * &r)), &(&dt(&p) * &r) + &(&p * &dt(&r)));
            let l = nonzero(LAMBDA);
            prop_assert_eq!(
                (&p * &r).diff_var(l),
                &(&p.diff_var(l) * &r) + &(&p * &r.diff_var(l))
            );
        }

        #[test]
        fn chain_rule_through_powers(p in poly(), n in 1u32..4) {
            let expected = &(&int(i64::from(n)) * &p.pow(n - 1)) * &dt(&p);
            prop_assert_eq!(dt(&p.pow(n)), expected);
        }

        #[test]
        fn mixed_partials_commute(p in with_theta()) {
            let (x, l) = (real(X), nonzero(LAMBDA));
            prop_assert_eq!(dt(&p.diff_var(x)), dt(&p).diff_var(x));
            prop_assert_eq!(dt(&p.diff_var(l)), dt(&p).diff_var(l));
            prop_assert_eq!(p.diff_var(x).diff_var(l), p.diff_var(l).diff_var(x));
            // For a symbol without trigonometric atoms both derivatives agree.
            prop_assert_eq!(p.diff_symbol(id(LAMBDA)), p.diff_var(l));
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]

        #[test]
        fn ratfunc_quotient_rule(p in poly(), d in simple_denominator()) {
            let (rp, rd) = (rf(p.clone()), rf(d.clone()));
            let lhs = frac(p.clone(), d.clone()).diff_symbol(id(THETA));
            let rhs = &(&(&rf(dt(&p)) * &rd) - &(&rp * &rf(dt(&d)))) / &(&rd * &rd);
            prop_assert_eq!(lhs, rhs);
        }

        #[test]
        fn ratfunc_product_and_power_rules(a in ratfunc(), p in poly(), d in simple_denominator()) {
            let dt = |r: &RatFunc| r.diff_symbol(id(THETA));
            let rp = rf(p.clone());
            prop_assert_eq!(dt(&(&a * &rp)), &(&dt(&a) * &rp) + &(&a * &dt(&rp)));
            // d(1/d) = −d′/d².
            let inv = rf(d.clone()).pow(-1).unwrap();
            let expected = -&(&rf(d.diff_symbol(id(THETA))) * &rf(d.clone()).pow(-2).unwrap());
            prop_assert_eq!(dt(&inv), expected);
            // d(a²) = 2a·a′ (for a polynomial numerator over a simple denominator).
            let b = frac(p, d);
            prop_assert_eq!(dt(&b.pow(2).unwrap()), &(&RatFunc::int(2) * &b) * &dt(&b));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 4. GCD and exact division (polynomials in x, y, z; then with atoms and Λ⁻¹).
// ---------------------------------------------------------------------------------------------

mod gcd_laws {
    use super::*;

    fn normalized(p: &Poly) -> Poly {
        p.primitive_integer().1
    }

    #[test]
    fn examples() {
        let (x, y) = (var(real(X)), var(real(Y)));
        let a = &(&x * &x) - &(&y * &y);
        let b = &(&x * &x) + &(&(&int(2) * &x) * &y) + &(&y * &y);
        assert_eq!(gcd(&a, &b), &x + &y);
        assert_eq!(gcd(&a.scale(&q(3, 7)), &b.scale(&q(-5, 2))), &x + &y);
        assert!(gcd(&(&x + &y), &(&x - &y)).is_one());
        assert_eq!(gcd(&Poly::zero(), &(&rat(-1, 2) * &x)), x.clone());
        assert!(gcd(&Poly::zero(), &Poly::zero()).is_zero());
        assert_eq!(div_exact(&a, &(&x - &y)), Some(&x + &y));
        assert_eq!(div_exact(&(&(&x * &y) + &int(1)), &x), None);
        assert_eq!(lcm(&a, &b), normalized(&(&a * &(&x + &y))));
    }

    /// The polynomial Σ cₖ xᵏ.
    fn dense(coeffs: &[i64]) -> Poly {
        let x = real(X);
        let terms = coeffs
            .iter()
            .enumerate()
            .map(|(k, &c)| (Monomial::var(x, k as i32), q(c, 1)))
            .collect();
        Poly::from_terms(terms)
    }

    #[test]
    fn univariate_gcd_with_a_common_factor() {
        let g = dense(&[-1, 3, 1]);
        let a = &g * &dense(&[1, -5, 3, -8, -7, 8, -6, 2, 9, -8, 7, -3, 1]);
        let b = &g * &dense(&[-7, 4, 4, -7, -2, -7, 8, 4, -8, 9, -6, -2, 1]);
        assert_eq!(within(20, move || gcd(&a, &b)), Some(g));
    }

    /// Regression: the PRS once kept the numeric content of its remainders, whose coefficients
    /// then grew exponentially (this gcd did not finish).
    #[test]
    fn bivariate_gcd_terminates() {
        // a = (53 + c²)(72L² − c² + c⁴), b = (c² − 1)(45c + L²c² − L² + 8L³): coprime.
        let (l, c) = (real(X), real(Y));
        let t =
            |k: i64, el: i32, ec: i32| (Monomial::from_factors(vec![(l, el), (c, ec)]), q(k, 1));
        let a = Poly::from_terms(vec![
            t(3816, 2, 0),
            t(-53, 0, 2),
            t(72, 2, 2),
            t(52, 0, 4),
            t(1, 0, 6),
        ]);
        let b = Poly::from_terms(vec![
            t(-45, 0, 1),
            t(1, 2, 0),
            t(-8, 3, 0),
            t(45, 0, 3),
            t(-2, 2, 2),
            t(8, 3, 2),
            t(1, 2, 4),
        ]);
        assert_eq!(within(20, move || gcd(&a, &b)), Some(Poly::one()));
    }

    /// Regression: this derivative did not finish with the exponential PRS.
    #[test]
    fn derivative_of_a_product_of_fractions_terminates() {
        let (x, y, l, c, s) = (
            var(real(X)),
            var(real(Y)),
            var(nonzero(LAMBDA)),
            var(cos(THETA)),
            var(sin(THETA)),
        );
        let r3 = var(sqrt(3));
        // a = (4xΛ²√3 + 6yΛ cosθ sinθ)/(2xΛ² cosθ − 5x)
        let a = frac(
            &(&int(4) * &(&x * &(&l * &(&l * &r3)))) + &(&int(6) * &(&y * &(&l * &(&c * &s)))),
            &(&int(2) * &(&x * &(&l * &(&l * &c)))) - &(&int(5) * &x),
        );
        // b = (4y√2 sinθ − 16/3 xΛ√3 sinθ)/(xΛ + 3x cosθ)
        let b = frac(
            &(&int(4) * &(&y * &(&var(sqrt(2)) * &s)))
                - &(&rat(16, 3) * &(&x * &(&l * &(&r3 * &s)))),
            &(&x * &l) + &(&int(3) * &(&x * &c)),
        );
        let ab = &a * &b;
        assert!(within(20, move || ab.diff_symbol(id(THETA))).is_some());
    }

    #[test]
    fn derivative_of_a_product_with_trig_denominators_terminates() {
        let mut t = Symbols::new();
        t.add("x", SymbolKind::Parameter, Sign::Real);
        t.add("y", SymbolKind::Parameter, Sign::Real);
        t.add("L", SymbolKind::Parameter, Sign::NonZero);
        t.add("th", SymbolKind::Coordinate, Sign::Real);
        let scope = Scope::everything(&t);
        let p = |s: &str| parse_str(s, &scope).unwrap();
        let a = p("(3*y*L^2*sin(th) - 3/2*L*sqrt(6)) / (x*cos(th)*(3 - 2*y^2*L^2*sin(th)^2))");
        let b = p(
            "(15*x*L*sqrt(2)*cos(th) + 12*x*sin(th) - 10*L*cos(th)^2*sin(th) \
                   - 4*sqrt(2)*cos(th)*sin(th)^2) / (x*y*(25*L^2*cos(th)^2 - 8*sin(th)^2))",
        );
        let ab = &a * &b;
        assert!(within(20, move || ab.diff_symbol(id(THETA))).is_some());
    }

    /// The algebra fuzzer's run 4 (`docs/fuzzing.md`): a denominator with sin θ, √2, √5 and √13
    /// is rationalized by 15 conjugates, and the gcd of the result (degree 24 in Λ, 72 in cos θ,
    /// 40-digit coefficients) with the numerator took minutes in the remainder sequence. Brown's
    /// modular gcd finds it in milliseconds.
    #[test]
    fn fraction_with_four_atoms_in_the_denominator_terminates() {
        let mut t = Symbols::new();
        t.add("L", SymbolKind::Parameter, Sign::NonZero);
        t.add("th", SymbolKind::Coordinate, Sign::Real);
        let scope = Scope::everything(&t);
        let p = |s: &str| parse_str(s, &scope).unwrap();
        let c = "(((sin(th))^3 + ((sqrt(20))^3 + L))^2 * (L - sqrt(26)) + 62)";
        let (ac, bc) = (p(&format!("125*{c}")), p(&format!("sin(th)^3*{c}")));
        let q = within(20, move || &ac / &bc).expect("terminates");
        assert_eq!(q, p("125/sin(th)^3"));
    }

    /// The algebra fuzzer's session-7 timeout: gcd(a·c, b·c) with a = sin θ, b = sin³θ and a
    /// c in x, θ, cos θ, sin θ, √2, √3, √5 (seven indeterminates of the free ring) took 5 s of
    /// CPU in release, all in the heuristic gcd, whose images grow at each level and which
    /// retries at each; it now stops at a total work bound and the modular gcd finds it.
    #[test]
    fn gcd_in_seven_indeterminates_leaves_the_heuristic_early() {
        let mut t = Symbols::new();
        t.add("x", SymbolKind::Parameter, Sign::Real);
        t.add("th", SymbolKind::Coordinate, Sign::Real);
        let scope = Scope::everything(&t);
        let p = |s: &str| parse_str(s, &scope).unwrap();
        let c = p(include_str!("fixtures/gcd-seven-variables.txt"));
        let (a, b) = (p("sin(th)"), p("sin(th) - cos(th)^2*sin(th)"));
        let (ac, bc) = (&a * &c, &b * &c);
        let (pa, pb) = (ac.as_poly().unwrap().clone(), bc.as_poly().unwrap().clone());
        let g = within(60, move || gcd(&pa, &pb)).expect("terminates");
        let expected = (&a * &c).as_poly().unwrap().clone();
        assert!(
            div_exact(&g, &expected).is_some_and(|k| k.is_constant()),
            "{g:?}"
        );
        let q = within(60, move || &ac / &bc).expect("terminates");
        assert_eq!(q, &a / &b);
    }

    /// Brown's gcd interpolates the gcd, not the cofactors, to a bound from univariate images,
    /// and proves it by trial division; where one operand divides the other that is proved
    /// first. The values fuzzer's session-12 steady analysis met gcd(B², B) with B of three
    /// terms in thirteen parameters: 138 million units of work to interpolate over the
    /// thirteen variables at the operands' degrees; and gcd(B²u, Bv) interpolates B at the
    /// gcd's own degrees. Each is now decided within a budget a thousand times smaller.
    #[test]
    fn gcds_in_thirteen_variables_are_decided_within_small_budgets() {
        let mut t = Symbols::new();
        for n in ["v1", "v2", "v3", "v4", "v5", "w1", "w2", "w3"] {
            t.add(n, SymbolKind::Parameter, Sign::Real);
        }
        for n in ["x1", "x2", "x3", "x4", "x5"] {
            t.add(n, SymbolKind::Parameter, Sign::Real);
        }
        let scope = Scope::everything(&t);
        let poly = |s: &str| parse_str(s, &scope).unwrap().as_poly().unwrap().clone();
        let b = poly("-2*v1*v3*v4*v5*x1*x2*x3*x4*x5 + 71*v2*v4*v5*x1*x2*x3*x4*x5 + 3*v2*w1*w2*w3");
        let (u, v) = (poly("v1 + w2 - 7*x3"), poly("x3*x4 - 5*v2 + 1"));
        let normalized = |p: &Poly| p.primitive_integer().1;
        let cases = [
            (&b * &b, b.scale(&q(12, 1)), 1_000_000u64),
            (&(&b * &b) * &u, &b * &v, 5_000_000),
        ];
        for (x, y, units) in cases {
            let budget = std::cell::Cell::new(units);
            let g = omni_core::algebra::gcd::gcd_within(&x, &y, &budget);
            assert_eq!(g, Some(normalized(&b)), "within {units} units");
            // Both methods agree on it.
            assert_eq!(gcd_by(&x, &y, Method::Modular), Some(normalized(&b)));
        }
    }

    /// The differential run's seed-9 refusal (case 417): the normal form of a quotient whose
    /// numerator and denominator share the cube of a small polynomial in six indeterminates
    /// (y, ψ, r, φ_h, cos y, cos r) was refused by the parser's bounded gcd; interpolating the
    /// gcd at its own degrees decides it. Checked against the unreduced quotient by cross
    /// multiplication.
    #[test]
    fn a_cubed_common_factor_in_six_indeterminates_is_cancelled() {
        let mut t = Symbols::new();
        t.add("psi", SymbolKind::Coordinate, Sign::Real);
        t.add("y", SymbolKind::Parameter, Sign::Positive);
        t.add("r", SymbolKind::Coordinate, Sign::Real);
        t.add("ph", SymbolKind::Parameter, Sign::Real);
        let scope = Scope::everything(&t);
        let (num, den) = (
            "(-49)*sin(r)^3*y*ph^2*sin(r)^2*cos(r)^2 + 28*sin(r)^3*y*cos(y)^3*ph*psi \
             + 14*ph*psi^2*ph^2*sin(r)^2*cos(r)^2 + (-8)*ph*psi^2*cos(y)^3*ph*psi",
            "(-7/3)*psi*y^2*sin(r)^2*cos(r)*ph^2*sin(r)^2*cos(r)^2 \
             + (4/3)*psi*y^2*sin(r)^2*cos(r)*cos(y)^3*ph*psi \
             + (49/2)*sin(y)*cos(y)^3*r^2*ph^2*ph^2*sin(r)^2*cos(r)^2 \
             + (-14)*sin(y)*cos(y)^3*r^2*ph^2*cos(y)^3*ph*psi \
             + (-7)*sqrt(1/2)*sin(r)*cos(r)^2*ph^2*sin(r)^2*cos(r)^2 \
             + 4*sqrt(1/2)*sin(r)*cos(r)^2*cos(y)^3*ph*psi",
        );
        let whole = format!("({num})/({den})");
        let table = t.clone();
        let r = within(60, move || {
            let scope = Scope::everything(&table);
            parse_str(&whole, &scope).map_err(|e| e.to_string())
        })
        .expect("terminates")
        .expect("the normal form is within the parser's bounds");
        let (n, d) = (
            parse_str(num, &scope).unwrap(),
            parse_str(den, &scope).unwrap(),
        );
        assert_eq!(&r * &d, n);
    }

    /// The bounded normal form (`RatFunc::new_within`, what the parser uses) equals the
    /// unbounded one within its budget and refuses before the work when past it: the algebra
    /// fuzzer's session-6 timeout, a·c/(b·c) with six square roots and a sine in c, took 5 s
    /// of CPU unbounded.
    #[test]
    fn bounded_normal_form_agrees_or_refuses() {
        use omni::core::algebra::{Budget, TooLarge};
        let mut t = Symbols::new();
        t.add("L", SymbolKind::Parameter, Sign::NonZero);
        t.add("y", SymbolKind::Parameter, Sign::Real);
        t.add("th", SymbolKind::Coordinate, Sign::Real);
        let scope = Scope::everything(&t);
        let p = |s: &str| parse_str(s, &scope).unwrap();
        let poly = |s: &str| p(s).as_poly().expect("a polynomial").clone();
        let budget = Budget {
            products: 100_000,
            terms: 10_000,
            ..Budget::UNBOUNDED
        };
        let (n, d) = (poly("y + L"), poly("sqrt(2) + sqrt(3) + sin(th) + L"));
        let bounded = RatFunc::new_within(n.clone(), d.clone(), budget).expect("within");
        assert_eq!(bounded, RatFunc::new(n, d));
        let c = "(4 + L + sqrt(570) + sqrt(22) + sqrt(26) + sin(th))";
        let (ac, bc) = (
            poly(&format!("y*{c}")),
            poly(&format!("(1 + 2*th*sin(th) + th^2 - cos(th)^2)*{c}")),
        );
        let refused = within(20, move || RatFunc::new_within(ac, bc, budget)).expect("terminates");
        assert!(
            matches!(refused, Err(TooLarge::Products(_) | TooLarge::Terms(_))),
            "{refused:?}"
        );
        assert_eq!(RatFunc::int(3).recip_within(budget), Ok(p("1/3")));
        assert_eq!(RatFunc::zero().recip_within(budget), Err(TooLarge::Zero));
    }

    /// The algebra fuzzer's next timeout (session 6): c/(b·c) with b of degree 81 in cos θ with
    /// √3, and c = sin θ·(1 + θ⁹ − θ⁹cos²θ). Rationalizing b·c and cancelling c afterwards took
    /// seconds; the free-ring gcd cancelled first leaves 1/b, rationalized against √3 alone.
    #[test]
    fn a_common_factor_is_cancelled_before_the_rationalization() {
        use omni::core::algebra::Budget;
        let mut t = Symbols::new();
        t.add("y", SymbolKind::Parameter, Sign::Real);
        t.add("th", SymbolKind::Coordinate, Sign::Real);
        let scope = Scope::everything(&t);
        let poly = |s: &str| parse_str(s, &scope).unwrap().as_poly().unwrap().clone();
        let b = poly(
            "36*y^9 + 12*y^9*cos(th)^27*sqrt(3) + 3*y^9*cos(th)^54 + 3*y^18*cos(th)^27 \
             + 6*y^18*sqrt(3) + y^27 + 36*cos(th)^27 + 6*cos(th)^54*sqrt(3) + cos(th)^81 \
             + 24*sqrt(3)",
        );
        let c = poly("sin(th)*(1 + th^9 - th^9*cos(th)^2)");
        let budget = Budget {
            products: 100_000,
            terms: 10_000,
            ..Budget::UNBOUNDED
        };
        let (bc, c1, b1) = (&b * &c, c.clone(), b.clone());
        let got = within(20, move || RatFunc::new_within(c1, bc, budget)).expect("terminates");
        assert_eq!(got, Ok(RatFunc::new(Poly::one(), b1)));
    }

    /// Deflation: operands in x², y³ and cos³θ have their gcd computed in x, y and cos θ and
    /// inflated back; it equals the remainder sequence's gcd of the undeflated operands, and a
    /// common factor that is not a polynomial in the powers (x + y here, in a product with
    /// its conjugates) is still found.
    #[test]
    fn deflated_gcds_agree_with_the_remainder_sequence() {
        let (x, y, c) = (var(real(X)), var(real(Y)), var(cos(0)));
        let (x2, y3, c3) = (x.pow(2), y.pow(3), c.pow(3));
        let common = &(&x2 - &y3) + &c3;
        let cases = [
            (&common * &(&x2 + &int(1)), &common * &(&y3 - &c3)),
            (&common.pow(2) * &x2, &common * &(&(&x2 * &y3) + &int(3))),
            (&(&x2 + &y3) * &x.pow(4), &(&x2 - &y3) * &y.pow(6)),
            // x² − y² = (x − y)(x + y) and x⁴ + 2x²y² + y⁴ = (x² + y²)²: deflated by 2 in
            // both variables, the gcd 1 of u − v and (u + v)².
            (&x2 - &y.pow(2), (&x2 + &y.pow(2)).pow(2)),
            // Exponents 2 and 4 in x but 3 in y on one side only: deflated in x alone.
            (&(&x2 + &y) * &(&x.pow(4) - &y3), &(&x2 + &y) * &y3),
        ];
        for (a, b) in &cases {
            let auto = gcd(a, b);
            let prs = gcd_by(a, b, Method::RemainderSequence).expect("always ends");
            assert_eq!(auto, prs, "gcd({a:?}, {b:?})");
            assert!(div_exact(a, &auto).is_some() && div_exact(b, &auto).is_some());
        }
        assert_eq!(gcd(&cases[0].0, &cases[0].1), normalized(&common));
    }

    /// The differential run's two refusals (session 11, seed 8, mul cases 544 and 780): a
    /// quotient whose numerator and denominator share (1 − cos²ψ)³ among six indeterminates of
    /// degrees up to 20; the dense modular gcd ran out of its work budget (2·10⁸) and the
    /// quotient was refused as too large. Every exponent of each variable is a multiple of 2,
    /// 4 or 6, and the deflated gcd takes milliseconds.
    #[test]
    fn quotients_with_a_deflatable_common_factor_are_answered() {
        let parsed = within(20, || {
            let mut t = Symbols::new();
            t.add("x", SymbolKind::Parameter, Sign::Real);
            t.add("a", SymbolKind::Parameter, Sign::NonZero);
            t.add("c", SymbolKind::Parameter, Sign::Positive);
            t.add("psi", SymbolKind::Coordinate, Sign::Real);
            let scope = Scope::everything(&t);
            let p = |s: &str| parse_str(s, &scope).map_err(|e| e.to_string());
            let num = "sin(psi)^2";
            let den = "psi^2*a^(-1)*x*cos(x)^3*sqrt(3)*c*sin(psi)^2 + sin(psi)^5*x*c^3*a \
                       + c*a*sin(psi)^2";
            (p(&format!("({num})/({den})")), p(num), p(den))
        });
        let (q, n, d) = parsed.expect("terminates");
        let (q, n, d) = (q.expect("answered"), n.unwrap(), d.unwrap());
        assert_eq!(&q * &d, n);
    }

    /// The SymPy differential run's slow derivative (query 78 of seed 8, minimal form): its
    /// normal form took 36 ms, its derivative did not finish in 15 s before the modular gcd; now
    /// milliseconds. Checked against the quotient rule written out.
    #[test]
    fn derivative_with_a_root_and_a_large_denominator_terminates() {
        let mut t = Symbols::new();
        t.add("c", SymbolKind::Parameter, Sign::Real);
        t.add("z", SymbolKind::Coordinate, Sign::Real);
        t.add("psi", SymbolKind::Coordinate, Sign::Real);
        let scope = Scope::everything(&t);
        let p = |s: &str| parse_str(s, &scope).unwrap();
        let z = t.id("z").expect("z");
        let num = p("sqrt(3)*sin(z)");
        let den = p("c^2 + sqrt(6)*z*psi*cos(z)^2*sin(z)^2 + sin(z)^3");
        let f = &num / &den;
        let got = within(20, move || f.diff_symbol(z)).expect("terminates");
        let quotient_rule =
            &(&(&num.diff_symbol(z) * &den) - &(&num * &den.diff_symbol(z))) / &(&den * &den);
        assert_eq!(got, quotient_rule);
    }

    /// A case of `ratfunc_product_and_power_rules` that took minutes: d(b²) for b = p/d needs
    /// gcd(N, d⁴) = d with N of degree 9 in cos θ, where the remainder sequence's coefficients
    /// grew to thousands of digits. The heuristic gcd finds it in milliseconds.
    #[test]
    fn derivative_of_a_square_with_a_nontrivial_gcd_terminates() {
        let mut t = Symbols::new();
        t.add("x", SymbolKind::Parameter, Sign::Real);
        t.add("y", SymbolKind::Parameter, Sign::Real);
        t.add("L", SymbolKind::Parameter, Sign::NonZero);
        t.add("th", SymbolKind::Coordinate, Sign::Real);
        let scope = Scope::everything(&t);
        let p = |s: &str| parse_str(s, &scope).unwrap();
        let b = p("(-15*x*y/L + 15*x*y/L*cos(th)^2 - x*L*sin(th)*sqrt(3) \
                   - x^2*y*cos(th)^2*sin(th) + 3/4*x^2/L^2*sqrt(2)*cos(th)^2 \
                   - 3/4*x^2/L^2*sqrt(2)*cos(th)^4) / (-3/2*x*L - 5/3*cos(th))");
        let (b2, b1) = (b.pow(2).unwrap(), b.clone());
        let got = within(20, move || b2.diff_symbol(id(THETA))).expect("terminates");
        assert_eq!(got, &(&RatFunc::int(2) * &b1) * &b1.diff_symbol(id(THETA)));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn gcd_divides_both(a in plain_poly(), b in plain_poly()) {
            prop_assume!(!(a.is_zero() && b.is_zero()));
            let g = gcd(&a, &b);
            prop_assert!(div_exact(&a, &g).is_some(), "gcd {:?} does not divide {:?}", g, a);
            prop_assert!(div_exact(&b, &g).is_some(), "gcd {:?} does not divide {:?}", g, b);
            prop_assert_eq!(normalized(&g), g.clone());
            prop_assert_eq!(gcd(&b, &a), g);
        }

        #[test]
        fn gcd_is_maximal(a in plain_poly(), b in plain_poly(), c in nonzero_plain_poly()) {
            let g = gcd(&(&a * &c), &(&b * &c));
            prop_assert_eq!(g, normalized(&(&gcd(&a, &b) * &c)));
        }

        /// The same law with every atom in the common factor: a and b free of sin and √, so
        /// that a·c and b·c are free products (no reduction), and the free gcd must find c.
        #[test]
        fn gcd_of_multiples_with_roots_and_sin_in_the_common_factor(
            a in atom_poly(Atoms { sin: false, roots: &[], laurent: true }),
            b in atom_poly(Atoms { sin: false, roots: &[], laurent: true }),
            c in nonzero_atom_poly(Atoms { laurent: true, ..ALL }),
        ) {
            let (a, b, c) = (shifted(&a), shifted(&b), shifted(&c));
            let g = gcd(&(&a * &c), &(&b * &c));
            prop_assert!(div_exact(&g, &c).is_some(), "{:?} is not a multiple of {:?}", g, c);
            prop_assert_eq!(g, normalized(&(&gcd(&a, &b) * &c)));
        }

        #[test]
        fn exact_division_inverts_multiplication(a in plain_poly(), b in nonzero_plain_poly()) {
            prop_assert_eq!(div_exact(&(&a * &b), &b), Some(a));
        }

        #[test]
        fn gcd_times_lcm(a in nonzero_plain_poly(), b in nonzero_plain_poly()) {
            prop_assert_eq!(normalized(&(&gcd(&a, &b) * &lcm(&a, &b))), normalized(&(&a * &b)));
        }
    }

    // GCD with atoms: cos θ and sin θ, √2 and √3 (from `sqrt_rational`, so that the tests do
    // not depend on how √ atoms are represented), and the nonzero Λ with negative exponents.
    // `gcd` and `div_exact` work in the free ring (every atom an indeterminate, exponents
    // ≥ 0); `divide` and the fractions work in the normal-form ring (Laurent in Λ,
    // sin² = 1 − cos², (√n)² = n).

    /// Which atoms a generated polynomial may hold.
    #[derive(Clone, Copy)]
    struct Atoms {
        sin: bool,
        roots: &'static [i64],
        laurent: bool,
    }

    /// A polynomial of up to three terms in x, y, Λ (exponent −1..=2 when `laurent`, else
    /// 0..=2), cos θ (0..=2), sin θ (0..=1) and one of the allowed √n, built by ring products.
    fn atom_poly(atoms: Atoms) -> impl Strategy<Value = Poly> {
        let low = if atoms.laurent { -1 } else { 0 };
        let term = (
            coefficient(),
            [0i32..=2, 0..=1, low..=2, 0..=2, 0..=1],
            0..=atoms.roots.len(),
        )
            .prop_map(move |(c, [ex, ey, el, ec, es], r)| {
                let es = if atoms.sin { es } else { 0 };
                let m = Monomial::from_factors(vec![
                    (real(X), ex),
                    (real(Y), ey),
                    (nonzero(LAMBDA), el),
                    (cos(THETA), ec),
                    (sin(THETA), es),
                ]);
                let t = Poly::term(m, c);
                match r {
                    0 => t,
                    r => &t * &root(atoms.roots[r - 1]),
                }
            });
        prop::collection::vec(term, 0..=3)
            .prop_map(|ts| ts.iter().fold(Poly::zero(), |acc, t| &acc + t))
    }

    fn nonzero_atom_poly(atoms: Atoms) -> impl Strategy<Value = Poly> {
        atom_poly(atoms).prop_filter("nonzero", |p| !p.is_zero())
    }

    const ALL: Atoms = Atoms {
        sin: true,
        roots: &[2, 3],
        laurent: false,
    };

    /// The polynomial shifted by a power of Λ to nonnegative exponents (gcd's domain).
    fn shifted(p: &Poly) -> Poly {
        p.mul_monomial(&Poly::monomial_inverse(&p.nonzero_monomial_content()))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn gcd_with_atoms_divides_both_with_exact_cofactors(
            a in atom_poly(ALL), b in atom_poly(ALL)
        ) {
            prop_assume!(!(a.is_zero() && b.is_zero()));
            let g = gcd(&a, &b);
            prop_assert_eq!(normalized(&g), g.clone());
            prop_assert_eq!(gcd(&b, &a), g.clone());
            for p in [&a, &b] {
                let h = div_exact(p, &g);
                prop_assert!(h.is_some(), "gcd {:?} does not divide {:?}", g, p);
                // g·h = p in the free ring; the reduction to normal form is linear and fixes
                // p, so the ring product is p too.
                prop_assert_eq!(&(&g * &h.unwrap()), p);
            }
        }

        /// Without √ atoms the free-ring gcd is exact: gcd(a·c, b·c) = gcd(a, b)·c normalized.
        #[test]
        fn gcd_of_multiples_with_trig_and_laurent_atoms(
            a in atom_poly(Atoms { sin: true, roots: &[], laurent: true }),
            b in atom_poly(Atoms { sin: true, roots: &[], laurent: true }),
            c in nonzero_atom_poly(Atoms { sin: false, roots: &[], laurent: true }),
        ) {
            let (a, b, c) = (shifted(&a), shifted(&b), shifted(&c));
            let g = gcd(&(&a * &c), &(&b * &c));
            prop_assert!(div_exact(&g, &c).is_some(), "{:?} is not a multiple of {:?}", g, c);
            prop_assert_eq!(g, normalized(&(&gcd(&a, &b) * &c)));
        }

        /// In the normal-form ring (an integral domain: the circle is irreducible, ℚ(√2, √3) a
        /// field), division by a nonzero factor undoes the product, reductions included.
        #[test]
        fn ring_division_inverts_products_with_atoms(
            a in atom_poly(Atoms { laurent: true, ..ALL }),
            c in nonzero_atom_poly(Atoms { laurent: true, roots: &[2], ..ALL }),
        ) {
            prop_assert_eq!(divide(&(&a * &c), &c), Some(a));
        }

        /// A common factor with Λ⁻¹ and cos θ cancels from a fraction: (a·c)/(b·c) = a/b.
        #[test]
        fn fractions_cancel_a_common_factor_with_atoms(
            a in atom_poly(Atoms { laurent: true, ..ALL }),
            b in nonzero_atom_poly(Atoms { sin: false, roots: &[], laurent: true }),
            c in nonzero_atom_poly(Atoms { sin: false, roots: &[], laurent: true }),
        ) {
            prop_assert_eq!(frac(&a * &c, &b * &c), frac(a, b));
        }
    }

    // Brown's modular gcd against the primitive remainder sequence, two independent
    // algorithms (`gcd_by` keeps the heuristic out of the way). Both results are normalized
    // (coprime integer coefficients, positive leading coefficient), so "equal up to a unit" is
    // exact equality.
    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn modular_gcd_equals_the_remainder_sequence(
            a in plain_poly(), b in plain_poly(), c in nonzero_plain_poly()
        ) {
            let (ac, bc) = (&a * &c, &b * &c);
            let m = gcd_by(&ac, &bc, Method::Modular);
            prop_assert!(m.is_some(), "the modular gcd refused");
            prop_assert_eq!(m, gcd_by(&ac, &bc, Method::RemainderSequence));
        }

        /// The automatic ladder (the coprimality proof by images in every variable, the
        /// heuristic) against the remainder sequence, on coprime pairs and on multiples.
        #[test]
        fn automatic_gcd_equals_the_remainder_sequence(
            a in plain_poly(), b in plain_poly(), c in nonzero_plain_poly()
        ) {
            prop_assert_eq!(
                gcd_by(&a, &b, Method::Auto),
                gcd_by(&a, &b, Method::RemainderSequence)
            );
            let (ac, bc) = (&a * &c, &b * &c);
            prop_assert_eq!(
                gcd_by(&ac, &bc, Method::Auto),
                gcd_by(&ac, &bc, Method::RemainderSequence)
            );
        }

        /// With atoms: a, b with sin θ and √2, √3 (and cos θ, Λ ≥ 0), c free of sin and √ so
        /// that a·c and b·c are free products.
        #[test]
        fn modular_gcd_with_atoms_equals_the_remainder_sequence(
            a in atom_poly(ALL),
            b in atom_poly(ALL),
            c in nonzero_atom_poly(Atoms { sin: false, roots: &[], laurent: false }),
        ) {
            let (ac, bc) = (&a * &c, &b * &c);
            let m = gcd_by(&ac, &bc, Method::Modular);
            prop_assert!(m.is_some(), "the modular gcd refused");
            prop_assert_eq!(m, gcd_by(&ac, &bc, Method::RemainderSequence));
        }

        /// The modular gcd divides both operands, and it is maximal: a multiple of every
        /// common factor c, and gcd(a·c, b·c) = gcd(a, b)·c.
        #[test]
        fn modular_gcd_divides_and_is_maximal(
            a in atom_poly(Atoms { sin: false, roots: &[], laurent: false }),
            b in atom_poly(Atoms { sin: false, roots: &[], laurent: false }),
            c in nonzero_atom_poly(ALL),
        ) {
            let (ac, bc) = (&a * &c, &b * &c);
            prop_assume!(!(ac.is_zero() && bc.is_zero()));
            let g = gcd_by(&ac, &bc, Method::Modular).expect("the modular gcd refused");
            prop_assert!(div_exact(&ac, &g).is_some(), "{:?} does not divide {:?}", g, ac);
            prop_assert!(div_exact(&bc, &g).is_some(), "{:?} does not divide {:?}", g, bc);
            prop_assert!(div_exact(&g, &c).is_some(), "{:?} is not a multiple of {:?}", g, c);
            let gab = gcd_by(&a, &b, Method::Modular).expect("the modular gcd refused");
            prop_assert_eq!(g, normalized(&(&gab * &c)));
        }
    }

    /// Found by widening the gcd proptests to √ atoms: `Poly`'s product reduces (√2)² = 2, and
    /// a remainder sequence run with it over operands with √2 returned a gcd dividing neither.
    /// The gcd now renames atoms to free variables first. The second case is the smallest:
    /// gcd((1 − cos θ)·c, (cos θ − x)·c) with c = −1 − √2·x·cos θ came out √2 + 2x·cos θ, an
    /// associate of c in the ring but no divisor in the free ring; it must be c, normalized.
    #[test]
    fn gcd_of_multiples_with_a_root_divides_both() {
        let mut t = Symbols::new();
        t.add("x", SymbolKind::Parameter, Sign::Real);
        t.add("y", SymbolKind::Parameter, Sign::Real);
        t.add("L", SymbolKind::Parameter, Sign::NonZero);
        t.add("th", SymbolKind::Coordinate, Sign::Real);
        let scope = Scope::everything(&t);
        let p = |s: &str| parse_str(s, &scope).unwrap().as_poly().unwrap().clone();
        let a = p("4/3*x*L - 6*x^2*y*cos(th)^2");
        let b = p("-2*x^2 + 1/4*cos(th)^2");
        let c = p("-3/2*x*y*L*cos(th)^2 - 2/3*x*y*L^2*sqrt(2)*cos(th) \
                   - 2*x^2*L^2*sqrt(2)*cos(th)^2");
        let (ac, bc) = (&a * &c, &b * &c);
        assert!(gcd(&a, &b).is_one());
        let g = gcd(&ac, &bc);
        assert!(divide(&ac, &g).is_some(), "gcd {g:?} does not divide a·c");
        assert!(divide(&bc, &g).is_some(), "gcd {g:?} does not divide b·c");
        let (a, b) = (p("1 - cos(th)"), p("cos(th) - x"));
        let c = p("-1 - sqrt(2)*x*cos(th)");
        let (ac, bc) = (&a * &c, &b * &c);
        let g = gcd(&ac, &bc);
        assert!(div_exact(&ac, &g).is_some() && div_exact(&bc, &g).is_some());
        assert_eq!(g, normalized(&c));
    }
}

// ---------------------------------------------------------------------------------------------
// 5. Printing and parsing.
// ---------------------------------------------------------------------------------------------

/// Indices of the model table built by [`table`].
mod sym {
    pub const M: u32 = 0;
    pub const LAMBDA: u32 = 1;
    pub const K: u32 = 2;
    pub const THETA: u32 = 3;
    pub const NU1: u32 = 4;
    pub const NU2: u32 = 5;
    pub const NU3: u32 = 6;
    pub const THETA_DOT: u32 = 7;
}

/// A model-like table: parameters with each sign, a coordinate θ with its velocity,
/// pseudovelocities.
fn table() -> Symbols {
    let mut s = Symbols::new();
    let ids = [
        s.add("m", SymbolKind::Parameter, Sign::Positive),
        s.add("Lambda", SymbolKind::Parameter, Sign::NonZero),
        s.add("k", SymbolKind::Parameter, Sign::Real),
        s.add("theta", SymbolKind::Coordinate, Sign::Real),
        s.add("nu1", SymbolKind::Pseudovelocity, Sign::Real),
        s.add("nu2", SymbolKind::Pseudovelocity, Sign::Real),
        s.add("nu3", SymbolKind::Pseudovelocity, Sign::Real),
        s.add_with_display(
            "dot(theta)",
            "θ\u{307}",
            "\\dot{\\theta}",
            SymbolKind::Velocity(id(sym::THETA)),
            Sign::Real,
        ),
        s.add("I_S", SymbolKind::Parameter, Sign::Positive),
        s.add("R", SymbolKind::Parameter, Sign::Positive),
    ];
    assert_eq!(ids.map(SymbolId::index), [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]);
    s
}

/// The ring variable of a table symbol.
fn tv(symbols: &Symbols, i: u32) -> Poly {
    Poly::var(symbols.var(id(i)))
}

/// A random term over the table: m and Λ with negative exponents, k, θ, cos θ, sin θ, ν₁, θ̇
/// and optionally √2, √3 or √5.
fn table_term() -> impl Strategy<Value = (Monomial, Q)> {
    (
        coefficient(),
        [-1i32..=2, -2..=2, 0..=2, 0..=1, 0..=2, 0..=1, 0..=1, 0..=1],
        0usize..4,
    )
        .prop_map(|(c, e, root)| {
            let s = table();
            let mut f = vec![
                (s.var(id(sym::M)), e[0]),
                (s.var(id(sym::LAMBDA)), e[1]),
                (s.var(id(sym::K)), e[2]),
                (s.var(id(sym::THETA)), e[3]),
                (cos(sym::THETA), e[4]),
                (sin(sym::THETA), e[5]),
                (s.var(id(sym::NU1)), e[6]),
                (s.var(id(sym::THETA_DOT)), e[7]),
            ];
            if root > 0 {
                f.push((sqrt([2, 3, 5][root - 1]), 1));
            }
            (Monomial::from_factors(f), c)
        })
}

fn table_ratfunc() -> impl Strategy<Value = RatFunc> {
    (
        prop::collection::vec(table_term(), 0..=3),
        prop::collection::vec(table_term(), 1..=2),
    )
        .prop_map(|(n, d)| (Poly::from_terms(n), Poly::from_terms(d)))
        .prop_filter("nonzero denominator", |(_, d)| !d.is_zero())
        .prop_map(|(n, d)| frac(n, d))
}

mod printing {
    use super::*;

    /// The three printed forms of an expression given in ASCII.
    fn forms(text: &str) -> [String; 3] {
        let s = table();
        let r = parse_str(text, &Scope::everything(&s)).unwrap();
        let p = Printer::new(&s);
        [
            p.print(&r, Format::Unicode),
            p.print(&r, Format::Ascii),
            p.print(&r, Format::Latex),
        ]
    }

    #[test]
    fn laurent_monomial() {
        let s = table();
        let r = rf(&(&tv(&s, sym::NU2) * &tv(&s, sym::NU3)) * &pw(s.var(id(sym::LAMBDA)), -1));
        let p = Printer::new(&s);
        assert_eq!(p.print(&r, Format::Unicode), "Λ⁻¹ν₂ν₃");
        assert_eq!(p.print(&r, Format::Ascii), "nu2*nu3/Lambda");
        assert_eq!(
            p.print(&r, Format::Latex),
            "\\Lambda^{-1} \\nu_{2} \\nu_{3}"
        );
        assert_eq!(
            forms("-nu2*nu3/Lambda^2"),
            [
                "−Λ⁻²ν₂ν₃",
                "-nu2*nu3/Lambda^2",
                "-\\Lambda^{-2} \\nu_{2} \\nu_{3}"
            ]
        );
    }

    #[test]
    fn coefficients_and_factor_order() {
        // Factors follow the declaration order of the table (m, then ν₂, then R), whatever the
        // order of the input.
        assert_eq!(
            forms("3/2*R^2*nu2*m"),
            ["3mν₂R²/2", "3*m*nu2*R^2/2", "\\frac{3}{2} m \\nu_{2} R^{2}"]
        );
        assert_eq!(forms("1/2"), ["1/2", "1/2", "\\frac{1}{2}"]);
        assert_eq!(
            forms("-theta/2"),
            ["−θ/2", "-theta/2", "-\\frac{1}{2} \\theta"]
        );
        // Multi-letter names and atoms are separated by a dot in Unicode.
        assert_eq!(forms("2*m*I_S"), ["2m·I_S", "2*m*I_S", "2 m I_{S}"]);
        assert_eq!(
            forms("dot(theta)^2*m"),
            ["mθ\u{307}²", "m*dot(theta)^2", "m \\dot{\\theta}^{2}"]
        );
    }

    #[test]
    fn trigonometric_and_radical_atoms() {
        assert_eq!(
            forms("sin(theta)^2"),
            ["1 − cos² θ", "1 - cos(theta)^2", "1 - \\cos^{2}{\\theta}"]
        );
        assert_eq!(
            forms("sin(theta)*cos(theta)"),
            [
                "cos θ·sin θ",
                "cos(theta)*sin(theta)",
                "\\cos{\\theta} \\sin{\\theta}"
            ]
        );
        assert_eq!(
            forms("sqrt(3)/2*cos(theta)"),
            [
                "cos θ·√3/2",
                "cos(theta)*sqrt(3)/2",
                "\\frac{1}{2} \\cos{\\theta} \\sqrt{3}"
            ]
        );
        assert_eq!(
            forms("sqrt(2)*sqrt(6)"),
            ["2·√3", "2*sqrt(3)", "2 \\sqrt{3}"]
        );
        assert_eq!(forms("sqrt(12)"), ["2·√3", "2*sqrt(3)", "2 \\sqrt{3}"]);
        assert_eq!(
            forms("1/(1 + sqrt(2))"),
            ["−1 + √2", "-1 + sqrt(2)", "-1 + \\sqrt{2}"]
        );
        assert_eq!(
            forms("1/(sqrt(2) + sqrt(3))"),
            ["−√2 + √3", "-sqrt(2) + sqrt(3)", "-\\sqrt{2} + \\sqrt{3}"]
        );
    }

    #[test]
    fn fractions() {
        // The canonical denominator has a positive leading coefficient on its greatest
        // monomial (cos θ), so 1 − cos θ is printed as −(−1 + cos θ).
        assert_eq!(
            forms("m/(1 - cos(theta))"),
            [
                "−m/(−1 + cos θ)",
                "-m/(-1 + cos(theta))",
                "\\frac{-m}{-1 + \\cos{\\theta}}"
            ]
        );
        assert_eq!(
            forms("(1 + cos(theta))/sin(theta)"),
            [
                "−sin θ/(−1 + cos θ)",
                "-sin(theta)/(-1 + cos(theta))",
                "\\frac{-\\sin{\\theta}}{-1 + \\cos{\\theta}}"
            ]
        );
        assert_eq!(
            forms("(m*nu2 - R*nu3)/(2*Lambda + m*cos(theta))"),
            [
                "(mν₂ − ν₃R)/(2Λ + m·cos θ)",
                "(m*nu2 - nu3*R)/(2*Lambda + m*cos(theta))",
                "\\frac{m \\nu_{2} - \\nu_{3} R}{2 \\Lambda + m \\cos{\\theta}}",
            ]
        );
        assert_eq!(
            forms("nu2/(nu3*theta)"),
            [
                "ν₂/(θν₃)",
                "nu2/(theta*nu3)",
                "\\frac{\\nu_{2}}{\\theta \\nu_{3}}"
            ]
        );
        assert_eq!(
            forms("-m*nu2/(1 + k^2)"),
            [
                "−mν₂/(1 + k²)",
                "-m*nu2/(1 + k^2)",
                "\\frac{-m \\nu_{2}}{1 + k^{2}}"
            ]
        );
        // Rational coefficients of the numerator are cleared into the denominator.
        assert_eq!(
            forms("nu2/(2*theta)"),
            ["ν₂/(2θ)", "nu2/(2*theta)", "\\frac{\\nu_{2}}{2 \\theta}"]
        );
        assert_eq!(
            forms("theta^2*cos(theta)^3/(Lambda^3*nu2^2)"),
            [
                "Λ⁻³θ²·cos³ θ/ν₂²",
                "theta^2*cos(theta)^3/Lambda^3/nu2^2",
                "\\frac{\\Lambda^{-3} \\theta^{2} \\cos^{3}{\\theta}}{\\nu_{2}^{2}}",
            ]
        );
    }

    #[test]
    fn numerator_content_is_factored_out() {
        assert_eq!(
            forms("nu2*nu3*(1 + k^2)/(Lambda*(1 + 2*k^2))"),
            [
                "Λ⁻¹ν₂ν₃·(1 + k²)/(1 + 2k²)",
                "nu2*nu3/Lambda*(1 + k^2)/(1 + 2*k^2)",
                "\\Lambda^{-1} \\nu_{2} \\nu_{3} \\frac{1 + k^{2}}{1 + 2 k^{2}}",
            ]
        );
        assert_eq!(
            forms("(m*nu2 - m*nu3)/(1 + k)"),
            [
                "m·(ν₂ − ν₃)/(1 + k)",
                "m*(nu2 - nu3)/(1 + k)",
                "m \\frac{\\nu_{2} - \\nu_{3}}{1 + k}"
            ]
        );
        assert_eq!(
            forms("(theta*nu1 - 2*theta*nu2)/(2*k)"),
            [
                "θ·(ν₁ − 2ν₂)/(2k)",
                "theta*(nu1 - 2*nu2)/(2*k)",
                "\\theta \\frac{\\nu_{1} - 2 \\nu_{2}}{2 k}",
            ]
        );
    }

    #[test]
    fn collected_form() {
        let s = table();
        let scope = Scope::everything(&s);
        let r = parse_str("k*nu1^2 + 2*nu1*m - nu1 + 3 - k", &scope).unwrap();
        let p = Printer::new(&s);
        let v = s.var(id(sym::NU1));
        // A one-term coefficient joins its power as one term; others are parenthesized.
        assert_eq!(
            p.collected(r.numer(), v, Format::Ascii),
            "k*nu1^2 + (-1 + 2*m)*nu1 + (3 - k)"
        );
        assert_eq!(
            p.collected(r.numer(), v, Format::Unicode),
            "kν₁² + (−1 + 2m)ν₁ + (3 − k)"
        );
        assert_eq!(
            p.collected(r.numer(), v, Format::Latex),
            "k \\nu_{1}^{2} + (-1 + 2 m) \\nu_{1} + (3 - k)"
        );
        // Its sign goes to the joint.
        let n = parse_str("-k*nu1^2 + nu1 - 3*m", &scope).unwrap();
        assert_eq!(
            p.collected(n.numer(), v, Format::Unicode),
            "−kν₁² + ν₁ − 3m"
        );
        assert_eq!(
            p.collected(n.numer(), v, Format::Ascii),
            "-k*nu1^2 + nu1 - 3*m"
        );
        assert_eq!(p.collected(&Poly::zero(), v, Format::Unicode), "0");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn ascii_round_trip(r in table_ratfunc()) {
            let s = table();
            let text = Printer::new(&s).print(&r, Format::Ascii);
            let back = parse_str(&text, &Scope::everything(&s));
            prop_assert!(back.is_ok(), "`{}` does not parse: {:?}", text, back.err());
            prop_assert_eq!(back.unwrap(), r, "round trip of `{}`", text);
        }

        #[test]
        fn collected_ascii_round_trip(r in table_ratfunc(), which in 0usize..3) {
            let s = table();
            let v = [s.var(id(sym::LAMBDA)), cos(sym::THETA), s.var(id(sym::NU1))][which];
            let text = Printer::new(&s).collected(r.numer(), v, Format::Ascii);
            let back = parse_str(&text, &Scope::everything(&s));
            prop_assert!(back.is_ok(), "`{}` does not parse: {:?}", text, back.err());
            prop_assert_eq!(back.unwrap(), rf(r.numer().clone()), "round trip of `{}`", text);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 6. Parser.
// ---------------------------------------------------------------------------------------------

mod parser {
    use super::*;

    /// A small table: x, y real, Λ nonzero, θ a coordinate, ν₂ a pseudovelocity.
    fn symbols() -> Symbols {
        let mut s = Symbols::new();
        s.add("x", SymbolKind::Parameter, Sign::Real);
        s.add("y", SymbolKind::Parameter, Sign::Real);
        s.add("Lambda", SymbolKind::Parameter, Sign::NonZero);
        s.add("theta", SymbolKind::Coordinate, Sign::Real);
        s.add("nu2", SymbolKind::Pseudovelocity, Sign::Real);
        s
    }

    fn parse(text: &str) -> RatFunc {
        let s = symbols();
        parse_str(text, &Scope::everything(&s)).unwrap_or_else(|e| panic!("`{text}`: {e}"))
    }

    /// The error message of a text that must not parse.
    fn error(text: &str) -> String {
        let s = symbols();
        match parse_str(text, &Scope::everything(&s)) {
            Ok(r) => panic!("`{text}` parsed as {r:?}"),
            Err(e) => e.to_string(),
        }
    }

    fn assert_error(text: &str, needle: &str) {
        let msg = error(text);
        assert!(
            msg.contains(needle),
            "error for `{text}` is `{msg}`, expected `{needle}`"
        );
    }

    fn x() -> Poly {
        var(real(0))
    }

    fn y() -> Poly {
        var(real(1))
    }

    #[test]
    fn precedence() {
        assert_eq!(parse("-x^2"), rf(-&(&x() * &x())));
        assert_eq!(parse("(-x)^2"), rf(&x() * &x()));
        assert_eq!(parse("x*y^2"), rf(&x() * &(&y() * &y())));
        assert_eq!(parse("x^-1"), frac(int(1), x()));
        assert_eq!(parse("x^(-1)"), frac(int(1), x()));
        assert_eq!(parse("Lambda^(-2)"), rf(pw(nonzero(2), -2)));
        assert_eq!(parse("2^3"), RatFunc::int(8));
        assert_eq!(parse("-2^2"), RatFunc::int(-4));
        assert_eq!(parse("2^-2"), rf(rat(1, 4)));
        assert_eq!(parse("2*3^2"), RatFunc::int(18));
        assert_eq!(parse("x - y + x"), rf(&(&int(2) * &x()) - &y()));
        assert_eq!(parse("x/y/x"), frac(int(1), y()));
        assert_eq!(parse("x/y*y"), rf(x()));
        assert_eq!(
            parse("1 + 2*x^2/4"),
            rf(&int(1) + &(&rat(1, 2) * &(&x() * &x())))
        );
        assert_eq!(parse("--x"), rf(x()));
        assert_eq!(parse("+x"), rf(x()));
        assert_eq!(parse("x^0"), RatFunc::one());
        assert_eq!(parse("cos(theta)^2 + sin(theta)^2"), RatFunc::one());
    }

    #[test]
    fn exact_decimals() {
        assert_eq!(parse("0.15"), rf(rat(3, 20)));
        assert_eq!(parse("0.1 + 0.2"), rf(rat(3, 10)));
        assert_eq!(parse("1.25e2"), RatFunc::int(125));
        assert_eq!(parse("2.5e-1"), rf(rat(1, 4)));
        assert_eq!(parse("1e3"), RatFunc::int(1000));
        assert_eq!(parse("1_000"), RatFunc::int(1000));
        assert_eq!(parse("0.5*x"), rf(&rat(1, 2) * &x()));
    }

    #[test]
    fn errors_name_the_problem() {
        assert_error("x + foo", "unknown symbol `foo`");
        assert_error("2x", "`2x` is not a number");
        assert_error("sin(theta/2)", "non-integer multiple 1/2 of `theta`");
        assert_error("sin(nu2)", "is a pseudovelocity");
        assert_error("1/(x - x)", "division by zero");
        assert_error("x/0", "division by zero");
        assert_error("x^2^3", "chained powers");
        assert_error("x^y", "an exponent is an integer");
        assert_error("x^1.5", "an exponent is an integer");
        assert_error("0^-1", "negative power of zero");
        assert_error("sqrt(x)", "positive rational constant");
        assert_error("sqrt(-2)", "positive rational constant");
        assert_error("exp(theta)", "unknown function `exp`");
        assert_error("x y", "unexpected token");
        assert_error("dot(x)", "is not a coordinate");
        assert_error("2.5f64", "no type suffix");
        assert_error("", "expected a number");
    }

    /// sin, cos and tan of integer combinations of symbols, expanded into the atoms: each
    /// expansion equals the textbook identity written in the atoms, and agrees with its
    /// derivative.
    #[test]
    fn angle_sums_and_multiples_expand_exactly() {
        assert_eq!(
            parse("sin(x - theta)"),
            parse("sin(x)*cos(theta) - cos(x)*sin(theta)")
        );
        assert_eq!(
            parse("cos(x - theta)"),
            parse("cos(x)*cos(theta) + sin(x)*sin(theta)")
        );
        assert_eq!(
            parse("cos(x + y + theta)"),
            parse(
                "cos(x)*cos(y)*cos(theta) - cos(x)*sin(y)*sin(theta) \
                 - sin(x)*cos(y)*sin(theta) - sin(x)*sin(y)*cos(theta)"
            )
        );
        assert_eq!(parse("cos(2*theta)"), parse("2*cos(theta)^2 - 1"));
        assert_eq!(parse("cos(2*theta)"), parse("cos(theta)^2 - sin(theta)^2"));
        assert_eq!(
            parse("sin(3*theta)"),
            parse("3*sin(theta) - 4*sin(theta)^3")
        );
        assert_eq!(parse("cos(-theta)"), parse("cos(theta)"));
        assert_eq!(parse("sin(-2*theta)"), parse("-2*sin(theta)*cos(theta)"));
        assert_eq!(parse("sin(theta - theta)"), RatFunc::zero());
        assert_eq!(parse("cos(0*theta)"), RatFunc::one());
        assert_eq!(
            parse("sin(x - 2*theta)^2 + cos(x - 2*theta)^2"),
            RatFunc::one()
        );
        // Definitions are expanded inside the argument.
        let s = symbols();
        let defs = [("d".to_string(), parse("x - theta"))];
        let scope = Scope {
            symbols: &s,
            definitions: &defs,
            written: &[],
            allowed: &|_| true,
            what: "the expression",
            quotient_rule: None,
        };
        assert_eq!(
            parse_str("cos(2*d)", &scope).unwrap(),
            parse("cos(2*x - 2*theta)")
        );
        // tan is sin/cos, and satisfies the addition theorem.
        assert_eq!(parse("tan(theta)"), parse("sin(theta)/cos(theta)"));
        assert_eq!(
            parse("tan(x - theta)"),
            parse("(tan(x) - tan(theta))/(1 + tan(x)*tan(theta))")
        );
        // d/dθ sin(x − 2θ) = −2 cos(x − 2θ), d/dθ tan θ = 1 + tan² θ: the derivative of the
        // expansion is the expansion of the derivative.
        let theta = s.id("theta").unwrap();
        assert_eq!(
            parse("sin(x - 2*theta)").diff_symbol(theta),
            parse("-2*cos(x - 2*theta)")
        );
        assert_eq!(
            parse("tan(theta)").diff_symbol(theta),
            parse("1 + tan(theta)^2")
        );
    }

    /// What has no exact expansion in the atoms is refused, naming what is wrong, at the
    /// argument.
    #[test]
    fn angles_without_an_expansion_are_refused() {
        assert_error("sin(theta/2)", "non-integer multiple 1/2 of `theta`");
        assert_error("cos(x*theta)", "a product or power of symbols");
        assert_error("cos(theta^2)", "a product or power of symbols");
        assert_error("sin(theta + 1)", "the constant term 1");
        assert_error("sin(1/theta)", "has a denominator in symbols");
        assert_error("sin(nu2 + theta)", "`nu2` is a pseudovelocity");
        assert_error("sin(sin(theta))", "contains a sine, cosine or square root");
        assert_error("cos(101*theta)", "up to 100");
        assert_error("tan()", "takes one argument");
        assert_error("tan(x, y)", "takes one argument");
        let s = symbols();
        let e = parse_str("x + sin(theta/2)", &Scope::everything(&s)).unwrap_err();
        assert_eq!(e.location, Some((1, 8)), "{e}");
    }

    #[test]
    fn scope_restrictions() {
        let s = symbols();
        let scope = Scope {
            symbols: &s,
            definitions: &[],
            written: &[],
            allowed: &|k| !matches!(k, SymbolKind::Pseudovelocity),
            what: "the kinetic energy",
            quotient_rule: None,
        };
        let msg = parse_str("x*nu2", &scope).unwrap_err().to_string();
        assert!(msg.contains("`nu2` is a pseudovelocity and cannot appear in the kinetic energy"));
        let defs = [("J".to_string(), parse("x^2*y"))];
        let scope = Scope {
            symbols: &s,
            definitions: &defs,
            written: &[],
            allowed: &|_| true,
            what: "the expression",
            quotient_rule: None,
        };
        assert_eq!(parse_str("2*J", &scope).unwrap(), parse("2*x^2*y"));
    }
}

// ---------------------------------------------------------------------------------------------
// 7. Matrices.
// ---------------------------------------------------------------------------------------------

mod matrices {
    use super::*;

    fn x() -> RatFunc {
        rf(var(real(X)))
    }

    fn y() -> RatFunc {
        rf(var(real(Y)))
    }

    fn c() -> RatFunc {
        rf(var(cos(THETA)))
    }

    fn s() -> RatFunc {
        rf(var(sin(THETA)))
    }

    fn l() -> RatFunc {
        rf(var(nonzero(LAMBDA)))
    }

    fn one() -> RatFunc {
        RatFunc::one()
    }

    fn zero() -> RatFunc {
        RatFunc::zero()
    }

    /// A symbolic nonsingular 3×3 matrix with a zero in the first pivot position.
    fn sample() -> Matrix {
        Matrix::from_rows(vec![
            vec![zero(), &x() + &one(), c()],
            vec![l(), y(), &one() / &(&one() + &x())],
            vec![s(), &x() * &y(), l().recip().unwrap()],
        ])
    }

    fn cofactor_det(m: &Matrix) -> RatFunc {
        let a = |i, j| m[(i, j)].clone();
        let minor = |r1: usize, r2: usize, c1: usize, c2: usize| {
            &(&a(r1, c1) * &a(r2, c2)) - &(&a(r1, c2) * &a(r2, c1))
        };
        &(&(&a(0, 0) * &minor(1, 2, 1, 2)) - &(&a(0, 1) * &minor(1, 2, 0, 2)))
            + &(&a(0, 2) * &minor(1, 2, 0, 1))
    }

    #[test]
    fn determinant_is_the_cofactor_expansion() {
        let m = sample();
        let d = m.determinant();
        assert!(!d.is_zero());
        assert_eq!(d, cofactor_det(&m));
        assert_eq!(m.transpose().determinant(), d);
        // Swapping two rows changes the sign.
        let mut rows = m.to_rows();
        rows.swap(0, 2);
        assert_eq!(Matrix::from_rows(rows).determinant(), -&d);
        assert_eq!(m.leading_minor(2), -&(&l() * &(&x() + &one())));
        assert_eq!(Matrix::identity(0).determinant(), one());
    }

    /// μ for the characteristic polynomials (an index no other test variable uses).
    fn mu() -> Var {
        real(9)
    }

    fn pencil_by_elimination(a: &Matrix, b: &Matrix) -> RatFunc {
        let m = RatFunc::var(mu());
        Matrix::from_fn(a.nrows(), a.ncols(), |i, j| &(&m * &a[(i, j)]) - &b[(i, j)]).determinant()
    }

    /// A dense n×n matrix of small polynomials in x, y, Λ (deterministic).
    fn dense(n: usize, seed: u64) -> Matrix {
        let mut state = seed;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 33) % 7) as i64 - 3
        };
        Matrix::from_fn(n, n, |_, _| {
            let p = &(&(&rf(int(next())) * &x()) + &(&rf(int(next())) * &y()))
                + &(&rf(int(next())) * &(&x() * &l()));
            &p + &rf(int(next()))
        })
    }

    #[test]
    fn berkowitz_agrees_with_elimination() {
        // det(μI − B) two ways, for sizes 1…5 and with denominators and trig atoms.
        for n in 1..=5 {
            let b = dense(n, n as u64);
            assert_eq!(
                b.charpoly(mu()),
                pencil_by_elimination(&Matrix::identity(n), &b),
                "n = {n}"
            );
        }
        let b = sample();
        let cp = b.charpoly(mu());
        assert_eq!(cp, pencil_by_elimination(&Matrix::identity(3), &b));
        // Cayley–Hamilton's constant term: χ(0) = (−1)ⁿ det B.
        let at_zero = cp.subs(&|v| (v == mu()).then(RatFunc::zero)).unwrap();
        assert_eq!(at_zero, -&b.determinant());
        // The pencil with a nonidentity A goes by elimination and agrees with the identity
        // route after A⁻¹: det(μA − B) = det A · det(μI − A⁻¹B).
        let a = Matrix::from_rows(vec![
            vec![&one() + &(&x() * &x()), zero(), x()],
            vec![zero(), &one() + &one(), zero()],
            vec![x(), zero(), &one() + &(&y() * &y())],
        ]);
        let b = dense(3, 7);
        let direct = Matrix::pencil_determinant(&a, &b, mu());
        let via_inverse = &a.determinant() * &a.inverse().unwrap().mul(&b).charpoly(mu());
        assert_eq!(direct, via_inverse);
        assert_eq!(direct, pencil_by_elimination(&a, &b));
    }

    #[test]
    fn inverse_times_matrix_is_identity() {
        let m = sample();
        let inv = m.inverse().expect("nonsingular");
        assert_eq!(inv.mul(&m), Matrix::identity(3));
        assert_eq!(m.mul(&inv), Matrix::identity(3));
    }

    #[test]
    fn solve_satisfies_the_system() {
        let m = sample();
        let b = vec![one(), x(), l().pow(-1).unwrap()];
        let sol = m.solve(&b).expect("nonsingular");
        assert_eq!(m.mul_vec(&sol), b);
        assert_eq!(sol, m.inverse().unwrap().mul_vec(&b));
    }

    #[test]
    fn rank_deficient_matrix() {
        let r1 = vec![x(), one(), c()];
        let r2 = vec![l(), y(), s()];
        let r3: Vec<RatFunc> = (0..3)
            .map(|j| &(&x() * &r1[j]) + &(&c() * &r2[j]))
            .collect();
        let m = Matrix::from_rows(vec![r1, r2, r3]);
        assert_eq!(m.rank(), 2);
        assert!(m.determinant().is_zero());
        assert!(cofactor_det(&m).is_zero());
        assert_eq!(m.inverse(), None);
        assert_eq!(m.solve(&[one(), zero(), zero()]), None);
        let ns = m.null_space();
        assert_eq!(ns.len(), 1);
        for v in &ns {
            assert!(v.iter().any(|e| !e.is_zero()));
            assert!(m.mul_vec(v).iter().all(RatFunc::is_zero));
        }
    }

    #[test]
    fn null_space_of_a_wide_matrix() {
        let m = Matrix::from_rows(vec![
            vec![one(), x(), c(), zero()],
            vec![l(), zero(), s(), y()],
        ]);
        assert_eq!(m.rank(), 2);
        let ns = m.null_space();
        assert_eq!(ns.len(), 2);
        for v in &ns {
            assert!(m.mul_vec(v).iter().all(RatFunc::is_zero));
        }
        // The basis vectors are independent.
        assert_eq!(Matrix::from_rows(ns).rank(), 2);
        assert_eq!(Matrix::zeros(2, 3).rank(), 0);
        assert_eq!(Matrix::zeros(2, 3).null_space().len(), 3);
    }

    #[test]
    fn inverse_of_empty_matrix() {
        assert_eq!(Matrix::identity(0).inverse(), Some(Matrix::identity(0)));
    }
}

// ---------------------------------------------------------------------------------------------
// 8. Sign proofs.
// ---------------------------------------------------------------------------------------------

mod signs {
    use super::*;

    /// λ and ρ real, μ positive, Λ nonzero, θ a coordinate.
    fn symbols() -> Symbols {
        let mut s = Symbols::new();
        s.add("lambda", SymbolKind::Parameter, Sign::Real);
        s.add("rho", SymbolKind::Parameter, Sign::Real);
        s.add("mu", SymbolKind::Parameter, Sign::Positive);
        s.add("Lambda", SymbolKind::Parameter, Sign::NonZero);
        s.add("theta", SymbolKind::Coordinate, Sign::Real);
        s
    }

    fn parse(s: &Symbols, text: &str) -> RatFunc {
        parse_str(text, &Scope::everything(s)).unwrap()
    }

    fn pos(text: &str) -> bool {
        let s = symbols();
        provably_positive(&parse(&s, text), &s)
    }

    fn nonpos(text: &str) -> bool {
        let s = symbols();
        provably_nonpositive(&parse(&s, text), &s)
    }

    #[test]
    fn positive() {
        assert!(pos("1 + lambda^2"));
        assert!(pos("mu"));
        assert!(pos("mu^-1 + rho^2"));
        assert!(pos("Lambda^2"));
        assert!(pos("Lambda^-2"));
        assert!(pos("sqrt(2)*mu"));
        assert!(pos("mu/(1 + lambda^2)"));
        assert!(pos("1 + cos(theta)^2"));
        assert!(pos("-1/(-1 - rho^2)"));
        assert!(!pos("rho"));
        assert!(!pos("Lambda"));
        assert!(!pos("rho^2"));
        assert!(!pos("0"));
        assert!(!pos("1 - lambda^2"));
        assert!(!pos("cos(theta)"));
    }

    #[test]
    fn positive_by_completing_the_square() {
        // (λ − ρ)² + 1, and a quadratic form of a positive-definite matrix.
        assert!(pos("lambda^2 - 2*lambda*rho + rho^2 + 1"));
        assert!(pos("lambda^2 - 2*lambda*rho + 2*rho^2 + 1"));
        assert!(pos(
            "mu^2*Lambda^-2*(1 + lambda^2) + 2*mu*Lambda^-1*rho*lambda^2 + 1 + rho^2*lambda^2"
        ));
        // Only ≥ 0 (zero at λ = ρ = 0), or not of one sign: not proved.
        assert!(!pos("lambda^2 - 2*lambda*rho + 2*rho^2"));
        assert!(!pos("lambda^2 - 3*lambda*rho + rho^2 + 1"));
        assert!(!pos("lambda^2 + rho + 1"));
        assert!(!pos("-(lambda^2 - 2*lambda*rho + rho^2 + 1)/(1 + mu)"));
        assert!(pos("-(lambda^2 - 2*lambda*rho + rho^2 + 1)/(-1 - mu)"));
    }

    #[test]
    fn limits_at_infinity() {
        use omni::core::analysis::{limit_at_infinity, Limit};
        let s = symbols();
        let mu = s.var_named("mu").unwrap();
        let lim = |t: &str| limit_at_infinity(&parse(&s, t), mu, &s);
        assert_eq!(
            lim("(mu^2 + rho)/(2*mu^2 + 1)"),
            Limit::Finite(parse(&s, "1/2"))
        );
        assert_eq!(lim("rho/(mu + 1)"), Limit::Finite(RatFunc::zero()));
        assert_eq!(lim("mu^3 - 5*mu^2"), Limit::PlusInfinity);
        assert_eq!(lim("-(1 + lambda^2)*mu"), Limit::MinusInfinity);
        assert_eq!(
            lim("rho*mu + 1"),
            Limit::Infinite {
                sign_of: parse(&s, "rho")
            }
        );
        assert_eq!(lim("mu^-1 + rho"), Limit::Finite(parse(&s, "rho")));
    }

    #[test]
    fn nonpositive() {
        assert!(nonpos("-rho^2"));
        assert!(nonpos("0"));
        assert!(nonpos("-mu"));
        assert!(nonpos("-rho^2/(1 + lambda^2)"));
        assert!(nonpos("-lambda^2*mu - 3"));
        assert!(!nonpos("rho"));
        assert!(!nonpos("-rho"));
        assert!(!nonpos("1"));
        assert!(!nonpos("rho^2"));
        assert!(!nonpos("-Lambda"));
    }
}
