//! End to end under Xvfb: `reyes view scenes/default.rib --frames 5
//! --screenshot out.png` opens the real window, renders and presents five
//! frames on the machine's Vulkan driver (lavapipe in CI) and saves the
//! last one; the screenshot must be the scene: the same pixels as an
//! offscreen render of the same scene at the same size.
//!
//! With `DISPLAY` unset the test starts `Xvfb` itself. Only where no X
//! server can be had at all does it print a visible SKIP; under CI
//! (`CI=true`) that is a failure, as `.ci/run` installs `xvfb`.

mod common;

use common::display;
use reyes::output;
use reyes::scene_builder::{self, BuildOptions, Overrides, RibSource};
use reyes_pipeline::Renderer;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn view_renders_the_scene_in_a_real_window() {
    let (display, _xvfb) = match display() {
        Ok(d) => d,
        Err(why) => {
            assert!(
                std::env::var("CI").map_or(true, |v| v != "true"),
                "CI must run the Xvfb test: {why}"
            );
            println!("SKIP view_renders_the_scene_in_a_real_window: {why}");
            eprintln!("SKIP view_renders_the_scene_in_a_real_window: {why}");
            return;
        }
    };
    let dir = std::env::temp_dir().join(format!("reyes-view-xvfb-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shot = dir.join("out.png");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/default.rib");
    let mut child = Command::new(env!("CARGO_BIN_EXE_reyes"))
        .arg("view")
        .arg(&scene)
        .args(["--frames", "5", "--screenshot"])
        .arg(&shot)
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .current_dir(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run reyes view");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(300) {
            let _ = child.kill();
            panic!("reyes view did not quit after 5 frames within 300 s");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(status.success(), "reyes view failed: {status}\n{stderr}");
    assert!(stderr.contains("saved"), "{stderr}");

    let got = output::read_image(&shot).expect("the screenshot");
    // Without a window manager the window has the RIB's 640x480.
    assert_eq!((got.width, got.height), (640, 480), "{stderr}");

    // The same scene, offscreen, at the same size, through the same writer.
    let src = std::fs::read_to_string(&scene).unwrap();
    let job = scene_builder::build(
        &[RibSource::new(scene.display().to_string(), &src)],
        &BuildOptions::with_overrides(&Overrides {
            resolution: Some([got.width, got.height]),
            ..Overrides::default()
        }),
    )
    .map(|b| b.job)
    .unwrap();
    let frame = Renderer::new()
        .expect("a Vulkan adapter")
        .render(&job.scene, &Default::default())
        .expect("render");
    let reference = dir.join("reference.png");
    output::write_image(&reference, &frame.image, &job.display_mode, false).unwrap();
    let want = output::read_image(&reference).unwrap();

    // Not blank, the same silhouette, the same colours.
    let n = (got.width * got.height) as usize;
    let covered = got.rgba.chunks(4).filter(|p| p[3] > 0.5).count();
    assert!(covered > n / 10 && covered < n, "coverage {covered} of {n}");
    let mut silhouette_diff = 0;
    let mut max_diff = 0f32;
    let mut sum_diff = 0f64;
    for (a, b) in got.rgba.chunks(4).zip(want.rgba.chunks(4)) {
        if (a[3] > 0.5) != (b[3] > 0.5) {
            silhouette_diff += 1;
        }
        for k in 0..4 {
            let d = (a[k] - b[k]).abs();
            max_diff = max_diff.max(d);
            sum_diff += f64::from(d);
        }
    }
    let mean = sum_diff / (4 * n) as f64;
    assert!(
        silhouette_diff <= n / 1000,
        "{silhouette_diff} pixels differ in coverage"
    );
    assert!(
        mean < 0.5 / 255.0 && max_diff <= 4.0 / 255.0,
        "mean {mean}, max {max_diff}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
