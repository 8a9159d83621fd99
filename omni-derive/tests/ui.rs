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

/// The profiles of trybuild's project, beside the copy of the workspace's that it makes.
///
/// trybuild builds its cases in a project of its own (`<target>/tests/trybuild/omni-derive`,
/// with its own target directory), under a copy of the workspace's profiles: omni-core and
/// omni-derive optimized, as the test suite's hot path wants them. The cases derive only small
/// models, so there the two are built unoptimized, which after a change to omni-core is most of
/// the suite's time. Cargo reads a config file in a parent of the directory it runs in, and a
/// config's profiles take precedence over the manifest's; every case is compiled and checked as
/// before.
const PROJECT_PROFILES: &str = "\
# Written by omni-derive/tests/ui.rs: the compile-fail suite's project builds omni-core and
# omni-derive unoptimized (its cases derive small models).
[profile.dev.package.omni-core]
opt-level = 0

[profile.dev.package.omni-derive]
opt-level = 0
";

fn unoptimized_project() {
    let target = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .expect("the target directory holds tmp/");
    let dir = target.join("tests").join("trybuild").join(".cargo");
    let file = dir.join("config.toml");
    if std::fs::read_to_string(&file).ok().as_deref() != Some(PROJECT_PROFILES) {
        std::fs::create_dir_all(&dir).expect("trybuild's directory");
        std::fs::write(&file, PROJECT_PROFILES).expect("the project's profiles");
    }
}

#[test]
fn ui() {
    unoptimized_project();
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*/*.rs");
    // A later glob overrides an earlier one for the files both match.
    t.pass("tests/ui/pass/*.rs");
}
