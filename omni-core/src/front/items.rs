//! The token-level reader of `#[model(...)]`: items `key`, `key(args)`, `key = value` and
//! `key(args) = value`, read with recovery (a broken item is reported and skipped up to the next
//! comma, so that one mistake shows as one error), and the small token readers the ast stage
//! uses on their contents.

use super::ast::Key;
use proc_macro2::{Delimiter, Span, TokenStream, TokenTree};
use syn::ext::IdentExt;
use syn::parse::{Parse, ParseStream, Parser};
use syn::{Ident, Token};

/// One `key ...` item of `#[model(...)]`.
pub(crate) struct Item {
    pub key: Ident,
    /// `key(args)`: the tokens inside the parentheses and the span of the parentheses.
    pub args: Option<(TokenStream, Span)>,
    /// `key = value` or `key(args) = value`: the tokens after `=` and their span.
    pub value: Option<(TokenStream, Span)>,
}

/// The items of one attribute, with what could not be read.
#[derive(Default)]
pub(crate) struct Items {
    pub items: Vec<Item>,
    pub errors: Vec<syn::Error>,
    /// Keys of items that did not parse (their absence is not a second mistake).
    pub broken: Vec<String>,
    /// Whether some part of the attribute could not be read at all (then no key is reported
    /// missing: it may be in the part that was not read).
    pub incomplete: bool,
}

fn take_until_comma(input: ParseStream) -> syn::Result<TokenStream> {
    input.step(|cursor| {
        let mut rest = *cursor;
        let mut out = TokenStream::new();
        while let Some((tt, next)) = rest.token_tree() {
            if let TokenTree::Punct(p) = &tt {
                if p.as_char() == ',' {
                    return Ok((out, rest));
                }
            }
            out.extend(std::iter::once(tt));
            rest = next;
        }
        Ok((out, rest))
    })
}

/// syn reports the end of a sub-stream at the call site (line 1, column 1 in a file; the derive
/// attribute in the compiler): move such errors to the last token, which is where the
/// expression stops (the dangling `+` of `T = a +`).
pub(crate) fn end_at_last_token<T>(ts: &TokenStream, r: syn::Result<T>) -> syn::Result<T> {
    let Err(err) = r else { return r };
    let Some(last) = ts.clone().into_iter().last() else {
        return Err(err);
    };
    let mut out: Option<syn::Error> = None;
    for e in err {
        let msg = e.to_string();
        let e = match msg.strip_prefix("unexpected end of input, ") {
            Some(rest) => syn::Error::new(
                last.span(),
                format!("unexpected end after `{last}`: {rest}"),
            ),
            None => e,
        };
        match &mut out {
            None => out = Some(e),
            Some(o) => o.combine(e),
        }
    }
    Err(out.unwrap_or_else(|| syn::Error::new(last.span(), "invalid expression")))
}

/// The span of a run of tokens (its first token on stable), or `fallback` when it is empty.
pub(crate) fn span_of(ts: &TokenStream, fallback: Span) -> Span {
    let mut it = ts.clone().into_iter();
    match it.next() {
        None => fallback,
        Some(first) => {
            let last = it.last().map(|t| t.span()).unwrap_or_else(|| first.span());
            first.span().join(last).unwrap_or_else(|| first.span())
        }
    }
}

/// Whether the cursor is at `key(` or `key =` for a model attribute key: the start of the next
/// item when a comma is missing.
fn at_next_key(cursor: syn::buffer::Cursor) -> bool {
    let Some((id, next)) = cursor.ident() else {
        return false;
    };
    if Key::attribute(&id.to_string()).is_none() {
        return false;
    }
    next.group(Delimiter::Parenthesis).is_some()
        || matches!(next.punct(), Some((p, _)) if p.as_char() == '=')
}

/// The value of `key = value`: tokens up to a comma, or up to the next item's key when the comma
/// is missing after a complete operand (`name = "x" coordinates(...)`).
fn take_value(input: ParseStream) -> syn::Result<TokenStream> {
    input.step(|cursor| {
        let mut rest = *cursor;
        let mut out = TokenStream::new();
        let mut after_operand = false;
        while let Some((tt, next)) = rest.token_tree() {
            if let TokenTree::Punct(p) = &tt {
                if p.as_char() == ',' {
                    break;
                }
            }
            if after_operand && at_next_key(rest) {
                break;
            }
            after_operand = !matches!(tt, TokenTree::Punct(_));
            out.extend(std::iter::once(tt));
            rest = next;
        }
        Ok((out, rest))
    })
}

/// Skips to just after the next comma (or the end).
fn skip_item(input: ParseStream) {
    let _ = take_until_comma(input);
    let _ = input.parse::<Option<Token![,]>>();
}

fn parse_item(input: ParseStream, key: Ident) -> syn::Result<Item> {
    let mut args = None;
    if input.peek(syn::token::Paren) {
        let content;
        let paren = syn::parenthesized!(content in input);
        args = Some((content.parse::<TokenStream>()?, paren.span.join()));
    }
    let mut value = None;
    if input.peek(Token![=]) {
        let eq: Token![=] = input.parse()?;
        let ts = take_value(input)?;
        if ts.is_empty() {
            return Err(syn::Error::new(
                eq.span,
                format!("expected a value after `{key} =`"),
            ));
        }
        let sp = span_of(&ts, eq.span);
        value = Some((ts, sp));
    }
    if args.is_none() && value.is_none() {
        return Err(syn::Error::new(
            key.span(),
            format!("`{key}` needs a value: `{key} = ...` or `{key}(...)`"),
        ));
    }
    Ok(Item { key, args, value })
}

/// Reads the items of one `#[model(...)]` attribute, reporting each broken item and reading on.
pub(crate) fn parse_items_recovering(input: ParseStream) -> syn::Result<Items> {
    let mut out = Items::default();
    while !input.is_empty() {
        let key = match Ident::parse_any(input) {
            Ok(k) => k,
            Err(e) => {
                out.errors.push(syn::Error::new(
                    e.span(),
                    "expected a model attribute such as `kinetic_energy = ...`",
                ));
                out.incomplete = true;
                skip_item(input);
                continue;
            }
        };
        let name = key.to_string();
        match parse_item(input, key) {
            Ok(it) => out.items.push(it),
            Err(e) => {
                out.errors.push(e);
                out.broken.push(name);
                skip_item(input);
                continue;
            }
        }
        if input.is_empty() {
            break;
        }
        if input.peek(Token![,]) {
            input.parse::<Token![,]>()?;
        } else {
            // A missing comma: report it; before the next item, read on from there.
            out.errors
                .push(input.error("expected `,` between model attributes"));
            if !at_next_key(input.cursor()) {
                out.incomplete = true;
                skip_item(input);
            }
        }
    }
    Ok(out)
}

/// `a, b, c`.
pub(crate) fn ident_list(ts: &TokenStream) -> syn::Result<Vec<Ident>> {
    let parser = |input: ParseStream| {
        let list = input.parse_terminated(Ident::parse, Token![,])?;
        Ok(list.into_iter().collect::<Vec<_>>())
    };
    end_at_last_token(ts, parser.parse2(ts.clone()))
}

/// `name = expr` pairs separated by commas: (name, tokens of the expression, their span).
pub(crate) fn assignments(ts: &TokenStream) -> syn::Result<Vec<(Ident, TokenStream, Span)>> {
    let parser = |input: ParseStream| {
        let mut out = Vec::new();
        while !input.is_empty() {
            let id: Ident = input
                .parse()
                .map_err(|e| syn::Error::new(e.span(), "expected `name = expression`"))?;
            let eq: Token![=] = input
                .parse()
                .map_err(|e| syn::Error::new(e.span(), format!("expected `=` after `{id}`")))?;
            let ts = take_until_comma(input)?;
            if ts.is_empty() {
                return Err(syn::Error::new(
                    eq.span,
                    format!("expected an expression after `{id} =`"),
                ));
            }
            let sp = span_of(&ts, eq.span);
            out.push((id, ts, sp));
            if !input.is_empty() {
                input.parse::<Token![,]>()?;
            }
        }
        Ok(out)
    };
    end_at_last_token(ts, parser.parse2(ts.clone()))
}

/// The parts of a token stream between top-level commas (a trailing comma ends the last).
fn split_commas(ts: TokenStream) -> Vec<TokenStream> {
    let mut parts = vec![TokenStream::new()];
    for tt in ts {
        match &tt {
            TokenTree::Punct(p) if p.as_char() == ',' => parts.push(TokenStream::new()),
            _ => parts
                .last_mut()
                .expect("nonempty")
                .extend(std::iter::once(tt)),
        }
    }
    if parts.last().map(|p| p.is_empty()).unwrap_or(false) {
        parts.pop();
    }
    parts
}

/// A row of a matrix literal: its entries and the span of its brackets.
pub(crate) type MatrixRow = (Vec<TokenStream>, Span);

/// Rows of a matrix literal `[[a, b], [c, d]]`, each with its span.
pub(crate) fn matrix_rows(ts: &TokenStream, span: Span) -> syn::Result<Vec<MatrixRow>> {
    let mut it = ts.clone().into_iter();
    let outer = match (it.next(), it.next()) {
        (Some(TokenTree::Group(g)), None) if g.delimiter() == Delimiter::Bracket => g,
        _ => {
            return Err(syn::Error::new(
                span,
                "the constraint matrix is a list of rows: `[[0, 1, sigma], [-1, 0, rho], ...]`",
            ))
        }
    };
    let mut rows = Vec::new();
    for part in split_commas(outer.stream()) {
        let mut pit = part.clone().into_iter();
        match (pit.next(), pit.next()) {
            (Some(TokenTree::Group(g)), None) if g.delimiter() == Delimiter::Bracket => {
                rows.push((split_commas(g.stream()), g.span()));
            }
            _ => {
                return Err(syn::Error::new(
                    span_of(&part, span),
                    "each row of the constraint matrix is a bracketed list: `[0, 1, sigma]`",
                ))
            }
        }
    }
    Ok(rows)
}
