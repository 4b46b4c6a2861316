//! Rendering for the end-to-end tests: one [`Renderer`] per test binary
//! (each file in `tests/tests/` is one), shared by its tests behind a
//! mutex, and RIB scenes built the way `reyes render` builds them.

use reyes::scene_builder::{self, BuildOptions, Overrides, RibSource};
use reyes_pipeline::{Exec, Frame, Image, RenderSettings, Renderer, Scene};
use std::path::Path;
use std::sync::{Mutex, MutexGuard, OnceLock};

/// The test binary's renderer, created on first use. Tests run in parallel
/// threads; the lock serializes their frames (the GPU runs one anyway).
///
/// # Panics
/// If there is no GPU adapter, with the renderer's message: these tests
/// are never skipped for want of one (CI installs lavapipe).
pub fn renderer() -> MutexGuard<'static, Renderer> {
    static RENDERER: OnceLock<Mutex<Renderer>> = OnceLock::new();
    RENDERER
        .get_or_init(|| match Renderer::new() {
            Ok(r) => Mutex::new(r),
            Err(e) => panic!("no GPU adapter (CI installs lavapipe; see README): {e}"),
        })
        .lock()
        // A test that panicked mid-frame poisons the lock; the renderer
        // re-creates its frame buffers per frame as needed, so go on.
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Reads and builds the RIB file at `path` with `overrides`.
///
/// # Panics
/// If the file cannot be read or built, with the diagnostics.
pub fn load_scene(path: &Path, overrides: &Overrides) -> Scene {
    let src = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let name = path.display().to_string();
    match scene_builder::build(
        &[RibSource::new(&name, &src)],
        &BuildOptions::with_overrides(overrides),
    )
    .map(|b| b.job)
    {
        Ok(job) => job.scene,
        Err(e) => panic!("{name} does not build:\n{}", e.render(Some(&src))),
    }
}

/// `scene` as a [`Scene`] rendered with `settings`.
///
/// # Panics
/// If the render fails, with `what` and the error.
pub fn render(what: &str, scene: &Scene, settings: &RenderSettings) -> Frame {
    renderer()
        .render(scene, settings)
        .unwrap_or_else(|e| panic!("{what}: render failed: {e}"))
}

/// `scene` rendered by the megakernel and by multipass with the default
/// settings otherwise; the two images must be identical.
///
/// # Panics
/// If rendering fails or the executors' images differ.
pub fn render_both_executors(what: &str, scene: &Scene) -> Image {
    let images: Vec<Image> = [Exec::Megakernel, Exec::Multipass]
        .into_iter()
        .map(|exec| {
            let settings = RenderSettings {
                exec,
                ..Default::default()
            };
            render(what, scene, &settings).image
        })
        .collect();
    assert_eq!(images[0], images[1], "{what}: the executors differ");
    images.into_iter().next().expect("two images")
}

/// `scene` rendered by the megakernel, by multipass and by multipass with
/// the 32-bit depth fallback; the three frames' images must be identical.
/// Returns the frames (in that order).
///
/// # Panics
/// If rendering fails or the images differ.
pub fn render_all_paths(what: &str, scene: &Scene) -> Vec<Frame> {
    render_all_paths_with(what, scene, &RenderSettings::default())
}

/// [`render_all_paths`] with `settings` for what the paths do not set
/// (the executor and the fallback).
pub fn render_all_paths_with(what: &str, scene: &Scene, settings: &RenderSettings) -> Vec<Frame> {
    let frames: Vec<Frame> = [
        (Exec::Megakernel, false),
        (Exec::Multipass, false),
        (Exec::Multipass, true),
    ]
    .into_iter()
    .map(|(exec, fallback)| {
        let settings = RenderSettings {
            exec,
            force_depth_fallback: fallback,
            ..settings.clone()
        };
        render(what, scene, &settings)
    })
    .collect();
    assert!(
        frames[0].image == frames[1].image,
        "{what}: the executors differ"
    );
    assert!(
        frames[1].image == frames[2].image,
        "{what}: the 32-bit fallback differs"
    );
    frames
}

/// Overrides for a `width` x `height` render with `samples` x `samples`
/// pixel samples (`None` keeps the RIB's).
pub fn overrides(resolution: Option<[u32; 2]>, samples: Option<u32>) -> Overrides {
    Overrides {
        world: None,
        resolution,
        pixel_samples: samples.map(|n| [n, n]),
        ..Overrides::default()
    }
}

/// The project's default scene, `scenes/default.rib`.
pub fn default_scene_path() -> std::path::PathBuf {
    crate::workspace_root().join("scenes/default.rib")
}
