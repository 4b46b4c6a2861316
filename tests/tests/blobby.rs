//! `Blobby` on the GPU: a lone ellipsoid blob is a sphere of half its
//! radius (diced points on it to the polygonisation's chord error, smooth
//! normals from the field); `add` blends two blobs across a gap that `max`
//! leaves open; `min` is their intersection (exact for spheres centred in
//! one plane); `Cs` per leaf colours each blob; both executors alike.

use reyes::scene_builder::{build, BuildOptions, RibSource};
use reyes_pipeline::cpu::metrics::{alpha_mask, iou};
use reyes_pipeline::{RenderSettings, Scene};
use reyes_tests::render;
use reyes_tests::render_both_executors as both;

const W: u32 = 96;
const H: u32 = 72;

fn scene(world: &str) -> Scene {
    let src = format!(
        "Format {W} {H} 1\nPixelSamples 4 4\nPixelFilter \"box\" 1 1\nProjection \"orthographic\"\n\
         ScreenWindow -2 2 -1.5 1.5\nClipping 0.1 100\nWorldBegin\nSurface \"constant\"\n{world}\nWorldEnd\n"
    );
    let built = build(
        &[RibSource::new("blobby.rib", &src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))));
    assert!(built.job.warnings.is_empty(), "{:?}", built.job.warnings);
    built.job.scene
}

/// A blob scaled by `s` at (x, y, 5), as its 16 floats.
fn blob(s: f64, x: f64, y: f64) -> String {
    format!("{s} 0 0 0  0 {s} 0 0  0 0 {s} 0  {x} {y} 5 1  ")
}

fn mask(inside: impl Fn(f64, f64) -> bool) -> Vec<bool> {
    (0..H)
        .flat_map(|py| (0..W).map(move |px| (px, py)))
        .map(|(px, py)| {
            let x = -2.0 + (f64::from(px) + 0.5) * 4.0 / f64::from(W);
            let y = 1.5 - (f64::from(py) + 0.5) * 3.0 / f64::from(H);
            inside(x, y)
        })
        .collect()
}

#[test]
fn a_lone_blob_is_a_sphere_of_half_its_radius() {
    let s = scene(&format!("Blobby 1 [1001 0] [{}] []", blob(2.4, 0.0, 0.0)));
    let settings = RenderSettings {
        capture_grid_points: 1 << 18,
        ..Default::default()
    };
    let frame = render("blob", &s, &settings);
    let (mut worst_r, mut worst_n) = (0.0f64, 0.0f64);
    for g in &frame.grid_points {
        let p = glam::DVec3::from(g.position.map(f64::from)) - glam::DVec3::new(0.0, 0.0, 5.0);
        worst_r = worst_r.max((p.length() - 1.2).abs());
        let n = glam::DVec3::from(g.normal.map(f64::from));
        worst_n = worst_n.max(n.angle_between(p));
    }
    println!(
        "blob: {} patches, {} points, worst radius error {worst_r:.4}, worst normal {:.3} degrees",
        s.patches.len(),
        frame.grid_points.len(),
        worst_n.to_degrees()
    );
    assert!(worst_r < 0.01, "radius error {worst_r}");
    assert!(worst_n.to_degrees() < 3.0, "normal error {worst_n}");
    let image = both("blob", &s);
    let overlap = iou(&alpha_mask(&image, 0.5), &mask(|x, y| x.hypot(y) < 1.2));
    println!("blob: IoU {overlap:.4}");
    assert!(overlap > 0.98, "IoU {overlap}");
}

#[test]
fn add_blends_max_does_not_min_intersects() {
    // two blobs of field radius 1.2 (surfaces 0.6) with centres 1.5 apart:
    // alone each leaves the midpoint out (its field there is (1 - 0.39)^3
    // = 0.23 < 0.42), added they cover it (0.46)
    let blobs = format!("{}{}", blob(1.2, -0.75, 0.0), blob(1.2, 0.75, 0.0));
    let covered_mid = |op: i32| {
        let s = scene(&format!(
            "Blobby 2 [1001 0 1001 16 {op} 2 0 1] [{blobs}] []"
        ));
        let image = both("two blobs", &s);
        (image.pixel(W / 2, H / 2)[3], image)
    };
    let (add, _) = covered_mid(0);
    let (max, _) = covered_mid(2);
    assert!(add > 0.99, "add leaves the midpoint open ({add})");
    assert!(max < 0.01, "max covers the midpoint ({max})");
    // min: two spheres of radius 0.9 with centres 1 apart, the lens
    let lens = format!("{}{}", blob(1.8, -0.5, 0.0), blob(1.8, 0.5, 0.0));
    let s = scene(&format!("Blobby 2 [1001 0 1001 16 3 2 0 1] [{lens}] []"));
    let image = both("blob intersection", &s);
    let want = mask(|x, y| (x + 0.5).hypot(y) < 0.9 && (x - 0.5).hypot(y) < 0.9);
    let overlap = iou(&alpha_mask(&image, 0.5), &want);
    println!("min: IoU {overlap:.4}");
    assert!(overlap > 0.97, "IoU {overlap}");
}

#[test]
fn cs_per_leaf_colours_each_blob() {
    let blobs = format!("{}{}", blob(1.6, -1.0, 0.0), blob(1.6, 1.0, 0.0));
    let s = scene(&format!(
        "Blobby 2 [1001 0 1001 16 0 2 0 1] [{blobs}] [] \"varying color Cs\" [1 0 0  0 1 0]"
    ));
    let image = both("coloured blobs", &s);
    let left = image.pixel(W / 4, H / 2);
    let right = image.pixel(3 * W / 4, H / 2);
    println!("left {left:?}, right {right:?}");
    assert!(left[0] > 0.95 && left[1] < 0.05, "{left:?}");
    assert!(right[1] > 0.95 && right[0] < 0.05, "{right:?}");
}
