//! The first Lyapunov coefficient at one Hopf point of the rotary motions of §3 (issue 9,
//! target ≤ 10 µs for the numeric part): the exact derivatives prepared once
//! (`TaylorData::new`), bound to the parameters once per parameter point (`bind`), then per
//! point the Taylor data at the state and Kuznetsov's formula (`at` + `first_lyapunov`). The
//! exact enclosure of l₁ and the whole family analysis are measured beside them.
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use omni::core::algebra::{RatFunc, Q};
use omni::core::analysis::lyapunov::exact_first_lyapunov;
use omni::core::analysis::steady::steady;
use omni::core::analysis::taylor::TaylorData;
use omni::models::OmniVehicleControlled;
use omni::numeric::family::PreparedFamily;
use omni::numeric::hopf::first_lyapunov;
use omni::NonholonomicModel;

fn bench(c: &mut Criterion) {
    let eq = OmniVehicleControlled::equations();
    let st = steady(
        eq,
        "nu1 = p, nu2 = r, nu3 = Lambda*omega",
        "u3 = -rho*u1, u1 = 0",
    )
    .expect("solves");
    let taylor = TaylorData::new(eq).expect("closed");
    let k = st
        .families
        .iter()
        .position(|f| f.curve.is_some())
        .expect("rotary");
    let prep = PreparedFamily::new(eq, &taylor, &st, k).expect("curve");
    let values = [
        ("lambda", Q::from_i128(1, 10)),
        ("Lambda", Q::int(1)),
        ("rho", Q::int(2)),
        ("sigma", Q::from_i128(1, 5)),
    ];
    let an = prep.analyse(&values, false).expect("analysed");
    let h = &an.hopf[1];
    let point = h.hopf.as_ref().expect("a Hopf point");
    let nu = point.state.clone();
    let bound_values = h.values.clone();
    let lookup = |n: &str| bound_values.iter().find(|(k, _)| k == n).map(|(_, v)| *v);
    let bound = taylor.bind(&lookup).expect("bound");
    assert!(first_lyapunov(&bound.at(&nu), &nu).expect("Hopf").l1 > 0.0);

    let mut g = c.benchmark_group("hopf");
    g.bench_function("prepare: exact derivatives up to third order", |b| {
        b.iter(|| TaylorData::new(black_box(eq)).expect("closed"))
    });
    g.bench_function("bind the parameters (f64 polynomials of the state)", |b| {
        b.iter(|| taylor.bind(black_box(&lookup)).expect("bound"))
    });
    g.bench_function(
        "l1 at one Hopf point (Taylor data at the state + formula)",
        |b| {
            b.iter(|| {
                let t = bound.at(black_box(&nu));
                first_lyapunov(&t, &nu).expect("Hopf").l1
            })
        },
    );
    g.bench_function(
        "l1 formula alone (eigenvalues, eigenvectors, solves)",
        |b| {
            let t = bound.at(&nu);
            b.iter(|| first_lyapunov(black_box(&t), &nu).expect("Hopf").l1)
        },
    );
    // The exact enclosure at the same point.
    let curve = st.families[k].curve.as_ref().expect("curve");
    let fixed = |v: omni::core::algebra::Var| -> Option<RatFunc> {
        if v == curve.parameter {
            return None;
        }
        let name = st.symbols.get_var(v).name.as_str();
        if let Some((_, x)) = values.iter().find(|(n, _)| *n == name) {
            return Some(RatFunc::from(x.clone()));
        }
        st.given
            .iter()
            .chain(std::iter::once(&(curve.input, curve.input_value.clone())))
            .find(|(g, _)| g.same_symbol(v))
            .map(|(_, e)| e.clone())
    };
    let state: Vec<RatFunc> = curve
        .point
        .iter()
        .map(|e| {
            let mut e = e.clone();
            for _ in 0..3 {
                e = e.subs(&fixed).expect("no division by zero");
            }
            e
        })
        .collect();
    g.sample_size(20);
    g.bench_function("exact enclosure of l1 (Q[omega, omega0, i])", |b| {
        b.iter(|| {
            exact_first_lyapunov(
                &taylor,
                &st.symbols,
                curve.parameter,
                &state,
                &fixed,
                &h.critical.value,
            )
            .expect("decided")
        })
    });
    g.bench_function(
        "family at one parameter point (exact critical points, 2 Hopf l1)",
        |b| b.iter(|| prep.analyse(black_box(&values), false).expect("analysed")),
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
