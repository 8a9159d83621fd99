//! New symbols that do not clash with the model's own names.

use crate::algebra::{Sign, SymbolId, SymbolKind, Symbols};

/// Adds a new symbol named `base`, or `base_1`, `base_2`, … when the model already has a
/// symbol of that name (a parameter called mu must not become the variable of a polynomial).
pub fn fresh_symbol(symbols: &mut Symbols, base: &str, sign: Sign) -> SymbolId {
    let mut name = base.to_string();
    let mut k = 0;
    while symbols.id(&name).is_some() {
        k += 1;
        name = format!("{base}_{k}");
    }
    symbols.add(&name, SymbolKind::Other, sign)
}
