//! Every `../shared/scenes/subdiv/*.rib` renders on the GPU (the patch
//! kinds of `pipeline/src/subdiv_gpu/`) and its silhouette matches the f64
//! limit-surface reference: IoU >= 0.98. Also counts crack pixels: pixels
//! well inside the reference silhouette (all 8 neighbours covered too) that
//! the GPU image leaves uncovered.

use reyes_pipeline::cpu::metrics::{alpha_mask, iou};
use reyes_pipeline::RenderSettings;
use reyes_tests::{load_scene, overrides, render, subdiv_coverage};

const MIN_IOU: f64 = 0.98;

#[test]
fn every_subdiv_scene_renders_and_matches_the_reference() {
    let shared = reyes_tests::shared_or_skip!("subdivision scenes on the GPU");
    let files = reyes_tests::shared_subdiv_scenes(&shared);
    let mut failures = Vec::new();
    for rib in &files {
        let name = rib.file_stem().expect("stem").to_string_lossy().to_string();
        let scene = load_scene(rib, &overrides(None, None));
        let frame = render(&name, &scene, &RenderSettings::default());
        let [w, h] = scene.camera.resolution;
        let gpu = alpha_mask(&frame.image, 0.5);
        let cpu = subdiv_coverage(&scene, false);
        let overlap = iou(&gpu, &cpu.mask);
        let mut cracks = 0;
        for y in 1..h as usize - 1 {
            for x in 1..w as usize - 1 {
                let inside = (0..9).all(|k| cpu.mask[(y + k / 3 - 1) * w as usize + x + k % 3 - 1]);
                if inside && !gpu[y * w as usize + x] {
                    cracks += 1;
                }
            }
        }
        let s = &frame.stats;
        println!(
            "{name}: IoU {overlap:.5}, {cracks} crack pixels, {} regular faces as Bezier + {} table patches, {} micropolygons",
            s.subdivision_patches[0], s.subdivision_patches[1], s.micropolygons
        );
        assert!(
            frame.image.rgba.iter().all(|c| c.is_finite()),
            "{name}: NaN in the image"
        );
        if overlap < MIN_IOU || cracks > 0 {
            failures.push(format!(
                "{name}: IoU {overlap:.5} (need {MIN_IOU}), {cracks} crack pixels"
            ));
        }
    }
    assert!(files.len() >= 16, "only {} subdivision scenes", files.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn patch_kind_view_shows_the_gpu_patch_kinds() {
    let shared = reyes_tests::shared_or_skip!("patch-kind view of the pawn");
    let scene = load_scene(
        &shared.join("scenes/subdiv/pawn.rib"),
        &overrides(None, None),
    );
    // Bezier green; table patches at extraordinary vertices red or at
    // creases and boundaries orange (both counted as "red": the pawn has
    // both), regular table patches teal (Only Border)
    let count = |kinds| {
        let settings = RenderSettings {
            aov: reyes_pipeline::Aov::PatchKind,
            subdiv_kinds: kinds,
            ..Default::default()
        };
        let frame = render("pawn patch kinds", &scene, &settings);
        let (mut green, mut red, mut teal) = (0, 0, 0);
        for p in frame.image.rgba.chunks(4).filter(|p| p[3] > 0.99) {
            // thin strips blend with their neighbours under the filter:
            // classify by the dominant channel
            green += (p[1] > p[0] && p[1] > p[2] + 0.2) as u32;
            red += (p[0] > p[1] + 0.2 && p[0] > p[2]) as u32;
            teal += (p[2] > p[0] + 0.3 && p[1] > p[0] + 0.3) as u32;
        }
        (green, red, teal)
    };
    let (green, red, teal) = count(reyes_pipeline::SubdivKinds::All);
    println!("pawn, All: {green} Bezier, {red} extraordinary, {teal} regular table pixels");
    // the pawn's extraordinary faces are small: many are diced unsplit
    assert!(green > 2 * red && red > 0, "{green} green, {red} red");
    assert_eq!(teal, 0);
    let (green, red, teal) = count(reyes_pipeline::SubdivKinds::OnlyBorder);
    println!("pawn, Only Border: {green} Bezier, {red} extraordinary, {teal} regular table pixels");
    // (green here: filtered blends of teal and orange at grid edges)
    assert!(
        teal > 2 * red && red > 0 && green * 10 < teal,
        "{green} green, {red} red, {teal} teal"
    );
}
