//! The steady-motion solver on random polynomial systems with a known solution: every branch it
//! returns satisfies the system (soundness), and the known solution lies on one of them
//! (completeness, at a generic parameter value).

use omni::core::algebra::univariate::resultant;
use omni::core::algebra::{div_exact, Monomial, Poly, RatFunc, Sign, SymbolKind, Symbols, Var, Q};
use omni::core::analysis::steady::{solve_system, Branch};
use omni::core::analysis::AnalysisError;
use proptest::prelude::*;

struct Setup {
    symbols: Symbols,
    x: Var,
    y: Var,
    a: Var,
}

fn setup() -> Setup {
    let mut symbols = Symbols::new();
    let a = symbols.add("a", SymbolKind::Parameter, Sign::Real);
    let x = symbols.add("x", SymbolKind::Other, Sign::Real);
    let y = symbols.add("y", SymbolKind::Other, Sign::Real);
    Setup {
        x: symbols.var(x),
        y: symbols.var(y),
        a: symbols.var(a),
        symbols,
    }
}

/// A small polynomial in x, y, a: up to three terms, degree ≤ 1 in each of x, y, a.
fn small_poly() -> impl Strategy<Value = Vec<(u8, u8, u8, i64)>> {
    prop::collection::vec((0u8..2, 0u8..2, 0u8..2, -3i64..=3), 1..=3)
}

fn build(s: &Setup, terms: &[(u8, u8, u8, i64)]) -> Poly {
    Poly::from_terms(
        terms
            .iter()
            .map(|&(i, j, k, c)| {
                (
                    Monomial::from_factors(vec![(s.x, i as i32), (s.y, j as i32), (s.a, k as i32)]),
                    Q::int(c),
                )
            })
            .collect(),
    )
}

fn at_point(e: &RatFunc, s: &Setup, p: &(Q, Q, Q)) -> Option<Q> {
    e.eval_exact(&|v| {
        if v == s.x {
            p.0.clone()
        } else if v == s.y {
            p.1.clone()
        } else if v == s.a {
            p.2.clone()
        } else {
            panic!("unexpected variable")
        }
    })
}

/// Whether the point lies on the branch: its equations and relations vanish, its conditions do
/// not, and its solved unknowns take the point's values.
fn contains(b: &Branch, s: &Setup, p: &(Q, Q, Q)) -> bool {
    let zero = |e: &Poly| at_point(&RatFunc::from(e.clone()), s, p) == Some(Q::int(0));
    let value = |v: Var| {
        if v == s.x {
            p.0.clone()
        } else if v == s.y {
            p.1.clone()
        } else {
            p.2.clone()
        }
    };
    b.eqs.iter().all(zero)
        && b.implicit.iter().all(zero)
        && b.nonzero
            .iter()
            .all(|e| at_point(&RatFunc::from(e.clone()), s, p) != Some(Q::int(0)))
        && b.solved
            .iter()
            .chain(b.relations.iter())
            .all(|(v, e)| at_point(e, s, p) == Some(value(*v)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn branches_are_sound_and_cover_the_known_solution(
        a11 in small_poly(), a12 in small_poly(), a21 in small_poly(), a22 in small_poly(),
        x0 in -2i64..=2, y0 in -2i64..=2,
    ) {
        let s = setup();
        // F = M(x, y, a)·(x − x₀, y − y₀): (x₀, y₀) solves it for every a.
        let dx = &Poly::var(s.x) - &Poly::int(x0);
        let dy = &Poly::var(s.y) - &Poly::int(y0);
        let f1 = &(&build(&s, &a11) * &dx) + &(&build(&s, &a12) * &dy);
        let f2 = &(&build(&s, &a21) * &dx) + &(&build(&s, &a22) * &dy);
        prop_assume!(!f1.is_zero() || !f2.is_zero());
        let branches = match solve_system(&s.symbols, &[s.x, s.y], vec![f1.clone(), f2.clone()]) {
            Ok(b) => b,
            Err(AnalysisError::TooHard { .. }) => return Ok(()),
            Err(e) => panic!("unexpected error {e:?}"),
        };
        for b in &branches {
            for f in [&f1, &f2] {
                let r = RatFunc::from(f.clone())
                    .subs(&|v| {
                        b.solved
                            .iter()
                            .chain(b.relations.iter())
                            .find(|(w, _)| *w == v)
                            .map(|(_, e)| e.clone())
                    })
                    .expect("the branch's solution is defined");
                // Zero modulo the branch's relations among the parameters.
                let vanishes = |p: &Poly| {
                    p.is_zero() || b.implicit.iter().any(|i| div_exact(p, i).is_some())
                };
                match b.eqs.len() {
                    0 => prop_assert!(vanishes(r.numer()), "residual {:?} on {:?}", r, b),
                    1 => {
                        let e = &b.eqs[0];
                        let z = [s.x, s.y].into_iter().find(|&u| e.contains(u));
                        if let (Some(z), false) = (z, vanishes(r.numer())) {
                            let res = resultant(e, r.numer(), z);
                            prop_assert!(
                                res.map(|q| vanishes(q.numer())).unwrap_or(true),
                                "residual {:?} is not zero on {:?}", r, b
                            );
                        }
                    }
                    _ => {}
                }
            }
        }
        let p = (Q::int(x0), Q::int(y0), Q::new(3.into(), 7.into()));
        prop_assert!(
            branches.iter().any(|b| contains(b, &s, &p)),
            "({x0}, {y0}) at a = 3/7 is on no branch of {:?}", branches
        );
    }
}
