//! Polygons cut into planar patches (`scene_builder/geometry/polygons.rs`):
//! the patches cover exactly the polygon (their areas sum to its
//! shoelace area, holes left out), keep its winding, and carry its
//! corners' data linearly.

use reyes::scene_builder::{build, BuildOptions, RenderJob, RibSource};
use reyes_pipeline::BezierPatch;

fn job(world: &str) -> RenderJob {
    let src = format!("WorldBegin\n{world}\nWorldEnd\n");
    build(
        &[RibSource::new("test.rib", &src)],
        &BuildOptions::default(),
    )
    .map(|b| b.job)
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))))
}

/// The patch's corners u0 v0, u1 v0, u0 v1, u1 v1 (world = camera here).
fn corners(p: &BezierPatch) -> [[f64; 3]; 4] {
    [0, 3, 12, 15].map(|k| p.points[k].map(f64::from))
}

/// Signed area (seen from +z) of a planar patch in the z = 0 plane: half
/// the cross product of its diagonals.
fn area(p: &BezierPatch) -> f64 {
    let [a, b, c, d] = corners(p);
    let (e, f) = ([d[0] - a[0], d[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
    0.5 * (e[0] * f[1] - e[1] * f[0])
}

/// Shoelace area of a loop of (x, y).
fn shoelace(p: &[[f64; 2]]) -> f64 {
    (0..p.len())
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            a[0] * b[1] - a[1] * b[0]
        })
        .sum::<f64>()
        * 0.5
}

fn rib_points(p: &[[f64; 2]]) -> String {
    p.iter().map(|q| format!("{} {} 0 ", q[0], q[1])).collect()
}

#[track_caller]
fn assert_covers(job: &RenderJob, expected: f64, patches: usize) {
    let s = &job.scene;
    assert_eq!(s.patches.len(), patches, "patch count");
    for p in &s.patches {
        // the polygon's winding (counterclockwise from +z here) kept
        assert!(
            area(p) > 0.0,
            "a patch is flipped or empty: {:?}",
            corners(p)
        );
    }
    let total: f64 = s.patches.iter().map(area).sum();
    assert!(
        (total - expected).abs() < 1e-5 * expected,
        "area {total}, expected {expected}"
    );
}

const L_SHAPE: [[f64; 2]; 6] = [
    [0.0, 0.0],
    [3.0, 0.0],
    [3.0, 1.0],
    [1.0, 1.0],
    [1.0, 2.5],
    [0.0, 2.5],
];

#[test]
fn convex_polygons_are_one_patch_or_a_fan_of_quads() {
    let quad = [[0.0, 0.0], [2.0, 0.2], [2.5, 1.5], [-0.5, 1.0]];
    let j = job(&format!("Polygon \"P\" [{}]", rib_points(&quad)));
    assert_covers(&j, shoelace(&quad), 1);
    let hexagon: Vec<[f64; 2]> = (0..6)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 6.0;
            [a.cos(), a.sin()]
        })
        .collect();
    let j = job(&format!("Polygon \"P\" [{}]", rib_points(&hexagon)));
    assert_covers(&j, shoelace(&hexagon), 6);
}

#[test]
fn concave_polygons_and_holes_are_triangulated_exactly() {
    let j = job(&format!("Polygon \"P\" [{}]", rib_points(&L_SHAPE)));
    // 6 vertices: 4 triangles of 3 quads
    assert_covers(&j, shoelace(&L_SHAPE), 12);
    // clockwise input: the same cover, wound the other way
    let mut cw = L_SHAPE;
    cw.reverse();
    let j = job(&format!("Polygon \"P\" [{}]", rib_points(&cw)));
    let total: f64 = j.scene.patches.iter().map(area).sum();
    assert!((total + shoelace(&L_SHAPE)).abs() < 1e-5, "{total}");
    let outer = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];
    let hole = [[1.0, 1.0], [1.0, 3.0], [3.0, 3.0], [3.0, 1.0]];
    let j = job(&format!(
        "GeneralPolygon [4 4] \"P\" [{}{}]",
        rib_points(&outer),
        rib_points(&hole)
    ));
    // a square ring: 8 triangles
    assert_covers(&j, 16.0 - 4.0, 24);
}

#[test]
fn shared_vertices_and_per_class_colours() {
    // two quads sharing an edge, vertex Cs red on the left edge, blue on
    // the right, the shared edge magenta
    let j = job(
        "PointsPolygons [4 4] [0 1 4 3  1 2 5 4] \"P\" [0 0 0  1 0 0  2 0 0  0 1 0  1 1 0  2 1 0] \
         \"vertex color Cs\" [1 0 0  1 0 1  0 0 1  1 0 0  1 0 1  0 0 1]",
    );
    let s = &j.scene;
    assert_eq!(s.patches.len(), 2);
    for p in &s.patches {
        let cs = p.cs.expect("vertex Cs reaches the patch corners");
        for (c, x) in cs.iter().zip(corners(p)) {
            // r = 1 - x / 2 ... piecewise: 1 up to x = 1, then 0; b = x / 2
            let want = if x[0] < 0.5 {
                [1.0, 0.0, 0.0]
            } else if x[0] < 1.5 {
                [1.0, 0.0, 1.0]
            } else {
                [0.0, 0.0, 1.0]
            };
            assert_eq!(*c, want, "corner at {x:?}");
        }
    }
    // uniform Cs: one attributes entry per polygon
    let j = job(
        "PointsPolygons [3 3] [0 1 2  0 2 3] \"P\" [0 0 0  1 0 0  1 1 0  0 1 0] \
         \"uniform color Cs\" [1 0 0  0 0 1]",
    );
    let colours: Vec<[f32; 3]> = j
        .scene
        .patches
        .iter()
        .map(|p| j.scene.attributes[p.attributes as usize].color)
        .collect();
    assert_eq!(
        colours,
        [[1.0, 0.0, 0.0]; 3]
            .into_iter()
            .chain([[0.0, 0.0, 1.0]; 3])
            .collect::<Vec<_>>()
    );
}

#[test]
fn a_triangles_centre_carries_the_mean_of_its_corners() {
    let j = job("Polygon \"P\" [0 0 0  3 0 0  0 3 0] \"varying color Cs\" [1 0 0  0 1 0  0 0 1]");
    let s = &j.scene;
    assert_eq!(s.patches.len(), 3);
    for p in &s.patches {
        let [centre, ..] = corners(p);
        assert!(
            (centre[0] - 1.0).abs() < 1e-6 && (centre[1] - 1.0).abs() < 1e-6,
            "{centre:?}"
        );
        let c = p.cs.unwrap()[0];
        for k in 0..3 {
            assert!((c[k] - 1.0 / 3.0).abs() < 1e-6, "{c:?}");
        }
    }
}

#[test]
fn normals_reach_the_corners_by_the_inverse_transpose() {
    // Scale x by 2: a normal (1, 0, 1) becomes (1/2, 0, 1) (inverse
    // transpose), not (2, 0, 1).
    let j = job("Scale 2 1 1\nPolygon \"P\" [0 0 0  3 0 0  0 3 0] \"N\" [1 0 1  1 0 1  1 0 1]");
    for p in &j.scene.patches {
        for n in p.n.expect("N reaches the patches") {
            let (x, z) = (f64::from(n[0]), f64::from(n[2]));
            assert!((x / z - 0.5).abs() < 1e-6, "{n:?}");
        }
    }
    // without N: the geometric normal (no corner normals)
    let j = job("Polygon \"P\" [0 0 0  3 0 0  0 3 0]");
    assert!(j.scene.patches.iter().all(|p| p.n.is_none()));
}
