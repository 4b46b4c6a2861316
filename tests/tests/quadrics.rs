//! Quadrics on the GPU: the diced points of all seven shapes (partial
//! sweeps, a transform with non-uniform scale) against the f64 surface of
//! `reyes_pipeline::quadric`; silhouettes against exact ones; (s, t) and
//! the derivative lengths an RSL shader sees on a disk against the RISpec's
//! formulas; and, with `../shared`, the seven quadrics' (s, t) against
//! Aqsis's render.

use reyes::scene_builder::{build, BuildOptions, RibSource};
use reyes_pipeline::cpu::metrics::{alpha_mask, iou};
use reyes_pipeline::{Exec, Image, RenderSettings, Scene, Shading};
use reyes_tests::{compare_images, load_scene, render, workspace_root, Tolerance};

fn scene(src: &str) -> Scene {
    let built = build(
        &[RibSource::new("quadrics.rib", src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(src))));
    assert!(built.job.warnings.is_empty(), "{:?}", built.job.warnings);
    built.job.scene
}

const SHAPES: &str = "\
  AttributeBegin Translate -1.6 0.8 0 Rotate -60 1 0 0 Sphere 0.6 -0.4 0.5 270 AttributeEnd
  AttributeBegin Translate 0 0.8 0 Rotate -60 1 0 0 Scale 1 0.6 1 Translate 0 0 -0.4 Cylinder 0.5 0 0.8 300 AttributeEnd
  AttributeBegin Translate 1.6 0.5 0 Rotate -60 1 0 0 Cone 0.9 0.55 320 AttributeEnd
  AttributeBegin Translate -1.6 -0.8 0 Rotate -50 1 0 0 Torus 0.45 0.18 0 270 300 AttributeEnd
  AttributeBegin Translate 0 -0.8 0 Rotate -40 1 0 0 Disk 0.1 0.6 290 AttributeEnd
  AttributeBegin Translate 1.6 -1.1 0 Rotate -70 1 0 0 Paraboloid 0.6 0.1 0.8 300 AttributeEnd
  AttributeBegin Translate 0.8 0 -1 Rotate -70 1 0 0 Hyperboloid 0.25 -0.35 0 0.5 0.35 0.8 310 AttributeEnd
";

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Every captured grid point lies on its quadric at its (u, v) (to 2e-6 of
/// the quadric's size), with the normal dPdu x dPdv (to 1e-3 rad, away
/// from poles and apexes where it degenerates), and each quadric's points
/// reach u and v = 0 and 1: the whole sweep is drawn.
#[test]
fn diced_points_lie_on_the_exact_surfaces() {
    let src = format!(
        "Format 160 120 1\nPixelSamples 2 2\nProjection \"perspective\" \"fov\" 45\nTranslate 0 0 5\n\
         WorldBegin\nSurface \"constant\"\n{SHAPES}WorldEnd\n"
    );
    let s = scene(&src);
    assert_eq!(s.quadrics.len(), 7);
    assert!(s.patches.is_empty() && s.subdivision_meshes.is_empty());
    for exec in [Exec::Megakernel, Exec::Multipass] {
        let settings = RenderSettings {
            exec,
            capture_grid_points: 1 << 18,
            ..Default::default()
        };
        let frame = render("quadric points", &s, &settings);
        assert!(frame.grid_points.len() < 1 << 18, "capture buffer full");
        // with only quadrics in the scene, record i is quadric i
        let mut range = [[f32::MAX, f32::MIN, f32::MAX, f32::MIN]; 7];
        let (mut worst_p, mut worst_n) = (0.0f64, 0.0f64);
        for g in &frame.grid_points {
            let q = &s.quadrics[g.patch as usize];
            let r = &mut range[g.patch as usize];
            *r = [r[0].min(g.u), r[1].max(g.u), r[2].min(g.v), r[3].max(g.v)];
            let want = q.evaluate(f64::from(g.u), f64::from(g.v));
            let corners = q.camera_corners();
            let size = norm(std::array::from_fn(|k| corners[7][k] - corners[0][k]));
            let d: [f64; 3] = std::array::from_fn(|k| f64::from(g.position[k]) - want.p[k]);
            worst_p = worst_p.max(norm(d) / size);
            let n = cross(want.dpdu, want.dpdv);
            let scale = norm(want.dpdu).max(norm(want.dpdv));
            if norm(n) > 0.05 * scale * scale {
                let got = g.normal.map(f64::from);
                let angle = norm(cross(n, got)).atan2((0..3).map(|k| n[k] * got[k]).sum::<f64>());
                worst_n = worst_n.max(angle);
            }
        }
        println!(
            "{exec:?}: {} points, worst position error {worst_p:.2e} of the size, worst normal {worst_n:.2e} rad",
            frame.grid_points.len()
        );
        assert!(worst_p < 2e-6, "position error {worst_p}");
        assert!(worst_n < 1e-3, "normal error {worst_n}");
        for (i, r) in range.iter().enumerate() {
            assert!(
                r[0] == 0.0 && r[1] == 1.0 && r[2] == 0.0 && r[3] == 1.0,
                "{}: (u, v) covered {r:?}",
                s.quadrics[i].shape.name()
            );
        }
    }
}

/// Orthographic views whose silhouettes are known exactly: a sphere (a
/// disc), a three-quarter disk (a pie), a torus from above (an annulus),
/// a cylinder from the side (a rectangle); IoU against the exact masks,
/// both executors alike.
#[test]
fn silhouettes_are_exact() {
    const W: u32 = 96;
    const H: u32 = 72;
    let src = format!(
        "Format {W} {H} 1\nPixelSamples 4 4\nPixelFilter \"box\" 1 1\nProjection \"orthographic\"\n\
         ScreenWindow -2 2 -1.5 1.5\nClipping 0.1 100\nWorldBegin\nSurface \"constant\"\n\
         AttributeBegin Translate -1 0.7 5 Sphere 0.6 -0.6 0.6 360 AttributeEnd\n\
         AttributeBegin Translate 1 0.7 5 Disk 0 0.6 270 AttributeEnd\n\
         AttributeBegin Translate -1 -0.7 5 Torus 0.45 0.15 0 360 360 AttributeEnd\n\
         AttributeBegin Translate 1 -0.7 5 Rotate 90 0 1 0 Cylinder 0.4 -0.7 0.7 360 AttributeEnd\n\
         WorldEnd\n"
    );
    let s = scene(&src);
    let inside = |x: f64, y: f64| {
        let (dx, dy) = (x + 1.0, y - 0.7);
        let sphere = dx * dx + dy * dy < 0.36;
        let (dx, dy) = (x - 1.0, y - 0.7);
        // thetamax 270 from +x towards +y: all but the fourth quadrant
        let pie = dx * dx + dy * dy < 0.36 && !(dx > 0.0 && dy < 0.0);
        let r = (x + 1.0).hypot(y + 0.7);
        let annulus = (0.3..0.6).contains(&r);
        // axis along camera x after the rotation: |x - 1| < 0.7, |y + 0.7| < 0.4
        let rectangle = (x - 1.0).abs() < 0.7 && (y + 0.7).abs() < 0.4;
        sphere || pie || annulus || rectangle
    };
    let reference: Vec<bool> = (0..H)
        .flat_map(|py| (0..W).map(move |px| (px, py)))
        .map(|(px, py)| {
            let x = -2.0 + (f64::from(px) + 0.5) * 4.0 / f64::from(W);
            let y = 1.5 - (f64::from(py) + 0.5) * 3.0 / f64::from(H);
            inside(x, y)
        })
        .collect();
    let mut images = Vec::new();
    for exec in [Exec::Megakernel, Exec::Multipass] {
        let settings = RenderSettings {
            exec,
            ..Default::default()
        };
        images.push(render("quadric silhouettes", &s, &settings).image);
    }
    assert_eq!(images[0], images[1], "the executors differ");
    let overlap = iou(&alpha_mask(&images[0], 0.5), &reference);
    println!("quadric silhouettes: IoU {overlap:.5}");
    assert!(overlap >= 0.98, "IoU {overlap}");
}

/// `tests/shading/quadric_disk.rib` with `surface` in place of @SURFACE@.
fn disk(surface: &str, shading: Shading) -> Image {
    let path = workspace_root().join("tests/shading/quadric_disk.rib");
    let src = std::fs::read_to_string(&path)
        .unwrap()
        .replace("@SURFACE@", surface);
    let built = build(
        &[RibSource::new(path.display().to_string(), &src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))));
    let settings = RenderSettings {
        shading,
        ..Default::default()
    };
    render("quadric disk", &built.job.scene, &settings).image
}

/// On `Disk 5 1 360` facing the camera: s = θ / 2π (θ from +x towards
/// +y), t = v = 1 - r; |dPdu| = 2π r and |dPdv| = 1 (RISpec: derivatives
/// with respect to u and v in 0..1). Pixels near the rim, the centre and
/// the s seam are left out.
#[test]
fn disk_st_and_derivatives_follow_the_rispec() {
    let st = disk("Surface \"showspace\" \"space\" \"st\"", Shading::Link);
    let tau = std::f64::consts::TAU;
    let deriv = disk(
        &format!("Surface \"showdpdu\" \"scale\" {}", 1.0 / tau),
        Shading::Link,
    );
    let (mut checked, mut worst) = (0, 0.0f64);
    for py in 0..48 {
        for px in 0..48 {
            let x = -1.2 + (f64::from(px) + 0.5) * 2.4 / 48.0;
            let y = 1.2 - (f64::from(py) + 0.5) * 2.4 / 48.0;
            let r = x.hypot(y);
            if !(0.15..0.9).contains(&r) || (x > 0.0 && y.abs() < 0.12) {
                continue;
            }
            let s = y.atan2(x).rem_euclid(tau) / tau;
            let want = [s, 1.0 - r, r, 1.0 / tau];
            let a = st.pixel(px, py);
            let b = deriv.pixel(px, py);
            let got = [a[0], a[1], b[0], b[1]].map(f64::from);
            for k in 0..4 {
                worst = worst.max((got[k] - want[k]).abs());
            }
            checked += 1;
        }
    }
    println!("disk: {checked} pixels, worst difference {worst:.4}");
    assert!(checked > 800, "{checked} pixels checked");
    assert!(worst < 0.02, "worst difference {worst}");
}

/// `../shared/scenes/prims/quadrics_st.rib` (its own `showst` shader: red
/// s, green t, blue a (u, v) checker) against Aqsis's render: the same
/// parameterisation and sweep directions. Edge pixels and checker borders
/// differ between two renderers' sampling; a parameterisation or direction
/// error changes whole surfaces.
#[test]
fn quadrics_st_match_aqsis() {
    let shared = reyes_tests::shared_or_skip!("quadrics (s, t) against Aqsis");
    let scene = load_scene(
        &shared.join("scenes/prims/quadrics_st.rib"),
        &Default::default(),
    );
    let frame = render("quadrics_st", &scene, &RenderSettings::default());
    let aqsis = reyes::output::read_image(&shared.join("refs/aqsis/quadrics_st.png")).unwrap();
    let c = compare_images(
        "quadrics_st",
        &frame.image,
        &aqsis,
        Tolerance::new(24.0 / 255.0, 0.015),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    println!("quadrics_st against Aqsis: {c}");
}

/// A sphere around the camera (an environment sphere, common in scenes)
/// covers every pixel, and no piece of it is dropped at the eye plane:
/// its sweep is split before its depth.
#[test]
fn sphere_around_the_camera_covers_the_view() {
    let s = scene(
        "Format 64 48 1\nPixelSamples 2 2\nProjection \"perspective\" \"fov\" 50\nTranslate 0 0 6\n\
         WorldBegin\nSurface \"constant\"\nSphere 40 -40 40 360\nWorldEnd\n",
    );
    let frame = render("environment sphere", &s, &RenderSettings::default());
    let uncovered = frame.image.rgba.chunks(4).filter(|p| p[3] < 0.999).count();
    assert_eq!(uncovered, 0, "{uncovered} pixels uncovered");
    assert_eq!(frame.stats.eye_split_drops, 0, "{}", frame.stats);
}
