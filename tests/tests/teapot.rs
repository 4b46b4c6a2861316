//! `Geometry "teapot"` on the GPU: the Newell teapot's 32 Bezier patches
//! (z up, turned to face the camera from the side) render their exact
//! silhouette — the reference tessellates the built patches finely in f64
//! and covers pixel centres by exact triangle tests — with both executors
//! alike, and other `Geometry` names warn at the name and draw nothing.

use reyes::scene_builder::{build, BuildOptions, Built, RibSource};
use reyes_pipeline::cpu::metrics::{alpha_mask, iou};
use reyes_pipeline::Scene;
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

/// Pixel centres covered by the patches (camera space, seen along z),
/// each tessellated into `n` x `n` quads of two triangles.
fn reference(scene: &Scene, n: usize) -> Vec<bool> {
    let mut mask = vec![false; (W * H) as usize];
    let raster = |p: [f64; 3]| {
        [
            (p[0] + 3.6) / 7.2 * f64::from(W),
            (2.4 - p[1]) / 4.8 * f64::from(H),
        ]
    };
    let bern = |t: f64| {
        let s = 1.0 - t;
        [s * s * s, 3.0 * s * s * t, 3.0 * s * t * t, t * t * t]
    };
    for patch in &scene.patches {
        let eval = |u: f64, v: f64| {
            let (bu, bv) = (bern(u), bern(v));
            let mut p = [0.0; 2];
            for (k, c) in patch.points.iter().enumerate() {
                let w = bu[k % 4] * bv[k / 4];
                let r = raster(c.map(f64::from));
                p[0] += w * r[0];
                p[1] += w * r[1];
            }
            p
        };
        let grid: Vec<Vec<[f64; 2]>> = (0..=n)
            .map(|j| {
                (0..=n)
                    .map(|i| eval(i as f64 / n as f64, j as f64 / n as f64))
                    .collect()
            })
            .collect();
        for j in 0..n {
            for i in 0..n {
                let q = [
                    grid[j][i],
                    grid[j][i + 1],
                    grid[j + 1][i + 1],
                    grid[j + 1][i],
                ];
                for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
                    cover(&mut mask, t);
                }
            }
        }
    }
    mask
}

/// Marks the pixel centres inside triangle `t` (either winding).
fn cover(mask: &mut [bool], t: [[f64; 2]; 3]) {
    let edge = |a: [f64; 2], b: [f64; 2], p: [f64; 2]| {
        (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
    };
    let area = edge(t[0], t[1], t[2]);
    if area == 0.0 {
        return;
    }
    let lo = |k: usize| t.iter().map(|p| p[k]).fold(f64::MAX, f64::min);
    let hi = |k: usize| t.iter().map(|p| p[k]).fold(f64::MIN, f64::max);
    let (x0, x1) = (
        (lo(0) - 0.5).ceil().max(0.0),
        (hi(0) - 0.5).floor().min(f64::from(W) - 1.0),
    );
    let (y0, y1) = (
        (lo(1) - 0.5).ceil().max(0.0),
        (hi(1) - 0.5).floor().min(f64::from(H) - 1.0),
    );
    let mut y = y0;
    while y <= y1 {
        let mut x = x0;
        while x <= x1 {
            let p = [x + 0.5, y + 0.5];
            let e = [
                edge(t[0], t[1], p),
                edge(t[1], t[2], p),
                edge(t[2], t[0], p),
            ];
            if e.iter().all(|&v| v * area >= 0.0) {
                mask[(y as u32 * W + x as u32) as usize] = true;
            }
            x += 1.0;
        }
        y += 1.0;
    }
}

#[test]
fn the_teapot_has_its_exact_silhouette() {
    // z up turned to y up, the body's foot at y = -1.2, seen from the side
    let built = built("Translate 0 -1.2 10\nRotate -90 1 0 0\nGeometry \"teapot\"");
    assert!(built.job.warnings.is_empty(), "{:?}", built.job.warnings);
    let scene = &built.job.scene;
    assert_eq!(scene.patches.len(), 32);
    let image = both("teapot", scene);
    let want = reference(scene, 40);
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
