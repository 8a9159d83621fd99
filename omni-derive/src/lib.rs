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
    omni_core::codegen::expand(&input).into()
}
