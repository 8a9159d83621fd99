//! The documents of a linearization at a steady motion and of the families of steady motions,
//! each family with the linearization along it.

use super::derivation::subscript;
use super::display::Display;
use super::document::{Document, Fact, Item, Label, Layout, Relation, Section, Shown, Status};
use crate::Equations;
use omni_core::algebra::{Format, Printer, RatFunc, Symbols, Var};
use omni_core::analysis::shape::ShapeValue;
use omni_core::analysis::steady::{Family, Opening, SteadyMotions};
use omni_core::analysis::Linearization;

fn var_label(symbols: &Symbols, v: Var) -> Label {
    let p = Printer::new(symbols);
    let e = RatFunc::var(v);
    Label::new(p.print(&e, Format::Unicode), p.print(&e, Format::Latex))
}

fn var_name(symbols: &Symbols, v: Var) -> String {
    symbols.get_var(v).name.clone()
}

/// The point ν = (…) as a list `ν_α = value`.
fn point_section(eq: &Equations, symbols: &Symbols, point: &[RatFunc], heading: &str) -> Section {
    let mut s = Section::new("point", Some(Label::plain(heading)), Layout::List);
    for (a, e) in point.iter().enumerate() {
        s.expr(a.to_string(), var_label(symbols, eq.spec().nu(a)), e);
    }
    s
}

/// The shape coordinates of a point (their cosines and sines), after its pseudovelocities.
fn shape_lines(s: &mut Section, symbols: &Symbols, shape: &[ShapeValue]) {
    for v in shape {
        let sym = symbols.get(v.coordinate);
        for (f, e) in [("cos", &v.cos), ("sin", &v.sin)] {
            s.expr(
                format!("{f}_{}", sym.name),
                Label::new(
                    format!("{f} {}", sym.unicode),
                    format!("\\{f} {}", sym.latex),
                ),
                e,
            );
        }
    }
}

/// det(μA − B) as μ^k · (positive factor) · (reduced polynomial collected in μ), when that
/// product is it (checked exactly): the form the paper writes, μ(…μ² + …μ + …).
fn factored_charpoly(d: &Display, lin: &Linearization) -> Option<Shown> {
    use omni_core::algebra::{Monomial, Poly};
    let k = i32::try_from(lin.zero_roots).ok()?;
    let mu_k = Poly::term(
        Monomial::var(lin.mu, k),
        omni_core::algebra::Q::from_integer(1.into()),
    );
    let product = &(&mu_k * &lin.positive_factor) * &lin.reduced;
    if product != lin.charpoly || lin.reduced.is_constant() {
        return None;
    }
    let mut factors = Vec::new();
    if k > 0 {
        factors.push(d.expr(&RatFunc::from(mu_k)));
    }
    if !lin.positive_factor.is_one() {
        factors.push(d.expr(&RatFunc::from(lin.positive_factor.clone())));
    }
    factors.push(d.collected(&lin.reduced, lin.mu));
    // A product's factors carry no sign and are not numbers (display.rs's invariant).
    if factors.iter().any(|f| {
        matches!(
            f,
            super::display::Node::Neg(_) | super::display::Node::Number(_)
        )
    }) {
        return None;
    }
    Some(Shown::Display(super::display::Node::Product {
        coeff: omni_core::algebra::Q::from_integer(1.into()),
        factors,
        denominator: Vec::new(),
    }))
}

/// The stability part of a linearization: det(μA − B), zero roots, Hurwitz determinants
/// (collected in `by` when given) and the Liénard–Chipart conditions. `full` adds B, the
/// positive factor and the reduced polynomial (the report of one point, not of a family).
fn stability(eq: &Equations, lin: &Linearization, by: Option<Var>, full: bool) -> Vec<Item> {
    // The model's abbreviations (A₁A₃ − κ²A₃²): the point's table extends the model's.
    let abbr = super::derivation::abbreviations(eq.spec());
    let d = Display::with_abbreviations(&lin.symbols, &abbr);
    let mut hurwitz = Section::new("hurwitz", None, Layout::List);
    for (k, h) in lin.hurwitz.iter().enumerate() {
        hurwitz.formula(
            k.to_string(),
            Label::new(
                format!("Δ{}", subscript(k + 1)),
                format!("\\Delta_{{{}}}", k + 1),
            ),
            collected(&d, h, by),
        );
    }
    vec![
        Item::Group(characteristic(&d, lin, full)),
        Item::Group(hurwitz),
        Item::Group(conditions(&d, lin)),
        Item::Group(verdict(lin)),
    ]
}

/// `e` collected in `x` when it is a polynomial in it, else as displayed.
fn collected(d: &Display, e: &RatFunc, x: Option<Var>) -> Shown {
    match x {
        Some(x) if e.denom().is_one() && e.numer().contains(x) => {
            Shown::Display(d.collected(e.numer(), x))
        }
        _ => Shown::Display(d.expr(e)),
    }
}

/// B (when `full`), det(μA − B), its variable and what its zero roots are; with `full` the
/// positive factor and the reduced polynomial.
fn characteristic(d: &Display, lin: &Linearization, full: bool) -> Section {
    let mu = var_label(&lin.symbols, lin.mu);
    let mut head = Section::new("linearization", None, Layout::Inline);
    if full {
        head.items.push(Item::Matrix {
            key: "jacobian".into(),
            label: Label::new("B", "B"),
            rows: (0..lin.jacobian.nrows())
                .map(|i| lin.jacobian.row(i).to_vec())
                .collect(),
        });
    }
    let charpoly = if full {
        factored_charpoly(d, lin).unwrap_or_else(|| Shown::Poly(lin.charpoly.clone()))
    } else {
        Shown::Collected(lin.charpoly.clone(), lin.mu)
    };
    head.formula(
        "charpoly",
        Label::new(
            format!("det({}A − B)", mu.unicode),
            format!("\\det({} \\mathbf{{A}} - B)", mu.latex),
        ),
        charpoly,
    );
    head.data("variable", Fact::Words(var_name(&lin.symbols, lin.mu)));
    if let Some(note) = zero_root_note(lin, full) {
        head.note(Label::plain(note));
    }
    head.data("zero_roots", Fact::Count(lin.zero_roots));
    head.data("kernel_dimension", Fact::Count(lin.kernel_dimension));
    head.data("kernel_steady", Fact::Flag(lin.kernel_steady));
    if full {
        head.formula(
            "positive_factor",
            Label::plain("positive factor"),
            Shown::Poly(lin.positive_factor.clone()),
        );
        head.formula(
            "reduced",
            Label::plain("reduced"),
            collected(d, &RatFunc::from(lin.reduced.clone()), Some(lin.mu)),
        );
    }
    head
}

/// What the zero roots of det(μA − B) are: a Jordan block, not steady motions, or a manifold
/// of equilibria (shown for one point always, along a family only when there are zero roots).
fn zero_root_note(lin: &Linearization, full: bool) -> Option<String> {
    if lin.has_jordan_block() {
        Some(format!(
            "zero roots: {}, but the kernel of B has dimension {} only: the zero root has a \
             Jordan block",
            lin.zero_roots, lin.kernel_dimension
        ))
    } else if lin.zero_roots > 0 && !lin.kernel_steady {
        Some(format!(
            "zero roots: {} (the kernel of B has dimension {}, but F does not vanish along it: \
             not a family of steady motions through the point)",
            lin.zero_roots, lin.kernel_dimension
        ))
    } else if full || lin.zero_roots > 0 {
        Some(format!(
            "zero roots: {} ({} from the kernel of B: a manifold of equilibria)",
            lin.zero_roots, lin.kernel_dimension
        ))
    } else {
        None
    }
}

/// The Liénard–Chipart conditions, or why there are none.
fn conditions(d: &Display, lin: &Linearization) -> Section {
    let mut conditions = Section::new(
        "conditions",
        Some(Label::plain(
            "asymptotic stability of the reduced roots (Liénard–Chipart)",
        )),
        Layout::List,
    );
    for c in &lin.conditions {
        conditions.condition(collected(d, c, None), Relation::Positive, Status::Needed);
    }
    if lin.conditions.is_empty() && !lin.violated {
        if lin.reduced.degree(lin.mu).unwrap_or(0) == 0 {
            conditions.note(Label::plain("none: every root is a zero root"));
        } else {
            conditions.note(Label::plain(
                "every condition holds under the declared signs",
            ));
        }
    }
    if lin.unstable {
        conditions.note(Label::plain(
            "a coefficient is negative under the declared signs: a root has positive real \
             part, unstable",
        ));
    } else if lin.violated {
        conditions.note(Label::plain(
            "a condition fails under the declared signs (it is ≤ 0): not every root is in the \
             open left half-plane, so the linearization proves no asymptotic stability; roots \
             on the imaginary axis (a zero coefficient or determinant) are a critical case it \
             does not decide",
        ));
    }
    conditions
}

/// The verdict: violated, and the critical cases the linear approximation does not decide.
fn verdict(lin: &Linearization) -> Section {
    let mut tail = Section::new("verdict", None, Layout::Inline);
    if lin.has_jordan_block() {
        let extra = match lin.jordan_zero_roots() {
            1 => "1 zero root beyond the kernel of B forms".to_string(),
            k => format!("{k} zero roots beyond the kernel of B form"),
        };
        tail.note(Label::plain(format!(
            "critical case: {extra} a Jordan block, so the linear approximation grows \
             secularly (like a power of t); the linearization does not decide stability"
        )));
    }
    if lin.zero_roots > 0 && !lin.kernel_steady && !lin.has_jordan_block() {
        tail.note(Label::plain(
            "critical case: the zero root is not explained by steady motions along the kernel \
             of B, so the linear approximation does not decide stability; the nonlinear terms \
             do (a curved family of steady motions tangent to the kernel, which `omni steady` \
             would find, would make it neutral)",
        ));
    }
    tail.data("violated", Fact::Flag(lin.violated));
    tail.data("unstable", Fact::Flag(lin.unstable));
    tail.data("jordan_block", Fact::Flag(lin.has_jordan_block()));
    tail
}

/// The document of a linearization at one point.
pub fn linearization(eq: &Equations, lin: &Linearization, collect: Option<&str>) -> Document {
    let by = collect.and_then(|n| lin.symbols.var_named(n));
    let mut point = point_section(eq, &lin.symbols, &lin.point, "at the steady motion");
    shape_lines(&mut point, &lin.symbols, &lin.shape);
    let mut sections = vec![model_name(eq), point];
    for item in stability(eq, lin, by, true) {
        if let Item::Group(g) = item {
            sections.push(g);
        }
    }
    Document {
        symbols: lin.symbols.clone(),
        title: Label::words(
            format!("model {}: A δν̇ = B δν", eq.spec().name),
            &format!("model {}", eq.spec().name),
        ),
        sections,
    }
}

/// The model's name, for JSON.
fn model_name(eq: &Equations) -> Section {
    let mut s = Section::new("model", None, Layout::Inline);
    s.data("model", Fact::Words(eq.spec().name.clone()));
    s
}

fn assignments(
    key: &str,
    heading: Option<&str>,
    symbols: &Symbols,
    list: &[(Var, RatFunc)],
) -> Section {
    let mut s = Section::new(key, heading.map(Label::plain), Layout::Object);
    for (v, e) in list {
        s.expr(var_name(symbols, *v), var_label(symbols, *v), e);
    }
    s
}

fn curve(st: &SteadyMotions, c: &omni_core::analysis::steady::Curve) -> Section {
    let sy = &st.symbols;
    let (inp, par) = (var_label(sy, c.input), var_label(sy, c.parameter));
    let mut s = Section::new(
        "curve",
        Some(Label::new(
            format!("curve in the ({}, {}) plane", inp.unicode, par.unicode),
            format!(
                "\\text{{curve in the }}({}, {})\\text{{ plane}}",
                inp.latex, par.latex
            ),
        )),
        Layout::Object,
    );
    s.data("input", Fact::Words(var_name(sy, c.input)));
    s.data("parameter", Fact::Words(var_name(sy, c.parameter)));
    s.formula(
        "input_value",
        inp.clone(),
        Shown::collected_in(&c.input_value, Some(c.parameter)),
    );
    let mut on = Section::new("solved", Some(Label::plain("on it")), Layout::Object);
    for (v, e) in &c.solved {
        on.formula(
            var_name(sy, *v),
            var_label(sy, *v),
            Shown::collected_in(e, Some(c.parameter)),
        );
    }
    s.items.push(Item::Group(on));
    let mut fold_at = Section::new(
        "fold_condition",
        Some(Label::plain("folds where")),
        Layout::Inline,
    );
    fold_at.keyed_condition(
        "fold_equation",
        Shown::Poly(c.fold_equation.clone()),
        Relation::Zero,
        Status::Needed,
    );
    s.items.push(Item::Group(fold_at));
    let mut folds = Section::new("folds", None, Layout::List);
    for fold in &c.folds {
        let mut g = Section::new("fold", Some(Label::plain("fold")), Layout::Object);
        g.expr("parameter", par.clone(), &fold.parameter);
        g.expr("input", inp.clone(), &fold.input);
        g.expr("curvature", Label::plain("curvature"), &fold.curvature);
        let (word, text) = match &fold.opens {
            Ok(Opening::TowardsLarger) => {
                ("larger", format!("opens towards larger {}", inp.unicode))
            }
            Ok(Opening::TowardsSmaller) => {
                ("smaller", format!("opens towards smaller {}", inp.unicode))
            }
            Err(e) => ("unknown", format!("side unknown: {e}")),
        };
        g.data("opens", Fact::Words(word.into()));
        g.note(Label::plain(text));
        folds.items.push(Item::Group(g));
    }
    s.items.push(Item::Group(folds));
    s
}

/// Family `k` of the steady motions: its equations, relations, conditions, the solved and
/// free unknowns, its point, shape values, curve, and the linearization along it.
fn family(eq: &Equations, st: &SteadyMotions, k: usize, fam: &Family, by: Option<Var>) -> Section {
    let sy = &st.symbols;
    let mut g = Section::new(
        "family",
        Some(Label::plain(format!("family {}", k + 1))),
        Layout::Object,
    );
    let mut eqs = Section::new("equations", None, Layout::List);
    for e in &fam.equations {
        let shown = match fam.free.iter().find(|&&x| e.contains(x)) {
            Some(&x) => Shown::Collected(e.clone(), x),
            None => Shown::Poly(e.clone()),
        };
        eqs.condition(shown, Relation::Zero, Status::Needed);
    }
    g.items.push(Item::Group(eqs));
    g.items.push(Item::Group(assignments(
        "relations",
        Some("needs"),
        sy,
        &fam.relations,
    )));
    let mut implicit = Section::new(
        "implicit_relations",
        Some(Label::plain("needs")),
        Layout::List,
    );
    for e in &fam.implicit_relations {
        implicit.condition(Shown::Poly(e.clone()), Relation::Zero, Status::Needed);
    }
    g.items.push(Item::Group(implicit));
    let mut nonzero = Section::new("nonzero", Some(Label::plain("where")), Layout::List);
    for e in &fam.nonzero {
        nonzero.condition(Shown::Poly(e.clone()), Relation::NonZero, Status::Assumed);
    }
    g.items.push(Item::Group(nonzero));
    g.items
        .push(Item::Group(assignments("solved", None, sy, &fam.solved)));
    if !fam.free.is_empty() {
        g.fact("free", Label::plain("free"), names(sy, &fam.free));
    }
    g.data("point", Fact::Exprs(fam.point.clone()));
    if !fam.shape.is_empty() {
        let mut shape = Section::new("shape", Some(Label::plain("shape")), Layout::List);
        shape_lines(&mut shape, sy, &fam.shape);
        g.items.push(Item::Group(shape));
    }
    if let Some(c) = &fam.curve {
        g.items.push(Item::Group(curve(st, c)));
    }
    match st.linearize(eq, fam) {
        Ok(lin) => {
            let mut l = Section::new("stability", None, Layout::Inline);
            l.items = stability(eq, &lin, by, false);
            g.items.push(Item::Group(l));
        }
        Err(e) => {
            g.fact(
                "linearization_error",
                Label::plain("no linearization"),
                Fact::Words(e.to_string()),
            );
        }
    }
    g
}

/// Variables as names with their Unicode and LaTeX forms.
fn names(sy: &Symbols, vars: &[Var]) -> Fact {
    Fact::Names(
        vars.iter()
            .map(|&v| {
                let l = var_label(sy, v);
                (var_name(sy, v), l.unicode, l.latex)
            })
            .collect(),
    )
}

/// The document of the steady motions: the unknowns and given relations, then each family with
/// its equations, conditions, curve data and the linearization along it.
pub fn steady(eq: &Equations, st: &SteadyMotions, collect: Option<&str>) -> Document {
    let sy = &st.symbols;
    let by = collect.and_then(|n| sy.var_named(n));
    let mut sections = vec![
        model_name(eq),
        point_section(eq, sy, &st.point, "pseudovelocities in the unknowns"),
    ];
    let mut unknowns = Section::new("unknowns", None, Layout::Inline);
    unknowns.data("unknowns", names(sy, &st.unknowns));
    sections.push(unknowns);
    sections.push(assignments("given", Some("given"), sy, &st.given));
    let mut families = Section::new("families", None, Layout::List);
    for (k, fam) in st.families.iter().enumerate() {
        families.items.push(Item::Group(family(eq, st, k, fam, by)));
    }
    sections.push(families);
    Document {
        symbols: sy.clone(),
        title: Label::words(
            format!("model {}: steady motions, F(ν) = 0", eq.spec().name),
            &format!("model {}: steady motions", eq.spec().name),
        ),
        sections,
    }
}
