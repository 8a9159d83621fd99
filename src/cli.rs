//! The `omni` command line: `omni models`, `omni derive MODEL [--model NAME] [--format ...]`.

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
        return Ok(vec![(b.equations)().clone()]);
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
    let source = std::fs::read_to_string(path).map_err(|e| CliError {
        message: format!("error: cannot read `{model}`: {e}"),
        code: 2,
    })?;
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
        |eq| crate::core::analysis::linearize(eq, at),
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
        |eq| crate::core::analysis::steady::steady(eq, unknowns, given),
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
