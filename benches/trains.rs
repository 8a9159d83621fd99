//! Benchmark of the sleigh towing n trailers (issue 10, item 6): the derivation from the built
//! spec, the linearization at the straight motion (ψᵢ = 0, v = V, ω = 0) in the state
//! (ψ, ν), and the characteristic polynomial det(μ·diag(1, A) − B) alone, for the off-axle
//! train with n ≤ 4 (from n = 3 its ν̇ is not formed, and the derivation is A, F and the
//! integrals) and the on-axle train with n ≤ 8 (docs/benchmarks.md).
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use omni::core::algebra::{Matrix, RatFunc};
use omni::core::analysis::linearize;
use omni::core::mechanics::derive;
use omni::core::mechanics::SpecBuilder;
use omni::models::trains::{sleigh_train, sleigh_train_on_axle};

/// The straight motion of a train with n trailers.
fn straight(n: usize) -> String {
    (1..=n).fold("v = V, omega = 0".to_string(), |s, i| {
        format!("{s}, psi{i} = 0")
    })
}

fn bench(c: &mut Criterion) {
    type Train = fn(usize) -> SpecBuilder;
    let trains: [(&str, Train, usize); 2] = [
        ("trains/sleigh with n trailers", sleigh_train, 4),
        ("trains/on the axle", sleigh_train_on_axle, 8),
    ];
    for (group, train, max) in trains {
        bench_train(c, group, train, max);
    }
}

fn bench_train(c: &mut Criterion, group: &str, train: fn(usize) -> SpecBuilder, max: usize) {
    let mut g = c.benchmark_group(group);
    g.sample_size(10);
    for n in 1..=max {
        let spec = train(n).build().expect("valid");
        g.bench_with_input(BenchmarkId::new("derive", n), &spec, |b, s| {
            b.iter(|| derive(black_box(s)).expect("derives"))
        });
        let eq = derive(&spec).expect("derives");
        let at = straight(n);
        g.bench_with_input(BenchmarkId::new("linearize", n), &eq, |b, e| {
            b.iter(|| linearize(black_box(e), &at).expect("steady"))
        });
        let lin = linearize(&eq, &at).expect("steady");
        // diag(1, A) at the point: A at ψ = 0.
        let k = lin.shape.len();
        let size = k + eq.spec().m();
        let a = |i: usize, j: usize| {
            omni::core::analysis::shape::at_shape(&eq.mass_matrix()[(i, j)], &lin.shape)
        };
        let mass = Matrix::from_fn(size, size, |i, j| match (i < k, j < k) {
            (true, true) if i == j => RatFunc::one(),
            (false, false) => a(i - k, j - k),
            _ => RatFunc::zero(),
        });
        g.bench_with_input(BenchmarkId::new("charpoly", n), &mass, |b, m| {
            b.iter(|| Matrix::pencil_determinant(black_box(m), &lin.jacobian, lin.mu))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
