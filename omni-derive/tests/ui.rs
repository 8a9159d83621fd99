//! Compile-fail suite of `#[derive(NonholonomicModel)]`: each case under `tests/ui/<topic>/` is
//! one mistake (in the description, or in the use of what it derives: `api/`), and its `.stderr`
//! pins the message and the token it points at. The valid models under `tests/ui/pass/` must
//! compile and run. The cases are built against the facade without its default features, as a
//! user crate depending on `omni` with `default-features = false` gets it.
//!
//! The expected output is pinned to this machine's toolchain (rustc 1.95); another compiler may
//! word or lay out its diagnostics differently.
//! `TRYBUILD=overwrite cargo test --workspace --test ui` regenerates the `.stderr` files, which
//! must then be read: each should say what is wrong and where, with one error per mistake.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*/*.rs");
    // A later glob overrides an earlier one for the files both match.
    t.pass("tests/ui/pass/*.rs");
}
