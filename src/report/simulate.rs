//! The report of `omni simulate`: the run's statistics, the final state by name, and the
//! drift of each exact first integral.

use super::document::{Document, Fact, Item, Label, Layout, Section};
use crate::simulate::Simulation;
use crate::Equations;

/// The document of a [`Simulation`] of `eq` over [0, t_end].
pub fn document(eq: &Equations, s: &Simulation, t_end: f64) -> Document {
    let sol = &s.solution;
    let state = |key: &str, heading: &str, y: &[f64]| {
        let mut sec = Section::new(key, Some(Label::plain(heading)), Layout::Object);
        for (n, v) in s.state_names.iter().zip(y) {
            sec.fact(n.clone(), Label::plain(n.clone()), Fact::Number(*v));
        }
        sec
    };
    let initial = state("initial_state", "initial state", &s.initial_state);
    let last = state(
        "final_state",
        &format!("state at t = {:e}", sol.final_time),
        &sol.final_state,
    );
    let (params, defaulted) = parameters(s);
    Document {
        symbols: eq.spec().symbols.clone(),
        title: Label::plain(format!("model {}: trajectory", eq.spec().name)),
        sections: vec![
            run(eq, s, t_end),
            params,
            defaulted,
            initial,
            last,
            invariants(eq, s),
        ],
    }
}

/// The run: model, evaluator, method, projection, the end time and the step counts.
fn run(eq: &Equations, s: &Simulation, t_end: f64) -> Section {
    let sol = &s.solution;
    let mut head = Section::new("run", None, Layout::Inline);
    head.fact(
        "model",
        Label::plain("model"),
        Fact::Words(eq.spec().name.clone()),
    );
    head.fact(
        "evaluator",
        Label::plain("right-hand side"),
        Fact::Words(if s.generated { "generated" } else { "tape" }.into()),
    );
    head.fact(
        "method",
        Label::plain("method"),
        Fact::Words(s.method.name().into()),
    );
    head.fact(
        "projected",
        Label::plain("projected"),
        Fact::Flag(s.projected),
    );
    head.fact("t_end", Label::plain("t_end"), Fact::Number(t_end));
    head.fact("steps", Label::plain("steps"), Fact::Count(sol.steps));
    head.fact(
        "rejected_steps",
        Label::plain("rejected steps"),
        Fact::Count(sol.rejected_steps),
    );
    head.fact(
        "rhs_evaluations",
        Label::plain("right-hand side evaluations"),
        Fact::Count(sol.rhs_evaluations),
    );
    head
}

/// The parameter values, and the parameters set to 1 because the equations do not hold them.
fn parameters(s: &Simulation) -> (Section, Section) {
    let mut params = Section::new(
        "parameters",
        Some(Label::plain("parameters")),
        Layout::Object,
    );
    for (n, v) in &s.parameters {
        params.fact(n.clone(), Label::plain(n.clone()), Fact::Number(*v));
    }
    // Listed in text only when some parameter was defaulted; JSON always has the key.
    let mut defaulted = Section::new("defaults", None, Layout::Inline);
    let names = Fact::Names(
        s.defaulted
            .iter()
            .map(|n| (n.clone(), n.clone(), n.clone()))
            .collect(),
    );
    if s.defaulted.is_empty() {
        defaulted.data("defaulted", names);
    } else {
        defaulted.fact(
            "defaulted",
            Label::plain("not in the equations of motion, set to 1"),
            names,
        );
    }
    (params, defaulted)
}

/// Each exact first integral: its expression, initial and final values and relative drift.
fn invariants(eq: &Equations, s: &Simulation) -> Section {
    let mut inv = Section::new(
        "invariants",
        Some(Label::plain("first integrals")),
        Layout::List,
    );
    for d in &s.integrals {
        let mut g = Section::new(
            "invariant",
            Some(Label::plain(d.name.clone())),
            Layout::Object,
        );
        g.data("name", Fact::Words(d.name.clone()));
        g.expr(
            "expression",
            Label::plain("expression"),
            &eq.first_integrals()[d.index].expr,
        );
        g.fact(
            "initial",
            Label::plain("initial value"),
            Fact::Number(d.drift.initial),
        );
        g.fact(
            "final",
            Label::plain("final value"),
            Fact::Number(d.drift.final_value),
        );
        let mut r = Section::new(
            "relative_drift",
            Some(Label::plain("relative drift")),
            Layout::Object,
        );
        r.fact(
            "max",
            Label::plain("max"),
            Fact::Number(d.drift.max_relative_drift),
        );
        r.fact(
            "final",
            Label::plain("final"),
            Fact::Number(d.drift.final_relative_drift),
        );
        g.items.push(Item::Group(r));
        inv.items.push(Item::Group(g));
    }
    inv
}
