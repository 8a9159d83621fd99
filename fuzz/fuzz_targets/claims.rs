//! The claims-file reader and the verifier on arbitrary text: `claims::parse`, and, for a file
//! of at most three claims (samplings of at most 8 points), `verify` against the built-in
//! models. Never a panic or a hang; a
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
    // A sampling's cost is linear in its count (an exact analysis per point, at most
    // MAX_SAMPLES = 10 000 of them): counts above 8 are read but not verified, so that one
    // execution stays within seconds.
    let sampled = |s: &str| {
        ["sampling(", "domains("].iter().any(|key| {
            s.split(key).skip(1).any(|rest| {
                let count = rest.split(|c| c == ';' || c == ')').next().unwrap_or("");
                count.trim().parse::<u64>().map_or(true, |n| n > 8)
            })
        })
    };
    let heavy = file
        .claims
        .iter()
        .any(|c| c.select.as_deref().is_some_and(sampled));
    if file.claims.len() > 3 || heavy {
        return;
    }
    // Within a tenth of an analysis's budget on this thread (the samplings' threads keep
    // their own), so that an execution stays within seconds; a verification that runs out of
    // it is skipped (the same work runs out the same way the second time).
    let work = omni_core::algebra::budget::ANALYSIS / 10;
    let Ok(report) = omni_core::algebra::budget::within(work, || verify(&file, &builtin_model))
    else {
        return;
    };
    for check in &report.checks {
        let anchored = check.claim.model.is_some() && check.claim.select.is_some();
        assert!(
            anchored || check.verdict != Verdict::Agrees,
            "a claim without a model or selector agrees: {check:?}"
        );
    }
    let again = omni_core::algebra::budget::within(work, || verify(&file, &builtin_model))
        .expect("the same work as the first run");
    assert_eq!(
        format!("{report:?}"),
        format!("{again:?}"),
        "two runs differ"
    );
});
