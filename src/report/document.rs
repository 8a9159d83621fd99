//! The report document: what a derivation, a linearization or a family of steady motions
//! says, as typed data (sections, named formulas, matrices, conditions with their proof
//! status, facts), independent of how it is shown. The renderers (`text`, `json`, `latex`)
//! walk this one form; a new result type only builds a document.

use super::display::{Display, Node};
use omni_core::algebra::{Format, Poly, Printer, RatFunc, Symbols, Var};

/// A name as people read it: the Unicode and the LaTeX spelling.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Label {
    /// Unicode (`mass matrix A`, `ν̇₁`).
    pub unicode: String,
    /// LaTeX (`\mathbf{A}`, `\dot{\nu}_{1}`).
    pub latex: String,
}

impl Label {
    /// A label with both spellings.
    pub fn new(unicode: impl Into<String>, latex: impl Into<String>) -> Self {
        Label {
            unicode: unicode.into(),
            latex: latex.into(),
        }
    }

    /// A label spelled the same in both forms (plain words; in LaTeX `\text{…}` of the words
    /// escaped by [`super::escape::latex_text`], since they may hold a user's name).
    pub fn plain(text: impl Into<String>) -> Self {
        let t = text.into();
        Label::words(t.clone(), &t)
    }

    /// A label with its Unicode spelling and, in LaTeX, the words `words` in `\text{…}`
    /// (escaped by [`super::escape::latex_text`]).
    pub fn words(unicode: impl Into<String>, words: &str) -> Self {
        Label {
            unicode: unicode.into(),
            latex: format!("\\text{{{}}}", super::escape::latex_text(words)),
        }
    }
}

/// An expression with the way it is shown.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Shown {
    /// A rational function, displayed with its common factors taken out (see `display.rs`).
    Expr(RatFunc),
    /// A polynomial, displayed as [`Shown::Expr`].
    Poly(Poly),
    /// A polynomial collected in the powers of a variable, highest first.
    Collected(Poly, Var),
    /// A linear combination Σ c_k·n_k of named objects (a Pfaffian form in the dq_i, a
    /// combination of constraint forms): coefficient and (Unicode, LaTeX, ASCII) name.
    Combination(Vec<(RatFunc, [String; 3])>),
    /// A display tree built with the model's abbreviations or a quadratic form (ASCII writes
    /// its value without them, so that it parses back with the symbol table alone).
    Display(Node),
    /// A matrix of display trees (the mass matrix in the model's abbreviations).
    Matrix(Vec<Vec<Node>>),
}

impl Shown {
    /// A rational function collected in `x` when it is a polynomial in it, as it is otherwise
    /// (and when there is no `x`).
    pub fn collected_in(e: &RatFunc, x: Option<Var>) -> Shown {
        match x {
            Some(x) if e.denom().is_one() && e.numer().contains(x) => {
                Shown::Collected(e.numer().clone(), x)
            }
            _ => Shown::Expr(e.clone()),
        }
    }

    /// The display tree of the expression (`None` for a combination or a matrix).
    pub fn node(&self, symbols: &Symbols) -> Option<Node> {
        let d = Display::plain(symbols);
        match self {
            Shown::Expr(e) => Some(d.expr(e)),
            Shown::Poly(e) => Some(d.expr(&RatFunc::from(e.clone()))),
            Shown::Collected(e, x) => Some(d.collected(e, *x)),
            Shown::Display(n) => Some(n.clone()),
            Shown::Combination(_) | Shown::Matrix(_) => None,
        }
    }

    /// The expression in a printed form.
    pub fn print(&self, p: &Printer, f: Format) -> String {
        match self {
            Shown::Combination(terms) => {
                let k = match f {
                    Format::Unicode => 0,
                    Format::Latex => 1,
                    Format::Ascii => 2,
                };
                let t: Vec<(&RatFunc, &str)> =
                    terms.iter().map(|(c, n)| (c, n[k].as_str())).collect();
                p.combination(&t, f)
            }
            Shown::Matrix(rows) => {
                let cell = |n: &Node| match (f, n.value()) {
                    (Format::Ascii, Some(v)) => Display::plain(p.symbols()).expr(&v).render(p, f),
                    _ => n.render(p, f),
                };
                let rows: Vec<String> = rows
                    .iter()
                    .map(|r| {
                        r.iter().map(cell).collect::<Vec<_>>().join(match f {
                            Format::Latex => " & ",
                            _ => ", ",
                        })
                    })
                    .collect();
                match f {
                    Format::Latex => {
                        format!(
                            "\\begin{{pmatrix}} {} \\end{{pmatrix}}",
                            rows.join(" \\\\ ")
                        )
                    }
                    Format::Unicode => format!("({})", rows.join("; ")),
                    Format::Ascii => format!("[[{}]]", rows.join("], [")),
                }
            }
            Shown::Display(n) if f == Format::Ascii => match n.value() {
                Some(v) => Display::plain(p.symbols()).expr(&v).render(p, f),
                None => n.render(p, f),
            },
            other => match other.node(p.symbols()) {
                Some(n) => n.render(p, f),
                None => String::new(),
            },
        }
    }
}

/// The relation a condition states of its expression.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relation {
    /// `expr > 0`.
    Positive,
    /// `expr ≠ 0`.
    NonZero,
    /// `expr = 0`.
    Zero,
}

impl Relation {
    /// The relation after an expression: ` > 0`, ` ≠ 0`, ` = 0` (`\neq` in LaTeX, `!=` in ASCII).
    pub fn suffix(self, f: Format) -> &'static str {
        match (self, f) {
            (Relation::Positive, _) => " > 0",
            (Relation::Zero, _) => " = 0",
            (Relation::NonZero, Format::Unicode) => " ≠ 0",
            (Relation::NonZero, Format::Latex) => " \\neq 0",
            (Relation::NonZero, Format::Ascii) => " != 0",
        }
    }
}

/// What is known of a condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Needed for the statement (a stability condition, a relation the family requires).
    Needed,
    /// Holds on the object by construction (a nonzero factor the solver assumed).
    Assumed,
    /// Proved false under the declared signs.
    Violated,
}

impl Status {
    /// The JSON spelling.
    pub fn key(self) -> &'static str {
        match self {
            Status::Needed => "needed",
            Status::Assumed => "assumed",
            Status::Violated => "violated",
        }
    }
}

/// A condition `expr > 0` (or `≠ 0`, `= 0`) with its status.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Condition {
    /// JSON key in an object section (empty in a list).
    pub key: String,
    /// The expression.
    pub expr: Shown,
    /// What is stated of it.
    pub relation: Relation,
    /// What is known of it.
    pub status: Status,
}

/// A value that is not a formula: a count, a flag, a list of names, a sentence.
#[derive(Clone, Debug, PartialEq)]
pub enum Fact {
    /// A count.
    Count(usize),
    /// A finite f64 (a JSON number; in text its shortest round-trip form).
    Number(f64),
    /// A yes/no fact.
    Flag(bool),
    /// Names of symbols: (ASCII name, Unicode display with any sign suffix, LaTeX display).
    Names(Vec<(String, String, String)>),
    /// A sentence (the same in every form; JSON holds it as a string).
    Words(String),
    /// A list of expressions (JSON: an array of ASCII forms; text: comma-separated).
    Exprs(Vec<RatFunc>),
}

/// One entry of a section.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// `label = value`, JSON key `key`.
    Formula {
        /// JSON key (an index in a list section).
        key: String,
        /// The name shown before ` = `.
        label: Label,
        /// The value.
        value: Shown,
    },
    /// A matrix, row by row.
    Matrix {
        /// JSON key.
        key: String,
        /// The name shown before the rows.
        label: Label,
        /// The entries.
        rows: Vec<Vec<RatFunc>>,
    },
    /// A condition.
    Condition(Condition),
    /// A fact: `label: value`.
    Fact {
        /// JSON key.
        key: String,
        /// The name shown before `: `.
        label: Label,
        /// The value.
        value: Fact,
    },
    /// A sentence for people (text and LaTeX only; JSON holds the facts it rests on).
    Note(Label),
    /// A value for programs only (JSON), beside a formula that shows it to people.
    Data {
        /// JSON key.
        key: String,
        /// The value.
        value: Fact,
    },
    /// A nested section (a family of steady motions, its stability).
    Group(Section),
}

/// How a section appears in JSON.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// An object keyed by the items' keys.
    Object,
    /// An array of the items' values in order.
    List,
    /// The value of its single item (or of its items merged into the parent object).
    Inline,
}

/// A section: an optional heading and its items.
#[derive(Clone, Debug, PartialEq)]
pub struct Section {
    /// JSON key of the section (`Inline` sections put their items' keys in the parent).
    pub key: String,
    /// The heading (text: a line ending in `:`; LaTeX: a comment).
    pub heading: Option<Label>,
    /// JSON shape.
    pub layout: Layout,
    /// The entries.
    pub items: Vec<Item>,
}

impl Section {
    /// A section without items yet.
    pub fn new(key: impl Into<String>, heading: Option<Label>, layout: Layout) -> Self {
        Section {
            key: key.into(),
            heading,
            layout,
            items: Vec::new(),
        }
    }

    /// Whether the section shows anything to people (not only JSON data).
    pub fn shows(&self) -> bool {
        self.items.iter().any(|i| match i {
            Item::Data { .. } => false,
            Item::Group(g) => g.shows(),
            _ => true,
        })
    }

    /// Adds `label = value`.
    pub fn formula(&mut self, key: impl Into<String>, label: Label, value: Shown) -> &mut Self {
        self.items.push(Item::Formula {
            key: key.into(),
            label,
            value,
        });
        self
    }

    /// Adds `label = e` for a rational function.
    pub fn expr(&mut self, key: impl Into<String>, label: Label, e: &RatFunc) -> &mut Self {
        self.formula(key, label, Shown::Expr(e.clone()))
    }

    /// Adds a fact.
    pub fn fact(&mut self, key: impl Into<String>, label: Label, value: Fact) -> &mut Self {
        self.items.push(Item::Fact {
            key: key.into(),
            label,
            value,
        });
        self
    }

    /// Adds a condition.
    pub fn condition(&mut self, expr: Shown, relation: Relation, status: Status) -> &mut Self {
        self.items.push(Item::Condition(Condition {
            key: String::new(),
            expr,
            relation,
            status,
        }));
        self
    }

    /// Adds a condition under a JSON key (in an object section).
    pub fn keyed_condition(
        &mut self,
        key: impl Into<String>,
        expr: Shown,
        relation: Relation,
        status: Status,
    ) -> &mut Self {
        self.items.push(Item::Condition(Condition {
            key: key.into(),
            expr,
            relation,
            status,
        }));
        self
    }

    /// Adds a value for JSON only.
    pub fn data(&mut self, key: impl Into<String>, value: Fact) -> &mut Self {
        self.items.push(Item::Data {
            key: key.into(),
            value,
        });
        self
    }

    /// Adds a note.
    pub fn note(&mut self, text: Label) -> &mut Self {
        self.items.push(Item::Note(text));
        self
    }
}

/// A whole report: a title, the symbol table its expressions use, and sections in order.
#[derive(Clone, Debug)]
pub struct Document {
    /// The symbols of every expression in the document.
    pub symbols: Symbols,
    /// The first line (`model omniwheel (OmniVehicle)`).
    pub title: Label,
    /// The sections, in reading order.
    pub sections: Vec<Section>,
}

impl Document {
    /// The section with the given JSON key.
    pub fn section(&self, key: &str) -> Option<&Section> {
        self.sections.iter().find(|s| s.key == key)
    }

    /// A printer for the document's expressions.
    pub fn printer(&self) -> Printer<'_> {
        Printer::new(&self.symbols)
    }
}
