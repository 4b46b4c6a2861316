//! NuPatch on the GPU. A one-span cubic NuPatch is the Bezier patch of its
//! control points, so it must render exactly as `Patch "bicubic"` with the
//! Bezier basis (same surface, same (u, v) = (s, t)). A flat NuPatch of
//! several non-uniform spans in each direction (control points irregularly
//! spaced in its plane) must cover its square outline exactly, with no
//! crack along the span boundaries the converter cuts it at. Both
//! executors agree. (The surface and its (u, v) against Cox-de Boor:
//! `host/tests/nupatch.rs`.)

use reyes::scene_builder::{build, BuildOptions, RibSource};
use reyes_pipeline::cpu::metrics::alpha_mask;
use reyes_pipeline::{RenderSettings, Scene};
use reyes_tests::render;
use reyes_tests::render_both_executors as both;

const W: u32 = 64;
const H: u32 = 64;

/// The rational quadratic unit circle: 9 control points (x, y, weight) of
/// four quarter arcs, knots [0 0 0 .25 .25 .5 .5 .75 .75 1 1 1].
const UNIT_CIRCLE: [(f64, f64, f64); 9] = {
    let w = std::f64::consts::FRAC_1_SQRT_2;
    [
        (1.0, 0.0, 1.0),
        (1.0, 1.0, w),
        (0.0, 1.0, 1.0),
        (-1.0, 1.0, w),
        (-1.0, 0.0, 1.0),
        (-1.0, -1.0, w),
        (0.0, -1.0, 1.0),
        (1.0, -1.0, w),
        (1.0, 0.0, 1.0),
    ]
};

fn scene(world: &str) -> Scene {
    let src = format!(
        "Format {W} {H} 1\nPixelSamples 2 2\nPixelFilter \"box\" 1 1\nProjection \"orthographic\"\n\
         ScreenWindow -2 2 -2 2\nClipping 0.1 100\nWorldBegin\n{world}\nWorldEnd\n"
    );
    let built = build(
        &[RibSource::new("nupatch.rib", &src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))));
    assert!(built.job.warnings.is_empty(), "{:?}", built.job.warnings);
    built.job.scene
}

/// 16 control points of a curved patch facing the camera at z around 5.
fn bumpy_points() -> String {
    let mut s = String::new();
    for j in 0..4 {
        for i in 0..4 {
            let (x, y) = (-1.5 + i as f64, -1.5 + j as f64);
            let z = 5.0
                + if (1..3).contains(&i) && (1..3).contains(&j) {
                    -1.0
                } else {
                    0.3 * x
                };
            s += &format!("{x} {y} {z}  ");
        }
    }
    s
}

#[test]
fn one_span_nupatch_is_its_bezier_patch() {
    let p = bumpy_points();
    let surface = "LightSource \"distantlight\" 1 \"from\" [0 0 0] \"to\" [0.3 -0.4 1]\n\
                   Surface \"plastic\"\nColor [0.9 0.6 0.3]\n";
    let nurbs = scene(&format!(
        "{surface}NuPatch 4 4 [0 0 0 0 1 1 1 1] 0 1 4 4 [0 0 0 0 1 1 1 1] 0 1 \"P\" [{p}]"
    ));
    let bezier = scene(&format!(
        "{surface}Basis \"bezier\" 3 \"bezier\" 3\nPatch \"bicubic\" \"P\" [{p}]"
    ));
    let (a, b) = (both("nupatch", &nurbs), both("bezier patch", &bezier));
    let lit = (0..H)
        .flat_map(|y| (0..W).map(move |x| (x, y)))
        .filter(|&(x, y)| a.pixel(x, y)[0] > 0.05)
        .count();
    assert!(lit > (W * H / 3) as usize, "only {lit} pixels are lit");
    assert_eq!(a, b, "the one-span NuPatch differs from its Bezier patch");
}

#[test]
fn many_span_nupatch_covers_its_outline_without_cracks() {
    // 6 x 5 control points; x and y irregular but increasing, so the flat
    // surface spans exactly [-1.5, 1.5] x [-1.2, 1.2]
    let xs = [-1.5, -1.1, -0.2, 0.1, 0.9, 1.5];
    let ys = [-1.2, -0.3, 0.0, 0.8, 1.2];
    let mut p = String::new();
    for y in ys {
        for x in xs {
            p += &format!("{x} {y} 5  ");
        }
    }
    // order 4 in u (3 spans, knots 0..3 uneven), order 3 in v (3 spans)
    let world = format!(
        "Surface \"constant\"\nNuPatch 6 4 [0 0 0 0 0.4 2 3 3 3 3] 0 3 5 3 [0 0 0 1 1.5 2 2 2] 0 2 \"P\" [{p}]"
    );
    let s = scene(&world);
    assert_eq!(s.patches.len(), 9, "3 x 3 spans");
    let image = both("nupatch spans", &s);
    let covered = alpha_mask(&image, 0.5);
    let mut wrong = Vec::new();
    for py in 0..H {
        for px in 0..W {
            let x = -2.0 + (f64::from(px) + 0.5) * 4.0 / f64::from(W);
            let y = 2.0 - (f64::from(py) + 0.5) * 4.0 / f64::from(H);
            // pixels whose centre is clearly in or out (half a pixel away)
            let margin = 2.0 / f64::from(W);
            let inside = x.abs() < 1.5 - margin && y.abs() < 1.2 - margin;
            let outside = x.abs() > 1.5 + margin || y.abs() > 1.2 + margin;
            let c = covered[(py * W + px) as usize];
            let alpha = image.pixel(px, py)[3];
            if (inside && alpha < 0.999) || (outside && c) {
                wrong.push((px, py, alpha));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} pixels wrong: {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(10)]
    );
}

/// The classic rational NURBS sphere (quadratic; a 9-point circle swept
/// along a 5-point half circle) of radius 1.8 at z = 5: every diced point on
/// the GPU lies on the sphere (the weights are evaluated on the GPU, not
/// approximated), and its silhouette is the exact disc.
#[test]
fn rational_nurbs_sphere_is_round() {
    let w = std::f64::consts::FRAC_1_SQRT_2;
    let circle = UNIT_CIRCLE;
    let meridian = [
        (0.0, -1.0, 1.0),
        (1.0, -1.0, w),
        (1.0, 0.0, 1.0),
        (1.0, 1.0, w),
        (0.0, 1.0, 1.0),
    ];
    let mut pw = String::new();
    for &(r, z, wv) in &meridian {
        for &(x, y, wu) in &circle {
            let wt = wu * wv;
            let (x, y, z) = (1.8 * x * r, 1.8 * y * r, 1.8 * z + 5.0);
            pw += &format!("{} {} {} {wt}  ", x * wt, y * wt, z * wt);
        }
    }
    let s = scene(&format!(
        "Surface \"constant\"\nNuPatch 9 3 [0 0 0 .25 .25 .5 .5 .75 .75 1 1 1] 0 1 \
         5 3 [0 0 0 .5 .5 1 1 1] 0 1 \"Pw\" [{pw}]"
    ));
    assert_eq!(s.patches.len(), 8);
    assert!(s.patches.iter().all(|p| p.weights.is_some()));
    check_sphere("nurbs sphere", &s);
}

/// Every diced point of `s` lies on the sphere of radius 1.8 at z = 5 and
/// its silhouette is the disc; both executors agree.
fn check_sphere(what: &str, s: &Scene) -> u64 {
    let settings = RenderSettings {
        capture_grid_points: 1 << 16,
        ..Default::default()
    };
    let frame = render(what, s, &settings);
    assert!(frame.grid_points.len() > 1000);
    let worst = frame
        .grid_points
        .iter()
        .map(|g| {
            let [x, y, z] = g.position.map(f64::from);
            (x.hypot(y).hypot(z - 5.0) - 1.8).abs()
        })
        .fold(0.0f64, f64::max);
    println!(
        "{what}: {} points, worst radius error {worst:.2e}",
        frame.grid_points.len()
    );
    assert!(worst < 1e-5, "{what}: radius error {worst}");
    let image = both(what, s);
    let reference: Vec<bool> = (0..H)
        .flat_map(|py| (0..W).map(move |px| (px, py)))
        .map(|(px, py)| {
            let x = -2.0 + (f64::from(px) + 0.5) * 4.0 / f64::from(W);
            let y = 2.0 - (f64::from(py) + 0.5) * 4.0 / f64::from(H);
            x.hypot(y) < 1.8
        })
        .collect();
    let overlap = reyes_pipeline::cpu::metrics::iou(&alpha_mask(&image, 0.5), &reference);
    println!("{what}: IoU {overlap:.4}");
    assert!(overlap > 0.98, "{what}: IoU {overlap}");
    frame.stats.table_splits
}

/// A rational Bezier curve (homogeneous control points) raised by one
/// degree, exactly.
fn elevate(c: &[[f64; 4]]) -> Vec<[f64; 4]> {
    let n = c.len();
    let mut out = vec![c[0]];
    for i in 1..n {
        let a = i as f64 / n as f64;
        out.push(std::array::from_fn(|k| {
            a * c[i - 1][k] + (1.0 - a) * c[i][k]
        }));
    }
    out.push(c[n - 1]);
    out
}

/// Quarter arcs (homogeneous quadratic) raised to `degree`, joined into one
/// clamped curve: its control points and knots.
fn arcs(quarters: &[[[f64; 3]; 3]], degree: usize) -> (Vec<[f64; 4]>, Vec<f64>) {
    let w = std::f64::consts::FRAC_1_SQRT_2;
    let mut points: Vec<[f64; 4]> = Vec::new();
    let mut knots = vec![0.0; degree + 1];
    for (k, q) in quarters.iter().enumerate() {
        let mut c: Vec<[f64; 4]> = q
            .iter()
            .zip([1.0, w, 1.0])
            .map(|(p, wt)| [p[0] * wt, p[1] * wt, p[2] * wt, wt])
            .collect();
        while c.len() < degree + 1 {
            c = elevate(&c);
        }
        let skip = usize::from(k > 0);
        points.extend(&c[skip..]);
        let end = (k + 1) as f64;
        knots.extend(std::iter::repeat_n(
            end,
            if k + 1 == quarters.len() {
                degree + 1
            } else {
                degree
            },
        ));
    }
    (points, knots)
}

/// The sphere of radius 1.8 at z = 5 as a NuPatch of orders 5 x 6, 12 x 9
/// and 32 x 17 (its quarter arcs degree-raised, exactly): the spans become
/// Bezier nets the GPU splits (`bezier_net.wgsl`, the high orders over
/// several steps) and dices through tables in homogeneous coordinates;
/// every diced point lies on the sphere, the silhouette is the disc, and
/// both executors agree.
#[test]
fn a_high_order_rational_sphere_is_round() {
    for (order_u, order_v) in [(5, 6), (12, 9), (32, 17)] {
        let s = scene(&rational_sphere(order_u, order_v));
        assert_eq!(s.bezier_nets.len(), 8);
        assert!(s.patches.is_empty());
        let splits = check_sphere(&format!("order {order_u} x {order_v} sphere"), &s);
        assert!(splits > 8, "the nets split ({splits} table splits)");
    }
}

/// `NuPatch` of the sphere of radius 1.8 at z = 5, its 4 x 2 quarter arcs
/// raised to the orders.
fn rational_sphere(order_u: usize, order_v: usize) -> String {
    let circle = [
        [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
        [[0.0, 1.0, 0.0], [-1.0, 1.0, 0.0], [-1.0, 0.0, 0.0]],
        [[-1.0, 0.0, 0.0], [-1.0, -1.0, 0.0], [0.0, -1.0, 0.0]],
        [[0.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 0.0, 0.0]],
    ];
    // the meridian as (radius, z)
    let meridian = [
        [[0.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 0.0, 0.0]],
        [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
    ];
    let (cu, ku) = arcs(&circle, order_u - 1);
    let (cv, kv) = arcs(&meridian, order_v - 1);
    let mut pw = String::new();
    for m in &cv {
        for c in &cu {
            // (x, y) from the circle, (r, z) from the meridian, homogeneous
            let wt = c[3] * m[3];
            let (x, y, z) = (
                1.8 * c[0] * m[0],
                1.8 * c[1] * m[0],
                (1.8 * m[1] / m[3] + 5.0) * m[3],
            );
            pw += &format!("{} {} {} {wt}  ", x, y, z * c[3]);
        }
    }
    let list = |k: &[f64]| {
        k.iter()
            .map(|x| format!("{x}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    format!(
        "Surface \"constant\"\nNuPatch {} {order_u} [{}] 0 4 {} {order_v} [{}] 0 2 \"Pw\" [{pw}]",
        cu.len(),
        list(&ku),
        cv.len(),
        list(&kv)
    )
}

/// Trim loops in the unit (u, v) square: a square border at 0.1 .. 0.9
/// (linear, counter-clockwise) and a hole of radius 0.25 at the centre
/// (the rational quadratic circle): `TrimCurve`'s arrays.
fn trim_curve() -> String {
    let circle: Vec<(f64, f64, f64)> = UNIT_CIRCLE
        .iter()
        .map(|&(x, y, wt)| ((0.5 + 0.25 * x) * wt, (0.5 + 0.25 * y) * wt, wt))
        .collect();
    let square = [(0.1, 0.1), (0.9, 0.1), (0.9, 0.9), (0.1, 0.9), (0.1, 0.1)];
    let join = |v: Vec<f64>| {
        v.iter()
            .map(|x| format!("{x}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let mut u: Vec<f64> = square.iter().map(|p| p.0).collect();
    let mut v: Vec<f64> = square.iter().map(|p| p.1).collect();
    let mut wts = vec![1.0; 5];
    u.extend(circle.iter().map(|p| p.0));
    v.extend(circle.iter().map(|p| p.1));
    wts.extend(circle.iter().map(|p| p.2));
    format!(
        "TrimCurve [1 1] [2 3] [0 0 1 2 3 4 4  0 0 0 .25 .25 .5 .5 .75 .75 1 1 1] [0 0] [4 1] [5 9] [{}] [{}] [{}]\n",
        join(u),
        join(v),
        join(wts)
    )
}

/// The trimmed plane's pixels against the exact region (x = 3u - 1.5,
/// y = 3v - 1.5): pixels clearly kept must be covered, clearly removed ones
/// empty.
fn check_trimmed(what: &str, s: &Scene, keep_inside: bool) {
    let image = both(what, s);
    let covered = alpha_mask(&image, 0.5);
    let margin = 4.0 / f64::from(W);
    let mut wrong = 0;
    let mut kept = 0;
    for py in 0..H {
        for px in 0..W {
            let x = -2.0 + (f64::from(px) + 0.5) * 4.0 / f64::from(W);
            let y = 2.0 - (f64::from(py) + 0.5) * 4.0 / f64::from(H);
            let (u, v) = ((x + 1.5) / 3.0, (y + 1.5) / 3.0);
            // signed distance in xy to the kept region's boundary
            let square = 3.0 * (u - 0.5).abs().max((v - 0.5).abs()) - 1.2;
            let circle = 0.75 - 3.0 * (u - 0.5).hypot(v - 0.5);
            let d = square.max(circle);
            let inside = if keep_inside { d } else { -d };
            if inside < -margin
                && image.pixel(px, py)[3] < 0.999
                && (u - 0.5).abs().max((v - 0.5).abs()) < 0.5 - margin / 3.0
            {
                wrong += 1;
            }
            if inside > margin && covered[(py * W + px) as usize] {
                wrong += 1;
            }
            kept += usize::from(covered[(py * W + px) as usize]);
        }
    }
    println!("{what}: {kept} pixels covered, {wrong} wrong");
    assert!(kept > 200, "{what}: only {kept} pixels covered");
    assert_eq!(wrong, 0, "{what}: {wrong} pixels wrong");
}

/// `TrimCurve` cuts NuPatches on the GPU: a flat bilinear NuPatch (bicubic
/// patches) and a flat one of order 5 (Bezier nets, whose split children
/// turn their frames) keep exactly the square border minus the circular
/// hole; `"trimcurve" "sense" "outside"` keeps the rest of the patch.
#[test]
fn trim_curves_cut_the_surface() {
    let trim = trim_curve();
    let bilinear = "NuPatch 2 2 [0 0 1 1] 0 1 2 2 [0 0 1 1] 0 1 \"P\" [-1.5 -1.5 5  1.5 -1.5 5  -1.5 1.5 5  1.5 1.5 5]";
    let mut quintic =
        String::from("NuPatch 5 5 [0 0 0 0 0 1 1 1 1 1] 0 1 2 2 [0 0 1 1] 0 1 \"P\" [");
    for y in [-1.5, 1.5] {
        for i in 0..5 {
            quintic += &format!("{} {y} 5  ", -1.5 + 0.75 * f64::from(i));
        }
    }
    quintic += "]";
    for (name, patch) in [("bilinear", bilinear), ("order 5", quintic.as_str())] {
        let s = scene(&format!("Surface \"constant\"\n{trim}{patch}"));
        check_trimmed(&format!("trimmed {name}"), &s, true);
        let s = scene(&format!(
            "Surface \"constant\"\nAttribute \"trimcurve\" \"sense\" \"outside\"\n{trim}{patch}"
        ));
        check_trimmed(&format!("trimmed {name}, outside kept"), &s, false);
    }
}

/// The same sphere as 8 rational bicubic Bezier `Patch`es (each a quarter
/// of a parallel times a quarter of a meridian, quadratic arcs raised to
/// cubic exactly): `Pw` with different weights takes the rational path.
#[test]
fn rational_bicubic_patches_make_a_round_sphere() {
    let w = std::f64::consts::FRAC_1_SQRT_2;
    let homogeneous = |q: [[f64; 2]; 3]| -> Vec<[f64; 4]> {
        let c: Vec<[f64; 4]> = q
            .iter()
            .zip([1.0, w, 1.0])
            .map(|(p, wt)| [p[0] * wt, p[1] * wt, 0.0, wt])
            .collect();
        elevate(&c)
    };
    let around = [
        [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
        [[0.0, 1.0], [-1.0, 1.0], [-1.0, 0.0]],
        [[-1.0, 0.0], [-1.0, -1.0], [0.0, -1.0]],
        [[0.0, -1.0], [1.0, -1.0], [1.0, 0.0]],
    ];
    // (radius, z) from the south pole to the equator, then to the north
    let meridian = [
        [[0.0, -1.0], [1.0, -1.0], [1.0, 0.0]],
        [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
    ];
    let mut world = String::from("Surface \"constant\"\n");
    for qu in around {
        for qv in meridian {
            let (cu, cv) = (homogeneous(qu), homogeneous(qv));
            let mut pw = String::new();
            for v in &cv {
                for u in &cu {
                    // (x r, y r, z) with the weights multiplied
                    let wt = u[3] * v[3];
                    let (x, y, z) = (u[0] * v[0], u[1] * v[0], u[3] * v[1]);
                    pw += &format!("{} {} {} {wt}  ", 1.8 * x, 1.8 * y, 1.8 * z + 5.0 * wt);
                }
            }
            world += &format!("Patch \"bicubic\" \"Pw\" [{pw}]\n");
        }
    }
    let s = scene(&world);
    assert_eq!(s.patches.len(), 8);
    assert!(s.patches.iter().all(|p| p.weights.is_some()));
    check_sphere("rational patch sphere", &s);
}
