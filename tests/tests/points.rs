//! `Points` on the GPU: discs `width` across at their points, facing the
//! camera, against exact discs (IoU), each with its own `Cs`; a disc
//! oriented by `N` tilted by 60 degrees covers half the area; both
//! executors alike.

use reyes::scene_builder::{build, BuildOptions, RibSource};
use reyes_pipeline::cpu::metrics::{alpha_mask, iou};
use reyes_pipeline::Scene;
use reyes_tests::render_both_executors as both;

const W: u32 = 96;
const H: u32 = 72;

fn scene(world: &str) -> Scene {
    let src = format!(
        "Format {W} {H} 1\nPixelSamples 4 4\nPixelFilter \"box\" 1 1\nProjection \"orthographic\"\n\
         ScreenWindow -2 2 -1.5 1.5\nClipping 0.1 100\nWorldBegin\nSurface \"constant\"\n{world}\nWorldEnd\n"
    );
    let built = build(
        &[RibSource::new("points.rib", &src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))));
    assert!(built.job.warnings.is_empty(), "{:?}", built.job.warnings);
    built.job.scene
}

/// (x, y) of pixel (px, py)'s centre.
fn centre(px: u32, py: u32) -> (f64, f64) {
    (
        -2.0 + (f64::from(px) + 0.5) * 4.0 / f64::from(W),
        1.5 - (f64::from(py) + 0.5) * 3.0 / f64::from(H),
    )
}

#[test]
fn points_are_discs_of_their_width_and_colour() {
    // a row of discs of growing width, each its own colour
    let discs: Vec<(f64, f64, f64, [f64; 3])> = (0..6)
        .map(|k| {
            let k = f64::from(k);
            (
                -1.6 + k * 0.62,
                0.4 - 0.15 * k,
                0.1 + 0.1 * k,
                [k / 5.0, 1.0 - k / 5.0, 0.5],
            )
        })
        .collect();
    let p: String = discs
        .iter()
        .map(|d| format!("{} {} 5  ", d.0, d.1))
        .collect();
    let w: String = discs.iter().map(|d| format!("{} ", d.2 * 2.0)).collect();
    let cs: String = discs
        .iter()
        .map(|d| format!("{} {} {}  ", d.3[0], d.3[1], d.3[2]))
        .collect();
    let s = scene(&format!(
        "Points \"P\" [{p}] \"varying float width\" [{w}] \"varying color Cs\" [{cs}]\n\
         Points \"P\" [-1 -1 5  1 -1 5] \"constantwidth\" 0.5"
    ));
    assert_eq!(s.quadrics.len(), 8);
    let image = both("points", &s);
    let inside = |x: f64, y: f64| {
        discs.iter().any(|d| (x - d.0).hypot(y - d.1) < d.2)
            || (x + 1.0).hypot(y + 1.0) < 0.25
            || (x - 1.0).hypot(y + 1.0) < 0.25
    };
    let reference: Vec<bool> = (0..H)
        .flat_map(|py| (0..W).map(move |px| centre(px, py)))
        .map(|(x, y)| inside(x, y))
        .collect();
    let overlap = iou(&alpha_mask(&image, 0.5), &reference);
    println!("points: IoU {overlap:.4}");
    assert!(overlap > 0.97, "IoU {overlap}");
    for d in &discs {
        let px = ((d.0 + 2.0) / 4.0 * f64::from(W)) as u32;
        let py = ((1.5 - d.1) / 3.0 * f64::from(H)) as u32;
        let got = image.pixel(px, py);
        for c in 0..3 {
            assert!(
                (f64::from(got[c]) - d.3[c]).abs() < 1e-3,
                "disc at {:?}: colour {got:?}, expected {:?}",
                (d.0, d.1),
                d.3
            );
        }
    }
}

#[test]
fn a_normal_orients_the_disc() {
    let count = |world: &str| {
        let image = both("oriented point", &scene(world));
        alpha_mask(&image, 0.5).iter().filter(|&&c| c).count() as f64
    };
    let facing = count("Points \"P\" [0 0 5] \"constantwidth\" 2");
    let (s, c) = (60f64.to_radians().sin(), 60f64.to_radians().cos());
    let tilted = count(&format!(
        "Points \"P\" [0 0 5] \"constantwidth\" 2 \"N\" [{s} 0 {}]",
        -c
    ));
    println!("facing {facing} pixels, tilted {tilted}");
    assert!(facing > 700.0, "{facing}");
    assert!(
        (tilted / facing - 0.5).abs() < 0.03,
        "ratio {}",
        tilted / facing
    );
}
