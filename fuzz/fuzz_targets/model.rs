//! The model-description reader on arbitrary attribute text: the description of a sleigh
//! with the fuzzer's text as its `#[model(...)]` contents. Never a panic or a hang: an error or
//! equations.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if text.len() > 2048 {
        return;
    }
    let source = format!(
        "#[derive(NonholonomicModel)]\n#[model({text})]\npub struct Sleigh {{\n    \
         #[param(positive)] pub m: f64,\n    #[param(positive)] pub a: f64,\n    \
         #[param(symbol = \"I\", positive)] pub inertia: f64,\n}}\n"
    );
    let _ = omni_core::syntax::equations_from_source(&source);
});
