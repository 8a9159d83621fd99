//! Benchmarks of §1: the whole exact derivation, the generated `acceleration` against
//! hand-written Rust implementations of the same equations, and the flat `state_derivative`.
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use omni::models::OmniVehicle;
use omni::nalgebra::{Matrix3, SVector, Vector3};
use omni::NonholonomicModel;

/// The closed form an engineer would write from the paper's A and eq. (3).
fn hand_closed_form(v: &OmniVehicle, nu: &Vector3<f64>) -> Vector3<f64> {
    let l2 = v.lambda * v.lambda;
    let a1 = 1.0 + l2;
    let a2 = 1.0 + 2.0 * l2;
    let a3 = 1.0 + (2.0 * v.sigma * v.sigma + v.rho * v.rho) * l2;
    let ka3 = v.rho * l2;
    let det13 = a1 * a3 - ka3 * ka3;
    let f1 = nu[1] * nu[2] / v.big_lambda;
    let f2 = -nu[0] * nu[2] / v.big_lambda;
    Vector3::new(a3 * f1 / det13, f2 / a2, ka3 * f1 / det13)
}

/// The same equations solved numerically: A built and factorized on each call.
fn hand_lu(v: &OmniVehicle, nu: &Vector3<f64>) -> Vector3<f64> {
    let l2 = v.lambda * v.lambda;
    let a = Matrix3::new(
        1.0 + l2,
        0.0,
        -v.rho * l2,
        0.0,
        1.0 + 2.0 * l2,
        0.0,
        -v.rho * l2,
        0.0,
        1.0 + (2.0 * v.sigma * v.sigma + v.rho * v.rho) * l2,
    );
    let f = Vector3::new(nu[1] * nu[2], -nu[0] * nu[2], 0.0) / v.big_lambda;
    a.lu().solve(&f).unwrap_or_else(Vector3::zeros)
}

fn bench(c: &mut Criterion) {
    let source = OmniVehicle::SOURCE;
    let input: syn::DeriveInput = syn::parse_str(source).expect("model source parses");
    let parsed = omni::core::syntax::parse_model(&input).expect("model is valid");
    c.bench_function(
        "section1/derive (spec → equations, integrals, constraints)",
        |b| b.iter(|| omni::core::mechanics::derive(black_box(&parsed.spec)).expect("derives")),
    );
    c.bench_function("section1/parse+derive (source text → equations)", |b| {
        b.iter(|| omni::core::syntax::equations_from_source(black_box(source)).expect("derives"))
    });
    // What `equations()` runs once: the embedded spec read back, then the derivation.
    let embedded = omni_core::embedded::write(&parsed.spec);
    c.bench_function("section1/read+derive (embedded spec → equations)", |b| {
        b.iter(|| {
            let spec = omni_core::embedded::read(black_box(&embedded)).expect("reads");
            omni::core::mechanics::derive(&spec).expect("derives")
        })
    });
    c.bench_function("section1/lagrange oracle (spec → A, F)", |b| {
        b.iter(|| omni_core::mechanics::lagrange::mass_matrix_and_rhs(black_box(&parsed.spec)))
    });

    let v = OmniVehicle {
        lambda: 0.1,
        big_lambda: 1.2,
        rho: 0.5,
        sigma: 0.8,
        mass: 1.0,
        radius: 0.3,
    };
    let q = SVector::<f64, 6>::from([0.1, 0.2, 0.3, 0.0, 0.0, 0.0]);
    let nu = Vector3::new(0.3, -0.7, 1.1);
    let mut g = c.benchmark_group("acceleration");
    g.bench_function("generated", |b| {
        b.iter(|| black_box(&v).acceleration(black_box(&q), black_box(&nu)))
    });
    g.bench_function("hand closed form", |b| {
        b.iter(|| hand_closed_form(black_box(&v), black_box(&nu)))
    });
    g.bench_function("hand nalgebra LU", |b| {
        b.iter(|| hand_lu(black_box(&v), black_box(&nu)))
    });
    g.finish();

    // The whole vector field (q̇, ν̇): one body on the flat state, the checked one, and the two
    // separate functions it replaces.
    let y: Vec<f64> = q.iter().chain(nu.iter()).copied().collect();
    let mut out = vec![0.0; OmniVehicle::STATE_DIMENSION];
    let mut g = c.benchmark_group("state_derivative");
    g.bench_function("flat", |b| {
        b.iter(|| black_box(&v).state_derivative(black_box(&y), black_box(&mut out)))
    });
    g.bench_function("flat checked", |b| {
        b.iter(|| black_box(&v).try_state_derivative(black_box(&y), black_box(&mut out)))
    });
    g.bench_function("try_acceleration", |b| {
        b.iter(|| black_box(&v).try_acceleration(black_box(&q), black_box(&nu)))
    });
    g.bench_function("kinematics + acceleration", |b| {
        b.iter(|| {
            let (v, q, nu) = (black_box(&v), black_box(&q), black_box(&nu));
            (v.kinematics(q, nu), v.acceleration(q, nu))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
