//! The `omni` command line: `omni models`, `omni derive MODEL [--model NAME] [--format ...]`.

use crate::core::algebra::limits::{MAX_LITERAL_DIGITS, MAX_NESTING, MAX_SOURCE_BYTES};
use crate::core::algebra::Format;
use crate::models;
use crate::report;
use crate::Equations;
use std::fmt::Write;
use std::path::Path;

/// Output format of a command.
#[derive(Clone, Copy, PartialEq, Eq, Debug, clap::ValueEnum)]
pub enum OutputFormat {
    /// Unicode text for review.
    Text,
    /// JSON, expressions in the ASCII form.
    Json,
    /// LaTeX.
    Latex,
}

/// A failure of a command, with the exit code it maps to.
#[derive(Debug)]
pub struct CliError {
    /// The message, already formatted (possibly several lines).
    pub message: String,
    /// Process exit code.
    pub code: i32,
}

/// Formats a syn error like the compiler does, with file, line and column.
pub fn render_syn_error(path: &str, source: &str, err: &syn::Error) -> String {
    let mut out = String::new();
    for e in err.clone() {
        let start = e.span().start();
        let line = start.line;
        let col = start.column + 1;
        let _ = writeln!(out, "error: {e}");
        let _ = writeln!(out, "  --> {path}:{line}:{col}");
        if let Some(text) = source.lines().nth(line.saturating_sub(1)) {
            let _ = writeln!(out, "   |");
            let _ = writeln!(out, "{line:>3}| {text}");
            let _ = writeln!(out, "   | {}^", " ".repeat(start.column));
        }
    }
    out
}

/// Resolves MODEL (a built-in name or a `.rs` file) to derived equations.
pub fn load(model: &str, select: Option<&str>) -> Result<Vec<Equations>, CliError> {
    if let Some(b) = models::find(model) {
        let eq = (b.equations)();
        if let Some(sel) = select {
            if sel != b.name && sel != eq.spec.type_name {
                return Err(CliError {
                    message: format!(
                        "error: the built-in model `{model}` is one model; `--model {sel}` \
                         names none of it (--model selects among the models of a file)"
                    ),
                    code: 2,
                });
            }
        }
        return Ok(vec![eq.clone()]);
    }
    let path = Path::new(model);
    if path.extension().map(|e| e != "rs").unwrap_or(true) && !path.exists() {
        let names: Vec<&str> = models::builtin().iter().map(|b| b.name).collect();
        return Err(CliError {
            message: format!(
                "error: `{model}` is neither a built-in model ({}) nor a Rust source file",
                names.join(", ")
            ),
            code: 2,
        });
    }
    let source = read_source(model, path)?;
    check_nesting(model, &source)?;
    let file = syn::parse_file(&source).map_err(|e| CliError {
        message: render_syn_error(model, &source, &e),
        code: 1,
    })?;
    let found = crate::core::syntax::find_models(&file);
    let found: Vec<_> = match select {
        None => found,
        Some(sel) => found
            .into_iter()
            .filter(|d| {
                d.ident == sel
                    || crate::core::syntax::parse_model(d)
                        .map(|p| p.spec.name == sel)
                        .unwrap_or(false)
            })
            .collect(),
    };
    if found.is_empty() {
        return Err(CliError {
            message: match select {
                None => format!("error: `{model}` has no struct with #[derive(NonholonomicModel)]"),
                Some(s) => format!("error: `{model}` has no model named `{s}`"),
            },
            code: 1,
        });
    }
    let mut out = Vec::new();
    let mut errors = String::new();
    for d in &found {
        match crate::core::syntax::parse_and_derive(d) {
            Ok((_, eq)) => out.push(eq),
            Err(e) => errors.push_str(&render_syn_error(model, &source, &e)),
        }
    }
    if !errors.is_empty() {
        return Err(CliError {
            message: errors,
            code: 1,
        });
    }
    Ok(out)
}

/// Reads a model file of at most [`MAX_SOURCE_BYTES`] bytes (so `/dev/zero` is refused, not
/// read without end).
fn read_source(model: &str, path: &Path) -> Result<String, CliError> {
    use std::io::Read;
    let cannot = |e: std::io::Error| CliError {
        message: format!("error: cannot read `{model}`: {e}"),
        code: 2,
    };
    let file = std::fs::File::open(path).map_err(cannot)?;
    let mut bytes = Vec::new();
    file.take(MAX_SOURCE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    if bytes.len() as u64 > MAX_SOURCE_BYTES {
        return Err(CliError {
            message: format!(
                "error: `{model}` is larger than {} MiB, omni's limit for a model file",
                MAX_SOURCE_BYTES >> 20
            ),
            code: 1,
        });
    }
    String::from_utf8(bytes).map_err(|e| CliError {
        message: format!(
            "error: `{model}` is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ),
        code: 1,
    })
}

/// Deepest bracket nesting a model file may have before it is handed to the Rust parser: the
/// expression limit plus room for the item, attribute and call brackets around an expression.
pub const MAX_FILE_NESTING: usize = MAX_NESTING + 32;

/// Refuses, before the Rust parser sees it, a file nested deeper than [`MAX_FILE_NESTING`]
/// brackets (the parser recurses on nesting) or with a numeric literal of more than
/// [`MAX_LITERAL_DIGITS`] digits (it reads literals in quadratic time), at the offending place.
/// Comments, string and character literals are skipped.
fn check_nesting(model: &str, source: &str) -> Result<(), CliError> {
    let b = source.as_bytes();
    let (mut depth, mut i) = (0usize, 0usize);
    let at = |i: usize, what: String| {
        let line = source[..i].matches('\n').count() + 1;
        let col = i - source[..i].rfind('\n').map(|k| k + 1).unwrap_or(0) + 1;
        CliError {
            message: format!("error: {what}\n  --> {model}:{line}:{col}"),
            code: 1,
        }
    };
    while i < b.len() {
        match b[i] {
            c if c.is_ascii_digit()
                && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')) =>
            {
                let start = i;
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_' || b[i] == b'.')
                {
                    i += 1;
                }
                if i - start > MAX_LITERAL_DIGITS + 8 {
                    return Err(at(
                        start,
                        format!(
                            "a numeric literal of {} characters: omni accepts literals of up to \
                             {MAX_LITERAL_DIGITS} digits",
                            i - start
                        ),
                    ));
                }
                continue;
            }
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                i += 2;
                while i + 1 < b.len() && !(b[i] == b'*' && b[i + 1] == b'/') {
                    i += 1;
                }
                i += 1;
            }
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
            }
            b'\'' if b.get(i + 2) == Some(&b'\'') => i += 2,
            b'(' | b'[' | b'{' => {
                depth += 1;
                if depth > MAX_FILE_NESTING {
                    return Err(at(
                        i,
                        format!(
                            "brackets nested more than {MAX_FILE_NESTING} deep: omni limits \
                             nesting so that parsing is bounded (expressions: {MAX_NESTING} levels)"
                        ),
                    ));
                }
            }
            b')' | b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
        i += 1;
    }
    Ok(())
}

/// One JSON value per model: the value itself for one model, an array for several.
fn json_output(mut values: Vec<serde_json::Value>) -> String {
    let v = if values.len() == 1 {
        values.pop().expect("one")
    } else {
        serde_json::Value::Array(values)
    };
    let mut out = serde_json::to_string_pretty(&v).expect("JSON values serialize");
    out.push('\n');
    out
}

/// `omni models`.
pub fn models_command() -> String {
    let mut o = String::new();
    for b in models::builtin() {
        let _ = writeln!(o, "{:<24} {}", b.name, b.description);
    }
    o
}

/// Runs an analysis on each model that MODEL names and renders the results: one JSON value per
/// model (an array for several), or the text or LaTeX renderings one after another. A failed
/// analysis is an error naming the model.
fn per_model<T, E: std::fmt::Display>(
    model: &str,
    select: Option<&str>,
    format: OutputFormat,
    analyse: impl Fn(&Equations) -> Result<T, E>,
    json: impl Fn(&Equations, &T) -> serde_json::Value,
    render: impl Fn(&Equations, &T, OutputFormat) -> String,
) -> Result<String, CliError> {
    let eqs = load(model, select)?;
    let mut out = String::new();
    let mut json_models = Vec::new();
    for eq in &eqs {
        let result = analyse(eq).map_err(|e| CliError {
            message: format!("error: {}: {e}", eq.spec.name),
            code: 1,
        })?;
        match format {
            OutputFormat::Json => json_models.push(json(eq, &result)),
            _ => out.push_str(&render(eq, &result, format)),
        }
    }
    if format == OutputFormat::Json {
        out = json_output(json_models);
    }
    Ok(out)
}

/// `--collect NAME` must name a symbol of the result (a parameter, input or new unknown).
fn known_symbol(symbols: &crate::core::algebra::Symbols, name: Option<&str>) -> Result<(), String> {
    match name {
        Some(n) if symbols.index(n).is_none() => Err(format!(
            "`--collect {n}`: `{n}` is not a symbol of the model or of the point"
        )),
        _ => Ok(()),
    }
}

/// `omni linearize MODEL --at "nu1=0, nu2=v, nu3=0"`: B, det(μA − B), zero roots, Hurwitz
/// determinants.
pub fn linearize_command(
    model: &str,
    select: Option<&str>,
    at: &str,
    collect: Option<&str>,
    format: OutputFormat,
) -> Result<String, CliError> {
    per_model(
        model,
        select,
        format,
        |eq| {
            let lin = crate::core::analysis::linearize(eq, at).map_err(|e| e.to_string())?;
            known_symbol(&lin.symbols, collect)?;
            Ok::<_, String>(lin)
        },
        |_, lin| report::json_linearization(lin),
        |eq, lin, f| match f {
            OutputFormat::Latex => report::latex_linearization(eq, lin, collect),
            _ => report::text_linearization(eq, lin, Format::Unicode, collect),
        },
    )
}

/// `omni steady MODEL [--unknowns "nu3=Lambda*omega"] [--given "u3=-rho*u1"]`: the families
/// of steady motions with their conditions, curve data and stability.
pub fn steady_command(
    model: &str,
    select: Option<&str>,
    unknowns: &str,
    given: &str,
    collect: Option<&str>,
    format: OutputFormat,
) -> Result<String, CliError> {
    per_model(
        model,
        select,
        format,
        |eq| {
            let st = crate::core::analysis::steady::steady(eq, unknowns, given)
                .map_err(|e| e.to_string())?;
            known_symbol(&st.symbols, collect)?;
            Ok::<_, String>(st)
        },
        report::json_steady,
        |eq, st, f| match f {
            OutputFormat::Latex => report::latex_steady(eq, st, collect),
            _ => report::text_steady_in(eq, st, Format::Unicode, collect),
        },
    )
}

/// `omni derive`.
pub fn derive_command(
    model: &str,
    select: Option<&str>,
    format: OutputFormat,
) -> Result<String, CliError> {
    let eqs = load(model, select)?;
    Ok(match format {
        OutputFormat::Text => eqs.iter().map(report::text).collect::<Vec<_>>().join("\n"),
        OutputFormat::Json => {
            let refs: Vec<&Equations> = eqs.iter().collect();
            let mut s =
                serde_json::to_string_pretty(&report::json(&refs)).expect("JSON values serialize");
            s.push('\n');
            s
        }
        OutputFormat::Latex => eqs.iter().map(report::latex).collect::<Vec<_>>().join("\n"),
    })
}
