//! Benchmark of the constraint structure by number of coordinates (issue 8): the sleigh pulling
//! n − 3 trailers, from the parsed spec to the forms, integrable combinations and closure rank.
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use omni_core::mechanics::constraints::analyze;

#[path = "../tests/fixtures/trailers.rs"]
mod trailers;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("constraints/sleigh with trailers");
    g.sample_size(20);
    for n in (6..=20).step_by(2) {
        let input: syn::DeriveInput = syn::parse_str(&trailers::source(n - 3)).expect("parses");
        let spec = omni::core::syntax::parse_model(&input).expect("valid").spec;
        assert_eq!(analyze(&spec).closure_rank, n);
        g.bench_with_input(BenchmarkId::new("coordinates", n), &spec, |b, s| {
            b.iter(|| analyze(black_box(s)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
