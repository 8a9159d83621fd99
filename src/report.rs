//! Renderings of derived equations: a Unicode review text (what snapshots hold), JSON with
//! every expression in the ASCII form, and LaTeX.

use crate::core::algebra::{Format, Matrix, Printer, RatFunc, Sign, SymbolKind, Var};
use crate::core::analysis::steady::{Opening, SteadyMotions};
use crate::core::analysis::Linearization;
use crate::core::mechanics::{IntegralKind, ModelSpec};
use crate::Equations;
use serde_json::{json, Value};
use std::fmt::Write;

fn sign_suffix(s: Sign) -> &'static str {
    match s {
        Sign::Positive => " > 0",
        Sign::NonZero => " ≠ 0",
        Sign::Real => "",
    }
}

fn names(spec: &ModelSpec, idx: &[u32], f: Format) -> Vec<String> {
    idx.iter()
        .map(|&i| {
            let s = spec.symbols.get(i);
            match f {
                Format::Unicode => s.unicode.clone(),
                Format::Ascii => s.name.clone(),
                Format::Latex => s.latex.clone(),
            }
        })
        .collect()
}

fn subscript(k: usize) -> String {
    const D: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];
    k.to_string()
        .chars()
        .map(|c| D[c.to_digit(10).unwrap_or(0) as usize])
        .collect()
}

fn matrix_text(p: &Printer, m: &Matrix) -> String {
    let mut out = String::new();
    for i in 0..m.nrows() {
        let row: Vec<String> = m
            .row(i)
            .iter()
            .map(|e| p.print(e, Format::Unicode))
            .collect();
        let _ = writeln!(out, "  [{}]", row.join(", "));
    }
    out
}

/// The derivation as a review text in Unicode, section by section, in the paper's order.
pub fn text(eq: &Equations) -> String {
    let spec = &eq.spec;
    let p = Printer::new(&spec.symbols);
    let u = |e: &RatFunc| p.print(e, Format::Unicode);
    let mut o = String::new();
    let _ = writeln!(o, "model {} ({})", spec.name, spec.type_name);
    let of_kind = |k: SymbolKind| -> Vec<String> {
        spec.parameters
            .iter()
            .map(|par| spec.symbols.get(par.symbol))
            .filter(|s| s.kind == k)
            .map(|s| format!("{}{}", s.unicode, sign_suffix(s.sign)))
            .collect()
    };
    let _ = writeln!(
        o,
        "parameters: {}",
        of_kind(SymbolKind::Parameter).join(", ")
    );
    let inputs = of_kind(SymbolKind::Input);
    if !inputs.is_empty() {
        let _ = writeln!(o, "inputs: {}", inputs.join(", "));
    }
    let _ = writeln!(
        o,
        "coordinates q: {}",
        names(spec, &spec.coordinates, Format::Unicode).join(", ")
    );
    let _ = writeln!(
        o,
        "pseudovelocities ν: {}",
        names(spec, &spec.pseudovelocities, Format::Unicode).join(", ")
    );
    if !spec.normalization.is_one() {
        let _ = writeln!(o, "equations divided by {}", u(&spec.normalization));
    }
    if !spec.time_scale.is_one() {
        let _ = writeln!(
            o,
            "time τ = s·t with s = {}; pseudovelocities rescaled, ν = s·ν̃ (written ν below)",
            u(&spec.time_scale)
        );
    }
    for (c, e) in &spec.combinations {
        let _ = writeln!(
            o,
            "input combination {} = {}",
            spec.symbols.get(*c).unicode,
            u(e)
        );
    }
    for (n, v) in &spec.definitions {
        let (du, _) = crate::core::algebra::var::default_display(n);
        let _ = writeln!(o, "where {du} = {}", u(v));
    }
    let _ = writeln!(o, "\npseudovelocity map q̇ = V(q)ν:");
    for i in 0..spec.n() {
        let vel = &spec.symbols.get(spec.velocities[i]).unicode;
        let _ = writeln!(o, "  {vel} = {}", u(&spec.velocity_in_nu(i)));
    }
    if !spec.constraint_rows.is_empty() {
        let rows: Vec<String> = spec
            .constraint_rows
            .iter()
            .map(|&i| spec.symbols.get(spec.coordinates[i]).unicode.clone())
            .collect();
        let _ = writeln!(o, "constraint matrix Ξ (rows {}):", rows.join(", "));
        for &i in &spec.constraint_rows {
            let r: Vec<String> = spec.map.row(i).iter().map(&u).collect();
            let _ = writeln!(o, "  [{}]", r.join(", "));
        }
    }
    let _ = writeln!(o, "kinetic energy T = {}", u(&spec.kinetic_energy));
    if !spec.potential_energy.is_zero() {
        let _ = writeln!(o, "potential energy U = {}", u(&spec.potential_energy));
    }
    if !spec.dissipation.is_zero() {
        let _ = writeln!(o, "dissipation Φ = {}", u(&spec.dissipation));
    }
    for (i, f) in spec.forces.iter().enumerate() {
        if !f.is_zero() {
            let q = &spec.symbols.get(spec.coordinates[i]).unicode;
            let _ = writeln!(o, "force on {q}: {}", u(f));
        }
    }
    let _ = writeln!(o, "\nL* = {}", u(&eq.lagrangian));
    let _ = writeln!(o, "\nmass matrix A = ∂²L*/∂ν²:");
    o.push_str(&matrix_text(&p, &eq.mass_matrix));
    let _ = writeln!(o, "\nP_α = Σ p_i V_iα:");
    for (a, pa) in eq.p_functions.iter().enumerate() {
        let _ = writeln!(o, "  P{} = {}", subscript(a + 1), u(pa));
    }
    let _ = writeln!(o, "\nmomenta p* = ∂L/∂q̇ at q̇ = V(q)ν:");
    for (i, pi) in eq.momenta.iter().enumerate() {
        let _ = writeln!(
            o,
            "  {}* = {}",
            spec.symbols.get(spec.momenta[i]).unicode,
            u(pi)
        );
    }
    let m = spec.m();
    let _ = writeln!(o, "\nbrackets {{P_α, P_β}}:");
    for a in 0..m {
        for b in a + 1..m {
            let _ = writeln!(
                o,
                "  {{P{}, P{}}} = {}",
                subscript(a + 1),
                subscript(b + 1),
                u(&eq.brackets[(a, b)])
            );
        }
    }
    let _ = writeln!(o, "\nstarred brackets {{P_α, P_β}}*:");
    for a in 0..m {
        for b in a + 1..m {
            let _ = writeln!(
                o,
                "  {{P{}, P{}}}* = {}",
                subscript(a + 1),
                subscript(b + 1),
                u(&eq.brackets_star[(a, b)])
            );
        }
    }
    let _ = writeln!(o, "\n{{P_α, L*}}:");
    for (a, e) in eq.lagrangian_brackets.iter().enumerate() {
        let _ = writeln!(o, "  {{P{}, L*}} = {}", subscript(a + 1), u(e));
    }
    if eq.generalized_forces.iter().any(|q| !q.is_zero()) {
        let _ = writeln!(o, "\ngeneralized forces Q_α = ∂Φ/∂ν_α + Σ F_i V_iα:");
        for (a, e) in eq.generalized_forces.iter().enumerate() {
            let _ = writeln!(o, "  Q{} = {}", subscript(a + 1), u(e));
        }
    }
    let _ = writeln!(o, "\nright-hand side F of A ν̇ = F:");
    for (a, e) in eq.rhs.iter().enumerate() {
        let _ = writeln!(o, "  F{} = {}", subscript(a + 1), u(e));
    }
    let _ = writeln!(o, "\nν̇ = A⁻¹F:");
    for (a, e) in eq.acceleration.iter().enumerate() {
        let nd = &spec.symbols.get(spec.pseudo_accelerations[a]).unicode;
        let _ = writeln!(o, "  {nd} = {}", u(e));
    }
    let _ = writeln!(o, "\nenergy h = Σ q̇ ∂L/∂q̇ − L = {}", u(&eq.energy));
    let _ = writeln!(
        o,
        "\nfirst integrals (derivative along the equations computed exactly):"
    );
    for fi in &eq.first_integrals {
        let kind = match fi.kind {
            IntegralKind::Energy => "energy",
            IntegralKind::Linear => "linear",
        };
        let _ = writeln!(
            o,
            "  {kind}: {}   d/dt = {}",
            u(&fi.expr),
            u(&fi.derivative)
        );
        if fi.kind == IntegralKind::Linear {
            let terms: Vec<String> = fi
                .coefficients
                .iter()
                .enumerate()
                .filter(|(_, c)| !c.is_zero())
                .map(|(k, c)| {
                    let nu = &spec.symbols.get(spec.pseudovelocities[k]).unicode;
                    if c.is_one() {
                        format!("∂L*/∂{nu}")
                    } else {
                        format!("({})·∂L*/∂{nu}", u(c))
                    }
                })
                .collect();
            let _ = writeln!(o, "    = {}", terms.join(" + "));
        }
    }
    match &eq.invariant_measure {
        Some(im) => {
            let _ = writeln!(
                o,
                "\ninvariant measure {}   div(ρf)/ρ = {}",
                measure_text(spec, &im.exponents),
                u(&im.divergence)
            );
            if im.free_directions > 0 {
                let _ = writeln!(o, "  ({} more free exponents)", im.free_directions);
            }
        }
        None => {
            let _ = writeln!(o, "\ninvariant measure: none of the form ∏|ν_k|^a_k dν");
        }
    }
    let c = &eq.constraints;
    let _ = writeln!(o, "\nconstraints:");
    let form = form_letter(spec);
    let names: Vec<String> = (0..c.forms.len())
        .map(|j| format!("{form}{}", subscript(j + 1)))
        .collect();
    for (j, f) in c.forms.iter().enumerate() {
        let _ = writeln!(o, "  {} = {}", names[j], form_text(spec, &p, f));
    }
    for ic in &c.integrable {
        let terms: Vec<(&RatFunc, &str)> = ic
            .coefficients
            .iter()
            .zip(&names)
            .map(|(x, n)| (x, n.as_str()))
            .collect();
        let _ = writeln!(
            o,
            "  integrable: {} = {}",
            p.combination(&terms, Format::Unicode),
            form_text(spec, &p, &ic.form)
        );
        if let Some(phi) = &ic.integral {
            let _ = writeln!(o, "    {} = const", u(phi));
        }
    }
    let _ = writeln!(
        o,
        "  rank of the distribution {}, of its Lie closure {}: {} holonomic, {} nonholonomic of {} constraints",
        c.distribution_rank,
        c.closure_rank,
        c.holonomic,
        c.nonholonomic,
        spec.n() - spec.m()
    );
    o
}

/// The letter that names the constraint forms: ω unless a symbol of the model is displayed
/// with it (a pseudovelocity ω), then the first free one of ϖ, η, ζ.
fn form_letter(spec: &ModelSpec) -> &'static str {
    ["ω", "ϖ", "η", "ζ", "κ"]
        .into_iter()
        .find(|l| spec.symbols.iter().all(|(_, s)| !s.unicode.starts_with(l)))
        .unwrap_or("ω")
}

fn form_text(spec: &ModelSpec, p: &Printer, f: &[RatFunc]) -> String {
    let names: Vec<String> = spec
        .coordinates
        .iter()
        .map(|&i| format!("d{}", spec.symbols.get(i).unicode))
        .collect();
    let terms: Vec<(&RatFunc, &str)> = f.iter().zip(&names).map(|(e, n)| (e, n.as_str())).collect();
    {
        p.combination(&terms, Format::Unicode)
    }
}

fn measure_text(spec: &ModelSpec, a: &[RatFunc]) -> String {
    let p = Printer::new(&spec.symbols);
    let wedge: Vec<String> = spec
        .pseudovelocities
        .iter()
        .map(|&i| format!("d{}", spec.symbols.get(i).unicode))
        .collect();
    let mut dens = Vec::new();
    for (k, e) in a.iter().enumerate() {
        if e.is_zero() {
            continue;
        }
        let nu = &spec.symbols.get(spec.pseudovelocities[k]).unicode;
        dens.push(format!("|{nu}|^({})", p.print(e, Format::Unicode)));
    }
    if dens.is_empty() {
        wedge.join("∧")
    } else {
        format!("{} · {}", dens.join(" "), wedge.join("∧"))
    }
}

fn ascii_matrix(p: &Printer, m: &Matrix) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| {
                Value::Array(
                    m.row(i)
                        .iter()
                        .map(|e| Value::String(p.print(e, Format::Ascii)))
                        .collect(),
                )
            })
            .collect(),
    )
}

/// One model as a JSON object, every expression in the ASCII form.
pub fn json_model(eq: &Equations) -> Value {
    let spec = &eq.spec;
    let p = Printer::new(&spec.symbols);
    let a = |e: &RatFunc| Value::String(p.print(e, Format::Ascii));
    let of_kind = |k: SymbolKind| -> Vec<Value> {
        spec.parameters
            .iter()
            .map(|par| spec.symbols.get(par.symbol))
            .filter(|s| s.kind == k)
            .map(|s| Value::String(s.name.clone()))
            .collect()
    };
    let params = of_kind(SymbolKind::Parameter);
    let inputs = of_kind(SymbolKind::Input);
    let integrals: Vec<Value> = eq
        .first_integrals
        .iter()
        .map(|fi| {
            json!({
                "kind": match fi.kind { IntegralKind::Energy => "energy", IntegralKind::Linear => "linear" },
                "expr": a(&fi.expr),
            })
        })
        .collect();
    let measure = match &eq.invariant_measure {
        Some(im) => json!({
            "exponents": im.exponents.iter().map(a).collect::<Vec<_>>(),
            "free_directions": im.free_directions,
        }),
        None => Value::Null,
    };
    let mut model = json!({
        "name": spec.name,
        "parameters": params,
        "coordinates": names(spec, &spec.coordinates, Format::Ascii),
        "pseudovelocities": names(spec, &spec.pseudovelocities, Format::Ascii),
        "normalization": a(&spec.normalization),
        "kinematics": (0..spec.n()).map(|i| a(&spec.velocity_in_nu(i))).collect::<Vec<_>>(),
        "lagrangian": a(&eq.lagrangian),
        "mass_matrix": ascii_matrix(&p, &eq.mass_matrix),
        "p_functions": eq.p_functions.iter().map(a).collect::<Vec<_>>(),
        "brackets": ascii_matrix(&p, &eq.brackets_star),
        "formal_brackets": ascii_matrix(&p, &eq.brackets),
        "rhs": eq.rhs.iter().map(a).collect::<Vec<_>>(),
        "acceleration": eq.acceleration.iter().map(a).collect::<Vec<_>>(),
        "energy": a(&eq.energy),
        "first_integrals": integrals,
        "invariant_measure": measure,
        "constraints": {
            "holonomic": eq.constraints.holonomic,
            "nonholonomic": eq.constraints.nonholonomic,
            "integrable": eq.constraints.integrable.iter().map(|ic| json!({
                "form": ic.form.iter().map(a).collect::<Vec<_>>(),
                "integral": ic.integral.as_ref().map(a),
            })).collect::<Vec<_>>(),
        },
    });
    // Keys that only forced models have, so that the free models' JSON keeps its shape.
    if let Some(obj) = model.as_object_mut() {
        if !inputs.is_empty() {
            obj.insert("inputs".into(), Value::Array(inputs));
        }
        if !spec.time_scale.is_one() {
            obj.insert("time_scale".into(), a(&spec.time_scale));
        }
        if !spec.combinations.is_empty() {
            let combos: serde_json::Map<String, Value> = spec
                .combinations
                .iter()
                .map(|(c, e)| (spec.symbols.get(*c).name.clone(), a(e)))
                .collect();
            obj.insert("combinations".into(), Value::Object(combos));
        }
        if eq.generalized_forces.iter().any(|q| !q.is_zero()) {
            obj.insert(
                "generalized_forces".into(),
                Value::Array(eq.generalized_forces.iter().map(a).collect()),
            );
        }
    }
    model
}

/// Several models as `{"models": [...]}`.
pub fn json(eqs: &[&Equations]) -> Value {
    json!({ "models": eqs.iter().map(|e| json_model(e)).collect::<Vec<_>>() })
}

/// A linearization as JSON: `{"jacobian", "charpoly", "variable", "zero_roots",
/// "positive_factor", "reduced", "hurwitz"}`, expressions in the ASCII form.
pub fn json_linearization(lin: &Linearization) -> Value {
    let p = Printer::new(&lin.symbols);
    let a = |e: &RatFunc| Value::String(p.print(e, Format::Ascii));
    json!({
        "jacobian": ascii_matrix(&p, &lin.jacobian),
        "charpoly": p.poly(&lin.charpoly, Format::Ascii),
        "variable": lin.symbols.get(lin.mu.index).name,
        "zero_roots": lin.zero_roots,
        "kernel_dimension": lin.kernel_dimension,
        "positive_factor": p.poly(&lin.positive_factor, Format::Ascii),
        "reduced": p.collected(&lin.reduced, lin.mu, Format::Ascii),
        "hurwitz": lin.hurwitz.iter().map(a).collect::<Vec<_>>(),
        "conditions": lin.conditions.iter().map(|c| Value::String(format!("{} > 0", p.print(c, Format::Ascii)))).collect::<Vec<_>>(),
        "violated": lin.violated,
    })
}

/// A linearization as text (Unicode) or LaTeX.
pub fn text_linearization(
    eq: &Equations,
    lin: &Linearization,
    f: Format,
    collect: Option<&str>,
) -> String {
    let p = Printer::new(&lin.symbols);
    let by = collect.and_then(|n| lin.symbols.var_named(n));
    let mut o = String::new();
    let _ = writeln!(
        o,
        "model {}: A δν̇ = B δν at ({})",
        eq.spec.name,
        lin.point
            .iter()
            .map(|e| p.print(e, f))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(o, "B:");
    for i in 0..lin.jacobian.nrows() {
        let row: Vec<String> = lin.jacobian.row(i).iter().map(|e| p.print(e, f)).collect();
        let _ = writeln!(o, "  [{}]", row.join(", "));
    }
    // The variable's own name: μ, or μ₁ when the model has a symbol μ.
    let mu = p.print(&RatFunc::var(lin.mu), f);
    let _ = writeln!(o, "det({mu}A − B) = {}", p.poly(&lin.charpoly, f));
    let _ = writeln!(
        o,
        "zero roots: {} ({} from the kernel of B: a manifold of equilibria)",
        lin.zero_roots, lin.kernel_dimension
    );
    let _ = writeln!(o, "positive factor: {}", p.poly(&lin.positive_factor, f));
    let _ = writeln!(o, "reduced: {}", p.collected(&lin.reduced, lin.mu, f));
    for (k, h) in lin.hurwitz.iter().enumerate() {
        let _ = writeln!(o, "Δ{} = {}", k + 1, collected_in(&p, h, by, f));
    }
    let _ = writeln!(
        o,
        "asymptotic stability of the reduced roots (Liénard–Chipart):"
    );
    for c in &lin.conditions {
        let _ = writeln!(o, "  {} > 0", p.print(c, f));
    }
    if lin.conditions.is_empty() && !lin.violated {
        if lin.reduced.degree(lin.mu).unwrap_or(0) == 0 {
            let _ = writeln!(o, "  none: every root is a zero root");
        } else {
            let _ = writeln!(o, "  every condition holds under the declared signs");
        }
    }
    if lin.violated {
        let _ = writeln!(
            o,
            "  a condition is violated under the declared signs: unstable"
        );
    }
    o
}

fn latex_matrix(p: &Printer, m: &Matrix) -> String {
    let rows: Vec<String> = (0..m.nrows())
        .map(|i| {
            m.row(i)
                .iter()
                .map(|e| p.print(e, Format::Latex))
                .collect::<Vec<_>>()
                .join(" & ")
        })
        .collect();
    format!(
        "\\begin{{pmatrix}} {} \\end{{pmatrix}}",
        rows.join(" \\\\ ")
    )
}

/// The derivation as LaTeX (an `align*` block per section).
pub fn latex(eq: &Equations) -> String {
    let spec = &eq.spec;
    let p = Printer::new(&spec.symbols);
    let l = |e: &RatFunc| p.print(e, Format::Latex);
    let mut o = String::new();
    let _ = writeln!(o, "% omni: model {}", spec.name);
    let _ = writeln!(o, "\\begin{{align*}}");
    if !spec.time_scale.is_one() {
        let _ = writeln!(o, "\\tau &= {}\\, t \\\\", l(&spec.time_scale));
    }
    for (c, e) in &spec.combinations {
        let _ = writeln!(o, "{} &= {} \\\\", spec.symbols.get(*c).latex, l(e));
    }
    let _ = writeln!(o, "L^* &= {} \\\\", l(&eq.lagrangian));
    let _ = writeln!(
        o,
        "\\mathbf{{A}} &= {} \\\\",
        latex_matrix(&p, &eq.mass_matrix)
    );
    for (a, pa) in eq.p_functions.iter().enumerate() {
        let _ = writeln!(o, "P_{{{}}} &= {} \\\\", a + 1, l(pa));
    }
    let m = spec.m();
    for a in 0..m {
        for b in a + 1..m {
            let _ = writeln!(
                o,
                "\\{{P_{{{}}}, P_{{{}}}\\}} &= {}, & \\{{P_{{{}}}, P_{{{}}}\\}}^* &= {} \\\\",
                a + 1,
                b + 1,
                l(&eq.brackets[(a, b)]),
                a + 1,
                b + 1,
                l(&eq.brackets_star[(a, b)])
            );
        }
    }
    let f: Vec<String> = eq.rhs.iter().map(&l).collect();
    let _ = writeln!(
        o,
        "\\mathbf{{A}}\\dot{{\\nu}} &= \\begin{{pmatrix}} {} \\end{{pmatrix}} \\\\",
        f.join(" \\\\ ")
    );
    let _ = writeln!(o, "h &= {} \\\\", l(&eq.energy));
    for fi in &eq.first_integrals {
        if fi.kind == IntegralKind::Linear {
            let _ = writeln!(o, "I &= {} \\\\", l(&fi.expr));
        }
    }
    let _ = writeln!(o, "\\end{{align*}}");
    o
}

fn steady_header(eq: &Equations, st: &SteadyMotions, p: &Printer, f: Format) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "model {}: steady motions, F(ν) = 0", eq.spec.name);
    let written: Vec<String> = (0..eq.spec.m())
        .map(|a| {
            let nu = RatFunc::var(eq.spec.nu(a));
            if st.point[a] == nu {
                p.print(&nu, f)
            } else {
                format!("{} = {}", p.print(&nu, f), p.print(&st.point[a], f))
            }
        })
        .collect();
    let _ = writeln!(o, "unknowns: {}", written.join(", "));
    if !st.given.is_empty() {
        let given: Vec<String> = st
            .given
            .iter()
            .map(|(v, e)| format!("{} = {}", p.print(&RatFunc::var(*v), f), p.print(e, f)))
            .collect();
        let _ = writeln!(o, "given: {}", given.join(", "));
    }
    o
}

/// `e` collected in powers of `x` when it is a polynomial in it, printed as it is otherwise
/// (and when there is no `x`).
fn collected_in(p: &Printer, e: &RatFunc, x: Option<Var>, f: Format) -> String {
    match x {
        Some(x) if e.denom().is_one() && e.numer().contains(x) => p.collected(e.numer(), x, f),
        _ => p.print(e, f),
    }
}

/// The steady motions as text (`f` chooses Unicode or LaTeX expressions): each family with
/// its solution, its conditions, its curve data, and the linearization there.
pub fn text_steady(eq: &Equations, st: &SteadyMotions) -> String {
    text_steady_in(eq, st, Format::Unicode, None)
}

/// [`text_steady`] with expressions in the given format, and the Hurwitz determinants collected
/// in powers of the symbol named `collect` when given (R = fω² + g).
pub fn text_steady_in(
    eq: &Equations,
    st: &SteadyMotions,
    f: Format,
    collect: Option<&str>,
) -> String {
    let p = Printer::new(&st.symbols);
    let by = collect.and_then(|n| st.symbols.var_named(n));
    let sym = |v: Var| p.print(&RatFunc::var(v), f);
    let mut o = steady_header(eq, st, &p, f);
    for (k, fam) in st.families.iter().enumerate() {
        let _ = writeln!(o, "\nfamily {}:", k + 1);
        for e in &fam.equations {
            let shown = match fam.free.iter().find(|&&x| e.contains(x)) {
                Some(&x) => p.collected(e, x, f),
                None => p.poly(e, f),
            };
            let _ = writeln!(o, "  {shown} = 0");
        }
        for (v, e) in &fam.relations {
            let _ = writeln!(o, "  needs {} = {}", sym(*v), p.print(e, f));
        }
        for e in &fam.implicit_relations {
            let _ = writeln!(o, "  needs {} = 0", p.poly(e, f));
        }
        for e in &fam.nonzero {
            let _ = writeln!(o, "  where {} ≠ 0", p.poly(e, f));
        }
        for (v, e) in &fam.solved {
            let _ = writeln!(o, "  {} = {}", sym(*v), p.print(e, f));
        }
        if !fam.free.is_empty() {
            let free: Vec<String> = fam.free.iter().map(|v| sym(*v)).collect();
            let _ = writeln!(o, "  free: {}", free.join(", "));
        }
        if let Some(c) = &fam.curve {
            let _ = writeln!(
                o,
                "  curve in the ({}, {}) plane: {} = {}",
                sym(c.input),
                sym(c.parameter),
                sym(c.input),
                collected_in(&p, &c.input_value, Some(c.parameter), f)
            );
            for (v, e) in &c.solved {
                let _ = writeln!(
                    o,
                    "    on it {} = {}",
                    sym(*v),
                    collected_in(&p, e, Some(c.parameter), f)
                );
            }
            let _ = writeln!(o, "    folds where {} = 0", p.poly(&c.fold_equation, f));
            for fold in &c.folds {
                let side = match &fold.opens {
                    Ok(Opening::TowardsLarger) => format!("opens towards larger {}", sym(c.input)),
                    Ok(Opening::TowardsSmaller) => {
                        format!("opens towards smaller {}", sym(c.input))
                    }
                    Err(e) => format!("side unknown: {e}"),
                };
                let _ = writeln!(
                    o,
                    "    fold: {} = {}, {} = {}; {side}",
                    sym(c.parameter),
                    p.print(&fold.parameter, f),
                    sym(c.input),
                    p.print(&fold.input, f)
                );
            }
        }
        match st.linearize(eq, fam) {
            Ok(lin) => {
                let _ = writeln!(
                    o,
                    "  det(μA − B) = {}",
                    p.collected(&lin.charpoly, lin.mu, f)
                );
                if lin.zero_roots > 0 {
                    let _ = writeln!(
                        o,
                        "  zero roots: {} ({} from the kernel of B: a manifold of equilibria)",
                        lin.zero_roots, lin.kernel_dimension
                    );
                }
                for (k, h) in lin.hurwitz.iter().enumerate() {
                    let _ = writeln!(o, "  Δ{} = {}", k + 1, collected_in(&p, h, by, f));
                }
                if lin.conditions.is_empty() {
                    let _ = writeln!(o, "  asymptotically stable under the declared signs");
                } else {
                    let _ = writeln!(o, "  asymptotically stable when:");
                }
                for c in &lin.conditions {
                    let _ = writeln!(o, "    {} > 0", p.print(c, f));
                }
                if lin.violated {
                    let _ = writeln!(o, "  a condition is violated under the declared signs");
                }
            }
            Err(e) => {
                let _ = writeln!(o, "  no linearization: {e}");
            }
        }
    }
    o
}

/// The steady motions as JSON: `{"unknowns", "given", "families": [{"equations", "relations",
/// "nonzero", "solved", "curve", "charpoly", "hurwitz", "conditions"}]}`, ASCII expressions.
pub fn json_steady(eq: &Equations, st: &SteadyMotions) -> Value {
    let p = Printer::new(&st.symbols);
    let a = |e: &RatFunc| Value::String(p.print(e, Format::Ascii));
    let name = |v: Var| st.symbols.get(v.index).name.clone();
    let assignments = |list: &[(Var, RatFunc)]| -> Value {
        Value::Object(list.iter().map(|(v, e)| (name(*v), a(e))).collect())
    };
    let families: Vec<Value> = st
        .families
        .iter()
        .map(|fam| {
            let mut obj = serde_json::Map::new();
            obj.insert(
                "equations".into(),
                fam.equations
                    .iter()
                    .map(|e| Value::String(p.poly(e, Format::Ascii)))
                    .collect(),
            );
            obj.insert("relations".into(), assignments(&fam.relations));
            obj.insert(
                "implicit_relations".into(),
                fam.implicit_relations
                    .iter()
                    .map(|e| Value::String(p.poly(e, Format::Ascii)))
                    .collect(),
            );
            obj.insert(
                "nonzero".into(),
                fam.nonzero
                    .iter()
                    .map(|e| Value::String(p.poly(e, Format::Ascii)))
                    .collect(),
            );
            obj.insert("solved".into(), assignments(&fam.solved));
            obj.insert("point".into(), fam.point.iter().map(a).collect());
            let curve = match &fam.curve {
                None => Value::Null,
                Some(c) => json!({
                    "input": name(c.input),
                    "parameter": name(c.parameter),
                    "input_value": a(&c.input_value),
                    "solved": assignments(&c.solved),
                    "fold_equation": p.poly(&c.fold_equation, Format::Ascii),
                    "folds": c.folds.iter().map(|fo| json!({
                        "parameter": a(&fo.parameter),
                        "input": a(&fo.input),
                        "curvature": a(&fo.curvature),
                        "opens": match &fo.opens {
                            Ok(Opening::TowardsLarger) => json!("larger"),
                            Ok(Opening::TowardsSmaller) => json!("smaller"),
                            Err(e) => json!({"error": e.to_string()}),
                        },
                    })).collect::<Vec<_>>(),
                }),
            };
            obj.insert("curve".into(), curve);
            match st.linearize(eq, fam) {
                Ok(lin) => {
                    obj.insert(
                        "charpoly".into(),
                        Value::String(p.poly(&lin.charpoly, Format::Ascii)),
                    );
                    obj.insert("variable".into(), json!("mu"));
                    obj.insert("zero_roots".into(), json!(lin.zero_roots));
                    obj.insert("kernel_dimension".into(), json!(lin.kernel_dimension));
                    obj.insert("hurwitz".into(), lin.hurwitz.iter().map(a).collect());
                    obj.insert("conditions".into(), lin.conditions.iter().map(a).collect());
                    obj.insert("violated".into(), json!(lin.violated));
                }
                Err(e) => {
                    obj.insert("linearization_error".into(), json!(e.to_string()));
                }
            }
            Value::Object(obj)
        })
        .collect();
    json!({
        "model": eq.spec.name,
        "unknowns": (0..eq.spec.m()).map(|k| a(&st.point[k])).collect::<Vec<_>>(),
        "given": assignments(&st.given),
        "families": families,
    })
}

/// A linearization as a LaTeX `align*` block: B, det(μA − B), the Hurwitz determinants
/// (collected in the symbol named `collect` when given) and the stability conditions.
pub fn latex_linearization(eq: &Equations, lin: &Linearization, collect: Option<&str>) -> String {
    let p = Printer::new(&lin.symbols);
    let l = |e: &RatFunc| p.print(e, Format::Latex);
    let by = collect.and_then(|n| lin.symbols.var_named(n));
    let mut o = String::new();
    let point: Vec<String> = lin.point.iter().map(l).collect();
    let _ = writeln!(
        o,
        "% omni: linearization of {} at ({})",
        eq.spec.name,
        point.join(", ")
    );
    let _ = writeln!(o, "\\begin{{align*}}");
    let _ = writeln!(o, "B &= {} \\\\", latex_matrix(&p, &lin.jacobian));
    latex_stability(&mut o, &p, lin, by);
    let _ = writeln!(o, "\\end{{align*}}");
    o
}

/// The lines of a stability analysis inside an `align*` block.
fn latex_stability(o: &mut String, p: &Printer, lin: &Linearization, by: Option<Var>) {
    let l = |e: &RatFunc| p.print(e, Format::Latex);
    let _ = writeln!(
        o,
        "\\det(\\mu \\mathbf{{A}} - B) &= {} \\\\",
        p.collected(&lin.charpoly, lin.mu, Format::Latex)
    );
    if lin.zero_roots > 0 {
        let _ = writeln!(
            o,
            "&\\text{{zero roots: {} ({} from the kernel of $B$)}} \\\\",
            lin.zero_roots, lin.kernel_dimension
        );
    }
    for (k, h) in lin.hurwitz.iter().enumerate() {
        let _ = writeln!(
            o,
            "\\Delta_{{{}}} &= {} \\\\",
            k + 1,
            collected_in(p, h, by, Format::Latex)
        );
    }
    if lin.conditions.is_empty() {
        let _ = writeln!(
            o,
            "&\\text{{asymptotically stable under the declared signs}} \\\\"
        );
    } else {
        let _ = writeln!(o, "&\\text{{asymptotically stable when}} \\\\");
    }
    for c in &lin.conditions {
        let _ = writeln!(o, "&{} > 0 \\\\", l(c));
    }
    if lin.violated {
        let _ = writeln!(
            o,
            "&\\text{{a condition is violated under the declared signs}} \\\\"
        );
    }
}

/// The steady motions as LaTeX: one `align*` block per family.
pub fn latex_steady(eq: &Equations, st: &SteadyMotions, collect: Option<&str>) -> String {
    let p = Printer::new(&st.symbols);
    let l = |e: &RatFunc| p.print(e, Format::Latex);
    let sym = |v: Var| p.print(&RatFunc::var(v), Format::Latex);
    let by = collect.and_then(|n| st.symbols.var_named(n));
    let mut o = String::new();
    let _ = writeln!(o, "% omni: steady motions of {}", eq.spec.name);
    let unknowns: Vec<String> = (0..eq.spec.m())
        .map(|a| format!("{} = {}", l(&RatFunc::var(eq.spec.nu(a))), l(&st.point[a])))
        .collect();
    let _ = writeln!(o, "% unknowns: {}", unknowns.join(", "));
    if !st.given.is_empty() {
        let given: Vec<String> = st
            .given
            .iter()
            .map(|(v, e)| format!("{} = {}", sym(*v), l(e)))
            .collect();
        let _ = writeln!(o, "% given: {}", given.join(", "));
    }
    for (k, fam) in st.families.iter().enumerate() {
        let _ = writeln!(o, "% family {}", k + 1);
        let _ = writeln!(o, "\\begin{{align*}}");
        for e in &fam.equations {
            let shown = match fam.free.iter().find(|&&x| e.contains(x)) {
                Some(&x) => p.collected(e, x, Format::Latex),
                None => p.poly(e, Format::Latex),
            };
            let _ = writeln!(o, "0 &= {shown} \\\\");
        }
        for (v, e) in &fam.relations {
            let _ = writeln!(o, "{} &= {} && \\text{{(needed)}} \\\\", sym(*v), l(e));
        }
        for e in &fam.implicit_relations {
            let _ = writeln!(
                o,
                "0 &= {} && \\text{{(needed)}} \\\\",
                p.poly(e, Format::Latex)
            );
        }
        for e in &fam.nonzero {
            let _ = writeln!(o, "&{} \\neq 0 \\\\", p.poly(e, Format::Latex));
        }
        for (v, e) in &fam.solved {
            let _ = writeln!(o, "{} &= {} \\\\", sym(*v), l(e));
        }
        if let Some(c) = &fam.curve {
            let _ = writeln!(
                o,
                "{} &= {} && \\text{{(the curve)}} \\\\",
                sym(c.input),
                collected_in(&p, &c.input_value, Some(c.parameter), Format::Latex)
            );
            for (v, e) in &c.solved {
                let _ = writeln!(
                    o,
                    "{} &= {} && \\text{{(on the curve)}} \\\\",
                    sym(*v),
                    collected_in(&p, e, Some(c.parameter), Format::Latex)
                );
            }
            for fold in &c.folds {
                let side = match &fold.opens {
                    Ok(Opening::TowardsLarger) => {
                        format!("opens towards larger ${}$", sym(c.input))
                    }
                    Ok(Opening::TowardsSmaller) => {
                        format!("opens towards smaller ${}$", sym(c.input))
                    }
                    Err(_) => "side not decided by the declared signs".to_string(),
                };
                let _ = writeln!(
                    o,
                    "{{{}}}_{{0}} &= {}, & {{{}}}_{{0}} &= {} && \\text{{(fold; {side})}} \\\\",
                    sym(c.parameter),
                    l(&fold.parameter),
                    sym(c.input),
                    l(&fold.input)
                );
            }
        }
        match st.linearize(eq, fam) {
            Ok(lin) => latex_stability(&mut o, &p, &lin, by),
            Err(e) => {
                let _ = writeln!(o, "&\\text{{no linearization: {e}}} \\\\");
            }
        }
        let _ = writeln!(o, "\\end{{align*}}");
    }
    o
}
