//! `reyes view`'s reload logic, headless: the reload state machine and the
//! scene rebuild against an offscreen renderer (no window), driven by the
//! real file watcher. Edit the RIB in a temporary folder and the next frame
//! changes; break it and the frame stays the last good one with a located
//! error; fix it and it recovers.

mod common;

use common::{assert_close, centre, frame, temp_dir};
use reyes::scene_builder::{self, BuildOptions, Overrides, RibSource};
use reyes::view::reload::{Reload, SceneState, Watcher};
use reyes::view::session::Session;
use reyes_pipeline::{Image, Light, Renderer};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

/// A constant-coloured square filling the middle of a 32x24 frame; the
/// colour line is line 8.
fn rib(color: &str) -> String {
    format!(
        "Format 32 24 1\n\
         PixelSamples 2 2\n\
         Projection \"perspective\" \"fov\" 40\n\
         Translate 0 0 5\n\
         WorldBegin\n\
         \x20 Surface \"constant\"\n\
         \x20 AttributeBegin\n\
         \x20 Color {color}\n\
         \x20 Patch \"bilinear\" \"P\" [-1 -1 0  1 -1 0  -1 1 0  1 1 0]\n\
         \x20 AttributeEnd\n\
         WorldEnd\n"
    )
}

/// Writes `text` and waits for the watcher to report the file.
fn edit(path: &Path, text: &str, events: &mpsc::Receiver<Vec<PathBuf>>) -> Vec<PathBuf> {
    while events.try_recv().is_ok() {}
    std::fs::write(path, text).expect("write rib");
    let paths = events
        .recv_timeout(Duration::from_secs(10))
        .expect("the watcher reports the edit within 10 s");
    assert!(
        paths.iter().any(|p| p.file_name() == path.file_name()),
        "{paths:?}"
    );
    paths
}

#[test]
fn edit_break_and_fix_the_rib() {
    let dir = temp_dir("view-reload");
    let path = dir.join("scene.rib");
    std::fs::write(&path, rib("[1 0 0]")).unwrap();

    let (tx, events) = mpsc::channel();
    let mut watcher = Watcher::new(Duration::from_millis(20), move |e| {
        let _ = tx.send(e.paths);
    })
    .expect("watcher");

    let state = SceneState::open(
        &path,
        Overrides {
            resolution: Some([32, 24]),
            ..Overrides::default()
        },
    );
    assert!(state.error().is_none(), "{:?}", state.error());
    watcher.set_paths(&state.watched()).expect("watch");
    let mut session = Session::new(Renderer::new().expect("a Vulkan adapter"), state);

    // The first frame: red.
    let red = frame(&mut session);
    assert_eq!((red.width, red.height), (32, 24));
    assert_close(centre(&red), [1.0, 0.0, 0.0, 1.0]);

    // Edit the colour: the next frame is green.
    let changed = edit(&path, &rib("[0 1 0]"), &events);
    assert_eq!(session.state.on_files_changed(&changed), Reload::Rebuilt);
    let green = frame(&mut session);
    assert_close(centre(&green), [0.0, 1.0, 0.0, 1.0]);

    // Break it: the error is located, the frame stays the last good one.
    let changed = edit(&path, &rib("[0 0 1"), &events);
    let Reload::Failed(error) = session.state.on_files_changed(&changed) else {
        panic!("a broken file must fail");
    };
    let name = path.display().to_string();
    assert!(
        error.first_line().starts_with(&format!("{name}:"))
            && error.first_line().contains(": error:"),
        "{}",
        error.text
    );
    let location = &error.first_line()[name.len() + 1..];
    let mut parts = location.split(':');
    let line: u32 = parts.next().unwrap().parse().expect("a line number");
    let col: u32 = parts.next().unwrap().parse().expect("a column number");
    assert!(line >= 8 && col >= 1, "{}", error.text);
    assert!(session.error().is_some());
    let kept = frame(&mut session);
    assert_eq!(kept.rgba, green.rgba, "the last good frame stays");

    // Fix it: it recovers without a restart.
    let changed = edit(&path, &rib("[0 0 1]"), &events);
    assert_eq!(session.state.on_files_changed(&changed), Reload::Rebuilt);
    assert!(session.error().is_none());
    let blue = frame(&mut session);
    assert_close(centre(&blue), [0.0, 0.0, 1.0, 1.0]);

    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_moved_camera_survives_a_reload_and_reset_follows_the_new_rib() {
    let dir = temp_dir("view-camera");
    let path = dir.join("scene.rib");
    std::fs::write(&path, rib("[1 0 0]")).unwrap();
    let overrides = Overrides {
        resolution: Some([32, 24]),
        ..Overrides::default()
    };
    let mut state = SceneState::open(&path, overrides.clone());
    // Unmoved: a reload takes the new RIB camera.
    std::fs::write(
        &path,
        rib("[1 0 0]").replace("Translate 0 0 5", "Translate 0 0 6"),
    )
    .unwrap();
    assert_eq!(state.reload(), Reload::Rebuilt);
    let six = state.camera.world_to_camera();
    assert_eq!(six.w_axis.z, 6.0);
    // Moved: the view stays through a reload; reset goes to the new RIB's.
    state.camera.orbit(0.4, 0.1);
    let moved = state.camera.world_to_camera();
    std::fs::write(
        &path,
        rib("[1 0 0]").replace("Translate 0 0 5", "Translate 0 0 7"),
    )
    .unwrap();
    assert_eq!(state.reload(), Reload::Rebuilt);
    assert_eq!(state.camera.world_to_camera(), moved);
    state.camera.reset();
    assert_eq!(state.camera.world_to_camera().w_axis.z, 7.0);
    // At the RIB camera the scene is exactly what `build` gives.
    let scene = state.scene().unwrap().unwrap();
    let built = scene_builder::build(
        &[RibSource::new(
            path.display().to_string(),
            std::fs::read_to_string(&path).unwrap(),
        )],
        &BuildOptions::with_overrides(&overrides),
    )
    .map(|b| b.job)
    .unwrap()
    .scene;
    assert_eq!(scene, built);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn world_space_placement_reproduces_the_rib_camera() {
    // The default scene seen from its own camera through the world-space
    // copy equals the builder's camera-space output (f32 rounding apart),
    // lights included.
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/default.rib");
    let src = std::fs::read_to_string(file).unwrap();
    let overrides = Overrides::default();
    let (job, world) = scene_builder::build(
        &[RibSource::new(file, &src)],
        &BuildOptions {
            keep_world: true,
            ..BuildOptions::with_overrides(&overrides)
        },
    )
    .map(|b| (b.job, b.world.expect("kept")))
    .unwrap();
    assert_eq!(
        job,
        scene_builder::build(
            &[RibSource::new(file, &src)],
            &BuildOptions::with_overrides(&overrides)
        )
        .map(|b| b.job)
        .unwrap()
    );
    assert_eq!(world.patches.len(), job.scene.patches.len());
    assert_eq!(world.lights.len(), job.scene.lights.len());
    let mut placed = job.scene.clone();
    world.place(world.world_to_camera, &mut placed).unwrap();
    for (a, b) in placed.patches.iter().zip(&job.scene.patches) {
        for (p, q) in a.points.iter().zip(&b.points) {
            for k in 0..3 {
                assert!(
                    (p[k] - q[k]).abs() <= 1e-5 * q[k].abs().max(1.0),
                    "{p:?} {q:?}"
                );
            }
        }
    }
    let positions = |l: &Light| match *l {
        Light::Ambient { .. } => vec![],
        Light::Distant { from, to, .. } => vec![from, to],
        Light::Point { from, .. } => vec![from],
    };
    for (a, b) in placed.lights.iter().zip(&job.scene.lights) {
        for (p, q) in positions(a).iter().zip(positions(b)) {
            for k in 0..3 {
                assert!(
                    (p[k] - q[k]).abs() <= 1e-5 * q[k].abs().max(1.0),
                    "{a:?} {b:?}"
                );
            }
        }
    }
}

#[test]
fn orbiting_renders_the_other_side_and_a_full_turn_comes_back() {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/default.rib");
    let mut state = SceneState::open(
        Path::new(file),
        Overrides {
            resolution: Some([64, 48]),
            ..Overrides::default()
        },
    );
    state.set_pixel_samples(Some([1, 1]));
    let mut session = Session::new(Renderer::new().expect("a Vulkan adapter"), state);
    let start = frame(&mut session);
    session.state.camera.orbit(std::f64::consts::PI, 0.0);
    session.state.touch();
    let behind = frame(&mut session);
    let coverage = |i: &Image| i.rgba.chunks(4).filter(|p| p[3] > 0.5).count();
    assert!(
        coverage(&behind) > 64 * 48 / 10,
        "the scene is still in view"
    );
    let diff = |a: &Image, b: &Image| {
        a.rgba
            .iter()
            .zip(&b.rgba)
            .map(|(x, y)| f64::from((x - y).abs()))
            .sum::<f64>()
            / a.rgba.len() as f64
    };
    assert!(diff(&start, &behind) > 0.01, "the view changed");
    session.state.camera.orbit(std::f64::consts::PI, 0.0);
    session.state.touch();
    let back = frame(&mut session);
    assert!(diff(&start, &back) < 1e-3, "{}", diff(&start, &back));
}

#[test]
fn a_subdivision_mesh_moves_with_the_camera() {
    // Placing the scene for a moved camera moves the mesh's points like
    // building it with that camera (the GPU refines it from them).
    let src = r#"
Format 64 48 1
Projection "perspective" "fov" 40
Translate 0 0 6
Rotate 30 1 1 0
WorldBegin
SubdivisionMesh "catmull-clark" [4 4 4 4 4 4]
  [0 3 2 1  4 5 6 7  0 1 5 4  1 2 6 5  2 3 7 6  3 0 4 7]
  [] [] [] []
  "P" [-1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 1]
WorldEnd
"#;
    let overrides = Overrides::default();
    let (job, world) = scene_builder::build(
        &[RibSource::new("cube.rib", src)],
        &BuildOptions {
            keep_world: true,
            ..BuildOptions::with_overrides(&overrides)
        },
    )
    .map(|b| (b.job, b.world.expect("kept")))
    .unwrap();
    let shift = glam::DMat4::from_translation(glam::DVec3::new(0.3, -0.2, 1.0));
    let mut placed = job.scene.clone();
    world
        .place(shift * world.world_to_camera, &mut placed)
        .unwrap();
    let (before, after) = (
        &job.scene.subdivision_meshes[0].positions,
        &placed.subdivision_meshes[0].positions,
    );
    assert_eq!(before.len(), after.len());
    for (p, q) in before.iter().zip(after) {
        let want = shift.transform_point3(glam::DVec3::from(p.map(f64::from)));
        for k in 0..3 {
            assert!(
                (q[k] as f64 - want[k]).abs() <= 1e-5,
                "{p:?} -> {q:?}, want {want:?}"
            );
        }
    }
}
