use super::eval::{eval_bspline, regular_patch};
use super::mesh::{child_at, CreaseChain, Domain};
use super::refine::{child_edge_sharpness, vertex_mask};
use super::*;
use crate::subdiv_mesh::{CreaseMethod, InterpolateBoundary, Interpolation};
use glam::DVec3;

fn mesh(counts: &[u32], indices: &[i64], points: Vec<DVec3>) -> Mesh {
    Mesh::new(counts, indices, points, &[], &[], &[], Options::default()).unwrap()
}

/// A `n x n` vertex grid with bumpy heights, faces `(i, j)` counter-clockwise.
fn grid(n: usize) -> Mesh {
    let points = (0..n * n)
        .map(|k| {
            let (i, j) = ((k % n) as f64, (k / n) as f64);
            DVec3::new(i, j, (0.7 * i).sin() * (1.3 * j).cos() + 0.1 * i * j)
        })
        .collect();
    let mut indices = Vec::new();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let v = |i: usize, j: usize| (j * n + i) as i64;
            indices.extend([v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    mesh(&vec![4; (n - 1) * (n - 1)], &indices, points)
}

const CUBE_FACES: [i64; 24] = [
    0, 1, 3, 2, 2, 3, 5, 4, 4, 5, 7, 6, 6, 7, 1, 0, 1, 7, 5, 3, 6, 0, 2, 4,
];

/// The cube of cube.rib's topology with corners at ±1.
fn cube_points() -> Vec<DVec3> {
    // cube.rib's points, rotated: vertex i at the signs below.
    [
        [-1., -1., 1.],
        [1., -1., 1.],
        [-1., 1., 1.],
        [1., 1., 1.],
        [-1., 1., -1.],
        [1., 1., -1.],
        [-1., -1., -1.],
        [1., -1., -1.],
    ]
    .map(DVec3::from)
    .to_vec()
}

fn cube() -> Mesh {
    mesh(&[4; 6], &CUBE_FACES, cube_points())
}

fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
    (a - b).abs().max_element() <= tol
}

#[test]
fn regular_grid_is_the_uniform_bspline_surface() {
    let n = 8;
    let control = grid(n);
    let surface = Surface::new(&control);
    let t = &control.topology;
    let mut checked = 0;
    for fj in 1..n - 2 {
        for fi in 1..n - 2 {
            let f = fj * (n - 1) + fi;
            let g: [[DVec3; 4]; 4] = std::array::from_fn(|j| {
                std::array::from_fn(|i| control.points[(fj + j - 1) * n + fi + i - 1])
            });
            for k in 0..4 {
                let h = t.face_start[f] + k as u32;
                for &(u, v) in &[(0.0, 0.0), (0.3, 0.7), (1.0, 0.25), (0.5, 1.0), (0.9, 0.1)] {
                    let (s, tt) = match k {
                        0 => (u / 2.0, v / 2.0),
                        1 => (1.0 - v / 2.0, u / 2.0),
                        2 => (1.0 - u / 2.0, 1.0 - v / 2.0),
                        _ => (v / 2.0, 1.0 - u / 2.0),
                    };
                    let want = eval_bspline(&g, s, tt);
                    let got = surface.eval(h, u, v);
                    assert!(
                        close(got.position, want.position, 1e-12),
                        "face {f} child {k} ({u}, {v}): {} vs {}",
                        got.position,
                        want.position
                    );
                    // Chain rule through the child's frame.
                    let (ds_du, dt_du, ds_dv, dt_dv) = match k {
                        0 => (0.5, 0.0, 0.0, 0.5),
                        1 => (0.0, 0.5, -0.5, 0.0),
                        2 => (-0.5, 0.0, 0.0, -0.5),
                        _ => (0.0, -0.5, 0.5, 0.0),
                    };
                    let du = want.du * ds_du + want.dv * dt_du;
                    let dv = want.du * ds_dv + want.dv * dt_dv;
                    assert!(close(got.du, du, 1e-11), "{} vs {du}", got.du);
                    assert!(close(got.dv, dv, 1e-11), "{} vs {dv}", got.dv);
                    // child_at inverts the frame.
                    let (kk, uu, vv) = child_at(s.min(0.999_999), tt.min(0.999_999));
                    if s < 0.999 && tt < 0.999 && s != 0.5 && tt != 0.5 {
                        assert_eq!(kk, k);
                        assert!((uu - u).abs() < 1e-5 && (vv - v).abs() < 1e-5);
                    }
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 100);
}

#[test]
fn cube_corner_limit_is_half() {
    let c = cube();
    for v in 0..8u32 {
        let l = vertex_limit(&c, v, None);
        // (9 V + 4 Σ e + Σ d) / 24 with Σ e = V, Σ d = -V.
        assert!(
            close(l.position, c.points[v as usize] * 0.5, 1e-15),
            "{}",
            l.position
        );
        // The normal points outwards, along the diagonal.
        let n = l.normal().normalize();
        assert!(close(n, c.points[v as usize].normalize(), 1e-12), "{n}");
    }
    // The limit does not change under refinement, and refined vertices
    // converge to it.
    let mut m = c.clone();
    let mut last = f64::INFINITY;
    for level in 1..=6 {
        m = refine(&m);
        for v in 0..8u32 {
            let l = vertex_limit(&m, v, None);
            assert!(close(l.position, c.points[v as usize] * 0.5, 1e-13));
        }
        let err = (m.points[3] - DVec3::splat(0.5)).length();
        assert!(err < last, "level {level}: {err} >= {last}");
        last = err;
    }
    assert!(last < 1e-3, "{last}");
    // A face centre: the limit of the level-1 face point lies on the axis.
    let m1 = refine(&c);
    let fp = (m1.topology.vertex_count - 6) as u32;
    let l = vertex_limit(&m1, fp, None);
    let axis = m1.points[fp as usize].normalize();
    assert!(l.position.normalize().dot(axis) > 1.0 - 1e-12);
    assert!(l.normal().normalize().dot(axis) > 1.0 - 1e-12);
}

#[test]
fn refinement_keeps_euler_characteristic_and_counts() {
    let pentagon_mix = mesh(
        &[5, 3, 4, 3],
        &[0, 1, 2, 3, 4, 1, 5, 2, 2, 5, 6, 3, 3, 6, 4],
        (0..7)
            .map(|i| DVec3::new(i as f64, (i * i) as f64 * 0.1, 0.0))
            .collect(),
    );
    for (name, m, chi) in [
        ("cube", cube(), 2),
        ("grid", grid(5), 1),
        ("mix", pentagon_mix, 1),
    ] {
        assert_eq!(m.euler_characteristic(), chi, "{name}");
        let mut cur = m;
        for _ in 0..3 {
            let next = refine(&cur);
            let t = &cur.topology;
            assert_eq!(next.topology.face_count(), t.corner_count(), "{name}");
            assert_eq!(
                next.topology.vertex_count,
                t.vertex_count + t.edge_count() + t.face_count()
            );
            assert_eq!(
                next.topology.edge_count(),
                2 * t.edge_count() + t.corner_count()
            );
            assert_eq!(next.euler_characteristic(), chi, "{name}");
            cur = next;
        }
    }
}

#[test]
fn limit_normals_match_finite_differences() {
    // A cube (valence 3) and a valence-5 pole, squashed to break symmetry.
    let mut c = cube();
    for p in &mut c.points {
        *p *= DVec3::new(1.0, 0.6, 1.4);
        p.x += 0.2 * p.y * p.z;
    }
    let surface = Surface::new(&c);
    let t = &surface.level1.topology;
    let delta = 1e-5;
    for h in 0..t.face_count() as u32 {
        // Corner (0, 0) of level-1 face h is a control vertex (valence 3).
        let at = surface.eval(h, 0.0, 0.0);
        let pu = surface.eval(h, delta, 0.0).position - at.position;
        let pv = surface.eval(h, 0.0, delta).position - at.position;
        let fd = pu.cross(pv).normalize();
        let n = at.normal().normalize();
        let angle = fd.dot(n).clamp(-1.0, 1.0).acos();
        assert!(angle < 5e-3, "face {h}: {angle} rad ({fd} vs {n})");
        // Regular interior points: the derivatives are parametric.
        let (u, v) = (0.6, 0.3);
        let p = surface.eval(h, u, v);
        let e = 1e-6;
        let du =
            (surface.eval(h, u + e, v).position - surface.eval(h, u - e, v).position) / (2.0 * e);
        let dv =
            (surface.eval(h, u, v + e).position - surface.eval(h, u, v - e).position) / (2.0 * e);
        assert!(close(p.du, du, 1e-6), "{} vs {du}", p.du);
        assert!(close(p.dv, dv, 1e-6), "{} vs {dv}", p.dv);
    }
}

#[test]
fn infinitely_sharp_cube_edges_are_straight() {
    let creases: Vec<CreaseChain> = (0..6)
        .flat_map(|f| {
            (0..4).map(move |k| CreaseChain {
                vertices: vec![
                    CUBE_FACES[f * 4 + k] as u32,
                    CUBE_FACES[f * 4 + (k + 1) % 4] as u32,
                ],
                sharpness: 10.0,
            })
        })
        .collect();
    let c = Mesh::new(
        &[4; 6],
        &CUBE_FACES,
        cube_points(),
        &creases,
        &[],
        &[],
        Options::default(),
    )
    .unwrap();
    let surface = Surface::new(&c);
    for f in 0..6usize {
        let corners: Vec<DVec3> = (0..4)
            .map(|k| c.points[CUBE_FACES[f * 4 + k] as usize])
            .collect();
        let normal = (corners[1] - corners[0])
            .cross(corners[3] - corners[0])
            .normalize();
        for k in 0..4 {
            let h = (f * 4 + k) as u32;
            let (a, b) = (corners[k], corners[(k + 1) % 4]);
            for i in 0..=16 {
                let u = i as f64 / 16.0;
                // Along the edge: on the segment a → midpoint.
                let p = surface.eval(h, u, 0.0).position;
                let along = (p - a).dot((b - a).normalize());
                let off = (p - a) - along * (b - a).normalize();
                assert!(off.length() < 1e-12, "face {f} corner {k} u {u}: {p}");
                assert!((-1e-12..=1.0 + 1e-12).contains(&along));
                // Anywhere: on the face's plane.
                for j in 0..=4 {
                    let q = surface.eval(h, u, j as f64 / 4.0).position;
                    assert!((q - a).dot(normal).abs() < 1e-12, "{q}");
                }
            }
            assert!(close(surface.eval(h, 0.0, 0.0).position, a, 1e-12));
        }
    }
}

#[test]
fn hole_faces_are_flagged_and_still_shape_neighbours() {
    let holed = Mesh::new(
        &[4; 6],
        &CUBE_FACES,
        cube_points(),
        &[],
        &[],
        &[1],
        Options::default(),
    )
    .unwrap();
    let a = refine_levels(&holed, 2);
    let b = refine_levels(&cube(), 2);
    assert_eq!(a.points, b.points);
    let flagged: Vec<usize> = (0..a.topology.face_count())
        .filter(|&f| a.hole[f])
        .collect();
    assert_eq!(flagged.len(), 16);
    // Level-2 faces of control face 1 are 16..32 (children of its
    // face-vertices 4..8, each with 4 children).
    assert_eq!(flagged, (16..32).collect::<Vec<_>>());
    let tess = tessellate(&holed, 2);
    assert_eq!(tess.triangles.len(), 5 * 16 * 2);
}

#[test]
fn boundary_faces_have_no_limit_without_interpolateboundary() {
    let g = grid(5);
    assert_eq!(g.no_limit.iter().filter(|&&x| x).count(), 12);
    assert!(!g.no_limit[5] && !g.no_limit[6] && !g.no_limit[9] && !g.no_limit[10]);
    let with = |ib| {
        let t = &g.topology;
        let indices: Vec<i64> = (0..t.corner_count() as u32)
            .map(|h| i64::from(t.he(h).origin))
            .collect();
        Mesh::new(
            &[4; 16],
            &indices,
            g.points.clone(),
            &[],
            &[],
            &[],
            Options {
                interpolate_boundary: ib,
                ..Options::default()
            },
        )
        .unwrap()
    };
    let corners = with(InterpolateBoundary::EdgesAndCorners);
    assert!(corners.no_limit.iter().all(|&x| !x));
    assert_eq!(
        corners
            .vertex_sharpness
            .iter()
            .filter(|s| s.is_infinite())
            .count(),
        4
    );
    // The corner of a sharp-corner mesh interpolates its control point;
    // with edges only it follows the boundary curve.
    let l = vertex_limit(&corners, 0, None).position;
    assert!(close(l, g.points[0], 1e-15));
    let edges = with(InterpolateBoundary::EdgesOnly);
    let l = vertex_limit(&edges, 0, None).position;
    let want = (g.points[1] + 4.0 * g.points[0] + g.points[5]) / 6.0;
    assert!(close(l, want, 1e-15));
    // The boundary limit curve of the corner mesh is the B-spline of the
    // boundary polygon with an interpolated end: eval on the boundary.
    let s = Surface::new(&corners);
    let p = s.eval(4, 0.0, 0.0).position; // corner 0 of face 1 = vertex 1
    let want = (g.points[0] + 4.0 * g.points[1] + g.points[2]) / 6.0;
    assert!(close(p, want, 1e-12), "{p} vs {want}");
}

#[test]
fn valence_two_vertices_refine_without_nan() {
    // A pillow: two quads glued along all four edges (every vertex valence 2).
    let pillow = mesh(
        &[4, 4],
        &[0, 1, 2, 3, 3, 2, 1, 0],
        vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.2),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.1),
        ],
    );
    let fine = refine_levels(&pillow, 4);
    assert!(fine.points.iter().all(|p| p.is_finite()));
    let limits = limit_positions(&fine);
    assert!(limits.iter().all(|p| p.is_finite()));
    let s = Surface::new(&pillow);
    for h in 0..8 {
        let p = s.eval(h, 0.0, 0.0);
        assert!(p.position.is_finite() && p.normal().is_finite() && p.normal().length() > 0.0);
        assert!(s.eval(h, 0.3, 0.8).position.is_finite());
    }
}

#[test]
fn semi_sharp_edges_blend_and_decay() {
    let g = grid(5);
    let t = &g.topology;
    let e = super::mesh::edge_map(t)[&(6, 7)] as usize;
    let edge_point = |s: f64| {
        let mut m = g.clone();
        m.edge_sharpness[e] = s;
        refine(&m).points[t.vertex_count + e]
    };
    let (smooth, sharp, half) = (edge_point(0.0), edge_point(1.0), edge_point(0.5));
    assert!(close(sharp, (g.points[6] + g.points[7]) / 2.0, 1e-15));
    assert!(close(half, (smooth + sharp) / 2.0, 1e-15));
    assert!(close(edge_point(3.0), sharp, 1e-15));
    // Sharpness 2.5 → 1.5 → 0.5 → 0 on the child edges.
    let mut m = g.clone();
    m.edge_sharpness[e] = 2.5;
    let mut seen = Vec::new();
    for _ in 0..3 {
        m = refine(&m);
        let mut s: Vec<f64> = m
            .edge_sharpness
            .iter()
            .copied()
            .filter(|&s| s > 0.0 && s.is_finite())
            .collect();
        s.dedup();
        seen.push(s);
    }
    assert_eq!(seen, vec![vec![1.5], vec![0.5], vec![]]);
    // Chaikin averages with the other semi-sharp edges at the vertex.
    assert_eq!(
        child_edge_sharpness(CreaseMethod::Chaikin, 3.0, &[3.0, 1.0, 0.0]),
        1.5
    );
    assert_eq!(
        child_edge_sharpness(CreaseMethod::Normal, 3.0, &[3.0, 1.0, 0.0]),
        2.0
    );
    assert_eq!(
        child_edge_sharpness(CreaseMethod::Chaikin, 0.5, &[0.5, 3.0]),
        0.0
    );
    assert!(child_edge_sharpness(CreaseMethod::Chaikin, f64::INFINITY, &[]).is_infinite());
    // A crease vertex at sharpness 0.5 on both edges: half crease, half smooth.
    let mut m = g.clone();
    let chain = [6u32, 7, 8];
    for w in chain.windows(2) {
        let e = super::mesh::edge_map(t)[&(w[0].min(w[1]), w[0].max(w[1]))] as usize;
        m.edge_sharpness[e] = 0.5;
    }
    let (mask, _) = vertex_mask(&m, 7);
    let (smooth, _) = vertex_mask(&g, 7);
    assert!((mask.center - (0.5 * 0.75 + 0.5 * smooth.center)).abs() < 1e-15);
}

#[test]
fn facevarying_data_follows_vertices_without_seams_and_is_linear_on_seams() {
    let g = grid(5);
    let t = &g.topology;
    // Continuous data: the vertex x, y per face-vertex.
    let fv: Vec<f64> = (0..t.corner_count() as u32)
        .flat_map(|h| {
            let p = g.points[t.he(h).origin as usize];
            [p.x, p.y]
        })
        .collect();
    let vx: Vec<f64> = g.points.iter().flat_map(|p| [p.x, p.y]).collect();
    let mut m = g.clone();
    m.add_primvar(Primvar {
        name: "st".into(),
        interpolation: Interpolation::FaceVarying,
        stride: 2,
        values: fv,
    })
    .unwrap();
    m.add_primvar(Primvar {
        name: "xy".into(),
        interpolation: Interpolation::Vertex,
        stride: 2,
        values: vx,
    })
    .unwrap();
    let r = refine(&refine(&m));
    let (st, xy) = (r.primvar("st").unwrap(), r.primvar("xy").unwrap());
    let rt = &r.topology;
    for h in 0..rt.corner_count() as u32 {
        let v = rt.he(h).origin as usize;
        let f = rt.he(h).face as usize;
        // Interior: the same as vertex data; along the boundary the
        // facevarying boundary is a crease like the mesh boundary.
        if !r.no_limit[f] {
            for d in 0..2 {
                assert!((st.values[h as usize * 2 + d] - xy.values[v * 2 + d]).abs() < 1e-12);
            }
        }
    }
    // Uniform and constant data are inherited.
    let mut m = g.clone();
    m.add_primvar(Primvar {
        name: "Cs".into(),
        interpolation: Interpolation::Uniform,
        stride: 1,
        values: (0..16).map(f64::from).collect(),
    })
    .unwrap();
    let r = refine(&m);
    assert_eq!(r.primvar("Cs").unwrap().values[4 * 5 + 2], 5.0);
}

#[test]
fn topology_errors() {
    let p = |n: usize| vec![DVec3::ZERO; n];
    let err = |counts: &[u32], idx: &[i64], n: usize| {
        Mesh::new(counts, idx, p(n), &[], &[], &[], Options::default()).unwrap_err()
    };
    assert!(matches!(
        err(&[2], &[0, 1], 2),
        MeshError::Topology(TopologyError::TooFewVertices { face: 0, count: 2 })
    ));
    assert!(matches!(
        err(&[3], &[0, 1, 5], 3),
        MeshError::Topology(TopologyError::IndexOutOfRange {
            position: 2,
            index: 5,
            ..
        })
    ));
    assert!(matches!(
        err(&[3], &[0, 1, -1], 3),
        MeshError::Topology(TopologyError::IndexOutOfRange { .. })
    ));
    assert!(matches!(
        err(&[4], &[0, 1, 2, 1], 3),
        MeshError::Topology(TopologyError::RepeatedVertex {
            face: 0,
            vertex: 1,
            position: 3
        })
    ));
    assert!(matches!(
        err(&[3, 3, 3], &[0, 1, 2, 1, 0, 3, 0, 1, 4], 5),
        MeshError::Topology(
            TopologyError::NonManifoldEdge { .. } | TopologyError::InconsistentOrientation { .. }
        )
    ));
    assert!(matches!(
        err(&[3, 3, 3], &[0, 1, 2, 1, 0, 3, 1, 0, 4], 5),
        MeshError::Topology(TopologyError::NonManifoldEdge { a: 0, b: 1, .. })
    ));
    assert!(matches!(
        err(&[3, 3], &[0, 1, 2, 0, 1, 3], 4),
        MeshError::Topology(TopologyError::InconsistentOrientation {
            a: 0,
            b: 1,
            faces: [0, 1]
        })
    ));
    // Two triangles touching at one vertex.
    assert!(matches!(
        err(&[3, 3], &[0, 1, 2, 0, 3, 4], 5),
        MeshError::Topology(TopologyError::NonManifoldVertex { vertex: 0 })
    ));
    assert!(matches!(
        err(&[3], &[0, 1], 3),
        MeshError::Topology(TopologyError::IndexCount {
            expected: 3,
            found: 2
        })
    ));
    let e = Mesh::new(
        &[4],
        &[0, 1, 2, 3],
        p(4),
        &[CreaseChain {
            vertices: vec![0, 2],
            sharpness: 1.0,
        }],
        &[],
        &[],
        Options::default(),
    )
    .unwrap_err();
    assert_eq!(e, MeshError::CreaseNotAnEdge { tag: 0, a: 0, b: 2 });
}

#[test]
fn regular_patch_detection() {
    let g = grid(6);
    // Interior control face 12 (i = 2, j = 2) is regular; boundary ones not.
    assert!(regular_patch(&g, 12).is_some());
    assert!(regular_patch(&g, 0).is_none());
    let l1 = refine(&cube());
    assert!((0..24).all(|f| regular_patch(&l1, f).is_none()));
    let l2 = refine(&l1);
    let regular = (0..96).filter(|&f| regular_patch(&l2, f).is_some()).count();
    // At level 2 each cube face has 16 faces, 4 at corners are irregular.
    assert_eq!(regular, 6 * 12);
    assert_eq!(l2.domains[5].level1_face, 1);
    assert_eq!(Domain::BASE.map(0.25, 0.5), [0.25, 0.5]);
}
