//! Escaping of the strings a user controls, one function per output format. Model names,
//! parameter displays, claim ids, titles, words, printed formulas and evidence reach the
//! reports; every renderer passes each such string through the function of its format here,
//! and nowhere else escapes.
//!
//! Every format first shows an invisible character ([`omni_core::front::names::invisible`]:
//! a control character, a line or paragraph separator, a bidirectional override) as its code,
//! `\n`, `\r`, `\t` or `\u{1b}` ([`visible`]), so that a name cannot end a line, move the
//! cursor of a terminal or reorder the text around it; then it escapes what the format gives
//! meaning to:
//!
//! - text ([`text`]): nothing more;
//! - LaTeX: in running text or `\text{…}` ([`latex_text`]) each of `\ { } $ & # ^ _ % ~`
//!   becomes its text command; in a `%` comment ([`latex_comment`]) nothing more, since a
//!   comment is inert up to the end of its line and the line cannot end any more;
//! - HTML and MathML ([`html`]): `& < > " '` become entities (a line break and a tab are
//!   kept: they are white space, and a `<pre>` shows them);
//! - Markdown: in running text and table cells ([`markdown`]) each ASCII character that
//!   starts inline markup (`` \ ` * _ [ ] < > & | ~ $ ``) is escaped with a backslash; a code
//!   span ([`markdown_code`]) and a fenced block ([`markdown_fence`]) are delimited by a run of
//!   backticks longer than any the string holds.
//!
//! JSON needs nothing here: every JSON output is a `serde_json::Value`, which escapes its
//! strings when it is written. A LaTeX display (`latex = "\\Lambda"`) is LaTeX by design and is
//! checked where it is declared (`omni_core::front::names`), not escaped.

use omni_core::front::names::invisible;
use std::borrow::Cow;

/// The string with each invisible character shown as its code (`\n`, `\r`, `\t`, `\u{1b}`);
/// borrowed when there is none.
pub fn visible(s: &str) -> Cow<'_, str> {
    if !s.chars().any(invisible) {
        return Cow::Borrowed(s);
    }
    let mut o = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '\n' => o.push_str("\\n"),
            '\r' => o.push_str("\\r"),
            '\t' => o.push_str("\\t"),
            c if invisible(c) => o.extend(c.escape_unicode()),
            c => o.push(c),
        }
    }
    Cow::Owned(o)
}

/// A string for a terminal or a text report: [`visible`].
pub fn text(s: &str) -> Cow<'_, str> {
    visible(s)
}

/// A string in LaTeX running text or inside `\text{…}`: visible, and each special character
/// written as text (`\textbackslash{}`, `\{`, `\$`, `\^{}`, `\~{}`, …).
pub fn latex_text(s: &str) -> String {
    let v = visible(s);
    let mut o = String::with_capacity(v.len());
    for c in v.chars() {
        match c {
            '\\' => o.push_str("\\textbackslash{}"),
            '_' | '{' | '}' | '#' | '$' | '%' | '&' => {
                o.push('\\');
                o.push(c);
            }
            '^' => o.push_str("\\^{}"),
            '~' => o.push_str("\\~{}"),
            _ => o.push(c),
        }
    }
    o
}

/// A string after `%` in a LaTeX comment: visible, so that no line break ends the comment.
pub fn latex_comment(s: &str) -> Cow<'_, str> {
    visible(s)
}

/// A string in HTML or MathML, as element content or an attribute value: visible (keeping
/// line breaks and tabs), and `& < > " '` as entities.
pub fn html(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            '\n' | '\t' => o.push(c),
            c if invisible(c) => o.extend(c.escape_unicode()),
            c => o.push(c),
        }
    }
    o
}

/// The ASCII characters that start inline Markdown: code, emphasis, links, HTML, entities,
/// table cells, strikethrough, math.
const MARKDOWN_SPECIAL: &str = "\\`*_[]<>&|~$";

/// A string in Markdown running text, a heading or a table cell: visible (one line), and each
/// character of inline markup escaped with a backslash. It is never put at the start of a
/// line, where `#`, `-` or `1.` would start a block.
pub fn markdown(s: &str) -> String {
    let v = visible(s);
    let mut o = String::with_capacity(v.len());
    for c in v.chars() {
        if MARKDOWN_SPECIAL.contains(c) {
            o.push('\\');
        }
        o.push(c);
    }
    o
}

/// The longest run of backticks in a string.
fn longest_backtick_run(s: &str) -> usize {
    s.split(|c| c != '`').map(str::len).max().unwrap_or(0)
}

/// A Markdown code span: the visible string between runs of backticks longer than any it
/// holds (padded with spaces when it starts or ends with one). In a table cell `|` must also
/// be written `\|` (`in_table`), which GitHub's tables read inside code as well.
pub fn markdown_code(s: &str, in_table: bool) -> String {
    let v = visible(s);
    let v = if in_table { table_pipes(&v) } else { v };
    let fence = "`".repeat(longest_backtick_run(&v) + 1);
    if v.starts_with('`') || v.ends_with('`') || fence.len() > 1 {
        format!("{fence} {v} {fence}")
    } else {
        format!("{fence}{v}{fence}")
    }
}

/// `|` escaped for a table row, which is split at each `|` not escaped by a backslash (a
/// backslash escaping the character after it): a run of backslashes before a `|` is made even
/// before the `\|`, so that it does not escape the escape.
fn table_pipes(s: &str) -> Cow<'_, str> {
    if !s.contains('|') {
        return Cow::Borrowed(s);
    }
    let mut o = String::with_capacity(s.len() + 4);
    let mut run = 0usize;
    for c in s.chars() {
        if c == '|' {
            if run % 2 == 1 {
                o.push('\\');
            }
            o.push_str("\\|");
        } else {
            o.push(c);
        }
        run = if c == '\\' { run + 1 } else { 0 };
    }
    Cow::Owned(o)
}

/// A fenced Markdown code block of the visible string with the info string `info`: the fence
/// is three backticks, or more when the string holds a run of three or more.
pub fn markdown_fence(s: &str, info: &str) -> String {
    let v = visible(s);
    let fence = "`".repeat((longest_backtick_run(&v) + 1).max(3));
    format!("{fence}{info}\n{v}\n{fence}")
}
