//! The display layer: every displayed form is the same rational function (evaluated back from
//! the tree, and parsed back from its ASCII form), the paper's forms appear where the model
//! defines the paper's abbreviations, and the HTML page's MathML is well formed.

use crate::common::snapshot;
use omni::core::algebra::{parse_str, Format, Printer, RatFunc, Scope, Var};
use omni::report::derivation::abbreviations;
use omni::report::display::{Display, Name, Node};
use omni::report::document::{Item, Section, Shown};
use omni::Equations;

fn builtins() -> Vec<&'static Equations> {
    omni::models::builtin()
        .iter()
        .map(|b| (b.equations)())
        .collect()
}

/// The quantities the round trip covers: A, F, ν̇, L*, h, T, the first integrals, the momenta.
fn quantities(eq: &Equations) -> Vec<(String, RatFunc)> {
    let mut out = Vec::new();
    let a = eq.mass_matrix();
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            out.push((format!("A[{i}][{j}]"), a.row(i)[j].clone()));
        }
    }
    for (k, f) in eq.rhs().iter().enumerate() {
        out.push((format!("F{}", k + 1), f.clone()));
    }
    for (k, f) in eq.acceleration().expect("ν̇ is formed").iter().enumerate() {
        out.push((format!("nu_dot{}", k + 1), f.clone()));
    }
    out.push(("L*".into(), eq.lagrangian().clone()));
    out.push(("h".into(), eq.energy().clone()));
    out.push(("T".into(), eq.spec().kinetic_energy.clone()));
    for (k, fi) in eq.first_integrals().iter().enumerate() {
        out.push((format!("integral {k}"), fi.expr.clone()));
    }
    for (k, p) in eq.momenta().iter().enumerate() {
        out.push((format!("p{k}*"), p.clone()));
    }
    out
}

fn nu(eq: &Equations) -> Vec<Var> {
    let s = eq.spec();
    s.pseudovelocities
        .iter()
        .map(|&i| s.symbols.var(i))
        .collect()
}

fn names() -> (Name, Name) {
    (
        Name {
            unicode: "ν".into(),
            latex: "\\nu".into(),
            ascii: "nu".into(),
        },
        Name {
            unicode: "A".into(),
            latex: "\\mathbf{A}".into(),
            ascii: "A".into(),
        },
    )
}

/// Every form of `e` the report can show: plain, in the abbreviations, as a quadratic form.
fn displays(eq: &Equations, e: &RatFunc) -> Vec<Node> {
    let symbols = &eq.spec().symbols;
    let abbr = abbreviations(eq.spec());
    let plain = Display::plain(symbols);
    let short = Display::with_abbreviations(symbols, &abbr);
    let mut out = vec![plain.expr(e), short.expr(e)];
    let (v, m) = names();
    if let Some(q) = short.quadratic(e, &nu(eq), eq.mass_matrix(), v, m) {
        out.push(q);
    }
    out
}

#[test]
fn every_displayed_form_evaluates_back_to_the_expression() {
    for eq in builtins() {
        for (what, e) in quantities(eq) {
            for node in displays(eq, &e) {
                assert_eq!(
                    node.value().as_ref(),
                    Some(&e),
                    "{} {what}: {:?}",
                    eq.spec().name,
                    node
                );
            }
        }
    }
}

#[test]
fn every_displayed_form_parses_back_from_its_ascii() {
    // Independent of `Node::value`: the printed ASCII goes through the expression parser, with
    // the model's definitions in scope so that A1, kappa … parse as what they abbreviate.
    for eq in builtins() {
        let symbols = &eq.spec().symbols;
        let p = Printer::new(symbols);
        let scope = Scope {
            definitions: &eq.spec().definitions,
            written: &[],
            ..Scope::everything(symbols)
        };
        for (what, e) in quantities(eq) {
            for node in displays(eq, &e) {
                let ascii = node.render(&p, Format::Ascii);
                let back = parse_str(&ascii, &scope)
                    .unwrap_or_else(|err| panic!("{what}: `{ascii}` does not parse: {err}"));
                assert_eq!(back, e, "{} {what}: `{ascii}`", eq.spec().name);
            }
        }
    }
}

/// Every plain formula of a document (`Shown::Expr` carries its value), and every display
/// tree built with abbreviations.
fn exprs(s: &Section, out: &mut Vec<RatFunc>, trees: &mut Vec<Node>) {
    fn one(v: &Shown, out: &mut Vec<RatFunc>, trees: &mut Vec<Node>) {
        match v {
            Shown::Expr(e) => out.push(e.clone()),
            Shown::Display(n) => trees.push(n.clone()),
            Shown::Matrix(rows) => trees.extend(rows.iter().flatten().cloned()),
            _ => {}
        }
    }
    for item in &s.items {
        match item {
            Item::Formula { value, .. } => one(value, out, trees),
            Item::Condition(c) => one(&c.expr, out, trees),
            Item::Matrix { rows, .. } => out.extend(rows.iter().flatten().cloned()),
            Item::Group(g) => exprs(g, out, trees),
            _ => {}
        }
    }
}

#[test]
fn the_reports_formulas_are_their_expressions() {
    // Every plain formula of the three derivations, the §2 linearization and the §3 steady
    // motions, through the tree and through the JSON's ASCII.
    let mut docs: Vec<(omni::report::Document, &[(String, RatFunc)])> = builtins()
        .into_iter()
        .map(|eq| {
            (
                omni::report::derivation::document(eq),
                eq.spec().definitions.as_slice(),
            )
        })
        .collect();
    let find = |name: &str| (omni::models::find(name).expect("built in").equations)();
    let friction = find("omniwheel-friction");
    let lin = omni::core::analysis::linearize(friction, "nu1=0, nu2=v, nu3=0").expect("linear");
    docs.push((
        omni::report::stability::linearization(friction, &lin, None),
        &friction.spec().definitions,
    ));
    let controlled = find("omniwheel-controlled");
    let st = omni::core::analysis::steady::steady(
        controlled,
        "nu1=p, nu2=r, nu3=Lambda*omega",
        "u3=-rho*u1",
    )
    .expect("steady motions");
    docs.push((
        omni::report::stability::steady(controlled, &st, Some("omega")),
        &controlled.spec().definitions,
    ));
    let (mut n, mut m) = (0, 0);
    for (doc, defs) in &docs {
        let p = doc.printer();
        let mut es = Vec::new();
        let mut trees = Vec::new();
        for s in &doc.sections {
            exprs(s, &mut es, &mut trees);
        }
        // A tree's printed ASCII, abbreviations by name, parses to the tree's value.
        let scope = Scope {
            definitions: defs,
            written: &[],
            ..Scope::everything(&doc.symbols)
        };
        for t in trees {
            let ascii = t.render(&p, Format::Ascii);
            let back = parse_str(&ascii, &scope).expect("parses");
            assert_eq!(Some(back), t.value(), "`{ascii}`");
            m += 1;
        }
        for e in es {
            let node = Display::plain(&doc.symbols).expr(&e);
            assert_eq!(node.value().as_ref(), Some(&e));
            let ascii = Shown::Expr(e.clone()).print(&p, Format::Ascii);
            let back = parse_str(&ascii, &Scope::everything(&doc.symbols)).expect("parses");
            assert_eq!(back, e, "`{ascii}`");
            n += 1;
        }
    }
    assert!(n > 50 && m > 50, "only {n} formulas and {m} trees seen");
}

fn omniwheel() -> &'static Equations {
    (omni::models::find("omniwheel").expect("built in").equations)()
}

#[test]
fn omniwheel_reads_as_the_paper_writes_it() {
    // §1: L* = ½MR²νᵀAν, A in A₁, A₂, A₃, κ, the integral MR²(A₃ν₃ − κA₃ν₁) and the
    // determinant A₁A₃ − κ²A₃² under ν̇₁, ν̇₃.
    let text = omni::report::text(omniwheel());
    for line in [
        "L* = ½MR²·νᵀAν",
        "A = (A₁, 0, −κA₃; 0, A₂, 0; −κA₃, 0, A₃)",
        "ν̇₁ = A₃Λ⁻¹ν₂ν₃/(A₁A₃ − κ²A₃²)",
        "ν̇₂ = −Λ⁻¹ν₁ν₃/A₂",
        "ν̇₃ = κA₃Λ⁻¹ν₂ν₃/(A₁A₃ − κ²A₃²)",
        "I = MR²(A₃ν₃ − κA₃ν₁)",
        "kinetic energy T = M(x\u{307}² + y\u{307}² + λ²R²(χ̇₁² + χ̇₂² + χ̇₃²) + Λ²R²θ̇²)/2",
    ] {
        assert!(text.contains(line), "missing `{line}` in\n{text}");
    }
    let latex = omni::report::latex(omniwheel());
    assert!(
        latex.contains("L^* &= \\frac{1}{2} M R^{2} \\, \\nu^{\\mathsf{T}} \\mathbf{A} \\nu"),
        "{latex}"
    );
}

#[test]
fn friction_forces_read_as_eq_4() {
    // §2, eq. (4): F₁ = Λ⁻¹ν₂ν₃ − c(ν₁ + ΔΛ⁻¹ν₃), F₃ = −cΔΛ⁻¹(ν₁ + ΔΛ⁻¹ν₃).
    let eq = (omni::models::find("omniwheel-friction")
        .expect("built in")
        .equations)();
    let text = omni::report::text(eq);
    assert!(text.contains("F₁ = Λ⁻¹ν₂ν₃ − c(ν₁ + Λ⁻¹Δν₃)"), "{text}");
    assert!(text.contains("F₃ = −Λ⁻¹Δc(ν₁ + Λ⁻¹Δν₃)"), "{text}");
}

#[test]
fn a_polynomial_is_collected_in_its_variable() {
    let eq = omniwheel();
    let s = &eq.spec().symbols;
    let lambda = s.var_named("lambda").expect("λ");
    let p = crate::common::formula(
        s,
        "1 + lambda^2*rho^2 + 2*lambda^2*sigma^2 + lambda^4*sigma",
    );
    let node = Display::plain(s).collected(p.numer(), lambda);
    assert_eq!(node.value(), Some(p.clone()));
    assert_eq!(
        node.render(&Printer::new(s), Format::Unicode),
        "λ⁴σ + (ρ² + 2σ²)λ² + 1"
    );
}

/// Tags of an XML fragment balanced (a tiny checker: enough for generated markup).
fn balanced(html: &str) -> Result<usize, String> {
    let mut stack: Vec<String> = Vec::new();
    let mut count = 0;
    let mut rest = html;
    while let Some(i) = rest.find('<') {
        rest = &rest[i + 1..];
        let j = rest.find('>').ok_or("unterminated tag")?;
        let tag = &rest[..j];
        rest = &rest[j + 1..];
        if tag.starts_with('!') || tag.ends_with('/') {
            continue;
        }
        let name: String = tag
            .trim_start_matches('/')
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric())
            .collect();
        if ["meta", "br"].contains(&name.as_str()) {
            continue;
        }
        if let Some(closing) = tag.strip_prefix('/') {
            let open = stack
                .pop()
                .ok_or(format!("</{closing}> without an opening"))?;
            if open != name {
                return Err(format!("<{open}> closed by </{name}>"));
            }
        } else {
            stack.push(name);
            count += 1;
        }
    }
    if stack.is_empty() {
        Ok(count)
    } else {
        Err(format!("unclosed {stack:?}"))
    }
}

#[test]
fn the_html_pages_are_well_formed_mathml_without_latex() {
    let eq = omniwheel();
    let friction = (omni::models::find("omniwheel-friction")
        .expect("built in")
        .equations)();
    let lin = omni::core::analysis::linearize(friction, "nu1=0, nu2=v, nu3=0").expect("linear");
    for page in [
        omni::report::html(eq),
        omni::report::html_linearization(friction, &lin, None),
    ] {
        let tags = balanced(&page).unwrap_or_else(|e| panic!("{e}\n{page}"));
        assert!(tags > 100, "{tags} tags");
        assert!(page.matches("<math>").count() >= 10);
        assert!(!page.contains("<merror"));
        assert!(!page.contains('\\'), "raw LaTeX in the page");
        assert!(!page.contains("<script"));
        assert!(!page.contains("http"), "the page must not fetch anything");
    }
    assert!(balanced("<math><mi>x</math>").is_err());
    assert!(balanced("<math><mi>x</mi>").is_err());
}

#[test]
fn derive_html_snapshot() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_omni"))
        .args(["derive", "omniwheel", "--format", "html"])
        .output()
        .expect("the omni binary runs");
    assert!(out.status.success());
    let page = String::from_utf8(out.stdout).expect("UTF-8");
    assert_eq!(page, omni::report::html(omniwheel()));
    snapshot!("cli-derive-omniwheel-html", page);
}
