//! Data-driven RIB tests (naga-style): every `tests/rib/<kind>/*.rib` has
//! its expected output next to it. `UPDATE_EXPECT=1 cargo test -p reyes`
//! rewrites the expected files; otherwise a mismatch prints a line diff.
//!
//! - `tokens/*.rib` → `*.tokens`: the token dump.
//! - `requests/*.rib` → `*.trace`: one line per request (recording target).
//! - `errors/*.rib` → `*.err`: the rendered diagnostics of a failing build.
//! - `warnings/*.rib` → `*.warn`: the warnings of a build that succeeds.

use reyes::rib::{lexer, trace};
use reyes::scene_builder::{self, render_all, BuildOptions, Overrides, RibSource};
use std::fs;
use std::path::{Path, PathBuf};

fn rib_files(kind: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/rib")
        .join(kind);
    let mut files: Vec<PathBuf> = fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "rib"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no .rib files in {}", dir.display());
    files
}

/// A minimal line diff (longest common subsequence), `-` expected `+` actual.
fn diff(expected: &str, actual: &str) -> String {
    let a: Vec<&str> = expected.lines().collect();
    let b: Vec<&str> = actual.lines().collect();
    let mut lcs = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for i in (0..a.len()).rev() {
        for j in (0..b.len()).rev() {
            lcs[i][j] = if a[i] == b[j] {
                lcs[i + 1][j + 1] + 1
            } else {
                lcs[i + 1][j].max(lcs[i][j + 1])
            };
        }
    }
    let (mut i, mut j, mut out) = (0, 0, String::new());
    while i < a.len() || j < b.len() {
        if i < a.len() && j < b.len() && a[i] == b[j] {
            out += &format!("  {}\n", a[i]);
            i += 1;
            j += 1;
        } else if i < a.len() && (j == b.len() || lcs[i + 1][j] >= lcs[i][j + 1]) {
            out += &format!("- {}\n", a[i]);
            i += 1;
        } else {
            out += &format!("+ {}\n", b[j]);
            j += 1;
        }
    }
    out
}

/// Compares (or with UPDATE_EXPECT=1 rewrites) every expected file.
fn check(kind: &str, ext: &str, produce: impl Fn(&str, &str) -> String) {
    let update = std::env::var("UPDATE_EXPECT").is_ok_and(|v| v == "1");
    let mut failures = Vec::new();
    let files = rib_files(kind);
    for rib in &files {
        let src = fs::read_to_string(rib).expect("read rib");
        let name = format!(
            "{kind}/{}",
            rib.file_name().expect("name").to_string_lossy()
        );
        let actual = produce(&src, &name);
        let expect_path = rib.with_extension(ext);
        if update {
            fs::write(&expect_path, &actual).expect("write expected");
            continue;
        }
        match fs::read_to_string(&expect_path) {
            Ok(expected) if expected == actual => {}
            Ok(expected) => failures.push(format!(
                "{name}: output differs\n{}",
                diff(&expected, &actual)
            )),
            Err(_) => failures.push(format!(
                "{name}: no {} (run with UPDATE_EXPECT=1)\n{actual}",
                expect_path.display()
            )),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} failed:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}

#[test]
fn tokens() {
    check("tokens", "tokens", |src, name| {
        lexer::dump_tokens(src, name)
    });
}

#[test]
fn requests() {
    check("requests", "trace", trace::trace);
}

#[test]
fn errors() {
    check("errors", "err", |src, name| {
        match scene_builder::build(
            &[RibSource::new(name, src)],
            &BuildOptions::with_overrides(&Overrides::default()),
        )
        .map(|b| b.job)
        {
            Ok(_) => panic!("{name} built without an error"),
            Err(e) => e.render(Some(src)),
        }
    });
}

#[test]
fn warnings() {
    check("warnings", "warn", |src, name| match scene_builder::build(
        &[RibSource::new(name, src)],
        &BuildOptions::with_overrides(&Overrides::default()),
    )
    .map(|b| b.job)
    {
        Ok(job) => {
            let s = &job.scene;
            let quadrics = match s.quadrics.len() {
                0 => String::new(),
                n => format!(", {n} quadrics"),
            };
            format!(
                "{}ok: {} patches{quadrics}, {} lights, {} attribute sets\n",
                render_all(&job.warnings, Some(src)),
                s.patches.len(),
                s.lights.len(),
                s.attributes.len()
            )
        }
        Err(e) => panic!("{name} failed:\n{}", e.render(Some(src))),
    });
}

#[test]
fn at_least_fifteen_error_cases() {
    assert!(rib_files("errors").len() >= 15);
}
