//! The document of a derivation: the description, L*, A, the P_α and their brackets, F, ν̇,
//! the first integrals, the invariant measure and the constraint structure, in the paper's
//! order.

use super::display::{Abbreviation, Display, Name};
use super::document::{Document, Fact, Item, Label, Layout, Section, Shown};
use crate::Equations;
use omni_core::algebra::{Format, Sign, SymbolId, SymbolKind};
use omni_core::mechanics::{IntegralKind, ModelSpec};

/// Subscript digits: 12 → ₁₂.
pub(crate) fn subscript(k: usize) -> String {
    omni_core::algebra::var::subscript_digits(&k.to_string())
}

/// The label of symbol `i` of the model's table.
pub(crate) fn symbol(spec: &ModelSpec, i: SymbolId) -> Label {
    let s = spec.symbols.get(i);
    Label::new(s.unicode.clone(), s.latex.clone())
}

/// A label `X₁` / `X_{1}` (k counted from 1).
fn indexed(unicode: &str, latex: &str, k: usize) -> Label {
    Label::new(
        format!("{unicode}{}", subscript(k)),
        format!("{latex}_{{{k}}}"),
    )
}

/// Names of symbols with their sign assumption in the Unicode display (`M > 0`).
fn names(spec: &ModelSpec, idx: impl Iterator<Item = SymbolId>, signs: bool) -> Fact {
    Fact::Names(
        idx.map(|i| {
            let s = spec.symbols.get(i);
            let suffix = match (signs, s.sign) {
                (true, Sign::Positive) => " > 0",
                (true, Sign::NonZero) => " ≠ 0",
                _ => "",
            };
            (
                s.name.clone(),
                format!("{}{suffix}", s.unicode),
                s.latex.clone(),
            )
        })
        .collect(),
    )
}

/// The model's definitions as display abbreviations (`define(A1 = 1 + lambda^2)` shows A₁).
pub fn abbreviations(spec: &ModelSpec) -> Vec<Abbreviation> {
    spec.definitions
        .iter()
        .map(|(n, v)| Abbreviation {
            name: Name::of_identifier(n),
            value: v.clone(),
        })
        .collect()
}

/// `e` displayed in the model's abbreviations; a quadratic form in the pseudovelocities with
/// Hessian c·A as ½c·νᵀAν.
fn shown(eq: &Equations, d: &Display, e: &omni_core::algebra::RatFunc) -> Shown {
    let spec = eq.spec();
    let nu: Vec<_> = spec
        .pseudovelocities
        .iter()
        .map(|&i| spec.symbols.var(i))
        .collect();
    let vector = Name {
        unicode: "ν".into(),
        latex: "\\nu".into(),
        ascii: "nu".into(),
    };
    let matrix = Name {
        unicode: "A".into(),
        latex: "\\mathbf{A}".into(),
        ascii: "A".into(),
    };
    if !e.is_zero() {
        if let Some(n) = d.quadratic(e, &nu, eq.mass_matrix(), vector, matrix) {
            return Shown::Display(n);
        }
    }
    Shown::Display(d.expr(e))
}

fn list(key: &str, heading: Label, items: Vec<Item>) -> Section {
    Section {
        key: key.into(),
        heading: Some(heading),
        layout: Layout::List,
        items,
    }
}

fn header(eq: &Equations) -> Section {
    let spec = eq.spec();
    let mut s = Section::new("model", None, Layout::Inline);
    s.data("name", Fact::Words(spec.name.clone()));
    let of_kind = |k: SymbolKind| {
        spec.parameters
            .iter()
            .map(|p| p.symbol)
            .filter(move |&i| spec.symbols.get(i).kind == k)
    };
    s.fact(
        "parameters",
        Label::plain("parameters"),
        names(spec, of_kind(SymbolKind::Parameter), true),
    );
    if of_kind(SymbolKind::Input).next().is_some() {
        s.fact(
            "inputs",
            Label::plain("inputs"),
            names(spec, of_kind(SymbolKind::Input), true),
        );
    }
    s.fact(
        "coordinates",
        Label::new("coordinates q", "q"),
        names(spec, spec.coordinates.iter().copied(), false),
    );
    s.fact(
        "pseudovelocities",
        Label::new("pseudovelocities ν", "\\nu"),
        names(spec, spec.pseudovelocities.iter().copied(), false),
    );
    // In JSON always (1 when there is none); in the text only when it is not 1.
    if spec.normalization.is_one() {
        s.data("normalization", Fact::Words("1".into()));
    } else {
        s.expr(
            "normalization",
            Label::new("divisor N of the equations", "N"),
            &spec.normalization,
        );
    }
    if spec.time_scale.is_one() {
        s.data("time_scale", Fact::Words("1".into()));
    } else {
        s.expr(
            "time_scale",
            Label::new("time scale s (τ = s·t; ν = s·ν̃, written ν below)", "s"),
            &spec.time_scale,
        );
    }
    s
}

fn description(eq: &Equations, d: &Display) -> Vec<Section> {
    let spec = eq.spec();
    let mut out = Vec::new();
    let mut combos = Section::new(
        "combinations",
        Some(Label::plain("input combinations")),
        Layout::Object,
    );
    for (c, e) in &spec.combinations {
        combos.expr(spec.symbols.get(*c).name.clone(), symbol(spec, *c), e);
    }
    out.push(combos);
    let mut defs = Section::new("definitions", Some(Label::plain("where")), Layout::Object);
    for (n, v) in &spec.definitions {
        let (du, dl) = omni_core::algebra::var::default_display(n);
        defs.expr(n.clone(), Label::new(du, dl), v);
    }
    out.push(defs);
    let kin = (0..spec.n())
        .map(|i| Item::Formula {
            key: i.to_string(),
            label: symbol(spec, spec.velocities[i]),
            value: Shown::Expr(spec.velocity_in_nu(i)),
        })
        .collect();
    out.push(list(
        "kinematics",
        Label::new("pseudovelocity map q̇ = V(q)ν", "\\dot q = V(q)\\nu"),
        kin,
    ));
    let mut xi = Section::new("constraint_matrix", None, Layout::Inline);
    if !spec.constraint_rows.is_empty() {
        let rows: Vec<String> = spec
            .constraint_rows
            .iter()
            .map(|&i| spec.symbols.get(spec.coordinates[i]).unicode.clone())
            .collect();
        xi.items.push(Item::Matrix {
            key: "constraint_matrix".into(),
            label: Label::new(
                format!("constraint matrix Ξ (rows {})", rows.join(", ")),
                "\\Xi",
            ),
            rows: spec
                .constraint_rows
                .iter()
                .map(|&i| spec.map.row(i).to_vec())
                .collect(),
        });
    }
    out.push(xi);
    out.push(energies(spec, d));
    out.push(forces(spec));
    out
}

/// T, and U and Φ when the model has them.
fn energies(spec: &ModelSpec, d: &Display) -> Section {
    let mut energies = Section::new("energies", None, Layout::Inline);
    energies.formula(
        "kinetic_energy",
        Label::new("kinetic energy T", "T"),
        Shown::Display(d.expr(&spec.kinetic_energy)),
    );
    if !spec.potential_energy.is_zero() {
        energies.expr(
            "potential_energy",
            Label::new("potential energy U", "U"),
            &spec.potential_energy,
        );
    }
    if !spec.dissipation.is_zero() {
        energies.expr(
            "dissipation",
            Label::new("dissipation Φ", "\\Phi"),
            &spec.dissipation,
        );
    }
    energies
}

/// The nonzero forces F_i on the coordinates.
fn forces(spec: &ModelSpec) -> Section {
    let mut forces = Section::new(
        "forces",
        Some(Label::plain("forces on the coordinates")),
        Layout::Object,
    );
    for (i, f) in spec.forces.iter().enumerate() {
        if !f.is_zero() {
            let q = symbol(spec, spec.coordinates[i]);
            forces.expr(
                spec.symbols.get(spec.coordinates[i]).name.clone(),
                Label::new(format!("F_{}", q.unicode), format!("F_{{{}}}", q.latex)),
                f,
            );
        }
    }
    forces
}

fn dynamics(eq: &Equations, d: &Display) -> Vec<Section> {
    let mut l = Section::new("lagrangian", None, Layout::Inline);
    l.formula(
        "lagrangian",
        Label::new("L*", "L^*"),
        shown(eq, d, eq.lagrangian()),
    );
    let mut out = vec![l, mass_matrix(eq, d)];
    out.push(indexed_list(
        d,
        "p_functions",
        Label::new("P_α = Σ p_i V_iα", "P_\\alpha = \\sum_i p_i V_{i\\alpha}"),
        ("P", "P"),
        eq.p_functions(),
    ));
    out.push(momenta(eq));
    out.push(matrix_section(
        "formal_brackets",
        Label::new("brackets {P_α, P_β}", "\\{P_\\alpha, P_\\beta\\}"),
        eq.brackets(),
    ));
    out.push(matrix_section(
        "brackets",
        Label::new(
            "starred brackets {P_α, P_β}*",
            "\\{P_\\alpha, P_\\beta\\}^*",
        ),
        eq.brackets_star(),
    ));
    out.push(lagrangian_brackets(eq));
    if eq.generalized_forces().iter().any(|q| !q.is_zero()) {
        out.push(indexed_list(
            d,
            "generalized_forces",
            Label::new("generalized forces Q_α = ∂Φ/∂ν_α + Σ F_i V_iα", "Q_\\alpha"),
            ("Q", "Q"),
            eq.generalized_forces(),
        ));
    }
    out.push(indexed_list(
        d,
        "rhs",
        Label::new("right-hand side F of A ν̇ = F", "\\mathbf{A}\\dot\\nu = F"),
        ("F", "F"),
        eq.rhs(),
    ));
    out.push(acceleration(eq, d));
    let mut h = Section::new("energy", None, Layout::Inline);
    h.formula(
        "energy",
        Label::new("energy h = Σ q̇ ∂L/∂q̇ − L", "h"),
        shown(eq, d, eq.energy()),
    );
    out.push(h);
    out
}

/// A section holding one matrix.
fn matrix_section(key: &str, label: Label, mm: &omni_core::algebra::Matrix) -> Section {
    let mut s = Section::new(key, None, Layout::Inline);
    s.items.push(Item::Matrix {
        key: key.into(),
        label,
        rows: (0..mm.nrows()).map(|i| mm.row(i).to_vec()).collect(),
    });
    s
}

/// A list of formulas X₁, X₂, … shown in the model's abbreviations.
fn indexed_list(
    d: &Display,
    key: &str,
    heading: Label,
    name: (&str, &str),
    v: &[omni_core::algebra::RatFunc],
) -> Section {
    let items = v
        .iter()
        .enumerate()
        .map(|(a, e)| Item::Formula {
            key: a.to_string(),
            label: indexed(name.0, name.1, a + 1),
            value: Shown::Display(d.expr(e)),
        })
        .collect();
    list(key, heading, items)
}

/// A, and A again in the model's abbreviations when they change it.
fn mass_matrix(eq: &Equations, d: &Display) -> Section {
    let spec = eq.spec();
    let mut mass = matrix_section(
        "mass_matrix",
        Label::new("mass matrix A = ∂²L*/∂ν²", "\\mathbf{A}"),
        eq.mass_matrix(),
    );
    let rows = eq.mass_matrix().to_rows();
    let abbreviated = Shown::Matrix(d.matrix(&rows));
    let plain = Shown::Matrix(Display::plain(&spec.symbols).matrix(&rows));
    let p = omni_core::algebra::Printer::new(&spec.symbols);
    if abbreviated.print(&p, Format::Unicode) != plain.print(&p, Format::Unicode) {
        mass.formula("", Label::new("A", "\\mathbf{A}"), abbreviated);
    }
    mass
}

/// The momenta p* = ∂L/∂q̇ at q̇ = V(q)ν.
fn momenta(eq: &Equations) -> Section {
    let spec = eq.spec();
    let momenta = eq
        .momenta()
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let p = symbol(spec, spec.momenta[i]);
            Item::Formula {
                key: i.to_string(),
                label: Label::new(format!("{}*", p.unicode), format!("{}^*", p.latex)),
                value: Shown::Expr(e.clone()),
            }
        })
        .collect();
    list(
        "momenta",
        Label::new(
            "momenta p* = ∂L/∂q̇ at q̇ = V(q)ν",
            "p^* = \\partial L/\\partial \\dot q",
        ),
        momenta,
    )
}

/// The brackets {P_α, L*}.
fn lagrangian_brackets(eq: &Equations) -> Section {
    let lb = eq
        .lagrangian_brackets()
        .iter()
        .enumerate()
        .map(|(a, e)| Item::Formula {
            key: a.to_string(),
            label: Label::new(
                format!("{{P{}, L*}}", subscript(a + 1)),
                format!("\\{{P_{{{}}}, L^*\\}}", a + 1),
            ),
            value: Shown::Expr(e.clone()),
        })
        .collect();
    list(
        "lagrangian_brackets",
        Label::new("{P_α, L*}", "\\{P_\\alpha, L^*\\}"),
        lb,
    )
}

/// ν̇ = A⁻¹F, shown in the model's abbreviations.
fn acceleration(eq: &Equations, d: &Display) -> Section {
    let spec = eq.spec();
    let label = Label::new("ν̇ = A⁻¹F", "\\dot\\nu = \\mathbf{A}^{-1}F");
    let Some(acceleration) = eq.acceleration() else {
        let mut s = list("acceleration", label, Vec::new());
        if let Some(why) = eq.acceleration_omitted() {
            s.note(Label::plain(format!(
                "{why}; A and F above are the equations, and the first integrals are proved \
                 without it"
            )));
        }
        return s;
    };
    let acc = acceleration
        .iter()
        .enumerate()
        .map(|(a, e)| Item::Formula {
            key: a.to_string(),
            label: symbol(spec, spec.pseudo_accelerations[a]),
            value: Shown::Display(d.expr(e)),
        })
        .collect();
    list("acceleration", label, acc)
}

fn integrals(eq: &Equations, d: &Display) -> Vec<Section> {
    let spec = eq.spec();
    let items = eq
        .first_integrals()
        .iter()
        .map(|fi| Item::Group(first_integral(eq, d, fi)))
        .collect();
    let mut out = vec![
        list(
            "first_integrals",
            Label::plain("first integrals (derivative along the equations computed exactly)"),
            items,
        ),
        invariant_measure(eq),
    ];
    if let Some(search) = omni_core::mechanics::shape_measure(eq) {
        out.push(shape_measure_section(spec, &search));
    }
    out
}

/// One first integral, its derivative along the equations, and for a linear one its
/// coefficients in the ∂L*/∂ν.
fn first_integral(
    eq: &Equations,
    d: &Display,
    fi: &omni_core::mechanics::FirstIntegral,
) -> Section {
    let spec = eq.spec();
    let (kind, name) = match fi.kind {
        IntegralKind::Energy => ("energy", Label::new("h", "h")),
        IntegralKind::Linear => ("linear", Label::new("I", "I")),
    };
    let mut g = Section::new(kind, Some(Label::plain(kind)), Layout::Object);
    g.data("kind", Fact::Words(kind.into()));
    g.formula("expr", name.clone(), shown(eq, d, &fi.expr));
    g.expr(
        "derivative",
        Label::new(
            format!("d{}/dt", name.unicode),
            format!("\\dot {{{}}}", name.latex),
        ),
        &fi.derivative,
    );
    if !fi.constant_inputs.is_empty() {
        let names: Vec<(String, String, String)> = fi
            .constant_inputs
            .iter()
            .map(|&i| {
                let s = spec.symbols.get(i);
                (s.name.clone(), s.unicode.clone(), s.latex.clone())
            })
            .collect();
        let unicode: Vec<&str> = names.iter().map(|n| n.1.as_str()).collect();
        let latex: Vec<&str> = names.iter().map(|n| n.2.as_str()).collect();
        let verb = if names.len() == 1 { "is" } else { "are" };
        let rest = format!("{verb} constant: its derivative is taken with the inputs fixed");
        let text = |k: usize| match k {
            0 => format!("an integral while {} {rest}", unicode.join(", ")),
            _ => format!(
                "\\text{{an integral while }}{}\\text{{ {rest}}}",
                latex.join(",\\ ")
            ),
        };
        g.note(Label::new(text(0), text(1)));
        g.data("holds_while_constant", Fact::Names(names));
    }
    if fi.kind == IntegralKind::Linear {
        let terms = fi
            .coefficients
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let nu = symbol(spec, spec.pseudovelocities[k]);
                let n = &spec.symbols.get(spec.pseudovelocities[k]).name;
                (
                    c.clone(),
                    [
                        format!("∂L*/∂{}", nu.unicode),
                        format!("\\frac{{\\partial L^*}}{{\\partial {}}}", nu.latex),
                        format!("dL/d{n}"),
                    ],
                )
            })
            .collect();
        g.formula("", name, Shown::Combination(terms));
        g.data("coefficients", Fact::Exprs(fi.coefficients.clone()));
    }
    g
}

/// The invariant measure ∏|ν_k|^a_k dν, or that there is none of this form.
fn invariant_measure(eq: &Equations) -> Section {
    let mut im = Section::new(
        "invariant_measure",
        Some(Label::plain("invariant measure ∏|ν_k|^a_k dν")),
        Layout::Object,
    );
    match eq.invariant_measure() {
        Some(m) => {
            im.data("found", Fact::Flag(true));
            im.note(measure(eq.spec(), &m.exponents));
            im.data("exponents", Fact::Exprs(m.exponents.clone()));
            im.expr(
                "divergence",
                Label::new("div(ρf)/ρ", "\\operatorname{div}(\\rho f)/\\rho"),
                &m.divergence,
            );
            if m.free_directions > 0 {
                im.fact(
                    "free_directions",
                    Label::plain("more free exponents"),
                    Fact::Count(m.free_directions),
                );
            } else {
                im.data("free_directions", Fact::Count(0));
            }
        }
        None => {
            im.data("found", Fact::Flag(false));
            im.note(Label::plain("none of this form"));
        }
    }
    im
}

/// The search of a density ∏|f_j(s)|^b_j ∏|ν_k|^a_k in the shape coordinates s as well
/// (`omni_core::mechanics::measure`): the factors of the ansatz, and the measure found or the
/// proof that there is none of this form; or, past the search's size bound, that it was not
/// searched (the size of ν̇ and the bound), with no claim either way.
fn shape_measure_section(
    spec: &ModelSpec,
    search: &omni_core::mechanics::ShapeMeasureSearch,
) -> Section {
    use omni_core::algebra::RatFunc;
    use omni_core::mechanics::ShapeMeasureSearch;
    let p = omni_core::algebra::Printer::new(&spec.symbols);
    let mut sm = Section::new(
        "shape_measure",
        Some(Label::plain(
            "invariant measure ∏|f_j(s)|^b_j ∏|ν_k|^a_k ds dν in the shape coordinates s",
        )),
        Layout::Object,
    );
    let factors = match search {
        ShapeMeasureSearch::Found(m) => &m.factors,
        ShapeMeasureSearch::Absent { factors } => factors,
        ShapeMeasureSearch::NotSearched { terms, bound } => {
            not_searched(&mut sm, *terms, *bound);
            return sm;
        }
    };
    sm.data("searched", Fact::Flag(true));
    let factors: Vec<RatFunc> = factors.iter().cloned().map(RatFunc::from).collect();
    for (j, f) in factors.iter().enumerate() {
        sm.expr(
            format!("factor_{}", j + 1),
            Label::new(format!("f_{}", j + 1), format!("f_{{{}}}", j + 1)),
            f,
        );
    }
    sm.data("factors", Fact::Exprs(factors));
    match search {
        ShapeMeasureSearch::Found(m) => {
            sm.data("found", Fact::Flag(true));
            let powers: Vec<String> = m
                .factor_exponents
                .iter()
                .enumerate()
                .filter(|(_, b)| !b.is_zero())
                .map(|(j, b)| format!("|f_{}|^({})", j + 1, p.print(b, Format::Unicode)))
                .collect();
            let nu = measure(spec, &m.exponents);
            sm.note(Label::plain(format!(
                "ρ = {}{}",
                if powers.is_empty() {
                    String::new()
                } else {
                    powers.join(" · ") + " · "
                },
                nu.unicode
            )));
            sm.data("factor_exponents", Fact::Exprs(m.factor_exponents.clone()));
            sm.data("exponents", Fact::Exprs(m.exponents.clone()));
            sm.expr(
                "divergence",
                Label::new("div(ρf)/ρ", "\\operatorname{div}(\\rho f)/\\rho"),
                &m.divergence,
            );
            sm.data("free_directions", Fact::Count(m.free_directions));
        }
        ShapeMeasureSearch::Absent { .. } => {
            sm.data("found", Fact::Flag(false));
            sm.note(Label::plain(
                "none of this form: the linear system for the exponents has no solution",
            ));
        }
        // Returned above, before the factors.
        ShapeMeasureSearch::NotSearched { .. } => {}
    }
    sm
}

/// The shape-measure section's content when the search did not run: ν̇ past the bound
/// (`terms`), or not formed (`None`).
fn not_searched(sm: &mut Section, terms: Option<usize>, bound: usize) {
    sm.data("searched", Fact::Flag(false));
    let why = match terms {
        Some(terms) => format!("ν̇ too large ({terms} terms, bound {bound})"),
        None => "ν̇ was not formed".to_string(),
    };
    sm.note(Label::plain(format!(
        "not searched: {why}; nothing is claimed about a measure of this form"
    )));
    if let Some(terms) = terms {
        sm.data("terms", Fact::Count(terms));
    }
    sm.data("bound", Fact::Count(bound));
}

/// The measure ∏|ν_k|^a_k dν₁∧…∧dν_m, written out: `|ν₃|^(−1) · dν₁∧dν₂∧dν₃`.
fn measure(spec: &ModelSpec, a: &[omni_core::algebra::RatFunc]) -> Label {
    let p = omni_core::algebra::Printer::new(&spec.symbols);
    let nus: Vec<Label> = spec
        .pseudovelocities
        .iter()
        .map(|&i| symbol(spec, i))
        .collect();
    let mut dens = (Vec::new(), Vec::new());
    for (k, e) in a.iter().enumerate() {
        if !e.is_zero() {
            dens.0.push(format!(
                "|{}|^({})",
                nus[k].unicode,
                p.print(e, Format::Unicode)
            ));
            dens.1.push(format!(
                "|{}|^{{{}}}",
                nus[k].latex,
                p.print(e, Format::Latex)
            ));
        }
    }
    let wedge_u: Vec<String> = nus.iter().map(|n| format!("d{}", n.unicode)).collect();
    let wedge_l: Vec<String> = nus.iter().map(|n| format!("d{}", n.latex)).collect();
    let join = |d: &[String], w: String, sep: &str| {
        if d.is_empty() {
            w
        } else {
            format!("{}{sep}{w}", d.join(" "))
        }
    };
    Label::new(
        join(&dens.0, wedge_u.join("∧"), " · "),
        join(&dens.1, wedge_l.join(" \\wedge "), " \\, "),
    )
}

/// The letter that names the constraint forms: ω unless a symbol of the model is displayed
/// with it (a pseudovelocity ω), then the first free one of ϖ, η, ζ, κ.
fn form_letter(spec: &ModelSpec) -> (&'static str, &'static str) {
    [
        ("ω", "\\omega"),
        ("ϖ", "\\varpi"),
        ("η", "\\eta"),
        ("ζ", "\\zeta"),
        ("κ", "\\kappa"),
    ]
    .into_iter()
    .find(|(l, _)| spec.symbols.iter().all(|(_, s)| !s.unicode.starts_with(l)))
    .unwrap_or(("ω", "\\omega"))
}

/// A Pfaffian form Σ f_i dq_i.
fn pfaffian(spec: &ModelSpec, f: &[omni_core::algebra::RatFunc]) -> Shown {
    Shown::Combination(
        f.iter()
            .enumerate()
            .map(|(i, e)| {
                let q = spec.symbols.get(spec.coordinates[i]);
                (
                    e.clone(),
                    [
                        format!("d{}", q.unicode),
                        format!("\\mathrm{{d}}{}", q.latex),
                        format!("d{}", q.name),
                    ],
                )
            })
            .collect(),
    )
}

fn constraints(eq: &Equations) -> Section {
    let spec = eq.spec();
    let c = eq.constraints();
    let (lu, ll) = form_letter(spec);
    let names: Vec<[String; 3]> = (0..c.forms.len())
        .map(|j| {
            [
                format!("{lu}{}", subscript(j + 1)),
                format!("{ll}_{{{}}}", j + 1),
                format!("omega{}", j + 1),
            ]
        })
        .collect();
    let mut s = Section::new(
        "constraints",
        Some(Label::plain("constraints")),
        Layout::Object,
    );
    let forms = c
        .forms
        .iter()
        .enumerate()
        .map(|(j, f)| Item::Formula {
            key: j.to_string(),
            label: Label::new(names[j][0].clone(), names[j][1].clone()),
            value: pfaffian(spec, f),
        })
        .collect();
    s.items.push(Item::Group(Section {
        key: "forms".into(),
        heading: None,
        layout: Layout::List,
        items: forms,
    }));
    let integrable = c
        .integrable
        .iter()
        .map(|ic| Item::Group(integrable_combination(spec, &names, ic)))
        .collect();
    s.items.push(Item::Group(Section {
        key: "integrable".into(),
        heading: None,
        layout: Layout::List,
        items: integrable,
    }));
    s.items.extend(ranks(spec, c));
    s
}

/// One integrable combination of the constraint forms, and its first integral when found.
fn integrable_combination(
    spec: &ModelSpec,
    names: &[[String; 3]],
    ic: &omni_core::mechanics::IntegrableCombination,
) -> Section {
    let p = omni_core::algebra::Printer::new(&spec.symbols);
    let combo = Shown::Combination(
        ic.coefficients
            .iter()
            .cloned()
            .zip(names.iter().cloned())
            .collect(),
    );
    let shown = |f| combo.print(&p, f);
    let mut g = Section::new(
        "integrable",
        Some(Label::plain("integrable")),
        Layout::Object,
    );
    g.formula(
        "form",
        Label::new(shown(Format::Unicode), shown(Format::Latex)),
        pfaffian(spec, &ic.form),
    );
    g.data("combination", Fact::Exprs(ic.coefficients.clone()));
    if let Some(phi) = &ic.integral {
        g.formula(
            "integral",
            Label::new("first integral", "\\text{first integral}"),
            Shown::Expr(phi.clone()),
        );
    }
    g
}

/// The counts of the constraint structure: constraints, the ranks of the distribution and of
/// its Lie closure, holonomic and nonholonomic constraints.
fn ranks(spec: &ModelSpec, c: &omni_core::mechanics::ConstraintStructure) -> Vec<Item> {
    let count = |key: &str, label: &str, n: usize| Item::Fact {
        key: key.into(),
        label: Label::plain(label),
        value: Fact::Count(n),
    };
    vec![
        count("constraints", "constraints (n − m)", spec.n() - spec.m()),
        count(
            "distribution_rank",
            "rank of the distribution",
            c.distribution_rank,
        ),
        count("closure_rank", "rank of its Lie closure", c.closure_rank),
        count("holonomic", "holonomic", c.holonomic),
        count("nonholonomic", "nonholonomic", c.nonholonomic),
    ]
}

/// The document of a derivation.
pub fn document(eq: &Equations) -> Document {
    let spec = eq.spec();
    // One display for the whole document: its abbreviation products are formed once.
    let abbr = abbreviations(spec);
    let d = Display::with_abbreviations(&spec.symbols, &abbr);
    let mut sections = vec![header(eq)];
    sections.extend(description(eq, &d));
    sections.extend(dynamics(eq, &d));
    sections.extend(integrals(eq, &d));
    sections.push(constraints(eq));
    Document {
        symbols: spec.symbols.clone(),
        title: Label::words(
            match spec.type_name.as_str() {
                // Built at run time (the builder, a layout): no Rust type to name.
                "" => format!("model {}", spec.name),
                t => format!("model {} ({t})", spec.name),
            },
            &format!("model {}", spec.name),
        ),
        sections,
    }
}
