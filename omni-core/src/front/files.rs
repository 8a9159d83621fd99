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

/// The chain of a model of a file: its base, the base's base and so on, root first and the model
/// last, for [`super::parse_and_derive_chain`]. `extends(Base)` names a struct of the same file
/// (by its last path segment), or else a built-in, whose source (itself a chain) `builtin`
/// gives for the path as written. An unknown base is an error at the path.
pub fn resolve_chain(
    models: &[DeriveInput],
    model: &DeriveInput,
    builtin: &dyn Fn(&syn::Path) -> Option<String>,
) -> syn::Result<Vec<DeriveInput>> {
    let mut chain = vec![model.clone()];
    while let Some(path) = super::extends_of(&chain[0]) {
        // A chain longer than the file's models has met one of them twice.
        if chain.len() > models.len() {
            return Err(syn::Error::new_spanned(
                &path,
                "models of this file extend one another in a cycle",
            ));
        }
        let last = path.segments.last().map(|s| &s.ident);
        let here = models.iter().find(|d| Some(&d.ident) == last);
        if let Some(base) = here {
            chain.insert(0, base.clone());
            continue;
        }
        let Some(source) = builtin(&path) else {
            let written = path.to_token_stream().to_string().replace(' ', "");
            return Err(syn::Error::new_spanned(
                &path,
                format!(
                    "unknown model `{written}` to extend: no struct of that name derives \
                     NonholonomicModel in this file, and no built-in has that name"
                ),
            ));
        };
        let prefix = syn::parse::Parser::parse_str(super::parse_many, &source)?;
        chain.splice(0..0, prefix);
        break;
    }
    Ok(chain)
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
