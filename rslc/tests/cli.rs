//! The `rslc` binary end to end: exit codes and diagnostics on stderr.

use std::process::Command;

fn rslc(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rslc"))
        .args(args)
        .output()
        .expect("running rslc");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn compiles_standard_library() {
    let files: Vec<String> = std::fs::read_dir("../shaderlibs/rsl")
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path().display().to_string()))
        .filter(|p| p.ends_with(".sl"))
        .collect();
    let args: Vec<&str> = files.iter().map(String::as_str).collect();
    let (code, _, err) = rslc(&args);
    assert_eq!((code, err.as_str()), (0, ""));
}

#[test]
fn errors_exit_1_with_located_messages() {
    let (code, _, err) = rslc(&["tests/diag/missing_semi.sl"]);
    assert_eq!(code, 1);
    assert!(
        err.starts_with("tests/diag/missing_semi.sl:3:16: error: expected ';', found 'float'\n"),
        "{err}"
    );
}

#[test]
fn defines_and_includes_from_the_command_line() {
    // error_directive.sl stops with #error unless QUALITY is defined.
    assert_eq!(rslc(&["tests/diag/error_directive.sl"]).0, 1);
    let (code, _, err) = rslc(&["-DQUALITY=2", "tests/diag/error_directive.sl"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let (code, out, _) = rslc(&[
        "-I",
        "tests/in/include",
        "--dump-ast",
        "tests/in/preprocess.sl",
    ]);
    assert_eq!(code, 0);
    assert!(out.starts_with("function float luminance"), "{out}");
}

#[test]
fn warnings_alone_exit_0() {
    let (code, _, err) = rslc(&["tests/diag/sema_unused.sl"]);
    assert_eq!(code, 0);
    assert!(err.ends_with("3 warnings generated.\n"), "{err}");
}

#[test]
fn usage_error_exits_2() {
    let (code, _, err) = rslc(&[]);
    assert_eq!(code, 2);
    assert!(err.contains("usage: rslc"), "{err}");
}
