//! The f64 Catmull-Clark reference against the peer renders: every
//! `../shared/scenes/subdiv/*.rib` is built, its limit surface tessellated
//! densely (uniform refinement, vertices moved to their limit positions)
//! and rasterized at pixel centres; where Aqsis rendered the scene
//! (`../shared/refs/aqsis/subdiv_*.png`) the coverage is compared with the
//! alpha > 0.5 mask as intersection over union.
//!
//! Known difference (the refs README): for `interpolateboundary 2` (edges
//! sharp, corners smooth) Aqsis makes the corners sharp as for 1. Those
//! scenes are held against the mask of the same mesh with
//! `interpolateboundary 1`, and the IoU of the RenderMan-correct mode is
//! printed beside it.

use reyes::output::read_image;
use reyes_pipeline::cpu::metrics::{alpha_mask, iou, mask_image};
use reyes_pipeline::cpu::subdiv::{refine_levels, Mesh, Surface};
use reyes_pipeline::InterpolateBoundary;
use reyes_tests::{compare_images, load_scene, overrides, subdiv_coverage, Tolerance};

/// What the refs README promises for an independent silhouette.
const MIN_IOU: f64 = 0.98;

#[test]
fn subdiv_silhouettes_match_aqsis() {
    let shared = reyes_tests::shared_or_skip!("subdivision silhouettes vs Aqsis");
    let mut failures = Vec::new();
    let mut compared = 0;
    for rib in reyes_tests::shared_subdiv_scenes(&shared) {
        let name = rib.file_stem().expect("stem").to_string_lossy().to_string();
        let scene = load_scene(&rib, &overrides(None, None));
        assert_eq!(scene.subdivision_meshes.len(), 1, "{name}");
        let edges_only =
            scene.subdivision_meshes[0].tags.interpolate_boundary == InterpolateBoundary::EdgesOnly;
        let cpu = subdiv_coverage(&scene, false);
        let [w, h] = scene.camera.resolution;
        assert!(
            cpu.count() > (w * h) as usize / 100,
            "{name}: the reference covers only {} pixels",
            cpu.count()
        );
        let reference = shared.join(format!("refs/aqsis/subdiv_{name}.png"));
        if !reference.exists() {
            println!(
                "{name}: no Aqsis render; CPU covers {} pixels ({} triangles)",
                cpu.count(),
                cpu.triangles
            );
            continue;
        }
        let aqsis = read_image(&reference).expect("read the Aqsis render");
        assert_eq!([aqsis.width, aqsis.height], [w, h], "{name}");
        let mask = alpha_mask(&aqsis, 0.5);
        let exact = iou(&cpu.mask, &mask);
        let (checked, overlap) = if edges_only {
            let sharp = subdiv_coverage(&scene, true);
            let overlap = iou(&sharp.mask, &mask);
            (sharp.mask, overlap)
        } else {
            (cpu.mask.clone(), exact)
        };
        compared += 1;
        if edges_only {
            println!(
                "{name}: IoU {exact:.5} (interpolateboundary 2 as written), {overlap:.5} with sharp \
                 corners as Aqsis renders them; CPU covers {}",
                cpu.count()
            );
        } else {
            println!("{name}: IoU {overlap:.5}; CPU covers {}", cpu.count());
        }
        if overlap < MIN_IOU {
            let e = compare_images(
                &format!("subdiv_{name}"),
                &mask_image(&checked, w, h),
                &mask_image(&mask, w, h),
                Tolerance::EXACT,
            )
            .expect_err("the masks differ");
            failures.push(format!("{name}: IoU {overlap:.5} < {MIN_IOU}\n{e}"));
        }
    }
    assert!(compared >= 7, "only {compared} scenes had an Aqsis render");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn val2_interior_refines_and_evaluates_without_nan() {
    let shared = reyes_tests::shared_or_skip!("val2_interior refinement");
    let scene = load_scene(
        &shared.join("scenes/subdiv/val2_interior.rib"),
        &overrides(None, None),
    );
    let mesh = Mesh::from_scene(&scene.subdivision_meshes[0]).expect("valid");
    let fine = refine_levels(&mesh, 3);
    assert!(fine.points.iter().all(|p| p.is_finite()));
    let st = fine.primvar("st").expect("st is facevarying");
    assert!(st.values.iter().all(|x| x.is_finite()));
    let surface = Surface::new(&mesh);
    for face in 0..surface.level1.topology.face_count() as u32 {
        for (u, v) in [(0.0, 0.0), (0.5, 0.5), (1.0, 1.0), (0.25, 0.0)] {
            let p = surface.eval(face, u, v);
            assert!(
                p.position.is_finite() && p.du.is_finite() && p.dv.is_finite(),
                "face {face} ({u}, {v}): {p:?}"
            );
        }
    }
}
