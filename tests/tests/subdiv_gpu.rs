//! The GPU subdivision patch kinds against the f64 reference.
//!
//! - Every grid point the GPU dices on a subdivision surface lies within
//!   1e-5 (relative to the mesh's bounding-box diagonal) of the reference
//!   limit surface (`cpu::subdiv::Surface::eval`) at the same (face, u,
//!   v), and its normal within 1e-3 rad (away from the level-1 mesh's
//!   vertices, where the reference itself is not exact: reported), with
//!   every patch kind in play
//!   (All: Bezier children of splits) and with the tables alone (Only
//!   Border). Scenes: `scenes/subdiv_features.rib` (ours: valence 5 and
//!   64, both boundary modes, semi-sharp and infinite creases, a corner, a
//!   hole, triangles) and, when present, every `../shared/scenes/subdiv`.
//! - The three kind switches render the same surface (All / Init All /
//!   Only Border agree to a few edge pixels).
//! - Pools too small for the table splits re-run the frame to the same
//!   image.
//! - A cube with every edge infinitely sharp renders as the cube: its
//!   silhouette against the analytic one (the hull of the projected
//!   corners), IoU > 0.99.

use reyes_pipeline::cpu::subdiv::{Mesh, Surface};
use reyes_pipeline::{Frame, RenderSettings, Scene, Shading, SubdivKinds};
use reyes_tests::{load_scene, overrides, render, workspace_root};
use std::path::PathBuf;

const MAX_POSITION_ERROR: f64 = 1e-5;
const MAX_NORMAL_ERROR: f64 = 1e-3;
/// Points checked per scene and kind switch (evenly spread over the
/// captured ones): the reference evaluates each from scratch.
const POINTS_CHECKED: usize = 4000;
/// How far (as a fraction of the way to the face centre) the reference
/// normal is taken inside the face where its masks are not exact (f64
/// keeps tangents well at this distance in camera space).
const NUDGE: f64 = 1.0 / (1u64 << 24) as f64;

fn scenes() -> Vec<PathBuf> {
    let mut out = vec![workspace_root().join("scenes/subdiv_features.rib")];
    match reyes_tests::shared_dir() {
        Some(shared) => out.extend(reyes_tests::shared_subdiv_scenes(&shared)),
        None => {
            reyes_tests::print_skip("../shared/scenes/subdiv in the GPU subdivision accuracy test")
        }
    }
    out
}

fn settings(kinds: SubdivKinds, capture: u32) -> RenderSettings {
    RenderSettings {
        // no displacement: the diced points are the surface's
        shading: Shading::Builtin,
        subdiv_kinds: kinds,
        capture_grid_points: capture,
        ..Default::default()
    }
}

fn angle(a: glam::DVec3, b: glam::DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

/// What the captured subdivision points of a frame measured against the
/// reference.
#[derive(Default)]
struct Errors {
    /// Worst position error relative to the mesh's bbox diagonal.
    position: f64,
    /// Worst normal error (rad) away from level-1 vertices, and at them.
    normal: f64,
    vertex_normal: f64,
    checked: usize,
}

fn errors(scene: &Scene, frame: &Frame) -> Errors {
    let surfaces: Vec<(Surface, f64)> = scene
        .subdivision_meshes
        .iter()
        .map(|m| {
            let control = Mesh::from_scene(m).expect("the mesh is valid");
            let (lo, hi) = control.points.iter().fold(
                (glam::DVec3::splat(f64::MAX), glam::DVec3::splat(f64::MIN)),
                |(lo, hi), p| (lo.min(*p), hi.max(*p)),
            );
            (Surface::new(&control), (hi - lo).length())
        })
        .collect();
    let points: Vec<_> = frame
        .grid_points
        .iter()
        .filter(|g| g.subdiv_face.is_some())
        .collect();
    // An even spread, and the points on the edges of base faces (where
    // vertices with their own limit rules sit) up to as many again.
    let step = points.len().div_ceil(POINTS_CHECKED).max(1);
    let on_edge = |x: f32| x == 0.0 || x == 1.0;
    let edges: Vec<_> = points
        .iter()
        .filter(|g| on_edge(g.u) || on_edge(g.v))
        .collect();
    let edge_step = edges.len().div_ceil(POINTS_CHECKED).max(1);
    let mut e = Errors::default();
    for g in points
        .iter()
        .step_by(step)
        .chain(edges.into_iter().step_by(edge_step))
    {
        let [m, face] = g.subdiv_face.expect("filtered");
        let (surface, diagonal) = &surfaces[m as usize];
        let (u, v) = (g.u as f64, g.v as f64);
        let want = surface.eval(face, u, v);
        let got = glam::DVec3::from(g.position.map(f64::from));
        e.position = e.position.max((got - want.position).length() / diagonal);
        e.checked += 1;
        let ng = glam::DVec3::from(g.normal.map(f64::from));
        if ng.length() == 0.0 {
            continue;
        }
        let mut error = angle(want.normal(), ng);
        let at_vertex = [u, v].iter().all(|&x| x == 0.0 || x == 1.0);
        if at_vertex {
            // A level-1 vertex: the reference's limit masks are exact only
            // at smooth vertices, and the limit normal at crease, corner and
            // valence-2 vertices is not settled by a nearby evaluation
            // either (it converges too slowly for f64); reported, not held
            // to the bound.
            e.vertex_normal = e.vertex_normal.max(error);
            continue;
        }
        if error > MAX_NORMAL_ERROR {
            // At other vertices of the refined meshes (corners of deeper
            // patches) the same holds for the masks; just inside the face
            // the evaluation is exact.
            let inside = surface.eval(face, u + (0.5 - u) * NUDGE, v + (0.5 - v) * NUDGE);
            error = error.min(angle(inside.normal(), ng));
        }
        e.normal = e.normal.max(error);
    }
    e
}

#[test]
fn gpu_diced_subdivision_points_lie_on_the_limit_surface() {
    let mut failures = Vec::new();
    for rib in scenes() {
        let name = rib.file_stem().expect("stem").to_string_lossy().to_string();
        let scene = load_scene(&rib, &overrides(None, Some(1)));
        for kinds in [SubdivKinds::All, SubdivKinds::OnlyBorder] {
            let frame = render(&name, &scene, &settings(kinds, 1 << 19));
            let s = &frame.stats;
            let e = errors(&scene, &frame);
            println!(
                "{name} {kinds:?}: {} points, worst position {:.2e} of the bbox, normal {:.2e} rad \
                 (at level-1 vertices {:.2e}; {} table splits, {} to Bezier, {} table grids, {} configurations)",
                e.checked,
                e.position,
                e.normal,
                e.vertex_normal,
                s.table_splits,
                s.table_to_bezier,
                s.table_grids,
                s.subdivision_configs
            );
            assert!(e.checked > 0, "{name}: no subdivision points captured");
            if e.position > MAX_POSITION_ERROR || e.normal > MAX_NORMAL_ERROR {
                failures.push(format!(
                    "{name} {kinds:?}: position {:.2e}, normal {:.2e} rad",
                    e.position, e.normal
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_kind_switches_render_the_same_surface() {
    let scene = load_scene(
        &workspace_root().join("scenes/subdiv_features.rib"),
        &overrides(None, None),
    );
    let coverage = |kinds| {
        let f = render("kinds", &scene, &settings(kinds, 0));
        let s = f.stats.clone();
        (reyes_pipeline::cpu::metrics::alpha_mask(&f.image, 0.5), s)
    };
    let (all, s_all) = coverage(SubdivKinds::All);
    let (init, s_init) = coverage(SubdivKinds::InitAll);
    let (border, s_border) = coverage(SubdivKinds::OnlyBorder);
    let differ = |a: &[bool], b: &[bool]| a.iter().zip(b).filter(|(x, y)| x != y).count();
    let covered = all.iter().filter(|&&c| c).count();
    println!(
        "covered {covered}; Init All differs in {} pixels, Only Border in {}; \
         table splits {} / {} / {}, children to Bezier {} / {} / {}",
        differ(&all, &init),
        differ(&all, &border),
        s_all.table_splits,
        s_init.table_splits,
        s_border.table_splits,
        s_all.table_to_bezier,
        s_init.table_to_bezier,
        s_border.table_to_bezier
    );
    assert!(covered > 1000);
    assert!(differ(&all, &init) * 100 < covered && differ(&all, &border) * 100 < covered);
    // All converts split children; the others never do, and Only Border
    // starts every face as a table patch.
    assert!(s_all.table_to_bezier > 0);
    assert_eq!(s_init.table_to_bezier + s_border.table_to_bezier, 0);
    assert!(s_border.table_splits > s_init.table_splits);
    assert!(s_init.table_splits >= s_all.table_splits);
}

#[test]
fn an_infinitely_sharp_cube_renders_as_a_cube() {
    // Every edge infinitely sharp: the limit surface is the cube itself.
    let src = r#"
Format 160 120 1
PixelSamples 4 4
Projection "perspective" "fov" 40
Translate 0 0 6
Rotate 25 1 0 0
Rotate 35 0 1 0
WorldBegin
Surface "constant"
SubdivisionMesh "catmull-clark" [4 4 4 4 4 4]
  [0 3 2 1  4 5 6 7  0 1 5 4  1 2 6 5  2 3 7 6  3 0 4 7]
  ["crease" "crease" "crease" "crease" "crease" "crease" "crease" "crease" "crease" "crease" "crease" "crease"]
  [2 1 2 1 2 1 2 1 2 1 2 1 2 1 2 1 2 1 2 1 2 1 2 1]
  [0 1 1 2 2 3 3 0 4 5 5 6 6 7 7 4 0 4 1 5 2 6 3 7]
  [10 10 10 10 10 10 10 10 10 10 10 10]
  "P" [-1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 1]
WorldEnd
"#;
    let job = reyes::scene_builder::build(
        &[reyes::scene_builder::RibSource::new("sharp_cube.rib", src)],
        &reyes::scene_builder::BuildOptions::with_overrides(&overrides(None, None)),
    )
    .map(|b| b.job)
    .unwrap_or_else(|e| panic!("{}", e.render(Some(src))));
    let scene = job.scene;
    let frame = render("sharp cube", &scene, &settings(SubdivKinds::All, 0));
    let gpu = reyes_pipeline::cpu::metrics::alpha_mask(&frame.image, 0.5);
    // The analytic silhouette: the convex hull of the projected corners.
    let cam = reyes_pipeline::cpu::camera::Projector::new(&scene.camera);
    let corners: Vec<glam::DVec2> = scene.subdivision_meshes[0]
        .positions
        .iter()
        .map(|p| {
            cam.raster(glam::DVec3::from(p.map(f64::from)))
                .expect("in front")
        })
        .collect();
    let hull = convex_hull(&corners);
    let [w, h] = scene.camera.resolution;
    let analytic: Vec<bool> = (0..(w * h) as usize)
        .map(|i| {
            let p = glam::DVec2::new((i % w as usize) as f64 + 0.5, (i / w as usize) as f64 + 0.5);
            (0..hull.len()).all(|k| {
                let (a, b) = (hull[k], hull[(k + 1) % hull.len()]);
                (b - a).perp_dot(p - a) >= 0.0
            })
        })
        .collect();
    let overlap = reyes_pipeline::cpu::metrics::iou(&gpu, &analytic);
    let differ = reyes_pipeline::cpu::metrics::mask_differences(&gpu, &analytic);
    let covered = analytic.iter().filter(|&&c| c).count();
    println!("sharp cube: IoU {overlap:.5} against the analytic silhouette, {differ} of {covered} pixels differ");
    assert!(overlap > 0.99, "IoU {overlap}");
}

/// The convex hull of `points`, counter-clockwise (Andrew's monotone chain).
fn convex_hull(points: &[glam::DVec2]) -> Vec<glam::DVec2> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let mut hull: Vec<glam::DVec2> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        for &q in &p {
            while hull.len() >= start + 2 {
                let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
                if (b - a).perp_dot(q - a) <= 0.0 {
                    hull.pop();
                } else {
                    break;
                }
            }
            hull.push(q);
        }
        hull.pop();
        if pass == 0 {
            p.reverse();
        }
    }
    hull
}

#[test]
fn full_pools_rerun_to_the_same_image() {
    // Pools far too small for the table splits: the frame re-runs with
    // larger ones and loses nothing.
    let scene = load_scene(
        &workspace_root().join("scenes/subdiv_features.rib"),
        &overrides(None, None),
    );
    for kinds in [SubdivKinds::All, SubdivKinds::OnlyBorder] {
        let roomy = render("roomy pools", &scene, &settings(kinds, 0));
        let tiny = render(
            "tiny pools",
            &scene,
            &RenderSettings {
                pool_capacity: Some([16, 64]),
                ..settings(kinds, 0)
            },
        );
        println!(
            "{kinds:?}: {} re-runs with tiny pools (roomy: {}), {} records {} points",
            tiny.stats.overflow_reruns,
            roomy.stats.overflow_reruns,
            tiny.stats.pool_records,
            tiny.stats.pool_points
        );
        assert!(tiny.stats.overflow_reruns > 0);
        assert_eq!(tiny.stats.micropolygons, roomy.stats.micropolygons);
        assert!(
            tiny.image.rgba == roomy.image.rgba,
            "{kinds:?}: images differ"
        );
    }
}
