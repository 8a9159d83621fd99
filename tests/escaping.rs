//! Every user string escaped in every output (`omni::report::escape`). The strings a user
//! controls are the model's name, a parameter's displays, and the claims file's paper, source,
//! ids, sections, words, printed text and formulas (and the evidence that quotes them). Each
//! renderer is given hostile ones and must keep its structure:
//!
//! - LaTeX: tokenized as TeX reads it (comments to the end of the line, control words), no
//!   command the name introduced is live: no `\input`, `\write18`, `\immediate`;
//! - HTML: the name adds no element (as many `<` as with a harmless name), no quote or control
//!   character stays raw;
//! - Markdown: every table row keeps its column count, no inline HTML, code fences close where
//!   they should;
//! - text: no control character reaches the terminal (an ANSI escape or a carriage return is
//!   shown as its code), the line count is that of a harmless name;
//! - JSON: the name round-trips through the parser (serde_json writes every JSON output).
//!
//! The front end refuses what cannot be escaped: a LaTeX display outside a small math-mode
//! language, a name or Unicode display with an invisible character.

use omni::core::algebra::{Sign, Symbols};
use omni::report::document::{Document, Fact, Label, Layout, Section};
use omni::report::{escape, html, latex, text};
use omni_core::mechanics::{derive, SpecBuilder};

/// Commands that read or write files or run programs: none may be live in a report.
const DANGEROUS: [&str; 6] = ["input", "include", "write", "immediate", "openout", "read"];

/// A name that tries to end a LaTeX comment and `\text{…}`, open HTML, break a table row, start
/// a terminal escape and reorder the text.
const HOSTILE: &str = "x}\n\\input{/etc/passwd}\r\\immediate\\write18{rm -rf ~}% <script>alert('1')</script> \
                       \"quoted\" | a | b ``` `tick` \u{1b}[31mred\u{1b}[0m \u{202e}evil $x$ **bold** [l](javascript:1)";

/// The control words of a LaTeX text as TeX reads it: a comment runs from an unescaped `%` to
/// the end of the line (`\n` or `\r`), `\` starts a control word (letters) or a control symbol.
fn live_commands(tex: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut chars = tex.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '%' => {
                while chars.peek().is_some_and(|&n| n != '\n' && n != '\r') {
                    chars.next();
                }
            }
            '\\' => {
                let mut word = String::new();
                while let Some(&n) = chars.peek().filter(|n| n.is_ascii_alphabetic()) {
                    word.push(n);
                    chars.next();
                }
                if word.is_empty() {
                    chars.next();
                } else {
                    out.push(word);
                }
            }
            _ => {}
        }
    }
    out
}

fn assert_inert_latex(tex: &str) {
    let live = live_commands(tex);
    for d in DANGEROUS {
        assert!(
            !live.iter().any(|w| w.starts_with(d)),
            "a live `\\{d}` in the LaTeX:\n{tex}"
        );
    }
}

/// A document whose title, heading, labels, note and words are all `name`.
fn document(name: &str) -> Document {
    let mut s = Section::new("s", Some(Label::plain(name)), Layout::Object);
    s.fact("words", Label::plain(name), Fact::Words(name.to_string()));
    s.fact(
        "names",
        Label::plain("names"),
        Fact::Names(vec![(name.into(), name.into(), "x".into())]),
    );
    s.note(Label::plain(name));
    Document {
        symbols: Symbols::new(),
        title: Label::plain(format!("model {name}")),
        sections: vec![s],
    }
}

/// A particle named `name`, derived.
fn particle(name: &str) -> omni::Equations {
    let spec = particle_spec(name).build().expect("a valid model");
    derive(&spec).expect("derived")
}

/// A particle of mass `m` named `name`, to be built.
fn particle_spec(name: &str) -> SpecBuilder {
    particle_builder(name).parameter("m", Sign::Positive)
}

#[test]
fn latex_of_a_document_with_a_hostile_name_has_no_live_command() {
    let tex = latex::render(&document(HOSTILE));
    assert_inert_latex(&tex);
    // Every line is a comment, an environment or an `align*` row: the name made no line.
    assert_eq!(
        tex.lines().count(),
        latex::render(&document("x")).lines().count()
    );
}

#[test]
fn latex_and_text_of_derivations_named_through_the_api_are_inert() {
    // The front end refuses a line break in a name; a spec built or changed through the API
    // reaches the renderers all the same, and its name ends a LaTeX comment unless escaped.
    for name in ["x\n\\input{/etc/passwd}", "x}\r\\immediate\\write18{id}{"] {
        let mut spec = particle_spec("p").build().expect("a valid model");
        spec.name = name.into();
        let eq = derive(&spec).expect("derived");
        assert_inert_latex(&omni::report::latex(&eq));
        let harmless = particle_spec("p").build().expect("a valid model");
        let harmless = derive(&harmless).expect("derived");
        assert_eq!(
            omni::report::text(&eq).lines().count(),
            omni::report::text(&harmless).lines().count(),
            "the name made a line"
        );
    }
}

#[test]
fn latex_text_escapes_every_special_character() {
    assert_eq!(
        escape::latex_text("\\{}$&#^_%~\n"),
        "\\textbackslash{}\\{\\}\\$\\&\\#\\^{}\\_\\%\\~{}\\textbackslash{}n"
    );
    assert_eq!(escape::latex_comment("a\nb\rc"), "a\\nb\\rc");
}

/// The tags of an HTML text: each `<` opens one (the escaped text holds none).
fn tags(h: &str) -> usize {
    h.matches('<').count()
}

fn assert_clean_html(h: &str, harmless: &str) {
    assert_eq!(tags(h), tags(harmless), "the name added an element:\n{h}");
    assert!(!h.contains("<script"), "{h}");
    assert!(
        !h.contains("'1'") && !h.contains("\"quoted\""),
        "a raw quote:\n{h}"
    );
    let control = h
        .chars()
        .find(|&c| omni_core::front::names::invisible(c) && c != '\n' && c != '\t');
    assert_eq!(control, None, "a raw control character in the page");
}

#[test]
fn html_of_a_document_with_a_hostile_name_adds_no_element() {
    let h = html::render(&document(HOSTILE));
    assert_clean_html(&h, &html::render(&document("x")));
    assert!(
        h.contains("&lt;script&gt;") && h.contains("\\u{1b}[31m"),
        "{h}"
    );
}

#[test]
fn text_of_a_document_with_a_hostile_name_shows_control_characters() {
    let t = text::render(&document(HOSTILE));
    assert_eq!(
        t.chars()
            .find(|&c| c != '\n' && omni_core::front::names::invisible(c)),
        None,
        "a raw control character:\n{t:?}"
    );
    assert_eq!(
        t.lines().count(),
        text::render(&document("x")).lines().count()
    );
    assert!(t.contains("\\u{1b}[31mred") && t.contains("\\r") && t.contains("\\u{202e}"));
}

#[test]
fn json_of_a_derivation_with_a_quoting_name_round_trips() {
    // No JSON is written by hand: serde_json escapes the name.
    let name = "a\"b\\c</script>{\"k\": 1}";
    let eq = particle(name);
    let s = serde_json::to_string(&omni::report::json_model(&eq)).expect("serializes");
    let v: serde_json::Value = serde_json::from_str(&s).expect("parses back");
    assert_eq!(v["name"], name);
}

/// A report of one unverifiable claim, then every string of it made hostile (the claims
/// parser refuses some of these, a report built by the API does not).
fn hostile_report() -> omni::verify::Report {
    let file = omni::verify::claims::parse(
        "hostile.claims",
        "paper: P\nsource: s\n\nclaim C1\nsection: 1\nwords: w\nprinted_text: t\n\
         compare: unverifiable\nreason: r\n",
    )
    .expect("parses");
    let mut r = omni::verify::verify(&file, &omni::verify::builtin_model);
    r.paper = HOSTILE.into();
    r.source = HOSTILE.into();
    let c = &mut r.checks[0];
    c.claim.id = HOSTILE.into();
    c.claim.section = HOSTILE.into();
    c.claim.words = HOSTILE.into();
    c.claim.printed_text = format!("```\n{HOSTILE}\n```");
    c.claim.printed = Some(HOSTILE.into());
    c.evidence = HOSTILE.into();
    r
}

/// The number of cells of a Markdown table row: its `|` not escaped by a backslash (a
/// backslash escapes the character after it, as GitHub's table reader splits a row), less one.
fn columns(row: &str) -> usize {
    let mut n = 0usize;
    let mut chars = row.chars();
    while let Some(c) = chars.next() {
        match c {
            '\\' => {
                chars.next();
            }
            '|' => n += 1,
            _ => {}
        }
    }
    n.saturating_sub(1)
}

/// The Markdown outside code: fenced blocks and code spans (a run of backticks to the next run
/// of the same length) left out, where `<script>` is shown as written and inert.
fn outside_code(md: &str) -> String {
    let mut out = String::new();
    let mut fence: Option<String> = None;
    for line in md.lines() {
        let ticks: String = line.chars().take_while(|&c| c == '`').collect();
        match &fence {
            Some(f) if line == f => fence = None,
            Some(_) => {}
            None if ticks.len() >= 3 => fence = Some(ticks),
            None => {
                out.push_str(&spans_removed(line));
                out.push('\n');
            }
        }
    }
    out
}

/// A line with its code spans left out; a backslash escape is kept as it is (an escaped
/// backtick opens no span).
fn spans_removed(line: &str) -> String {
    let chars: Vec<char> = line.chars().collect();
    let mut out = String::new();
    let mut i = 0;
    while i < chars.len() {
        match chars[i] {
            '\\' => {
                out.extend(&chars[i..(i + 2).min(chars.len())]);
                i += 2;
            }
            '`' => {
                let run = chars[i..].iter().take_while(|&&c| c == '`').count();
                // The closing run is exactly as long (not part of a longer run).
                let mut j = i + run;
                let close = loop {
                    if j >= chars.len() {
                        break None;
                    }
                    let r = chars[j..].iter().take_while(|&&c| c == '`').count();
                    if r == run {
                        break Some(j + r);
                    }
                    j += r.max(1);
                };
                match close {
                    Some(end) => i = end,
                    None => {
                        out.extend(&chars[i..i + run]);
                        i += run;
                    }
                }
            }
            c => {
                out.push(c);
                i += 1;
            }
        }
    }
    out
}

/// Whether Markdown outside code holds an HTML tag: a `<` not escaped by a backslash, before
/// a letter, `/`, `!` or `?`.
fn inline_html(md: &str) -> bool {
    let text = outside_code(md);
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        match chars[i] {
            '\\' => i += 2,
            '<' if chars
                .get(i + 1)
                .is_some_and(|c| c.is_ascii_alphabetic() || "/!?".contains(*c)) =>
            {
                return true
            }
            _ => i += 1,
        }
    }
    false
}

fn assert_clean_markdown(md: &str, header_columns: usize) {
    let rows: Vec<&str> = md.lines().filter(|l| l.starts_with('|')).collect();
    assert!(!rows.is_empty());
    for r in &rows {
        assert_eq!(columns(r), header_columns, "a row lost its columns: {r}");
    }
    // The comment `<!-- Generated … -->` opening docs/paper.md is the report's own.
    let body: Vec<&str> = md
        .lines()
        .filter(|l| !l.starts_with("<!-- Generated"))
        .collect();
    let body = body.join("\n");
    assert!(!inline_html(&body), "inline HTML:\n{md}");
    assert!(!md.contains('\u{1b}'), "{md}");
    // Each line of the document is one the report wrote: the name made none (no heading).
    assert!(
        !md.lines()
            .any(|l| l.starts_with("\\input") || l.starts_with("\\immediate")),
        "{md}"
    );
}

#[test]
fn markdown_report_with_hostile_claims_keeps_its_tables() {
    let r = hostile_report();
    let md = omni::verify::report::markdown(&r);
    assert_clean_markdown(&md, 3);
    // The printed text's own fence does not close the block: the block's fence is longer.
    let lines: Vec<&str> = md.lines().collect();
    let open = lines
        .iter()
        .position(|l| *l == "````text")
        .expect("a fenced block");
    assert_eq!(lines[open + 2], "````", "{md}");
}

#[test]
fn paper_markdown_with_hostile_claims_keeps_its_tables() {
    let md = omni::verify::report::paper_markdown(&hostile_report(), "");
    assert_clean_markdown(&md, 4);
}

#[test]
fn html_and_text_reports_with_hostile_claims_are_clean() {
    let r = hostile_report();
    let mut harmless = r.clone();
    harmless.paper = "x".into();
    harmless.source = "x".into();
    let c = &mut harmless.checks[0];
    for s in [
        &mut c.claim.id,
        &mut c.claim.section,
        &mut c.claim.words,
        &mut c.evidence,
    ] {
        *s = "x".into();
    }
    c.claim.printed_text = "x".into();
    c.claim.printed = Some("x".into());
    let h = omni::verify::report::html(&r, &[]);
    assert_clean_html(&h, &omni::verify::report::html(&harmless, &[]));
    let t = omni::verify::report::text(&r);
    assert_eq!(
        t.chars()
            .find(|&c| c != '\n' && omni_core::front::names::invisible(c)),
        None
    );
    assert_eq!(
        t.lines().count(),
        omni::verify::report::text(&harmless).lines().count()
    );
}

fn refusal(b: SpecBuilder) -> String {
    match b.build() {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    }
}

fn particle_builder(name: &str) -> SpecBuilder {
    SpecBuilder::new(name)
        .coordinates(&["x"])
        .pseudovelocities(&["v"])
        .kinematics("x", "v")
        .kinetic_energy("m*dot(x)^2/2")
}

#[test]
fn front_end_refuses_a_model_name_with_a_line_break() {
    let msg = refusal(particle_builder("x\n\\input{/etc/passwd}").parameter("m", Sign::Positive));
    assert!(msg.contains("invisible character \\u{a}"), "{msg}");
    assert!(msg.contains("model name"), "{msg}");
}

#[test]
fn front_end_refuses_a_display_with_an_escape() {
    let b = particle_builder("p").parameter_display("m", Sign::Positive, "m\u{1b}[2J", "m");
    let msg = refusal(b);
    assert!(msg.contains("invisible character \\u{1b}"), "{msg}");
}

#[test]
fn front_end_refuses_a_latex_display_outside_math() {
    for (latex, why) in [
        ("\\input{/etc/passwd}", "`\\input`"),
        ("m\\immediate\\write18{id}", "`\\immediate`"),
        ("^^5cinput{x}", "`^^`"),
        ("m%\n\\input{x}", "'%'"),
        ("m}\\input{x}{", "closes a brace"),
        ("\\mathrm{m", "leaves a brace open"),
        ("\\\\", "control symbol"),
    ] {
        let b = particle_builder("p").parameter_display("m", Sign::Positive, "m", latex);
        let msg = refusal(b);
        assert!(
            msg.contains("LaTeX display") && msg.contains(why),
            "{latex}: {msg}"
        );
    }
    for latex in [
        "\\Lambda",
        "\\dot{x}_{1}",
        "\\mathrm{m}_{\\alpha}^{2}",
        "I_{S}\\,'",
    ] {
        let b = particle_builder("p").parameter_display("m", Sign::Positive, "m", latex);
        assert!(b.build().is_ok(), "{latex} refused");
    }
}
