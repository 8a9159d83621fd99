//! The expansion of the derive, as the code generator emits it: the snapshot of the omniwheel
//! model's impl (pretty-printed), the committed expansion `tests/expanded.rs` of the facade
//! (compiled and linted there under strict lints, since rustc and clippy skip most lints in a
//! proc macro's output), and determinism. Unit tests, because a proc-macro crate exports only
//! its macros; the facade is a dev-dependency for the source of its built-in model.

use crate::codegen;
use omni::models::OmniVehicle;
use omni::NonholonomicModel;

/// Asserts a text snapshot stored as `snapshots/<name>.snap` at the workspace root, beside the
/// facade's.
fn snapshot(name: &str, value: &str) {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/../snapshots"));
    s.set_prepend_module_to_snapshot(false);
    s.set_omit_expression(true);
    s.bind(|| insta::assert_snapshot!(name, value));
}

/// Replaces every string literal equal to `source` by `"…"`, on the token tree (before
/// pretty-printing, which may wrap a long literal onto lines of its own); returns the count.
fn redact(
    tokens: proc_macro2::TokenStream,
    source: &str,
    count: &mut usize,
) -> proc_macro2::TokenStream {
    use proc_macro2::{Group, Literal, TokenTree};
    let target = Literal::string(source).to_string();
    tokens
        .into_iter()
        .map(|t| match t {
            TokenTree::Group(g) => {
                let mut inner = Group::new(g.delimiter(), redact(g.stream(), source, count));
                inner.set_span(g.span());
                TokenTree::Group(inner)
            }
            TokenTree::Literal(l) if l.to_string() == target => {
                *count += 1;
                TokenTree::Literal(Literal::string("…"))
            }
            other => other,
        })
        .collect()
}

#[test]
fn expansion_of_the_omniwheel_model() {
    let input: syn::DeriveInput = syn::parse_str(OmniVehicle::SOURCE).expect("source parses");
    let tokens = codegen::expand(&input);
    // The embedded source is long and already covered by the model file; elide it.
    let embedded = codegen::embedded_source(&input);
    let mut count = 0;
    let tokens = redact(tokens, &embedded, &mut count);
    assert_eq!(count, 1, "SOURCE, the description for people");
    // So is the validated description equations() reads: its own snapshot shows it a part a
    // line, which the literal's escapes would not.
    let spec = omni_core::syntax::parse_model(&input).expect("parses").spec;
    let spec_text = omni_core::embedded::write(&spec);
    let mut count = 0;
    let tokens = redact(tokens, &spec_text, &mut count);
    assert_eq!(count, 1, "the embedded spec, which equations() reads");
    snapshot("derive-embedded-omniwheel", &spec_text);
    let file: syn::File = syn::parse2(tokens).expect("the expansion is valid Rust");
    let pretty = prettyplease::unparse(&file);
    // The literal is redacted; SOURCE's rustdoc still shows the description, a line an entry.
    assert!(
        !pretty.contains("# [model"),
        "the source literal is redacted"
    );
    assert!(pretty.contains("\n #[model(\n"), "SOURCE's rustdoc");
    syn::parse_file(&pretty).expect("the redacted snapshot is valid Rust");
    snapshot("derive-expansion-omniwheel", &pretty);
}

/// Models whose expansion is committed as `tests/expanded.rs`, between them using every part of
/// the code generator: a q-dependent mass matrix, a nonzero parameter with negative powers, a
/// parameter-only denominator, forces, inputs and their combinations, a normalization, a time
/// scale, a square root, potential energy and dissipation; and the stable 1 ∓ cos θ of a sin²θ
/// in A and of a 1 − cos θ in U.
const EXPANDED_MODELS: &[&str] = &[
    r#"
/// A sleigh whose blade turns a wheel of inertia J, with a control torque: every feature the
/// code generator has, in one small model.
#[derive(NonholonomicModel, Debug)]
#[model(
    name = "strict-sleigh",
    coordinates(x, y, theta, phi),
    pseudovelocities(v, omega),
    kinematics(x = cos(theta)*v, y = sin(theta)*v, theta = omega/k, phi = v/(r + d)),
    kinetic_energy = m/2*((dot(x) - a*sin(theta)*dot(theta))^2
        + (dot(y) + a*cos(theta)*dot(theta))^2) + (I + m*sqrt(2)*sin(theta)^2)/2*dot(theta)^2
        + J/2*dot(phi)^2,
    potential_energy = g*m*sin(theta),
    dissipation = -c/2*omega^2,
    forces(phi = b*U - c*dot(phi)),
    normalize = m,
    time_scale = c/m,
    combine(u = b*U/c),
)]
pub struct StrictSleigh {
    /// m, the mass.
    #[param(positive)]
    pub m: f64,
    /// a, the distance from the blade to the centre of mass.
    #[param(positive)]
    pub a: f64,
    /// I, the moment of inertia about the centre of mass.
    #[param(symbol = "I", positive)]
    pub inertia: f64,
    /// J, the wheel's moment of inertia.
    #[param(symbol = "J", positive)]
    pub wheel: f64,
    /// k, a nonzero scale of the angular pseudovelocity.
    #[param(nonzero)]
    pub k: f64,
    /// r and d: the wheel turns at v/(r + d).
    pub r: f64,
    /// d.
    pub d: f64,
    /// g, gravity along the slope.
    pub g: f64,
    /// b, the motor constant.
    #[param(positive)]
    pub b: f64,
    /// c, the damping.
    #[param(positive)]
    pub c: f64,
    /// U, the control voltage.
    #[param(symbol = "U", input)]
    pub voltage: f64,
}
"#,
    r#"
/// A spherical pendulum: A = diag(m l², m l² sin²θ), U = m g l (1 − cos θ).
#[derive(NonholonomicModel, Debug)]
#[model(
    name = "spherical-pendulum",
    coordinates(theta, phi),
    pseudovelocities(w, p),
    kinematics(theta = w, phi = p),
    kinetic_energy = m*l^2*(dot(theta)^2 + sin(theta)^2*dot(phi)^2)/2,
    potential_energy = m*g*l*(1 - cos(theta)),
)]
pub struct SphericalPendulum {
    /// m, the mass.
    #[param(positive)]
    pub m: f64,
    /// l, the length of the rod.
    #[param(positive)]
    pub l: f64,
    /// g, gravity.
    pub g: f64,
}
"#,
];

/// The committed expansion: each model's struct without the derive's attributes, then the
/// code the derive emits for it.
fn expanded_source() -> String {
    let mut file: syn::File = syn::parse_quote! {
        //! The code `#[derive(NonholonomicModel)]` emits for the models of
        //! `omni-derive/src/expansion_tests.rs::EXPANDED_MODELS`, as ordinary source so that rustc and
        //! clippy lint it.
        //! Generated by `expansion_tests::committed_expansion_is_current`; do not edit.
    };
    for source in EXPANDED_MODELS {
        let input: syn::DeriveInput = syn::parse_str(source).expect("source parses");
        let tokens = codegen::expand(&input);
        let mut plain = input.clone();
        plain
            .attrs
            .retain(|a| a.path().is_ident("doc") || a.path().is_ident("derive"));
        for a in &mut plain.attrs {
            if a.path().is_ident("derive") {
                *a = syn::parse_quote!(#[derive(Debug)]);
            }
        }
        if let syn::Data::Struct(s) = &mut plain.data {
            for f in &mut s.fields {
                f.attrs.retain(|a| a.path().is_ident("doc"));
            }
        }
        file.items.push(syn::parse_quote!(#plain));
        let expansion: syn::File = syn::parse2(tokens).expect("the expansion is valid Rust");
        file.items.extend(expansion.items);
    }
    prettyplease::unparse(&file)
}

#[test]
fn committed_expansion_is_current() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/expanded.rs");
    let fresh = expanded_source();
    if std::env::var_os("OMNI_UPDATE_EXPANDED").is_some() {
        std::fs::write(path, &fresh).expect("write tests/expanded.rs");
    }
    // No blanket allows: only the two pedantic lints of straight-line code, and on the
    // model's callback macro and its re-export the lints a model in a function body or an
    // unused private module would raise (a `#[macro_export]` macro there is "non-local"; its
    // re-export is unused when nothing extends the model), and clippy's reading of a variant's
    // `extends(crate::...)`, data the macro carries, as the macro's own `crate`.
    for line in fresh.lines().filter(|l| l.contains("allow(")) {
        assert!(
            [
                "#[allow(clippy::similar_names, clippy::too_many_lines)]",
                "#[allow(non_local_definitions, clippy::crate_in_macro_def)]",
                "#[allow(unused_imports)]",
            ]
            .contains(&line.trim()),
            "an allow in the emitted code: {line}"
        );
    }
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        committed == fresh,
        "tests/expanded.rs is not the current expansion: rerun with OMNI_UPDATE_EXPANDED=1 and \
         read the diff"
    );
}

#[test]
fn expansion_is_deterministic() {
    let input: syn::DeriveInput = syn::parse_str(OmniVehicle::SOURCE).expect("source parses");
    let a = codegen::expand(&input).to_string();
    let b = codegen::expand(&input).to_string();
    assert_eq!(a, b);
}

/// An exact constant with no normal `f64` (10⁴⁰⁰, 10⁻⁴⁰⁰) is a compile error at the
/// `#[model]` attribute, not a 0 or an ∞ in the emitted code.
#[test]
fn a_constant_without_a_normal_f64_is_a_compile_error() {
    for scale in ["10^400", "10^(-400)"] {
        let source = format!(
            "#[model(coordinates(x), pseudovelocities(v), kinematics(x = v), \
             kinetic_energy = {scale}*m*dot(x)^2/2, potential_energy = m*x)] \
             struct Scaled {{ #[param(positive)] m: f64 }}"
        );
        let input: syn::DeriveInput = syn::parse_str(&source).expect("parses");
        let text = codegen::expand(&input).to_string();
        assert!(
            text.contains("compile_error") && text.contains("has no normal f64"),
            "{scale}: {text}"
        );
        // The error is at the attribute, whose `#` is the first character of the source (the
        // struct's name is further on).
        let first = codegen::expand(&input).into_iter().next().expect("tokens");
        let at = first.span().start();
        assert_eq!((at.line, at.column), (1, 0), "{scale}: at the attribute");
    }
}
