//! Benchmarks of trajectories: eq. (3) over [0, 1000] at rtol 1e-10, atol 1e-12, through the
//! generated code of `OmniVehicle` (y = (q, ν), 9 components) and through the closed form on
//! ν alone (3 components, the problem SciPy's peer script solves).
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use omni::core::numeric::ode::{FnSystem, Method, OdeSystem, Options, Output, Problem};
use omni::models::OmniVehicle;
use omni::NonholonomicModel;

const NU0: [f64; 3] = [0.3, -0.4, 0.5];

fn model() -> OmniVehicle {
    OmniVehicle {
        lambda: 0.1,
        big_lambda: 1.2,
        rho: 0.5,
        sigma: 0.8,
        mass: 1.0,
        radius: 1.0,
    }
}

struct Generated(OmniVehicle);

impl OdeSystem for Generated {
    fn dim(&self) -> usize {
        9
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) {
        let q = OmniVehicle::config(&y[..6]);
        let nu = OmniVehicle::velocity(&y[6..]);
        let qd = self.0.kinematics(&q, &nu);
        let nd = self.0.acceleration(&q, &nu);
        dy[..6].copy_from_slice(qd.as_slice());
        dy[6..].copy_from_slice(nd.as_slice());
    }
}

/// Eq. (3) on ν: A ν̇ = Λ⁻¹(ν₂ν₃, −ν₁ν₃, 0), A⁻¹ written out.
fn closed_form() -> impl OdeSystem {
    let (l2, bl, rho, sigma): (f64, f64, f64, f64) = (0.01, 1.2, 0.5, 0.8);
    let (a1, a2, a3, k) = (
        1.0 + l2,
        1.0 + 2.0 * l2,
        1.0 + (2.0 * sigma * sigma + rho * rho) * l2,
        rho * l2,
    );
    let det = a1 * a3 - k * k;
    // The parameter-only coefficients hoisted, as the generated code does.
    let (c1, c2, c3) = (a3 / (det * bl), -1.0 / (bl * a2), k / (det * bl));
    FnSystem::new(3, move |_t, y: &[f64], dy: &mut [f64]| {
        let v23 = y[1] * y[2];
        dy[0] = c1 * v23;
        dy[1] = c2 * y[0] * y[2];
        dy[2] = c3 * v23;
    })
}

fn options(method: Method) -> Options {
    Options {
        method,
        output: Output::Final,
        ..Options::default()
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("eq3");
    let mut y0 = vec![0.0; 6];
    y0.extend_from_slice(&NU0);
    for (name, method) in [("verner98", Method::Verner98), ("dop853", Method::Dop853)] {
        g.bench_function(format!("generated (q, ν) {name}"), |b| {
            b.iter(|| {
                Problem::new(Generated(model()), 0.0, 1000.0, black_box(&y0))
                    .options(options(method))
                    .solve()
                    .expect("integrates")
            })
        });
        g.bench_function(format!("closed form ν {name}"), |b| {
            b.iter(|| {
                Problem::new(closed_form(), 0.0, 1000.0, black_box(&NU0))
                    .options(options(method))
                    .solve()
                    .expect("integrates")
            })
        });
    }
    g.bench_function("generated (q, ν) verner98, every step kept", |b| {
        b.iter(|| {
            Problem::new(Generated(model()), 0.0, 1000.0, black_box(&y0))
                .solve()
                .expect("integrates")
        })
    });
    // What `omni simulate` runs after parsing its arguments: the checks, the tape for the
    // integrals, the integration on the generated code with the integrals monitored on the tape
    // at every step (and projected onto their level set with `--project`).
    for (name, project) in [("simulate", false), ("simulate --project", true)] {
        let request = omni::simulate::SimulateRequest {
            params: "lambda=0.1, Lambda=1.2, rho=0.5, sigma=0.8".into(),
            init: "nu1=0.3, nu2=-0.4, nu3=0.5".into(),
            t_end: 1000.0,
            rtol: 1e-10,
            atol: 1e-12,
            method: omni::simulate::MethodName::Verner,
            project,
            max_steps: 1_000_000,
            keep_steps: false,
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                omni::simulate::simulate(
                    OmniVehicle::equations(),
                    Some("omniwheel"),
                    black_box(&request),
                )
                .expect("integrates")
            })
        });
    }
    g.finish();
    // The statistics that go with the timings (the same every run).
    for method in [Method::Verner98, Method::Dop853] {
        let s = Problem::new(closed_form(), 0.0, 1000.0, &NU0)
            .options(options(method))
            .solve()
            .expect("integrates");
        eprintln!(
            "{method:?} closed form: {} steps, {} rejected, {} rhs evaluations",
            s.steps, s.rejected_steps, s.rhs_evaluations
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
