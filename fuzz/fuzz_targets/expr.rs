//! The expression parser on arbitrary text: never a panic or a hang; every expression it
//! accepts prints in the ASCII form and parses back to the same canonical value.
#![no_main]

use libfuzzer_sys::fuzz_target;
use omni_core::algebra::{Format, Printer, Sign, SymbolKind, Symbols};
use omni_core::front::{parse_str, Scope};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if text.len() > 4096 {
        return;
    }
    let mut symbols = Symbols::new();
    symbols.add("x", SymbolKind::Parameter, Sign::Real);
    symbols.add("y", SymbolKind::Parameter, Sign::Positive);
    symbols.add("L", SymbolKind::Parameter, Sign::NonZero);
    symbols.add("th", SymbolKind::Coordinate, Sign::Real);
    let scope = Scope::everything(&symbols);
    if let Ok(e) = parse_str(text, &scope) {
        let printed = Printer::new(&symbols).print(&e, Format::Ascii);
        // Clearing the denominators of several terms into one can make a literal longer, or a
        // coefficient larger, than the parser accepts (each coefficient is bounded, their common
        // denominator is not): that form is documented as not parseable (docs/fuzzing.md). A
        // literal of at most 1000 digits is within both bounds (10^1000 < 2^3322).
        let longest = printed
            .split(|c: char| !c.is_ascii_digit())
            .map(str::len)
            .max()
            .unwrap_or(0);
        if longest > 1000 {
            return;
        }
        let back = parse_str(&printed, &scope).unwrap_or_else(|err| {
            panic!("`{printed}` (printed from `{text}`) does not parse: {err}")
        });
        assert_eq!(back, e, "round trip of `{text}` through `{printed}`");
    }
});
