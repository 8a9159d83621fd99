//! Shared helpers: snapshot settings bound to the top-level `snapshots/`, and parsing of
//! formulas transcribed from the paper.

use omni::core::algebra::{parse_str, Format, Matrix, Printer, RatFunc, Scope, Symbols};
use omni::report::document::{Document, Label, Layout, Section, Shown};
use omni::Equations;
use omni_core::mechanics::lagrange;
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

/// The section `key` of a model's derivation report, as the report's text renderer shows it.
pub fn part(eq: &Equations, key: &str) -> String {
    let doc = omni::report::derivation::document(eq);
    let s = doc
        .section(key)
        .unwrap_or_else(|| panic!("no section `{key}` in the report"));
    omni::report::text::section(&doc, s)
}

/// Named formulas computed by a test (`label = value` lines), through the report's renderer.
pub fn formulas(symbols: &Symbols, items: Vec<(&str, Shown)>) -> String {
    let mut s = Section::new("formulas", None, Layout::List);
    for (k, (label, value)) in items.into_iter().enumerate() {
        s.formula(k.to_string(), Label::new(label, label), value);
    }
    let doc = Document {
        symbols: symbols.clone(),
        title: Label::plain(""),
        sections: vec![s],
    };
    omni::report::text::section(&doc, &doc.sections[0])
}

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

/// Asserts that the second derivation (Lagrange with multipliers, sharing no force, time-scale or
/// normalization code with Tatarinov's path) gives the same A and F exactly.
pub fn oracle_agrees(eq: &Equations) {
    let spec = eq.spec();
    let (a, f) = lagrange::mass_matrix_and_rhs(spec);
    assert_eq!(&a, eq.mass_matrix(), "{}: mass matrices differ", spec.name);
    assert_eq!(f, eq.rhs(), "{}: right-hand sides differ", spec.name);
}

/// [`oracle_agrees`], and, when ν̇ was formed, that it solves the oracle's A ν̇ = F exactly and
/// that every first integral's derivative along those equations, Σ ∂I/∂q_i (Vν)_i +
/// Σ ∂I/∂ν_α ν̇_α with that ν̇, vanishes: the integrals are checked on the oracle's equations,
/// not by the witness of their proof.
pub fn oracle_agrees_with_integrals(eq: &Equations) {
    oracle_agrees(eq);
    let spec = eq.spec();
    let (a, f) = (eq.mass_matrix(), eq.rhs());
    let Some(nudot) = eq.acceleration() else {
        return;
    };
    for (i, fi) in f.iter().enumerate() {
        let mut row = RatFunc::zero();
        for (j, x) in nudot.iter().enumerate() {
            row = &row + &(&a[(i, j)] * x);
        }
        assert_eq!(&row, fi, "{}: row {} of A ν̇ = F", spec.name, i + 1);
    }
    for integral in eq.first_integrals() {
        let e = &integral.expr;
        let mut d = RatFunc::zero();
        for i in 0..spec.n() {
            let dq = e.diff_symbol(spec.coordinates[i]);
            if !dq.is_zero() {
                d = &d + &(&dq * &spec.velocity_in_nu(i));
            }
        }
        for (k, x) in nudot.iter().enumerate() {
            d = &d + &(&e.diff_var(spec.nu(k)) * x);
        }
        assert!(
            d.is_zero(),
            "{}: an integral's derivative along the oracle's equations is not 0",
            spec.name
        );
    }
}

/// Asserts that two models have the same mass matrix, entry by entry in the ASCII form (their
/// symbol tables may differ).
pub fn same_mass_matrix(a: &Equations, b: &Equations) {
    let (p, q) = (
        Printer::new(&a.spec().symbols),
        Printer::new(&b.spec().symbols),
    );
    let m = a.spec().m();
    assert_eq!(m, b.spec().m(), "sizes differ");
    for i in 0..m {
        for j in 0..m {
            assert_eq!(
                p.print(&a.mass_matrix()[(i, j)], Format::Ascii),
                q.print(&b.mass_matrix()[(i, j)], Format::Ascii),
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

/// [`run`] with proptest's fixed seed, for a property test with a known open failure at some
/// seeds (kept as an ignored test of its own): the cases are the same on every run.
pub fn run_deterministic<S: Strategy>(
    cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> TestCaseResult,
) where
    S::Value: std::fmt::Debug,
{
    let config = Config {
        failure_persistence: None,
        ..Config::with_cases(cases)
    };
    let mut runner = TestRunner::new_with_rng(
        config,
        proptest::test_runner::TestRng::deterministic_rng(
            proptest::test_runner::RngAlgorithm::ChaCha,
        ),
    );
    if let Err(e) = runner.run(&strategy, test) {
        panic!("{e}");
    }
}

/// Runs the `omni` binary in the project directory: (exit code, stdout, stderr).
pub fn omni(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_omni"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the omni binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).expect("UTF-8 output"),
        String::from_utf8(out.stderr).expect("UTF-8 output"),
    )
}

/// The paper's claims file (`claims/omniwheel-paper.claims`), parsed once.
fn paper_claims() -> &'static omni::verify::claims::ClaimFile {
    static FILE: std::sync::OnceLock<omni::verify::claims::ClaimFile> = std::sync::OnceLock::new();
    FILE.get_or_init(|| {
        omni::verify::claims::parse(omni::verify::PAPER_CLAIMS_NAME, omni::verify::PAPER_CLAIMS)
            .unwrap_or_else(|e| panic!("{e}"))
    })
}

/// The claim `id` of the paper decided by the verifier's library on the built-in models (the
/// same code as `omni verify`), asserted to have the verdict `expected`.
pub fn claim(id: &str, expected: omni::verify::Verdict) -> omni::verify::Check {
    let file = paper_claims();
    let c = file
        .claims
        .iter()
        .find(|c| c.id == id)
        .unwrap_or_else(|| panic!("no claim {id} in the paper's claims"));
    let k = omni::verify::check(file, c, &omni::verify::builtin_model);
    assert_eq!(k.verdict, expected, "{id}: {}", k.evidence);
    k
}

/// [`claim`] for a claim that differs, asserting that the edit search found a correction whose
/// description contains `edit`.
pub fn claim_differs(id: &str, edit: &str) -> omni::verify::Check {
    let k = claim(id, omni::verify::Verdict::Differs);
    let c = k
        .correction
        .as_ref()
        .unwrap_or_else(|| panic!("{id}: no correction found"));
    assert!(c.edit.contains(edit), "{id}: {}", c.edit);
    k
}

/// The paper's three built-ins from their parameter values in declaration order.
pub fn omniwheel(p: &[f64]) -> omni::models::OmniVehicle {
    omni::NonholonomicModel::from_parameter_values(p)
}

/// See [`omniwheel`].
pub fn friction(p: &[f64]) -> omni::models::OmniVehicleFriction {
    omni::NonholonomicModel::from_parameter_values(p)
}

/// See [`omniwheel`].
pub fn controlled(p: &[f64]) -> omni::models::OmniVehicleControlled {
    omni::NonholonomicModel::from_parameter_values(p)
}
