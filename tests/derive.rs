//! The derive as a user meets it: its expansion (snapshotted, pretty-printed), strict lints on
//! the generated code, the `crate = ...` override against a shadowing module, and the run-time
//! `equations()` agreeing with the compile-time derivation.

use crate::common::snapshot;
use omni::models::OmniVehicle;
use omni::NonholonomicModel;

#[test]
fn expansion_of_the_omniwheel_model() {
    let input: syn::DeriveInput = syn::parse_str(OmniVehicle::SOURCE).expect("source parses");
    let tokens = omni::core::codegen::expand(&input);
    let file: syn::File = syn::parse2(tokens).expect("the expansion is valid Rust");
    let pretty = prettyplease::unparse(&file);
    // The embedded source is long and already covered by the model file; elide it.
    let pretty = pretty
        .lines()
        .map(|l| {
            if l.contains("const SOURCE") || l.contains("equations_from_source(") {
                let cut = l.find('"').unwrap_or(l.len());
                format!("{}\"…\"", &l[..cut])
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    snapshot!("derive-expansion-omniwheel", pretty);
}

#[test]
fn expansion_is_deterministic() {
    let input: syn::DeriveInput = syn::parse_str(OmniVehicle::SOURCE).expect("source parses");
    let a = omni::core::codegen::expand(&input).to_string();
    let b = omni::core::codegen::expand(&input).to_string();
    assert_eq!(a, b);
}

#[test]
fn run_time_equations_match_a_fresh_derivation() {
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
    assert_eq!(o.parameter_values(), vec![3.0]);
    assert_eq!(shadowing::Overridden::NAME, "overridden");
}
