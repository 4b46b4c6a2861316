//! A quad face's 1-ring as a small mesh of its own, in a canonical order,
//! and the key that says when two such cut-outs subdivide alike.
//!
//! The 1-ring (every face sharing a vertex with the face) is all that the
//! face's limit surface and its children's 1-rings depend on: child rings
//! need only the vertex points of the face's corners, the edge points of
//! the edges at its corners and the face points of the ring's faces. So a
//! cut-out keeps the sharpness of the edges at the inner corners and the
//! corner sharpness of the inner corners, and forgets the tags of the
//! outer edges and vertices (which change no point the face needs); two
//! cut-outs with the same faces in the same order and the same kept tags
//! have the same tables.

use crate::cpu::subdiv::Mesh;

/// A face's 1-ring cut out of a mesh: the inner face is face 0 with its
/// corners as vertices 0..3 in face order; then the ring's faces around
/// corner 0, 1, 2, 3 in rotation order from the inner face.
pub struct Local {
    pub mesh: Mesh,
    /// Per local vertex, the vertex of the mesh it was cut from.
    pub source: Vec<u32>,
}

/// Faces that share a vertex with quad `f`, `f` first, then each corner's
/// fan from `f` on (a boundary fan in its own order), each face once.
fn ring_faces(mesh: &Mesh, f: u32) -> Vec<u32> {
    let t = &mesh.topology;
    let mut faces = vec![f];
    for v in t.face_vertices(f as usize) {
        let fan = t.ring(v).faces;
        let start = if t.is_boundary_vertex(v) {
            0
        } else {
            fan.iter().position(|&g| g == f).unwrap_or(0)
        };
        for k in 0..fan.len() {
            let g = fan[(start + k) % fan.len()];
            if !faces.contains(&g) {
                faces.push(g);
            }
        }
    }
    faces
}

/// The canonical 1-ring cut-out of quad `f` of `mesh` (a refined mesh: all
/// quads), with the tags that cannot matter cleared.
pub fn cut_out(mesh: &Mesh, f: u32) -> Local {
    let faces = ring_faces(mesh, f);
    let (mut local, source) = mesh.extract(&faces);
    let inner = |v: u32| v < 4;
    let t = &local.topology;
    for e in 0..t.edge_count() {
        let [a, b] = t.edge_vertices(e);
        if !t.is_boundary_edge(e) && !inner(a) && !inner(b) {
            local.edge_sharpness[e] = 0.0;
        }
    }
    for s in local.vertex_sharpness.iter_mut().skip(4) {
        *s = 0.0;
    }
    local.hole.iter_mut().for_each(|h| *h = false);
    local.no_limit.iter_mut().for_each(|h| *h = false);
    Local {
        mesh: local,
        source,
    }
}

/// What identifies a cut-out's subdivision: its faces, the kept
/// sharpness and the scheme options.
pub fn key(local: &Mesh) -> Vec<u64> {
    let t = &local.topology;
    let mut k = vec![t.vertex_count as u64, t.face_count() as u64];
    for f in 0..t.face_count() {
        k.push(t.face_size(f) as u64);
        k.extend(t.face_vertices(f).map(u64::from));
    }
    k.extend(local.edge_sharpness.iter().map(|s| s.to_bits()));
    k.extend(local.vertex_sharpness.iter().take(4).map(|s| s.to_bits()));
    let o = local.options;
    k.push(o.interpolate_boundary as u64);
    k.push(o.crease_method as u64);
    k.push(o.facevarying_boundary as u64);
    k
}
