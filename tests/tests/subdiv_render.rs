//! Every `../shared/scenes/subdiv/*.rib` renders on the GPU (its meshes
//! converted to Bezier patches by CPU feature-adaptive refinement, see
//! `pipeline/src/subdiv_bezier.rs`) and its silhouette matches the f64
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
    let mut files: Vec<_> = std::fs::read_dir(shared.join("scenes/subdiv"))
        .expect("scenes/subdiv")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "rib"))
        .collect();
    files.sort();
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
            "{name}: IoU {overlap:.5}, {cracks} crack pixels, patches {} exact + {} approximated, {} micropolygons",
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
fn patch_kind_view_shows_exact_and_approximated_subdivision_patches() {
    let shared = reyes_tests::shared_or_skip!("patch-kind view of the pawn");
    let scene = load_scene(
        &shared.join("scenes/subdiv/pawn.rib"),
        &overrides(None, None),
    );
    let settings = RenderSettings {
        aov: reyes_pipeline::Aov::PatchKind,
        ..Default::default()
    };
    let frame = render("pawn patch kinds", &scene, &settings);
    let (mut green, mut red, mut blue) = (0, 0, 0);
    for p in frame.image.rgba.chunks(4).filter(|p| p[3] > 0.99) {
        // thin approximated strips blend with their neighbours under the
        // filter: classify by the dominant channel
        green += (p[1] > p[0] && p[1] > p[2]) as u32;
        red += (p[0] > p[1] && p[0] > p[2]) as u32;
        blue += (p[2] > p[0] && p[2] > p[1]) as u32;
    }
    println!("pawn patch kinds: {green} exact, {red} approximated, {blue} Bezier pixels");
    assert!(green > 10 * red && red > 0, "{green} green, {red} red");
    assert_eq!(blue, 0);
}
