//! Integration tests of omni, one binary.

mod common;
mod numeric;

mod algebra;
mod cli;
mod derive;
mod models;
mod section1;
mod section2;
mod section3;
mod steady;
mod trailers;
mod ui;

/// The CLI fixture, compiled with the derive so that the two paths can be compared.
#[path = "fixtures/sleigh.rs"]
mod sleigh_fixture;

/// The generator of the sleigh with a chain of trailers, shared with `benches/constraints.rs`.
#[path = "fixtures/trailers.rs"]
mod trailers_fixture;
