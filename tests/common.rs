//! Shared helpers: snapshot settings bound to the top-level `snapshots/`, and parsing of
//! formulas transcribed from the paper.

use omni::core::algebra::{parse_str, Format, Matrix, Printer, RatFunc, Scope, Symbols};
use omni::Equations;
use proptest::strategy::Strategy;
use proptest::test_runner::{Config, TestCaseResult, TestRunner};

/// insta settings with the absolute snapshot path `snapshots/` (insta resolves relative paths
/// from the test file's folder) and names chosen by the test, not the module path.
pub fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    s.set_prepend_module_to_snapshot(false);
    s.set_omit_expression(true);
    s
}

/// Asserts a text snapshot stored as `snapshots/<name>.snap`.
macro_rules! snapshot {
    ($name:expr, $value:expr) => {
        $crate::common::settings().bind(|| insta::assert_snapshot!($name, $value))
    };
}
pub(crate) use snapshot;

/// A formula in the ASCII form over a model's symbols (printed formulas are transcribed as
/// printed, then parsed; the derivation is compared with the result).
pub fn formula(symbols: &Symbols, text: &str) -> RatFunc {
    parse_str(text, &Scope::everything(symbols))
        .unwrap_or_else(|e| panic!("transcription `{text}` does not parse: {e}"))
}

/// A matrix of formulas.
pub fn matrix(symbols: &Symbols, rows: &[&[&str]]) -> Matrix {
    Matrix::from_rows(
        rows.iter()
            .map(|r| r.iter().map(|t| formula(symbols, t)).collect())
            .collect(),
    )
}

/// Asserts that two models have the same mass matrix, entry by entry in the ASCII form (their
/// symbol tables may differ).
pub fn same_mass_matrix(a: &Equations, b: &Equations) {
    let (p, q) = (Printer::new(&a.spec.symbols), Printer::new(&b.spec.symbols));
    let m = a.spec.m();
    assert_eq!(m, b.spec.m(), "sizes differ");
    for i in 0..m {
        for j in 0..m {
            assert_eq!(
                p.print(&a.mass_matrix[(i, j)], Format::Ascii),
                q.print(&b.mass_matrix[(i, j)], Format::Ascii),
                "A[{i}][{j}]"
            );
        }
    }
}

/// Runs `test` on `cases` generated inputs (a failure is shrunk and reported with its minimal
/// input), for property tests that count what they saw across all cases: unlike `proptest!`,
/// the caller gets control back after the last case.
pub fn run<S: Strategy>(cases: u32, strategy: S, test: impl Fn(S::Value) -> TestCaseResult)
where
    S::Value: std::fmt::Debug,
{
    let mut runner = TestRunner::new(Config {
        failure_persistence: None,
        ..Config::with_cases(cases)
    });
    if let Err(e) = runner.run(&strategy, test) {
        panic!("{e}");
    }
}
