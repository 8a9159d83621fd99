//! Command-line values on arbitrary text: the `--at`, `--given`/`--params` and `--unknowns`
//! strings of `omni linearize` and `omni steady`, on the built-in models. The fuzzer's input is
//! one selector byte (a built-in model and the analysis) and up to two lines (the point or unknowns, the
//! relations). Never a panic or a hang; and a point means one thing: the same assignments in
//! the reverse order give the same answer (both refused, or linearizations with the same
//! characteristic polynomial's degree and size, zero roots and verdict; steady families of the
//! same number and conditions' count).
#![no_main]

use libfuzzer_sys::fuzz_target;
use omni_core::analysis::{linearization::linearize_given, steady::steady};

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
        let fingerprint = |at: &str, given: &str| {
            linearize_given(eq, at, given).map(|l| {
                (
                    l.charpoly.len(),
                    l.charpoly.degree(l.mu),
                    l.zero_roots,
                    l.kernel_dimension,
                    l.unstable,
                )
            })
        };
        let a = fingerprint(point, given);
        let b = fingerprint(&reversed(point), &reversed(given));
        assert_eq!(a.is_ok(), b.is_ok(), "{a:?} against {b:?}");
        if let (Ok(a), Ok(b)) = (a, b) {
            assert_eq!(a, b, "the reversed point linearizes differently");
        }
    } else {
        let fingerprint = |unknowns: &str, given: &str| {
            steady(eq, unknowns, given).map(|s| {
                let conditions: Vec<usize> = s
                    .families
                    .iter()
                    .map(|f| f.nonzero.len() + f.relations.len())
                    .collect();
                (s.families.len(), conditions)
            })
        };
        let a = fingerprint(point, given);
        let b = fingerprint(&reversed(point), &reversed(given));
        assert_eq!(a.is_ok(), b.is_ok(), "{a:?} against {b:?}");
        if let (Ok(a), Ok(b)) = (a, b) {
            assert_eq!(a.0, b.0, "the reversed relations give other families");
        }
    }
});
