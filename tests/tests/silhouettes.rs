//! The GPU silhouette against the f64 CPU reference: the pixels whose
//! alpha exceeds 0.5 must be the pixels whose centre the CPU's dense
//! tessellation covers, up to the silhouette's edge pixels (the GPU
//! filters its samples with the scene's pixel filter, the CPU
//! point-samples pixel centres, and micropolygons are enlarged by the hole
//! factor), measured as intersection over union.

use reyes_pipeline::cpu::metrics::{alpha_mask, iou, mask_differences, mask_image};
use reyes_pipeline::cpu::raster::{render_coverage, RasterOptions};
use reyes_pipeline::RenderSettings;
use reyes_tests::{compare_images, default_scene_path, load_scene, overrides, render, Tolerance};
use std::path::Path;

/// Below this, more than edge pixels disagree (a missing patch, cracks, a
/// shifted projection). The edge pixels alone cost most where the
/// silhouette is long for its area: dragonhead at 320x240 (thin horns,
/// spikes and tongue) measures about 0.988, the default scene about 0.9996.
const MIN_IOU: f64 = 0.98;

/// Renders `rib` at `resolution` (its own pixel samples and filter) and
/// compares the alpha mask with the CPU reference coverage.
fn check_silhouette(name: &str, rib: &Path, resolution: [u32; 2]) {
    let scene = load_scene(rib, &overrides(Some(resolution), None));
    let frame = render(name, &scene, &RenderSettings::default());
    let gpu = alpha_mask(&frame.image, 0.5);
    let cpu = render_coverage(&scene, &RasterOptions::default());
    let covered = cpu.count();
    let overlap = iou(&gpu, &cpu.mask);
    let differing = mask_differences(&gpu, &cpu.mask);
    let gpu_only = gpu.iter().zip(&cpu.mask).filter(|(&g, &c)| g && !c).count();
    println!(
        "{name}: IoU {overlap:.5}: {differing} pixels disagree ({gpu_only} GPU only, {} CPU \
         only), CPU covers {covered}; {} micropolygons",
        differing - gpu_only,
        frame.stats.micropolygons
    );
    // An empty reference would make the IoU meaningless.
    assert!(
        covered > resolution[0] as usize * resolution[1] as usize / 50,
        "{name}: the CPU reference covers only {covered} pixels"
    );
    if overlap < MIN_IOU {
        // Leaves the two masks and their diff in target/test-diffs/.
        let [w, h] = resolution;
        let err = compare_images(
            name,
            &mask_image(&gpu, w, h),
            &mask_image(&cpu.mask, w, h),
            Tolerance::EXACT,
        )
        .expect_err("the masks differ");
        panic!("{name}: IoU {overlap:.5} < {MIN_IOU} (GPU alpha > 0.5 as actual, CPU coverage as expected)\n{err}");
    }
}

#[test]
fn default_scene_silhouette() {
    check_silhouette("silhouette_default", &default_scene_path(), [320, 240]);
}

#[test]
fn uteapot_silhouette() {
    let shared = reyes_tests::shared_or_skip!("uteapot silhouette");
    check_silhouette(
        "silhouette_uteapot",
        &shared.join("scenes/bezier/uteapot.rib"),
        [320, 200],
    );
}

#[test]
fn dragonhead_silhouette() {
    let shared = reyes_tests::shared_or_skip!("dragonhead silhouette");
    check_silhouette(
        "silhouette_dragonhead",
        &shared.join("scenes/bezier/dragonhead.rib"),
        [320, 240],
    );
}
