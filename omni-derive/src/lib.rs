//! The `#[derive(NonholonomicModel)]` macro of omni.
//!
//! The macro parses the tokens with syn and hands them to `omni-core`'s front end, which reads
//! the model description (the same front end the `omni` command line uses), and to its
//! derivation of the exact equations; the code generator here (`codegen`) emits the
//! implementation from them. Errors come back as spanned compile errors beside a stub
//! implementation, so that one mistake shows as one error. See the `omni` crate for the
//! description language.

mod codegen;
#[cfg(test)]
mod expansion_tests;

use proc_macro::TokenStream;
use std::panic::{catch_unwind, AssertUnwindSafe};
use syn::{parse_macro_input, DeriveInput};

/// Derives `omni::NonholonomicModel` from a `#[model(...)]` description. See the `omni` crate.
#[proc_macro_derive(NonholonomicModel, attributes(model, param))]
pub fn derive_nonholonomic_model(input: TokenStream) -> TokenStream {
    let input = parse_macro_input!(input as DeriveInput);
    guarded(&input, codegen::expand).into()
}

/// The second half of a variant's derive: `[Base] ... [Variant]`, the bracketed descriptions of
/// a chain, root first, as the base's callback macro passes them. Not for direct use: the facade
/// re-exports it as `omni::__private::extend!` for the generated callbacks.
#[doc(hidden)]
#[proc_macro]
pub fn __extend(input: TokenStream) -> TokenStream {
    let chain = match syn::parse::Parser::parse(chain, input) {
        Ok(c) => c,
        Err(e) => return e.to_compile_error().into(),
    };
    let (last, rest) = chain.split_last().expect("the parser reads at least one");
    let expand = |_: &DeriveInput| {
        let mut all = rest.to_vec();
        all.push(last.clone());
        codegen::expand_chain(&all)
    };
    guarded(last, expand).into()
}

/// Bracketed descriptions, at least one.
fn chain(input: syn::parse::ParseStream) -> syn::Result<Vec<DeriveInput>> {
    let mut out = Vec::new();
    while !input.is_empty() {
        let content;
        syn::bracketed!(content in input);
        out.push(content.parse()?);
    }
    if out.is_empty() {
        return Err(input.error("expected the bracketed descriptions of a chain of models"));
    }
    Ok(out)
}

/// Runs `expand`, turning a panic into a compile error at the derive beside the same stub impl
/// the ordinary error path emits, so that uses of the model do not add errors of their own.
///
/// The derivation reports every bad input as a spanned error; a panic is a bug in omni.
fn guarded(
    input: &DeriveInput,
    expand: impl FnOnce(&DeriveInput) -> proc_macro2::TokenStream,
) -> proc_macro2::TokenStream {
    let payload = match catch_unwind(AssertUnwindSafe(|| expand(input))) {
        Ok(tokens) => return tokens,
        Err(payload) => payload,
    };
    let what = payload
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "unknown panic".into());
    let error = syn::Error::new(
        input.ident.span(),
        format!("internal error in omni while deriving this model: {what}"),
    );
    // The stub reads only the attributes; should it fail too, the error alone remains.
    catch_unwind(AssertUnwindSafe(|| codegen::fallback(input, error.clone())))
        .unwrap_or_else(|_| error.to_compile_error())
}

#[cfg(test)]
mod tests {
    use super::guarded;
    use syn::DeriveInput;

    fn input() -> DeriveInput {
        syn::parse_quote! {
            #[model(coordinates(x, y), pseudovelocities(v), kinematics(x = v, y = 0*v),
                kinetic_energy = m*dot(x)^2/2)]
            struct Cart { #[param(positive)] m: f64 }
        }
    }

    #[test]
    fn a_panic_is_a_compile_error_beside_the_stub_impl() {
        let out = guarded(&input(), |_| panic!("a bug"));
        let file: syn::File = syn::parse2(out).expect("valid items");
        let text = quote::quote!(#file).to_string();
        assert!(
            text.contains(
                "compile_error ! { \"internal error in omni while deriving this model: a bug\" }"
            ),
            "{text}"
        );
        // The stub: an impl of the trait for the struct, with the declared dimensions.
        let stub = file
            .items
            .iter()
            .find_map(|item| match item {
                syn::Item::Const(c) => Some(quote::quote!(#c).to_string()),
                _ => None,
            })
            .expect("a stub impl beside the error");
        assert!(
            stub.contains("impl :: omni :: NonholonomicModel for Cart"),
            "{stub}"
        );
        assert!(stub.contains("const COORDINATES : usize = 2"), "{stub}");
        assert!(
            stub.contains("const PSEUDOVELOCITIES : usize = 1"),
            "{stub}"
        );
    }

    #[test]
    fn without_a_panic_the_expansion_passes_through() {
        let out = guarded(&input(), |_| {
            quote::quote!(
                struct Marker;
            )
        });
        assert_eq!(out.to_string(), "struct Marker ;");
    }
}
