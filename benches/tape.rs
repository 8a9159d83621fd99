//! The numeric tape against the derive's generated code on the three built-in models: the
//! state derivative ẏ = (V(q)ν, A⁻¹F), the acceleration ν̇, and the tape's Jacobian (the
//! generated code has none).
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use omni::core::numeric::{Quantity, Tape};
use omni::models::{OmniVehicle, OmniVehicleControlled, OmniVehicleFriction};
use omni::NonholonomicModel;

const Y: [f64; 9] = [0.1, 0.2, 0.3, 0.05, -0.4, 0.7, 0.3, -0.7, 1.1];

fn model<M: NonholonomicModel>(c: &mut Criterion, name: &str, v: &M) {
    let tape = Tape::new(M::equations()).expect("the equations tape");
    let bound = tape
        .bind(v.parameter_values().as_ref())
        .expect("valid parameters");
    let (n, m) = (M::COORDINATES, M::PSEUDOVELOCITIES);
    let q = M::config(&Y[..n]);
    let nu = M::velocity(&Y[n..n + m]);
    let mut g = c.benchmark_group(name);
    g.bench_function("derivative/generated", |b| {
        let mut dy = [0.0; 9];
        b.iter(|| {
            let (q, nu) = (black_box(&q), black_box(&nu));
            let kin = v.kinematics(q, nu);
            let acc = v.acceleration(q, nu);
            for i in 0..n {
                dy[i] = kin[i];
            }
            for a in 0..m {
                dy[n + a] = acc[a];
            }
            black_box(&dy);
        })
    });
    g.bench_function("derivative/tape", |b| {
        let mut dy = [0.0; 9];
        b.iter(|| {
            bound.derivative_unchecked(black_box(&Y), &mut dy);
            black_box(&dy);
        })
    });
    g.bench_function("derivative/tape checked", |b| {
        let mut dy = [0.0; 9];
        b.iter(|| {
            bound.derivative(black_box(&Y), &mut dy).expect("finite");
            black_box(&dy);
        })
    });
    g.bench_function("acceleration/generated", |b| {
        b.iter(|| black_box(v.acceleration(black_box(&q), black_box(&nu))))
    });
    g.bench_function("acceleration/tape", |b| {
        let mut acc = [0.0; 3];
        b.iter(|| {
            bound.eval_unchecked(Quantity::Acceleration, black_box(&Y), &mut acc);
            black_box(&acc);
        })
    });
    g.bench_function("jacobian/tape", |b| {
        let mut jac = [0.0; 81];
        b.iter(|| {
            bound.jacobian_unchecked(black_box(&Y), &mut jac);
            black_box(&jac);
        })
    });
    g.finish();
}

fn bench(c: &mut Criterion) {
    let free = OmniVehicle {
        lambda: 0.1,
        big_lambda: 1.2,
        rho: 0.5,
        sigma: 0.8,
        mass: 1.0,
        radius: 0.3,
    };
    let friction = OmniVehicleFriction {
        lambda: 0.1,
        big_lambda: 1.2,
        rho: 0.5,
        sigma: 0.8,
        delta: 0.4,
        c: 0.7,
        mass: 1.0,
        radius: 0.3,
    };
    let controlled = OmniVehicleControlled {
        lambda: 0.25,
        big_lambda: 1.1,
        rho: 0.5,
        sigma: 0.75,
        b: 0.9,
        c: 0.6,
        mass: 1.0,
        radius: 0.3,
        u1: 0.2,
        u2: -0.1,
        u3: 0.3,
    };
    model(c, "tape/omniwheel", &free);
    model(c, "tape/omniwheel-friction", &friction);
    model(c, "tape/omniwheel-controlled", &controlled);
}

criterion_group!(benches, bench);
criterion_main!(benches);
