//! The claims-file reader and the verifier on arbitrary text: `claims::parse`, and, for a file
//! of at most three claims, `verify` against the built-in models. Never a panic or a hang; a
//! file that parses is verified twice with byte-identical reports (verdicts, evidence and
//! corrections are deterministic), and no claim of a file that names no model or selector
//! agrees.
#![no_main]

use libfuzzer_sys::fuzz_target;
use omni::verify::{builtin_model, claims, verify, Verdict};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if text.len() > 4096 {
        return;
    }
    let Ok(file) = claims::parse("fuzz.claims", text) else {
        return;
    };
    if file.claims.len() > 3 {
        return;
    }
    let report = verify(&file, &builtin_model);
    for check in &report.checks {
        let anchored = check.claim.model.is_some() && check.claim.select.is_some();
        assert!(
            anchored || check.verdict != Verdict::Agrees,
            "a claim without a model or selector agrees: {check:?}"
        );
    }
    let again = verify(&file, &builtin_model);
    assert_eq!(
        format!("{report:?}"),
        format!("{again:?}"),
        "two runs differ"
    );
});
