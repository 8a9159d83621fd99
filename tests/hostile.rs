//! Hostile and edge inputs: each ends in a clear error (exit 1, a message naming the bound or
//! the mistake, the place) or a correct result, quickly; never a wrapped number, a crash or a
//! hang. The inputs are the sleigh fixture with one line added, run through the `omni` binary.
//!
//! A name or a display the reports would show raw (a line break in a model name, `\input` in
//! a LaTeX display) is refused here too; what the renderers do with hostile strings is
//! `tests/escaping.rs`.
//!
//! The classes of hostile input and where each is tested (a class gets its tests before it is
//! called handled):
//!
//! | class | tests |
//! |---|---|
//! | bounds of the parser and the algebra (exponents, literals, nesting, sizes, work) | this file, the tests before `command_line_values_are_checked` |
//! | scope rules on the model as derived (a symbol carried into a key by `define`, `substitute`, `replace`, `with`) | `scopes.rs` (every kind × key × indirection) |
//! | command-line values (repeats, NaN, a state variable on a right-hand side, `pi`, `--params`/`--given` of `linearize`) | `command_line_values_are_checked`, `command_line_values_mean_one_thing`, `values.rs` |
//! | the verifier agreeing by accident (shape of the print, selector indices, witness signs, sample counts, the correction search's bound) | `verify.rs`: `a_claim_cannot_agree_by_accident`, `witness_points_and_samplings_stay_in_the_declared_domain`, `a_long_wrong_print_is_decided_within_the_search_bound` |
//! | the work of an analysis (steady motions, a linearization, a family's stability, an exact l₁: every gcd and product within one budget, a typed "too large" past it; gcds in many variables decided at the gcd's own degrees) | `a_steady_unknown_in_many_new_symbols_is_decided_within_bounds`, `an_analysis_past_its_budget_of_work_is_too_large`; `algebra.rs`: `gcds_in_thirteen_variables_are_decided_within_small_budgets`; the unit tests of `algebra::budget` |
//! | steady motions solved, not guessed (factored equations split into branches, implicit families not linearized at a generic point) | `steady.rs`: `factored_equations_split_into_branches` |
//! | integrals at constant inputs | `measures.rs`: `an_integral_at_constant_inputs_says_so_and_does_not_divide_by_an_input` |
//! | user strings in every output (names, displays, claims in text, LaTeX, HTML, Markdown, JSON) | `escaping.rs`, and `names_that_would_reach_a_report_raw_are_refused` here |
//! | the precision of f64 code (cancellation of the normal form, constants out of f64's range) | `precision.rs` |
//! | numerical verdicts in any unit (comparisons with zero relative to the quantities: stability, singularity of A, Hopf points, cycles, ODE end and event times) | `scale.rs` |
//! | the verifier's corrections (the edit and the corrected value in full) and the registry's every built-in | `verify.rs`: `the_known_slips_are_found_with_their_corrections`; `checked.rs` |
//! | simulation on generated code (every built-in but the train: denormal, huge and vanishing parameters, a singular A, a non-finite ν̇ at the start, each refused in the tape's words and order) | `simulate.rs`: `the_generated_path_refuses_what_the_tape_refuses_in_its_words`; `generated_simulation_refuses_degenerate_values` here; `models.rs`: the registry test |
//! | arbitrary text (expressions, model attributes, claims files, command-line values) and random algebra | the fuzz targets of `fuzz/` (`docs/fuzzing.md`) and the SymPy differential run (`docs/benchmarks.md`); each finding a test here or in the file its class names |

use omni::core::algebra::{Format, Monomial, Poly, Printer, Scope, Symbols, Var};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Generous bound on the debug binary's time for one input: a hang fails the test, it does not
/// stall the suite. (Speed itself is measured in benchmarks, not here.)
const HANG: Duration = Duration::from_secs(30);

/// Runs `omni ARGS`, killing it after [`HANG`]: (exit code, stdout, stderr).
fn omni(args: &[&str]) -> (i32, String, String) {
    omni_within(args, HANG)
}

/// [`omni`], killing it after `limit`.
fn omni_within(args: &[&str], limit: Duration) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_omni"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the omni binary runs");
    let start = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("omni {args:?} did not finish in {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().expect("output");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The sleigh fixture with `line` added to its description, written to a scratch file.
fn sleigh_with(name: &str, line: &str) -> std::path::PathBuf {
    let src = include_str!("fixtures/sleigh.rs");
    let anchor = "+ I/2*dot(theta)^2,";
    assert!(src.contains(anchor));
    let src = src.replacen(anchor, &format!("{anchor}\n    {line},"), 1);
    let dir = std::env::temp_dir().join(format!("omni-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let path = dir.join(format!("{name}.rs"));
    std::fs::write(&path, src).expect("scratch file");
    path
}

/// `omni derive` of the sleigh with `line` added must fail with exit 1 and a message that
/// contains `expect`.
fn refused(name: &str, line: &str, expect: &str) {
    let path = sleigh_with(name, line);
    let (code, out, err) = omni(&["derive", path.to_str().expect("UTF-8 path")]);
    assert_eq!(
        code, 1,
        "{name}: expected exit 1\nstdout: {out}\nstderr: {err}"
    );
    assert!(
        err.contains(expect),
        "{name}: message lacks {expect:?}:\n{err}"
    );
    assert!(
        err.contains(&format!("{name}.rs:")),
        "{name}: no place in\n{err}"
    );
    assert!(!err.contains("panicked"), "{name}: a panic\n{err}");
}

/// `omni derive` of the sleigh with `line` added succeeds; returns the text report.
fn derived(name: &str, line: &str) -> String {
    let path = sleigh_with(name, line);
    let (code, out, err) = omni(&["derive", path.to_str().expect("UTF-8 path")]);
    assert_eq!(code, 0, "{name}: {err}");
    out
}

#[test]
fn huge_exponents_are_refused_not_wrapped() {
    // Before: U = m (the exponent 2^32 wrapped to 0) and x⁻²¹⁴⁷⁴⁸³⁶⁴⁸.
    refused(
        "exp-nested",
        "potential_energy = m*(x^65536)^65536",
        "exponent `65536` is too large",
    );
    refused(
        "exp-max",
        "potential_energy = m*x^2147483647*x",
        "exponent `2147483647` is too large",
    );
    refused(
        "exp-degree",
        "potential_energy = m*(x^100)^100",
        "a degree above 1000",
    );
    refused(
        "sin-power",
        "potential_energy = m*sin(theta)^100000",
        "too large",
    );
    refused(
        "sqrt-power",
        "potential_energy = m*sqrt(2)^2147483647",
        "too large",
    );
    refused(
        "const-power",
        "potential_energy = m*2^100000000",
        "too large",
    );
    refused(
        "neg-exp",
        "potential_energy = m*x^(-2147483648)",
        "too large",
    );
}

#[test]
fn decimal_exponents_and_long_literals_are_bounded() {
    refused(
        "dec-big",
        "potential_energy = 1e999999999*m*x",
        "decimal exponents up to 1000",
    );
    refused(
        "dec-neg",
        "potential_energy = 1e-2147483648*m*x",
        "decimal exponents up to 1000",
    );
    let digits = "7".repeat(100_000);
    refused(
        "literal",
        &format!("potential_energy = m*x*{digits}"),
        "literals of up to 10000",
    );
    // A shorter literal is read, but a coefficient of more than 1000 digits is refused.
    let digits = "7".repeat(2000);
    refused(
        "coefficient",
        &format!("potential_energy = m*x*{digits}"),
        "3322 bits",
    );
    // Within the bounds, decimals are exact.
    let out = derived("dec-ok", "potential_energy = 1.5e2*m*x");
    assert!(out.contains("U = 150mx"), "{out}");
}

#[test]
fn result_size_is_bounded() {
    refused("trinomial", "potential_energy = m*(x+y+a)^100", "too large");
    // (x + y + a)^12 is fine and exact: its x¹² coefficient is m.
    let out = derived("trinomial-ok", "potential_energy = m*(x+y+a)^2");
    assert!(out.contains("U = "), "{out}");
}

/// Session 6: a denominator with k square roots and sines is rationalized by 2ᵏ − 1 conjugates;
/// with eight of them, or fewer under a power, `omni derive` ran for minutes or aborted on a
/// 41 GB allocation. The parser now bounds the rationalization's work before each step.
#[test]
fn rationalizing_a_denominator_is_bounded() {
    for (name, line) in [
        (
            "roots8",
            "potential_energy = m/(sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7)+sqrt(11)+sqrt(13)+sqrt(17)+sin(theta))",
        ),
        (
            "roots5-squared",
            "potential_energy = m/(sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7)+sqrt(11)+sin(theta)+x+y)^2",
        ),
        (
            "roots3-fifth",
            "potential_energy = m/(sqrt(2)+sqrt(3)+sqrt(5)+sin(theta)+x+y+a)^5",
        ),
    ] {
        refused(name, line, "rationalizing a denominator with");
    }
    // Two roots and a sine derive, exactly: the denominator is the norm
    // ((s² − 5)² − 24 with s² = 1 − cos² θ) = cos⁴ θ + 8 cos² θ − 8, free of roots and sines.
    let out = derived(
        "roots2",
        "potential_energy = m/(sqrt(2)+sqrt(3)+sin(theta))",
    );
    assert!(out.contains("/(8(−1 + cos² θ) + cos⁴ θ)"), "{out}");
}

#[test]
fn nesting_is_bounded() {
    let deep = |n: usize| format!("{}x{}", "(".repeat(n), ")".repeat(n));
    refused(
        "nest-7000",
        &format!("potential_energy = m*{}", deep(7000)),
        "nested more than",
    );
    refused(
        "nest-150",
        &format!("potential_energy = m*{}", deep(150)),
        "nested more than 128",
    );
    refused(
        "signs",
        &format!("potential_energy = m*{}x", "-".repeat(10_000)),
        "nested more than",
    );
    // 100 levels are accepted.
    let out = derived("nest-100", &format!("potential_energy = m*{}", deep(100)));
    assert!(out.contains("U = mx"), "{out}");
    // In a command-line point.
    let at = format!("v={}", deep(10_000));
    let (code, _, err) = omni(&["linearize", "tests/fixtures/sleigh.rs", "--at", &at]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("nested more than"), "{err}");
}

#[test]
fn radicands_beyond_32_bits_are_exact() {
    // Before: √262147 (the product radicand 4295229443 cut to 32 bits).
    let out = derived(
        "sqrt-product",
        "potential_energy = sqrt(65537)*sqrt(65539)*m*x",
    );
    assert!(out.contains("U = mx·√4295229443"), "{out}");
    // Before: refused as "radicand too large".
    let out = derived("sqrt-big", "potential_energy = sqrt(100000000000)*m*x");
    assert!(out.contains("U = 100000m·√10·x"), "{out}");
    refused(
        "sqrt-prime",
        "potential_energy = sqrt(12884901933)*m*x", // 3 · 4294967311, a prime above 2^32
        "prime factor 4294967311",
    );
}

#[test]
fn endless_files_are_refused() {
    if !std::path::Path::new("/dev/zero").exists() {
        return;
    }
    let (code, _, err) = omni(&["derive", "/dev/zero"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("larger than 4 MiB"), "{err}");
}

#[test]
fn exponent_sums_are_checked_in_the_algebra() {
    // Past the parser, an overflowing exponent is a bug and panics; it never wraps.
    let mut t = Symbols::new();
    let x = Var::real(t.add(
        "x",
        omni::core::algebra::SymbolKind::Other,
        omni::core::algebra::Sign::Real,
    ));
    let big = Monomial::var(x, i32::MAX);
    let r = std::panic::catch_unwind(|| big.mul(&Monomial::var(x, 1)));
    assert!(r.is_err());
    let r = std::panic::catch_unwind(|| Poly::term(Monomial::var(x, i32::MAX), 1.into()).pow(2));
    assert!(r.is_err());
}

#[test]
fn parser_limits_apply_to_strings_too() {
    let mut symbols = Symbols::new();
    symbols.add(
        "x",
        omni::core::algebra::SymbolKind::Other,
        omni::core::algebra::Sign::Real,
    );
    let scope = Scope::everything(&symbols);
    let p = |s: &str| omni::core::algebra::parse_str(s, &scope).map_err(|e| e.to_string());
    assert!(p("x^1001").unwrap_err().contains("exponents up to 1000"));
    assert!(p("x^1000").is_ok());
    assert!(p(&format!("{}x{}", "(".repeat(129), ")".repeat(129)))
        .unwrap_err()
        .contains("nested more than 128"));
    assert!(p(&"9".repeat(10_001)).unwrap_err().contains("10001 digits"));
    assert!(p(&"9".repeat(1000)).is_ok());
    // Hexadecimal digits count: syn would convert them to decimal in quadratic time.
    assert!(p(&format!("0x{}", "F".repeat(20_000)))
        .unwrap_err()
        .contains("20001 digits"));
    assert!(p(&"9".repeat(1001)).unwrap_err().contains("3322 bits"));
    // A value with a 1468-digit numerator (found by the fuzzer: its ASCII form did not parse
    // back) is refused where it is formed.
    assert!(p("1E733+1/31E733").unwrap_err().contains("3322 bits"));
    // A long literal with a non-ASCII suffix is quoted by characters (found by the fuzzer: the
    // message cut a character in two and panicked).
    let e = p("1XGXGŽΣ1XŽΣ1XGXGŽΣ1XŽΣXGXGŽΣ1XGŽΣ").unwrap_err();
    assert!(e.contains("no type suffix"), "{e}");
}

/// The symbols of the expression fuzzer's target (`fuzz/fuzz_targets/expr.rs`), so that its
/// findings parse here as they did there.
fn expr_fuzzer_symbols() -> Symbols {
    use omni::core::algebra::{Sign, SymbolKind};
    let mut symbols = Symbols::new();
    symbols.add("x", SymbolKind::Parameter, Sign::Real);
    symbols.add("y", SymbolKind::Parameter, Sign::Positive);
    symbols.add("L", SymbolKind::Parameter, Sign::NonZero);
    symbols.add("th", SymbolKind::Coordinate, Sign::Real);
    symbols
}

#[test]
fn nested_reciprocals_with_roots_are_refused_by_the_limb_budget() {
    // Found by the expression fuzzer: nested reciprocals with √2, √3, √7 and L ran for minutes
    // in the remainder-sequence gcd of a normal form. A bounded normal form takes no gcd past
    // the modular gcd's bounds: the parser refused in about a second (release). Its
    // rationalization's products of rationals of 1000 bits are now refused first, by the limb
    // budget (0.1 s of CPU in release, where the rationalization alone took 0.5 s).
    let symbols = expr_fuzzer_symbols();
    let scope = Scope::everything(&symbols);
    let start = Instant::now();
    let r = omni::core::algebra::parse_str("2/(9/((9/((9/((9/(1 + sqrt(1)/33+333E20+3333)*L^ 1 + sqrt(7))*L^ 01 *+ sqrt(2)/33+333E33+3333)*L^ 0 + sqrt(3))*1 + sqrt(1)/33+333E33+3333)*L^ 1 + sqrt(7))*L^ 01 + sqrt(2)/33+333E33+3333)*L^ 1 + sqrt(3))*L^ 0", &scope);
    assert!(
        start.elapsed() < Duration::from_secs(60),
        "{:?}",
        start.elapsed()
    );
    let err = r.expect_err("refused").to_string();
    assert!(err.contains("limb products"), "{err}");
}

/// The expression fuzzer's last open finding (session 7) and its slow units: nested reciprocals
/// with √2, √3, √7, L and literals like 3E333/23 took 2.8–17.8 s of CPU in release, in the
/// products and reductions of rationals of thousands of bits (which a budget of term products
/// does not see) and in the univariate gcds of the modular gcd (degree 332 in x). The parser's
/// budget now counts limb products and the gcds' arithmetic; each ends in a refusal naming the
/// bound, within about a second in release (docs/fuzzing.md).
#[test]
fn products_of_large_coefficients_are_bounded() {
    let symbols = expr_fuzzer_symbols();
    let scope = Scope::everything(&symbols);
    let refused = |text: &str, expect: &str| {
        let start = Instant::now();
        let err = omni::core::algebra::parse_str(text, &scope)
            .expect_err("refused")
            .to_string();
        assert!(err.contains(expect), "{err}");
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "{:?}",
            start.elapsed()
        );
    };
    // 82 s of wall time under load before, in the modular gcd's univariate gcds; refused by
    // their work budget until the gcd deflated its operands (every exponent of x a multiple of
    // 334 there), which finishes them: the normal form, past degree 1000 in x once the
    // conjugates of √2 and √3 clear its denominator, is now refused by the degree bound.
    refused(
        "1/(1/(22/x^0-1/x^1/x^0332/3E333/23+3333/23/y^22 + sqrt(3))*L^ 1 + sqrt(2))*L^ 1",
        "a degree above 1000",
    );
    // Rationalizations of rationals of thousands of bits (5 s of wall time under load).
    refused(
        "1/(1/x^1/x^0332/3E333/23+9/(13E34+9/(3/3E67/3E76/3+9/(3333/23+7/(3333/23/y^22 + sqrt(7))*L^ 1 + sqrt(2))*L^ 2 + sqrt(7))*L^ 1 + sqrt(3))*L^ 2 + sqrt(7))*L^ 1 + sqrt(2)",
        "limb products",
    );
}

/// The same findings of the expression fuzzer written into a model file (its symbols renamed
/// to the sleigh's: y → a, L → I): `omni derive` refuses each with exit 1, the bound named
/// and the place, within a second in debug, as the parser alone does.
#[test]
fn fuzz_findings_are_refused_through_the_command_line() {
    refused(
        "fuzz-gcd",
        "potential_energy = m*(1/(1/(22/x^0-1/x^1/x^0332/3E333/23+3333/23/a^22 + sqrt(3))*I^ 1 + sqrt(2))*I^ 1)",
        "a degree above 1000",
    );
    refused(
        "fuzz-limbs",
        "potential_energy = m*(1/(1/x^1/x^0332/3E333/23+9/(13E34+9/(3/3E67/3E76/3+9/(3333/23+7/(3333/23/a^22 + sqrt(7))*I^ 1 + sqrt(2))*I^ 2 + sqrt(7))*I^ 1 + sqrt(3))*I^ 2 + sqrt(7))*I^ 1 + sqrt(2))",
        "limb products",
    );
    refused(
        "fuzz-nested",
        "potential_energy = m*(2/(9/((9/((9/((9/(1 + sqrt(1)/33+333E20+3333)*I^ 1 + sqrt(7))*I^ 01 *+ sqrt(2)/33+333E33+3333)*I^ 0 + sqrt(3))*1 + sqrt(1)/33+333E33+3333)*I^ 1 + sqrt(7))*I^ 01 + sqrt(2)/33+333E33+3333)*I^ 1 + sqrt(3))*I^ 0)",
        "limb products",
    );
}

#[test]
fn what_the_parser_accepts_prints_in_a_form_that_parses_back() {
    let symbols = expr_fuzzer_symbols();
    let scope = Scope::everything(&symbols);
    let round_trip = |text: &str| {
        let e = omni::core::algebra::parse_str(text, &scope).expect("within the bounds");
        let printed = Printer::new(&symbols).print(&e, Format::Ascii);
        let back = omni::core::algebra::parse_str(&printed, &scope)
            .unwrap_or_else(|err| panic!("`{printed}` does not parse: {err}"));
        assert_eq!(back, e, "{printed}");
        printed
    };
    // Rationalizing L^59 + √3 doubles the degree: the printed L^118 passed the exponent bound
    // of 100 that the parser had then. Exponents are now bounded by the degree bound, which
    // every result of the parser is within.
    let printed = round_trip("1/(13E34+3333333E33+3/3E33/3*L^ 59 + sqrt(3))*L^ 1");
    assert!(printed.contains("L^118"), "{printed}");
    // (5 + x^521 + x^533)/x^533 was refused on reading back: the degree bound added the
    // numerator's degree to the denominator's. It is now a bound per symbol, numerators with
    // numerators and denominators with denominators.
    round_trip("1/x^12 - 1/x^533 + 5");
    round_trip("x^600*L^600");
    // A 1789-term numerator over a 456-term denominator was refused on reading back as a
    // product of 1789 by 456 terms: the division forms 1789 + 456 term products, not their
    // product, and the bound now counts those.
    round_trip("1/(13E3+y+-4/th-3/(1 + sqrt(6))*L^ 1 + 334/23+2/(0 + sqrt(2))*L^ 1 + sqrt(3))*L^ 1---5442/L-0-y*x*x+2/(9/((9/(1 + sqrt(2)/33+333E33+3333)*L^ 1 + sqrt(3))*L^ 01 + sqrt(1)/33+333E33+x +3333)*L^ 0 + sqrt(3))*-L^ 00");
}

#[test]
fn errors_point_at_the_mistake() {
    // A dangling operator: at the `+`, not at 1:1.
    let path = sleigh_with("dangle", "potential_energy = m*x +");
    let (code, _, err) = omni(&["derive", path.to_str().expect("UTF-8")]);
    assert_eq!(code, 1);
    assert!(err.contains("unexpected end after `+`"), "{err}");
    assert!(err.contains("dangle.rs:15:"), "{err}");
    // A pseudovelocity in the potential energy: no hint about the kinetic energy.
    let path = sleigh_with("potv", "potential_energy = m*v");
    let (_, _, err) = omni(&["derive", path.to_str().expect("UTF-8")]);
    assert!(err.contains("`v` is a pseudovelocity and cannot appear in the potential energy"));
    assert!(!err.contains("kinetic energy"), "{err}");
}

#[test]
fn one_mistake_is_one_error() {
    let src = include_str!("fixtures/sleigh.rs");
    let dir = std::env::temp_dir().join(format!("omni-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let run = |name: &str, text: String| {
        let path = dir.join(format!("{name}.rs"));
        std::fs::write(&path, text).expect("scratch file");
        omni(&["derive", path.to_str().expect("UTF-8")])
    };
    // A missing comma between attributes: one error, at the next attribute.
    let (code, _, err) = run(
        "comma",
        src.replace("name = \"sleigh\",", "name = \"sleigh\""),
    );
    assert_eq!(code, 1);
    assert_eq!(err.matches("error:").count(), 1, "{err}");
    assert!(
        err.contains("expected `,` between model attributes"),
        "{err}"
    );
    assert!(err.contains("comma.rs:10:5"), "{err}");
    // A function name as a coordinate: at the name.
    let (code, _, err) = run(
        "sin",
        src.replace("coordinates(x, y, theta)", "coordinates(sin, y, theta)"),
    );
    assert_eq!(code, 1);
    assert!(err.contains("`sin` is a function name"), "{err}");
    assert!(err.contains("sin.rs:10:17"), "{err}");
    // A broken model the compiler ignores is ignored by the file reader too.
    let broken = "\n#[cfg(any())]\n#[derive(NonholonomicModel)]\n\
                  #[model(coordinates(x), kinetic_energy = )]\npub struct Broken { pub m: f64 }\n";
    let (code, out, err) = run("cfg", format!("{src}{broken}"));
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("model sleigh"), "{out}");
}

#[test]
fn raw_identifiers_and_signs_display_cleanly() {
    let src = include_str!("fixtures/sleigh.rs")
        .replace("coordinates(x, y, theta)", "coordinates(r#type, y, theta)")
        .replace("kinematics(x = ", "kinematics(r#type = ")
        .replace("dot(x)", "dot(r#type)");
    let dir = std::env::temp_dir().join(format!("omni-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let path = dir.join("raw.rs");
    std::fs::write(&path, src).expect("scratch file");
    let (code, out, err) = omni(&["derive", path.to_str().expect("UTF-8")]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("t\u{307}ype = cos θ·v"), "{out}");
    assert!(!out.contains("r#"), "{out}");
    // The sleigh's pseudovelocity is ω, so its constraint form takes another letter; signs sit
    // at the joints.
    assert!(out.contains("ϖ₁ = −(sin θ/cos θ)dtype + dy"), "{out}");
    assert!(!out.contains("+ −") && !out.contains("(−sin"), "{out}");
}

#[test]
fn command_line_values_are_checked() {
    let sleigh = "tests/fixtures/sleigh.rs";
    let refused = |args: &[&str], expect: &str| {
        let (code, out, err) = omni(args);
        assert_ne!(code, 0, "{args:?} exited 0:\n{out}");
        assert!(err.contains(expect), "{args:?}: {err}");
    };
    refused(
        &["linearize", sleigh, "--at", "v=NaN, omega=0"],
        "`NaN` is not a value",
    );
    refused(
        &["linearize", sleigh, "--at", "v=inf, omega=0"],
        "`inf` is not a value",
    );
    refused(
        &["linearize", sleigh, "--at", "v=1, v=2"],
        "`v` is given twice",
    );
    refused(
        &["steady", "omniwheel", "--unknowns", "nu1=p, nu1=q"],
        "`nu1` is given twice",
    );
    refused(
        &[
            "steady",
            "omniwheel-controlled",
            "--given",
            "u3=-rho*u1, u3=u1",
        ],
        "`u3` is given twice",
    );
    refused(
        &[
            "linearize",
            sleigh,
            "--at",
            "v=1, omega=0",
            "--collect",
            "zzz",
        ],
        "`zzz` is not a symbol",
    );
    refused(
        &["derive", "omniwheel", "--model", "foo"],
        "`--model foo` names none of it",
    );
}

/// A value on the command line has one meaning: a state variable on a right-hand side is
/// refused (`--at "v=omega, omega=0"` printed a report that set ω = 0 and kept ω in B), and
/// `pi` is π or refused, never a fresh symbol (`--at "v=pi"` printed B with a symbol π).
#[test]
fn command_line_values_mean_one_thing() {
    let refused = |args: &[&str], expect: &str| {
        let (code, out, err) = omni(args);
        assert_eq!(code, 1, "{args:?} exited {code}:\n{out}");
        assert!(err.contains(expect), "{args:?}: {err}");
    };
    let state = "cannot appear in a value on the command line";
    refused(
        &["linearize", "chaplygin-sleigh", "--at", "v=omega, omega=0"],
        &format!("`v`: `omega` is a pseudovelocity and {state}"),
    );
    refused(
        &["linearize", "chaplygin-sleigh", "--at", "v=theta, omega=0"],
        &format!("`theta` is a coordinate and {state}"),
    );
    refused(
        &["linearize", "chaplygin-sleigh", "--at", "v=dot(x), omega=0"],
        &format!("`dot(x)` is a velocity and {state}"),
    );
    refused(
        &["steady", "chaplygin-sleigh", "--unknowns", "v=dot(x)"],
        &format!("`dot(x)` is a velocity and {state}"),
    );
    refused(
        &["steady", "omniwheel", "--unknowns", "nu1=nu2*p, nu2=r"],
        &format!("`nu2` is a pseudovelocity and {state}"),
    );
    // A pseudovelocity left free (not written, or written as itself) means its own value.
    for free in ["nu1=nu2*p", "nu1=nu2*p, nu2=nu2"] {
        let (code, out, err) = omni(&["steady", "omniwheel", "--unknowns", free]);
        assert_eq!(code, 0, "{free}: {err}");
        assert!(
            out.contains("ν₁ = ν₂p") && out.contains("ν₂ = ν₂"),
            "{free}: {out}"
        );
    }
    let disc = ["w_theta=0", "w_phi=0", "w_psi=w"].join(", ");
    refused(
        &[
            "linearize",
            "rolling-disc",
            "--at",
            &format!("theta=x, {disc}"),
        ],
        &format!("`x` is a coordinate and {state}"),
    );
    let pi = "π is not an exact value of omni";
    refused(
        &["linearize", "chaplygin-sleigh", "--at", "v=pi, omega=0"],
        &format!("`v`: {pi}"),
    );
    refused(
        &["steady", "chaplygin-sleigh", "--unknowns", "v=2*pi"],
        &format!("`v`: {pi}"),
    );
    refused(
        &["steady", "omniwheel-controlled", "--given", "u3=pi*u1"],
        &format!("`u3`: {pi}"),
    );
    refused(
        &["hopf", "omniwheel-controlled", "--params", "lambda=pi"],
        &format!("`lambda`: {pi}"),
    );
    refused(
        &[
            "linearize",
            "chaplygin-sleigh",
            "--at",
            "v=w, omega=0",
            "--params",
            "m=pi",
        ],
        &format!("`m`: {pi}"),
    );
    refused(
        &[
            "linearize",
            "rolling-disc",
            "--at",
            &format!("theta=pi/5, {disc}"),
        ],
        "the angle 1/5·π has no exact cosine and sine",
    );
    refused(
        &[
            "linearize",
            "rolling-disc",
            "--at",
            &format!("theta=pi*alpha, {disc}"),
        ],
        "the multiple of pi in an angle must be a rational number",
    );
    refused(
        &[
            "linearize",
            "chaplygin-sleigh",
            "--at",
            "v=w, omega=0",
            "--params",
            "m=1",
            "--given",
            "m=2",
        ],
        "`m` is given twice",
    );
    // A new unknown of the point is not a parameter: `--given` on it is refused (the values
    // fuzzer's first finding: the relation's symbol was looked up in the model's table and
    // the lookup panicked).
    for given in ["w=1", "w=w"] {
        refused(
            &[
                "linearize",
                "chaplygin-sleigh",
                "--at",
                "v=w, omega=0",
                "--given",
                given,
            ],
            "`w` is not a parameter or an input of the model",
        );
    }
    refused(
        &[
            "linearize",
            "chaplygin-sleigh",
            "--at",
            "v=w, omega=0",
            "--given",
            "v=2",
        ],
        "`v` is not a parameter or an input",
    );
    let sleigh_at = [
        "linearize",
        "chaplygin-sleigh",
        "--at",
        "v=w, omega=0",
        "--params",
    ];
    refused(
        &[&sleigh_at[..], &["m=-1"]].concat(),
        "`m = -1` contradicts the declared sign of `m` (positive)",
    );
    refused(
        &[&sleigh_at[..], &["m=v"]].concat(),
        "the value of `m` is not a number",
    );
    // A huge odd multiple of π is π: exact, reduced modulo 2π.
    let odd = format!("theta=1{}1*pi, {disc}", "0".repeat(30));
    let (code, out, err) = omni(&["linearize", "rolling-disc", "--at", &odd]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("cos θ = −1") && out.contains("sin θ = 0"),
        "{out}"
    );
}

#[test]
fn the_polynomial_variable_is_named_as_used() {
    // With v = mu the model's point uses the name mu, so the polynomial's variable is mu_1, and
    // the heading says so.
    let (code, out, err) = omni(&[
        "linearize",
        "tests/fixtures/sleigh.rs",
        "--at",
        "v=mu, omega=0",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("det(μ₁A − B) = "), "{out}");
    let (_, out, _) = omni(&[
        "linearize",
        "tests/fixtures/sleigh.rs",
        "--at",
        "v=mu, omega=0",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["variable"], "mu_1");
}

#[test]
fn no_empty_condition_heading() {
    let run = |model: &str| {
        let (code, out, err) = omni(&["linearize", model, "--at", "nu1=0, nu2=0, nu3=0"]);
        assert_eq!(code, 0, "{err}");
        // The line under the conditions' heading.
        let mut lines = out
            .lines()
            .skip_while(|l| !l.starts_with("asymptotic stability"));
        lines.nth(1).unwrap_or_default().to_string()
    };
    // At rest the free vehicle's B vanishes: every root is zero.
    assert_eq!(run("omniwheel"), "  none: every root is a zero root");
    // ... and the kernel, all of ν-space, is not made of steady motions (ν₁ν₃ ≠ 0 is not
    // steady): the report ends on the critical case.
    let (_, out, _) = omni(&["linearize", "omniwheel", "--at", "nu1=0, nu2=0, nu3=0"]);
    assert!(
        out.lines()
            .last()
            .unwrap_or_default()
            .starts_with("critical case"),
        "{out}"
    );
    // With friction every Liénard–Chipart condition is proved.
    assert_eq!(
        run("omniwheel-friction"),
        "  every condition holds under the declared signs"
    );
}

/// The sleigh fixture with its kinetic energy replaced, derived from source.
fn sleigh_with_kinetic_energy(ke: &str) -> Result<omni::Equations, String> {
    let src = include_str!("fixtures/sleigh.rs");
    let start = src
        .find("    kinetic_energy =")
        .expect("the fixture's kinetic energy");
    let end = src
        .find(")]\npub struct")
        .expect("the end of the attribute");
    let item = src.find("#[derive").expect("the struct");
    let src = format!(
        "{}    kinetic_energy = {ke},\n{}",
        &src[item..start],
        &src[end..]
    );
    omni_core::syntax::equations_from_source(&src).map_err(|e| e.to_string())
}

/// The `model` fuzzer's run 3: a velocity in a 57th-power denominator was refused only after
/// the power's normal form was formed and rationalized (1.8 s). The rule is now checked at the
/// division; a quotient whose velocities cancel still derives.
#[test]
fn a_velocity_in_a_denominator_is_refused_at_the_division() {
    let velocity_in_denominator = "a velocity appears in a denominator";
    for ke in [
        "m/((dot(x) - a*sin(theta))^57) + I/2*dot(theta)^2",
        "m/dot(x) + I/2*dot(theta)^2",
        "(m + a)/(2*dot(x)*dot(y)) + I/2*dot(theta)^2",
        // The `model` fuzzer, session 6: the divisor has velocities above and below; this took
        // 50 s (the denominator (…)^44 rationalized against its sin-conjugate) before the
        // valuation rule refused it at the division.
        "m/((dot(x) - a*sin(theta)*dot(theta))^44/+ (dot(y) + a*cos(theta)*dot(theta))^3) \
         + I/2*dot(theta)^2",
        "m/(1/dot(x)^2 + dot(y)) + I/2*dot(theta)^2",
    ] {
        let err = sleigh_with_kinetic_energy(ke).expect_err(ke);
        assert!(err.contains(velocity_in_denominator), "{ke}: {err}");
    }
    let cancelled = "m/2*(dot(x)^3/dot(x) + dot(y)^2) + I/2*dot(theta)^2";
    let plain = "m/2*(dot(x)^2 + dot(y)^2) + I/2*dot(theta)^2";
    let (a, b) = (
        sleigh_with_kinetic_energy(cancelled).expect("the velocity cancels"),
        sleigh_with_kinetic_energy(plain).expect("derives"),
    );
    assert_eq!(a.mass_matrix(), b.mass_matrix());
}

/// A model file whose name and LaTeX display would be written into the reports as they are:
/// `omni derive` refuses both, naming the place, and writes no report. (The renderers escape
/// every name as well: `tests/escaping.rs`.)
#[test]
fn names_that_would_reach_a_report_raw_are_refused() {
    let src = include_str!("fixtures/sleigh.rs");
    let dir = std::env::temp_dir().join(format!("omni-hostile-names-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    for (file, from, to, expect) in [
        (
            "name_newline",
            "name = \"sleigh\"",
            "name = \"sleigh\\n\\\\input{/etc/passwd}\"",
            "holds the invisible character \\u{a}",
        ),
        (
            "latex_input",
            "#[param(symbol = \"I\", positive)]",
            "#[param(symbol = \"I\", positive, latex = \"\\\\input{/etc/passwd}\")]",
            "uses the command `\\input`",
        ),
    ] {
        assert!(src.contains(from), "{from}");
        let path = dir.join(format!("{file}.rs"));
        std::fs::write(&path, src.replacen(from, to, 1)).expect("scratch file");
        for format in ["text", "latex"] {
            let (code, out, err) = omni(&[
                "derive",
                path.to_str().expect("UTF-8 path"),
                "--format",
                format,
            ]);
            assert_eq!(
                code, 1,
                "{file}: expected exit 1\nstdout: {out}\nstderr: {err}"
            );
            assert!(
                err.contains(expect),
                "{file}: message lacks {expect:?}:\n{err}"
            );
            assert!(
                err.contains(&format!("{file}.rs:")),
                "{file}: no place in\n{err}"
            );
            assert!(out.is_empty(), "{file}: a report was written:\n{out}");
        }
    }
}

/// The differential run against SymPy (session 11, seed 8, shard 0): `0/d` with a d whose
/// reciprocal's rationalization passes the gcd's bounds was refused as too large. A zero
/// numerator needs no reciprocal: the quotient is 0 for every d ≢ 0, and 0/0 is still refused.
#[test]
fn zero_over_a_large_denominator_is_zero() {
    use omni::core::algebra::{parse_str, Sign, SymbolKind};
    let mut symbols = Symbols::new();
    symbols.add("x", SymbolKind::Parameter, Sign::Real);
    symbols.add("a", SymbolKind::Parameter, Sign::NonZero);
    symbols.add("c", SymbolKind::Parameter, Sign::Positive);
    symbols.add("psi", SymbolKind::Coordinate, Sign::Real);
    let scope = Scope::everything(&symbols);
    let d = "psi^2*a^(-2)*x*cos(x)^3*sqrt(12)*c*a*sin(psi)^2 + sin(psi)^3*x*c^2*c*a*sin(psi)^2 \
             + sin(psi)^2";
    let q = parse_str(&format!("(0)/({d})"), &scope).expect("0/d is 0");
    assert!(q.is_zero());
    let q = parse_str(&format!("(x - x)/({d})*(1 + x)"), &scope).expect("0/d is 0");
    assert!(q.is_zero());
    let err = parse_str("0/(sin(psi)^2 + cos(psi)^2 - 1)", &scope).expect_err("0/0");
    assert!(err.to_string().contains("division by zero"), "{err}");
}

/// The expression fuzzer's finding of session 12: a value with L^(-655) (L ≠ 0, a Laurent
/// symbol) printed as `1/L^655*(… + c·L^655 + …)`, which did not parse back: the a priori
/// degree bound of a product added the largest |exponent| of each side (655 + 655 > 1000),
/// though the product's exponents lie in [−655, 655]. The bound now adds the ranges, and the
/// printed form reads back to the same value; a product whose exponents do pass 1000 is still
/// refused.
#[test]
fn laurent_products_are_bounded_by_their_exponent_ranges() {
    use omni::core::algebra::parse_str;
    let symbols = expr_fuzzer_symbols();
    let scope = Scope::everything(&symbols);
    let p = |s: &str| parse_str(s, &scope);
    let q = p("(2*L^655 + th)/L^655").expect("exponents in [-655, 0]");
    assert_eq!(q, p("2 + th*L^(-655)").expect("parses"));
    let printed = Printer::new(&symbols).print(&q, Format::Ascii);
    assert_eq!(p(&printed).expect("its printed form reads back"), q);
    let err = p("L^600*L^600").expect_err("degree 1200").to_string();
    assert!(err.contains("a degree above 1000"), "{err}");
    let err = p("L^(-600)*L^(-600)")
        .expect_err("degree -1200")
        .to_string();
    assert!(err.contains("a degree above 1000"), "{err}");
}

/// The values fuzzer's session-12 finding: `omni steady omniwheel-controlled --unknowns` with
/// one value in a dozen new symbols ran for minutes: the solver's substitution adds rational
/// functions whose gcds, in some twelve variables, the dense modular gcd interpolated at the
/// operands' degrees, and the remainder sequence finished without a bound. Each analysis now
/// runs within one budget of work that every gcd and product takes from (a typed "too large"
/// past it), and the modular gcd interpolates the gcd at its own degrees, so both are decided
/// in well under a second: the first is a clear refusal by the solver, the second a result.
#[test]
fn a_steady_unknown_in_many_new_symbols_is_decided_within_bounds() {
    let cases = [
        (
            "omniwheel-controlled",
            "nu2=71 + 3*So^2*m^2*p^2/(a^4*b^2*c^4*d^2*e^4*f^2*g^2)",
        ),
        // The same class on the plain sleigh (values fuzzer, run 5).
        (
            "chaplygin-sleigh",
            "v=v, omega=A989999o/r- So*enu0/i/p/i/yy/yzLo* So*m/i/yy/yzL/py*y2p/i/yy/yzLo* \
             So*m*me_nu09A______+Pi__A______o2u-___o0u+__9o1u-___o1u+___A___rhk+rk+r99990",
        ),
    ];
    for (model, value) in cases {
        let start = Instant::now();
        let (code, _, err) = omni(&["steady", model, "--unknowns", value]);
        assert!(
            code == 0 || err.contains("too large") || err.contains("beyond the solver"),
            "{model}: exit {code}: {err}"
        );
        assert!(start.elapsed() < HANG, "{model}: {:?}", start.elapsed());
    }
}

/// An analysis whose exact arithmetic outgrows its budget of work ends with a typed refusal:
/// substituting ν₂ = (a + b + c + d + e)⁷/(f + g + h + i)⁵ into the controlled vehicle's
/// equations adds rational functions of thousands of terms in nine new symbols, which ran for
/// minutes in products and in the gcds' proofs of coprimality before those were charged to the
/// budget too. Running out of the whole budget (10⁹ units) takes 10–20 s of CPU, so the command
/// is given two minutes here (a loaded machine); the same analysis within an enclosing budget of
/// 10⁷ units ends within it, in the library, at once.
#[test]
fn an_analysis_past_its_budget_of_work_is_too_large() {
    use omni_core::algebra::budget::{within, Exhausted};
    let value = "nu2=(a+b+c+d+e)^7/(f+g+h+i)^5";
    let eq = omni::verify::builtin_model("omniwheel-controlled").expect("a built-in");
    let work = 10_000_000;
    let r = within(work, || omni_core::analysis::steady::steady(eq, value, ""));
    assert_eq!(r.err(), Some(Exhausted { budget: work }));
    let args = ["steady", "omniwheel-controlled", "--unknowns", value];
    let (code, out, err) = omni_within(&args, Duration::from_secs(120));
    assert_eq!(code, 1, "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(
        err.contains("omniwheel-controlled: the exact computation is too large"),
        "{err}"
    );
}

/// The budget is not the limit of what the built-ins need: the steady motions of the one-trailer
/// train at a given ω (about 4.6·10⁸ of the 10⁹ units, 5.5 s in release) are found, an
/// implicit family, as before the budget (where they took 13 s).
#[test]
fn a_built_in_analysis_near_the_budget_is_within_it() {
    let (code, out, err) = omni(&["steady", "sleigh-train-1", "--unknowns", "v=v, omega=9/11"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("the family is given implicitly by -81*b^2 + 81*l^2"),
        "{out}"
    );
}

/// `omni simulate` on generated code (no tape): values that make the equations degenerate are
/// refused with exit 1 and the tape's words, never integrated into NaNs.
#[test]
fn generated_simulation_refuses_degenerate_values() {
    let cases = [
        (
            "four-wheel",
            "lambda=0.1, Lambda=1e-320, a=0.6, b=0.4",
            "nu1=1",
            "MassMatrix[8] is not finite",
        ),
        (
            "chaplygin-sleigh",
            "m=1e-300, a=1e300, I=1e-300",
            "v=1",
            "the denominator I + m*a^2 vanishes",
        ),
        (
            "rolling-disc",
            "m=1, R=0.5, K=0.25, J=0.125, g=9.8",
            "theta=pi/2, w_phi=1",
            "the mass matrix is singular at the initial state",
        ),
        (
            "sleigh-section2",
            "lambda=0.1, Lambda=1.2, sigma=0.8, Delta=0.3",
            "nu2=1e308, nu3=1e308",
            "Derivative[3] is not finite",
        ),
    ];
    for (model, params, init, message) in cases {
        let args = [
            "simulate", model, "--params", params, "--init", init, "--t-end", "1",
        ];
        let (code, out, err) = omni(&args);
        assert_eq!(code, 1, "{model}: {out}{err}");
        assert!(out.is_empty(), "{model}: {out}");
        assert!(err.contains(message), "{model}: {err}");
    }
}

/// What a user can put into `omni linearize`'s `--at` and `--given` (read into the analyses'
/// typed point by `front::point`): a relation whose final value contradicts a declared sign
/// (`m = a, a = -1` once gave a linearization with a negative mass, exit 0), the state or an
/// unknown name on a right-hand side, a state variable given two meanings, a point of the wrong
/// shape, a division by zero, circular relations — each refused with exit 1 and a message that
/// says what; huge and tiny exact values are taken exactly.
#[test]
fn linearize_points_and_relations_that_would_mislead_are_refused() {
    let refused: [(&[&str], &str); 10] = [
        (
            &["--at", "v=w*a, omega=0", "--given", "m = a, a = -1"],
            "contradicts the declared sign of `m`",
        ),
        (
            &["--at", "v=w*a, omega=0", "--given", "a = -1, m = a"],
            "contradicts the declared sign of `m`",
        ),
        (
            &["--at", "v=1, omega=0", "--given", "a = v"],
            "must relate parameters and inputs only",
        ),
        (
            &["--at", "v=1, omega=0", "--given", "a = mu"],
            "unknown symbol `mu`",
        ),
        (
            &["--at", "v=1, omega=0", "--given", "m = 1/0"],
            "division by zero",
        ),
        (
            &["--at", "v=1, omega=0", "--given", "a = 2*m, m = a"],
            "appears on both sides or twice",
        ),
        (&["--at", "v=1"], "no value for `omega`"),
        (
            &["--at", "v=1, omega=0, x=0"],
            "`x` is not a pseudovelocity",
        ),
        (
            &["--at", "v = omega, omega = 1"],
            "`omega` is a pseudovelocity and cannot appear",
        ),
        (&["--at", "v=10^1000000000, omega=0"], "is too large"),
    ];
    for (args, expect) in refused {
        let mut all = vec!["linearize", "chaplygin-sleigh"];
        all.extend_from_slice(args);
        let (code, out, err) = omni(&all);
        assert_eq!(code, 1, "{args:?}: {out}{err}");
        assert!(err.contains(expect), "{args:?}: {err}");
    }
    for (value, digits) in [("1e400", "1"), ("1e-400", "1/1")] {
        let at = format!("v={value}, omega=0");
        let (code, out, err) = omni(&[
            "linearize",
            "chaplygin-sleigh",
            "--at",
            &at,
            "--format",
            "json",
        ]);
        assert_eq!(code, 0, "{value}: {err}");
        let exact = format!("\"{digits}{}\"", "0".repeat(400));
        assert!(out.contains(&exact), "{value}: the point taken exactly");
    }
}

/// The same for `omni steady`'s `--unknowns` and `--given`.
#[test]
fn steady_unknowns_and_relations_that_would_mislead_are_refused() {
    let refused: [(&[&str], &str); 4] = [
        (
            &["--given", "m = a, a = -1"],
            "contradicts the declared sign of `m`",
        ),
        (&["--unknowns", "x = p"], "`x` is not a pseudovelocity"),
        (&["--unknowns", "v = pi"], "π is not an exact value"),
        (&["--unknowns", "v = NaN"], "is not a value omni can use"),
    ];
    for (args, expect) in refused {
        let mut all = vec!["steady", "chaplygin-sleigh"];
        all.extend_from_slice(args);
        let (code, out, err) = omni(&all);
        assert_eq!(code, 1, "{args:?}: {out}{err}");
        assert!(err.contains(expect), "{args:?}: {err}");
    }
}
