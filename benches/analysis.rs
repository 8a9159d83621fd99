//! Benchmarks of the whole analyses of §2 and §3 (issue 3, target ≤ 5 ms each), from the
//! derived equations to the stability conditions.
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use omni::core::analysis::steady::steady;
use omni::core::analysis::{conditions_at_infinity, linearize};
use omni::core::mechanics::derive;
use omni::models::{OmniVehicleControlled, OmniVehicleFriction};
use omni::NonholonomicModel;

/// §2: linearization at ν = (0, v, 0): B, det(μA − B), the zero root, the positive factor,
/// Hurwitz determinants, Liénard–Chipart conditions, and their limit as c → ∞.
fn section2(eq: &omni::Equations) -> usize {
    let lin = linearize(eq, "nu1 = 0, nu2 = v, nu3 = 0").expect("steady");
    let c = lin.symbols.var_named("c").expect("c");
    let limit = conditions_at_infinity(&lin.conditions, c, &lin.symbols);
    lin.conditions.len() + limit.len()
}

/// §3: the steady families under u₃ = −ρu₁ in (p, r, ω), the rotary curve and its vertex,
/// and the linearization (charpoly, Hurwitz, conditions) at each family; then R for u₁ = 0.
fn section3(eq: &omni::Equations) -> usize {
    let unknowns = "nu1 = p, nu2 = r, nu3 = Lambda*omega";
    let st = steady(eq, unknowns, "u3 = -rho*u1").expect("solves");
    let mut n = 0;
    for fam in &st.families {
        n += st.linearize(eq, fam).expect("steady").conditions.len();
    }
    let at_rest = steady(eq, unknowns, "u3 = -rho*u1, u1 = 0").expect("solves");
    let lin = at_rest.linearize(eq, &at_rest.families[1]).expect("steady");
    n + lin.hurwitz.len()
}

fn bench(c: &mut Criterion) {
    let friction = OmniVehicleFriction::equations();
    let controlled = OmniVehicleControlled::equations();
    assert_eq!(section2(friction), 3);
    let mut g = c.benchmark_group("analysis");
    g.bench_function("section2 (linearize, conditions, c → ∞)", |b| {
        b.iter(|| section2(black_box(friction)))
    });
    g.bench_function(
        "section3 (steady families, curves, linearizations, R)",
        |b| b.iter(|| section3(black_box(controlled))),
    );
    g.bench_function("section3 derive (time scale, combinations)", |b| {
        b.iter(|| derive(black_box(controlled.spec())).expect("derives"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
