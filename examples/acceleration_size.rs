//! The size of ν̇ per model (issue 10, item 5): for every built-in (`omni models`) and the
//! two-trailer train, the number of coordinates, the terms of det A, of the canonical ν̇'s common
//! denominator D (the lcm of its components' denominators) and of its components' numerators, whether D divides det A exactly, and the derivation's median time.
//! Prints a Markdown table (docs/vehicles.md). Not part of the test command; run it in release:
//!
//! ```text
//! cargo run --release --example acceleration_size [RUNS]
//! cargo run --release --example acceleration_size RUNS report
//! ```
//!
//! ν̇ = A⁻¹F = adj(A)F/det A, so D divides det A unless the canonical form, whose denominators
//! are free of sines and square roots, has to multiply det A by its conjugates: then det A's
//! normal-form reciprocal has the denominator it forces, and D divides that one instead (the
//! last column). Divisibility is exact, by [`divide`] in the ring of normal forms. The time is
//! the median of RUNS (default 5) derivations from the model's spec ([`derive`]; the parsing of
//! a built-in's description is not timed). With `report`, only the median time of the
//! two-trailer train's derivation report, its equations already derived.

use omni::core::algebra::{divide, lcm, Poly, RatFunc};
use omni::core::mechanics::{derive, Equations};
use std::time::{Duration, Instant};

/// How D relates to det A's numerator p: `D | p` with the quotient's terms, or `p | D` with
/// the cofactor's terms, or neither.
fn relation(p: &Poly, d: &Poly) -> String {
    if let Some(q) = divide(p, d) {
        return if q.len() == 1 {
            "yes (det A/D a monomial)".to_string()
        } else {
            format!("yes (det A/D: {} terms)", q.len())
        };
    }
    if let Some(q) = divide(d, p) {
        return format!("no: D = det A · ({} terms)", q.len());
    }
    "no".to_string()
}

/// Whether D divides the denominator of det A's reciprocal in the canonical form.
fn divides_forced(det: &RatFunc, d: &Poly) -> &'static str {
    match det.recip() {
        Some(r) if divide(r.denom(), d).is_some() => "yes",
        Some(_) => "no",
        None => "det A = 0",
    }
}

/// The median time of `runs` derivations of the model's spec.
fn median_derive(eq: &Equations, runs: usize) -> Duration {
    let mut times: Vec<Duration> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            let again = derive(eq.spec()).expect("the model derives");
            let elapsed = t.elapsed();
            assert_eq!(
                again.acceleration().expect("ν̇ is formed"),
                eq.acceleration().expect("ν̇ is formed"),
                "a deterministic derivation"
            );
            elapsed
        })
        .collect();
    times.sort();
    times[times.len() / 2]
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

/// One row of the table.
fn row(name: &str, eq: &Equations, runs: usize) -> String {
    let det = eq.mass_matrix().determinant();
    // The canonical ν̇: the common denominator of its components and their numerators.
    let d = &eq
        .acceleration()
        .expect("ν̇ is formed")
        .iter()
        .fold(Poly::one(), |d, a| lcm(&d, a.denom()));
    let numerators: usize = eq
        .acceleration()
        .expect("ν̇ is formed")
        .iter()
        .map(|a| a.numer().len())
        .sum();
    let det_terms = if det.denom().is_constant() {
        det.numer().len().to_string()
    } else {
        format!("{}/{}", det.numer().len(), det.denom().len())
    };
    format!(
        "| `{name}` | {} | {det_terms} | {} | {numerators} | {} | {} | {} |",
        eq.spec().n(),
        d.len(),
        relation(det.numer(), d),
        divides_forced(&det, d),
        show(median_derive(eq, runs)),
    )
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let runs = args
        .first()
        .map(|s| s.parse().expect("RUNS is a positive integer"))
        .unwrap_or(5);
    if args.get(1).map(String::as_str) == Some("report") {
        let two = omni::models::trains::two_trailers();
        println!(
            "the two-trailer train's derivation report: {} (median of {runs})",
            show(median_report(two, runs))
        );
        return;
    }
    println!(
        "| model | coordinates | det A (terms) | D (terms) | numerators of ν̇ (terms) | \
         D divides det A | D divides den(1/det A) | derive (median of {runs}) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for b in omni::models::builtin() {
        println!("{}", row(b.name, (b.equations)(), runs));
    }
    let two = omni::models::trains::two_trailers();
    println!("{}", row("trains::two_trailers()", two, runs));
}

/// The median time of `runs` derivation reports ([`omni::report::derivation::document`]) of
/// equations already derived: what the report adds to the derivation (the first integrals'
/// sections, the search for a measure in the shape coordinates, the printing).
fn median_report(eq: &Equations, runs: usize) -> Duration {
    let mut times: Vec<Duration> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            let doc = omni::report::derivation::document(eq);
            let text = omni::report::text::render(&doc);
            let elapsed = t.elapsed();
            assert!(!text.is_empty());
            elapsed
        })
        .collect();
    times.sort();
    times[times.len() / 2]
}
