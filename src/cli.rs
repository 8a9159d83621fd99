//! The `omni` command line: `omni models`, `omni derive MODEL [--model NAME] [--format ...]`.

use crate::models;
use crate::report;
use crate::Equations;
use omni_core::algebra::parse_limits::{MAX_LITERAL_DIGITS, MAX_NESTING, MAX_SOURCE_BYTES};
use omni_core::algebra::Format;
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
    /// A self-contained HTML page, formulas in MathML.
    Html,
}

/// A failure of a command. The exit code follows from the variant ([`CliError::exit_code`]):
/// 2 for a command line that names nothing usable (a missing model or file, a selection of a
/// built-in that is not it), 1 for input that was read and is wrong (a description, a limit, a
/// file without the selected model, an analysis); 70 is left for internal errors.
#[derive(Debug)]
pub enum CliError {
    /// MODEL is neither a built-in name nor a Rust source file.
    UnknownModel {
        /// MODEL as given.
        model: String,
    },
    /// `--model NAME` selects nothing.
    NoSuchModel {
        /// MODEL as given.
        model: String,
        /// The selection.
        select: String,
        /// Whether MODEL is a built-in (one model) rather than a file.
        builtin: bool,
    },
    /// The file has no struct deriving the model.
    NoModel {
        /// The file.
        model: String,
    },
    /// The file could not be read.
    Read {
        /// The file.
        model: String,
        /// The reason.
        error: std::io::Error,
    },
    /// The file is beyond one of omni's input limits or is not text.
    Input {
        /// What is wrong, with the place (`--> file:line:col`) when there is one.
        message: String,
    },
    /// The file or a description in it does not parse or derive: every error, rendered as the
    /// compiler does (file, line, column, the line and a caret).
    Description {
        /// The rendered errors.
        rendered: String,
    },
    /// A simulation could not start or stopped early (`omni simulate`).
    Simulation {
        /// The model's name.
        model: String,
        /// Why (a stopped run names the time reached).
        error: crate::simulate::SimulateError,
        /// The `--csv` file the trajectory computed so far was written to, if any.
        partial_csv: Option<String>,
    },
    /// The `--csv` file could not be written.
    Write {
        /// The file.
        path: String,
        /// The reason.
        error: std::io::Error,
    },
    /// An analysis of a model failed.
    Analysis {
        /// The model's name.
        model: String,
        /// Why.
        error: String,
    },
}

impl CliError {
    /// The process exit code of this failure.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::UnknownModel { .. }
            | CliError::NoSuchModel { builtin: true, .. }
            | CliError::Read { .. } => 2,
            CliError::NoSuchModel { builtin: false, .. }
            | CliError::NoModel { .. }
            | CliError::Input { .. }
            | CliError::Description { .. }
            | CliError::Simulation { .. }
            | CliError::Write { .. }
            | CliError::Analysis { .. } => 1,
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::UnknownModel { model } => {
                let names: Vec<&str> = models::builtin().iter().map(|b| b.name).collect();
                write!(
                    f,
                    "error: `{model}` is neither a built-in model ({}) nor a Rust source file",
                    names.join(", ")
                )
            }
            CliError::NoSuchModel {
                model,
                select,
                builtin: true,
            } => write!(
                f,
                "error: the built-in model `{model}` is one model; `--model {select}` names none \
                 of it (--model selects among the models of a file)"
            ),
            CliError::NoSuchModel { model, select, .. } => {
                write!(f, "error: `{model}` has no model named `{select}`")
            }
            CliError::NoModel { model } => write!(
                f,
                "error: `{model}` has no struct with #[derive(NonholonomicModel)]"
            ),
            CliError::Read { model, error } => write!(f, "error: cannot read `{model}`: {error}"),
            CliError::Input { message } => write!(f, "error: {message}"),
            CliError::Description { rendered } => write!(f, "{}", rendered.trim_end()),
            CliError::Analysis { model, error } => write!(f, "error: {model}: {error}"),
            CliError::Simulation {
                model,
                error,
                partial_csv,
            } => {
                write!(f, "error: {model}: {error}")?;
                match partial_csv {
                    Some(path) => write!(f, "\n(the trajectory up to there is in `{path}`)"),
                    None => Ok(()),
                }
            }
            CliError::Write { path, error } => write!(f, "error: cannot write `{path}`: {error}"),
        }
    }
}

impl std::error::Error for CliError {}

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
            if sel != b.name && sel != eq.spec().type_name {
                return Err(CliError::NoSuchModel {
                    model: model.into(),
                    select: sel.into(),
                    builtin: true,
                });
            }
        }
        return Ok(vec![eq.clone()]);
    }
    let path = Path::new(model);
    if path.extension().map(|e| e != "rs").unwrap_or(true) && !path.exists() {
        return Err(CliError::UnknownModel {
            model: model.into(),
        });
    }
    let source = read_source(model, path)?;
    check_nesting(model, &source)?;
    let file = syn::parse_file(&source).map_err(|e| CliError::Description {
        rendered: render_syn_error(model, &source, &e),
    })?;
    let all = omni_core::syntax::find_models(&file);
    // A variant's chain: its bases in the file or among the built-ins, by the struct's name.
    let builtin = |p: &syn::Path| {
        let segments: Vec<String> = p.segments.iter().map(|s| s.ident.to_string()).collect();
        let written = segments.join("::");
        crate::models::find_type(&written).map(|b| b.source.to_string())
    };
    let chain = |d: &syn::DeriveInput| omni_core::syntax::resolve_chain(&all, d, &builtin);
    let found: Vec<_> = match select {
        None => all.clone(),
        Some(sel) => all
            .iter()
            .filter(|d| {
                d.ident == sel
                    || chain(d)
                        .and_then(|c| omni_core::syntax::parse_model_chain(&c))
                        .map(|p| p.spec.name == sel)
                        .unwrap_or(false)
            })
            .cloned()
            .collect(),
    };
    if found.is_empty() {
        return Err(match select {
            None => CliError::NoModel {
                model: model.into(),
            },
            Some(s) => CliError::NoSuchModel {
                model: model.into(),
                select: s.into(),
                builtin: false,
            },
        });
    }
    let mut out = Vec::new();
    let mut errors = String::new();
    for d in &found {
        match chain(d).and_then(|c| omni_core::syntax::parse_and_derive_chain(&c)) {
            Ok((_, eq)) => out.push(eq),
            Err(e) => errors.push_str(&render_syn_error(model, &source, &e)),
        }
    }
    if !errors.is_empty() {
        return Err(CliError::Description { rendered: errors });
    }
    Ok(out)
}

/// Reads a model file of at most [`MAX_SOURCE_BYTES`] bytes (so `/dev/zero` is refused, not
/// read without end).
fn read_source(model: &str, path: &Path) -> Result<String, CliError> {
    use std::io::Read;
    let cannot = |error: std::io::Error| CliError::Read {
        model: model.into(),
        error,
    };
    let file = std::fs::File::open(path).map_err(cannot)?;
    let mut bytes = Vec::new();
    file.take(MAX_SOURCE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    if bytes.len() as u64 > MAX_SOURCE_BYTES {
        return Err(CliError::Input {
            message: format!(
                "`{model}` is larger than {} MiB, omni's limit for a model file",
                MAX_SOURCE_BYTES >> 20
            ),
        });
    }
    String::from_utf8(bytes).map_err(|e| CliError::Input {
        message: format!(
            "`{model}` is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ),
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
        CliError::Input {
            message: format!("{what}\n  --> {model}:{line}:{col}"),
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
        let result = analyse(eq).map_err(|e| CliError::Analysis {
            model: eq.spec().name.clone(),
            error: e.to_string(),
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
fn known_symbol(symbols: &omni_core::algebra::Symbols, name: Option<&str>) -> Result<(), String> {
    match name {
        Some(n) if symbols.id(n).is_none() => Err(format!(
            "`--collect {n}`: `{n}` is not a symbol of the model or of the point"
        )),
        _ => Ok(()),
    }
}

/// The point of `omni linearize` and the parameters' values and relations that hold there.
#[derive(Clone, Copy, Debug)]
pub struct Point<'a> {
    /// `--at "nu1=0, nu2=v, nu3=0"`.
    pub at: &'a str,
    /// `--params "lambda=1/10"`: exact values of parameters.
    pub params: &'a str,
    /// `--given "u3=-rho*u1"`: relations among parameters and inputs.
    pub given: &'a str,
}

/// `omni linearize MODEL --at "nu1=0, nu2=v, nu3=0" [--params ...] [--given ...]`: B,
/// det(μA − B), zero roots, Hurwitz determinants. The values of `--params` are exact constants
/// and join the relations of `--given` (a name in both is given twice).
pub fn linearize_command(
    model: &str,
    select: Option<&str>,
    point: &Point,
    collect: Option<&str>,
    format: OutputFormat,
) -> Result<String, CliError> {
    per_model(
        model,
        select,
        format,
        |eq| {
            parse_params(point.params, &eq.spec().symbols)?;
            let given = [point.given, point.params]
                .into_iter()
                .filter(|t| !t.trim().is_empty())
                .collect::<Vec<_>>()
                .join(", ");
            let lin = omni_core::analysis::linearization::linearize_given(eq, point.at, &given)
                .map_err(|e| e.to_string())?;
            known_symbol(&lin.symbols, collect)?;
            Ok::<_, String>(lin)
        },
        report::json_linearization,
        |eq, lin, f| match f {
            OutputFormat::Latex => report::latex_linearization(eq, lin, collect),
            OutputFormat::Html => report::html_linearization(eq, lin, collect),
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
            let st = omni_core::analysis::steady::steady(eq, unknowns, given)
                .map_err(|e| e.to_string())?;
            known_symbol(&st.symbols, collect)?;
            Ok::<_, String>(st)
        },
        report::json_steady,
        |eq, st, f| match f {
            OutputFormat::Latex => report::latex_steady(eq, st, collect),
            OutputFormat::Html => report::html_steady(eq, st, collect),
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
        OutputFormat::Html => eqs.iter().map(report::html).collect::<Vec<_>>().join("\n"),
    })
}

/// Reads `--params "lambda=1/10, rho=2"`: each value an exact constant.
fn parse_params(
    text: &str,
    symbols: &crate::core::algebra::Symbols,
) -> Result<Vec<(String, crate::core::algebra::Q)>, String> {
    let known = |name: &str| symbols.id(name).is_some();
    crate::simulate::parse_exact_values(
        "--params",
        text,
        symbols,
        known,
        "a symbol of the model",
        |_, _| Ok(()),
    )
    .map(|values| values.into_iter().map(|(name, _, q)| (name, q)).collect())
    .map_err(|e| e.to_string())
}

/// `omni hopf MODEL --params "lambda=1/10, Lambda=1, rho=2, sigma=1/5" [--unknowns ...]
/// [--given ...] [--family K] [--exact]`: along the family K of `omni steady` (default: the
/// first that is a curve u = g(x)) at the given rational values of the other parameters, the
/// exact critical values of x, the stability between them, and at each root of Δₙ₋₁ the Hopf
/// point with l₁ (its normalization stated in the report; `--exact` also encloses l₁ exactly).
#[allow(clippy::too_many_arguments)]
pub fn hopf_command(
    model: &str,
    select: Option<&str>,
    unknowns: &str,
    given: &str,
    params: &str,
    family: Option<usize>,
    exact: bool,
    format: OutputFormat,
) -> Result<String, CliError> {
    use crate::numeric::family::PreparedFamily;
    use crate::report::hopf::HopfReport;
    use omni_core::analysis::taylor::TaylorData;
    per_model(
        model,
        select,
        format,
        |eq| {
            let st = crate::core::analysis::steady::steady(eq, unknowns, given)
                .map_err(|e| e.to_string())?;
            let parameters = parse_params(params, &st.symbols)?;
            let index = match family {
                Some(0) => return Err("`--family` counts from 1".to_string()),
                Some(k) if k > st.families.len() => {
                    return Err(format!(
                        "`--family {k}`: there are {} families",
                        st.families.len()
                    ))
                }
                Some(k) => k - 1,
                None => st
                    .families
                    .iter()
                    .position(|f| f.curve.is_some())
                    .ok_or("no family is a curve u = g(x) of one free unknown")?,
            };
            if !st.shape.is_empty() {
                return Err(
                    "`omni hopf` follows families of the equations in ν alone; A and F of this \
                     model depend on shape coordinates"
                        .to_string(),
                );
            }
            let taylor = TaylorData::new(eq).map_err(|e| e.to_string())?;
            let prep = PreparedFamily::new(eq, &taylor, &st, index).map_err(|e| e.to_string())?;
            let refs: Vec<(&str, crate::core::algebra::Q)> = parameters
                .iter()
                .map(|(n, q)| (n.as_str(), q.clone()))
                .collect();
            let analysis = prep.analyse(&refs, exact).map_err(|e| e.to_string())?;
            Ok::<_, String>(HopfReport {
                steady: st.clone(),
                family: index,
                parameters,
                analysis,
            })
        },
        report::json_hopf,
        |eq, r, f| match f {
            OutputFormat::Latex => report::text_hopf(eq, r, Format::Latex),
            OutputFormat::Html => report::html::render(&report::hopf::document(eq, r)),
            _ => report::text_hopf(eq, r, Format::Unicode),
        },
    )
}

/// `omni simulate MODEL --params ... --init ... --t-end T [--csv FILE]`: one trajectory with
/// the drift of the exact first integrals (see [`crate::simulate`]). A file with several
/// models needs `--model`. With `--csv`, the accepted steps are written even when the run
/// stops early (the error says so).
pub fn simulate_command(
    model: &str,
    select: Option<&str>,
    request: &crate::simulate::SimulateRequest,
    csv: Option<&str>,
    format: OutputFormat,
) -> Result<String, CliError> {
    use crate::simulate::{simulate, SimulateError};
    use omni_core::numeric::ode::OdeError;
    let eqs = load(model, select)?;
    let eq = match eqs.as_slice() {
        [eq] => eq,
        _ => {
            return Err(CliError::Input {
                message: format!(
                    "`{model}` has {} models: choose one with --model",
                    eqs.len()
                ),
            })
        }
    };
    let builtin = models::find(model).map(|b| b.name);
    let mut request = request.clone();
    request.keep_steps = csv.is_some();
    let write = |path: &str, sim_names: &[String], sol: &omni_core::numeric::ode::Solution| {
        std::fs::write(path, crate::simulate::csv(sim_names, sol)).map_err(|error| {
            CliError::Write {
                path: path.into(),
                error,
            }
        })
    };
    let state_names: Vec<String> = {
        let sp = eq.spec();
        sp.coordinates
            .iter()
            .chain(&sp.pseudovelocities)
            .map(|&s| sp.symbols.get(s).name.clone())
            .collect()
    };
    let sim = match simulate(eq, builtin, &request) {
        Ok(sim) => sim,
        Err(error) => {
            let mut partial_csv = None;
            if let (SimulateError::Integration(OdeError::Failed(f)), Some(path)) = (&error, csv) {
                write(path, &state_names, &f.partial)?;
                partial_csv = Some(path.to_string());
            }
            return Err(CliError::Simulation {
                model: eq.spec().name.clone(),
                error,
                partial_csv,
            });
        }
    };
    if let Some(path) = csv {
        write(path, &sim.state_names, &sim.solution)?;
    }
    Ok(match format {
        OutputFormat::Json => json_output(vec![report::json_simulation(eq, &sim, request.t_end)]),
        OutputFormat::Latex => report::text_simulation(eq, &sim, request.t_end, Format::Latex),
        OutputFormat::Html => {
            report::html::render(&report::simulate::document(eq, &sim, request.t_end))
        }
        OutputFormat::Text => report::text_simulation(eq, &sim, request.t_end, Format::Unicode),
    })
}

/// `omni verify [--claims FILE] [--out DIR] [--format text|json]`: decides every claim of the
/// claims file (default: the paper's, built in) on its models (built-in names or `.rs` files),
/// writes `report.md`, `report.json` and `report.html` under `out` (with the paper's
/// figures, `fig2`–`fig4` as SVG and PNG, for the paper's claims), and returns the table
/// (text), the JSON or the page. With `--format json` only `report.md` and `report.json` are
/// written: the figures are drawn only for the page.
pub fn verify_command(
    claims: Option<&str>,
    out: &str,
    format: OutputFormat,
) -> Result<String, CliError> {
    use crate::verify;
    let (name, text) = match claims {
        None => (
            verify::PAPER_CLAIMS_NAME.to_string(),
            verify::PAPER_CLAIMS.to_string(),
        ),
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|error| CliError::Read {
                model: path.to_string(),
                error,
            })?;
            (path.to_string(), text)
        }
    };
    let file = verify::claims::parse(&name, &text).map_err(|e| CliError::Input {
        message: e.to_string(),
    })?;
    // Models named by file are derived once and kept for the run.
    let mut loaded: Vec<(String, &'static Equations)> = Vec::new();
    for c in &file.claims {
        if let Some(m) = &c.model {
            if verify::builtin_model(m).is_none() && !loaded.iter().any(|(n, _)| n == m) {
                let mut eqs = load(m, None)?;
                if eqs.len() != 1 {
                    return Err(CliError::Input {
                        message: format!(
                            "`{m}` has {} models; a claims file names a file with one",
                            eqs.len()
                        ),
                    });
                }
                let eq: &'static Equations = Box::leak(Box::new(eqs.remove(0)));
                loaded.push((m.clone(), eq));
            }
        }
    }
    let lookup = |m: &str| {
        verify::builtin_model(m).or_else(|| loaded.iter().find(|(n, _)| n == m).map(|(_, e)| *e))
    };
    let report = verify::verify(&file, &lookup);
    let json = serde_json::to_string_pretty(&verify::report::json(&report))
        .expect("a JSON value serializes")
        + "\n";
    let dir = Path::new(out);
    let write = |file: &str, body: &str| {
        let path = dir.join(file);
        std::fs::create_dir_all(dir)
            .and_then(|_| std::fs::write(&path, body))
            .map_err(|error| CliError::Write {
                path: path.display().to_string(),
                error,
            })
    };
    write("report.md", &verify::report::markdown(&report))?;
    write("report.json", &json)?;
    // JSON on standard output is for programs: the page and its figures (the slow part of the
    // run, and not part of the JSON) are not made.
    if matches!(format, OutputFormat::Json) {
        return Ok(json);
    }
    // The paper's report carries its figures: written beside it and put inline in the page.
    let mut figures = Vec::new();
    if claims.is_none() {
        let files =
            crate::figures::write_figures(dir, crate::figures::Detail::Full).map_err(|e| {
                CliError::Analysis {
                    model: "figures".into(),
                    error: e.to_string(),
                }
            })?;
        for f in files
            .iter()
            .filter(|f| f.extension().is_some_and(|e| e == "svg"))
        {
            let svg = std::fs::read_to_string(f).map_err(|error| CliError::Read {
                model: f.display().to_string(),
                error,
            })?;
            let caption = match f.file_stem().and_then(|s| s.to_str()) {
                Some("fig2") => "Fig. 2: phase curves of the free vehicle on the plane ν₁ = 0",
                Some("fig3") => "Fig. 3: the steady rotary motions (u₂, ω) and their stability",
                Some("fig4") => "Fig. 4: domains I and II in a section σ/ρ = const",
                _ => "figure",
            };
            figures.push((caption.to_string(), svg));
        }
    }
    let page = verify::report::html(&report, &figures);
    write("report.html", &page)?;
    Ok(match format {
        OutputFormat::Html => page,
        _ => verify::report::text(&report),
    })
}

/// `omni figures [--out DIR] [--draft]`: the paper's Figs. 2–4 as SVG and PNG in DIR (see
/// [`crate::figures`]); prints the files written. `--draft` computes them coarsely.
pub fn figures_command(out: &str, draft: bool) -> Result<String, CliError> {
    use crate::figures::Detail;
    let detail = if draft { Detail::Draft } else { Detail::Full };
    let files =
        crate::figures::write_figures(Path::new(out), detail).map_err(|e| CliError::Analysis {
            model: "figures".into(),
            error: e.to_string(),
        })?;
    let mut s = String::new();
    for f in files {
        let _ = writeln!(s, "{}", f.display());
    }
    Ok(s)
}
