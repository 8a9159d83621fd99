//! The sleigh towing n trailers as n grows (issue 10, item 6): for the off-axle train
//! (`trains::sleigh_train`, pins at b > 0 behind the knife edges) and the on-axle train
//! (`trains::sleigh_train_on_axle`, b = 0), per n: the terms of the kinetic energy as the
//! description gives it, of the map V, of A and of F (numerators, all entries), whether ν̇ was
//! formed, and the median times of building the spec, deriving and linearizing at the straight
//! motion (ψᵢ = 0, v = V, ω = 0), and of the characteristic polynomial det(μ·diag(1, A) − B).
//! Prints a Markdown table (docs/benchmarks.md). Not part of the test command; run it in release:
//!
//! ```text
//! cargo run --release --example train_scaling [OFF_AXLE_MAX [ON_AXLE_MAX [RUNS]]]
//! ```
//!
//! Defaults: n ≤ 4 off the axle, n ≤ 8 on it, median of 3.

use omni::core::algebra::{Matrix, RatFunc};
use omni::core::analysis::{linearize, shape::at_shape};
use omni::core::mechanics::{derive, SpecBuilder};
use omni::models::trains::{sleigh_train, sleigh_train_on_axle};
use std::time::{Duration, Instant};

/// The median of `runs` timings of `f`, and its last result.
fn median<T>(runs: usize, mut f: impl FnMut() -> T) -> (Duration, T) {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..runs.max(1) {
        let t = Instant::now();
        let r = f();
        times.push(t.elapsed());
        last = Some(r);
    }
    times.sort();
    (times[times.len() / 2], last.expect("at least one run"))
}

/// A time in the table's units.
fn show(t: Duration) -> String {
    let ms = t.as_secs_f64() * 1e3;
    if ms >= 100.0 {
        format!("{:.2} s", ms / 1e3)
    } else if ms >= 1.0 {
        format!("{ms:.1} ms")
    } else {
        format!("{:.0} µs", ms * 1e3)
    }
}

/// The straight motion of a train with n trailers.
fn straight(n: usize) -> String {
    (1..=n).fold("v = V, omega = 0".to_string(), |s, i| {
        format!("{s}, psi{i} = 0")
    })
}

/// One row of the table.
fn row(hitch: &str, n: usize, builder: &dyn Fn(usize) -> SpecBuilder, runs: usize) -> String {
    let (build, spec) = median(runs, || builder(n).build().expect("a valid train"));
    let (time, eq) = median(runs, || derive(&spec).expect("the train derives"));
    let terms = |v: &[RatFunc]| -> usize { v.iter().map(|e| e.numer().len()).sum() };
    let map: Vec<RatFunc> = (0..spec.n())
        .flat_map(|i| (0..spec.m()).map(move |a| (i, a)))
        .map(|(i, a)| spec.map[(i, a)].clone())
        .collect();
    let mass: Vec<RatFunc> = eq.mass_matrix().to_rows().into_iter().flatten().collect();
    let at = straight(n);
    let (lin_time, lin) = median(runs, || linearize(&eq, &at).expect("a steady motion"));
    let k = lin.shape.len();
    let size = k + spec.m();
    let a = |i: usize, j: usize| at_shape(&eq.mass_matrix()[(i, j)], &lin.shape);
    let pencil = Matrix::from_fn(size, size, |i, j| match (i < k, j < k) {
        (true, true) if i == j => RatFunc::one(),
        (false, false) => a(i - k, j - k),
        _ => RatFunc::zero(),
    });
    let (charpoly, _) = median(runs, || {
        Matrix::pencil_determinant(&pencil, &lin.jacobian, lin.mu)
    });
    let formed = match eq.acceleration_omitted() {
        None => "yes".to_string(),
        Some(omni::core::mechanics::AccelerationOmitted::Cramer { .. }) => {
            "no (Cramer's bound)".to_string()
        }
        Some(_) => "no (canonical form's bound)".to_string(),
    };
    format!(
        "| {hitch} | {n} | {} | {} | {} | {} | {formed} | {} | {} | {} | {} |",
        spec.kinetic_energy.numer().len(),
        terms(&map),
        terms(&mass),
        terms(eq.rhs()),
        show(build),
        show(time),
        show(lin_time),
        show(charpoly),
    )
}

fn main() {
    let arg = |k: usize, default: usize| {
        std::env::args()
            .nth(k)
            .and_then(|s| s.parse().ok())
            .unwrap_or(default)
    };
    let (off, on, runs) = (arg(1, 4), arg(2, 8), arg(3, 3));
    println!(
        "| hitch | n | T (terms) | V (terms) | A (terms) | F (terms) | ν̇ formed | build | derive | linearize | charpoly |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for n in 1..=off {
        println!("{}", row("off-axle", n, &sleigh_train, runs));
    }
    for n in 1..=on {
        println!("{}", row("on-axle", n, &sleigh_train_on_axle, runs));
    }
}
