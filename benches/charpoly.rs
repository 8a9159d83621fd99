//! Benchmarks of characteristic polynomials det(μA − B) with omni's exact algebra (issue 3):
//! dense symbolic n×n matrices in two and three symbols for n = 3…8, and the paper's §2 matrices
//! (the omniwheel mass matrix and the linearization at the rectilinear motion), alone and inside
//! the whole `linearize` analysis.
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use omni::core::algebra::{parse_str, Matrix, RatFunc, Scope, Sign, SymbolKind, Symbols, Var};
use omni::core::analysis::linearize;
use omni::models::OmniVehicleFriction;
use omni::NonholonomicModel;

/// The steady motion of §2: rectilinear motion along the body axis.
const POINT: &str = "nu1 = 0, nu2 = v, nu3 = 0";

/// A small deterministic generator (Knuth's MMIX LCG), so every run benchmarks the same matrices.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }

    /// An integer in `lo..=hi`.
    fn int(&mut self, lo: i64, hi: i64) -> i64 {
        lo + (self.next() % (hi - lo + 1) as u64) as i64
    }

    /// A nonzero integer in `-k..=k`.
    fn nonzero(&mut self, k: i64) -> i64 {
        let v = self.int(1, k);
        if self.next() % 2 == 0 {
            v
        } else {
            -v
        }
    }
}

/// The text of one entry of B: k₁a + k₂b (+ k₃c) + k₀ with small integers, the linear part never
/// zero (so B is dense), and a product of two symbols in about one entry in three.
fn entry_text(rng: &mut Lcg, names: &[&str]) -> String {
    let mut s = names
        .iter()
        .map(|x| format!("{}*{x}", rng.nonzero(3)))
        .collect::<Vec<_>>()
        .join(" + ");
    s.push_str(&format!(" + {}", rng.int(-5, 5)));
    if rng.next() % 3 == 0 {
        let i = rng.int(0, names.len() as i64 - 1) as usize;
        let j = (i + 1) % names.len();
        s.push_str(&format!(" + {}*{}*{}", rng.nonzero(2), names[i], names[j]));
    }
    s
}

/// μI − B for a dense n×n matrix B whose entries are small polynomials in `names`, and μ.
fn dense_pencil(n: usize, names: &[&str], seed: u64) -> (Matrix, Matrix, Var) {
    let mut symbols = Symbols::new();
    for x in names {
        symbols.add(x, SymbolKind::Other, Sign::Real);
    }
    let mu_index = symbols.add("mu", SymbolKind::Other, Sign::Real);
    let mu = symbols.var(mu_index);
    let mu_r = RatFunc::var(mu);
    let scope = Scope::everything(&symbols);
    let mut rng = Lcg(seed);
    let b = Matrix::from_fn(n, n, |_, _| {
        parse_str(&entry_text(&mut rng, names), &scope).expect("entry parses")
    });
    let pencil = Matrix::from_fn(n, n, |i, j| {
        let diag = if i == j {
            mu_r.clone()
        } else {
            RatFunc::zero()
        };
        &diag - &b[(i, j)]
    });
    (pencil, b, mu)
}

fn bench_dense(c: &mut Criterion, group: &str, names: &[&str], max_n: usize, max_bareiss: usize) {
    let mut g = c.benchmark_group(group);
    for n in 3..=max_n {
        let (pencil, b, mu) = dense_pencil(n, names, 0x5eed + n as u64);
        let start = std::time::Instant::now();
        let fast = b.charpoly(mu);
        let once_fast = start.elapsed();
        g.sample_size(if once_fast.as_millis() >= 20 { 10 } else { 100 });
        g.bench_with_input(BenchmarkId::new("berkowitz", n), &b, |bch, m| {
            bch.iter(|| black_box(m).charpoly(mu))
        });
        if n > max_bareiss {
            println!(
                "{group}/{n}: Berkowitz {} terms, one run {once_fast:.3?}",
                fast.numer().terms().len()
            );
            continue;
        }
        let start = std::time::Instant::now();
        let det = pencil.determinant();
        let once = start.elapsed();
        // det(μI − B) is monic of degree n in μ.
        let p = det.numer();
        assert!(
            det.denom().is_one(),
            "a polynomial matrix has a polynomial determinant"
        );
        assert_eq!(p.degree(mu), Some(n as i32));
        assert!(p.coefficient(mu, n as i32).is_one());
        assert_eq!(fast, det, "Berkowitz and Bareiss agree");
        println!(
            "{group}/{n}: det(μI − B) has {} terms ({} coefficients in μ), one run {:.3?}",
            p.terms().len(),
            p.coefficients_in(mu).len(),
            once
        );
        g.sample_size(if once.as_millis() >= 20 { 10 } else { 100 });
        g.bench_with_input(BenchmarkId::new("bareiss", n), &pencil, |bch, m| {
            bch.iter(|| black_box(m).determinant())
        });
    }
    g.finish();
}

fn bench(c: &mut Criterion) {
    bench_dense(c, "charpoly/dense2", &["a", "b"], 8, 8);
    // Bareiss at n = 8 takes about 2.5–2.8 s per determinant (1417 terms): capped at 7
    // (docs/benchmarks.md); Berkowitz runs to 8.
    bench_dense(c, "charpoly/dense3", &["a", "b", "c"], 8, 7);

    let eqs = OmniVehicleFriction::equations();
    let lin = linearize(eqs, POINT).expect("rectilinear motion is steady");
    let mu_r = RatFunc::var(lin.mu);
    let a = eqs.mass_matrix();
    let pencil = Matrix::from_fn(a.nrows(), a.ncols(), |i, j| {
        &(&mu_r * &a[(i, j)]) - &lin.jacobian[(i, j)]
    });
    let det = pencil.determinant();
    assert_eq!(det.numer(), &lin.charpoly);
    println!(
        "charpoly/paper: det(μA − B) is {}×{}, {} terms in its numerator",
        a.nrows(),
        a.ncols(),
        det.numer().terms().len()
    );
    let mut g = c.benchmark_group("charpoly/paper");
    g.bench_function("det(μA − B)", |bch| {
        bch.iter(|| black_box(&pencil).determinant())
    });
    // The alternative for A ≠ I: det A · χ(A⁻¹B) by Berkowitz.
    let via_inverse = &a.determinant()
        * &a.inverse()
            .expect("A > 0")
            .mul(&lin.jacobian)
            .charpoly(lin.mu);
    assert_eq!(via_inverse, det);
    g.bench_function("det A · χ(A⁻¹B) by Berkowitz", |bch| {
        bch.iter(|| {
            let a = black_box(a);
            &a.determinant()
                * &a.inverse()
                    .expect("A > 0")
                    .mul(&lin.jacobian)
                    .charpoly(lin.mu)
        })
    });
    g.bench_function("linearize (the whole §2 analysis)", |bch| {
        bch.iter(|| linearize(black_box(eqs), black_box(POINT)).expect("steady"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
