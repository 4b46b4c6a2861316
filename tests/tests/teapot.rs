//! `Geometry "teapot"` on the GPU: the Newell teapot's 32 Bezier patches
//! (z up, turned to face the camera from the side) render their exact
//! silhouette — against the f64 CPU reference coverage of the built
//! patches (`reyes_pipeline::cpu::raster`) — with both executors alike,
//! and other `Geometry` names warn at the name and draw nothing.

use reyes::scene_builder::{build, BuildOptions, Built, RibSource};
use reyes_pipeline::cpu::metrics::{alpha_mask, iou};
use reyes_pipeline::cpu::raster::{render_coverage, RasterOptions};
use reyes_tests::render_both_executors as both;

const W: u32 = 96;
const H: u32 = 64;

fn built(world: &str) -> Built {
    let src = format!(
        "Format {W} {H} 1\nPixelSamples 4 4\nPixelFilter \"box\" 1 1\nProjection \"orthographic\"\n\
         ScreenWindow -3.6 3.6 -2.4 2.4\nClipping 0.1 100\nWorldBegin\nSurface \"constant\"\n{world}\nWorldEnd\n"
    );
    build(
        &[RibSource::new("teapot.rib", &src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))))
}

#[test]
fn the_teapot_has_its_exact_silhouette() {
    // z up turned to y up, the body's foot at y = -1.2, seen from the side
    let built = built("Translate 0 -1.2 10\nRotate -90 1 0 0\nGeometry \"teapot\"");
    assert!(built.job.warnings.is_empty(), "{:?}", built.job.warnings);
    let scene = &built.job.scene;
    assert_eq!(scene.patches.len(), 32);
    let image = both("teapot", scene);
    let want = render_coverage(scene, &RasterOptions::default()).mask;
    let got = alpha_mask(&image, 0.5);
    let overlap = iou(&got, &want);
    println!("teapot silhouette: IoU {overlap:.5}");
    assert!(overlap >= 0.98, "IoU {overlap}");
    // spout tip (x 3.525) and handle (x -3) both reach the image
    let covered_x = |lo: f64, hi: f64| {
        (0..H).any(|py| {
            (0..W).any(|px| {
                let x = -3.6 + (f64::from(px) + 0.5) * 7.2 / f64::from(W);
                x > lo && x < hi && got[(py * W + px) as usize]
            })
        })
    };
    assert!(covered_x(3.2, 3.5) && covered_x(-3.0, -2.7));
}

#[test]
fn unknown_geometry_warns_at_its_name_and_draws_nothing() {
    let built = built("Geometry \"bunny\"\nGeometry \"teapot\" \"float foo\" [1]");
    let warnings: Vec<String> = built.job.warnings.iter().map(|w| w.to_string()).collect();
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(
        warnings[0].contains("teapot.rib:9:10")
            && warnings[0].contains("`Geometry \"bunny\"` is not built in"),
        "{warnings:?}"
    );
    assert!(
        warnings[1].contains("takes no primitive variables"),
        "{warnings:?}"
    );
    assert_eq!(built.job.scene.patches.len(), 32);
}
