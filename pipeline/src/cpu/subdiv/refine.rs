//! One Catmull-Clark refinement step (the rules of OpenSubdiv's Catmark
//! scheme, DeRose, Kass and Truong 1998 for semi-sharp creases).
//!
//! New vertices are numbered: vertex points first (vertex `v` stays `v`),
//! then edge points (`V + e`), then face points (`V + E + f`). Face `f`'s
//! corner `k` (half-edge `h = face_start[f] + k`) becomes the quad child
//! `h` with corners `[vertex point of corner k, edge point of the edge
//! leaving corner k, face point, edge point of the edge arriving at corner
//! k]`, so children keep their parent's orientation and child `h`'s
//! face-vertices are `4h .. 4h + 4`.
//!
//! - Face point: the centroid.
//! - Edge point: `(a + b + f0 + f1) / 4` for a smooth edge, the midpoint
//!   for a sharp (sharpness >= 1) or boundary edge, and for `0 < s < 1` the
//!   blend `s * sharp + (1 - s) * smooth`.
//! - Vertex point, by the number of incident edges with sharpness > 0:
//!   0 or 1 (smooth, dart): `(n - 2)/n V + 1/n² Σ neighbours + 1/n² Σ face
//!   points` (any valence, 2 included); 2 (crease): `3/4 V + 1/8 (a + b)`
//!   of the two crease neighbours; 3 or more, or a vertex sharpness > 0
//!   (corner): `V`. Where the rule after this step (from the decremented
//!   sharpness) differs from the rule before, the two are blended by the
//!   mean sharpness of the features that turn smooth (clamped to 1).
//! - Sharpness: child edges of an edge get `s - 1` ([`CreaseMethod::Normal`])
//!   or the Chaikin average at each end ([`CreaseMethod::Chaikin`]); vertex
//!   sharpness decreases by 1; infinite stays infinite.
//! - Faces: children inherit `hole`, `no_limit` and (mapped) domains.
//! - Primitive variables: constant copied, uniform inherited, varying
//!   refined linearly (midpoints and centroids), vertex with the vertex
//!   rules above, facevarying per face-vertex with the vertex rules where
//!   the values are continuous around a vertex, and along facevarying
//!   boundaries (edges whose two faces disagree at an end, or mesh
//!   boundaries) as infinitely sharp creases. With
//!   `facevaryinginterpolateboundary` >= 1 (the RenderMan default is 1), a
//!   facevarying boundary vertex with a single face in its fan is a corner
//!   (keeps its value); with 0 it follows the crease rule too.

use super::mesh::{Domain, Mesh, Primvar};
use super::topology::{Ring, Topology, NONE};
use crate::subdiv_mesh::{CreaseMethod, Interpolation};
use glam::DVec3;

/// A vertex point as weights on the vertex, its ring neighbours
/// (`dest(ring.out[i])`) and the centroids of its ring faces.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexMask {
    pub center: f64,
    pub edges: Vec<f64>,
    pub faces: Vec<f64>,
}

/// The subdivision rule at a vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    Smooth,
    Dart,
    Crease,
    Corner,
}

/// Classifies a vertex from its sharpness and its edges' sharpness.
pub fn classify(vertex_sharpness: f64, edge_sharpness: &[f64]) -> Rule {
    let sharp = edge_sharpness.iter().filter(|&&s| s > 0.0).count();
    if vertex_sharpness > 0.0 || sharp > 2 {
        Rule::Corner
    } else if sharp == 2 {
        Rule::Crease
    } else if sharp == 1 {
        Rule::Dart
    } else {
        Rule::Smooth
    }
}

fn decrement(s: f64) -> f64 {
    if s.is_infinite() {
        s
    } else {
        (s - 1.0).max(0.0)
    }
}

/// The sharpness of the child of an edge of sharpness `s` at a vertex
/// whose incident edges have sharpness `around` (`s` among them).
pub fn child_edge_sharpness(method: CreaseMethod, s: f64, around: &[f64]) -> f64 {
    if s <= 0.0 || s.is_infinite() {
        return s.max(0.0);
    }
    match method {
        CreaseMethod::Normal => decrement(s),
        CreaseMethod::Chaikin => {
            if s <= 1.0 {
                return 0.0;
            }
            let semi: Vec<f64> = around
                .iter()
                .copied()
                .filter(|&x| x > 0.0 && x.is_finite())
                .collect();
            let mut c = s;
            if semi.len() > 1 {
                let others = (semi.iter().sum::<f64>() - s) / (semi.len() - 1) as f64;
                c = 0.75 * s + 0.25 * others;
            }
            (c - 1.0).max(0.0)
        }
    }
}

impl VertexMask {
    fn corner(n_edges: usize, n_faces: usize) -> VertexMask {
        VertexMask {
            center: 1.0,
            edges: vec![0.0; n_edges],
            faces: vec![0.0; n_faces],
        }
    }

    /// The mask of `rule` at a vertex with `ring`; `sharp` are the
    /// sharpness values of `ring.out`'s edges (the crease rule uses the two
    /// positive ones).
    fn of_rule(rule: Rule, ring: &Ring, sharp: &[f64]) -> VertexMask {
        let (ne, nf) = (ring.out.len(), ring.faces.len());
        let mut m = VertexMask::corner(ne, nf);
        match rule {
            Rule::Corner => {}
            Rule::Crease => {
                m.center = 0.75;
                for (w, &s) in m.edges.iter_mut().zip(sharp) {
                    if s > 0.0 {
                        *w = 0.125;
                    }
                }
            }
            Rule::Smooth | Rule::Dart => {
                if ring.is_boundary() || ne == 0 {
                    // Cannot happen (boundary edges are sharp); keep V.
                    return m;
                }
                let n = ne as f64;
                m.center = (n - 2.0) / n;
                m.edges.iter_mut().for_each(|w| *w = 1.0 / (n * n));
                m.faces.iter_mut().for_each(|w| *w = 1.0 / (n * n));
            }
        }
        m
    }

    fn blend(&self, other: &VertexMask, w: f64) -> VertexMask {
        let mix = |a: f64, b: f64| w * a + (1.0 - w) * b;
        VertexMask {
            center: mix(self.center, other.center),
            edges: self
                .edges
                .iter()
                .zip(&other.edges)
                .map(|(&a, &b)| mix(a, b))
                .collect(),
            faces: self
                .faces
                .iter()
                .zip(&other.faces)
                .map(|(&a, &b)| mix(a, b))
                .collect(),
        }
    }
}

/// The vertex-point mask of vertex `v` and its ring.
pub fn vertex_mask(mesh: &Mesh, v: u32) -> (VertexMask, Ring) {
    let ring = mesh.topology.ring(v);
    let sharp: Vec<f64> = ring
        .out
        .iter()
        .map(|&h| mesh.half_edge_sharpness(h))
        .collect();
    let sv = mesh.vertex_sharpness[v as usize];
    let p_rule = classify(sv, &sharp);
    let parent = VertexMask::of_rule(p_rule, &ring, &sharp);
    if p_rule == Rule::Smooth || p_rule == Rule::Dart {
        return (parent, ring);
    }
    let child_sharp: Vec<f64> = sharp
        .iter()
        .map(|&s| child_edge_sharpness(mesh.options.crease_method, s, &sharp))
        .collect();
    let child_sv = decrement(sv);
    let c_rule = classify(child_sv, &child_sharp);
    if c_rule == p_rule {
        return (parent, ring);
    }
    // The features that go from sharp to smooth in this step.
    let mut sum = 0.0;
    let mut count = 0;
    if sv > 0.0 && child_sv <= 0.0 {
        sum += sv;
        count += 1;
    }
    for (&s, &c) in sharp.iter().zip(&child_sharp) {
        if s > 0.0 && c <= 0.0 {
            sum += s;
            count += 1;
        }
    }
    let w = if count == 0 {
        0.0
    } else {
        (sum / count as f64).min(1.0)
    };
    let child = VertexMask::of_rule(c_rule, &ring, &child_sharp);
    (parent.blend(&child, w), ring)
}

/// Centroids of every face of `data` (`stride` numbers per vertex).
fn centroids(t: &Topology, data: &[f64], stride: usize) -> Vec<f64> {
    let mut out = vec![0.0; t.face_count() * stride];
    for f in 0..t.face_count() {
        let n = t.face_size(f) as f64;
        for v in t.face_vertices(f) {
            for d in 0..stride {
                out[f * stride + d] += data[v as usize * stride + d] / n;
            }
        }
    }
    out
}

/// The precomputed weights of one refinement step.
struct Plan {
    masks: Vec<(VertexMask, Ring)>,
    /// Per edge: the weight of the smooth rule (1 - min(s, 1); 0 on the boundary).
    edge_smooth: Vec<f64>,
}

impl Plan {
    fn new(mesh: &Mesh) -> Plan {
        let t = &mesh.topology;
        let masks = (0..t.vertex_count as u32)
            .map(|v| vertex_mask(mesh, v))
            .collect();
        let edge_smooth = (0..t.edge_count())
            .map(|e| {
                if t.is_boundary_edge(e) {
                    0.0
                } else {
                    1.0 - mesh.edge_sharpness[e].min(1.0)
                }
            })
            .collect();
        Plan { masks, edge_smooth }
    }

    /// Refines vertex-interpolated data (`stride` numbers per vertex).
    fn vertex_data(&self, t: &Topology, data: &[f64], stride: usize) -> Vec<f64> {
        let (nv, ne, nf) = (t.vertex_count, t.edge_count(), t.face_count());
        let cent = centroids(t, data, stride);
        let mut out = vec![0.0; (nv + ne + nf) * stride];
        for v in 0..nv {
            let (m, ring) = &self.masks[v];
            for d in 0..stride {
                let mut x = m.center * data[v * stride + d];
                for (&h, &w) in ring.out.iter().zip(&m.edges) {
                    if w != 0.0 {
                        x += w * data[t.dest(h) as usize * stride + d];
                    }
                }
                for (&f, &w) in ring.faces.iter().zip(&m.faces) {
                    if w != 0.0 {
                        x += w * cent[f as usize * stride + d];
                    }
                }
                out[v * stride + d] = x;
            }
        }
        for e in 0..ne {
            let h = t.edge_half[e];
            let [a, b] = t.edge_vertices(e);
            let ws = self.edge_smooth[e];
            let (f0, f1) = (t.he(h).face, t.he(t.he(h).twin).face);
            for d in 0..stride {
                let mid = 0.5 * (data[a as usize * stride + d] + data[b as usize * stride + d]);
                let mut x = mid;
                if ws > 0.0 {
                    let faces =
                        0.5 * (cent[f0 as usize * stride + d] + cent[f1 as usize * stride + d]);
                    x = (1.0 - ws) * mid + ws * 0.5 * (mid + faces);
                }
                out[(nv + e) * stride + d] = x;
            }
        }
        out[(nv + ne) * stride..].copy_from_slice(&cent);
        out
    }
}

/// Varying data: vertices keep their values, edge points take midpoints,
/// face points centroids.
fn varying_data(t: &Topology, data: &[f64], stride: usize) -> Vec<f64> {
    let mut out = data.to_vec();
    for e in 0..t.edge_count() {
        let [a, b] = t.edge_vertices(e);
        for d in 0..stride {
            out.push(0.5 * (data[a as usize * stride + d] + data[b as usize * stride + d]));
        }
    }
    out.extend(centroids(t, data, stride));
    out
}

/// Facevarying data (per face-vertex = face half-edge).
fn facevarying_data(mesh: &Mesh, plan: &Plan, data: &[f64], stride: usize) -> Vec<f64> {
    let t = &mesh.topology;
    let corners = t.corner_count();
    let val = |h: u32| &data[h as usize * stride..h as usize * stride + stride];
    // Face averages.
    let mut favg = vec![0.0; t.face_count() * stride];
    for f in 0..t.face_count() {
        let n = t.face_size(f) as f64;
        for h in t.face_start[f]..t.face_start[f + 1] {
            for d in 0..stride {
                favg[f * stride + d] += val(h)[d] / n;
            }
        }
    }
    // Whether edge of face half-edge `h` is continuous in the data.
    let continuous = |h: u32| -> bool {
        let g = t.he(h).twin;
        if t.he(g).face == NONE {
            return false;
        }
        val(h) == val(t.he(g).next) && val(t.he(h).next) == val(g)
    };
    let edge_value = |h: u32, out: &mut [f64]| {
        let (a, b) = (val(h), val(t.he(h).next));
        let e = t.he(h).edge as usize;
        let ws = if continuous(h) {
            plan.edge_smooth[e]
        } else {
            0.0
        };
        let (f0, f1) = (t.he(h).face as usize, t.he(t.he(h).twin).face as usize);
        for d in 0..stride {
            let mid = 0.5 * (a[d] + b[d]);
            out[d] = if ws > 0.0 {
                let faces = 0.5 * (favg[f0 * stride + d] + favg[f1 * stride + d]);
                (1.0 - ws) * mid + ws * 0.5 * (mid + faces)
            } else {
                mid
            };
        }
    };
    let vertex_value = |h: u32, out: &mut [f64]| {
        let v = t.he(h).origin;
        let (mask, ring) = &plan.masks[v as usize];
        let nf = ring.faces.len();
        let Some(j) = ring.out.iter().position(|&o| o == h) else {
            out.copy_from_slice(val(h));
            return;
        };
        // Continuity between ring face i - 1 and i (across ring.out[i]).
        let joined = |i: usize| -> bool {
            if i == 0 && ring.is_boundary() || i >= nf {
                return false;
            }
            let prev = ring.out[(i + nf - 1) % nf];
            continuous(ring.out[i]) && val(ring.out[i]) == val(prev)
        };
        let all = !ring.is_boundary() && (0..nf).all(joined);
        if all || mask.center == 1.0 {
            for d in 0..stride {
                let mut x = mask.center * val(h)[d];
                for (i, &w) in mask.edges.iter().enumerate() {
                    if w != 0.0 {
                        // The neighbour's value as seen from face i.
                        x += w * val(t.he(ring.out[i]).next)[d];
                    }
                }
                for (&f, &w) in ring.faces.iter().zip(&mask.faces) {
                    if w != 0.0 {
                        x += w * favg[f as usize * stride + d];
                    }
                }
                out[d] = x;
            }
            return;
        }
        // The fan of faces around h joined by continuous edges.
        let mut first = j;
        while joined(first) {
            first = (first + nf - 1) % nf;
            if first == j {
                break;
            }
        }
        let mut last = j;
        while joined((last + 1) % nf) && (last + 1) % nf != first {
            last = (last + 1) % nf;
        }
        let fan_faces = (last + nf - first) % nf + 1;
        if fan_faces == 1 && mesh.options.facevarying_boundary >= 1 {
            out.copy_from_slice(val(h));
            return;
        }
        let a = val(t.he(ring.out[first]).next);
        let b = val(t.he(ring.out[last]).prev);
        for d in 0..stride {
            out[d] = 0.75 * val(h)[d] + 0.125 * (a[d] + b[d]);
        }
    };
    let mut out = vec![0.0; corners * 4 * stride];
    let mut tmp = vec![0.0; stride];
    for f in 0..t.face_count() {
        for h in t.face_start[f]..t.face_start[f + 1] {
            let base = h as usize * 4 * stride;
            vertex_value(h, &mut tmp);
            out[base..base + stride].copy_from_slice(&tmp);
            edge_value(h, &mut tmp);
            out[base + stride..base + 2 * stride].copy_from_slice(&tmp);
            out[base + 2 * stride..base + 3 * stride]
                .copy_from_slice(&favg[f * stride..f * stride + stride]);
            edge_value(t.he(h).prev, &mut tmp);
            out[base + 3 * stride..base + 4 * stride].copy_from_slice(&tmp);
        }
    }
    out
}

/// One Catmull-Clark step: every face of `mesh` becomes quads.
pub fn refine(mesh: &Mesh) -> Mesh {
    let t = &mesh.topology;
    let (nv, ne, nf) = (t.vertex_count, t.edge_count(), t.face_count());
    let plan = Plan::new(mesh);
    let flat: Vec<f64> = mesh.points.iter().flat_map(|p| p.to_array()).collect();
    let refined = plan.vertex_data(t, &flat, 3);
    let points: Vec<DVec3> = refined
        .chunks_exact(3)
        .map(|c| DVec3::new(c[0], c[1], c[2]))
        .collect();

    // Child faces, one per parent half-edge.
    let corners = t.corner_count();
    let mut face_of = vec![0u32; corners];
    let mut indices = Vec::with_capacity(corners * 4);
    for f in 0..nf {
        for h in t.face_start[f]..t.face_start[f + 1] {
            face_of[h as usize] = f as u32;
            let he = t.he(h);
            indices.extend([
                i64::from(he.origin),
                (nv + he.edge as usize) as i64,
                (nv + ne + f) as i64,
                (nv + t.he(he.prev).edge as usize) as i64,
            ]);
        }
    }
    let topology = Topology::new(nv + ne + nf, &vec![4; corners], &indices)
        .expect("the refinement of a valid mesh is valid");

    // Sharpness.
    let mut edge_sharpness = vec![0.0; topology.edge_count()];
    let around: Vec<Vec<f64>> = plan
        .masks
        .iter()
        .map(|(_, ring)| {
            ring.out
                .iter()
                .map(|&h| mesh.half_edge_sharpness(h))
                .collect()
        })
        .collect();
    let method = mesh.options.crease_method;
    for e in 0..ne {
        let s = mesh.edge_sharpness[e];
        if s <= 0.0 {
            continue;
        }
        let h = t.edge_half[e];
        let [a, b] = t.edge_vertices(e);
        let sa = child_edge_sharpness(method, s, &around[a as usize]);
        let sb = child_edge_sharpness(method, s, &around[b as usize]);
        // Child h's first half-edge runs a → edge point; child next(h)'s
        // last one runs edge point → b.
        let ea = topology.he(4 * h).edge as usize;
        let eb = topology.he(4 * t.he(h).next + 3).edge as usize;
        edge_sharpness[ea] = sa;
        edge_sharpness[eb] = sb;
    }
    let mut vertex_sharpness: Vec<f64> = mesh
        .vertex_sharpness
        .iter()
        .map(|&s| decrement(s))
        .collect();
    vertex_sharpness.resize(nv + ne + nf, 0.0);

    let hole = face_of.iter().map(|&f| mesh.hole[f as usize]).collect();
    let no_limit = face_of.iter().map(|&f| mesh.no_limit[f as usize]).collect();
    let domains: Vec<Domain> = (0..corners)
        .map(|h| {
            let f = face_of[h] as usize;
            let k = h - t.face_start[f] as usize;
            mesh.domains[f].child(h as u32, k)
        })
        .collect();

    let primvars = mesh
        .primvars
        .iter()
        .map(|p| {
            let values = match p.interpolation {
                Interpolation::Constant => p.values.clone(),
                Interpolation::Uniform => face_of
                    .iter()
                    .flat_map(|&f| {
                        p.values[f as usize * p.stride..(f as usize + 1) * p.stride]
                            .iter()
                            .copied()
                    })
                    .collect(),
                Interpolation::Varying => varying_data(t, &p.values, p.stride),
                Interpolation::Vertex => plan.vertex_data(t, &p.values, p.stride),
                Interpolation::FaceVarying => facevarying_data(mesh, &plan, &p.values, p.stride),
            };
            Primvar {
                values,
                ..p.clone()
            }
        })
        .collect();

    Mesh {
        topology,
        points,
        edge_sharpness,
        vertex_sharpness,
        hole,
        no_limit,
        domains,
        primvars,
        options: mesh.options,
        level: mesh.level + 1,
    }
}

/// The points of `refine(mesh)` as weights over `mesh`'s points: row `r`
/// (`mesh.points.len()` numbers from `r * n`) gives refined point `r`.
/// The rules are linear in the points, so these are exact.
pub fn refine_stencils(mesh: &Mesh) -> Vec<f64> {
    let n = mesh.points.len();
    let mut identity = vec![0.0; n * n];
    for i in 0..n {
        identity[i * n + i] = 1.0;
    }
    Plan::new(mesh).vertex_data(&mesh.topology, &identity, n)
}

/// `levels` refinement steps.
pub fn refine_levels(mesh: &Mesh, levels: u32) -> Mesh {
    let mut m = mesh.clone();
    for _ in 0..levels {
        m = refine(&m);
    }
    m
}
