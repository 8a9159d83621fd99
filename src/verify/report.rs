//! The verification report: a text table for the terminal, Markdown with LaTeX math for a
//! code host, and JSON (`{"paper", "checks": [{"id", "section", "claim", "printed", "derived",
//! "verdict", "correction", "evidence"}], "summary"}`).

use super::claims::{Comparison, Shape};
use super::{shape_text, Check, Report, Verdict};
use crate::report::document::Shown;
use crate::report::escape;
use crate::report::{html as page, mathml};
use omni_core::algebra::{Format, Printer, RatFunc};
use std::fmt::Write;

fn shown_text(s: &Shape<Shown>, p: &Printer, f: Format) -> String {
    let flat: Vec<String> = s.entries().iter().map(|x| x.print(p, f)).collect();
    shape_text(&s.rebuild(&flat))
}

fn latex_shape(s: &Shape<String>) -> String {
    match s {
        Shape::Scalar(x) => x.clone(),
        Shape::Vector(v) => format!("\\begin{{pmatrix}} {} \\end{{pmatrix}}", v.join(" \\\\ ")),
        Shape::Matrix(m) => format!(
            "\\begin{{pmatrix}} {} \\end{{pmatrix}}",
            m.iter()
                .map(|r| r.join(" & "))
                .collect::<Vec<_>>()
                .join(" \\\\ ")
        ),
    }
}

fn latex_of_shown(s: &Shape<Shown>, p: &Printer) -> String {
    let flat: Vec<String> = s
        .entries()
        .iter()
        .map(|x| x.print(p, Format::Latex))
        .collect();
    latex_shape(&s.rebuild(&flat))
}

fn latex_of(s: &Shape<RatFunc>, p: &Printer) -> String {
    let flat: Vec<String> = s
        .entries()
        .iter()
        .map(|x| p.print(x, Format::Latex))
        .collect();
    latex_shape(&s.rebuild(&flat))
}

/// The derived value in the ASCII syntax.
pub fn derived_ascii(c: &Check) -> Option<String> {
    let p = Printer::new(&c.symbols);
    c.derived.as_ref().map(|d| shown_text(d, &p, Format::Ascii))
}

/// The table: id, section, verdict, one line of evidence.
pub fn text(r: &Report) -> String {
    let t = |s: &str| escape::text(s).into_owned();
    let w = r
        .checks
        .iter()
        .map(|c| t(&c.claim.id).chars().count())
        .max()
        .unwrap_or(2)
        .max(5);
    let mut out = String::new();
    let _ = writeln!(out, "{}", t(&r.paper));
    let _ = writeln!(out);
    let _ = writeln!(out, "{:w$}  §    {:12}  evidence", "claim", "verdict");
    for c in &r.checks {
        let mut ev = c.evidence.clone();
        if let Some(k) = &c.correction {
            ev = format!("{ev}; fix: {}", k.edit);
        }
        let _ = writeln!(
            out,
            "{:w$}  {:3}  {:12}  {}",
            t(&c.claim.id),
            t(&c.claim.section),
            c.verdict.key(),
            t(&ev)
        );
    }
    let (a, d, u) = r.summary();
    let _ = writeln!(out);
    let _ = writeln!(out, "{a} agree, {d} differ, {u} unverifiable");
    out
}

/// Markdown: each claim with the printed formula as printed, the derived one in LaTeX math
/// (`$$…$$`), the verdict, the correction and the evidence. Every string of the claims file
/// and of the evidence is escaped by [`escape::markdown`] (or put in a code span or block by
/// [`escape::markdown_code`] and [`escape::markdown_fence`]).
pub fn markdown(r: &Report) -> String {
    let md = escape::markdown;
    let mut out = String::new();
    let (a, d, u) = r.summary();
    let _ = writeln!(
        out,
        "# {}: the claims checked by derivation\n",
        md(&r.paper)
    );
    let _ = writeln!(
        out,
        "Source text: {}. Every verdict, derived formula and correction below was computed by \
         `omni verify` when this file was written; none is transcribed.\n",
        escape::markdown_code(&r.source, false)
    );
    let _ = writeln!(out, "**{a} agree, {d} differ, {u} unverifiable.**\n");
    let _ = writeln!(out, "| claim | § | verdict |\n|---|---|---|");
    for c in &r.checks {
        let _ = writeln!(
            out,
            "| [{}](#{}) | {} | {} |",
            md(&c.claim.id),
            anchor(&c.claim.id),
            md(&c.claim.section),
            bold(c.verdict)
        );
    }
    for c in &r.checks {
        markdown_check(&mut out, c);
    }
    out
}

/// One claim of [`markdown`]: its heading, words, printed and transcribed forms, the formula as
/// read, the derived one, the verdict, the correction and the evidence.
fn markdown_check(out: &mut String, c: &Check) {
    let md = escape::markdown;
    let code = |s: &str| escape::markdown_code(s, false);
    let p = Printer::new(&c.symbols);
    let _ = writeln!(out, "\n## {}\n", md(&c.claim.id));
    let _ = writeln!(out, "§{}: {}\n", md(&c.claim.section), md(&c.claim.words));
    if !c.claim.printed_text.is_empty() {
        let _ = writeln!(
            out,
            "Printed (as in the source text):\n\n{}\n",
            escape::markdown_fence(&c.claim.printed_text, "text")
        );
    }
    if let Some(t) = &c.claim.printed {
        let _ = writeln!(out, "Transcribed: {}\n", code(t));
    }
    if let Some(v) = &c.printed {
        let what = labels(c).0;
        let _ = writeln!(out, "{what}:\n\n$$\n{}\n$$\n", latex_of(v, &p));
    }
    if let Some(d) = &c.derived {
        let what = labels(c).1;
        let _ = writeln!(
            out,
            "Derived ({}{what}):\n\n$$\n{}\n$$\n",
            code(c.claim.select.as_deref().unwrap_or("")),
            latex_of_shown(d, &p)
        );
    }
    let _ = writeln!(out, "Verdict: {}\n", bold(c.verdict));
    if let Some(k) = &c.correction {
        let _ = writeln!(
            out,
            "Correction (found by search, checked exactly): {}: {}\n",
            md(&k.edit),
            code(&k.text)
        );
        if let Some(v) = &k.value {
            let _ = writeln!(out, "$$\n{}\n$$\n", latex_of(v, &p));
        }
    } else if c.verdict == Verdict::Differs {
        let _ = writeln!(
            out,
            "Correction: no single edit of the printed formula makes it agree.\n"
        );
    }
    let _ = writeln!(out, "Evidence: {}", md(&c.evidence));
    if let Some(k) = figure_number(&c.claim.id) {
        let _ = writeln!(
            out,
            "\nIllustration: `fig{k}.svg` beside this report, as omni computes it (written by \
             `omni verify` with text or HTML output, and by `omni figures`)."
        );
    }
}

fn bold(v: Verdict) -> String {
    match v {
        Verdict::Agrees => "agrees".into(),
        v => format!("**{}**", v.key()),
    }
}

fn anchor(id: &str) -> String {
    id.to_lowercase()
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || *c == '-')
        .collect()
}

#[cfg(feature = "json")]
/// The JSON report.
pub fn json(r: &Report) -> serde_json::Value {
    use serde_json::json;
    let (a, d, u) = r.summary();
    let checks: Vec<serde_json::Value> = r
        .checks
        .iter()
        .map(|c| {
            json!({
                "id": c.claim.id,
                "section": c.claim.section,
                "claim": c.claim.words,
                "printed": c.claim.printed,
                "derived": derived_ascii(c),
                "verdict": c.verdict.key(),
                "correction": c.correction.as_ref().map(|k| k.text.clone()),
                "evidence": match &c.correction {
                    Some(k) => format!("{}; correction: {}", c.evidence, k.edit),
                    None => c.evidence.clone(),
                },
            })
        })
        .collect();
    json!({
        "paper": r.paper,
        "checks": checks,
        "summary": {"agrees": a, "differs": d, "unverifiable": u},
    })
}

/// A shape of MathML contents: a scalar as it is, a vector as a column, a matrix as a table
/// (parentheses drawn by the page's style, `mtable.matrix`).
fn mathml_shape<T>(s: &Shape<T>, inner: impl Fn(&T) -> String) -> String {
    let table = |rows: Vec<Vec<&T>>| {
        let mut o = String::from("<mtable class=\"matrix\">");
        for r in rows {
            o.push_str("<mtr>");
            for e in r {
                let _ = write!(o, "<mtd>{}</mtd>", inner(e));
            }
            o.push_str("</mtr>");
        }
        o.push_str("</mtable>");
        o
    };
    let body = match s {
        Shape::Scalar(x) => inner(x),
        Shape::Vector(v) => table(v.iter().map(|e| vec![e]).collect()),
        Shape::Matrix(m) => table(m.iter().map(|r| r.iter().collect()).collect()),
    };
    format!("<math display=\"block\"><mrow>{body}</mrow></math>")
}

fn verdict_html(v: Verdict) -> String {
    let colour = match v {
        Verdict::Agrees => "#1a6b2a",
        Verdict::Differs => "#a00",
        Verdict::Unverifiable => "#7a5a00",
    };
    format!(
        "<strong style=\"color:{colour}\">{}</strong>",
        mathml::escape(v.key())
    )
}

/// The number of the paper's figure a claim is about (`Fig3`, `Fig2.direction`).
fn figure_number(id: &str) -> Option<usize> {
    let rest = id.strip_prefix("Fig")?;
    let digits: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
    digits.parse().ok()
}

/// The summary of [`html`]: the source, the counts and the table of verdicts.
fn html_summary(b: &mut String, r: &Report) {
    let esc = mathml::escape;
    let (a, d, u) = r.summary();
    let _ = writeln!(
        b,
        "<p>Source text: <code>{}</code>. Every verdict, derived formula and correction below \
         was computed by <code>omni verify</code> when this page was written; none is \
         transcribed.</p>\n<p><strong>{a} agree, {d} differ, {u} unverifiable.</strong></p>",
        esc(&r.source)
    );
    b.push_str("<table style=\"border-collapse:collapse\">\n<tr><th>claim</th><th>§</th><th>verdict</th><th style=\"text-align:left\">evidence</th></tr>\n");
    for c in &r.checks {
        let _ = writeln!(
            b,
            "<tr style=\"border-top:1px solid #ccc\"><td><a href=\"#{}\">{}</a></td><td>{}</td><td>{}</td><td>{}</td></tr>",
            anchor(&c.claim.id),
            esc(&c.claim.id),
            esc(&c.claim.section),
            verdict_html(c.verdict),
            esc(&c.evidence)
        );
    }
    b.push_str("</table>\n");
}

/// How the reports label a claim's two sides: the print as read and what follows the
/// selector after "Derived (". Equations are read as lhs − rhs and checked against the
/// accelerations on the motions.
fn labels(c: &Check) -> (&'static str, &'static str) {
    match c.claim.compare == Comparison::Holds {
        true => (
            "Read as (lhs − rhs of each equation)",
            ", the remaining ν̇ on the motions",
        ),
        false => ("Read as", ""),
    }
}

/// The formulas of one claim of [`html`] as MathML: the print as read and the derived one.
fn html_formulas(b: &mut String, c: &Check, p: &Printer) {
    let esc = mathml::escape;
    if let Some(v) = &c.printed {
        let what = labels(c).0;
        let _ = writeln!(
            b,
            "<div class=\"item\">{what}: {}</div>",
            mathml_shape(v, |e| mathml::expr(e, p))
        );
    }
    if let Some(dv) = &c.derived {
        let what = labels(c).1;
        let _ = writeln!(
            b,
            "<div class=\"item\">Derived (<code>{}</code>{what}): {}</div>",
            esc(c.claim.select.as_deref().unwrap_or("")),
            mathml_shape(dv, |e| mathml::shown_inner(e, p))
        );
    }
}

/// The correction of one claim of [`html`], or that no single edit makes a differing print
/// agree.
fn html_correction(b: &mut String, c: &Check, p: &Printer) {
    let esc = mathml::escape;
    if let Some(k) = &c.correction {
        let _ = writeln!(
            b,
            "<p>Correction (found by search, checked exactly): {}: <code>{}</code></p>",
            esc(&k.edit),
            esc(&k.text)
        );
        if let Some(v) = &k.value {
            let _ = writeln!(
                b,
                "<div class=\"item\">{}</div>",
                mathml_shape(v, |e| mathml::expr(e, p))
            );
        }
    } else if c.verdict == Verdict::Differs {
        b.push_str("<p>Correction: no single edit of the printed formula makes it agree.</p>\n");
    }
}

/// One claim of [`html`], a section: its heading, words, printed and transcribed forms, the
/// formulas, the verdict, the correction, the evidence and the figure it is about (of the
/// `figures` figures drawn).
fn html_check(b: &mut String, c: &Check, figures: usize) {
    let esc = mathml::escape;
    let p = Printer::new(&c.symbols);
    let _ = writeln!(
        b,
        "<section id=\"{}\">\n<h2>{}</h2>\n<p>§{}: {}</p>",
        anchor(&c.claim.id),
        esc(&c.claim.id),
        esc(&c.claim.section),
        esc(&c.claim.words)
    );
    if !c.claim.printed_text.is_empty() {
        let _ = writeln!(
            b,
            "<p>Printed (as in the source text):</p>\n<pre class=\"source\" style=\"white-space:pre-wrap\">{}</pre>",
            esc(&c.claim.printed_text)
        );
    }
    if let Some(t) = &c.claim.printed {
        let _ = writeln!(b, "<p>Transcribed: <code>{}</code></p>", esc(t));
    }
    html_formulas(b, c, &p);
    let _ = writeln!(b, "<p>Verdict: {}</p>", verdict_html(c.verdict));
    html_correction(b, c, &p);
    let _ = writeln!(b, "<p>Evidence: {}</p>", esc(&c.evidence));
    // A figure claim points at the figure as omni draws it (the figures are in the order
    // fig2, fig3, fig4).
    if let Some(k) = figure_number(&c.claim.id).filter(|k| (2..2 + figures).contains(k)) {
        let _ = writeln!(
            b,
            "<p>Illustration: <a href=\"#figure-{}\">Fig. {k} as omni computes it</a>.</p>",
            k - 1
        );
    }
    b.push_str("</section>\n");
}

/// The figures of [`html`] (caption, SVG text), inline.
fn html_figures(b: &mut String, figures: &[(String, String)]) {
    if figures.is_empty() {
        return;
    }
    b.push_str("<section id=\"figures\">\n<h2>Figures</h2>\n");
    for (k, (caption, svg)) in figures.iter().enumerate() {
        // The SVG's own XML declaration is not allowed inside HTML.
        let svg = svg
            .trim_start()
            .strip_prefix("<?xml")
            .and_then(|s| s.split_once("?>").map(|(_, rest)| rest))
            .unwrap_or(svg);
        let _ = writeln!(
            b,
            "<figure id=\"figure-{}\">\n{}\n<figcaption>{}</figcaption>\n</figure>",
            k + 1,
            svg.trim(),
            mathml::escape(caption)
        );
    }
    b.push_str("</section>\n");
}

/// One self-contained HTML page: the summary table, then each claim with the printed text,
/// the formula as read, the derived one and the correction as MathML, the verdict and the
/// evidence; `figures` (caption, SVG text) are put inline at the end. No script, nothing
/// fetched.
pub fn html(r: &Report, figures: &[(String, String)]) -> String {
    let mut b = String::new();
    html_summary(&mut b, r);
    for c in &r.checks {
        html_check(&mut b, c, figures.len());
    }
    html_figures(&mut b, figures);
    page::page(
        &format!("{}: the claims checked by derivation", r.paper),
        &b,
    )
}

/// One hand-written part of the notes that [`paper_markdown`] interleaves with the generated
/// tables: the text after a marker line `<!-- part KEY: TITLE -->`.
struct NotesPart<'a> {
    key: &'a str,
    title: &'a str,
    text: String,
}

/// Splits hand-written notes into the preamble (before the first marker) and the parts.
fn notes_parts(notes: &str) -> (String, Vec<NotesPart<'_>>) {
    let mut preamble = String::new();
    let mut parts: Vec<NotesPart> = Vec::new();
    for line in notes.lines() {
        let marker = line
            .trim()
            .strip_prefix("<!-- part ")
            .and_then(|s| s.strip_suffix("-->"))
            .and_then(|s| s.split_once(':'));
        if let Some((key, title)) = marker {
            parts.push(NotesPart {
                key: key.trim(),
                title: title.trim(),
                text: String::new(),
            });
            continue;
        }
        let into = match parts.last_mut() {
            Some(p) => &mut p.text,
            None => &mut preamble,
        };
        into.push_str(line);
        into.push('\n');
    }
    (preamble.trim().to_string(), parts)
}

/// A table cell of words: [`escape::markdown`] (one line, `|` and inline markup escaped).
fn cell(s: &str) -> String {
    escape::markdown(s)
}

/// A code span in a table cell: [`escape::markdown_code`].
fn code(s: &str) -> String {
    escape::markdown_code(s, true)
}

/// The evidence cell of one claim in [`paper_markdown`]: the evidence, and for a print that
/// differs, the derived form and the correction (or that none was found).
fn paper_evidence(c: &Check) -> String {
    let mut evidence = cell(&c.evidence);
    if c.verdict == Verdict::Differs {
        if let Some(dv) = derived_ascii(c) {
            let _ = write!(evidence, "; derived: {}", code(&dv));
        }
        match &c.correction {
            Some(k) => {
                let _ = write!(
                    evidence,
                    "; fix (found by search, checked exactly): {} → {}",
                    cell(&k.edit),
                    code(&k.text)
                );
            }
            None => evidence.push_str("; no single edit of the print makes it agree"),
        }
    }
    evidence
}

/// One claim's row of [`paper_markdown`]: the claim, the print, the verdict, the evidence.
fn paper_row(out: &mut String, c: &Check) {
    let printed = match &c.claim.printed {
        Some(t) => code(t),
        None if !c.claim.printed_text.is_empty() => {
            format!("text: {}", code(&c.claim.printed_text))
        }
        None => String::new(),
    };
    let _ = writeln!(
        out,
        "| **{}**: {} | {} | {} | {} |",
        cell(&c.claim.id),
        cell(&c.claim.words),
        printed,
        bold(c.verdict),
        paper_evidence(c)
    );
}

/// Whether a part of the notes is about the section `sec` (its key `sec` or `§sec`).
fn about(p: &NotesPart, sec: &str) -> bool {
    p.key == sec || p.key == format!("§{sec}")
}

/// One section of the paper in [`paper_markdown`]: its heading (with the notes' title), the
/// table of its claims and the notes on it.
fn paper_section(out: &mut String, r: &Report, sec: &str, parts: &[NotesPart]) {
    let part = parts.iter().find(|p| about(p, sec));
    let title = part.map(|p| p.title).unwrap_or("");
    // The title is the hand-written notes' (Markdown by their author); the section is the
    // claims file's.
    let shown = cell(sec);
    let _ = if title.is_empty() {
        writeln!(out, "\n## §{shown}\n")
    } else {
        writeln!(out, "\n## §{shown}, {title}\n")
    };
    let _ = writeln!(
        out,
        "| claim | as printed (transcribed) | verdict | evidence (generated) |\n|---|---|---|---|"
    );
    for c in r.checks.iter().filter(|c| c.claim.section == sec) {
        paper_row(out, c);
    }
    if let Some(p) = part.filter(|p| !p.text.trim().is_empty()) {
        let _ = writeln!(
            out,
            "\n### Notes on §{} (hand-written, not generated)\n\n{}",
            cell(sec),
            p.text.trim()
        );
    }
}

/// `docs/paper.md`: the verdicts of a report as one table per section of the paper, each
/// followed by the hand-written notes on that section, clearly marked as such. `notes` holds a
/// preamble and parts introduced by `<!-- part KEY: TITLE -->` lines, KEY a section of the
/// claims (`1`, `2`, …) or any other word (appended after the sections). Every verdict,
/// derived form and correction in the tables comes from the report; the notes hold none of
/// the tables' content.
pub fn paper_markdown(r: &Report, notes: &str) -> String {
    let (preamble, parts) = notes_parts(notes);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<!-- Generated from the report of `omni verify` on `{PAPER}` by \
         `omni::verify::report::paper_markdown`, with the hand-written notes of \
         `docs/paper-notes.md`. Do not edit: change the claims or the notes, then run \
         `OMNI_UPDATE_PAPER=1 cargo test --test lib -- committed_paper_md_is_current`. -->\n",
        PAPER = super::PAPER_CLAIMS_NAME
    );
    let _ = writeln!(
        out,
        "# {}: the claims checked by derivation\n",
        cell(&r.paper)
    );
    if !preamble.is_empty() {
        let _ = writeln!(out, "{preamble}\n");
    }
    let (a, d, u) = r.summary();
    let _ = writeln!(
        out,
        "**Generated from the report: {a} agree, {d} differ, {u} unverifiable.**"
    );
    let mut sections: Vec<&str> = Vec::new();
    for c in &r.checks {
        if !sections.contains(&c.claim.section.as_str()) {
            sections.push(&c.claim.section);
        }
    }
    for sec in &sections {
        paper_section(&mut out, r, sec, &parts);
    }
    for p in parts
        .iter()
        .filter(|p| !sections.iter().any(|s| about(p, s)))
    {
        let _ = writeln!(
            out,
            "\n## {} (hand-written, not generated)\n\n{}",
            p.title,
            p.text.trim()
        );
    }
    out
}
