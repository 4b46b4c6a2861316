//! Exact evaluation of the limit surface at a point (face, u, v) of the
//! once-refined mesh.
//!
//! The 1-ring of the face (every face sharing a vertex with it) is cut out
//! and refined; the child holding the point and its own 1-ring are cut out
//! again, and so on, until the face holding the point is a regular patch:
//! a quad whose corners are regular (interior, valence 4, smooth), or, next
//! to infinitely sharp edges and boundaries, regular crease vertices
//! (valence 4 with the two sharp edges opposite, or valence 3 on the
//! boundary) and infinitely sharp corners of the face alone. Such a patch
//! is a uniform bicubic B-spline over its 4x4 points, with the points
//! beyond a sharp edge mirrored (`2 P₁ - P₂`) so that the edge is the
//! cubic B-spline of its polygon. A point at an irregular corner takes the
//! vertex's limit (see [`super::limit`]). The 1-ring of a face is enough to
//! refine its children's 1-rings exactly, so the cut-outs lose nothing.

use super::limit::{vertex_limit, LimitPoint};
use super::mesh::{child_at, Mesh};
use super::refine::refine;
use super::topology::NONE;
use glam::DVec3;

/// Steps after which a point is taken as its sub-face's nearest corner
/// (2⁻⁴⁸ of the face: far below f32).
const MAX_DEPTH: u32 = 48;

/// The uniform cubic B-spline basis at `t` and its derivative.
pub fn bspline(t: f64) -> ([f64; 4], [f64; 4]) {
    let s = 1.0 - t;
    (
        [
            s * s * s / 6.0,
            (3.0 * t * t * t - 6.0 * t * t + 4.0) / 6.0,
            (-3.0 * t * t * t + 3.0 * t * t + 3.0 * t + 1.0) / 6.0,
            t * t * t / 6.0,
        ],
        [
            -s * s / 2.0,
            (3.0 * t * t - 4.0 * t) / 2.0,
            (-3.0 * t * t + 2.0 * t + 1.0) / 2.0,
            t * t / 2.0,
        ],
    )
}

/// Evaluates a uniform bicubic B-spline patch `grid[j][i]` (i along u) at
/// `(u, v)`.
pub fn eval_bspline(grid: &[[DVec3; 4]; 4], u: f64, v: f64) -> LimitPoint {
    let (bu, du) = bspline(u);
    let (bv, dv) = bspline(v);
    let mut out = LimitPoint {
        position: DVec3::ZERO,
        du: DVec3::ZERO,
        dv: DVec3::ZERO,
    };
    for j in 0..4 {
        for i in 0..4 {
            let p = grid[j][i];
            out.position += bu[i] * bv[j] * p;
            out.du += du[i] * bv[j] * p;
            out.dv += bu[i] * dv[j] * p;
        }
    }
    out
}

/// Grid positions of a quad's corners and the direction of its edge `i`
/// (corner `i` → `i + 1`) in the 4x4 patch grid, `(x, y)` = `(u, v)` index.
const CORNER_AT: [(i32, i32); 4] = [(1, 1), (2, 1), (2, 2), (1, 2)];
const ALONG: [(i32, i32); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];

/// The 4x4 B-spline points of face `f` if it is a regular patch.
pub fn regular_patch(mesh: &Mesh, f: u32) -> Option<[[DVec3; 4]; 4]> {
    let t = &mesh.topology;
    if t.face_size(f as usize) != 4 {
        return None;
    }
    let start = t.face_start[f as usize];
    let h: [u32; 4] = std::array::from_fn(|i| start + i as u32);
    let stable = |s: f64| s <= 0.0 || s.is_infinite();
    let side_sharp: [bool; 4] = std::array::from_fn(|i| mesh.half_edge_sharpness(h[i]) > 0.0);
    for i in 0..4 {
        if !stable(mesh.half_edge_sharpness(h[i])) {
            return None;
        }
        let v = t.he(h[i]).origin;
        let sv = mesh.vertex_sharpness[v as usize];
        if !stable(sv) {
            return None;
        }
        let ring = t.ring(v);
        let sharp: Vec<f64> = ring
            .out
            .iter()
            .map(|&o| mesh.half_edge_sharpness(o))
            .collect();
        if !sharp.iter().all(|&s| stable(s)) {
            return None;
        }
        let n_sharp = sharp.iter().filter(|&&s| s > 0.0).count();
        if ring.faces.iter().any(|&g| t.face_size(g as usize) != 4) {
            return None;
        }
        let (s_out, s_in) = (side_sharp[i], side_sharp[(i + 3) % 4]);
        let ok = match (s_out, s_in) {
            (false, false) => {
                !ring.is_boundary() && ring.valence() == 4 && n_sharp == 0 && sv == 0.0
            }
            (true, true) => sv > 0.0 || n_sharp >= 3,
            _ => {
                sv == 0.0
                    && n_sharp == 2
                    && if ring.is_boundary() {
                        ring.faces.len() == 2
                    } else {
                        ring.valence() == 4 && {
                            let at: Vec<usize> = (0..4).filter(|&k| sharp[k] > 0.0).collect();
                            at[1] - at[0] == 2
                        }
                    }
            }
        };
        if !ok {
            return None;
        }
    }
    let mut grid: [[Option<DVec3>; 4]; 4] = [[None; 4]; 4];
    let put = |g: &mut [[Option<DVec3>; 4]; 4], (x, y): (i32, i32), p: DVec3| {
        g[y as usize][x as usize] = Some(p);
    };
    let p = |v: u32| mesh.points[v as usize];
    let add = |a: (i32, i32), b: (i32, i32)| (a.0 + b.0, a.1 + b.1);
    let sub = |a: (i32, i32), b: (i32, i32)| (a.0 - b.0, a.1 - b.1);
    let inward = |i: usize| {
        let a = ALONG[(i + 3) % 4];
        (-a.0, -a.1)
    };
    for i in 0..4 {
        put(&mut grid, CORNER_AT[i], p(t.he(h[i]).origin));
    }
    // The two points beyond each smooth side.
    for i in 0..4 {
        if side_sharp[i] {
            continue;
        }
        let g = t.he(h[i]).twin;
        if t.he(g).face == NONE {
            return None;
        }
        let a = t.dest(t.he(g).next);
        let b = t.dest(t.he(t.he(g).next).next);
        put(&mut grid, sub(CORNER_AT[i], inward(i)), p(a));
        put(&mut grid, sub(CORNER_AT[(i + 1) % 4], inward(i)), p(b));
    }
    let get = |g: &[[Option<DVec3>; 4]; 4], (x, y): (i32, i32)| g[y as usize][x as usize];
    // Mirrored points beyond sharp sides.
    for i in 0..4 {
        if !side_sharp[i] {
            continue;
        }
        for c in [CORNER_AT[i], CORNER_AT[(i + 1) % 4]] {
            let (q0, q1) = (get(&grid, c)?, get(&grid, add(c, inward(i)))?);
            put(&mut grid, sub(c, inward(i)), 2.0 * q0 - q1);
        }
    }
    // The four outer corners.
    for i in 0..4 {
        let w = sub(sub(CORNER_AT[i], inward(i)), ALONG[i]);
        let value = if side_sharp[i] {
            let a = add(w, inward(i));
            2.0 * get(&grid, a)? - get(&grid, add(a, inward(i)))?
        } else if side_sharp[(i + 3) % 4] {
            let a = add(w, ALONG[i]);
            2.0 * get(&grid, a)? - get(&grid, add(a, ALONG[i]))?
        } else {
            // Around corner i: across side i to the vertex beyond, then
            // the face past that edge.
            let e1 = t.he(t.he(h[i]).twin).next;
            let d = t.he(e1).twin;
            if t.he(d).face == NONE {
                return None;
            }
            p(t.dest(t.he(t.he(d).next).next))
        };
        put(&mut grid, w, value);
    }
    let mut out = [[DVec3::ZERO; 4]; 4];
    for j in 0..4 {
        for i in 0..4 {
            out[j][i] = grid[j][i]?;
        }
    }
    Some(out)
}

/// The limit surface of a mesh, evaluated at points of its once-refined
/// mesh's faces.
#[derive(Clone, Debug)]
pub struct Surface {
    /// The control mesh refined once: all quads, face `h` the child of the
    /// control face-vertex `h`.
    pub level1: Mesh,
}

impl Surface {
    pub fn new(control: &Mesh) -> Surface {
        let level1 = if control.level == 0 {
            refine(control)
        } else {
            control.clone()
        };
        Surface { level1 }
    }

    /// The limit point at `(u, v)` of level-1 face `face` (see the module
    /// docs of [`super`] for the parameterization). `du` and `dv` are
    /// `∂P/∂u` and `∂P/∂v` where the point lies in a regular patch; at an
    /// irregular vertex they only span the tangent plane (see
    /// [`super::limit`]).
    pub fn eval(&self, face: u32, u: f64, v: f64) -> LimitPoint {
        let (u, v) = (u.clamp(0.0, 1.0), v.clamp(0.0, 1.0));
        let faces = self
            .level1
            .faces_around(self.level1.topology.face_vertices(face as usize));
        let (mut mesh, _) = self.level1.extract(&faces);
        let mut f = faces
            .iter()
            .position(|&g| g == face)
            .expect("face is extracted") as u32;
        let (mut s, mut t) = (u, v);
        for depth in 0..=MAX_DEPTH {
            if let Some(grid) = regular_patch(&mesh, f) {
                let local = eval_bspline(&grid, s, t);
                return to_level1(&mesh, f, local);
            }
            let corner = match (s, t) {
                (0.0, 0.0) => Some(0),
                (1.0, 0.0) => Some(1),
                (1.0, 1.0) => Some(2),
                (0.0, 1.0) => Some(3),
                _ if depth == MAX_DEPTH => Some(child_at(s, t).0),
                _ => None,
            };
            if let Some(c) = corner {
                let h = mesh.topology.face_start[f as usize] + c as u32;
                let vtx = mesh.topology.he(h).origin;
                return vertex_limit(&mesh, vtx, Some(f));
            }
            let fine = refine(&mesh);
            let (k, cs, ct) = child_at(s, t);
            let child = mesh.topology.face_start[f as usize] + k as u32;
            let faces = fine.faces_around(fine.topology.face_vertices(child as usize));
            let (next, _) = fine.extract(&faces);
            f = faces
                .iter()
                .position(|&g| g == child)
                .expect("child is extracted") as u32;
            mesh = next;
            (s, t) = (cs, ct);
        }
        unreachable!("the last depth returns")
    }
}

/// Derivatives with respect to the sub-face's (s, t) → the level-1 face's
/// (u, v).
fn to_level1(mesh: &Mesh, f: u32, local: LimitPoint) -> LimitPoint {
    let d = mesh.domains[f as usize];
    // (u, v) = origin + s du + t dv: ∂/∂s = du.x ∂/∂u + du.y ∂/∂v, etc.
    let (a, b, c, e) = (d.du[0], d.dv[0], d.du[1], d.dv[1]);
    let det = a * e - b * c;
    // [∂/∂u ∂/∂v] = [∂/∂s ∂/∂t] · J⁻¹, J = [[a, b], [c, e]].
    let du = (local.du * e - local.dv * c) / det;
    let dv = (-local.du * b + local.dv * a) / det;
    LimitPoint {
        position: local.position,
        du,
        dv,
    }
}
