//! Reports of omni's results. Each result (a derivation, a linearization, the steady motions)
//! becomes one typed [`document::Document`]: sections, named formulas, matrices, conditions
//! with their status, facts. Three small renderers walk it: [`text`](mod@text) (Unicode, for
//! review and snapshots), `json` (expressions in the ASCII form; every key in `docs/json.md`;
//! with the `json` feature, a default one, since it needs serde_json) and
//! [`latex`](mod@latex), and [`html`](mod@html) (a page with MathML). A new result type builds
//! a document and gets them all. Formulas are shown through [`display`] (common factors out,
//! the model's abbreviations, quadratic forms).

pub mod derivation;
pub mod display;
pub mod document;
pub mod escape;
pub mod hopf;
pub mod html;
#[cfg(feature = "json")]
pub mod json;
pub mod latex;
pub mod mathml;
pub mod simulate;
pub mod stability;
pub mod text;

use crate::Equations;
use omni_core::algebra::Format;
use omni_core::analysis::steady::SteadyMotions;
use omni_core::analysis::Linearization;
#[cfg(feature = "json")]
use serde_json::{json, Value};

pub use document::Document;

/// The derivation as a review text in Unicode, section by section, in the paper's order.
pub fn text(eq: &Equations) -> String {
    text::render(&derivation::document(eq))
}

#[cfg(feature = "json")]
/// One model as a JSON object, every expression in the ASCII form.
pub fn json_model(eq: &Equations) -> Value {
    json::render(&derivation::document(eq))
}

#[cfg(feature = "json")]
/// Several models as `{"models": [...]}`.
pub fn json(eqs: &[&Equations]) -> Value {
    json!({ "models": eqs.iter().map(|e| json_model(e)).collect::<Vec<_>>() })
}

/// The derivation as a self-contained HTML page (formulas in MathML).
pub fn html(eq: &Equations) -> String {
    html::render(&derivation::document(eq))
}

/// A linearization as an HTML page.
pub fn html_linearization(eq: &Equations, lin: &Linearization, collect: Option<&str>) -> String {
    html::render(&stability::linearization(eq, lin, collect))
}

/// The steady motions as an HTML page.
pub fn html_steady(eq: &Equations, st: &SteadyMotions, collect: Option<&str>) -> String {
    html::render(&stability::steady(eq, st, collect))
}

/// The derivation as LaTeX (an `align*` block per section).
pub fn latex(eq: &Equations) -> String {
    latex::render(&derivation::document(eq))
}

/// A linearization as text; the Hurwitz determinants collected in powers of the symbol named
/// `collect` when given. (`f` is accepted for the text form, which is Unicode.)
pub fn text_linearization(
    eq: &Equations,
    lin: &Linearization,
    f: Format,
    collect: Option<&str>,
) -> String {
    let doc = stability::linearization(eq, lin, collect);
    match f {
        Format::Latex => latex::render(&doc),
        _ => text::render(&doc),
    }
}

#[cfg(feature = "json")]
/// A linearization as JSON (see `docs/json.md`).
pub fn json_linearization(eq: &Equations, lin: &Linearization) -> Value {
    json::render(&stability::linearization(eq, lin, None))
}

/// A linearization as LaTeX.
pub fn latex_linearization(eq: &Equations, lin: &Linearization, collect: Option<&str>) -> String {
    latex::render(&stability::linearization(eq, lin, collect))
}

/// The steady motions as text: each family with its solution, its conditions, its curve data
/// and the linearization there.
pub fn text_steady(eq: &Equations, st: &SteadyMotions) -> String {
    text_steady_in(eq, st, Format::Unicode, None)
}

/// [`text_steady`] with the Hurwitz determinants collected in powers of the symbol named
/// `collect` when given (R = fω² + g); `Format::Latex` gives the LaTeX rendering.
pub fn text_steady_in(
    eq: &Equations,
    st: &SteadyMotions,
    f: Format,
    collect: Option<&str>,
) -> String {
    let doc = stability::steady(eq, st, collect);
    match f {
        Format::Latex => latex::render(&doc),
        _ => text::render(&doc),
    }
}

#[cfg(feature = "json")]
/// The steady motions as JSON (see `docs/json.md`).
pub fn json_steady(eq: &Equations, st: &SteadyMotions) -> Value {
    json::render(&stability::steady(eq, st, None))
}

/// The steady motions as LaTeX.
pub fn latex_steady(eq: &Equations, st: &SteadyMotions, collect: Option<&str>) -> String {
    latex::render(&stability::steady(eq, st, collect))
}

/// The Hopf report (`omni hopf`) as text, or LaTeX with `Format::Latex`.
pub fn text_hopf(eq: &Equations, r: &hopf::HopfReport, f: Format) -> String {
    let doc = hopf::document(eq, r);
    match f {
        Format::Latex => latex::render(&doc),
        _ => text::render(&doc),
    }
}

/// The Hopf report as JSON (see `docs/json.md`).
#[cfg(feature = "json")]
pub fn json_hopf(eq: &Equations, r: &hopf::HopfReport) -> Value {
    json::render(&hopf::document(eq, r))
}

/// The simulation report (`omni simulate`) as text, or LaTeX with `Format::Latex`.
pub fn text_simulation(
    eq: &Equations,
    s: &crate::simulate::Simulation,
    t_end: f64,
    f: Format,
) -> String {
    let doc = simulate::document(eq, s, t_end);
    match f {
        Format::Latex => latex::render(&doc),
        _ => text::render(&doc),
    }
}

#[cfg(feature = "json")]
/// The simulation report as JSON (see `docs/json.md`).
pub fn json_simulation(eq: &Equations, s: &crate::simulate::Simulation, t_end: f64) -> Value {
    json::render(&simulate::document(eq, s, t_end))
}
