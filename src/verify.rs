//! `omni verify`: every claim of a paper, transcribed as printed in a claims file, decided by
//! derivation at run time. A claim is evaluated on its model ([`select`]), compared exactly
//! ([`compare`]); when it differs, the smallest edit of the printed formula that makes it agree
//! is searched for ([`edit`]). The verdicts, derived forms and corrections exist only in the
//! [`Report`] this builds; [`report`] renders it as a text table, Markdown and JSON.

pub mod claims;
pub mod compare;
pub mod edit;
pub mod facts;
pub mod report;
pub mod select;

use crate::report::document::Shown;
use crate::Equations;
use claims::{parse_shape, Claim, ClaimFile, Comparison, Shape};
use omni_core::algebra::{RatFunc, SymbolKind, Symbols};
use select::Selected;

/// The claims of the reference paper, as printed (the binary carries them).
pub const PAPER_CLAIMS: &str = include_str!("../claims/omniwheel-paper.claims");

/// The name the paper's claims file is reported under.
pub const PAPER_CLAIMS_NAME: &str = "claims/omniwheel-paper.claims";

/// A verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The printed formula is what the derivation gives.
    Agrees,
    /// It is not.
    Differs,
    /// The engine does not decide it (the evidence says why).
    Unverifiable,
}

impl Verdict {
    /// The spelling in the reports.
    pub fn key(self) -> &'static str {
        match self {
            Verdict::Agrees => "agrees",
            Verdict::Differs => "differs",
            Verdict::Unverifiable => "unverifiable",
        }
    }
}

/// The smallest edit found that makes a printed formula agree.
#[derive(Clone, Debug, PartialEq)]
pub struct Correction {
    /// The edit, in words.
    pub edit: String,
    /// The corrected printed formula in the ASCII syntax (with its changed definitions).
    pub text: String,
    /// The corrected formula's value.
    pub value: Option<Shape<RatFunc>>,
}

/// One decided claim.
#[derive(Clone, Debug)]
pub struct Check {
    /// The claim as transcribed.
    pub claim: Claim,
    /// The symbols of the derived and printed values.
    pub symbols: Symbols,
    /// The printed formula, parsed.
    pub printed: Option<Shape<RatFunc>>,
    /// The derived quantity as shown.
    pub derived: Option<Shape<Shown>>,
    /// The verdict.
    pub verdict: Verdict,
    /// A correction, for a claim that differs, when the search finds one.
    pub correction: Option<Correction>,
    /// One line of evidence.
    pub evidence: String,
}

/// The verification of one claims file.
#[derive(Clone, Debug)]
pub struct Report {
    /// The paper's title.
    pub paper: String,
    /// Where its text is.
    pub source: String,
    /// The checks in file order.
    pub checks: Vec<Check>,
}

impl Report {
    /// (agrees, differs, unverifiable).
    pub fn summary(&self) -> (usize, usize, usize) {
        let n = |v: Verdict| self.checks.iter().filter(|c| c.verdict == v).count();
        (
            n(Verdict::Agrees),
            n(Verdict::Differs),
            n(Verdict::Unverifiable),
        )
    }
}

/// Resolves a claim's model name.
pub type ModelLookup<'a> = &'a dyn Fn(&str) -> Option<&'static Equations>;

/// The built-in models by name.
pub fn builtin_model(name: &str) -> Option<&'static Equations> {
    crate::models::find(name).map(|b| (b.equations)())
}

/// Verifies the paper's claims on the built-in models.
pub fn verify_paper() -> Result<Report, claims::ClaimError> {
    let file = claims::parse(PAPER_CLAIMS_NAME, PAPER_CLAIMS)?;
    Ok(verify(&file, &builtin_model))
}

/// Verifies every claim of a parsed file; `models` resolves the model names.
pub fn verify(file: &ClaimFile, models: ModelLookup) -> Report {
    Report {
        paper: file.paper.clone(),
        source: file.source.clone(),
        checks: file.claims.iter().map(|c| check(file, c, models)).collect(),
    }
}

/// Whether a comparison matches the printed entries with the derived ones one to one.
fn entrywise(c: &Comparison) -> bool {
    matches!(
        c,
        Comparison::Equal
            | Comparison::PositiveFactor
            | Comparison::ConstantFactor
            | Comparison::Substitution(_)
    )
}

fn unverifiable(c: &Claim, symbols: Symbols, why: String) -> Check {
    Check {
        claim: c.clone(),
        symbols,
        printed: None,
        derived: None,
        verdict: Verdict::Unverifiable,
        correction: None,
        evidence: why,
    }
}

/// An edit that makes the claim agree: the entries, the claim's definitions, the parsed
/// entries.
type Edited = (Vec<String>, Vec<(String, String)>, Vec<RatFunc>);

/// Names of the functions of the ASCII syntax (never factors).
const FUNCTIONS: [&str; 6] = ["dot", "ddot", "cos", "sin", "tan", "sqrt"];

/// Decides one claim.
pub fn check(file: &ClaimFile, c: &Claim, models: ModelLookup) -> Check {
    match Claimed::new(file, c, models) {
        Ok(claimed) => claimed.decide(),
        Err(Undecided { symbols, why }) => unverifiable(c, symbols, why),
    }
}

/// Why the engine does not decide a claim before it is judged, and the symbols its check
/// carries.
struct Undecided {
    /// The symbols known at that point.
    symbols: Symbols,
    /// Why, in one line.
    why: String,
}

/// The claim's model and its derived quantity, or why there is none.
fn selected(c: &Claim, models: ModelLookup) -> Result<(&'static Equations, Selected), Undecided> {
    let none = |why: String| Undecided {
        symbols: Symbols::new(),
        why,
    };
    if c.compare == Comparison::Unverifiable {
        return Err(none(c.reason.clone().unwrap_or_default()));
    }
    let (Some(model), Some(selector)) = (&c.model, &c.select) else {
        return Err(none("no model or selector".into()));
    };
    let Some(eq) = models(model) else {
        return Err(none(format!("no model named `{model}`")));
    };
    let mut base = eq.spec().symbols.clone();
    for (n, s) in &c.symbols {
        base.add(n, SymbolKind::Other, *s);
    }
    match select::select(eq, &base, selector) {
        Ok(sel) => Ok((eq, sel)),
        Err(e) => Err(Undecided {
            symbols: base,
            why: format!("the selector `{selector}` fails: {e}"),
        }),
    }
}

/// The derived quantity as the reports show it: collected in the variable of a comparison of
/// roots or exponents. A stability class is four counts, not a formula: the evidence says it
/// in words.
fn shown_derived(c: &Claim, sel: &Selected, symbols: &Symbols) -> Option<Shape<Shown>> {
    let collect_in = match &c.compare {
        Comparison::Roots(x) | Comparison::Exponents(x) => symbols.var_named(x),
        _ => None,
    };
    match c.compare {
        Comparison::AsymptoticallyStable { .. } => None,
        _ => sel
            .value
            .try_map(|e| Ok::<_, ()>(Shown::collected_in(e, collect_in)))
            .ok(),
    }
}

/// The printed side of a claim: its shape, its entries as text, and the entries parsed
/// (with the definitions `defs`) in the selector's table `symbols`.
type PrintedSide = (Option<Shape<String>>, Vec<String>, Option<Vec<RatFunc>>);

/// The claim's print read, or why it cannot be: it does not parse, or an entrywise
/// comparison has it in another shape than the derived one.
fn printed_side(
    c: &Claim,
    sel: &Selected,
    symbols: &Symbols,
    defs: &[(String, String)],
) -> Result<PrintedSide, Undecided> {
    let fail = |why: String| Undecided {
        symbols: symbols.clone(),
        why,
    };
    let shape = match c.printed.as_deref().map(parse_shape) {
        Some(Ok(s)) => Some(s),
        Some(Err(e)) => return Err(fail(format!("the printed value: {e}"))),
        None => None,
    };
    // An entrywise comparison needs the print in the derived shape: a vector of four entries
    // printed for a 2 × 2 matrix says nothing about its rows.
    if let (Some(s), true) = (&shape, entrywise(&c.compare)) {
        let (printed, derived) = (s.dimensions(), sel.value.dimensions());
        if printed != derived {
            let selector = c.select.as_deref().unwrap_or_default();
            return Err(fail(format!(
                "the print is {printed} and `{selector}` is {derived}: write the print in the \
                 derived shape"
            )));
        }
    }
    let entries: Vec<String> = shape
        .as_ref()
        .map(|s| s.entries().into_iter().cloned().collect())
        .unwrap_or_default();
    let printed = match &shape {
        Some(_) => match compare::parse_entries(symbols, defs, &entries) {
            Ok(p) => Some(p),
            Err(e) => return Err(fail(format!("the printed formula does not parse: {e}"))),
        },
        None => None,
    };
    Ok((shape, entries, printed))
}

/// A claim on its way to a verdict: its model, the derived quantity, the printed side as read
/// and the tables the two sides live in.
struct Claimed<'a> {
    /// The claims file (its abbreviations).
    file: &'a ClaimFile,
    /// The claim.
    c: &'a Claim,
    /// Its model.
    eq: &'static Equations,
    /// The derived quantity.
    sel: Selected,
    /// The selector's table, which both sides are parsed in.
    symbols: Symbols,
    /// The same table with the claim's sign assumptions (only its signs are read).
    signs: Symbols,
    /// The derived quantity as shown.
    derived: Option<Shape<Shown>>,
    /// The file's definitions, then the claim's own.
    defs: Vec<(String, String)>,
    /// The print's shape, when there is a print.
    shape: Option<Shape<String>>,
    /// The printed entries as text, in reading order.
    entries: Vec<String>,
    /// The printed entries, parsed.
    printed: Option<Vec<RatFunc>>,
}

impl<'a> Claimed<'a> {
    /// The claim evaluated on its model and its print read, or why the engine does not
    /// decide it.
    fn new(file: &'a ClaimFile, c: &'a Claim, models: ModelLookup) -> Result<Self, Undecided> {
        let (eq, sel) = selected(c, models)?;
        // Expressions are parsed in the selector's table; the assumptions only change the signs
        // the sign machinery reads (a variable's role must not change between the two sides).
        let symbols = sel.symbols.clone();
        let signs = compare::with_signs(&sel.symbols, &c.assume).map_err(|why| Undecided {
            symbols: symbols.clone(),
            why,
        })?;
        let derived = shown_derived(c, &sel, &symbols);
        let defs: Vec<(String, String)> = file
            .defines
            .iter()
            .chain(&c.definitions)
            .map(|d| (d.name.clone(), d.value.clone()))
            .collect();
        let (shape, entries, printed) = printed_side(c, &sel, &symbols, &defs)?;
        Ok(Claimed {
            file,
            c,
            eq,
            sel,
            symbols,
            signs,
            derived,
            defs,
            shape,
            entries,
            printed,
        })
    }

    /// The claim's comparison of the derived quantity with printed entries `p`.
    fn judge(&self, p: Option<&[RatFunc]>) -> Result<compare::Judgement, String> {
        compare::judge(
            &self.c.compare,
            &self.sel.value,
            p,
            &self.symbols,
            &self.signs,
            self.sel.motions.as_ref(),
            self.sel.fact.as_ref(),
        )
    }

    /// The verdict on the print; for a print that differs, the search for a correction.
    fn decide(self) -> Check {
        let printed = self
            .shape
            .as_ref()
            .zip(self.printed.as_ref())
            .map(|(s, p)| s.rebuild(p));
        let j = match self.judge(self.printed.as_deref()) {
            // The selector's account of how the quantity was derived completes the evidence.
            Ok(mut j) => {
                if !self.sel.how.is_empty() {
                    j.evidence = format!("{}; {}", j.evidence, self.sel.how.join("; "));
                }
                j
            }
            Err(why) => {
                let mut k = unverifiable(self.c, self.symbols, why);
                k.derived = self.derived;
                k.printed = printed;
                return k;
            }
        };
        if j.holds {
            return Check {
                claim: self.c.clone(),
                symbols: self.symbols,
                printed,
                derived: self.derived,
                verdict: Verdict::Agrees,
                correction: None,
                evidence: j.evidence,
            };
        }
        let (correction, searched) = match &self.shape {
            Some(shape) => self.correction(shape),
            None => (None, None),
        };
        let mut evidence = j.evidence;
        if let (None, Some(total)) = (&correction, searched) {
            evidence = format!(
                "{evidence}; the search for a one-edit correction tried the first \
                 {CORRECTION_CANDIDATES} of its {total} candidates"
            );
        }
        Check {
            claim: self.c.clone(),
            symbols: self.symbols,
            printed,
            derived: self.derived,
            verdict: Verdict::Differs,
            correction,
            evidence,
        }
    }

    /// The search over single edits of the printed entries and the claim's own definitions,
    /// within a bound on the candidates tried: the first correction that makes the claim
    /// agree, and how many candidates there were when the bound cut them.
    fn correction(&self, shape: &Shape<String>) -> (Option<Correction>, Option<usize>) {
        let (global, own) = self
            .defs
            .split_at(self.defs.len() - self.c.definitions.len());
        // Targets: the entries, then the claim's own definitions.
        let mut targets: Vec<String> = self.entries.clone();
        targets.extend(own.iter().map(|(_, v)| v.clone()));
        let (candidates, searched) = self.candidates(&targets);
        let found = candidates.iter().find_map(|e| {
            self.try_edit(e, &targets, global, own)
                .map(|edited| corrected(shape, e, edited, own))
        });
        (found, searched)
    }

    /// The candidate edits of the targets, cheapest kinds first, cut at
    /// [`CORRECTION_CANDIDATES`] (with their number when cut).
    fn candidates(&self, targets: &[String]) -> (Vec<edit::Edit>, Option<usize>) {
        let spec = self.eq.spec();
        let mut factor_names: Vec<String> = spec
            .symbols
            .iter()
            .filter(|(_, s)| s.kind == SymbolKind::Parameter)
            .map(|(_, s)| s.name.clone())
            .collect();
        factor_names.extend(self.file.defines.iter().map(|d| d.name.clone()));
        let factors = edit::factor_forms(&factor_names);
        let coordinates: Vec<String> = spec
            .coordinates
            .iter()
            .map(|&i| spec.symbols.get(i).name.clone())
            .collect();
        let mut candidates: Vec<edit::Edit> = Vec::new();
        for (i, t) in targets.iter().enumerate() {
            candidates.extend(edit::edits_of(i, t, &factors, &coordinates, &FUNCTIONS));
        }
        candidates.extend(edit::rescalings(
            targets,
            &factor_names_for_rescale(targets, &self.symbols),
            &factors,
        ));
        if self.entries.len() > 1 {
            candidates.extend(edit::swaps(&self.entries));
        }
        let mut searched = None;
        if candidates.len() > CORRECTION_CANDIDATES {
            searched = Some(candidates.len());
            candidates.truncate(CORRECTION_CANDIDATES);
        }
        (candidates, searched)
    }

    /// The edit `e` of the targets (the entries, then the claim's own definitions `own`, after
    /// the file's `global` ones) when it makes the claim agree.
    fn try_edit(
        &self,
        e: &edit::Edit,
        targets: &[String],
        global: &[(String, String)],
        own: &[(String, String)],
    ) -> Option<Edited> {
        let n = self.entries.len();
        let mut t = targets.to_vec();
        for (i, s) in &e.texts {
            t[*i] = s.clone();
        }
        let mut d = global.to_vec();
        d.extend(
            own.iter()
                .zip(&t[n..])
                .map(|((k, _), v)| (k.clone(), v.clone())),
        );
        let p = compare::parse_entries(&self.symbols, &d, &t[..n]).ok()?;
        let ok = self.judge(Some(&p)).ok()?.holds;
        ok.then(|| (t[..n].to_vec(), d[global.len()..].to_vec(), p))
    }
}

/// The correction an edit `e` that makes the claim agree amounts to: the corrected print in
/// the print's shape, with the claim's definitions it changed (`own` as they were).
fn corrected(
    shape: &Shape<String>,
    e: &edit::Edit,
    (entries, defs, parsed): Edited,
    own: &[(String, String)],
) -> Correction {
    let mut text = shape_text(&shape.rebuild(&entries));
    let changed: Vec<String> = defs
        .iter()
        .zip(own)
        .filter(|(a, b)| a.1 != b.1)
        .map(|(a, _)| format!("{} = {}", a.0, a.1))
        .collect();
    if !changed.is_empty() {
        text = format!("{text} where {}", changed.join(", "));
    }
    Correction {
        edit: e.description.clone(),
        text,
        value: Some(shape.rebuild(&parsed)),
    }
}

/// The most candidate edits the correction search of one claim tries (each is parsed and
/// judged): a printed formula of hundreds of terms has tens of thousands.
pub const CORRECTION_CANDIDATES: usize = 2000;

/// The symbols of the printed targets that a consistent rescaling may apply to: those that
/// are not functions.
fn factor_names_for_rescale(targets: &[String], symbols: &Symbols) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for (_, s) in symbols.iter() {
        let is_state_or_param = matches!(
            s.kind,
            SymbolKind::Parameter
                | SymbolKind::Pseudovelocity
                | SymbolKind::Input
                | SymbolKind::Other
        );
        if is_state_or_param
            && !FUNCTIONS.contains(&s.name.as_str())
            && targets.iter().any(|t| {
                t.split(|ch: char| !(ch.is_ascii_alphanumeric() || ch == '_'))
                    .any(|w| w == s.name)
            })
        {
            out.push(s.name.clone());
        }
    }
    out
}

/// A shape of ASCII entries in the claims syntax: `a`, `[a, b]`, `[[a, b], [c, d]]`.
pub fn shape_text(s: &Shape<String>) -> String {
    match s {
        Shape::Scalar(x) => x.clone(),
        Shape::Vector(v) => format!("[{}]", v.join(", ")),
        Shape::Matrix(m) => format!(
            "[{}]",
            m.iter()
                .map(|r| format!("[{}]", r.join(", ")))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}
