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

fn stdlib_files() -> Vec<String> {
    let mut files: Vec<String> = std::fs::read_dir("../shaderlibs/rsl")
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path().display().to_string()))
        .filter(|p| p.ends_with(".sl"))
        .collect();
    files.sort();
    files
}

fn read_dir_sorted(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect();
    v.sort();
    v
}

#[test]
fn bundles_are_deterministic() {
    let root = std::env::temp_dir().join(format!("rslc-bundle-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let files = stdlib_files();
    let mut outputs = Vec::new();
    for name in ["a.bundle", "b.bundle"] {
        let out = root.join(name).display().to_string();
        let mut args = vec!["-o", out.as_str()];
        args.extend(files.iter().map(String::as_str));
        let (code, _, err) = rslc(&args);
        assert_eq!((code, err.as_str()), (0, ""));
        outputs.push(read_dir_sorted(&root.join(name)));
    }
    assert_eq!(outputs[0], outputs[1], "same input, different bundle bytes");
    // Writing again over an existing bundle gives the same bytes too.
    let out = root.join("a.bundle").display().to_string();
    let mut args = vec!["-o", out.as_str()];
    args.extend(files.iter().map(String::as_str));
    assert_eq!(rslc(&args).0, 0);
    assert_eq!(read_dir_sorted(&root.join("a.bundle")), outputs[0]);

    let names: Vec<&str> = outputs[0].iter().map(|(n, _)| n.as_str()).collect();
    assert!(names.contains(&"manifest.json") && names.contains(&"runtime.wgsl"));
    let manifest: serde_json::Value = serde_json::from_slice(
        &outputs[0]
            .iter()
            .find(|(n, _)| n == "manifest.json")
            .unwrap()
            .1,
    )
    .unwrap();
    let shaders = manifest["shaders"].as_array().unwrap();
    assert_eq!(shaders.len(), files.len());
    for s in shaders {
        let wgsl = s["wgsl"].as_str().unwrap();
        assert!(names.contains(&wgsl), "{wgsl} missing");
    }
    let wood = shaders.iter().find(|s| s["name"] == "wood2").unwrap();
    assert!(wood["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .any(|p| p["name"] == "txtscale" && p["type"] == "float"));
    assert_eq!(manifest["sources"].as_array().unwrap().len(), files.len());
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn no_bundle_is_written_on_errors() {
    let root = std::env::temp_dir().join(format!("rslc-bundle-err-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let out = root.display().to_string();
    let (code, _, err) = rslc(&["-o", &out, "tests/diag/backend_runtime_string.sl"]);
    assert_eq!(code, 1);
    assert!(err.contains("concat() needs constant arguments"), "{err}");
    assert!(!root.exists());
}

/// `--strict` turns the compatibility rules of COMPAT.md into errors.
#[test]
fn strict_makes_compatibility_rules_errors() {
    let file = "tests/diag/compat_fbm_uniform_loop.sl";
    let (code, _, err) = rslc(&[file]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: uniform variable 'i' is assigned under a varying condition"),
        "{err}"
    );
    let (code, _, err) = rslc(&["--strict", file]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("error: cannot assign to uniform variable 'i' under a varying condition"),
        "{err}"
    );
}
