//! The derive as a user meets it: its expansion (snapshotted, pretty-printed), strict lints on
//! the generated code, the `crate = ...` override against a shadowing module, and the run-time
//! `equations()` agreeing with the compile-time derivation.
//!
//! rustc and clippy skip most lints in the output of a proc macro (it is an external macro), so
//! a `#[deny(...)]` around a derive proves little. The expansion of [`EXPANDED_MODELS`] is
//! therefore also committed as ordinary source, `tests/expanded.rs`, compiled (and linted by
//! clippy) under strict lints in `tests/lib.rs`; `committed_expansion_is_current` keeps it equal
//! to the current expansion (`OMNI_UPDATE_EXPANDED=1` rewrites it; read the diff).

use crate::common::snapshot;
use omni::models::OmniVehicle;
use omni::NonholonomicModel;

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
    let tokens = omni_core::codegen::expand(&input);
    // The embedded source is long and already covered by the model file; elide it.
    let embedded = omni_core::codegen::embedded_source(&input);
    let mut count = 0;
    let tokens = redact(tokens, &embedded, &mut count);
    assert_eq!(count, 1, "SOURCE, which equations() reads");
    let file: syn::File = syn::parse2(tokens).expect("the expansion is valid Rust");
    let pretty = prettyplease::unparse(&file);
    // The literal is redacted; SOURCE's rustdoc still shows the description, a line an entry.
    assert!(
        !pretty.contains("# [model"),
        "the source literal is redacted"
    );
    assert!(pretty.contains("\n #[model(\n"), "SOURCE's rustdoc");
    syn::parse_file(&pretty).expect("the redacted snapshot is valid Rust");
    snapshot!("derive-expansion-omniwheel", pretty);
}

/// Models whose expansion is committed as `tests/expanded.rs`, between them using every part of
/// the code generator: a q-dependent mass matrix, a nonzero parameter with negative powers, a
/// parameter-only denominator, forces, inputs and their combinations, a normalization, a time
/// scale, a square root, potential energy and dissipation.
const EXPANDED_MODELS: &[&str] = &[r#"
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
"#];

/// The committed expansion: each model's struct without the derive's attributes, then the
/// code the derive emits for it.
fn expanded_source() -> String {
    let mut file: syn::File = syn::parse_quote! {
        //! The code `#[derive(NonholonomicModel)]` emits for the models of
        //! `tests/derive.rs::EXPANDED_MODELS`, as ordinary source so that rustc and clippy lint it.
        //! Generated by `derive::committed_expansion_is_current`; do not edit.
    };
    for source in EXPANDED_MODELS {
        let input: syn::DeriveInput = syn::parse_str(source).expect("source parses");
        let tokens = omni_core::codegen::expand(&input);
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
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/expanded.rs");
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

fn the_committed_expansion_runs() {
    use crate::expanded::StrictSleigh;
    let s = StrictSleigh {
        m: 2.0,
        a: 0.3,
        inertia: 0.5,
        wheel: 0.1,
        k: 2.0,
        r: 0.2,
        d: 0.1,
        g: 9.81,
        b: 0.7,
        c: 1.5,
        voltage: 1.0,
    };
    assert_eq!(s.validate(), Ok(()));
    // A ν̇ = F and det A = mass_determinant at random states (√2 keeps the exact comparison of
    // tests/numeric.rs out: it evaluates at rational points).
    let mut rng = crate::numeric::Lcg(5);
    for _ in 0..20 {
        let mut x = || (rng.next() % 4096) as f64 / 512.0 - 4.0;
        let q = StrictSleigh::config(&[x(), x(), x(), x()]);
        let nu = StrictSleigh::velocity(&[x(), x()]);
        let a = s.mass_matrix(&q);
        let f = s.rhs(&q, &nu);
        let acc = s.acceleration(&q, &nu);
        let residual = a * acc - f;
        assert!(residual.norm() <= 1e-10 * (1.0 + f.norm()), "A ν̇ = F");
        let det = s.mass_determinant(&q);
        assert!(
            (det - a.determinant()).abs() <= 1e-12 * (1.0 + det.abs()),
            "det A"
        );
    }
    let q = StrictSleigh::config(&[0.0, 0.0, 0.4, 0.0]);
    let nu = StrictSleigh::velocity(&[1.0, 0.5]);
    assert_eq!(s.try_acceleration(&q, &nu), Ok(s.acceleration(&q, &nu)));
    // The flat vector field: (q̇, ν̇) to the bit, checked and unchecked.
    let y = [0.0, 0.0, 0.4, 0.0, 1.0, 0.5];
    let (mut out, mut checked) = ([f64::NAN; 6], [f64::NAN; 6]);
    s.state_derivative(&y, &mut out);
    assert_eq!(s.try_state_derivative(&y, &mut checked), Ok(()));
    let (qdot, nudot) = (s.kinematics(&q, &nu), s.acceleration(&q, &nu));
    let want: Vec<f64> = qdot.iter().chain(nudot.iter()).copied().collect();
    assert_eq!(out.to_vec(), want);
    assert_eq!(checked, out);
    // r + d = 0 is a vanishing denominator of the kinematics.
    assert!(matches!(
        StrictSleigh { d: -0.2, ..s }.validate(),
        Err(omni::ParamError::Vanishes { .. })
    ));
    assert!(matches!(
        StrictSleigh { k: 0.0, ..s }.validate(),
        Err(omni::ParamError::Sign {
            assumption: omni::SignAssumption::NonZero,
            ..
        })
    ));
}

#[test]
fn expansion_is_deterministic() {
    let input: syn::DeriveInput = syn::parse_str(OmniVehicle::SOURCE).expect("source parses");
    let a = omni_core::codegen::expand(&input).to_string();
    let b = omni_core::codegen::expand(&input).to_string();
    assert_eq!(a, b);
}

#[test]
fn run_time_equations_match_a_fresh_derivation() {
    // SOURCE is the description alone: the doc comments stay on the struct.
    assert!(
        !OmniVehicle::SOURCE.contains("# [doc"),
        "{}",
        OmniVehicle::SOURCE
    );
    let first: syn::DeriveInput = syn::parse_str(OmniVehicle::SOURCE).expect("parses");
    assert!(first.attrs.iter().all(|a| a.path().is_ident("model")));
    if let syn::Data::Struct(st) = &first.data {
        assert!(st
            .fields
            .iter()
            .all(|f| f.attrs.iter().all(|a| a.path().is_ident("param"))));
    }
    let fresh = omni::core::syntax::equations_from_source(OmniVehicle::SOURCE).expect("derives");
    assert_eq!(&fresh, OmniVehicle::equations());
}

#[deny(
    warnings,
    unused_qualifications,
    unused_results,
    missing_debug_implementations
)]
mod strict {
    use omni::NonholonomicModel;

    /// A model compiled under strict lints.
    #[derive(NonholonomicModel, Debug)]
    #[model(
        coordinates(x, theta),
        pseudovelocities(v, w),
        kinematics(x = v*cos(theta) - w*sin(theta), theta = w/k),
        kinetic_energy = m*dot(x)^2/2 + m*k^2*dot(theta)^2/2,
    )]
    pub struct Strict {
        #[param(positive)]
        pub m: f64,
        #[param(positive)]
        pub k: f64,
    }
}

mod shadowing {
    /// A local module named like the facade: generated code must not pick it up.
    #[allow(dead_code)]
    mod omni {}

    use ::omni::NonholonomicModel;

    #[derive(NonholonomicModel)]
    #[model(
        coordinates(x),
        pseudovelocities(v),
        kinematics(x = v),
        kinetic_energy = m*dot(x)^2/2,
    )]
    pub struct Particle {
        #[param(positive)]
        pub m: f64,
    }

    pub mod renamed {
        pub use ::omni as facade;
    }

    #[derive(NonholonomicModel)]
    #[model(
        crate = renamed::facade,
        coordinates(x),
        pseudovelocities(v),
        kinematics(x = v),
        kinetic_energy = m*dot(x)^2/2,
    )]
    pub struct Overridden {
        #[param(positive)]
        pub m: f64,
    }
}

#[test]
fn strict_lints_and_crate_override_compile_and_run() {
    let s = strict::Strict { m: 2.0, k: 0.5 };
    let a = s.mass_matrix(&strict::Strict::config(&[0.0, 0.0]));
    assert!((a[(0, 0)] - 2.0).abs() < 1e-15);
    let p = shadowing::Particle { m: 3.0 };
    let v = shadowing::Particle::velocity(&[2.0]);
    assert!((p.energy(&shadowing::Particle::config(&[0.0]), &v) - 6.0).abs() < 1e-15);
    let o = shadowing::Overridden { m: 3.0 };
    assert_eq!(o.parameter_values(), [3.0]);
    assert_eq!(shadowing::Overridden::NAME, "overridden");
}
