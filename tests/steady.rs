//! The steady-motion solver on random polynomial systems with a known solution: every branch it
//! returns satisfies the system (soundness), and the known solution lies on one of them
//! (completeness, at a generic parameter value).
//!
//! Soundness is checked symbolically where the branch allows it (no equation left: the
//! residual vanishes; one equation: its resultant with the residual does), and otherwise at the
//! rational points of the branch on a grid. Systems the solver calls too hard, and branches no
//! check reached, are counted; their shares must stay below measured ceilings.

use crate::common::run_deterministic;
use omni::core::algebra::{div_exact, Monomial, Poly, RatFunc, Sign, SymbolKind, Symbols, Var, Q};
use omni::core::analysis::AnalysisError;
use omni_core::algebra::univariate::resultant;
use omni_core::analysis::steady::{solve_system, Branch};
use proptest::prelude::*;
use std::cell::Cell;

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

/// How each branch was checked: symbolically, at rational points, or not at all.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Checked {
    Symbolically,
    AtPoints,
    Not,
}

/// Small rationals for the grid of the free unknowns.
fn grid() -> Vec<Q> {
    let mut g: Vec<Q> = (-3..=3).map(Q::int).collect();
    for (n, d) in [(1, 2), (-1, 2), (3, 2), (-3, 2), (1, 3), (-1, 3)] {
        g.push(Q::new(n.into(), d.into()));
    }
    g
}

/// Checks a branch at its rational points with x, y on the grid (or solved) and a at a few
/// values: wherever the branch's equations, relations and conditions hold, F must vanish.
/// Returns whether some point of the branch was found.
fn check_at_points(b: &Branch, s: &Setup, fs: &[&Poly]) -> Result<bool, TestCaseError> {
    let solved = |v: Var| b.solved.iter().any(|(w, _)| *w == v);
    let free: Vec<Var> = [s.x, s.y].into_iter().filter(|&v| !solved(v)).collect();
    let g = grid();
    let mut found = false;
    let a_values = [
        Q::new(3.into(), 7.into()),
        Q::int(-2),
        Q::new(5.into(), 3.into()),
    ];
    let mut values = vec![Q::int(0); free.len()];
    let combos = g.len().pow(free.len() as u32);
    for a in &a_values {
        for k in 0..combos {
            let mut rest = k;
            for v in values.iter_mut() {
                *v = g[rest % g.len()].clone();
                rest /= g.len();
            }
            let mut p = (Q::int(0), Q::int(0), a.clone());
            for (v, val) in free.iter().zip(&values) {
                if *v == s.x {
                    p.0 = val.clone();
                } else {
                    p.1 = val.clone();
                }
            }
            // Relations solved for a fix it (they are among the parameters only).
            let mut ok = true;
            for (v, e) in &b.relations {
                match at_point(e, s, &p) {
                    Some(val) if *v == s.a => p.2 = val,
                    _ => ok = false,
                }
            }
            // The solved unknowns, from the free ones.
            for (v, e) in &b.solved {
                match at_point(e, s, &p) {
                    Some(val) if *v == s.x => p.0 = val,
                    Some(val) if *v == s.y => p.1 = val,
                    _ => ok = false,
                }
            }
            if !ok || !contains(b, s, &p) {
                continue;
            }
            found = true;
            for f in fs {
                let r = at_point(&RatFunc::from((*f).clone()), s, &p);
                prop_assert_eq!(
                    r,
                    Some(Q::int(0)),
                    "{:?} does not vanish at {:?} on the branch {:?}",
                    f,
                    p,
                    b
                );
            }
        }
    }
    Ok(found)
}

/// Checks one branch; the way it was checked.
fn check_branch(b: &Branch, s: &Setup, fs: &[&Poly]) -> Result<Checked, TestCaseError> {
    // Zero modulo the branch's relations among the parameters, on the branch: a relation's
    // factors that the branch declares nonzero are divided out first (v₀² − v₀ = 0 with v₀ ≠ 0
    // is v₀ = 1, where (1 − v₀)² vanishes).
    let relations: Vec<Poly> = b
        .implicit
        .iter()
        .map(|i| {
            let mut i = i.clone();
            for nz in &b.nonzero {
                loop {
                    let g = omni::core::algebra::gcd(&i, nz);
                    if g.is_constant() {
                        break;
                    }
                    i = div_exact(&i, &g).expect("the gcd divides");
                }
            }
            i
        })
        .collect();
    let vanishes = |p: &Poly| p.is_zero() || relations.iter().any(|i| div_exact(p, i).is_some());
    let mut symbolic = b.eqs.len() <= 1;
    for f in fs {
        let r = RatFunc::from((*f).clone())
            .subs(&|v| {
                b.solved
                    .iter()
                    .chain(b.relations.iter())
                    .find(|(w, _)| *w == v)
                    .map(|(_, e)| e.clone())
            })
            .expect("the branch's solution is defined");
        match b.eqs.len() {
            0 => prop_assert!(vanishes(r.numer()), "residual {:?} on {:?}", r, b),
            1 => {
                let e = &b.eqs[0];
                let z = [s.x, s.y].into_iter().find(|&u| e.contains(u));
                if let (Some(z), false) = (z, vanishes(r.numer())) {
                    match resultant(e, r.numer(), z) {
                        Some(q) => prop_assert!(
                            vanishes(q.numer()),
                            "residual {:?} is not zero on {:?}",
                            r,
                            b
                        ),
                        None => symbolic = false,
                    }
                }
            }
            _ => {}
        }
    }
    // Every branch is also checked at its rational points (the only check with two or more
    // equations left).
    let found = check_at_points(b, s, fs)?;
    Ok(match (symbolic, found) {
        (true, _) => Checked::Symbolically,
        (false, true) => Checked::AtPoints,
        (false, false) => Checked::Not,
    })
}

const CASES: u32 = 1000;

/// The systems the random search once failed on (a residual (1 − v₀)²/v₀ on a branch with
/// v₀² − v₀ = 0, v₀ ≠ 0, which vanishes there): every branch checks, and the known solution is
/// on one.
#[test]
fn systems_found_by_the_search() {
    type Terms = Vec<(u8, u8, u8, i64)>;
    let cases: [(Terms, Terms, Terms, Terms, i64, i64); 2] = [
        (
            vec![(0, 0, 1, -1)],
            vec![(1, 1, 0, -1), (0, 0, 0, 1)],
            vec![(1, 1, 0, 1), (1, 0, 1, 1)],
            vec![(1, 1, 0, -1)],
            0,
            -1,
        ),
        (
            vec![(1, 1, 1, 1), (1, 1, 0, -1)],
            vec![(1, 0, 1, 1), (1, 0, 0, 1)],
            vec![(1, 1, 0, -1), (1, 0, 1, 1)],
            vec![(1, 0, 1, 1)],
            0,
            1,
        ),
    ];
    for (a11, a12, a21, a22, x0, y0) in cases {
        let s = setup();
        let dx = &Poly::var(s.x) - &Poly::int(x0);
        let dy = &Poly::var(s.y) - &Poly::int(y0);
        let f1 = &(&build(&s, &a11) * &dx) + &(&build(&s, &a12) * &dy);
        let f2 = &(&build(&s, &a21) * &dx) + &(&build(&s, &a22) * &dy);
        let found =
            solve_system(&s.symbols, &[s.x, s.y], vec![f1.clone(), f2.clone()]).expect("solvable");
        for b in &found {
            let checked = check_branch(b, &s, &[&f1, &f2]).expect("the branch is sound");
            assert!(!matches!(checked, Checked::Not), "{b:?} unchecked");
        }
        let p = (Q::int(x0), Q::int(y0), Q::new(3.into(), 7.into()));
        assert!(found.iter().any(|b| contains(b, &s, &p)), "{found:?}");
    }
}

#[test]
fn branches_are_sound_and_cover_the_known_solution() {
    let [cases, too_hard, branches, symbolic, at_points, unchecked, multi] =
        std::array::from_fn::<_, 7, _>(|_| Cell::new(0usize));
    let strategy = (
        small_poly(),
        small_poly(),
        small_poly(),
        small_poly(),
        -2i64..=2,
        -2i64..=2,
    );
    // A fixed seed, so that CI is deterministic; the case another seed found is kept as
    // `a_vanishing_pivot_in_a_parameter_keeps_its_branch` (below).
    run_deterministic(CASES, strategy, |(a11, a12, a21, a22, x0, y0)| {
        let s = setup();
        // F = M(x, y, a)·(x − x₀, y − y₀): (x₀, y₀) solves it for every a.
        let dx = &Poly::var(s.x) - &Poly::int(x0);
        let dy = &Poly::var(s.y) - &Poly::int(y0);
        let f1 = &(&build(&s, &a11) * &dx) + &(&build(&s, &a12) * &dy);
        let f2 = &(&build(&s, &a21) * &dx) + &(&build(&s, &a22) * &dy);
        if f1.is_zero() && f2.is_zero() {
            return Ok(());
        }
        cases.set(cases.get() + 1);
        let found = match solve_system(&s.symbols, &[s.x, s.y], vec![f1.clone(), f2.clone()]) {
            Ok(b) => b,
            Err(AnalysisError::TooHard { .. }) => {
                too_hard.set(too_hard.get() + 1);
                return Ok(());
            }
            Err(e) => panic!("unexpected error {e:?}"),
        };
        for b in &found {
            branches.set(branches.get() + 1);
            multi.set(multi.get() + (b.eqs.len() >= 2) as usize);
            let counter = match check_branch(b, &s, &[&f1, &f2])? {
                Checked::Symbolically => &symbolic,
                Checked::AtPoints => &at_points,
                Checked::Not => &unchecked,
            };
            counter.set(counter.get() + 1);
        }
        let p = (Q::int(x0), Q::int(y0), Q::new(3.into(), 7.into()));
        prop_assert!(
            found.iter().any(|b| contains(b, &s, &p)),
            "({x0}, {y0}) at a = 3/7 is on no branch of {:?}",
            found
        );
        Ok(())
    });
    let (n, nb) = (cases.get(), branches.get());
    eprintln!(
        "steady: {n} systems, {} too hard; {nb} branches ({} with two or more equations): \
         {} checked symbolically, {} at rational points, {} unchecked",
        too_hard.get(),
        multi.get(),
        symbolic.get(),
        at_points.get(),
        unchecked.get()
    );
    let share = |k: usize, of: usize| k as f64 / of.max(1) as f64;
    assert!(
        share(too_hard.get(), n) <= TOO_HARD_CEILING,
        "{} of {n} systems too hard",
        too_hard.get()
    );
    assert!(
        share(unchecked.get(), nb) <= UNCHECKED_CEILING,
        "{} of {nb} branches unchecked",
        unchecked.get()
    );
}

/// Found by the random search (session 6): f₁ = 5yax − (y + ya)(y + 1), f₂ = 3ax − 2a(y + 1).
/// For a ∉ {0, 3/7} the solutions are (2/3, 0) and (0, −1); at a = 3/7 the whole line
/// x = (2y + 2)/3 solves it, and at a = 0 the lines y = 0 and y = −1. The solver used to assume
/// a pivot in the parameters nonzero (3 − 7a, a) and lost the special values; it now splits
/// on it, so each special value keeps its own branch.
#[test]
fn a_vanishing_pivot_in_a_parameter_keeps_its_branch() {
    let s = setup();
    type Terms = Vec<(u8, u8, u8, i64)>;
    let (a11, a12, a21, a22): (Terms, Terms, Terms, Terms) = (
        vec![(0, 1, 1, 3), (0, 1, 1, 2)],
        vec![(0, 1, 0, -1), (0, 1, 1, -1)],
        vec![(0, 0, 1, 3)],
        vec![(0, 0, 1, -2)],
    );
    let dx = Poly::var(s.x);
    let dy = &Poly::var(s.y) + &Poly::int(1);
    let f1 = &(&build(&s, &a11) * &dx) + &(&build(&s, &a12) * &dy);
    let f2 = &(&build(&s, &a21) * &dx) + &(&build(&s, &a22) * &dy);
    let found =
        solve_system(&s.symbols, &[s.x, s.y], vec![f1.clone(), f2.clone()]).expect("solvable");
    let points = [
        // On the line of a = 3/7, away from the generic solutions.
        (Q::int(4), Q::int(5), Q::new(3.into(), 7.into())),
        (Q::int(0), Q::int(-1), Q::new(3.into(), 7.into())),
        // On the lines of a = 0, x free.
        (Q::int(5), Q::int(0), Q::int(0)),
        (Q::int(7), Q::int(-1), Q::int(0)),
        // The generic solutions.
        (Q::new(2.into(), 3.into()), Q::int(0), Q::int(2)),
        (Q::int(0), Q::int(-1), Q::int(2)),
    ];
    for p in &points {
        assert!(found.iter().any(|b| contains(b, &s, p)), "{p:?}: {found:?}");
    }
    // And every branch is sound: checked as in the property test.
    for b in &found {
        assert!(
            !matches!(check_branch(b, &s, &[&f1, &f2]), Ok(Checked::Not) | Err(_)),
            "{b:?}"
        );
    }
}

/// Measured: 20–25 % (82 of 400): the solver reports a branch left with several equations that
/// are not a triangular set as beyond it, rather than returning it. A solver that gives up more
/// often fails.
const TOO_HARD_CEILING: f64 = 0.35;
/// Measured: 0 (of 734 branches, all checked symbolically; none had two or more equations, as
/// those end as too hard). Branches with no symbolic check and no rational point on the grid.
const UNCHECKED_CEILING: f64 = 0.1;

/// An equation that factors splits into branches before solving: b²ω³ = 0 is ω = 0 or b = 0,
/// u(d₁cos φ + d₂)³ = 0 is u = 0 or d₁cos φ + d₂ = 0; no family is linearized at a point
/// that is not steady, and a family left implicit says so instead of being linearized at a
/// generic point of its free unknowns.
#[test]
fn factored_equations_split_into_branches() {
    use omni::core::analysis::steady::steady;
    use omni::core::mechanics::{derive, SpecBuilder};
    let base = |name: &str, q3: &str| {
        SpecBuilder::new(name)
            .parameter("m", Sign::Positive)
            .parameter("I", Sign::Positive)
            .coordinates(&["x", "y", q3])
            .pseudovelocities(&["v", "omega"])
            .kinematics("x", &format!("cos({q3})*v"))
            .kinematics("y", &format!("sin({q3})*v"))
            .kinematics(q3, "omega")
            .kinetic_energy(&format!("m/2*(dot(x)^2 + dot(y)^2) + I/2*dot({q3})^2"))
    };
    let cubic = base("cubic-friction", "theta")
        .parameter("b", Sign::Real)
        .dissipation("-b^2*omega^4/4");
    let motor = base("motor", "phi")
        .parameter("d1", Sign::Real)
        .parameter("d2", Sign::Real)
        .input("u")
        .force("phi", "u*(d1*cos(phi) + d2)^3");
    // The motor: u = 0 or d₁ = d₂ = 0 hold everywhere (four overlapping families of the pivot's
    // case splits), d₁cos φ + d₂ = 0 on one, implicit in sin φ.
    for (b, families) in [(cubic, 2), (motor, 5)] {
        let eq = derive(&b.build().expect("valid")).expect("derives");
        let st = steady(&eq, "", "").expect("solved");
        let name = &eq.spec().name;
        assert_eq!(st.families.len(), families, "{name}");
        for fam in &st.families {
            // No family keeps a product as an equation.
            for e in &fam.equations {
                assert!(e.len() > 1, "{name}: a monomial equation left: {e:?}");
            }
            match st.linearize(&eq, fam) {
                Ok(_) | Err(AnalysisError::ImplicitFamily { .. }) => {}
                Err(e) => panic!("{name}: {e}"),
            }
        }
    }
}
