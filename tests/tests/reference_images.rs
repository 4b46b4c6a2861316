//! Renders checked against the small reference images in `tests/refs/`
//! (regenerate with `UPDATE_REFS=1 cargo test -p reyes-tests --test
//! reference_images`, then look at the new PNGs before committing them).

use reyes_pipeline::{Exec, RenderSettings};
use reyes_tests::{check_ref, default_scene_path, load_scene, overrides, render, Tolerance};
use std::path::Path;

/// A pixel differs when a channel is more than 2/255 (two 8-bit steps)
/// off, and at most 0.5% of the pixels may differ. Lavapipe renders the
/// same scene to the same bits run after run (the depth test is an atomic
/// min, so scheduling order does not matter), so on CI's driver a
/// reference matches exactly; the tolerance absorbs another driver's or
/// Mesa version's float differences (fma contraction, transcendental
/// precision in shading), which move a colour by an 8-bit step or flip a
/// few silhouette pixels, while any real change (a missing patch, a
/// shading or filter bug) differs over far more than 0.5% of 19200 pixels.
const REF_TOLERANCE: Tolerance = Tolerance {
    channel: 2.0 / 255.0,
    max_fraction: 0.005,
};

/// Renders `rib` at 160x120 with the megakernel and its own pixel samples,
/// and checks it against `tests/refs/<name>.png`.
fn check_scene(name: &str, rib: &Path) {
    let scene = load_scene(rib, &overrides(Some([160, 120]), None));
    let settings = RenderSettings {
        exec: Exec::Megakernel,
        ..Default::default()
    };
    let frame = render(name, &scene, &settings);
    match check_ref(name, &frame.image, REF_TOLERANCE) {
        Ok(c) => println!("{name}: {c}"),
        Err(e) => panic!("{e}\n{}", frame.stats),
    }
}

#[test]
fn default_scene_matches_its_reference() {
    check_scene("default_160x120", &default_scene_path());
}

#[test]
fn dragonhead_matches_its_reference() {
    let shared = reyes_tests::shared_or_skip!("dragonhead reference image");
    check_scene(
        "dragonhead_160x120",
        &shared.join("scenes/bezier/dragonhead.rib"),
    );
}
