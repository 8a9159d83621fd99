//! The Fig. 4 sweep (issue 9, target: a 1000 × 1000 grid ≤ 1 s): every point of the section
//! σ/ρ = 1/2, λ ∈ [0, 0.32], r ∈ [0, 12] classified into domain I or II by the sign of the
//! exact f(λ, ρ, σ), certified (float with a rounding bound, exact rational fallback), rows in
//! parallel with rayon. f is derived once before the measurement (`DomainConditions::get`),
//! and the derivation is measured beside it.
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use omni::numeric::sweep::{sweep, DomainConditions, Progress, Section};

fn bench(c: &mut Criterion) {
    let cond = DomainConditions::get().expect("f derives");
    let section = |n| Section {
        ratio: 0.5,
        lambda: (0.0, 0.32),
        r: (0.0, 12.0),
        n_lambda: n,
        n_r: n,
    };
    let big = section(1000);
    let g = sweep(cond, &big, Progress::Hidden).expect("sweeps");
    eprintln!(
        "1000 x 1000: {} points in domain II, {} exact fallbacks, {} threads",
        g.count_ii(),
        g.exact_fallbacks,
        rayon::current_num_threads()
    );
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.bench_function("fig4_1000x1000", |b| {
        b.iter(|| sweep(cond, black_box(&big), Progress::Hidden).expect("sweeps"))
    });
    group.bench_function("derive_f", |b| {
        b.iter(|| DomainConditions::derive().expect("derives"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
