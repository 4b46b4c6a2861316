//! Dense triangles of the limit surface: refine uniformly, move every
//! vertex to its limit position, split each drawn quad in two.

use super::limit::limit_positions;
use super::mesh::Mesh;
use super::refine::refine_levels;
use glam::DVec3;

/// Limit-surface triangles.
#[derive(Clone, Debug, PartialEq)]
pub struct Tessellation {
    pub points: Vec<DVec3>,
    /// Counter-clockwise as the faces are.
    pub triangles: Vec<[u32; 3]>,
}

/// Refines `mesh` `levels` times and triangulates the faces that are drawn
/// (not holes, with a limit surface) at their corners' limit positions.
pub fn tessellate(mesh: &Mesh, levels: u32) -> Tessellation {
    let fine = refine_levels(mesh, levels);
    let points = limit_positions(&fine);
    let t = &fine.topology;
    let mut triangles = Vec::new();
    for f in 0..t.face_count() {
        if !fine.renderable(f) {
            continue;
        }
        let v: Vec<u32> = t.face_vertices(f).collect();
        for i in 1..v.len() - 1 {
            triangles.push([v[0], v[i], v[i + 1]]);
        }
    }
    Tessellation { points, triangles }
}
