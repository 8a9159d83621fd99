//! The `#[derive(NonholonomicModel)]` macro of omni.
//!
//! The macro is thin: it parses the tokens with syn and hands them to `omni-core`, which parses
//! the model description (the same parser the `omni` command line uses), derives the exact
//! equations and emits the implementation. Errors come back as spanned compile errors beside a
//! stub implementation, so that one mistake shows as one error. See the `omni` crate for the
//! description language.

use proc_macro::TokenStream;
use syn::{parse_macro_input, DeriveInput};

/// Derives `omni::NonholonomicModel` from a `#[model(...)]` description. See the `omni` crate.
#[proc_macro_derive(NonholonomicModel, attributes(model, param))]
pub fn derive_nonholonomic_model(input: TokenStream) -> TokenStream {
    let input = parse_macro_input!(input as DeriveInput);
    // The derivation reports every bad input as a spanned error; a panic would be a bug in
    // omni, and is still turned into a compile error at the derive rather than a crash.
    match std::panic::catch_unwind(|| omni_core::codegen::expand(&input)) {
        Ok(tokens) => tokens.into(),
        Err(payload) => {
            let what = payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".into());
            syn::Error::new(
                input.ident.span(),
                format!("internal error in omni while deriving this model: {what}"),
            )
            .to_compile_error()
            .into()
        }
    }
}
