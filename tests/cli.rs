//! The `omni` binary end to end: `models`, `derive` of a built-in model and of a user's file,
//! and errors with file, line and column.

use crate::common::omni;
use crate::common::snapshot;

#[test]
fn models_lists_the_builtin_models() {
    let (code, out, _) = omni(&["models"]);
    assert_eq!(code, 0);
    assert!(out.starts_with("omniwheel "), "{out}");
}

#[test]
fn derive_omniwheel_json() {
    let (code, out, err) = omni(&["derive", "omniwheel", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    let m = &v["models"][0];
    let keys: Vec<&str> = m
        .as_object()
        .expect("object")
        .keys()
        .map(|k| k.as_str())
        .collect();
    assert_eq!(
        &keys[..4],
        &["name", "parameters", "coordinates", "pseudovelocities"],
        "documented key order"
    );
    assert_eq!(m["rhs"][0], "nu2*nu3/Lambda");
    snapshot!("cli-derive-omniwheel-json", out);
}

#[test]
fn no_arguments_run_the_verifier() {
    // The main job: `omni` alone is `omni verify` on the paper's claims.
    let (code, out, err) = omni(&[]);
    assert_eq!(code, 0, "{err}");
    let report = omni::verify::verify_paper().expect("the paper's claims parse");
    assert_eq!(out, omni::verify::report::text(&report));
}

#[test]
fn derive_latex_is_deterministic() {
    let (c1, a, _) = omni(&["derive", "omniwheel", "--format", "latex"]);
    let (c2, b, _) = omni(&["derive", "omniwheel", "--format", "latex"]);
    assert_eq!((c1, c2), (0, 0));
    assert_eq!(a, b);
    assert!(a.contains("\\begin{align*}"));
    snapshot!("cli-derive-omniwheel-latex", a);
}

#[test]
fn a_user_file_derives_as_the_compiler_does() {
    // The fixture is compiled into this test binary by the derive; the CLI parses the file.
    let (code, out, err) = omni(&["derive", "tests/fixtures/sleigh.rs", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let cli: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    let compiled = omni::report::json(&[
        <crate::sleigh_fixture::Sleigh as omni::NonholonomicModel>::equations(),
    ]);
    assert_eq!(cli, compiled);
    let (code, out, _) = omni(&["derive", "tests/fixtures/sleigh.rs", "--model", "Sleigh"]);
    assert_eq!(code, 0);
    assert!(out.starts_with("model sleigh (Sleigh)"));
}

#[test]
fn a_bad_file_reports_file_line_and_column() {
    let (code, out, err) = omni(&["derive", "tests/fixtures/bad.rs"]);
    assert_eq!(code, 1);
    assert!(out.is_empty());
    assert!(
        err.contains("error: unknown symbol `J` in the kinetic energy"),
        "{err}"
    );
    assert!(err.contains("--> tests/fixtures/bad.rs:8:50"), "{err}");
}

#[test]
fn unknown_model_and_missing_selection() {
    let (code, _, err) = omni(&["derive", "no-such-model"]);
    assert_eq!(code, 2);
    assert!(err.contains("neither a built-in model"), "{err}");
    let (code, _, err) = omni(&["derive", "tests/fixtures/sleigh.rs", "--model", "Other"]);
    assert_eq!(code, 1);
    assert!(err.contains("no model named `Other`"), "{err}");
}

#[test]
fn linearize_json_and_errors() {
    let (code, out, err) = omni(&[
        "linearize",
        "omniwheel-friction",
        "--at",
        "nu1=0, nu2=v, nu3=0",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    let keys: Vec<&str> = v
        .as_object()
        .expect("object")
        .keys()
        .map(|k| k.as_str())
        .collect();
    assert_eq!(&keys[..4], &["model", "point", "jacobian", "charpoly"]);
    assert_eq!(v["point"][1], "v");
    assert_eq!(v["variable"], "mu");
    assert_eq!(v["zero_roots"], 1);
    assert_eq!(v["conditions"][0]["text"], "v > 0");
    assert_eq!(v["jacobian"][0][2], "(v - Delta*c)/Lambda");
    snapshot!("cli-linearize-omniwheel-friction-json", out);
    let (code, _, err) = omni(&[
        "linearize",
        "omniwheel-friction",
        "--at",
        "nu1=1, nu2=v, nu3=0",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("not a steady motion"), "{err}");
}

#[test]
fn steady_json_and_errors() {
    let (code, out, err) = omni(&[
        "steady",
        "omniwheel-controlled",
        "--unknowns",
        "nu1=p, nu2=r, nu3=Lambda*omega",
        "--given",
        "u3=-rho*u1",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    let fams = v["families"].as_array().expect("families");
    assert_eq!(fams.len(), 2);
    assert_eq!(fams[0]["solved"]["omega"], "0");
    assert_eq!(
        fams[0]["conditions"][0]["text"],
        "-rho*u2 + 4*Lambda*sigma^2 > 0"
    );
    assert_eq!(fams[0]["conditions"][0]["status"], "needed");
    assert_eq!(v["point"][2], "Lambda*omega");
    assert_eq!(v["unknowns"][0], "p");
    assert_eq!(fams[1]["curve"]["input"], "u2");
    assert_eq!(fams[1]["curve"]["folds"][0]["opens"], "larger");
    snapshot!("cli-steady-omniwheel-controlled-json", out);
    // The same on a user's file: the fixture sleigh's steady motions are v = const, ω = 0.
    let (code, out, err) = omni(&["steady", "tests/fixtures/sleigh.rs"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("family 1"), "{out}");
    // R = M₁M₂ − M₀M₃ = Δ₂ of the rotary family collected in ω (u₁ = 0): fω² + g.
    let (code, out, err) = omni(&[
        "steady",
        "omniwheel-controlled",
        "--unknowns",
        "nu1=p, nu2=r, nu3=Lambda*omega",
        "--given",
        "u3=-rho*u1, u1=0",
        "--collect",
        "omega",
    ]);
    assert_eq!(code, 0, "{err}");
    let rotary = out.split("family 2:").nth(1).expect("two families");
    let r = rotary
        .lines()
        .find(|l| l.trim_start().starts_with("Δ₂ = "))
        .expect("Δ₂");
    // Collected in ω, each coefficient with its common factor out.
    assert!(r.contains(")ω² + 2(3 + ρ²(4 + ρ² + 4σ²)"), "{r}");
    let (code, _, err) = omni(&["steady", "omniwheel-controlled", "--given", "zeta=1"]);
    assert_eq!(code, 1);
    assert!(err.contains("not a parameter or an input"), "{err}");
}

#[test]
fn steady_and_linearize_latex() {
    let (code, out, err) = omni(&[
        "steady",
        "omniwheel-controlled",
        "--unknowns",
        "nu1=p, nu2=r, nu3=Lambda*omega",
        "--given",
        "u3=-rho*u1",
        "--format",
        "latex",
    ]);
    assert_eq!(code, 0, "{err}");
    // The point, the given relation, and one block per family.
    assert_eq!(out.matches("\\begin{align*}").count(), 4);
    assert_eq!(out.matches("\\end{align*}").count(), 4);
    let balanced = |s: &str| s.matches('{').count() == s.matches('}').count();
    assert!(balanced(&out));
    assert!(
        out.contains("&-\\rho u_{2} + 4 \\Lambda \\sigma^{2} > 0"),
        "{out}"
    );
    snapshot!("cli-steady-omniwheel-controlled-latex", out);
    let (code, out, err) = omni(&[
        "linearize",
        "omniwheel-friction",
        "--at",
        "nu1=0, nu2=v, nu3=0",
        "--format",
        "latex",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("B &= \\begin{pmatrix}"), "{out}");
    assert!(balanced(&out));
}

#[test]
fn hopf_json_text_and_errors() {
    let args = [
        "hopf",
        "omniwheel-controlled",
        "--unknowns",
        "nu1=p, nu2=r, nu3=Lambda*omega",
        "--given",
        "u3=-rho*u1, u1=0",
        "--params",
        "lambda=1/10, Lambda=1, rho=2, sigma=1/5",
        "--exact",
    ];
    let mut json_args = args.to_vec();
    json_args.extend(["--format", "json"]);
    let (code, out, err) = omni(&json_args);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    assert_eq!(v["family"], 2);
    assert_eq!(v["parameter"], "omega");
    let kinds: Vec<&str> = v["critical_points"]
        .as_array()
        .expect("critical points")
        .iter()
        .map(|c| c["kind"].as_str().expect("kind"))
        .collect();
    assert_eq!(kinds, ["pair_sum_zero", "not_on_family", "pair_sum_zero"]);
    let stable: Vec<bool> = v["intervals"]
        .as_array()
        .expect("intervals")
        .iter()
        .map(|i| i["asymptotically_stable"].as_bool().expect("flag"))
        .collect();
    assert_eq!(stable, [false, true, true, false]);
    let h = &v["hopf_points"][1];
    let l1: f64 = h["l1"].as_str().expect("l1").parse().expect("a number");
    assert!(l1 > 0.0 && h["subcritical"] == true);
    assert!(h["l1_exact"]
        .as_str()
        .expect("enclosure")
        .starts_with("[3.0583997313"));
    assert!(v["normalization"]
        .as_str()
        .expect("normalization")
        .contains("<q,q> = 1"));
    // Text: the same facts for a reader.
    let (code, text, err) = omni(&args);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("critical values of omega") && text.contains("l₁: 3.058399731366e-5"));
    // LaTeX: the words are escaped (`_` in the kinds).
    let mut latex_args = args.to_vec();
    latex_args.extend(["--format", "latex"]);
    let (code, latex, err) = omni(&latex_args);
    assert_eq!(code, 0, "{err}");
    assert!(latex.contains("\\text{pair\\_sum\\_zero}"), "{latex}");
    // Errors: an unknown parameter, a model without a curve, a family out of range.
    let (code, _, err) = omni(&["hopf", "omniwheel-controlled", "--params", "bogus=1"]);
    assert_ne!(code, 0);
    assert!(err.contains("`bogus` is not a symbol"), "{err}");
    let (code, _, err) = omni(&["hopf", "omniwheel", "--params", "lambda=1/10"]);
    assert_ne!(code, 0);
    assert!(err.contains("no family is a curve"), "{err}");
    let mut far = args.to_vec();
    far.extend(["--family", "9"]);
    let (code, _, err) = omni(&far);
    assert_ne!(code, 0);
    assert!(err.contains("there are 2 families"), "{err}");
}
