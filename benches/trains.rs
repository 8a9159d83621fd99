//! Benchmark of the sleigh towing n trailers (issue 10, item 6): the derivation from the built
//! spec, the linearization at the straight motion (ψᵢ = 0, v = V, ω = 0) in the state
//! (ψ, ν), and the characteristic polynomial det(μ·diag(1, A) − B) alone, for n = 1, 2: from
//! n = 3 the canonical form of ν̇ is out of reach and the derivation refuses (docs/benchmarks.md).
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use omni::core::algebra::{Matrix, RatFunc};
use omni::core::analysis::linearize;
use omni::core::mechanics::derive;
use omni::models::trains::sleigh_train;

/// The straight motion of a train with n trailers.
fn straight(n: usize) -> String {
    (1..=n).fold("v = V, omega = 0".to_string(), |s, i| {
        format!("{s}, psi{i} = 0")
    })
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("trains/sleigh with n trailers");
    g.sample_size(10);
    // n ≤ 2: see the module documentation.
    for n in 1..=2 {
        let spec = sleigh_train(n).build().expect("valid");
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
