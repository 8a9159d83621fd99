//! Integration tests of omni, one binary.

mod common;
mod numeric;

mod algebra;
mod checked;
mod cli;
mod derive;
mod disc;
mod display;
mod escaping;
/// The emitted code of `derive::EXPANDED_MODELS` as ordinary source, under strict lints (rustc
/// and clippy skip most lints inside a proc macro's output). Written by prettyplease and compared
/// byte for byte with the current expansion, so rustfmt leaves it alone.
#[rustfmt::skip]
#[deny(
    warnings,
    unused_qualifications,
    unused_results,
    missing_debug_implementations,
    missing_docs,
    clippy::all,
    clippy::pedantic
)]
mod expanded;
mod families;
mod features;
mod figures;
mod function_length;
mod graph;
mod hopf;
mod hostile;
mod layouts;
mod measures;
mod models;
mod ode;
mod oracle;
mod precision;
mod scale;
mod scopes;
mod section1;
mod section2;
mod section3;
mod simulate;
mod soundness;
mod steady;
mod tape;
mod trailers;
mod values;
mod vehicles;
mod verify;

/// The CLI fixture, compiled with the derive so that the two paths can be compared.
#[path = "fixtures/sleigh.rs"]
mod sleigh_fixture;

/// The generator of the sleigh with a chain of trailers, shared with `benches/constraints.rs`.
#[path = "fixtures/trailers.rs"]
mod trailers_fixture;

/// The CLI fixture of variants, compiled with the derive.
#[path = "fixtures/variants.rs"]
mod variants_fixture;
