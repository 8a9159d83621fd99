//! The strings of a description that reach the reports as written: the model's name, a
//! parameter's Unicode display (`display = "Λ"`) and its LaTeX display (`latex = "\\Lambda"`).
//!
//! The renderers escape every string they are given (`omni::report::escape`), but a LaTeX
//! display is LaTeX by design and cannot be escaped: it is checked here instead, against a
//! small math-mode language (letters, digits, `_ ^ { } ' ( ) [ ] , . + - * / |`, spacing
//! commands and an allowlist of letter, accent and font commands). A name or a Unicode display
//! is refused when it holds a character a reader cannot see ([`invisible`]): a line break in a
//! model name would start a new line of a text report or of a LaTeX comment.

/// Whether a character is not shown as itself by a terminal or a page: a control character
/// (C0, DEL, C1: line breaks, carriage return, ANSI escape), a line or paragraph separator, or a
/// bidirectional override or isolate (which reorders the text around it). The renderers show
/// such a character as its code, `\u{1b}`.
pub fn invisible(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{2028}' | '\u{2029}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}'
        )
}

/// The commands a LaTeX display may use: letters, accents and fonts of math mode.
const LATEX_COMMANDS: &[&str] = &[
    "alpha",
    "beta",
    "gamma",
    "delta",
    "epsilon",
    "varepsilon",
    "zeta",
    "eta",
    "theta",
    "vartheta",
    "iota",
    "kappa",
    "varkappa",
    "lambda",
    "mu",
    "nu",
    "xi",
    "omicron",
    "pi",
    "varpi",
    "rho",
    "varrho",
    "sigma",
    "varsigma",
    "tau",
    "upsilon",
    "phi",
    "varphi",
    "chi",
    "psi",
    "omega",
    "Gamma",
    "Delta",
    "Theta",
    "Lambda",
    "Xi",
    "Pi",
    "Sigma",
    "Upsilon",
    "Phi",
    "Psi",
    "Omega",
    "dot",
    "ddot",
    "dddot",
    "hat",
    "bar",
    "tilde",
    "vec",
    "breve",
    "check",
    "acute",
    "grave",
    "widehat",
    "widetilde",
    "overline",
    "underline",
    "mathring",
    "mathrm",
    "mathbf",
    "mathit",
    "mathsf",
    "mathtt",
    "mathcal",
    "mathfrak",
    "mathbb",
    "mathscr",
    "boldsymbol",
    "ell",
    "hbar",
    "imath",
    "jmath",
    "partial",
    "nabla",
    "infty",
    "prime",
    "ast",
    "star",
    "circ",
    "bullet",
    "cdot",
    "times",
    "aleph",
];

/// The characters a LaTeX display may hold besides letters, digits and commands.
const LATEX_PUNCTUATION: &str = "_^{}'()[],.+-*/| ";

/// Checks a model name or a Unicode display: `what` names it in the message.
pub(crate) fn printable(what: &str, s: &str) -> Result<(), String> {
    match s.chars().find(|&c| invisible(c)) {
        Some(c) => Err(format!(
            "{what} {s:?} holds the invisible character {}: a name is shown as written, so it \
             may hold no control character, line break or bidirectional override",
            c.escape_unicode()
        )),
        None => Ok(()),
    }
}

/// Checks a LaTeX display: a math-mode fragment of letters, digits, the punctuation of
/// [`LATEX_PUNCTUATION`], spacing commands (`\,` `\;` `\:` `\!`) and the commands of
/// [`LATEX_COMMANDS`], with balanced braces. Anything else (`%`, `#`, `$`, `&`, `~`, `\\`,
/// `^^` notation, `\input`, `\write18`, a line break) is refused: the display is written into
/// the LaTeX output as it is.
pub(crate) fn latex_display(s: &str) -> Result<(), String> {
    let refuse = |why: String| {
        Err(format!(
            "the LaTeX display {s:?} {why}: a LaTeX display is written into the output as it \
             is, so it may use only letters, digits, `{LATEX_PUNCTUATION}`, `\\,` `\\;` `\\:` \
             `\\!`, and the commands of letters, accents and fonts (such as `\\Lambda`, \
             `\\dot`, `\\mathrm`)"
        ))
    };
    if s.contains("^^") {
        return refuse("uses TeX's `^^` character notation".into());
    }
    let mut depth = 0usize;
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' => {
                let mut word = String::new();
                while let Some(&n) = chars.peek().filter(|n| n.is_ascii_alphabetic()) {
                    word.push(n);
                    chars.next();
                }
                if word.is_empty() {
                    match chars.next() {
                        Some(',' | ';' | ':' | '!') => {}
                        Some(n) => return refuse(format!("uses the control symbol `\\` {n:?}")),
                        None => return refuse("ends in a backslash".into()),
                    }
                } else if !LATEX_COMMANDS.contains(&word.as_str()) {
                    return refuse(format!("uses the command `\\{word}`"));
                }
            }
            '{' => depth += 1,
            '}' if depth == 0 => return refuse("closes a brace it did not open".into()),
            '}' => depth -= 1,
            c if c.is_alphanumeric() || LATEX_PUNCTUATION.contains(c) => {}
            c => return refuse(format!("holds the character {:?}", c)),
        }
    }
    if depth > 0 {
        return refuse("leaves a brace open".into());
    }
    Ok(())
}
