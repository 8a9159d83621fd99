//! Command-line values on arbitrary text: the `--at`, `--given`/`--params` and `--unknowns`
//! strings of `omni linearize` and `omni steady`, on the built-in models. The fuzzer's input is
//! one selector byte (a built-in model and the analysis) and up to two lines (the point or unknowns, the
//! relations). Never a panic or a hang; and a point means one thing: the same assignments in
//! the reverse order give the same answer (both refused, or linearizations with the same
//! characteristic polynomial's degree and size, zero roots and verdict; steady motions in
//! both orders or in neither). A refusal for want of a method (`TooHard`, an implicit family,
//! an undecided sign) in either order is not compared: the pivots follow the order.
#![no_main]

use libfuzzer_sys::fuzz_target;
use omni_core::analysis::{linearization::linearize_given, steady::steady, AnalysisError};

/// A refusal for want of a method (a system the solver does not solve, a family it does not
/// linearize, a sign it cannot decide), which the order of the pivots may avoid: not a
/// difference of meaning.
fn beyond_methods<T>(r: &Result<T, AnalysisError>) -> bool {
    matches!(
        r,
        Err(AnalysisError::TooHard { .. }
            | AnalysisError::ImplicitFamily { .. }
            | AnalysisError::SignUnknown { .. }
            | AnalysisError::TooLarge(_))
    )
}

/// The work one analysis may do here: a tenth of an analysis's own budget
/// (`budget::ANALYSIS`), so that an execution stays within seconds in the instrumented build.
/// Running out of it ends the analysis as its own budget would (the same unwinding, from an
/// enclosing scope), and is a refusal for want of work, like `TooLarge`.
const FUZZ_WORK: u64 = omni_core::algebra::budget::ANALYSIS / 10;

/// The analysis within [`FUZZ_WORK`], a refusal for want of work as `TooLarge`.
fn bounded<T>(f: impl FnOnce() -> Result<T, AnalysisError>) -> Result<T, AnalysisError> {
    omni_core::algebra::budget::within(FUZZ_WORK, f)
        .unwrap_or_else(|e| Err(AnalysisError::TooLarge(e)))
}

/// The comma-separated assignments of `text` in reverse order (top-level commas only: a
/// comma inside parentheses stays).
fn reversed(text: &str) -> String {
    let mut parts = Vec::new();
    let (mut depth, mut start) = (0i32, 0);
    for (i, ch) in text.char_indices() {
        match ch {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&text[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&text[start..]);
    parts.reverse();
    parts.join(",")
}

/// `analysis` of the point and relations as written and reversed: both refused or the same
/// fingerprint, unless either is beyond the methods.
fn same_both_ways<T: PartialEq + std::fmt::Debug>(
    point: &str,
    given: &str,
    what: &str,
    analysis: impl Fn(&str, &str) -> Result<T, AnalysisError>,
) {
    let a = bounded(|| analysis(point, given));
    let b = bounded(|| analysis(&reversed(point), &reversed(given)));
    if beyond_methods(&a) || beyond_methods(&b) {
        return;
    }
    assert_eq!(a.is_ok(), b.is_ok(), "{what}: {a:?} against {b:?}");
    if let (Ok(a), Ok(b)) = (a, b) {
        assert_eq!(a, b, "{what} differs when the assignments are reversed");
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    if text.len() > 512 {
        return;
    }
    // Bits 0–2 and 4–7 pick a built-in, bit 3 the analysis.
    let models = omni::models::builtin();
    let index = usize::from((selector & 7) | ((selector >> 4) << 3)) % models.len();
    let eq = (models[index].equations)();
    let mut lines = text.splitn(2, '\n');
    let point = lines.next().unwrap_or("");
    let given = lines.next().unwrap_or("");
    if selector & 8 == 0 {
        same_both_ways(point, given, "a linearization", |at, given| {
            linearize_given(eq, at, given).map(|l| {
                (
                    l.charpoly.len(),
                    l.charpoly.degree(l.mu),
                    l.zero_roots,
                    l.kernel_dimension,
                    l.unstable,
                )
            })
        });
    } else {
        // The families are a decomposition of the solution set whose pivots follow the order
        // of the unknowns (solving ω = 0 for r where b ≠ 0, or for b where r ≠ 0), so their
        // number is not an invariant; that a solution exists, or the refusal, is.
        same_both_ways(point, given, "a steady motion", |unknowns, given| {
            steady(eq, unknowns, given).map(|s| s.families.is_empty())
        });
    }
});
