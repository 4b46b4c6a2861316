//! Limit positions and tangents of mesh vertices.
//!
//! - Smooth and dart vertices (all faces around them quads): Halstead,
//!   Kass and DeRose 1993, `V∞ = (n² V + 4 Σ eᵢ + Σ dᵢ) / (n (n + 5))` over
//!   the edge neighbours `eᵢ` and the quads' opposite corners `dᵢ`; the
//!   tangents `Σ Aₙ cos(2πi/n) eᵢ + Σ (cos(2πi/n) + cos(2π(i+1)/n)) dᵢ` and
//!   the same with sines, `Aₙ = 1 + cos(2π/n) + cos(π/n) √(18 + 2 cos(2π/n))`
//!   (divided by 12, which makes them the parametric derivatives at a
//!   regular vertex). Valence 2 has no such tangents (`A₂ = 0`); there the
//!   tangent plane is taken from the two neighbours and the two opposite
//!   corners.
//! - Crease vertices (two infinitely sharp edges, to `a` and `b`):
//!   `(a + 4V + b) / 6`, the cubic B-spline limit of the crease polygon; the
//!   tangent along the crease and, across it, Biermann, Levin and Zorin
//!   2000 on the side of the crease that holds the given face.
//! - Corner vertices: `V`; tangents along the sharp edges that bound the
//!   side holding the face (or the face's own edges).
//! - Vertices with semi-sharp features or non-quad faces around them are
//!   first refined (locally) until their rule no longer changes; darts
//!   (whose smooth mask is not their limit) are refined 48 times first.
//!
//! Only at regular smooth vertices are `du` and `dv` parametric
//! derivatives; elsewhere they span the tangent plane with `du × dv` along
//! the normal, oriented like the face (`∂P/∂u × ∂P/∂v`).

use super::mesh::Mesh;
use super::refine::{classify, refine, Rule};
use super::topology::{Ring, Topology};
use glam::DVec3;
use std::f64::consts::PI;

/// A point of the limit surface with two tangents.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitPoint {
    pub position: DVec3,
    pub du: DVec3,
    pub dv: DVec3,
}

impl LimitPoint {
    /// `du × dv`, unnormalized.
    pub fn normal(&self) -> DVec3 {
        self.du.cross(self.dv)
    }
}

/// Whether the rule at `v` will not change in later steps: all sharpness
/// at it 0 or infinite, and all faces around it quads.
pub(crate) fn stable(mesh: &Mesh, v: u32, ring: &Ring) -> bool {
    let ok = |s: f64| s <= 0.0 || s.is_infinite();
    ok(mesh.vertex_sharpness[v as usize])
        && ring.out.iter().all(|&h| ok(mesh.half_edge_sharpness(h)))
        && ring
            .faces
            .iter()
            .all(|&f| mesh.topology.face_size(f as usize) == 4)
}

/// Refinement steps after which any sharpness below 10 has decayed.
const MAX_LOCAL_STEPS: u32 = 12;

/// Refinement steps a dart takes before its limit mask: a dart uses the
/// smooth vertex rule but its sharp edge does not, so the smooth limit mask
/// is not its limit; refined, its ring closes in on the limit point (by the
/// subdominant eigenvalue, < 0.7, per step) and the mask's error with it.
const DART_STEPS: u32 = 48;

/// Whether `v`'s rule is the dart's (one sharp edge, smooth vertex rule).
fn is_dart(mesh: &Mesh, v: u32, ring: &Ring) -> bool {
    let sharp: Vec<f64> = ring
        .out
        .iter()
        .map(|&h| mesh.half_edge_sharpness(h))
        .collect();
    classify(mesh.vertex_sharpness[v as usize], &sharp) == Rule::Dart
}

/// The limit of vertex `v`, with tangents for the side of any crease that
/// holds `face` (a face around `v`; `None`: the first face of its ring).
pub fn vertex_limit(mesh: &Mesh, v: u32, face: Option<u32>) -> LimitPoint {
    let ring = mesh.topology.ring(v);
    if ring.faces.is_empty() {
        let p = mesh.points[v as usize];
        return LimitPoint {
            position: p,
            du: DVec3::ZERO,
            dv: DVec3::ZERO,
        };
    }
    if stable(mesh, v, &ring) && !is_dart(mesh, v, &ring) {
        return stable_limit(mesh, v, &ring, face);
    }
    // Refine v's faces until the rule settles; v keeps its index in each
    // refined sub-mesh and `face`'s child at v stands in for `face`.
    let mut face_here = face.unwrap_or(ring.faces[0]);
    let faces = mesh.faces_around([v]);
    let (mut sub, old_of) = mesh.extract(&faces);
    let mut vh = old_of.iter().position(|&o| o == v).expect("v is extracted") as u32;
    face_here = faces.iter().position(|&f| f == face_here).unwrap_or(0) as u32;
    for step in 0..MAX_LOCAL_STEPS + DART_STEPS {
        let fine = refine(&sub);
        // The child of face_here at corner vh.
        let t = &sub.topology;
        let corner = (t.face_start[face_here as usize]..t.face_start[face_here as usize + 1])
            .find(|&h| t.he(h).origin == vh)
            .expect("the face has the vertex");
        let faces = fine.faces_around([vh]);
        let (next, old_of) = fine.extract(&faces);
        vh = old_of
            .iter()
            .position(|&o| o == vh)
            .expect("v is extracted") as u32;
        face_here = faces.iter().position(|&f| f == corner).unwrap_or(0) as u32;
        sub = next;
        let ring = sub.topology.ring(vh);
        if stable(&sub, vh, &ring) && (step >= DART_STEPS || !is_dart(&sub, vh, &ring)) {
            break;
        }
    }
    let ring = sub.topology.ring(vh);
    stable_limit(&sub, vh, &ring, Some(face_here))
}

fn stable_limit(mesh: &Mesh, v: u32, ring: &Ring, face: Option<u32>) -> LimitPoint {
    let t = &mesh.topology;
    let p = |i: u32| mesh.points[i as usize];
    let sharp: Vec<f64> = ring
        .out
        .iter()
        .map(|&h| mesh.half_edge_sharpness(h))
        .collect();
    let j = face
        .and_then(|f| ring.faces.iter().position(|&g| g == f))
        .unwrap_or(0);
    let rule = classify(mesh.vertex_sharpness[v as usize], &sharp);
    let sharp_at: Vec<usize> = (0..sharp.len()).filter(|&i| sharp[i] > 0.0).collect();
    match rule {
        Rule::Smooth | Rule::Dart => smooth_limit(t, &mesh.points, v, ring, j),
        Rule::Crease => {
            let (a, b) = (t.dest(ring.out[sharp_at[0]]), t.dest(ring.out[sharp_at[1]]));
            let position = (p(a) + 4.0 * p(v) + p(b)) / 6.0;
            let (i0, i1) = side(ring, &sharp_at, j);
            let (du, dv) = crease_tangents(t, &mesh.points, v, ring, i0, i1);
            LimitPoint { position, du, dv }
        }
        Rule::Corner => {
            let v_pos = p(v);
            let own = || {
                (
                    p(t.dest(ring.out[j])) - v_pos,
                    p(t.dest(ring.out[(j + 1) % ring.out.len()])) - v_pos,
                )
            };
            let (mut du, mut dv) = own();
            if sharp_at.len() >= 2 {
                let (i0, i1) = side(ring, &sharp_at, j);
                let (a, b) = (
                    p(t.dest(ring.out[i0 % ring.out.len()])) - v_pos,
                    p(t.dest(ring.out[i1 % ring.out.len()])) - v_pos,
                );
                if a.cross(b).length() > 1e-9 * a.length() * b.length() {
                    (du, dv) = (a, b);
                }
            }
            LimitPoint {
                position: v_pos,
                du,
                dv,
            }
        }
    }
}

/// The sharp edges (ring.out indices) bounding the side of the ring that
/// holds ring face `j`: `(i0, i1)` with faces `i0 .. i1` (mod the face
/// count for an interior ring; `i1 == faces.len()` for the boundary's end).
fn side(ring: &Ring, sharp_at: &[usize], j: usize) -> (usize, usize) {
    let nf = ring.faces.len();
    if ring.is_boundary() {
        // The boundary edges 0 and nf are sharp; inner sharp edges split.
        let i0 = sharp_at
            .iter()
            .copied()
            .filter(|&i| i <= j)
            .max()
            .unwrap_or(0);
        let i1 = sharp_at
            .iter()
            .copied()
            .filter(|&i| i > j)
            .min()
            .unwrap_or(nf);
        return (i0, i1);
    }
    // Face j lies between out[j] and out[j + 1].
    let i0 = sharp_at
        .iter()
        .copied()
        .filter(|&i| i <= j)
        .max()
        .unwrap_or_else(|| *sharp_at.iter().max().expect("sharp edges"));
    let i1 = sharp_at
        .iter()
        .copied()
        .filter(|&i| i > j)
        .min()
        .unwrap_or_else(|| sharp_at.iter().min().expect("sharp edges") + nf);
    // Face j before the first sharp edge: the side wraps round.
    if i1 <= i0 {
        (i0, i1 + nf)
    } else {
        (i0, i1)
    }
}

/// Halstead et al.'s limit position and tangents, ring order starting at
/// ring face `j`.
fn smooth_limit(t: &Topology, pts: &[DVec3], v: u32, ring: &Ring, j: usize) -> LimitPoint {
    let n = ring.faces.len();
    let nf = n as f64;
    let p = |i: u32| pts[i as usize];
    let e: Vec<DVec3> = (0..n).map(|i| p(t.dest(ring.out[(j + i) % n]))).collect();
    let d: Vec<DVec3> = (0..n)
        .map(|i| p(t.dest(t.he(ring.out[(j + i) % n]).next)))
        .collect();
    let position = (nf * nf * p(v) + 4.0 * e.iter().sum::<DVec3>() + d.iter().sum::<DVec3>())
        / (nf * (nf + 5.0));
    if n == 2 {
        // Faces [v, e0, d0, e1] and [v, e1, d1, e0].
        let mut du = e[0] - e[1];
        let mut dv = d[0] - d[1];
        let face_normal = (d[0] - p(v)).cross(e[1] - e[0]);
        if du.cross(dv).dot(face_normal) < 0.0 {
            dv = -dv;
        }
        if du.cross(dv).length_squared() == 0.0 {
            (du, dv) = (e[0] - p(v), e[1] - p(v));
        }
        return LimitPoint { position, du, dv };
    }
    let theta = 2.0 * PI / nf;
    let a = 1.0 + theta.cos() + (PI / nf).cos() * (18.0 + 2.0 * theta.cos()).sqrt();
    let mut du = DVec3::ZERO;
    let mut dv = DVec3::ZERO;
    for i in 0..n {
        let (c0, s0) = ((theta * i as f64).cos(), (theta * i as f64).sin());
        let (c1, s1) = (
            (theta * (i + 1) as f64).cos(),
            (theta * (i + 1) as f64).sin(),
        );
        du += a * c0 * e[i] + (c0 + c1) * d[i];
        dv += a * s0 * e[i] + (s0 + s1) * d[i];
    }
    LimitPoint {
        position,
        du: du / 12.0,
        dv: dv / 12.0,
    }
}

/// Tangents at a crease or boundary vertex for the side of faces
/// `i0 .. i1` (ring indices, modulo the face count), between crease
/// neighbours `dest(out[i0])` and `dest(out[i1])`.
fn crease_tangents(
    t: &Topology,
    pts: &[DVec3],
    v: u32,
    ring: &Ring,
    i0: usize,
    i1: usize,
) -> (DVec3, DVec3) {
    let ne = ring.out.len();
    let nf = ring.faces.len();
    let p = |i: u32| pts[i as usize];
    let k = i1 - i0;
    let out = |i: usize| ring.out[if ring.is_boundary() { i } else { i % nf }];
    let edge: Vec<DVec3> = (0..=k).map(|i| p(t.dest(out(i0 + i)))).collect();
    let diag: Vec<DVec3> = (0..k).map(|i| p(t.dest(t.he(out(i0 + i)).next))).collect();
    let _ = ne;
    let vp = p(v);
    let du = edge[0] - edge[k];
    let dv = if k == 1 {
        -4.0 * vp + edge[0] + edge[1] + 2.0 * diag[0]
    } else {
        let kf = k as f64;
        let c = (PI / kf).cos();
        let s = (PI / kf).sin();
        let r = (1.0 + c) / (kf * s * (3.0 + c));
        let mut tv = 4.0 * r * (c - 1.0) * vp;
        tv += -r * (1.0 + 2.0 * c) * (edge[0] + edge[k]);
        for (i, e) in edge.iter().enumerate().take(k).skip(1) {
            tv += 4.0 * (i as f64 * PI / kf).sin() / (kf * (3.0 + c)) * *e;
        }
        for (i, d) in diag.iter().enumerate() {
            let w =
                ((i as f64 * PI / kf).sin() + ((i + 1) as f64 * PI / kf).sin()) / (kf * (3.0 + c));
            tv += w * *d;
        }
        tv
    };
    (du / 6.0, dv)
}

/// Limit positions of every vertex of `mesh`.
pub fn limit_positions(mesh: &Mesh) -> Vec<DVec3> {
    (0..mesh.topology.vertex_count as u32)
        .map(|v| vertex_limit(mesh, v, None).position)
        .collect()
}
