//! Subdivision meshes as Bezier patches, on the CPU, until the GPU patch
//! kinds of issue 5 land: feature-adaptive refinement with the f64
//! reference (`cpu::subdiv`). After the first Catmull-Clark step (all
//! quads) every face that is a regular B-spline patch (valence-4 corners,
//! no semi-sharp features; infinitely sharp edges and corners are regular
//! with mirrored points) becomes one bicubic Bezier patch, exactly; the
//! faces that are not are refined again, and so on. Faces still irregular
//! when the refined mesh would exceed a face budget (those touching
//! extraordinary vertices, which never become regular) are drawn as
//! bilinear patches through the limit positions of their corners: exact at
//! the corners, an approximation inside a face 2^-levels of the original.

use crate::cpu::subdiv::eval::regular_patch;
use crate::cpu::subdiv::{refine, vertex_limit, Mesh, MeshError};
use crate::scene::BezierPatch;
use crate::subdiv_mesh::SubdivisionMesh;
use glam::DVec3;

/// Faces a refined level may have before the remaining irregular faces are
/// drawn as limit-point bilinear patches.
pub const DEFAULT_FACE_BUDGET: usize = 1 << 18;

/// Refinement levels at most (a face 2^-10 of its control face is far below
/// any pixel of a sensible camera).
const MAX_LEVELS: u32 = 10;

/// Uniform cubic B-spline to Bezier, per axis: `bezier = M * bspline`.
const BSPLINE_TO_BEZIER: [[f64; 4]; 4] = [
    [1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0, 0.0],
    [0.0, 4.0 / 6.0, 2.0 / 6.0, 0.0],
    [0.0, 2.0 / 6.0, 4.0 / 6.0, 0.0],
    [0.0, 1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0],
];

/// What the conversion produced.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SubdivPatches {
    pub patches: Vec<BezierPatch>,
    /// Per patch: whether it is an exact B-spline patch (else a limit-point
    /// bilinear approximation).
    pub exact: Vec<bool>,
    /// Exact B-spline patches and limit-point bilinear approximations.
    pub regular: usize,
    pub approximated: usize,
    /// Refinement levels used.
    pub levels: u32,
}

/// The Bezier patches of one mesh (attributes from the mesh).
pub fn subdivision_patches(
    mesh: &SubdivisionMesh,
    face_budget: usize,
) -> Result<SubdivPatches, MeshError> {
    let control = Mesh::from_scene(mesh)?;
    let mut level = refine(&control);
    let faces = |m: &Mesh| m.topology.face_count();
    let mut pending: Vec<bool> = (0..faces(&level)).map(|f| level.renderable(f)).collect();
    let mut out = SubdivPatches {
        levels: 1,
        ..Default::default()
    };
    loop {
        for (f, p) in pending.iter_mut().enumerate() {
            if !*p {
                continue;
            }
            if let Some(grid) = regular_patch(&level, f as u32) {
                out.patches
                    .push(bezier_from_bspline(&grid, mesh.attributes));
                out.exact.push(true);
                out.regular += 1;
                *p = false;
            }
        }
        if !pending.iter().any(|&p| p) {
            return Ok(out);
        }
        if faces(&level) * 4 > face_budget || out.levels >= MAX_LEVELS {
            for (f, _) in pending.iter().enumerate().filter(|(_, &p)| p) {
                out.patches
                    .push(limit_bilinear(&level, f as u32, mesh.attributes));
                out.exact.push(false);
                out.approximated += 1;
            }
            return Ok(out);
        }
        let next = refine(&level);
        // Level >= 1 faces are quads, so face f's children are 4f .. 4f+3.
        pending = (0..faces(&next))
            .map(|c| pending[c / 4] && next.renderable(c))
            .collect();
        level = next;
        out.levels += 1;
    }
}

fn to_f32(p: DVec3) -> [f32; 3] {
    [p.x as f32, p.y as f32, p.z as f32]
}

/// The 16 Bezier control points (u fastest) of the uniform B-spline patch
/// `grid[j][i]` (i along u): the exact conversion `M G Mᵀ`.
pub fn bezier_points(grid: &[[DVec3; 4]; 4]) -> [DVec3; 16] {
    let m = &BSPLINE_TO_BEZIER;
    let mut rows = [[DVec3::ZERO; 4]; 4];
    for j in 0..4 {
        for a in 0..4 {
            rows[j][a] = (0..4).map(|i| m[a][i] * grid[j][i]).sum();
        }
    }
    std::array::from_fn(|k| {
        let (a, b) = (k % 4, k / 4);
        (0..4).map(|j| m[b][j] * rows[j][a]).sum()
    })
}

/// `grid[j][i]` (i along u) of a uniform B-spline patch as a Bezier patch.
fn bezier_from_bspline(grid: &[[DVec3; 4]; 4], attributes: u32) -> BezierPatch {
    BezierPatch {
        points: bezier_points(grid).map(to_f32),
        attributes,
        uv: [0.0, 1.0, 0.0, 1.0],
        st: None,
    }
}

/// A quad face as the bilinear patch through its corners' limit positions,
/// degree-elevated to bicubic Bezier. Corners (0,0), (1,0), (1,1), (0,1)
/// are the face's corners 0..3.
fn limit_bilinear(mesh: &Mesh, f: u32, attributes: u32) -> BezierPatch {
    let c: Vec<DVec3> = mesh
        .topology
        .face_vertices(f as usize)
        .map(|v| vertex_limit(mesh, v, Some(f)).position)
        .collect();
    let mut points = [[0.0f32; 3]; 16];
    for j in 0..4 {
        for i in 0..4 {
            let (u, v) = (i as f64 / 3.0, j as f64 / 3.0);
            let p = c[0] * (1.0 - u) * (1.0 - v)
                + c[1] * u * (1.0 - v)
                + c[2] * u * v
                + c[3] * (1.0 - u) * v;
            points[j * 4 + i] = to_f32(p);
        }
    }
    BezierPatch {
        points,
        attributes,
        uv: [0.0, 1.0, 0.0, 1.0],
        st: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::bezier::Patch;
    use crate::cpu::subdiv::eval::eval_bspline;
    use crate::subdiv_mesh::*;

    fn mesh(
        counts: Vec<u32>,
        indices: Vec<u32>,
        positions: Vec<[f32; 3]>,
        boundary: InterpolateBoundary,
    ) -> SubdivisionMesh {
        SubdivisionMesh {
            face_vertex_counts: counts,
            vertex_indices: indices,
            positions,
            tags: SubdivTags {
                interpolate_boundary: boundary,
                ..Default::default()
            },
            st: None,
            color: None,
            attributes: 0,
        }
    }

    #[test]
    fn bspline_to_bezier_is_exact() {
        let mut grid = [[DVec3::ZERO; 4]; 4];
        for (j, row) in grid.iter_mut().enumerate() {
            for (i, p) in row.iter_mut().enumerate() {
                *p = DVec3::new(
                    i as f64 + 0.3 * (j * i) as f64,
                    j as f64,
                    ((i * 7 + j * 3) % 5) as f64 * 0.2,
                );
            }
        }
        let b = Patch::from_f32(&bezier_from_bspline(&grid, 0).points);
        for (u, v) in [(0.0, 0.0), (0.25, 0.5), (1.0, 0.75), (0.6, 1.0)] {
            let want = eval_bspline(&grid, u, v).position;
            assert!((b.eval(u, v) - want).length() < 1e-5, "({u}, {v})");
        }
    }

    #[test]
    fn a_regular_grid_converts_without_approximation_and_a_cube_closes() {
        // 5x5 vertices, 4x4 quads, boundary interpolated: all regular after refinement
        // except the boundary corners, which are sharp corners (regular with mirroring).
        let mut positions = Vec::new();
        for j in 0..5 {
            for i in 0..5 {
                positions.push([i as f32, j as f32, 3.0 + 0.1 * ((i * j) % 3) as f32]);
            }
        }
        let mut indices = Vec::new();
        for j in 0..4 {
            for i in 0..4 {
                let v = j * 5 + i;
                indices.extend_from_slice(&[v, v + 1, v + 6, v + 5]);
            }
        }
        let grid = mesh(
            vec![4; 16],
            indices,
            positions,
            InterpolateBoundary::EdgesAndCorners,
        );
        let out = subdivision_patches(&grid, DEFAULT_FACE_BUDGET).unwrap();
        assert_eq!(out.approximated, 0, "{out:?}");
        assert_eq!(out.regular, 64);

        let p = [
            [-1.0, -1.0, 4.0],
            [1.0, -1.0, 4.0],
            [1.0, 1.0, 4.0],
            [-1.0, 1.0, 4.0],
            [-1.0, -1.0, 6.0],
            [1.0, -1.0, 6.0],
            [1.0, 1.0, 6.0],
            [-1.0, 1.0, 6.0],
        ];
        let faces = vec![
            0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7,
        ];
        let cube = mesh(vec![4; 6], faces, p.to_vec(), InterpolateBoundary::None);
        let out = subdivision_patches(&cube, 4096).unwrap();
        // 8 valence-3 corners never become regular: 3 faces each at the last level
        assert_eq!(out.approximated, 24, "{out:?}");
        assert!(out.regular > 0);
        for patch in &out.patches {
            assert!(patch.points.iter().flatten().all(|c| c.is_finite()));
        }
    }
}
