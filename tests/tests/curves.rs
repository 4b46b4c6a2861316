//! `Curves` on the GPU: ribbons `width` across along their exact centre
//! curves, against exact coverage (a straight ribbon, a tapered one, a
//! cubic Bezier-basis curve whose reference is the set of points within
//! half the width of the curve); (u, v) as the RISpec gives them (u
//! across, v along the whole curve); a ribbon oriented by `N` turned away
//! from the view narrows by the cosine; both executors alike.

use reyes::scene_builder::{build, BuildOptions, RibSource};
use reyes_pipeline::cpu::metrics::{alpha_mask, iou};
use reyes_pipeline::{RenderSettings, Scene, Shading};
use reyes_tests::render_both_executors as both;
use reyes_tests::{render, workspace_root};

const W: u32 = 96;
const H: u32 = 72;

fn scene(world: &str) -> Scene {
    let src = format!(
        "Format {W} {H} 1\nPixelSamples 4 4\nPixelFilter \"box\" 1 1\nProjection \"orthographic\"\n\
         ScreenWindow -2 2 -1.5 1.5\nClipping 0.1 100\nWorldBegin\nSurface \"constant\"\n{world}\nWorldEnd\n"
    );
    let built = build(
        &[RibSource::new("curves.rib", &src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))));
    assert!(built.job.warnings.is_empty(), "{:?}", built.job.warnings);
    built.job.scene
}

fn reference(inside: impl Fn(f64, f64) -> bool) -> Vec<bool> {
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
fn ribbons_cover_their_width_along_the_curve() {
    // a bezier cubic (one segment) and below it a tapered straight line
    let c = [[-1.6, 0.2], [-0.6, 1.4], [0.6, -0.4], [1.6, 0.9]];
    let p: String = c.iter().map(|q| format!("{} {} 5  ", q[0], q[1])).collect();
    let s = scene(&format!(
        "Basis \"bezier\" 3 \"bezier\" 3\n\
         Curves \"cubic\" [4] \"nonperiodic\" \"P\" [{p}] \"constantwidth\" 0.3\n\
         Curves \"linear\" [2] \"nonperiodic\" \"P\" [-1.5 -1 5  1.5 -1 5] \"varying float width\" [0.6 0.2]"
    ));
    // the bend is cut into pieces that turn by 10 degrees at most; the
    // straight line stays one
    println!("curves: {} ribbon patches", s.patches.len());
    assert!(s.patches.len() > 4, "{} patches", s.patches.len());
    let image = both("curves", &s);
    // the curve sampled densely: a point is inside within 0.15 of it
    let curve: Vec<[f64; 2]> = (0..=2000)
        .map(|k| {
            let t = f64::from(k) / 2000.0;
            let b = [
                (1.0 - t).powi(3),
                3.0 * t * (1.0 - t).powi(2),
                3.0 * t * t * (1.0 - t),
                t.powi(3),
            ];
            [0, 1].map(|d| (0..4).map(|i| b[i] * c[i][d]).sum::<f64>())
        })
        .collect();
    let want = reference(|x, y| {
        // within half the width of the curve, the nearest point not an
        // end (the ribbon ends square across the curve)
        let (k, d) = curve
            .iter()
            .map(|q| (q[0] - x).hypot(q[1] - y))
            .enumerate()
            .fold((0, f64::MAX), |a, (k, d)| if d < a.1 { (k, d) } else { a });
        let near = d < 0.15 && k > 0 && k < curve.len() - 1;
        // tapered: half-width 0.3 at x = -1.5 to 0.1 at x = 1.5
        let half = 0.3 - 0.2 * (x + 1.5) / 3.0;
        let taper = x.abs() < 1.5 && (y + 1.0).abs() < half;
        near || taper
    });
    let overlap = iou(&alpha_mask(&image, 0.5), &want);
    println!("curves: IoU {overlap:.4}");
    assert!(overlap > 0.97, "IoU {overlap}");
}

/// `tests/shading/curve_ribbon.rib` showing (u, v): u runs across the
/// ribbon (the RISpec leaves the side to the renderer: here u grows along
/// view x tangent, from +y to -y for a curve along +x), v along the whole
/// curve, 0 at its first point and 1 at its last, over both segments.
#[test]
fn ribbon_u_runs_across_and_v_along() {
    let path = workspace_root().join("tests/shading/curve_ribbon.rib");
    let src = std::fs::read_to_string(&path)
        .unwrap()
        .replace("@SURFACE@", "Surface \"showspace\" \"space\" \"uv\"");
    let built = build(
        &[RibSource::new(path.display().to_string(), &src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))));
    let settings = RenderSettings {
        shading: Shading::Link,
        ..Default::default()
    };
    let image = render("ribbon uv", &built.job.scene, &settings).image;
    let mut worst = 0.0f64;
    let mut checked = 0;
    for py in 0..32 {
        for px in 0..64 {
            let x = -2.0 + (f64::from(px) + 0.5) * 4.0 / 64.0;
            let y = 1.0 - (f64::from(py) + 0.5) * 2.0 / 32.0;
            if x.abs() > 1.5 || y.abs() > 0.33 {
                continue;
            }
            let p = image.pixel(px, py);
            assert!(p[3] > 0.999, "pixel ({px}, {py}) not covered");
            let v = (x + 1.6) / 3.2;
            let u = 0.5 - y / 0.8;
            worst = worst
                .max((f64::from(p[0]) - u).abs())
                .max((f64::from(p[1]) - v).abs());
            checked += 1;
        }
    }
    println!("ribbon uv: {checked} pixels, worst {worst:.4}");
    assert!(checked > 300);
    assert!(worst < 0.03, "worst {worst}");
}

#[test]
fn a_normal_orients_the_ribbon() {
    let count = |n: &str| {
        let s = scene(&format!(
            "Curves \"linear\" [2] \"nonperiodic\" \"P\" [-1.5 0 5  1.5 0 5] \"constantwidth\" 1 {n}"
        ));
        alpha_mask(&both("oriented ribbon", &s), 0.5)
            .iter()
            .filter(|&&c| c)
            .count() as f64
    };
    let facing = count("");
    let along_view = count("\"varying normal N\" [0 0 -1  0 0 -1]");
    let turned = count("\"varying normal N\" [0 0.6 -0.8  0 0.6 -0.8]");
    let edge_on = count("\"varying normal N\" [0 1 0  0 1 0]");
    println!("facing {facing}, N along the view {along_view}, turned {turned}, edge-on {edge_on}");
    assert!(facing > 1500.0);
    assert!((along_view / facing - 1.0).abs() < 0.03);
    assert!((turned / facing - 0.8).abs() < 0.04, "{}", turned / facing);
    assert!(edge_on < 0.05 * facing);
}

#[test]
fn hair_thin_curves_keep_their_coverage() {
    // straight curves 3 units (72 pixels) long, 0.005 and 0.0005 units
    // (0.12 and 0.012 pixels) wide, at different sub-pixel heights: each is
    // drawn a pixel wide at an opacity of what it covers, so the image's
    // alpha along it sums to its true area wherever it lies (drawn at
    // their width, the thinnest ones covered 60 % too much)
    let ys = [0.9, 0.47, 0.031, -0.4, -0.87];
    for width in [0.005, 0.0005] {
        let world: String = ys
            .iter()
            .map(|y| {
                format!("Curves \"linear\" [2] \"nonperiodic\" \"P\" [-1.5 {y} 5  1.5 {y} 5] \"constantwidth\" {width}\n")
            })
            .collect();
        let image = both("thin curves", &scene(&world));
        let area = width * 3.0 * (f64::from(W) / 4.0) * (f64::from(H) / 3.0);
        let mut total = 0.0;
        for y in ys {
            // the rows within two pixels of the curve
            let row = (1.5 - y) / 3.0 * f64::from(H);
            let alpha: f64 = (0..H)
                .filter(|&py| (f64::from(py) + 0.5 - row).abs() < 2.0)
                .flat_map(|py| (0..W).map(move |px| (px, py)))
                .map(|(px, py)| f64::from(image.pixel(px, py)[3]))
                .sum();
            println!("thin curve {width} at y {y}: coverage {alpha:.3} of {area:.3} pixels");
            // each curve within its noise (stochastic opacity: about 15
            // sample hits along the thinnest), all of them together closely
            assert!(
                (alpha / area - 1.0).abs() < 0.5,
                "width {width} at y {y}: {alpha} of {area}"
            );
            total += alpha;
        }
        let ratio = total / (area * ys.len() as f64);
        assert!(
            (ratio - 1.0).abs() < 0.15,
            "width {width}: coverage x {ratio}"
        );
    }
}
