//! The algebra on random expression trees: the canonical form is a function of the value, so
//! ring laws hold as structural equality; gcds divide; derivatives obey the product rule; and
//! exact evaluation at a rational point commutes with every operation.
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use omni_core::algebra::radical::sqrt_rational;
use omni_core::algebra::{
    div_exact, divide, gcd, Budget, Poly, RatFunc, Role, Sign, SymbolId, SymbolKind, Symbols, Var,
    Q,
};

/// An expression tree over three plain symbols, a nonzero one, cos/sin of a coordinate and
/// square roots.
#[derive(Arbitrary, Debug)]
enum Tree {
    Int(i8),
    Var(u8),
    Sqrt(u8),
    Add(Box<Tree>, Box<Tree>),
    Sub(Box<Tree>, Box<Tree>),
    Mul(Box<Tree>, Box<Tree>),
    Pow(Box<Tree>, u8),
}

const X: u32 = 0;
const Y: u32 = 1;
const L: u32 = 2;
const TH: u32 = 3;

/// The handle of the symbol at a position of a table of four anonymous symbols (x, y, Λ, θ).
fn id(index: u32) -> SymbolId {
    static IDS: std::sync::OnceLock<Vec<SymbolId>> = std::sync::OnceLock::new();
    IDS.get_or_init(|| {
        let mut t = Symbols::new();
        (0..4)
            .map(|k| t.add(&format!("s{k}"), SymbolKind::Other, Sign::Real))
            .collect()
    })[index as usize]
}

fn var(k: u8) -> Var {
    match k % 6 {
        0 => Var::real(id(X)),
        1 => Var::real(id(Y)),
        2 => Var::nonzero(id(L)),
        3 => Var::real(id(TH)),
        4 => Var::cos(id(TH)),
        _ => Var::sin(id(TH)),
    }
}

fn build(t: &Tree, depth: u32, budget: &mut u32) -> Option<Poly> {
    if depth > 6 || *budget == 0 {
        return None;
    }
    *budget -= 1;
    Some(match t {
        Tree::Int(n) => Poly::int(i64::from(*n)),
        Tree::Var(k) => Poly::var(var(*k)),
        Tree::Sqrt(n) => sqrt_rational(&Q::from(i64::from(*n % 30) + 1))
            .ok()?
            .numer()
            .clone(),
        Tree::Add(a, b) => &build(a, depth + 1, budget)? + &build(b, depth + 1, budget)?,
        Tree::Sub(a, b) => &build(a, depth + 1, budget)? - &build(b, depth + 1, budget)?,
        Tree::Mul(a, b) => &build(a, depth + 1, budget)? * &build(b, depth + 1, budget)?,
        Tree::Pow(a, e) => {
            let p = build(a, depth + 1, budget)?;
            if p.len() > 8 {
                return None;
            }
            p.pow(u32::from(*e % 4))
        }
    })
}

/// A rational point: x = 3/7, y = −2, Λ = 5/3, θ on the unit circle at t = 1/2
/// (cos θ = 3/5, sin θ = 4/5), so sin² + cos² = 1 holds exactly.
fn at(v: Var) -> Q {
    let Some(index) = v.symbol().map(|s| s.index() as u32) else {
        return Q::from(0);
    };
    match (index, v.role()) {
        (X, Role::Real) => Q::from_i128(3, 7),
        (Y, Role::Real) => Q::from(-2),
        (L, Role::NonZero) => Q::from_i128(5, 3),
        (TH, Role::Real) => Q::from_i128(1, 2),
        (TH, Role::Cos) => Q::from_i128(3, 5),
        (TH, Role::Sin) => Q::from_i128(4, 5),
        _ => Q::from(0),
    }
}

fn value(p: &Poly) -> Option<Q> {
    if p.contains_where(|v| v.role() == Role::Sqrt) {
        return None;
    }
    p.eval_exact(&at)
}

/// With `OMNI_FUZZ_PRINT`, the time of one step of the checks.
fn trace(step: &str, since: std::time::Instant) {
    if std::env::var_os("OMNI_FUZZ_PRINT").is_some() {
        eprintln!("{step}: {:?}", since.elapsed());
    }
}

fuzz_target!(|input: (Tree, Tree, Tree)| {
    let mut budget = 40;
    let (Some(a), Some(b), Some(c)) = (
        build(&input.0, 0, &mut budget),
        build(&input.1, 0, &mut budget),
        build(&input.2, 0, &mut budget),
    ) else {
        return;
    };
    // `OMNI_FUZZ_PRINT=1 …/algebra ARTIFACT` shows the operands of a finding (docs/fuzzing.md).
    if std::env::var_os("OMNI_FUZZ_PRINT").is_some() {
        eprintln!("a = {a:?}\nb = {b:?}\nc = {c:?}");
    }
    // Ring laws as structural equality.
    let t = std::time::Instant::now();
    assert_eq!(&a * &b, &b * &a);
    assert_eq!(&(&a + &b) * &c, &(&a * &c) + &(&b * &c));
    assert_eq!(&(&a * &b) * &c, &a * &(&b * &c));
    assert!((&a - &a).is_zero());
    trace("ring laws", t);
    let t = std::time::Instant::now();
    // Evaluation commutes with the operations.
    if let (Some(va), Some(vb)) = (value(&a), value(&b)) {
        assert_eq!(value(&(&a * &b)), Some(va.clone() * vb.clone()));
        assert_eq!(value(&(&a + &b)), Some(va + vb));
    }
    // Product rule in x and in θ (with its trigonometric atoms).
    let x = var(0);
    assert_eq!(
        (&a * &b).diff_var(x),
        &(&a.diff_var(x) * &b) + &(&a * &b.diff_var(x))
    );
    assert_eq!(
        (&a * &b).diff_symbol(id(TH)),
        &(&a.diff_symbol(id(TH)) * &b) + &(&a * &b.diff_symbol(id(TH)))
    );
    trace("evaluation and product rules", t);
    // The gcd divides both, in the free ring (div_exact) and in the ring (divide), and the
    // cofactors are exact; square roots and sines included.
    if a.len() <= 12 && b.len() <= 12 && !a.is_zero() && !b.is_zero() && !c.is_zero() {
        let t = std::time::Instant::now();
        let g = gcd(&(&a * &c), &(&b * &c));
        trace("gcd", t);
        assert!(!g.is_zero());
        assert!(
            div_exact(&(&a * &c), &g).is_some(),
            "gcd divides the first in the free ring"
        );
        assert!(
            div_exact(&(&b * &c), &g).is_some(),
            "gcd divides the second in the free ring"
        );
        let qa = divide(&(&a * &c), &g).expect("gcd divides the first");
        let qb = divide(&(&b * &c), &g).expect("gcd divides the second");
        assert_eq!(&qa * &g, &a * &c);
        assert_eq!(&qb * &g, &b * &c);
        // Rational functions: a·c / (b·c) = a / b.
        // Within the parser's budget (`RatFunc::new_within`): rationalizing b·c's square roots
        // and sines costs 2ᵏ − 1 conjugates, and the unbounded form took seconds on operands with
        // six roots (docs/fuzzing.md); a refusal is the bound working, not a finding.
        let budget = Budget::PARSER;
        let t = std::time::Instant::now();
        let r = RatFunc::new_within(&a * &c, &b * &c, budget);
        trace("a·c/(b·c)", t);
        if let Ok(r) = r {
            let t = std::time::Instant::now();
            assert_eq!(r, RatFunc::new(a.clone(), b.clone()));
            trace("a/b", t);
        }
    }
});
