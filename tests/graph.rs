//! The expression graph (`omni_core::algebra::graph`): a rational function put in the graph
//! expands back to itself; its value mod p at a point is the rational function's there; its
//! derivative on the graph expands to the exact derivative; a zero test says how it decided;
//! and a graph holds what the expanded form cannot.

use omni::core::algebra::{RatFunc, Var};
use omni::Equations;
use omni_core::algebra::graph::{Graph, Identity};
use omni_core::algebra::modp;

/// Every expression of a derivation that the graph is meant to hold: A, F and ν̇.
fn derived(eq: &Equations) -> Vec<RatFunc> {
    let mut out: Vec<RatFunc> = eq.mass_matrix().to_rows().into_iter().flatten().collect();
    out.extend(eq.rhs().iter().cloned());
    out.extend(eq.acceleration().into_iter().flatten().cloned());
    out
}

fn every_builtin() -> Vec<(&'static str, &'static Equations)> {
    omni::models::builtin()
        .into_iter()
        .map(|b| (b.name, (b.equations)()))
        .collect()
}

/// The rows of A ν̇ − F as nodes of `g`, ν̇ given, nothing expanded.
fn residuals(
    g: &mut Graph,
    eq: &Equations,
    nudot: &[RatFunc],
) -> Vec<omni_core::algebra::graph::Id> {
    let (a, f) = (eq.mass_matrix(), eq.rhs());
    (0..f.len())
        .map(|i| {
            let mut r = g.insert(&-&f[i]).expect("fits");
            for (j, x) in nudot.iter().enumerate() {
                let (aij, xj) = (
                    g.insert(&a[(i, j)]).expect("fits"),
                    g.insert(x).expect("fits"),
                );
                let t = g.mul(aij, xj).expect("fits");
                r = g.add(r, t).expect("fits");
            }
            r
        })
        .collect()
}

#[test]
fn every_builtin_expression_expands_back_from_the_graph() {
    for (name, eq) in every_builtin() {
        let mut g = Graph::new();
        let exprs = derived(eq);
        let ids: Vec<_> = exprs.iter().map(|e| g.insert(e).expect("fits")).collect();
        for (e, &id) in exprs.iter().zip(&ids) {
            let back = g.expand(id, u64::MAX).expect("within").expect("defined");
            assert_eq!(&back, e, "{name}");
        }
        // Shared by construction: the same expression is the same node.
        let again = g.insert(&exprs[0]).expect("fits");
        assert_eq!(again, ids[0], "{name}");
    }
}

#[test]
fn the_value_mod_p_is_the_rational_functions_value() {
    for (name, eq) in every_builtin() {
        let mut g = Graph::new();
        for (k, e) in derived(eq).iter().enumerate() {
            let id = g.insert(e).expect("fits");
            let salt = 7 + k as u64;
            let at = |v: Var| modp::sample(v, salt);
            assert_eq!(g.eval_mod(id, &at), modp::eval(e, &at), "{name}[{k}]");
        }
    }
}

#[test]
fn the_derivative_on_the_graph_is_the_exact_derivative() {
    for name in ["sleigh-train-1", "rolling-disc", "omniwheel-incline"] {
        let eq = (omni::models::find(name).expect("built-in").equations)();
        let spec = eq.spec();
        let mut g = Graph::new();
        for e in derived(eq) {
            let id = g.insert(&e).expect("fits");
            for &q in &spec.coordinates {
                let d = g.diff(id, q).expect("fits");
                let expanded = g.expand(d, u64::MAX).expect("within").expect("defined");
                assert_eq!(
                    expanded,
                    e.diff_symbol(q),
                    "{name}: d/d{}",
                    spec.symbols.get(q).name
                );
            }
        }
    }
}

#[test]
fn a_zero_test_says_how_it_decided() {
    let eq = (omni::models::find("omniwheel").expect("built-in").equations)();
    let mut g = Graph::new();
    // A ν̇ − F = 0, built on the graph without expanding: an identity, with its error bound.
    let residuals = residuals(&mut g, eq, eq.acceleration().expect("formed"));
    for &r in &residuals {
        match g.zero_test(r, 3) {
            Identity::ZeroWithError { points: 3, error } => assert!(error < 1e-40, "{error}"),
            other => panic!("A ν̇ − F: {other:?}"),
        }
    }
    // cos²θ + sin²θ − 1, zero only through the circle's relation.
    let theta = eq.spec().symbols.id("theta").expect("the heading");
    let (c, s) = (
        g.atom(Var::cos(theta)).expect("fits"),
        g.atom(Var::sin(theta)).expect("fits"),
    );
    let (c2, s2) = (g.mul(c, c).expect("fits"), g.mul(s, s).expect("fits"));
    let one = g.constant(omni::core::algebra::Q::int(1)).expect("fits");
    let sum = g.add(c2, s2).expect("fits");
    let circle = g.sub(sum, one).expect("fits");
    assert!(matches!(
        g.zero_test(circle, 2),
        Identity::ZeroWithError { points: 2, .. }
    ));
    // A perturbed residual is not zero, and that is a proof.
    let perturbed = g.add(residuals[0], c).expect("fits");
    assert!(matches!(
        g.zero_test(perturbed, 3),
        Identity::NonZero { .. }
    ));
}

/// Radicals take a square root mod a prime that has one: √3 (none mod 2⁶¹ − 1, which is 7 mod
/// 12) and √2 are both decided, and √3·√3 − 3 is zero while √3 − √2 is not.
#[test]
fn a_zero_test_takes_a_prime_with_the_roots_it_needs() {
    let mut g = Graph::new();
    let root3 = g.atom(Var::sqrt(3).expect("a prime")).expect("fits");
    let root2 = g.atom(Var::sqrt(2).expect("a prime")).expect("fits");
    let three = g.constant(omni::core::algebra::Q::int(3)).expect("fits");
    let square = g.mul(root3, root3).expect("fits");
    let zero = g.sub(square, three).expect("fits");
    assert!(matches!(
        g.zero_test(zero, 2),
        Identity::ZeroWithError { points: 2, .. }
    ));
    let difference = g.sub(root3, root2).expect("fits");
    assert!(matches!(
        g.zero_test(difference, 2),
        Identity::NonZero { .. }
    ));
}

/// A ν̇ − F = 0 for every built-in, decided on the graph without expanding the products, with
/// its error bound: √3 of the regular triangle, the lean of the rolling disc, the hitch angle.
#[test]
fn every_builtin_solves_its_equations_on_the_graph() {
    for (name, eq) in every_builtin() {
        let Some(nudot) = eq.acceleration() else {
            continue;
        };
        let mut g = Graph::new();
        for (i, r) in residuals(&mut g, eq, nudot).into_iter().enumerate() {
            match g.zero_test(r, 3) {
                Identity::ZeroWithError { points: 3, error } => {
                    assert!(error < 1e-30, "{name}: {error}")
                }
                other => panic!("{name}, row {i}: {other:?}"),
            }
        }
    }
}

/// (cos θ + sin θ + v)^(2³⁰) is 31 nodes; its expansion would have about 2⁵⁹ terms and is
/// refused at its budget at once, while its value mod p and its zero test are immediate.
#[test]
fn the_graph_holds_what_the_expansion_cannot() {
    let eq = (omni::models::find("chaplygin-sleigh")
        .expect("built-in")
        .equations)();
    let symbols = &eq.spec().symbols;
    let (theta, v) = (
        symbols.id("theta").expect("θ"),
        symbols.var_named("v").expect("v"),
    );
    let mut g = Graph::new();
    let (c, s, x) = (
        g.atom(Var::cos(theta)).expect("fits"),
        g.atom(Var::sin(theta)).expect("fits"),
        g.atom(v).expect("fits"),
    );
    let cs = g.add(c, s).expect("fits");
    let base = g.add(cs, x).expect("fits");
    let huge = g.pow(base, 1 << 30).expect("fits");
    assert!(g.len() < 40, "{} nodes", g.len());
    assert!(
        g.expand(huge, 1_000_000).is_err(),
        "the expansion is refused"
    );
    // A bound, not the degree: cos θ and sin θ are each (2, 2) in their t (numerator,
    // denominator), their sum (4, 4) with the denominators counted apart, and with v (5, 4); the
    // true numerator, 1 − t² + 2t + v(1 + t²), has degree 3.
    assert_eq!(g.degree_bound(huge), 5 << 30);
    assert!(matches!(g.zero_test(huge, 1), Identity::NonZero { .. }));
    // f64 evaluation, each node once: (cos 0 + sin 0 − 1)^(2³⁰) = 0.
    let value = g.eval_f64(huge, &|w| match w {
        w if w == Var::cos(theta) => 1.0,
        w if w == Var::sin(theta) => 0.0,
        _ => -1.0,
    });
    assert_eq!(value, 0.0);
}

/// An expansion visits only what its node reads: a huge node beside it costs nothing.
#[test]
fn an_expansion_reads_only_its_own_cone() {
    let eq = (omni::models::find("chaplygin-sleigh")
        .expect("built-in")
        .equations)();
    let symbols = &eq.spec().symbols;
    let (v, w) = (
        symbols.var_named("v").expect("v"),
        symbols.var_named("omega").expect("ω"),
    );
    let mut g = Graph::new();
    let one = g.constant(omni::core::algebra::Q::int(1)).expect("fits");
    // Made first, so that its nodes come before the small one's.
    let y = g.atom(w).expect("fits");
    let other = g.add(y, one).expect("fits");
    let huge = g.pow(other, 1 << 30).expect("fits");
    let x = g.atom(v).expect("fits");
    let base = g.add(x, one).expect("fits");
    let small = g.mul(base, base).expect("fits");
    assert!(huge < small);
    let expanded = g.expand(small, 1_000).expect("within").expect("defined");
    assert_eq!(
        expanded,
        crate::common::formula(&eq.spec().symbols, "v^2 + 2*v + 1")
    );
    let cone = g.cone(small);
    assert_eq!(
        cone.iter().filter(|&&c| c).count(),
        4,
        "v, 1, v + 1, (v + 1)²"
    );
}

/// A coordinate and its cosine are independent atoms of the ring: (1 + x²)·cos x − (1 − x²)
/// is not zero, although it vanishes if x were drawn as the t of cos x's point on the circle.
#[test]
fn a_symbol_and_its_angle_are_drawn_apart() {
    let eq = (omni::models::find("chaplygin-sleigh")
        .expect("built-in")
        .equations)();
    let x = eq.spec().symbols.id("x").expect("x");
    let mut g = Graph::new();
    let (q, c) = (
        g.atom(Var::real(x)).expect("fits"),
        g.atom(Var::cos(x)).expect("fits"),
    );
    let one = g.constant(omni::core::algebra::Q::int(1)).expect("fits");
    let q2 = g.mul(q, q).expect("fits");
    let plus = g.add(one, q2).expect("fits");
    let minus = g.sub(one, q2).expect("fits");
    let left = g.mul(plus, c).expect("fits");
    let e = g.sub(left, minus).expect("fits");
    assert!(matches!(g.zero_test(e, 3), Identity::NonZero { .. }));
}

/// The mass matrix derived on the graph — L* = (T − V)(q, V(q)ν) by substitution, A by two
/// derivatives, over the normalization — is the derivation's A for every built-in, exactly (by
/// expansion) and as an identity decided by evaluation.
#[test]
fn the_mass_matrix_derived_on_the_graph_is_the_derivations() {
    for (name, eq) in every_builtin() {
        let spec = eq.spec();
        let (n, m) = (spec.n(), spec.m());
        let mut g = Graph::new();
        let lagrangian = g
            .insert(&(&spec.kinetic_energy - &spec.potential_energy))
            .expect("fits");
        let qdot: Vec<_> = (0..n)
            .map(|i| g.insert(&spec.velocity_in_nu(i)).expect("fits"))
            .collect();
        let lstar = g
            .substitute(lagrangian, &|v| {
                (0..n).position(|i| spec.qdot(i) == v).map(|i| qdot[i])
            })
            .expect("fits")
            .expect("no division by zero");
        let norm = g.insert(&spec.normalization).expect("fits");
        let norm = g.inv(norm).expect("fits").expect("a nonzero normalization");
        for a in 0..m {
            let da = g.diff(lstar, spec.pseudovelocities[a]).expect("fits");
            for b in 0..m {
                let dab = g.diff(da, spec.pseudovelocities[b]).expect("fits");
                let entry = g.mul(dab, norm).expect("fits");
                let derived = &eq.mass_matrix()[(a, b)];
                let expanded = g.expand(entry, u64::MAX).expect("within").expect("defined");
                assert_eq!(&expanded, derived, "{name}: A[{a}][{b}]");
                let known = g.insert(derived).expect("fits");
                let difference = g.sub(entry, known).expect("fits");
                assert!(
                    matches!(g.zero_test(difference, 2), Identity::ZeroWithError { .. }),
                    "{name}: A[{a}][{b}]"
                );
            }
        }
    }
}

/// The derivation on the graph (`mechanics::on_graph`): every built-in's L*, A and F, derived
/// without expanding, are the expanded derivation's exactly (by expansion) and as identities
/// decided by evaluation.
#[test]
fn every_builtin_derives_on_the_graph_as_it_derives_expanded() {
    use omni_core::mechanics::on_graph::derive_on_graph;
    for (name, eq) in every_builtin() {
        let mut d = derive_on_graph(eq.spec()).expect("derives on the graph");
        let expand = |g: &Graph, id| g.expand(id, u64::MAX).expect("within").expect("defined");
        assert_eq!(
            &expand(&d.graph, d.lagrangian),
            eq.lagrangian(),
            "{name}: L*"
        );
        for (a, row) in d.mass_matrix.iter().enumerate() {
            for (b, &id) in row.iter().enumerate() {
                assert_eq!(
                    &expand(&d.graph, id),
                    &eq.mass_matrix()[(a, b)],
                    "{name}: A[{a}][{b}]"
                );
            }
        }
        for (a, &id) in d.rhs.clone().iter().enumerate() {
            assert_eq!(&expand(&d.graph, id), &eq.rhs()[a], "{name}: F[{a}]");
            let known = d.graph.insert(&eq.rhs()[a]).expect("fits");
            let difference = d.graph.sub(id, known).expect("fits");
            assert!(
                matches!(
                    d.graph.zero_test(difference, 2),
                    Identity::ZeroWithError { .. }
                ),
                "{name}: F[{a}]"
            );
        }
    }
}
