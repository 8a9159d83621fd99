//! The facade's features: a user crate that depends on `omni` with `default-features = false`
//! (the derive, the generated code and the exact layer) pulls neither clap nor serde_json, which
//! only the command line and the JSON reports need.

use std::collections::BTreeSet;
use std::process::Command;

/// The package names in omni's normal dependency tree (omni included), as `cargo tree` resolves
/// it from the lock file, offline (the test's own build has every package it can list).
fn dependency_names(features: &[&str]) -> BTreeSet<String> {
    let out = Command::new(env!("CARGO"))
        .args(["tree", "--offline", "-p", "omni", "-e", "normal"])
        .args(["--prefix", "none", "--format", "{p}"])
        .args(features)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .expect("cargo tree writes UTF-8")
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_owned)
        .collect()
}

fn banned(names: &BTreeSet<String>) -> Vec<&String> {
    names
        .iter()
        .filter(|n| n.starts_with("clap") || n.starts_with("serde"))
        .collect()
}

#[test]
fn no_default_features_pull_neither_clap_nor_serde_json() {
    let lean = dependency_names(&["--no-default-features"]);
    // The listing is real: the facade and what the generated code needs are in it.
    for needed in ["omni", "omni-core", "omni-derive", "nalgebra"] {
        assert!(lean.contains(needed), "{needed} missing from {lean:?}");
    }
    assert_eq!(banned(&lean), Vec::<&String>::new(), "{lean:?}");
    // And the check can fail: the default features (the command line) bring both.
    let full = dependency_names(&[]);
    let full_banned = banned(&full);
    for name in ["clap", "serde_json"] {
        assert!(full_banned.iter().any(|n| *n == name), "{full:?}");
    }
    assert!(lean.is_subset(&full));
}
