//! `omni verify`: the claims format and its located errors, the comparison logic (each kind,
//! and each kind of difference the edit search must find), the paper's report pinned by a
//! snapshot, and the command line.

use crate::common::omni;
use crate::common::snapshot;
use omni::verify::claims::{parse, Comparison};
use omni::verify::{builtin_model, verify, Check, Report, Verdict};

/// A claims file of one claim on a built-in model.
fn one(model: &str, select: &str, printed: &str, compare: &str, extra: &str) -> Check {
    let text = format!(
        "paper: test\nsource: none\ndefine: A3 = 1 + (2*sigma^2 + rho^2)*lambda^2\n\n\
         claim T.1\nsection: 1\nwords: a test\nmodel: {model}\nselect: {select}\n\
         printed: {printed}\ncompare: {compare}\n{extra}"
    );
    let file = parse("test.claims", &text).unwrap_or_else(|e| panic!("{e}"));
    let mut r: Report = verify(&file, &builtin_model);
    r.checks.remove(0)
}

#[test]
fn equal_agrees_and_a_flipped_sign_is_found() {
    let c = one(
        "omniwheel",
        "rhs",
        "[nu2*nu3/Lambda, -nu1*nu3/Lambda, 0]",
        "equal",
        "",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    let c = one(
        "omniwheel",
        "rhs",
        "[nu2*nu3/Lambda, nu1*nu3/Lambda, 0]",
        "equal",
        "",
    );
    assert_eq!(c.verdict, Verdict::Differs);
    let k = c.correction.expect("a sign edit");
    assert_eq!(k.text, "[nu2*nu3/Lambda, -nu1*nu3/Lambda, 0]", "{}", k.edit);
}

#[test]
fn a_missing_factor_is_found() {
    // Λ⁻¹ dropped from the first entry.
    let c = one(
        "omniwheel",
        "rhs",
        "[nu2*nu3, -nu1*nu3/Lambda, 0]",
        "equal",
        "",
    );
    assert_eq!(c.verdict, Verdict::Differs);
    let k = c.correction.expect("a factor edit");
    assert!(k.edit.contains("Lambda^(-1)"), "{}", k.edit);
    // An extra factor: M in the second entry.
    let c = one(
        "omniwheel",
        "rhs",
        "[nu2*nu3/Lambda, -M*nu1*nu3/Lambda, 0]",
        "equal",
        "",
    );
    let k = c.correction.expect("a removal");
    assert!(k.edit.contains("extra factor `M`"), "{}", k.edit);
}

#[test]
fn a_wrong_exponent_is_found() {
    let c = one(
        "omniwheel",
        "mass_matrix",
        "[[1 + lambda^2, 0, -rho*lambda^2], [0, 1 + 2*lambda^3, 0], [-rho*lambda^2, 0, A3]]",
        "equal",
        "",
    );
    assert_eq!(c.verdict, Verdict::Differs);
    let k = c.correction.expect("an exponent edit");
    assert!(k.edit.contains("exponent 3 → 2"), "{}", k.edit);
}

#[test]
fn swapped_entries_are_found() {
    let c = one(
        "omniwheel",
        "rhs",
        "[-nu1*nu3/Lambda, nu2*nu3/Lambda, 0]",
        "equal",
        "",
    );
    let k = c.correction.expect("a swap");
    assert_eq!(k.edit, "entries 1 and 2 swapped");
}

#[test]
fn equal_up_to_a_positive_factor() {
    // 2MR² times the mass-matrix minor is the minor up to a positive factor; −1 times it is not.
    let minor = "(1 + lambda^2)*A3 - rho^2*lambda^4";
    let c = one(
        "omniwheel",
        "mass_matrix.minor(1, 3)",
        &format!("2*M*R^2*({minor})"),
        "equal up to a positive factor",
        "",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    let c = one(
        "omniwheel",
        "mass_matrix.minor(1, 3)",
        &format!("2*M*R^2*({minor})"),
        "equal",
        "",
    );
    assert_eq!(c.verdict, Verdict::Differs);
    let c = one(
        "omniwheel",
        "mass_matrix.minor(1, 3)",
        &format!("-({minor})"),
        "equal up to a positive factor",
        "",
    );
    assert_eq!(c.verdict, Verdict::Differs);
    // A factor of unknown sign (ρ is real in this model) is not accepted …
    let c = one(
        "omniwheel",
        "mass_matrix.minor(1, 3)",
        &format!("rho*({minor})"),
        "equal up to a positive factor",
        "",
    );
    assert_eq!(c.verdict, Verdict::Differs);
    // … unless the claim assumes it.
    let c = one(
        "omniwheel",
        "mass_matrix.minor(1, 3)",
        &format!("rho*({minor})"),
        "equal up to a positive factor",
        "assume: rho positive\n",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
}

#[test]
fn equal_after_a_substitution() {
    let c = one(
        "omniwheel",
        "xi_nu",
        "[nu2 + sigma*Lambda*dot(theta), -nu1 + rho*Lambda*dot(theta), -nu2 + sigma*Lambda*dot(theta)]",
        "equal after substitution (dot(theta) = nu3/Lambda)",
        "",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    // Without the substitution the same entries differ.
    let c = one(
        "omniwheel",
        "xi_nu",
        "[nu2 + sigma*Lambda*dot(theta), -nu1 + rho*Lambda*dot(theta), -nu2 + sigma*Lambda*dot(theta)]",
        "equal",
        "",
    );
    assert_eq!(c.verdict, Verdict::Differs);
}

#[test]
fn signs_are_proved_or_refuted() {
    let c = one(
        "omniwheel",
        "mass_matrix.minor(1, 3)",
        "(1 + lambda^2)*A3 - rho^2*lambda^4",
        "positive",
        "",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    // The (1, 3) entry −ρλ² takes both signs: a counterexample at an exact point.
    let c = one(
        "omniwheel",
        "mass_matrix.entries(3)",
        "[-rho*lambda^2]",
        "positive",
        "",
    );
    assert_eq!(c.verdict, Verdict::Differs, "{}", c.evidence);
    assert!(c.evidence.contains("at the exact point"), "{}", c.evidence);
}

/// A stability claim (no printed formula) on a built-in model.
fn stability(model: &str, at: &str, compare: &str) -> Check {
    let text = format!(
        "paper: test\nsource: none\n\nclaim T.1\nsection: 1\nwords: a test\nmodel: {model}\n\
         select: linearization({at}).stability\ncompare: {compare}\n"
    );
    let file = parse("test.claims", &text).unwrap_or_else(|e| panic!("{e}"));
    verify(&file, &builtin_model).checks.remove(0)
}

#[test]
fn asymptotic_stability_is_decided_from_the_linearization() {
    let c = stability(
        "regular-triangle",
        "nu1 = 0, nu2 = v, nu3 = 0",
        "globally asymptotically stable",
    );
    assert_eq!(c.verdict, Verdict::Differs, "{}", c.evidence);
    assert!(c.evidence.contains("Jordan block"), "{}", c.evidence);
    // Two zero roots from the plane of rectilinear motions: never asymptotically stable.
    let c = stability(
        "omniwheel",
        "nu1 = 0, nu2 = v, nu3 = 0",
        "asymptotically stable",
    );
    assert_eq!(c.verdict, Verdict::Differs, "{}", c.evidence);
    assert!(c.evidence.contains("manifold"), "{}", c.evidence);
    // Rest with friction on the axles: every root proved in the left half-plane.
    let rest = "nu1 = 0, nu2 = 0, nu3 = 0";
    let c = stability("regular-triangle-friction", rest, "asymptotically stable");
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    // ... which the linearization cannot lift to a global claim.
    let c = stability(
        "regular-triangle-friction",
        rest,
        "globally asymptotically stable",
    );
    assert_eq!(c.verdict, Verdict::Unverifiable, "{}", c.evidence);
    // A condition the signs leave open (the sign of v) decides nothing.
    let c = stability(
        "omniwheel-friction",
        "nu1 = 0, nu2 = v, nu3 = 0",
        "asymptotically stable",
    );
    assert_ne!(c.verdict, Verdict::Agrees, "{}", c.evidence);
}

#[test]
fn the_claims_format_reports_file_and_line() {
    let cases = [
        ("paper: x\nclaim A\nsection: 1\nwords: w\nmodel: omniwheel\nselect: rhs\nprinted: [a, b\ncompare: equal\n", 7, "brackets"),
        ("paper: x\nclaim A\nsection: 1\nwords: w\ncolour: red\n", 5, "unknown key `colour`"),
        ("paper: x\nclaim A\nsection: 1\nwords: w\nmodel: omniwheel\nselect: rhs\nprinted: 1\ncompare: roughly\n", 8, "unknown comparison"),
        ("paper: x\nclaim A\nsection: 1\nwords: w\nmodel: omniwheel\nprinted: 1\ncompare: equal\n", 2, "has no `select`"),
        ("paper: x\nclaim A\nsection: 1\nsection: 2\n", 4, "given twice"),
        ("paper: x\nclaim A\nsection: 1\nwords: w\nsymbols: k maybe\n", 5, "not a sign"),
        ("just text\n", 1, "neither"),
    ];
    for (text, line, what) in cases {
        let e = parse("bad.claims", text).expect_err(text);
        assert_eq!(e.line, line, "{e}");
        assert!(
            e.to_string().starts_with(&format!("bad.claims:{line}: ")),
            "{e}"
        );
        assert!(e.message.contains(what), "{e}");
    }
}

#[test]
fn continuation_lines_join() {
    let f = parse(
        "c",
        "paper: p\nclaim A\nsection: 1\nwords: one\n  two\nmodel: omniwheel\nselect: rhs\nprinted: 0\ncompare: equal\n",
    )
    .expect("parses");
    assert_eq!(f.claims[0].words, "one two");
    assert_eq!(f.claims[0].compare, Comparison::Equal);
}

fn paper() -> &'static Report {
    static R: std::sync::OnceLock<Report> = std::sync::OnceLock::new();
    R.get_or_init(|| omni::verify::verify_paper().expect("the paper's claims parse"))
}

fn verdict(id: &str) -> &'static Check {
    paper()
        .checks
        .iter()
        .find(|c| c.claim.id == id)
        .unwrap_or_else(|| panic!("no claim {id}"))
}

#[test]
fn every_issue_id_is_listed_and_every_printed_formula_parses() {
    let ids = [
        "S1.constraints-eq1",
        "S1.holonomic-sum",
        "S1.kinetic-energy",
        "S1.nu3-definition",
        "S1.Xi",
        "S1.P",
        "S1.brackets",
        "S1.bracket-L",
        "S1.A",
        "S1.eq3",
        "S1.integrals",
        "S1.measure",
        "S1.projection",
        "S1.ellipses",
        "S1.free-stability",
        "S1.regular-triangle",
        "S2.v-Qxi",
        "S2.eq4",
        "S2.steady",
        "S2.B",
        "S2.cubic",
        "S2.leading-positive",
        "S2.c0",
        "S2.eq5",
        "S2.small-friction",
        "S2.c-infinity",
        "S3.eq6",
        "S3.rectilinear",
        "S3.rotary",
        "S3.rectilinear-stability",
        "S3.parabola-opens",
        "S3.vertex-omega0",
        "S3.vertex-u2",
        "S3.M3-positive",
        "S3.M2-positive",
        "S3.M1-positive",
        "S3.M0",
        "S3.sign-change",
        "S3.R-domain",
        "S3.eq7",
        "S3.lambda-max",
        "S3.L1-Lambda",
        "S3.L1-positive",
        "S3.domains",
        "Fig2",
        "Fig3",
        "Fig4",
    ];
    for id in ids {
        verdict(id);
    }
    // An unverifiable verdict is only ever the one the file declares (never a selector or a
    // transcription that fails).
    for c in &paper().checks {
        if c.verdict == Verdict::Unverifiable {
            assert_eq!(
                c.claim.compare,
                Comparison::Unverifiable,
                "{}: {}",
                c.claim.id,
                c.evidence
            );
        }
    }
}

#[test]
fn the_known_slips_are_found_with_their_corrections() {
    // Each differs, the search finds the edit that makes the print agree, and the corrected
    // formula is, exactly, the one written here by hand from the mathematics (arranged
    // otherwise than the print, so that the comparison is of values): the edit's words and
    // the corrected value are both checked in full.
    let s2 = "rho^2 + 2*sigma^2";
    let vertex = format!("-rho*u1/(2*Lambda*({s2}))");
    // (claim, the edit in words, the corrected entries, the corrected definitions)
    type Slip<'a> = (&'a str, &'a str, Vec<String>, &'a [(&'a str, &'a str)]);
    let cases: [Slip; 11] = [
        (
            "S1.constraints-eq1",
            "a minus before `nu1`",
            vec![
                "delta1*dot(theta) + nu2".into(),
                "(delta2 - Delta)*dot(theta) - nu1".into(),
                "delta1*dot(theta) - nu2".into(),
            ],
            &[],
        ),
        (
            "S1.kinetic-energy",
            "the exponent 2 added to `dot(chi3)`",
            vec!["M/2*dot(x)^2 + M/2*dot(y)^2 + I_S/2*dot(theta)^2 \
                  + J/2*dot(chi1)^2 + J/2*dot(chi2)^2 + J/2*dot(chi3)^2"
                .into()],
            &[],
        ),
        (
            "S1.nu3-definition",
            "`theta` → `dot(theta)` (a lost dot)",
            vec![
                "(cos(theta)*dot(x) + sin(theta)*dot(y))/R".into(),
                "(cos(theta)*dot(y) - sin(theta)*dot(x))/R".into(),
                "Lambda*dot(theta)".into(),
            ],
            &[],
        ),
        (
            "S1.projection",
            "a minus before `kappa*A3`",
            vec![
                "A2*dot(nu2) + (A3*nu3 - k)*nu3/(Lambda*kappa*A3)".into(),
                "(A1/kappa - kappa*A3)*dot(nu3) - nu2*nu3/Lambda".into(),
            ],
            &[],
        ),
        (
            "S2.B",
            "a missing factor Lambda^(-1) in the term `v`",
            ["-c", "0", "(v - c*Delta)/Lambda", "0", "0", "0"]
                .into_iter()
                .chain(["-c*Delta/Lambda", "0", "-c*(Delta/Lambda)^2"])
                .map(String::from)
                .collect(),
            &[],
        ),
        (
            "S2.cubic",
            "`v` read as `v*Lambda^(-1)` throughout",
            vec!["(A1*A3 - kappa^2*A3^2)*mu^3 + c*Delta*v/Lambda^2*mu \
                  + (c*(Delta^2*A1/Lambda^2 + A3 + 2*Delta*kappa*A3/Lambda) - kappa*A3*v/Lambda)*mu^2"
                .into()],
            &[],
        ),
        (
            "S2.eq5",
            "a missing factor Lambda in the term \
             `c*(Delta^2*Lambda^(-2)*A1 + A3 + 2*Delta*Lambda^(-1)*kappa*A3)/(kappa*A3)`",
            vec![
                "c*(Delta^2*A1/Lambda + Lambda*A3 + 2*Delta*kappa*A3)/(kappa*A3) - v".into(),
                "c*Delta*v/Lambda".into(),
            ],
            &[],
        ),
        (
            "S3.eq6",
            "the exponent -1 → -2",
            vec![
                "u1 - nu1 + rho*nu3 + nu2*nu3/Lambda".into(),
                "u2 - 2*nu2 - nu1*nu3/Lambda".into(),
                "u3 + rho*nu1 - (rho^2 + 2*sigma^2)*nu3".into(),
            ],
            &[("K", "M*R^2*b*c^(-2)")],
        ),
        (
            "S3.vertex-omega0",
            "a missing factor Lambda^(-1)",
            vec![vertex.clone()],
            &[],
        ),
        (
            "S3.vertex-u2",
            "the number 2 → 4",
            vec![format!("4*Lambda*sigma^2/rho - rho*u1^2/(4*Lambda*({s2}))")],
            &[],
        ),
        (
            "S3.sign-change",
            "a missing factor Lambda^(-1)",
            vec!["0".into(), vertex],
            &[],
        ),
    ];
    let file = parse(omni::verify::PAPER_CLAIMS_NAME, omni::verify::PAPER_CLAIMS)
        .expect("the paper's claims parse");
    for (id, edit, expected, changed) in cases {
        let c = verdict(id);
        assert_eq!(c.verdict, Verdict::Differs, "{id}: {}", c.evidence);
        let k = c
            .correction
            .as_ref()
            .unwrap_or_else(|| panic!("{id}: no correction"));
        assert_eq!(k.edit, edit, "{id}");
        // The file's abbreviations, then the claim's own (`where:`), with the corrected ones.
        let defs: Vec<(String, String)> = file
            .defines
            .iter()
            .chain(&c.claim.definitions)
            .map(|d| {
                let value = changed
                    .iter()
                    .find(|(n, _)| *n == d.name)
                    .map_or(d.value.clone(), |(_, v)| (*v).to_string());
                (d.name.clone(), value)
            })
            .collect();
        let want = omni::verify::compare::parse_entries(&c.symbols, &defs, &expected)
            .unwrap_or_else(|e| panic!("{id}: the expected form: {e}"));
        let got: Vec<_> = k
            .value
            .as_ref()
            .unwrap_or_else(|| panic!("{id}: no corrected value"))
            .entries()
            .into_iter()
            .cloned()
            .collect();
        assert_eq!(
            got, want,
            "{id}: the corrected value is not the expected form"
        );
        for (name, value) in changed {
            assert!(
                k.text.ends_with(&format!(" where {name} = {value}")),
                "{id}: {}",
                k.text
            );
        }
    }
    // On the plane ν₁ = 0 the first printed equation holds and the second does not.
    assert!(
        verdict("S1.projection")
            .evidence
            .starts_with("equations 2 are not identities"),
        "{}",
        verdict("S1.projection").evidence
    );
    // M₁ > 0 is refuted at an exact point of the family.
    assert_eq!(verdict("S3.M1-positive").verdict, Verdict::Differs);
    for id in [
        "S1.A",
        "S1.eq3",
        "S1.integrals",
        "S1.measure",
        "S2.eq4",
        "S2.leading-positive",
        "S2.c0",
        "S2.small-friction",
        "S2.c-infinity",
        "S3.M3-positive",
        "S3.M2-positive",
        "S3.M0",
        "S3.eq7",
        "S3.f-cubic",
        "S3.rotary",
        "S3.parabola-opens",
    ] {
        assert_eq!(
            verdict(id).verdict,
            Verdict::Agrees,
            "{id}: {}",
            verdict(id).evidence
        );
    }
}

#[test]
fn the_paper_report_json() {
    let v = omni::verify::report::json(paper());
    let text = serde_json::to_string_pretty(&v).expect("serializes");
    let keys: Vec<&str> = v["checks"][0]
        .as_object()
        .expect("object")
        .keys()
        .map(|k| k.as_str())
        .collect();
    assert_eq!(
        keys,
        [
            "id",
            "section",
            "claim",
            "printed",
            "derived",
            "verdict",
            "correction",
            "evidence"
        ]
    );
    snapshot!("verify-report-json", text);
}

#[test]
fn cli_verify_json_is_the_report() {
    let dir = std::env::temp_dir().join(format!("omni-verify-cli-{}", std::process::id()));
    let d = dir.to_str().expect("UTF-8 path");
    let (code, out, err) = omni(&["verify", "--format", "json", "--out", d]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v, omni::verify::report::json(paper()));
    let written = std::fs::read_to_string(dir.join("report.json")).expect("report.json");
    assert_eq!(written, out);
    let md = std::fs::read_to_string(dir.join("report.md")).expect("report.md");
    assert_eq!(md, omni::verify::report::markdown(paper()));
    // JSON is for programs: neither the page nor the figures are made.
    for f in ["report.html", "fig2.svg", "fig3.svg", "fig4.svg"] {
        assert!(!dir.join(f).exists(), "{f} not written with --format json");
    }
    let (code, table, err) = omni(&["verify", "--out", d]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(table, omni::verify::report::text(paper()));
    // The page: every claim as a section, formulas as MathML (balanced, no <merror>), no
    // LaTeX outside the quotations of the source text, no script, nothing fetched, and the
    // three figures inline (their files written beside it).
    let html = std::fs::read_to_string(dir.join("report.html")).expect("report.html");
    assert_eq!(
        html.matches("<section id=\"").count(),
        paper().checks.len() + 1,
        "one section per claim and one for the figures"
    );
    assert!(html.matches("<math").count() > 50);
    assert_eq!(
        html.matches("<math").count(),
        html.matches("</math>").count()
    );
    assert!(!html.contains("<merror") && !html.contains("<script"));
    assert!(!html.contains("src=\"http") && !html.contains("href=\"http"));
    for line in html.lines().filter(|l| !l.contains("class=\"source\"")) {
        for cmd in ["\\frac", "\\nu", "\\lambda", "\\begin", "$$"] {
            assert!(!line.contains(cmd), "raw LaTeX `{cmd}` in {line}");
        }
    }
    assert_eq!(html.matches("<svg").count(), 3, "fig2, fig3, fig4 inline");
    assert!(!html.contains("<?xml"));
    for f in [
        "fig2.svg", "fig2.png", "fig3.svg", "fig3.png", "fig4.svg", "fig4.png",
    ] {
        assert!(dir.join(f).exists(), "{f} written beside the report");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cli_verify_reports_a_malformed_claims_file_with_its_line() {
    let dir = std::env::temp_dir().join(format!("omni-verify-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let file = dir.join("bad.claims");
    std::fs::write(
        &file,
        "paper: p\nclaim A\nsection: 1\nwords: w\nmodel: omniwheel\nselect: rhs\nprinted: [1, 2\n",
    )
    .expect("write");
    let f = file.to_str().expect("UTF-8");
    let (code, out, err) = omni(&[
        "verify",
        "--claims",
        f,
        "--out",
        dir.to_str().expect("UTF-8"),
    ]);
    assert_eq!(code, 1);
    assert!(out.is_empty());
    assert_eq!(
        err.trim_end(),
        format!("error: {f}:7: the brackets of the printed value do not balance")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cli_verify_a_users_claims_file_on_their_own_model() {
    // The README's worked example: the sleigh's A agrees, its F has a deliberate slip that the
    // search corrects, and the straight motion is stable for v > 0.
    let dir = std::env::temp_dir().join(format!("omni-verify-sleigh-{}", std::process::id()));
    let d = dir.to_str().expect("UTF-8 path");
    let (code, out, err) = omni(&[
        "verify",
        "--claims",
        "claims/sleigh-example.claims",
        "--format",
        "json",
        "--out",
        d,
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let verdicts: Vec<(&str, &str)> = v["checks"]
        .as_array()
        .expect("checks")
        .iter()
        .map(|c| {
            (
                c["id"].as_str().expect("id"),
                c["verdict"].as_str().expect("verdict"),
            )
        })
        .collect();
    assert_eq!(
        verdicts,
        [
            ("Sleigh.A", "agrees"),
            ("Sleigh.F", "differs"),
            ("Sleigh.stability", "agrees")
        ]
    );
    assert_eq!(v["checks"][1]["correction"], "[m*a*omega^2, -m*a*v*omega]");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn committed_paper_md_is_current() {
    // docs/paper.md is the paper's report with the hand-written notes of docs/paper-notes.md:
    // a change of a verdict, a derived form, a correction or a note shows here.
    let dir = env!("CARGO_MANIFEST_DIR");
    let notes = std::fs::read_to_string(format!("{dir}/docs/paper-notes.md")).expect("notes");
    let fresh = omni::verify::report::paper_markdown(paper(), &notes);
    let path = format!("{dir}/docs/paper.md");
    if std::env::var_os("OMNI_UPDATE_PAPER").is_some() {
        std::fs::write(&path, &fresh).expect("write docs/paper.md");
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == fresh,
        "docs/paper.md is not the current report: rerun with OMNI_UPDATE_PAPER=1 and read the \
         diff"
    );
    // Every claim has its row, and the notes are marked as hand-written.
    for c in &paper().checks {
        assert!(
            fresh.contains(&format!("| **{}**: ", c.claim.id)),
            "{}",
            c.claim.id
        );
    }
    assert_eq!(
        fresh.matches("(hand-written, not generated)").count(),
        notes.matches("<!-- part ").count(),
        "each part of the notes under a hand-written heading"
    );
}

#[test]
fn paper_markdown_keeps_notes_apart_from_the_verdicts() {
    // A note under a section key follows that section's table; one under another key comes
    // after the sections; the preamble comes before the first table.
    let r = paper();
    let md = omni::verify::report::paper_markdown(
        r,
        "Preamble line.\n<!-- part 2: friction -->\nA note on two.\n<!-- part extra: Extra -->\nLast.\n",
    );
    let at = |s: &str| md.find(s).unwrap_or_else(|| panic!("{s} missing"));
    assert!(at("Preamble line.") < at("## §1\n"));
    assert!(at("## §2, friction") < at("A note on two."));
    assert!(at("A note on two.") < at("## §3"));
    assert!(at("## Extra (hand-written, not generated)") > at("## §3"));
    assert!(at("Last.") > at("## Extra"));
    // A pipe in a cell is escaped (the measure's |ν₃| in the words).
    assert!(!md.contains("/|ν₃|"), "unescaped pipe");
}

/// A claims file of one claim, the printed value optional.
fn claim(model: &str, select: &str, printed: Option<&str>, compare: &str, extra: &str) -> Check {
    let printed = printed.map_or(String::new(), |p| format!("printed: {p}\n"));
    let text = format!(
        "paper: test\nsource: none\n\nclaim T.1\nsection: 1\nwords: a test\nmodel: {model}\n\
         select: {select}\n{printed}compare: {compare}\n{extra}"
    );
    let file = parse("test.claims", &text).unwrap_or_else(|e| panic!("{e}"));
    verify(&file, &builtin_model).checks.remove(0)
}

fn derived(c: &Check) -> String {
    omni::verify::report::derived_ascii(c).unwrap_or_default()
}

#[test]
fn point_velocity_comes_from_the_kinematics() {
    // Q at (0, −Δ) from S: v_Qξ/R = ν₁ + Δν₃/Λ, v_Qη/R = ν₂.
    let c = claim(
        "omniwheel",
        "point_velocity(0, -Delta)",
        Some("[nu1 + Delta*Lambda^(-1)*nu3, nu2]"),
        "equal",
        "symbols: Delta positive\n",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    // At S itself the velocity is v_S/R = (ν₁, ν₂); a wrong side of Q is found.
    let c = claim(
        "omniwheel",
        "point_velocity(0, 0)",
        Some("[nu1, nu2]"),
        "equal",
        "",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    let c = claim(
        "omniwheel",
        "point_velocity(0, -Delta).entries(1)",
        Some("[nu1 - Delta*Lambda^(-1)*nu3]"),
        "equal",
        "symbols: Delta positive\n",
    );
    assert_eq!(c.verdict, Verdict::Differs, "{}", c.evidence);
}

#[test]
fn wheel_rows_agree_with_xi_up_to_a_sign_per_row() {
    let select = "wheel_rows(delta1, -Delta, 0, 1; 0, delta2 - Delta, 1, 0; -delta1, -Delta, 0, 1)";
    let extra = "symbols: delta1 positive, delta2 positive, Delta positive\n";
    let cmp = "equal up to a sign per row after substitution (delta1 = Lambda*sigma, delta2 = Lambda*rho + Delta)";
    let c = claim(
        "omniwheel",
        select,
        Some("[[0, 1, sigma], [-1, 0, rho], [0, -1, sigma]]"),
        cmp,
        extra,
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    assert!(c.evidence.contains("(+, −, −"), "{}", c.evidence);
    assert_eq!(
        derived(&c),
        "[[0, 1, delta1/Lambda], [1, 0, (-delta2 + Delta)/Lambda], [0, 1, -delta1/Lambda]]"
    );
    // Eq. (1)'s second row, χ̇₂ = ν₁ + (δ₂ − Δ)θ̇, is not a row of the geometry up to sign.
    let c = claim(
        "omniwheel",
        select,
        Some("[[0, 1, sigma], [1, 0, rho], [0, -1, sigma]]"),
        cmp,
        extra,
    );
    assert_eq!(c.verdict, Verdict::Differs, "{}", c.evidence);
    assert!(c.evidence.contains("rows 2 differ"), "{}", c.evidence);
}

#[test]
fn the_projected_integral_curves_are_concentric_ellipses() {
    let extra = "symbols: k real\nassume: rho positive\n";
    let c = claim(
        "omniwheel",
        "energy_on_level(linear = M*R^2*k; nu1)",
        None,
        "ellipses in (nu2, nu3) centred on (nu2 = 0)",
        extra,
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    assert!(
        c.evidence
            .contains("(nu2, nu3) = (0, k/(1 + lambda^2*rho^2 + 2*lambda^2*sigma^2))"),
        "{}",
        c.evidence
    );
    // The centre is not on ν₃ = 0.
    let c = claim(
        "omniwheel",
        "energy_on_level(linear = M*R^2*k; nu1)",
        None,
        "ellipses in (nu2, nu3) centred on (nu3 = 0)",
        extra,
    );
    assert_eq!(c.verdict, Verdict::Differs, "{}", c.evidence);
    // Without ρ > 0 the quadratic part (divided by ρ²) is not proved definite.
    let c = claim(
        "omniwheel",
        "energy_on_level(linear = M*R^2*k; nu1)",
        None,
        "ellipses in (nu2, nu3) centred on (nu2 = 0)",
        "symbols: k real\n",
    );
    assert_eq!(c.verdict, Verdict::Unverifiable, "{}", c.evidence);
}

const F_OF_EQ7: &str = "steady(nu1 = p, nu2 = r, nu3 = Lambda*omega; u3 = -rho*u1, u1 = 0).family(2).linearization.hurwitz(2).coefficient(omega, 2)";

#[test]
fn the_supremum_is_a_real_algebraic_number() {
    let select = format!("{F_OF_EQ7}.supremum_where_negative(lambda, rho, sigma)");
    let c = claim(
        "omniwheel-controlled",
        &select,
        Some("15/100"),
        "supremum below",
        "",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    // 3/2 − √2: the root of 4L² − 12L + 1, minimal.
    assert_eq!(derived(&c), "1 - 12*L + 4*L^2");
    assert!(
        c.evidence
            .contains("(minimal polynomial) in [0.0857864376, 0.0857864377]"),
        "{}",
        c.evidence
    );
    // Below 0.0858 but not below 0.0857.
    let c = claim(
        "omniwheel-controlled",
        &select,
        Some("858/10000"),
        "supremum below",
        "",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    let c = claim(
        "omniwheel-controlled",
        &select,
        Some("857/10000"),
        "supremum below",
        "",
    );
    assert_eq!(c.verdict, Verdict::Differs, "{}", c.evidence);
}

#[test]
fn the_lyapunov_scaling_in_lambda_is_exact() {
    let c = claim(
        "omniwheel-controlled",
        "lyapunov_scaling(Lambda)",
        None,
        "positive",
        "",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    assert_eq!(derived(&c), "1/Lambda^2");
    assert!(c.evidence.contains("L₁(Λ) = Λ^-2·L₁(1)"), "{}", c.evidence);
    // The friction term c(ν₁ + ΔΛ⁻¹ν₃) breaks the scaling: nothing is claimed.
    let c = claim(
        "omniwheel-friction",
        "lyapunov_scaling(Lambda)",
        None,
        "positive",
        "",
    );
    assert_eq!(c.verdict, Verdict::Unverifiable, "{}", c.evidence);
}

const ROTARY_U1_0: &str =
    "steady(nu1 = p, nu2 = r, nu3 = Lambda*omega; u3 = -rho*u1, u1 = 0).family(2)";

#[test]
fn the_sampling_certifies_each_sign_of_l1() {
    let select = format!("{ROTARY_U1_0}.lyapunov_sampling(6; lambda, rho, sigma; Lambda = 1)");
    let c = claim(
        "omniwheel-controlled",
        &select,
        None,
        "certified positive at every sample",
        "",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    // Points, inside, certified: every point inside certified.
    let d = derived(&c);
    let counts: Vec<i64> = d
        .trim_matches(|ch| ch == '[' || ch == ']')
        .split(", ")
        .map(|x| x.parse().expect("a count"))
        .collect();
    assert_eq!(counts[0], 6);
    assert!(counts[1] >= 4 && counts[2] == counts[1], "{d}");
}

#[test]
fn the_domains_are_classified_from_the_exact_conditions() {
    let select = format!("{ROTARY_U1_0}.domains(6; lambda, rho, sigma; Lambda = 1)");
    let c = claim("omniwheel-controlled", &select, None, "domains", "");
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    assert!(!c.evidence.contains("NOT proved"), "{}", c.evidence);
}

#[test]
fn the_hurwitz_pattern_needs_the_witness_to_show_it() {
    let fam = "steady(nu1 = p, nu2 = r, nu3 = Lambda*omega; u3 = -rho*u1).family(2)";
    // Fig. 3's parameters (domain II): ω₋ < ω₀ < 0 < ω₊, R < 0 outside.
    let c = claim(
        "omniwheel-controlled",
        &format!("{fam}.hurwitz_pattern(lambda = 1/10, Lambda = 1, rho = 2, sigma = 1/5, u1 = 4)"),
        None,
        "sign pattern",
        "",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    assert!(c.evidence.contains("proved > 0"), "{}", c.evidence);
    // λ = ρ = σ = 1 is in domain I (f > 0): R has no real root, the pattern is absent.
    let c = claim(
        "omniwheel-controlled",
        &format!("{fam}.hurwitz_pattern(lambda = 1, Lambda = 1, rho = 1, sigma = 1, u1 = 4)"),
        None,
        "sign pattern",
        "",
    );
    assert_eq!(c.verdict, Verdict::Differs, "{}", c.evidence);
}

#[test]
fn both_signs_and_substitution_segments() {
    let c = claim(
        "omniwheel-controlled",
        &format!("{F_OF_EQ7}.at(sigma = rho/2)"),
        None,
        "takes both signs",
        "",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    // A positive definite minor never takes both signs.
    let c = claim(
        "omniwheel-friction",
        "mass_matrix.minor(1, 3)",
        None,
        "takes both signs",
        "",
    );
    assert_eq!(c.verdict, Verdict::Differs, "{}", c.evidence);
    // `.at` and `.times`: ν̇ vanishes on ν₃ = 0; ν̇₁·Λ/ν₂ at ν₃ = 1 is A's inverse entry.
    let c = claim(
        "omniwheel",
        "rhs.at(nu3 = 0)",
        Some("[0, 0, 0]"),
        "equal",
        "",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    let c = claim(
        "omniwheel",
        "rhs.entries(1).times(Lambda/nu2).at(nu3 = 1)",
        Some("[1]"),
        "equal",
        "",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
}

/// The verifier cannot agree by accident: the print must have the derived shape, selector
/// indices are checked, witness values respect the declared signs, and sampling sizes and the
/// correction search are bounded.
#[test]
fn a_claim_cannot_agree_by_accident() {
    // The omniwheel's A, 3 × 3, and its nine entries printed as a vector; the three entries
    // of F printed as a 3 × 1 matrix; a scalar for a vector of one entry.
    let a = "[[1 + lambda^2, 0, -lambda^2*rho], [0, 1 + 2*lambda^2, 0], \
             [-lambda^2*rho, 0, 1 + lambda^2*(rho^2 + 2*sigma^2)]]";
    let c = one("omniwheel", "mass_matrix", a, "equal", "");
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    let flat = a
        .replace("[[", "[")
        .replace("]]", "]")
        .replace("], [", ", ");
    let c = one("omniwheel", "mass_matrix", &flat, "equal", "");
    assert_eq!(c.verdict, Verdict::Unverifiable, "{}", c.evidence);
    assert!(
        c.evidence
            .contains("the print is a vector of 9 entries and `mass_matrix` is a 3 × 3 matrix"),
        "{}",
        c.evidence
    );
    let c = one(
        "omniwheel",
        "rhs",
        "[[nu2*nu3/Lambda], [-nu1*nu3/Lambda], [0]]",
        "equal",
        "",
    );
    assert_eq!(c.verdict, Verdict::Unverifiable, "{}", c.evidence);
    let c = one(
        "omniwheel",
        "mass_matrix.entries(1)",
        "[1 + lambda^2]",
        "equal",
        "",
    );
    assert_eq!(c.verdict, Verdict::Agrees, "{}", c.evidence);
    let c = one(
        "omniwheel",
        "mass_matrix.entries(1)",
        "1 + lambda^2",
        "equal",
        "",
    );
    assert_eq!(
        c.verdict,
        Verdict::Unverifiable,
        "a scalar for a 1-vector: {}",
        c.evidence
    );
    // A minor with a repeated index, an index past the matrix, two indices for one family.
    for (select, expect) in [
        ("mass_matrix.minor(1, 1)", "the index 1 is given twice"),
        ("mass_matrix.minor(1, 4)", "`4` is not an index from 1 to 3"),
        (
            "steady(nu1 = p, nu2 = r, nu3 = Lambda*omega).family(1, 2)",
            "one index from 1 to",
        ),
    ] {
        let c = one("omniwheel", select, "0", "equal", "");
        assert_eq!(c.verdict, Verdict::Unverifiable, "{select}");
        assert!(c.evidence.contains(expect), "{select}: {}", c.evidence);
    }
}

#[test]
fn witness_points_and_samplings_stay_in_the_declared_domain() {
    let family = "steady(nu1 = p, nu2 = r, nu3 = Lambda*omega; u3 = -rho*u1).family(2)";
    let c = one(
        "omniwheel-controlled",
        &format!("{family}.hurwitz_pattern(lambda = -1/10, rho = 2, sigma = 1/5, Lambda = 1)"),
        "0",
        "equal",
        "",
    );
    assert_eq!(c.verdict, Verdict::Unverifiable);
    assert!(
        c.evidence
            .contains("`lambda = -1/10` is outside the declared sign of `lambda`"),
        "{}",
        c.evidence
    );
    for n in ["0", "10001", "18446744073709551616"] {
        let c = one(
            "omniwheel-controlled",
            &format!("{family}.lyapunov_sampling({n}; lambda, rho, sigma; Lambda = 1)"),
            "[1, 1, 1]",
            "equal",
            "",
        );
        assert_eq!(c.verdict, Verdict::Unverifiable, "{n}");
        assert!(
            c.evidence
                .contains("the number of points is from 1 to 10000"),
            "{n}: {}",
            c.evidence
        );
    }
}

/// A printed formula with hundreds of extra terms is decided (differs) and its correction
/// search stops at its bound, saying so.
#[test]
fn a_long_wrong_print_is_decided_within_the_search_bound() {
    let extra: Vec<String> = (1..=300).map(|k| format!("{k}*lambda^{k}")).collect();
    let printed = format!(
        "[nu2*nu3/Lambda + {}, -nu1*nu3/Lambda, 0]",
        extra.join(" + ")
    );
    let c = one("omniwheel", "rhs", &printed, "equal", "");
    assert_eq!(c.verdict, Verdict::Differs, "{}", c.evidence);
    assert!(c.correction.is_none());
    assert!(
        c.evidence.contains(&format!(
            "tried the first {} of its",
            omni::verify::CORRECTION_CANDIDATES
        )),
        "{}",
        c.evidence
    );
}

/// The claims fuzzer's finding: a printed integer near i64::MAX (6148914691236517204 in B of
/// the §2 vehicle) made the correction search's candidate 2N overflow (a panic in a debug
/// build, a wrapped number in release). The edits are checked: the claim differs, and the
/// corrections tried are only those that exist.
#[test]
fn a_printed_integer_near_the_machine_limit_has_no_overflowing_edit() {
    let printed = "[[-c, 6148914691236517204, v - c*Delta*Lambda^(-1)], [0, 0, 0], \
                   [-c*Delta*Lambda^(-1), 0, -c*Delta^2*Lambda^(-2)]]";
    let c = one(
        "omniwheel-friction",
        "linearization(nu1 = 0, nu2 = v, nu3 = 0).B",
        printed,
        "equal",
        "",
    );
    assert_eq!(c.verdict, Verdict::Differs, "{}", c.evidence);
    for big in [i64::MAX, i64::MAX / 2 + 1] {
        let c = one("omniwheel", "nonholonomic", &big.to_string(), "equal", "");
        assert_eq!(c.verdict, Verdict::Differs, "{big}: {}", c.evidence);
    }
}

/// The certified-sampling comparison fails on a sampling with a point whose sign was not
/// certified positive, and refuses a sampling with no point inside the domain.
#[test]
fn a_sampling_with_an_uncertified_sign_does_not_agree() {
    use omni::verify::claims::Shape;
    use omni::verify::compare::judge;
    use omni::verify::facts::{Fact, Sampling};
    let symbols = omni::core::algebra::Symbols::new();
    let sampling = |inside: usize, failures: Vec<String>| {
        Fact::Sampling(Sampling {
            points: 10,
            inside,
            positive: inside - failures.len().min(inside),
            failures,
            how: "a test sampling".into(),
        })
    };
    let counts = Shape::Vector(vec![]);
    let decide = |fact: &Fact| {
        judge(
            &Comparison::CertifiedPositive,
            &counts,
            None,
            &symbols,
            &symbols,
            None,
            Some(fact),
        )
    };
    let all = decide(&sampling(5, vec![])).expect("decided");
    assert!(all.holds, "{}", all.evidence);
    let one = decide(&sampling(5, vec!["lambda = 1/8".into()])).expect("decided");
    assert!(!one.holds, "{}", one.evidence);
    assert!(one
        .evidence
        .contains("not certified positive at 1 (first at lambda = 1/8)"));
    assert!(decide(&sampling(0, vec![])).is_err(), "no point inside");
}
