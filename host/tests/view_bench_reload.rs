//! `reyes view --bench-reload` end to end under Xvfb (as `view_xvfb.rs`):
//! a textured scene in a temporary folder, two edits per row of the RIB, a
//! shader and the texture, in link mode; every row must be measured. (The
//! figures themselves are for BENCHMARKS.md, from a release build.)

mod common;

use common::{display, png};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn bench_reload_measures_rib_shader_and_texture_edits() {
    let (display, _xvfb) = match display() {
        Ok(d) => d,
        Err(why) => {
            assert!(
                std::env::var("CI").map_or(true, |v| v != "true"),
                "CI must run the Xvfb test: {why}"
            );
            println!("SKIP bench_reload_measures_rib_shader_and_texture_edits: {why}");
            eprintln!("SKIP bench_reload_measures_rib_shader_and_texture_edits: {why}");
            return;
        }
    };
    let dir = std::env::temp_dir().join(format!("reyes-view-bench-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("grid.png"), png([200, 100, 50])).unwrap();
    let scene = dir.join("textured.rib");
    std::fs::write(
        &scene,
        "Format 64 48 1\n\
         Projection \"perspective\" \"fov\" 40\n\
         Translate 0 0 5\n\
         WorldBegin\n\
         \x20 LightSource \"ambientlight\" 1 \"intensity\" 1\n\
         \x20 Surface \"texturedplastic\" \"texturename\" \"grid.png\"\n\
         \x20 Patch \"bilinear\" \"P\" [-1 -1 0  1 -1 0  -1 1 0  1 1 0]\n\
         WorldEnd\n",
    )
    .unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_reyes"))
        .arg("view")
        .arg(&scene)
        .args(["--size", "64", "48", "--samples", "1", "--mode", "link"])
        .args(["--bench-reload", "2"])
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .current_dir(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run reyes view");
    let out = wait(child, Duration::from_secs(300));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "reyes view failed: {}\n{stderr}",
        out.status
    );
    for (edit, file) in [
        ("rib", "textured.rib"),
        ("shader", "texturedplastic.sl"),
        ("texture", "grid.png"),
    ] {
        let row = stdout
            .lines()
            .find(|l| l.starts_with(edit) && l.contains(file))
            .unwrap_or_else(|| panic!("no {edit} row in\n{stdout}\n{stderr}"));
        let fields: Vec<&str> = row.split_whitespace().collect();
        assert_eq!(fields[1], "link", "{row}");
        let p50: f64 = fields[3].parse().expect("p50");
        let p95: f64 = fields[4].parse().expect("p95");
        assert!(p50 > 0.0 && p95 >= p50, "{row}");
    }
    assert!(
        !stdout.contains("inline"),
        "--mode link measures link only\n{stdout}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Waits for `child` to quit, at most `limit`.
fn wait(mut child: Child, limit: Duration) -> std::process::Output {
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return child.wait_with_output().unwrap();
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("reyes view --bench-reload did not finish within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}
