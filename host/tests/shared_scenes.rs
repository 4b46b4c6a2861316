//! The test scenes in `../shared/scenes` (beside the workspace, present in
//! CI, absent in a fresh clone: then each test prints a SKIP line).

use reyes::scene_builder::{build, BuildOptions, Overrides, RenderJob, RibSource};
use reyes_pipeline::{Light, Projection, Surface};
use std::io::Write;
use std::path::PathBuf;

fn load(rel: &str) -> Option<(RenderJob, String)> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/scenes")
        .join(rel);
    let Ok(src) = std::fs::read_to_string(&path) else {
        // Straight to stderr: libtest captures `println!` of passing tests.
        let _ = writeln!(
            std::io::stderr(),
            "SKIP: ../shared not found ({} is missing)",
            path.display()
        );
        return None;
    };
    match build(
        &[RibSource::new(rel, &src)],
        &BuildOptions::with_overrides(&Overrides::default()),
    )
    .map(|b| b.job)
    {
        Ok(job) => Some((job, src)),
        Err(e) => panic!("{rel} does not build:\n{}", e.render(Some(&src))),
    }
}

#[test]
fn uteapot_builds_32_patches() {
    let Some((job, _)) = load("bezier/uteapot.rib") else {
        return;
    };
    let s = &job.scene;
    assert_eq!(s.patches.len(), 32);
    assert_eq!(s.camera.resolution, [640, 400]);
    assert_eq!(s.camera.pixel_samples, [2, 2]);
    assert_eq!(
        s.camera.projection,
        Projection::Perspective { fov_degrees: 25.0 }
    );
    assert_eq!(s.camera.screen_window, [-1.6, 1.6, -1.0, 1.0]);
    assert_eq!(job.display_name.as_deref(), Some("uteapot.tif"));
    assert_eq!(job.display_mode, "rgb");
    // An ambient and three distant lights, all on for every patch.
    assert_eq!(s.lights.len(), 4);
    assert!(matches!(s.lights[0], Light::Ambient { .. }));
    assert!(s.attributes.iter().all(|a| a.lights == [0, 1, 2, 3]));
    // The later Surface "wood2" wins: built-in defaultsurface, and the
    // standard library's RSL wood2 for every patch.
    assert!(s
        .attributes
        .iter()
        .all(|a| a.surface == Surface::DefaultSurface));
    assert_eq!(s.attributes.len(), 1);
    assert_eq!(s.attributes[0].color, [1.0, 0.5, 0.3]);
    let wood2 = s.attributes[0].surface_shader.expect("an RSL surface");
    let code = s.shaders.instances[wood2 as usize].code;
    assert_eq!(s.shaders.shaders[code as usize].name, "wood2");
    // `set -x`: one warning, located (wood2 is in the standard library).
    let w: Vec<String> = job.warnings.iter().map(|w| w.to_string()).collect();
    assert_eq!(w.len(), 1, "{w:#?}");
    assert!(
        w[0].starts_with("bezier/uteapot.rib:1:1: warning: unknown request `set`"),
        "{}",
        w[0]
    );
    // The teapot sits in front of the camera, about 400 units away.
    for p in &s.patches {
        for q in p.points {
            assert!(q[2] > 200.0 && q[2] < 600.0, "{q:?}");
        }
    }
}

#[test]
fn dragonhead_builds_1236_patches() {
    let Some((job, _)) = load("bezier/dragonhead.rib") else {
        return;
    };
    let s = &job.scene;
    assert_eq!(s.patches.len(), 1236);
    assert_eq!(s.lights.len(), 4);
    assert_eq!(
        s.camera.projection,
        Projection::Perspective { fov_degrees: 45.0 }
    );
    assert_eq!(job.display_name.as_deref(), Some("dragonhead.tiff"));
    assert_eq!(job.display_mode, "rgba");
    assert!(job.warnings.is_empty(), "{:?}", job.warnings);
    assert!(s
        .attributes
        .iter()
        .all(|a| matches!(a.surface, Surface::Plastic { .. })));
    // Lights before WorldBegin are in the camera space of `Translate 0 0 4`.
    let Light::Distant { from, .. } = s.lights[1] else {
        panic!("{:?}", s.lights[1])
    };
    assert_eq!(from, [-1000.0, 500.0, 1004.0]);
}

#[test]
fn subdiv_scenes_build() {
    use reyes_pipeline::{CreaseMethod, InterpolateBoundary, Interpolation};
    let names = [
        "chaikin0",
        "cube",
        "cube_corner0",
        "cube_creases1",
        "cubes_semisharp",
        "edgecorner",
        "fvar_bound0",
        "helmet",
        "hole_test1",
        "pawn",
        "pole8",
        "single_crease",
        "tent_creases0",
        "torus",
        "val2_interior",
        "xord_interior",
    ];
    for name in names {
        let Some((job, _)) = load(&format!("subdiv/{name}.rib")) else {
            return;
        };
        assert_eq!(job.scene.subdivision_meshes.len(), 1, "{name}");
        assert!(job.scene.patches.is_empty(), "{name}");
        let m = &job.scene.subdivision_meshes[0];
        match name {
            "cube" => {
                assert_eq!(
                    (m.face_count(), m.positions.len(), m.face_vertex_count()),
                    (6, 8, 24)
                );
                let st = m.st.as_ref().expect("st");
                assert_eq!(
                    (st.interpolation, st.values.len()),
                    (Interpolation::FaceVarying, 24)
                );
                assert_eq!(m.tags.interpolate_boundary, InterpolateBoundary::None);
                // In front of the camera, about 4.5 away.
                assert!(m.positions.iter().all(|p| p[2] > 2.5 && p[2] < 6.5));
            }
            "chaikin0" => assert_eq!(m.tags.crease_method, CreaseMethod::Chaikin),
            "hole_test1" => assert_eq!(m.tags.holes, vec![1]),
            "edgecorner" => {
                assert_eq!(m.tags.interpolate_boundary, InterpolateBoundary::EdgesOnly)
            }
            "cubes_semisharp" => {
                assert_eq!(
                    m.tags.interpolate_boundary,
                    InterpolateBoundary::EdgesAndCorners
                );
                assert_eq!(m.tags.corners.len(), 2);
            }
            _ => {}
        }
    }
}
