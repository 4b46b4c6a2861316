//! Polygons on the GPU against an exact reference: concave polygons,
//! polygons with holes and shared-vertex meshes, seen through an
//! orthographic camera (world = camera space). A pixel is covered when
//! its alpha exceeds 0.5; the reference covers the pixels whose centre is
//! inside the polygon (even-odd over its loops, so holes are out). They
//! must agree up to edge pixels (IoU, as the silhouette tests), and the
//! two executors must agree exactly.

use reyes::scene_builder::{build, BuildOptions, RibSource};
use reyes_pipeline::cpu::metrics::{alpha_mask, iou};
use reyes_pipeline::{Exec, RenderSettings};
use reyes_tests::render;

const W: u32 = 96;
const H: u32 = 72;

/// Polygons as loops (outline first, then holes) of (x, y) at z = 5.
fn polygons() -> Vec<Vec<Vec<[f64; 2]>>> {
    let star: Vec<[f64; 2]> = (0..10)
        .map(|k| {
            let a = std::f64::consts::FRAC_PI_2 + k as f64 * std::f64::consts::TAU / 10.0;
            let r = if k % 2 == 0 { 0.9 } else { 0.35 };
            [-0.9 + r * a.cos(), 0.55 + r * a.sin()]
        })
        .collect();
    vec![
        // an L
        vec![vec![
            [0.2, 0.1],
            [1.8, 0.1],
            [1.8, 0.6],
            [0.8, 0.6],
            [0.8, 1.3],
            [0.2, 1.3],
        ]],
        // a square ring
        vec![
            vec![[-1.8, -1.3], [-0.2, -1.3], [-0.2, -0.2], [-1.8, -0.2]],
            vec![[-1.4, -1.0], [-1.4, -0.5], [-0.6, -0.5], [-0.6, -1.0]],
        ],
        vec![star],
        // a comb: deep notches
        vec![vec![
            [0.2, -1.3],
            [1.8, -1.3],
            [1.8, -0.2],
            [1.5, -0.2],
            [1.5, -1.0],
            [1.2, -1.0],
            [1.2, -0.2],
            [0.9, -0.2],
            [0.9, -1.0],
            [0.6, -1.0],
            [0.6, -0.2],
            [0.2, -0.2],
        ]],
    ]
}

fn rib() -> String {
    let mut s = String::from(
        "Format 96 72 1\nPixelSamples 4 4\nPixelFilter \"box\" 1 1\nProjection \"orthographic\"\n\
         ScreenWindow -2 2 -1.5 1.5\nClipping 0.1 100\nWorldBegin\nSurface \"constant\"\n",
    );
    for loops in polygons() {
        let counts: Vec<String> = loops.iter().map(|l| l.len().to_string()).collect();
        let points: String = loops
            .iter()
            .flatten()
            .map(|p| format!("{} {} 5  ", p[0], p[1]))
            .collect();
        s += &format!("GeneralPolygon [{}] \"P\" [{points}]\n", counts.join(" "));
    }
    s + "WorldEnd\n"
}

/// Even-odd: whether (x, y) is inside the loops.
fn inside(loops: &[Vec<[f64; 2]>], x: f64, y: f64) -> bool {
    let mut odd = false;
    for l in loops {
        for i in 0..l.len() {
            let (a, b) = (l[i], l[(i + 1) % l.len()]);
            if (a[1] > y) != (b[1] > y) && x < a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]) {
                odd = !odd;
            }
        }
    }
    odd
}

#[test]
fn polygons_cover_what_they_enclose() {
    let src = rib();
    let job = build(
        &[RibSource::new("polygons.rib", &src)],
        &BuildOptions::default(),
    )
    .map(|b| b.job)
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))));
    assert!(job.warnings.is_empty(), "{:?}", job.warnings);
    let reference: Vec<bool> = (0..H)
        .flat_map(|py| (0..W).map(move |px| (px, py)))
        .map(|(px, py)| {
            let x = -2.0 + (px as f64 + 0.5) * 4.0 / W as f64;
            let y = 1.5 - (py as f64 + 0.5) * 3.0 / H as f64;
            polygons().iter().any(|loops| inside(loops, x, y))
        })
        .collect();
    let covered = reference.iter().filter(|&&c| c).count();
    assert!(
        covered > (W * H / 5) as usize,
        "the reference covers {covered} pixels"
    );
    let mut images = Vec::new();
    for exec in [Exec::Megakernel, Exec::Multipass] {
        let settings = RenderSettings {
            exec,
            ..Default::default()
        };
        images.push(render("polygons", &job.scene, &settings).image);
    }
    assert_eq!(images[0], images[1], "the executors differ");
    let gpu = alpha_mask(&images[0], 0.5);
    let overlap = iou(&gpu, &reference);
    println!(
        "polygons: IoU {overlap:.5} over {covered} covered pixels, {} patches",
        job.scene.patches.len()
    );
    assert!(overlap >= 0.98, "IoU {overlap}");
}

/// The mean red of the pixels of a `W` x `H` image inside x0..x1, y0..y1
/// (pixels).
fn mean_red(image: &reyes_pipeline::Image, x: [u32; 2], y: [u32; 2]) -> f64 {
    let mut sum = 0.0;
    for py in y[0]..y[1] {
        for px in x[0]..x[1] {
            sum += f64::from(image.pixel(px, py)[0]);
        }
    }
    sum / f64::from((x[1] - x[0]) * (y[1] - y[0]))
}

/// Polygon normals shade: a square facing the camera (wound so that its
/// geometric normal faces it too, as the normals given), lit along the
/// view direction by a distant light, with `matte` (Kd N.L). With `N` tilted by
/// 60 degrees it must be half as bright as with the geometric normal;
/// with vertex normals splayed left and right, brighter in the middle
/// than at the edges, and symmetric.
#[test]
fn polygon_normals_shade_smoothly() {
    let scene = |n: &str| {
        let src = format!(
            "Format 96 72 1\nPixelSamples 2 2\nProjection \"orthographic\"\nScreenWindow -2 2 -1.5 1.5\n\
             Clipping 0.1 100\nWorldBegin\nLightSource \"distantlight\" 1 \"from\" [0 0 0] \"to\" [0 0 1]\n\
             Surface \"matte\" \"Ka\" 0 \"Kd\" 1\n\
             Polygon \"P\" [-1.5 -1 5  -1.5 1 5  1.5 1 5  1.5 -1 5] {n}\nWorldEnd\n"
        );
        build(
            &[RibSource::new("normals.rib", &src)],
            &BuildOptions::default(),
        )
        .map(|b| b.job.scene)
        .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))))
    };
    let (s, c) = (60f64.to_radians().sin(), 60f64.to_radians().cos());
    let flat = scene("");
    let tilted = scene(&format!(
        "\"N\" [{s} 0 {} {s} 0 {} {s} 0 {} {s} 0 {}]",
        -c, -c, -c, -c
    ));
    // vertices: left bottom, left top, right top, right bottom
    let splayed = scene(&format!(
        "\"N\" [{} 0 {} {} 0 {} {s} 0 {} {s} 0 {}]",
        -s, -c, -s, -c, -c, -c
    ));
    for shading in [
        reyes_pipeline::Shading::Builtin,
        reyes_pipeline::Shading::Link,
    ] {
        let settings = RenderSettings {
            shading,
            ..Default::default()
        };
        let lit = |scene| render("polygon normals", scene, &settings).image;
        let (a, b, d) = (lit(&flat), lit(&tilted), lit(&splayed));
        // the square spans pixels 12..84 x 12..60
        let inner = |img| mean_red(img, [20, 76], [20, 52]);
        let ratio = inner(&b) / inner(&a);
        println!(
            "{shading:?}: flat {:.4}, tilted {:.4} (ratio {ratio:.4})",
            inner(&a),
            inner(&b)
        );
        assert!(inner(&a) > 0.5, "{shading:?}: the lit square is dark");
        assert!((ratio - 0.5).abs() < 0.03, "{shading:?}: ratio {ratio}");
        let (left, middle, right) = (
            mean_red(&d, [14, 20], [20, 52]),
            mean_red(&d, [45, 51], [20, 52]),
            mean_red(&d, [76, 82], [20, 52]),
        );
        println!("{shading:?}: splayed {left:.4} {middle:.4} {right:.4}");
        assert!(
            middle > left + 0.1 && middle > right + 0.1,
            "{shading:?}: {left} {middle} {right}"
        );
        assert!(
            (left - right).abs() < 0.02,
            "{shading:?}: {left} vs {right}"
        );
    }
}
