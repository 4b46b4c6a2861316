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

/// `scenes/primitives.rib`: every primitive family in one scene.
#[test]
fn primitives_scene_matches_its_reference() {
    check_scene(
        "primitives_160x120",
        &reyes_tests::workspace_root().join("scenes/primitives.rib"),
    );
}

#[test]
fn dragonhead_matches_its_reference() {
    let shared = reyes_tests::shared_or_skip!("dragonhead reference image");
    check_scene(
        "dragonhead_160x120",
        &shared.join("scenes/bezier/dragonhead.rib"),
    );
}

/// uteapot.rib's `Surface "wood2" "txtscale" [0.1]` is compiled from our
/// standard library: the teapot is wood — brown (red over green over blue)
/// with rings (the brightness varies across the body) — and differs from
/// the built-in shading of the same scene.
#[test]
fn uteapot_renders_wood2() {
    let shared = reyes_tests::shared_or_skip!("uteapot with wood2");
    let rib = shared.join("scenes/bezier/uteapot.rib");
    let scene = load_scene(&rib, &overrides(Some([160, 120]), None));
    let frame = render("uteapot wood2", &scene, &RenderSettings::default());
    let covered: Vec<&[f32]> = frame
        .image
        .rgba
        .chunks(4)
        .filter(|p| p[3] > 0.999)
        .collect();
    assert!(
        covered.len() > 3000,
        "teapot covers {} pixels",
        covered.len()
    );
    let n = covered.len() as f64;
    let mean = |c: usize| covered.iter().map(|p| p[c] as f64).sum::<f64>() / n;
    let (r, g, b) = (mean(0), mean(1), mean(2));
    let luma: Vec<f64> = covered
        .iter()
        .map(|p| 0.3 * p[0] as f64 + 0.59 * p[1] as f64 + 0.11 * p[2] as f64)
        .collect();
    let lm = luma.iter().sum::<f64>() / n;
    let spread = (luma.iter().map(|l| (l - lm).powi(2)).sum::<f64>() / n).sqrt();
    println!("wood2 teapot: mean rgb {r:.3} {g:.3} {b:.3}, brightness spread {spread:.3}");
    assert!(r > 1.3 * g && g > b, "not wood-coloured: {r} {g} {b}");
    assert!(spread > 0.03, "no grain: brightness spread {spread}");
    match check_ref("uteapot_wood2_160x120", &frame.image, REF_TOLERANCE) {
        Ok(c) => println!("uteapot_wood2_160x120: {c}"),
        Err(e) => panic!("{e}\n{}", frame.stats),
    }
}
