//! The f64 limit-surface coverage of a scene's subdivision meshes (dense
//! uniform refinement, vertices at their limit positions, rasterized at
//! pixel centres): the reference silhouette for subdivision tests.

use reyes_pipeline::cpu::raster::{render_triangles, Coverage};
use reyes_pipeline::cpu::subdiv::{tessellate, Mesh};
use reyes_pipeline::{InterpolateBoundary, Scene};

/// Refinement levels for about 10^5 faces (2 to 5).
pub fn reference_levels(faces: usize) -> u32 {
    let mut l = 0;
    while l < 5 && faces * 4usize.pow(l + 1) <= 160_000 {
        l += 1;
    }
    l.max(2)
}

/// The coverage of every subdivision mesh of `scene`, with
/// `interpolateboundary 2` optionally replaced by 1 (as Aqsis renders it).
pub fn subdiv_coverage(scene: &Scene, sharp_corners: bool) -> Coverage {
    let mut points = Vec::new();
    let mut triangles = Vec::new();
    for sm in &scene.subdivision_meshes {
        let mut sm = sm.clone();
        if sharp_corners && sm.tags.interpolate_boundary == InterpolateBoundary::EdgesOnly {
            sm.tags.interpolate_boundary = InterpolateBoundary::EdgesAndCorners;
        }
        let mesh = Mesh::from_scene(&sm).expect("the builder validated the mesh");
        let t = tessellate(&mesh, reference_levels(mesh.topology.face_count()));
        let base = points.len() as u32;
        points.extend(t.points);
        triangles.extend(t.triangles.iter().map(|tri| tri.map(|i| i + base)));
    }
    render_triangles(&scene.camera, &points, &triangles, false)
}
