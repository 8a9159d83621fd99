//! The report of `omni hopf`: the stability of a family of steady motions along its
//! parameter at given parameter values, its exact critical values, and at each root of Δₙ₋₁
//! the Hopf point with the first Lyapunov coefficient and its normalization.

use super::document::{Document, Fact, Item, Label, Layout, Section};
use crate::core::algebra::{RatFunc, Q};
use crate::core::analysis::steady::SteadyMotions;
use crate::numeric::family::FamilyAnalysis;
use crate::numeric::hopf::HopfPoint;
use crate::Equations;
use omni_core::analysis::critical::CriticalKind;

/// What `omni hopf` reports on one model.
#[derive(Clone, Debug)]
pub struct HopfReport {
    /// The steady motions the family is one of.
    pub steady: SteadyMotions,
    /// The family's index in `steady.families`.
    pub family: usize,
    /// The parameter values, as given.
    pub parameters: Vec<(String, Q)>,
    /// The analysis.
    pub analysis: FamilyAnalysis,
}

/// The normalization of l₁, stated in every report.
pub const NORMALIZATION: &str = "Kuznetsov's first Lyapunov coefficient l1 = Re c1/omega0 \
    (z' = i omega0 z + c1 z|z|^2 on the centre manifold), eigenvectors Jq = i omega0 q, \
    J^T p = -i omega0 p normalized <q,q> = 1, <p,q> = 1; Re c1 = omega0*l1; with <q,q> = s the \
    value is s*l1";

fn num(x: f64) -> Fact {
    Fact::Words(format!("{x:.12e}"))
}

/// An exact enclosure shown by its ends rounded to 15 digits (the certified ends are the
/// rationals of the library's result).
fn enclosure(lo: &Q, hi: &Q) -> Fact {
    let f = |q: &Q| num_traits::ToPrimitive::to_f64(q).unwrap_or(f64::NAN);
    Fact::Words(format!("[{:.15e}, {:.15e}]", f(lo), f(hi)))
}

/// The document of a [`HopfReport`].
pub fn document(eq: &Equations, r: &HopfReport) -> Document {
    let sy = &r.steady.symbols;
    let a = &r.analysis;
    let x_name = sy.get_var(a.stability.parameter).name.clone();
    let mut head = Section::new("model", None, Layout::Inline);
    head.data("model", Fact::Words(eq.spec().name.clone()));
    head.data("family", Fact::Count(r.family + 1));
    head.data("parameter", Fact::Words(x_name.clone()));
    head.data("normalization", Fact::Words(NORMALIZATION.into()));
    let mut params = Section::new("parameters", Some(Label::plain("at")), Layout::Object);
    for (n, q) in &r.parameters {
        params.expr(
            n.clone(),
            Label::plain(n.clone()),
            &RatFunc::from(q.clone()),
        );
    }
    Document {
        symbols: sy.clone(),
        title: Label::words(
            format!(
                "model {}: stability along a family, Hopf points, l₁",
                eq.spec().name
            ),
            &format!("model {}: Hopf points", eq.spec().name),
        ),
        sections: vec![
            head,
            params,
            critical_points(a, &x_name),
            intervals(a),
            hopf_points(a, &x_name),
        ],
    }
}

/// The critical values of the parameter along the family, as exact enclosures.
fn critical_points(a: &FamilyAnalysis, x_name: &str) -> Section {
    let mut crit = Section::new(
        "critical_points",
        Some(Label::plain(format!("critical values of {x_name}"))),
        Layout::List,
    );
    for c in &a.stability.points {
        let mut g = Section::new("critical_point", None, Layout::Object);
        g.fact(
            "kind",
            Label::plain("kind"),
            Fact::Words(
                match c.kind {
                    CriticalKind::ZeroEigenvalue => "zero_eigenvalue",
                    CriticalKind::PairSumZero => "pair_sum_zero",
                    CriticalKind::NotOnFamily => "not_on_family",
                }
                .into(),
            ),
        );
        let (lo, hi) = c.value.enclosure(12);
        g.fact(
            "enclosure",
            Label::plain("in"),
            Fact::Words(format!("[{lo}, {hi}]")),
        );
        crit.items.push(Item::Group(g));
    }
    crit
}

/// The stability on each interval between critical values.
fn intervals(a: &FamilyAnalysis) -> Section {
    let mut intervals = Section::new(
        "intervals",
        Some(Label::plain("stability between them")),
        Layout::List,
    );
    for i in &a.stability.intervals {
        let mut g = Section::new("interval", None, Layout::Object);
        // The ends are rational points between critical values (exact in the library).
        let end = |e: &Option<Q>, inf: &str| match e {
            Some(q) => num(num_traits::ToPrimitive::to_f64(q).unwrap_or(f64::NAN)),
            None => Fact::Words(inf.into()),
        };
        g.fact("from", Label::plain("from"), end(&i.from, "-inf"));
        g.fact("to", Label::plain("to"), end(&i.to, "inf"));
        g.fact(
            "asymptotically_stable",
            Label::plain("asymptotically stable"),
            Fact::Flag(i.stable),
        );
        intervals.items.push(Item::Group(g));
    }
    intervals
}

/// The Hopf points: ω₀, l₁ and its exact enclosure, or why a root is not a Hopf point.
fn hopf_points(a: &FamilyAnalysis, x_name: &str) -> Section {
    let mut hopf = Section::new(
        "hopf_points",
        Some(Label::plain("Hopf points")),
        Layout::List,
    );
    for h in &a.hopf {
        let mut g = Section::new("hopf_point", None, Layout::Object);
        g.fact(x_name, Label::plain(x_name), num(h.parameter));
        match &h.hopf {
            Ok(p) => hopf_facts(&mut g, p),
            Err(e) => {
                g.fact(
                    "not_hopf",
                    Label::plain("not a Hopf point"),
                    Fact::Words(e.to_string()),
                );
            }
        }
        if let Some(ex) = &h.exact {
            match ex {
                Ok(ex) => g.fact(
                    "l1_exact",
                    Label::plain("l1 exactly in"),
                    enclosure(&ex.lo, &ex.hi),
                ),
                Err(e) => g.fact(
                    "l1_exact_error",
                    Label::plain("l1 not enclosed"),
                    Fact::Words(e.to_string()),
                ),
            };
        }
        hopf.items.push(Item::Group(g));
    }
    hopf
}

/// The numbers of one Hopf point.
fn hopf_facts(g: &mut Section, p: &HopfPoint) {
    g.fact("omega0", Label::new("ω₀", "\\omega_0"), num(p.omega0));
    g.fact("l1", Label::new("l₁", "l_1"), num(p.l1));
    g.fact(
        "re_c1",
        Label::new("Re c₁ = ω₀l₁", "\\operatorname{Re} c_1"),
        num(p.re_c1()),
    );
    g.fact(
        "subcritical",
        Label::plain("subcritical (l1 > 0)"),
        Fact::Flag(p.l1 > 0.0),
    );
    let state = p.state.iter().map(|v| format!("{v:.12e}"));
    g.fact(
        "state",
        Label::plain("state"),
        Fact::Words(state.collect::<Vec<_>>().join(", ")),
    );
    let others = p
        .others
        .iter()
        .map(|z| format!("{:.12e}{:+.12e}i", z.re, z.im));
    g.fact(
        "other_eigenvalues",
        Label::plain("other eigenvalues"),
        Fact::Words(others.collect::<Vec<_>>().join(", ")),
    );
}
