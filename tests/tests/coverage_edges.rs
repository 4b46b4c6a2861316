//! Samples that fall exactly on micropolygon edges are covered, on every
//! device: a flat, axis-aligned patch sampled at pixel centres (no jitter)
//! puts many samples on the diagonals of its micropolygons and on the
//! edges neighbours share. Both executors, with and without hole closing.
//!
//! On an H200 this scene had 16 holes at 32x32 with float edge functions,
//! and 3 to 9 (by hole factor) once they were antisymmetric: fused
//! multiply-adds rounded a shared edge apart in its two triangles.
//! `sample.wgsl` now snaps raster positions to a 1/256-pixel grid where edge
//! functions are exact integers, so a shared edge is one number in both.
//! lavapipe never showed the holes; the GPU runs are in the closing notes.

use reyes::scene_builder::{build, BuildOptions, RibSource};
use reyes_pipeline::{Exec, RenderSettings};
use reyes_tests::render;

#[test]
fn samples_on_shared_edges_are_covered() {
    let src = "Format 32 32 1\nPixelSamples 1 1\nPixelFilter \"box\" 1 1\nHider \"hidden\" \"jitter\" [0]\n\
               Projection \"orthographic\"\nScreenWindow 0 1 0 1\nTranslate 0 0 5\nWorldBegin\n\
               Surface \"constant\"\nPatch \"bilinear\" \"P\" [-1 -1 0  0.5 -1 0  -1 2 0  0.5 2 0]\nWorldEnd\n";
    let job = build(
        &[RibSource::new("edges.rib", src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(src))))
    .job;
    let mut failures = Vec::new();
    for exec in [Exec::Megakernel, Exec::Multipass] {
        for hole_factor in [0.1, 0.0, 0.3] {
            let settings = RenderSettings {
                exec,
                hole_factor,
                ..Default::default()
            };
            let image = render("edges", &job.scene, &settings).image;
            let holes: Vec<(u32, u32)> = (0..32)
                .flat_map(|y| (0..16).map(move |x| (x, y)))
                .filter(|&(x, y)| image.pixel(x, y)[3] < 1.0)
                .collect();
            if !holes.is_empty() {
                failures.push(format!(
                    "{exec:?}, hole factor {hole_factor}: holes at {holes:?}"
                ));
            }
            // the patch ends at x = 0.5: the right half stays empty
            assert!((0..32).all(|y| (16..32).all(|x| image.pixel(x, y)[3] == 0.0)));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
