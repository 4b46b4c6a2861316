//! Robustness: the front end must never panic, whatever the input. Every
//! test input is fed truncated at every character boundary, and with a
//! sliding window of bytes removed, through the full preprocessor and
//! parser (includes resolve against the real test directories, so
//! truncated headers are exercised too via the originals).

mod common;

use common::{front_text, sl_files};
use rslc::{FsLoader, Stages};

fn all_inputs() -> Vec<(String, String)> {
    [
        "tests/in",
        "tests/in/include",
        "tests/diag",
        "tests/diag/include",
        "../shaderlibs/rsl",
    ]
    .iter()
    .flat_map(|d| {
        let mut v = sl_files(d);
        // Headers too.
        if let Ok(rd) = std::fs::read_dir(d) {
            v.extend(
                rd.filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.extension().is_some_and(|x| x == "h")),
            );
        }
        v
    })
    .map(|p| {
        (
            p.display().to_string(),
            std::fs::read_to_string(&p).unwrap_or_default(),
        )
    })
    .collect()
}

#[test]
fn truncated_prefixes_do_not_panic() {
    let inputs = all_inputs();
    assert!(
        inputs.len() > 40,
        "expected the test inputs to be found, got {}",
        inputs.len()
    );
    for (name, text) in &inputs {
        for cut in (0..=text.len()).filter(|&i| text.is_char_boundary(i)) {
            // The result does not matter, only that it returns.
            let _ = front_text(
                name,
                &text[..cut],
                &["tests/in/include", "tests/diag/include"],
                &FsLoader,
                Stages::Parse,
            );
        }
    }
}

#[test]
fn removed_spans_do_not_panic() {
    for (name, text) in &all_inputs() {
        let bytes = text.as_bytes();
        for start in (0..bytes.len()).step_by(7) {
            for len in [1, 3, 11] {
                let end = (start + len).min(bytes.len());
                let mut mutated = bytes[..start].to_vec();
                mutated.extend_from_slice(&bytes[end..]);
                let s = String::from_utf8_lossy(&mutated);
                let stages = if start % 5 == 0 {
                    Stages::Lower
                } else {
                    Stages::Check
                };
                let _ = front_text(name, &s, &["tests/in/include"], &FsLoader, stages);
            }
        }
    }
}

#[test]
fn hostile_inputs_do_not_panic() {
    let cases = [
        "(".repeat(5000),
        "{".repeat(5000),
        "-".repeat(5000),
        "#if ".to_string() + &"(".repeat(5000),
        "#define a a a\n".to_string() + &"a ".repeat(100),
        "#define f(x) f(x) f(x)\nf(f(f(f(f(f(f(f(1))))))))".to_string(),
        "surface s() { x = ".to_string() + &"(1, ".repeat(500),
        "\u{0}\u{feff}é\\\n#\n##\n#define\n#include\n".to_string(),
        "surface s(".to_string() + &"float a; ".repeat(2000),
        // Just inside and just beyond the nesting limits: the recursive
        // passes (checker, dumper, drop) must cope with what is accepted.
        "surface s() { Ci = ".to_string() + &"-".repeat(1020) + "1; }",
        "surface s() { Ci = ".to_string() + &"1 + ".repeat(1020) + "1; }",
        "surface s() { Ci = ".to_string() + &"float ".repeat(1020) + "1; }",
        "surface s() { Ci = ".to_string() + &"(".repeat(250) + "1" + &")".repeat(250) + "; }",
        "surface s() { Ci = ".to_string() + &"-".repeat(100_000) + "1; }",
        "surface s() { Ci = ".to_string() + &"1 + ".repeat(100_000) + "1; }",
        "surface s() { ".to_string() + &"while (1) ".repeat(20_000) + "Ci = 1; }",
        "surface s() { ".to_string() + &"if (1) Ci = 1; else ".repeat(20_000) + "Ci = 1; }",
    ];
    for text in &cases {
        let analysis = front_text("hostile.sl", text, &[], &FsLoader, Stages::Lower);
        let _ = analysis.ast();
        let _ = analysis.diagnostics();
    }
}
