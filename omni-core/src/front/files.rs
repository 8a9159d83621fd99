//! Model files: the structs of a parsed file that derive `NonholonomicModel`, as the compiler
//! would see them.

use quote::ToTokens;
use syn::{DeriveInput, Token};

/// Finds the structs of a file that derive `NonholonomicModel` (at any module depth).
pub fn find_models(file: &syn::File) -> Vec<DeriveInput> {
    let mut out = Vec::new();
    walk(&file.items, &mut out);
    out
}

fn derives_model(attrs: &[syn::Attribute]) -> bool {
    attrs.iter().any(|a| {
        a.path().is_ident("derive")
            && a.parse_args_with(
                syn::punctuated::Punctuated::<syn::Path, Token![,]>::parse_terminated,
            )
            .map(|ps| {
                ps.iter().any(|p| {
                    p.segments
                        .last()
                        .map(|s| s.ident == "NonholonomicModel")
                        .unwrap_or(false)
                })
            })
            .unwrap_or(false)
    })
}

fn walk(items: &[syn::Item], out: &mut Vec<DeriveInput>) {
    for item in items {
        let attrs: &[syn::Attribute] = match item {
            syn::Item::Struct(s) => &s.attrs,
            syn::Item::Enum(e) => &e.attrs,
            syn::Item::Mod(m) => &m.attrs,
            _ => &[],
        };
        if cfg_disabled(attrs) {
            continue;
        }
        match item {
            syn::Item::Struct(s) if derives_model(&s.attrs) => {
                if let Ok(d) = syn::parse2::<DeriveInput>(s.to_token_stream()) {
                    out.push(d);
                }
            }
            syn::Item::Enum(e) if derives_model(&e.attrs) => {
                if let Ok(d) = syn::parse2::<DeriveInput>(e.to_token_stream()) {
                    out.push(d);
                }
            }
            syn::Item::Mod(m) => {
                if let Some((_, items)) = &m.content {
                    walk(items, out);
                }
            }
            _ => {}
        }
    }
}

/// Whether a `#[cfg(...)]` among the attributes is false whatever the configuration
/// (`cfg(any())`, `cfg(not(all()))`, …): the compiler ignores such an item, and so does the
/// file reader. Predicates that depend on the configuration (`test`, `feature = "..."`) are not
/// decided, and the item is read.
fn cfg_disabled(attrs: &[syn::Attribute]) -> bool {
    attrs.iter().any(|a| {
        a.path().is_ident("cfg")
            && a.parse_args::<syn::Meta>()
                .map(|m| {
                    // `cfg(pred)`: wrap the predicate in `all(...)` to evaluate it.
                    let wrapped: syn::Meta = syn::parse_quote!(all(#m));
                    eval(&wrapped) == Some(false)
                })
                .unwrap_or(false)
    })
}

/// `Some(value)` for a cfg predicate decided without a configuration.
fn eval(m: &syn::Meta) -> Option<bool> {
    let syn::Meta::List(l) = m else { return None };
    let args = l
        .parse_args_with(syn::punctuated::Punctuated::<syn::Meta, Token![,]>::parse_terminated)
        .ok()?;
    let vals: Vec<Option<bool>> = args.iter().map(eval).collect();
    if l.path.is_ident("any") {
        if vals.contains(&Some(true)) {
            Some(true)
        } else if vals.iter().all(|v| *v == Some(false)) {
            Some(false)
        } else {
            None
        }
    } else if l.path.is_ident("all") {
        if vals.contains(&Some(false)) {
            Some(false)
        } else if vals.iter().all(|v| *v == Some(true)) {
            Some(true)
        } else {
            None
        }
    } else if l.path.is_ident("not") && vals.len() == 1 {
        vals[0].map(|v| !v)
    } else {
        None
    }
}
