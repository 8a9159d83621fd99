//! The scope rules of the description language checked on the model as derived: every kind
//! of symbol (coordinate, velocity, pseudovelocity, parameter, input) put into every key
//! through every indirection (written out, an abbreviation of `define`, a parameter of the
//! base that a variant `substitute`s, a variant's `replace` or `with`). Each case must be
//! refused exactly when the language forbids that kind at that key, and otherwise derive the
//! model the Lagrange oracle confirms, equal to the one written out: an abbreviation or a
//! substitution never carries a symbol past a rule, and never loses one.
//!
//! The cases are enumerated, not sampled: 6 symbols × 9 keys × 5 indirections, each a sleigh
//! of three coordinates, derived in milliseconds.

use crate::common::oracle_agrees;
use omni::core::algebra::{Format, Printer, Sign};
use omni::core::mechanics::{derive, DeriveError, SpecBuilder};

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Kind {
    Coordinate,
    Velocity,
    Pseudovelocity,
    Parameter,
    Input,
}

/// The symbols put into each key, as written, with their kind.
const SYMBOLS: [(&str, Kind); 6] = [
    ("cos(theta)", Kind::Coordinate),
    ("x", Kind::Coordinate),
    ("dot(x)", Kind::Velocity),
    ("v", Kind::Pseudovelocity),
    ("c", Kind::Parameter),
    ("u", Kind::Input),
];

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Key {
    Kinematics,
    ConstraintMatrix,
    KineticEnergy,
    PotentialEnergy,
    Dissipation,
    Force,
    Normalize,
    TimeScale,
    Combine,
}

const KEYS: [Key; 9] = [
    Key::Kinematics,
    Key::ConstraintMatrix,
    Key::KineticEnergy,
    Key::PotentialEnergy,
    Key::Dissipation,
    Key::Force,
    Key::Normalize,
    Key::TimeScale,
    Key::Combine,
];

/// Whether the language allows a symbol of `kind` in the slot E of the key's template
/// ([`with_key`]), from the language reference (README, `omni-core/src/syntax.rs`), written
/// here independently of the front end's table: V(q) and Ξ(q) and the coefficients of T in the
/// velocities depend on q and parameters; U(q); Φ(q, ν) with inputs; F_i(q, q̇) with inputs;
/// the normalization and the time scale are parameters; a combination is linear in the
/// inputs with parameter coefficients.
fn allowed(key: Key, kind: Kind) -> bool {
    use Kind::*;
    match key {
        Key::Kinematics | Key::ConstraintMatrix | Key::KineticEnergy | Key::PotentialEnergy => {
            matches!(kind, Coordinate | Parameter)
        }
        Key::Dissipation => matches!(kind, Coordinate | Pseudovelocity | Parameter | Input),
        Key::Force => matches!(kind, Coordinate | Velocity | Parameter | Input),
        Key::Normalize | Key::TimeScale | Key::Combine => kind == Parameter,
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Indirection {
    /// The expression written in the key.
    Written,
    /// `define(d = E)`, the key using `d`.
    Define,
    /// The base uses its parameter `k` in the key; the variant has `substitute(k = E)`.
    Substitute,
    /// The base has the key with E = 0; the variant `replace`s it with E.
    Replace,
    /// The base lacks the key; the variant adds it `with` E (the optional keys only).
    With,
}

const INDIRECTIONS: [Indirection; 5] = [
    Indirection::Written,
    Indirection::Define,
    Indirection::Substitute,
    Indirection::Replace,
    Indirection::With,
];

const T: &str =
    "m/2*((dot(x) - a*sin(theta)*dot(theta))^2 + (dot(y) + a*cos(theta)*dot(theta))^2) \
                 + I/2*dot(theta)^2";

/// The sleigh's symbols: x, y, θ; v, ω; m, a, I, c > 0, k real, an input u.
fn declared(b: SpecBuilder) -> SpecBuilder {
    b.parameter("m", Sign::Positive)
        .parameter("a", Sign::Positive)
        .parameter("I", Sign::Positive)
        .parameter("c", Sign::Positive)
        .parameter("k", Sign::Real)
        .input("u")
        .coordinates(&["x", "y", "theta"])
        .pseudovelocities(&["v", "omega"])
}

/// The sleigh's parts other than `key`'s own: its kinematics (x, θ, and y unless Ξ gives it),
/// its kinetic energy unless `key` is T, and the input's force on y.
fn rest(b: SpecBuilder, key: Key) -> SpecBuilder {
    let mut b = b.kinematics("x", "cos(theta)*v");
    if key != Key::Kinematics {
        b = b.kinematics("theta", "omega");
    }
    if key != Key::ConstraintMatrix {
        b = b.kinematics("y", "sin(theta)*v");
    }
    if key != Key::KineticEnergy {
        b = b.kinetic_energy(T);
    }
    b.force("y", "u")
}

/// The key's template with E = `e`: each keeps the model regular for every allowed E
/// (the factor 1 + E² is positive).
fn with_key(b: SpecBuilder, key: Key, e: &str) -> SpecBuilder {
    let g = format!("(1 + ({e})^2)");
    match key {
        Key::Kinematics => b.kinematics("theta", &format!("omega*{g}")),
        Key::ConstraintMatrix => b.constraint_matrix(&["y"], &[&[&format!("sin(theta)*{g}"), "0"]]),
        Key::KineticEnergy => b.kinetic_energy(&format!("{T} + {g}*dot(theta)^2/2")),
        Key::PotentialEnergy => b.potential_energy(&format!("m*({e})^2")),
        Key::Dissipation => b.dissipation(&format!("-c*v^2*{g}/2")),
        Key::Force => b.force("theta", &format!("-c*dot(theta)*{g}")),
        Key::Normalize => b.normalize(&format!("m*{g}")),
        Key::TimeScale => b.time_scale(g.as_str()),
        Key::Combine => b.combine("w", &format!("{g}*u")),
    }
}

fn optional(key: Key) -> bool {
    !matches!(
        key,
        Key::Kinematics | Key::ConstraintMatrix | Key::KineticEnergy
    )
}

/// The model of one case, or `None` when the indirection does not apply to the key.
fn case(key: Key, e: &str, how: Indirection) -> Option<SpecBuilder> {
    let model = |e: &str| with_key(rest(declared(SpecBuilder::new("s")), key), key, e);
    Some(match how {
        Indirection::Written => model(e),
        Indirection::Define => model("d").define("d", e),
        Indirection::Substitute => SpecBuilder::variant("s", &model("k")).substitute("k", e),
        Indirection::Replace => {
            let part = |p: SpecBuilder| with_key(p, key, e);
            SpecBuilder::variant("s", &model("0")).replace(part)
        }
        Indirection::With => {
            if !optional(key) {
                return None;
            }
            let base = rest(declared(SpecBuilder::new("s")), key);
            SpecBuilder::variant("s", &base).with(|p| with_key(p, key, e))
        }
    })
}

/// A and F of a derivation in the ASCII form, to compare models whose symbol tables differ
/// (a substituted parameter is no longer declared).
fn shown(eq: &omni::Equations) -> Vec<String> {
    let p = Printer::new(&eq.spec().symbols);
    let m = eq.spec().m();
    let mut out: Vec<String> = (0..m)
        .flat_map(|i| (0..m).map(move |j| (i, j)))
        .map(|(i, j)| p.print(&eq.mass_matrix()[(i, j)], Format::Ascii))
        .collect();
    out.extend(eq.rhs().iter().map(|f| p.print(f, Format::Ascii)));
    out
}

#[test]
fn every_symbol_in_every_key_through_every_indirection_is_refused_or_derived_right() {
    let (mut refused, mut derived) = (0, 0);
    for key in KEYS {
        for (e, kind) in SYMBOLS {
            let mut written: Option<Vec<String>> = None;
            for how in INDIRECTIONS {
                let Some(b) = case(key, e, how) else {
                    continue;
                };
                // Definitions allow parameters, coordinates and velocities only.
                let defined = matches!(how, Indirection::Define | Indirection::Substitute);
                let expect_refusal = !allowed(key, kind)
                    || (defined && matches!(kind, Kind::Pseudovelocity | Kind::Input));
                let what = format!("{e} in {key:?} ({how:?})");
                match b.build() {
                    Err(err) => {
                        assert!(expect_refusal, "{what}: refused: {err}");
                        refused += 1;
                    }
                    Ok(spec) => {
                        assert!(!expect_refusal, "{what}: not refused");
                        assert_eq!(spec.scope_violation(), None, "{what}");
                        let eq = derive(&spec).unwrap_or_else(|err| panic!("{what}: {err}"));
                        oracle_agrees(&eq);
                        let s = shown(&eq);
                        match &written {
                            None => written = Some(s),
                            Some(w) => assert_eq!(&s, w, "{what}: differs from written out"),
                        }
                        derived += 1;
                    }
                }
            }
        }
    }
    // Every kind is refused somewhere and allowed somewhere; the counts pin the enumeration.
    assert_eq!((refused, derived), (142, 110), "refused, derived");
}

#[test]
fn an_abbreviation_that_carries_a_velocity_is_refused_at_the_use_and_where_it_was_written() {
    let b = rest(declared(SpecBuilder::new("s")), Key::PotentialEnergy)
        .define("d", "m*dot(x)")
        .define("e", "2*d")
        .potential_energy("e*x");
    let err = b.build().expect_err("a velocity in U");
    assert!(
        err.message
            .contains("`e` stands for an expression in `dot(x)`, a velocity, which cannot appear in the potential energy"),
        "{err}"
    );
}

#[test]
fn a_spec_built_by_hand_with_a_symbol_out_of_scope_is_refused_by_derive() {
    let spec = rest(declared(SpecBuilder::new("s")), Key::PotentialEnergy)
        .build()
        .expect("the sleigh");
    for (field, text) in [
        ("U", "dot(x)"),
        ("Phi", "dot(x)^2"),
        ("N", "cos(theta)"),
        ("s", "2 + cos(theta)"),
        ("V", "dot(theta)"),
    ] {
        let mut bad = spec.clone();
        let e = crate::common::formula(&bad.symbols, text);
        match field {
            "U" => bad.potential_energy = e,
            "Phi" => bad.dissipation = e,
            "N" => bad.normalization = e,
            "s" => bad.time_scale = e,
            _ => bad.map[(2, 1)] = e,
        }
        match derive(&bad) {
            Err(DeriveError::OutOfScope(v)) => {
                assert!(v.to_string().contains("cannot appear in"), "{field}: {v}")
            }
            other => panic!("{field}: {:?}", other.map(|_| ())),
        }
    }
}
