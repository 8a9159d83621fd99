//! The front end, the numeric layer, the reports and the verifier are read by people who change
//! them: no function there is longer than [`MAX_LINES`] lines, so a rule, a step of the
//! integrator, a JSON key, a selector, a comparison, a kind of edit of the correction search or
//! a derived fact is found in a function that fits on a screen. The test parses the sources
//! with syn and measures every function, method and trait default from its signature to its
//! closing brace (nested functions count in their parent).

use std::path::{Path, PathBuf};

/// The longest function allowed in the covered trees.
const MAX_LINES: usize = 80;

/// The source trees the rule covers, relative to the workspace root.
const ROOTS: [&str; 7] = [
    "omni-core/src/front",
    "omni-core/src/syntax.rs",
    "omni-core/src/numeric.rs",
    "omni-core/src/numeric",
    "src/report",
    "src/verify.rs",
    "src/verify",
];

fn sources(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_dir() {
        let mut entries: Vec<_> = std::fs::read_dir(path)
            .expect("a source directory")
            .map(|e| e.expect("a directory entry").path())
            .collect();
        entries.sort();
        for e in entries {
            sources(&e, out);
        }
    } else if path.extension().is_some_and(|e| e == "rs") {
        out.push(path.to_path_buf());
    }
}

/// A function's first line (its `fn`, after attributes and docs) and its length in lines.
fn extent(sig: &syn::Signature, body: &syn::Block) -> (usize, usize) {
    let first = sig.fn_token.span.start().line;
    (first, body.brace_token.span.close().end().line - first + 1)
}

fn named(sig: &syn::Signature, body: &syn::Block) -> (String, usize, usize) {
    let (first, n) = extent(sig, body);
    (sig.ident.to_string(), first, n)
}

/// Every function in `items` as (name, first line, length in lines).
fn functions(items: &[syn::Item], out: &mut Vec<(String, usize, usize)>) {
    for item in items {
        match item {
            syn::Item::Fn(f) => out.push(named(&f.sig, &f.block)),
            syn::Item::Impl(imp) => {
                for it in &imp.items {
                    if let syn::ImplItem::Fn(f) = it {
                        out.push(named(&f.sig, &f.block));
                    }
                }
            }
            syn::Item::Trait(t) => {
                for it in &t.items {
                    if let syn::TraitItem::Fn(f) = it {
                        if let Some(b) = &f.default {
                            out.push(named(&f.sig, b));
                        }
                    }
                }
            }
            syn::Item::Mod(m) => {
                if let Some((_, inner)) = &m.content {
                    functions(inner, out);
                }
            }
            _ => {}
        }
    }
}

/// The functions of the covered trees longer than [`MAX_LINES`], as `file:line name (n lines)`.
fn too_long() -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for r in ROOTS {
        sources(&root.join(r), &mut files);
    }
    assert!(
        files.len() > 20,
        "the covered trees hold the front end, the reports and the verifier"
    );
    let mut long = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).expect("a readable source");
        let file = syn::parse_file(&text).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let mut fns = Vec::new();
        functions(&file.items, &mut fns);
        for (name, line, n) in fns {
            if n > MAX_LINES {
                let rel = f.strip_prefix(root).unwrap_or(&f);
                long.push(format!("{}:{line} {name} ({n} lines)", rel.display()));
            }
        }
    }
    long
}

#[test]
fn no_function_in_the_covered_trees_is_longer_than_the_bound() {
    let long = too_long();
    assert!(
        long.is_empty(),
        "functions longer than {MAX_LINES} lines:\n{}",
        long.join("\n")
    );
}

/// The measure itself: spans carry lines (proc-macro2's span locations are on), so a long
/// function is seen. Without them every length would be 1 and the rule could not fail.
#[test]
fn the_measure_sees_the_length_of_a_function() {
    let text = format!(
        "fn short() {{}}\nimpl X {{\n    fn long() {{\n{}    }}\n}}\n",
        "        f();\n".repeat(100)
    );
    let file = syn::parse_file(&text).expect("parses");
    let mut fns = Vec::new();
    functions(&file.items, &mut fns);
    assert_eq!(
        fns,
        vec![("short".to_string(), 1, 1), ("long".to_string(), 3, 102)]
    );
}
