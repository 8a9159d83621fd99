//! The stage boundaries: the builder and the derive go through one validate stage (same key,
//! same wording for the same mistake), and the ast serves the readers that only need a part.

use super::{crate_path, dimensions, parse_model, Key, SpecBuilder, SpecError};
use crate::algebra::Sign;
use syn::DeriveInput;

/// A one-coordinate model `x` with pseudovelocity `v` and parameter `m`, with `extra` items.
fn derive_input(items: &str) -> DeriveInput {
    syn::parse_str(&format!(
        "#[model({items})] struct Particle {{ #[param(positive)] m: f64 }}"
    ))
    .expect("a struct")
}

/// The message the derive reports for a description (only one error is expected).
fn derive_error(items: &str) -> String {
    let err = parse_model(&derive_input(items)).err().expect("an error");
    assert_eq!(err.clone().into_iter().count(), 1, "one error: {err}");
    err.to_string()
}

fn particle() -> SpecBuilder {
    SpecBuilder::new("particle")
        .parameter("m", Sign::Positive)
        .coordinates(&["x"])
        .pseudovelocities(&["v"])
}

/// The builder's error for a description.
fn builder_error(b: SpecBuilder) -> SpecError {
    b.build().expect_err("an error")
}

#[test]
fn builder_and_derive_word_a_second_row_alike() {
    let derive = derive_error(
        "coordinates(x), pseudovelocities(v), kinematics(x = v, x = 2*v), \
         kinetic_energy = m*dot(x)^2/2",
    );
    let built = builder_error(
        particle()
            .kinematics("x", "v")
            .kinematics("x", "2*v")
            .kinetic_energy("m*dot(x)^2/2"),
    );
    assert_eq!(built.key, Key::Kinematics);
    assert_eq!(built.message, derive);
    assert_eq!(derive, "a second row for coordinate `x` in kinematics(...)");
    assert_eq!(built.to_string(), format!("kinematics: {derive}"));
}

#[test]
fn builder_and_derive_word_the_algebra_rules_alike() {
    // The degree of T, found in the lowering, reported on the kinetic energy both ways.
    let derive = derive_error(
        "coordinates(x), pseudovelocities(v), kinematics(x = v), kinetic_energy = m*dot(x)^3",
    );
    let built = builder_error(particle().kinematics("x", "v").kinetic_energy("m*dot(x)^3"));
    assert_eq!(built.key, Key::KineticEnergy);
    assert_eq!(built.message, derive);
    assert!(derive.ends_with("it has degree 3"), "{derive}");
    // A time scale that is not provably positive.
    let derive = derive_error(
        "coordinates(x), pseudovelocities(v), kinematics(x = v), \
         kinetic_energy = m*dot(x)^2/2, time_scale = -m",
    );
    let built = builder_error(
        particle()
            .kinematics("x", "v")
            .kinetic_energy("m*dot(x)^2/2")
            .time_scale("-m"),
    );
    assert_eq!(built.key, Key::TimeScale);
    assert_eq!(built.message, derive);
}

#[test]
fn builder_reports_missing_and_reserved_names_as_the_derive_does() {
    let derive = derive_error("coordinates(x), pseudovelocities(v), kinematics(x = v)");
    let built = builder_error(particle().kinematics("x", "v"));
    assert_eq!(built.key, Key::KineticEnergy);
    assert_eq!(built.message, derive);
    let derive = derive_error(
        "coordinates(x, sin), pseudovelocities(v), kinematics(x = v, sin = v), \
         kinetic_energy = m*dot(x)^2/2",
    );
    let built = builder_error(
        SpecBuilder::new("particle")
            .parameter("m", Sign::Positive)
            .coordinates(&["x", "sin"])
            .pseudovelocities(&["v"])
            .kinematics("x", "v")
            .kinematics("sin", "v")
            .kinetic_energy("m*dot(x)^2/2"),
    );
    assert_eq!(
        (built.key, built.message.as_str()),
        (Key::Coordinates, derive.as_str())
    );
}

#[test]
fn builder_and_derive_lower_to_the_same_spec() {
    let items = "coordinates(x, y), pseudovelocities(v), kinematics(x = v), \
                 constraint_matrix(y) = [[2]], define(M = 2*m), kinetic_energy = M*dot(x)^2/2";
    let derived = parse_model(&derive_input(items)).expect("valid").spec;
    let built = SpecBuilder::new("particle")
        .parameter("m", Sign::Positive)
        .coordinates(&["x", "y"])
        .pseudovelocities(&["v"])
        .kinematics("x", "v")
        .constraint_matrix(&["y"], &[&["2"]])
        .define("M", "2*m")
        .kinetic_energy("M*dot(x)^2/2")
        .build()
        .expect("valid");
    assert_eq!(built.type_name, "");
    assert_eq!(derived.type_name, "Particle");
    assert_eq!(
        built,
        crate::mechanics::ModelSpec {
            type_name: String::new(),
            ..derived
        }
    );
}

#[test]
fn the_stub_readers_use_the_ast_despite_a_broken_item() {
    // A dangling `=` breaks one item; the lists and the crate path are still read.
    let input = derive_input(
        "crate = ::my_omni, coordinates(x, y), pseudovelocities(v), potential_energy = ",
    );
    assert_eq!(dimensions(&input), Some((2, 1)));
    let path = crate_path(&input);
    assert_eq!(quote::quote!(#path).to_string(), ":: my_omni");
    // Without a model attribute there is nothing to read.
    let bare: DeriveInput = syn::parse_str("struct Bare { m: f64 }").expect("a struct");
    assert_eq!(dimensions(&bare), None);
}

#[test]
fn a_key_that_cannot_be_read_is_one_error() {
    // The wrong form of `kinematics` is the mistake: its coordinates are not also reported
    // without a row, nor is a malformed kinetic energy reported missing.
    let derive = derive_error(
        "coordinates(x), pseudovelocities(v), kinematics = x, kinetic_energy = m*dot(x)^2/2",
    );
    assert_eq!(
        derive,
        "`kinematics` is written `kinematics(x = R*cos(theta)*nu1, ...)`"
    );
    let derive = derive_error(
        "coordinates(x), pseudovelocities(v), kinematics(x = v), kinetic_energy(m*dot(x)^2/2)",
    );
    assert_eq!(
        derive,
        "`kinetic_energy` is written `kinetic_energy = m*dot(x)^2/2`"
    );
}
