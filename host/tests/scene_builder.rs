//! Scene builder behaviour: RISpec transform conventions, camera defaults,
//! patch conversion and counts, attributes, lights and surfaces.

use reyes::scene_builder::{build, BuildOptions, Overrides, RenderJob, RibSource};
use reyes_pipeline::{Camera, FilterKind, Light, Projection, Surface};

fn job(src: &str) -> RenderJob {
    job_with(src, &Overrides::default())
}

fn job_with(src: &str, overrides: &Overrides) -> RenderJob {
    build(
        &[RibSource::new("test.rib", src)],
        &BuildOptions::with_overrides(overrides),
    )
    .map(|b| b.job)
    .unwrap_or_else(|e| panic!("{}", e.render(Some(src))))
}

fn close(a: [f32; 3], b: [f32; 3]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5)
}

#[track_caller]
fn assert_close(a: [f32; 3], b: [f32; 3]) {
    assert!(close(a, b), "{a:?} != {b:?}");
}

/// A unit bilinear patch with its (u0, v0) corner at the object origin.
const UNIT: &str = r#"Patch "bilinear" "P" [0 0 0  1 0 0  0 1 0  1 1 0]"#;

fn origin_after(camera: &str, world: &str) -> [f32; 3] {
    let s = job(&format!(
        "{camera}\nWorldBegin\n{world}\n{UNIT}\nWorldEnd\n"
    ));
    s.scene.patches[0].points[0]
}

#[test]
fn translate_before_world_moves_the_world_origin_to_camera_z() {
    assert_close(origin_after("Translate 0 0 5", ""), [0.0, 0.0, 5.0]);
}

#[test]
fn rotate_uses_the_standard_axis_angle_matrix() {
    // Rotate 90 about z takes +x to +y; about y, +z to +x; about x, +y to +z.
    let s = job(&format!(
        "WorldBegin\nRotate 90 0 0 1\n{UNIT}\nRotate -90 0 0 1 Rotate 90 0 1 0\n{UNIT}\nWorldEnd"
    ));
    assert_close(s.scene.patches[0].points[3], [0.0, 1.0, 0.0]);
    let s2 = job(&format!(
        "WorldBegin\nRotate 90 0 1 0\nPatch \"bilinear\" \"P\" [0 0 1  1 0 1  0 1 1  1 1 1]\nRotate -90 0 1 0 Rotate 90 1 0 0\n{UNIT}\nWorldEnd"
    ));
    assert_close(s2.scene.patches[0].points[0], [1.0, 0.0, 0.0]);
    assert_close(s2.scene.patches[1].points[12], [0.0, 0.0, 1.0]);
    // A non-unit axis is normalised.
    let s3 = job(&format!("WorldBegin\nRotate 90 0 0 7\n{UNIT}\nWorldEnd"));
    assert_close(s3.scene.patches[0].points[3], [0.0, 1.0, 0.0]);
}

#[test]
fn later_transforms_apply_to_objects_first() {
    // Object +x is rotated to -z first, then moved 5 along z: camera z = 4.
    let s = job(&format!(
        "Translate 0 0 5\nRotate 90 0 1 0\nWorldBegin\n{UNIT}\nWorldEnd"
    ));
    assert_close(s.scene.patches[0].points[3], [0.0, 0.0, 4.0]);
    // The same inside the world: Translate then Scale scales first.
    let p = job(&format!(
        "WorldBegin\nTranslate 1 0 0\nScale 2 2 2\n{UNIT}\nWorldEnd"
    ))
    .scene
    .patches[0]
        .points[3];
    assert_close(p, [3.0, 0.0, 0.0]);
}

#[test]
fn identity_and_transform_inside_the_world_are_relative_to_world_space() {
    assert_close(
        origin_after("Translate 0 0 5", "Translate 1 2 3\nIdentity"),
        [0.0, 0.0, 5.0],
    );
    let m = "Transform [1 0 0 0  0 1 0 0  0 0 1 0  2 0 0 1]";
    assert_close(
        origin_after("Translate 0 0 5", &format!("Translate 9 9 9\n{m}")),
        [2.0, 0.0, 5.0],
    );
}

#[test]
fn concat_transform_takes_row_vector_matrices() {
    let m = "ConcatTransform [1 0 0 0  0 1 0 0  0 0 1 0  1 2 3 1]";
    assert_close(origin_after("Translate 0 0 5", m), [1.0, 2.0, 8.0]);
}

#[test]
fn transform_and_attribute_blocks_restore_state() {
    let s = job(&format!(
        "WorldBegin\nColor 1 0 0\nTransformBegin\nTranslate 1 0 0\nColor 0 1 0\nTransformEnd\n{UNIT}\n\
         AttributeBegin\nTranslate 0 1 0\nColor 0 0 1\nAttributeEnd\n{UNIT}\nWorldEnd"
    ));
    let [a, b] = [&s.scene.patches[0], &s.scene.patches[1]];
    assert_close(a.points[0], [0.0; 3]);
    assert_close(b.points[0], [0.0; 3]);
    // TransformEnd keeps the colour change; AttributeEnd undoes it.
    assert_eq!(
        s.scene.attributes[a.attributes as usize].color,
        [0.0, 1.0, 0.0]
    );
    assert_eq!(a.attributes, b.attributes);
}

#[test]
fn projection_resets_the_current_transform() {
    let s = job(&format!("Translate 0 0 9\nProjection \"perspective\" \"fov\" 30\nTranslate 0 0 5\nWorldBegin\n{UNIT}\nWorldEnd"));
    assert_close(s.scene.patches[0].points[0], [0.0, 0.0, 5.0]);
    assert_eq!(
        s.scene.camera.projection,
        Projection::Perspective { fov_degrees: 30.0 }
    );
}

#[test]
fn default_options_are_the_rispec_defaults() {
    let s = job("WorldBegin\nWorldEnd\n");
    assert_eq!(s.scene.camera, Camera::default());
    assert_eq!(s.scene.camera.projection, Projection::Orthographic);
    assert_eq!(s.display_name, None);
    assert_eq!(
        (s.display_type.as_str(), s.display_mode.as_str()),
        ("file", "rgba")
    );
    let p = job("Projection \"perspective\"\nWorldBegin\nWorldEnd\n");
    assert_eq!(
        p.scene.camera.projection,
        Projection::Perspective { fov_degrees: 90.0 }
    );
}

#[test]
fn screen_window_follows_the_frame_aspect_ratio() {
    let window = |opts: &str| {
        job(&format!("{opts}\nWorldBegin\nWorldEnd"))
            .scene
            .camera
            .screen_window
    };
    let a = 640.0f32 / 480.0;
    assert_eq!(window("Format 640 480 1"), [-a, a, -1.0, 1.0]);
    assert_eq!(window("Format 480 640 1"), [-1.0, 1.0, -a, a]);
    assert_eq!(window("Format 100 100 2"), [-2.0, 2.0, -1.0, 1.0]);
    assert_eq!(
        window("Format 640 480 1 FrameAspectRatio 0.5"),
        [-1.0, 1.0, -2.0, 2.0]
    );
    assert_eq!(
        window("ScreenWindow -3 3 -1 1 Format 10 10 1"),
        [-3.0, 3.0, -1.0, 1.0]
    );
    // An overridden resolution changes the default window with it.
    let o = Overrides {
        world: None,
        resolution: Some([100, 200]),
        pixel_samples: Some([3, 1]),
        ..Overrides::default()
    };
    let c = job_with(
        "Format 640 480 1 PixelSamples 4 4\nWorldBegin\nWorldEnd",
        &o,
    )
    .scene
    .camera;
    assert_eq!((c.resolution, c.pixel_samples), ([100, 200], [3, 1]));
    assert_eq!(c.screen_window, [-1.0, 1.0, -2.0, 2.0]);
}

#[test]
fn camera_options_are_read() {
    let c = job(
        "Format 320 200 1\nClipping 0.5 100\nPixelSamples 3 5\nPixelFilter \"catmull-rom\" 4 3\n\
         Projection \"perspective\" \"fov\" [45]\nWorldBegin\nWorldEnd",
    )
    .scene
    .camera;
    assert_eq!(c.resolution, [320, 200]);
    assert_eq!(c.clipping, [0.5, 100.0]);
    assert_eq!(c.pixel_samples, [3, 5]);
    assert_eq!(
        (c.filter.kind, c.filter.width),
        (FilterKind::CatmullRom, [4.0, 3.0])
    );
}

#[test]
fn options_inside_a_frame_are_frame_scoped_but_the_world_keeps_them() {
    let s = job("Display \"a.png\" \"file\" \"rgb\"\nFrameBegin 1\nFormat 10 10 1\nWorldBegin\nWorldEnd\nFrameEnd\n");
    assert_eq!(s.scene.camera.resolution, [10, 10]);
    assert_eq!(s.display_name.as_deref(), Some("a.png"));
    assert_eq!(s.display_mode, "rgb");
}

#[test]
fn bilinear_patches_are_degree_elevated_exactly() {
    let s = job("WorldBegin\nPatch \"bilinear\" \"P\" [0 0 0  3 0 0  0 3 0  3 3 3]\nWorldEnd");
    let p = &s.scene.patches[0];
    for j in 0..4 {
        for i in 0..4 {
            let (u, v) = (i as f32, j as f32);
            assert_close(p.points[j * 4 + i], [u, v, u * v / 3.0]);
        }
    }
    assert_eq!(p.uv, [0.0, 1.0, 0.0, 1.0]);
}

#[test]
fn pz_is_a_height_field_over_u_and_v() {
    let s = job("WorldBegin\nPatch \"bilinear\" \"Pz\" [0 1 2 3]\nWorldEnd");
    let p = &s.scene.patches[0];
    assert_close(p.points[0], [0.0, 0.0, 0.0]);
    assert_close(p.points[3], [1.0, 0.0, 1.0]);
    assert_close(p.points[12], [0.0, 1.0, 2.0]);
    assert_close(p.points[15], [1.0, 1.0, 3.0]);
}

#[test]
fn pw_with_equal_w_divides() {
    let s =
        job("WorldBegin\nPatch \"bilinear\" \"Pw\" [0 0 0 2  2 0 0 2  0 2 0 2  2 2 4 2]\nWorldEnd");
    assert_close(s.scene.patches[0].points[15], [1.0, 1.0, 2.0]);
}

#[test]
fn bicubic_bezier_patches_pass_through() {
    let pts: Vec<String> = (0..16)
        .map(|k| format!("{} {} {}", k % 4, k / 4, k))
        .collect();
    let s = job(&format!(
        "WorldBegin\nPatch \"bicubic\" \"P\" [{}]\nWorldEnd",
        pts.join(" ")
    ));
    for k in 0..16 {
        assert_close(
            s.scene.patches[0].points[k],
            [(k % 4) as f32, (k / 4) as f32, k as f32],
        );
    }
}

#[test]
fn b_spline_patch_of_equal_points_stays_there() {
    // Partition of unity: any basis maps 16 equal points to 16 equal points.
    let pts = vec!["1 2 3"; 16].join(" ");
    let s = job(&format!("WorldBegin\nBasis \"b-spline\" 1 \"catmull-rom\" 1\nPatch \"bicubic\" \"P\" [{pts}]\nWorldEnd"));
    for p in s.scene.patches[0].points {
        assert_close(p, [1.0, 2.0, 3.0]);
    }
}

#[test]
fn b_spline_mesh_is_converted_exactly() {
    // A b-spline height field: z control values k at mesh index; evaluate
    // the converted Bezier patch against direct b-spline evaluation.
    use reyes::basis::{bernstein, evaluate, B_SPLINE};
    let heights: Vec<f64> = (0..25).map(|k| ((k * 7) % 5) as f64 - 2.0).collect();
    let list: Vec<String> = heights.iter().map(|h| h.to_string()).collect();
    let s = job(&format!(
        "WorldBegin\nBasis \"b-spline\" 1 \"b-spline\" 1\nPatchMesh \"bicubic\" 5 \"nonperiodic\" 5 \"nonperiodic\" \"Pz\" [{}]\nWorldEnd",
        list.join(" ")
    ));
    assert_eq!(s.scene.patches.len(), 4);
    let patch = &s.scene.patches[3]; // pu = 1, pv = 1
    assert_eq!(patch.uv, [0.5, 1.0, 0.5, 1.0]);
    for (u, v) in [(0.0, 0.0), (0.3, 0.6), (1.0, 1.0)] {
        let rows: Vec<f64> = (0..4)
            .map(|j| {
                let g = [0, 1, 2, 3].map(|i| heights[(1 + j) * 5 + 1 + i]);
                evaluate(&B_SPLINE, &g, u)
            })
            .collect();
        let direct = evaluate(&B_SPLINE, &[rows[0], rows[1], rows[2], rows[3]], v);
        let brows: Vec<f64> = (0..4)
            .map(|j| {
                bernstein(
                    &[0, 1, 2, 3].map(|i| f64::from(patch.points[j * 4 + i][2])),
                    u,
                )
            })
            .collect();
        let converted = bernstein(&[brows[0], brows[1], brows[2], brows[3]], v);
        assert!(
            (direct - converted).abs() < 1e-5,
            "({u},{v}): {direct} vs {converted}"
        );
    }
}

fn count(basis: &str, mesh: &str, values: usize) -> Vec<[f32; 4]> {
    let z = vec!["0"; values].join(" ");
    let s = job(&format!(
        "WorldBegin\n{basis}\nPatchMesh {mesh} \"Pz\" [{z}]\nWorldEnd"
    ));
    s.scene.patches.iter().map(|p| p.uv).collect()
}

#[test]
fn patch_mesh_counts_and_uv_ranges() {
    let bez = "Basis \"bezier\" 3 \"bezier\" 3";
    let uv = count(bez, "\"bicubic\" 7 \"nonperiodic\" 4 \"nonperiodic\"", 28);
    assert_eq!(uv, vec![[0.0, 0.5, 0.0, 1.0], [0.5, 1.0, 0.0, 1.0]]);
    assert_eq!(
        count(bez, "\"bicubic\" 6 \"periodic\" 4 \"nonperiodic\"", 24).len(),
        2
    );
    let bsp = "Basis \"b-spline\" 1 \"b-spline\" 1";
    assert_eq!(
        count(bsp, "\"bicubic\" 8 \"periodic\" 8 \"periodic\"", 64).len(),
        64
    );
    assert_eq!(
        count(bsp, "\"bicubic\" 6 \"nonperiodic\" 5 \"periodic\"", 30).len(),
        3 * 5
    );
    assert_eq!(
        count(bez, "\"bilinear\" 3 \"nonperiodic\" 3 \"nonperiodic\"", 9).len(),
        4
    );
    let uv = count(bez, "\"bilinear\" 3 \"periodic\" 2 \"nonperiodic\"", 6);
    assert_eq!(uv.len(), 3);
    assert_eq!(uv[2], [2.0 / 3.0, 1.0, 0.0, 1.0]);
    // Hermite steps by 2: 6 points, nonperiodic, make 2 patches.
    assert_eq!(
        count(
            "Basis \"hermite\" 2 \"bezier\" 3",
            "\"bicubic\" 6 \"nonperiodic\" 4 \"nonperiodic\"",
            24
        )
        .len(),
        2
    );
}

#[test]
fn periodic_meshes_wrap_around() {
    // Bilinear periodic in u: the last patch joins the last point to the first.
    let s = job("WorldBegin\nPatchMesh \"bilinear\" 3 \"periodic\" 2 \"nonperiodic\" \"P\" [0 0 0 1 0 0 2 0 0  0 1 0 1 1 0 2 1 0]\nWorldEnd");
    let last = &s.scene.patches[2];
    assert_close(last.points[0], [2.0, 0.0, 0.0]);
    assert_close(last.points[3], [0.0, 0.0, 0.0]);
}

#[test]
fn primitive_colors_override_and_attributes_are_deduplicated() {
    let s = job(&format!(
        "WorldBegin\nColor 1 0 0\n{UNIT}\n{UNIT}\n{UNIT} \"constant color Cs\" [0 1 0]\n\
         PatchMesh \"bilinear\" 3 \"nonperiodic\" 2 \"nonperiodic\" \"Pz\" [0 0 0 0 0 0] \"uniform color Cs\" [0 0 1 1 0 0] \"Os\" [.5 .5 .5 .5 .5 .5 .5 .5 .5 .5 .5 .5 .5 .5 .5 .5 .5 .5]\nWorldEnd"
    ));
    let colors: Vec<[f32; 3]> = s
        .scene
        .patches
        .iter()
        .map(|p| s.scene.attributes[p.attributes as usize].color)
        .collect();
    assert_eq!(
        colors,
        vec![
            [1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0]
        ]
    );
    assert_eq!(s.scene.patches[0].attributes, s.scene.patches[1].attributes);
    // Varying Os is not the records' (the patch mesh keeps Opacity 1): it
    // feeds the shading global Os of defaultsurface, one binding a patch
    assert_eq!(s.scene.attributes.len(), 3);
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let os = s
        .scene
        .primvars
        .iter()
        .filter(|b| {
            b.instance == reyes_pipeline::GLOBAL_BINDING && b.offset == reyes_pipeline::GLOBAL_OS
        })
        .count();
    assert_eq!(os, 2);
}

#[test]
fn lights_take_rispec_defaults_and_the_current_transform() {
    let s = job(
        "Translate 0 0 5\nWorldBegin\nLightSource \"distantlight\" 1\nLightSource \"pointlight\" 2 \"from\" [1 0 0] \"intensity\" 3\n\
         LightSource \"ambientlight\" 3 \"lightcolor\" [.1 .2 .3]\nWorldEnd",
    );
    assert_eq!(
        s.scene.lights,
        vec![
            Light::Distant {
                intensity: 1.0,
                color: [1.0; 3],
                from: [0.0, 0.0, 5.0],
                to: [0.0, 0.0, 6.0]
            },
            Light::Point {
                intensity: 3.0,
                color: [1.0; 3],
                from: [1.0, 0.0, 5.0]
            },
            Light::Ambient {
                intensity: 1.0,
                color: [0.1, 0.2, 0.3]
            },
        ]
    );
}

#[test]
fn lights_before_the_world_are_in_the_current_camera_space() {
    // dragonhead.rib declares its lights between the camera transform and WorldBegin.
    let s =
        job("Translate 0 0 4\nLightSource \"pointlight\" 1 \"from\" [0 1 0]\nWorldBegin\nWorldEnd");
    assert_eq!(
        s.scene.lights[0],
        Light::Point {
            intensity: 1.0,
            color: [1.0; 3],
            from: [0.0, 1.0, 4.0]
        }
    );
}

#[test]
fn the_active_light_list_is_an_attribute() {
    let s = job(&format!(
        "WorldBegin\nLightSource \"ambientlight\" 1\nLightSource \"pointlight\" \"key\"\n{UNIT}\n\
         AttributeBegin\nIlluminate 1 0\n{UNIT}\nAttributeEnd\n{UNIT}\nIlluminate \"key\" 0\n{UNIT}\nWorldEnd"
    ));
    let lights: Vec<Vec<u32>> = s
        .scene
        .patches
        .iter()
        .map(|p| s.scene.attributes[p.attributes as usize].lights.clone())
        .collect();
    assert_eq!(lights, vec![vec![0, 1], vec![1], vec![0, 1], vec![0]]);
}

#[test]
fn surfaces_take_their_defaults_and_parameters() {
    let surface = |decl: &str| {
        let s = job(&format!("WorldBegin\n{decl}\n{UNIT}\nWorldEnd"));
        (s.scene.attributes[0].surface, s.warnings.len())
    };
    assert_eq!(surface(""), (Surface::DefaultSurface, 0));
    assert_eq!(surface("Surface \"plastic\""), (Surface::PLASTIC, 0));
    assert_eq!(
        surface("Surface \"plastic\" \"Ka\" 0.1 \"Kd\" [0.05] \"uniform color specularcolor\" [1 .4 .1]"),
        (
            Surface::Plastic {
                ka: 0.1,
                kd: 0.05,
                ks: 0.5,
                roughness: 0.1,
                specular_color: [1.0, 0.4, 0.1]
            },
            0
        )
    );
    assert_eq!(
        surface("Surface \"matte\" \"Kd\" 0.3"),
        (Surface::Matte { ka: 1.0, kd: 0.3 }, 0)
    );
    assert_eq!(surface("Surface \"constant\""), (Surface::Constant, 0));
    // A shader found nowhere warns once and falls back to defaultsurface.
    assert_eq!(
        surface("Surface \"plastic\" Surface \"nosuch\" Surface \"nosuch\""),
        (Surface::DefaultSurface, 1)
    );
}

#[test]
fn shading_rate_reaches_the_attributes() {
    let s = job(&format!("WorldBegin\nShadingRate 4\n{UNIT}\nWorldEnd"));
    assert_eq!(s.scene.attributes[0].shading_rate, 4.0);
}

#[test]
fn only_the_first_world_is_built() {
    let s = job(&format!(
        "WorldBegin\n{UNIT}\nWorldEnd\nWorldBegin\n{UNIT}\n{UNIT}\nWorldEnd\n"
    ));
    assert_eq!(s.scene.patches.len(), 1);
    assert_eq!(s.warnings.len(), 1);
}

#[test]
fn extreme_clipping_planes_stay_representable() {
    let c = job("Clipping 1e-60 1e300\nWorldBegin\nWorldEnd")
        .scene
        .camera;
    assert!(
        c.clipping[0] > 0.0 && c.clipping[1] == f32::MAX,
        "{:?}",
        c.clipping
    );
}

#[test]
fn exposure_quantize_and_options_are_kept() {
    let s = job("Exposure 1.5 2.2\nQuantize \"rgba\" 255 0 255 0.5\nOption \"limits\" \"uniform integer bucketsize\" [16 16]\nWorldBegin\nWorldEnd");
    assert_eq!(s.exposure, [1.5, 2.2]);
    assert_eq!(
        (s.quantize[0].kind.as_str(), s.quantize[0].max),
        ("rgba", 255)
    );
    assert_eq!(s.options[0].0, "limits");
    assert_eq!(
        s.options[0].1.get("bucketsize").map(|p| p.values.len()),
        Some(2)
    );
}

#[test]
fn texture_memory_is_the_limits_option_in_kib_unless_overridden() {
    let src = "Option \"limits\" \"texturememory\" [8192]\nWorldBegin\nWorldEnd";
    assert_eq!(job(src).scene.texture_memory, Some(8 << 20));
    assert_eq!(job("WorldBegin\nWorldEnd").scene.texture_memory, None);
    let o = Overrides {
        texture_memory: Some(3 << 20),
        ..Overrides::default()
    };
    assert_eq!(job_with(src, &o).scene.texture_memory, Some(3 << 20));
    // a bad value is an error at the value's parameter
    for bad in ["[0]", "[-5]", "[1 2]", "[\"big\"]"] {
        let src = format!("Option \"limits\" \"texturememory\" {bad}\nWorldBegin\nWorldEnd");
        let e = build(
            &[RibSource::new("test.rib", &src)],
            &BuildOptions::default(),
        )
        .map(|_| ())
        .expect_err(bad);
        let text = e.render(Some(&src));
        assert!(
            text.starts_with("test.rib:1:17: error: \"texturememory\" takes one number of KiB"),
            "{bad}: {text}"
        );
    }
}

#[test]
fn shading_interpolation_is_an_attribute_smooth_until_given() {
    let s = job(&format!(
        "WorldBegin\n{UNIT}\nAttributeBegin\nShadingInterpolation \"constant\"\n{UNIT}\nAttributeEnd\n{UNIT}\nWorldEnd\n"
    ));
    let constant: Vec<bool> = s
        .scene
        .patches
        .iter()
        .map(|p| s.scene.attributes[p.attributes as usize].constant_shading)
        .collect();
    assert_eq!(constant, [false, true, false]);
    // The first and last patch share one attributes entry.
    assert_eq!(s.scene.patches[0].attributes, s.scene.patches[2].attributes);
}

/// `SolidBegin` scopes the graphics state as `AttributeBegin` does (the
/// public scenes that build gears from solids rely on it); each primitive
/// block is a leaf of the solid, numbered in order, and a mirrored
/// transform or `ReverseOrientation` marks the normals inward.
#[test]
fn solid_blocks_scope_the_state_and_number_their_leaves() {
    use reyes_pipeline::{SolidLeaf, SolidNode};
    let s = job(&format!(
        "WorldBegin\nSolidBegin \"difference\"\nSolidBegin \"primitive\"\nTranslate 1 0 0\nColor 1 0 0\n{UNIT}\nSolidEnd\n\
         SolidBegin \"primitive\"\nScale -1 1 1\n{UNIT}\nReverseOrientation\n{UNIT}\nSolidEnd\nSolidEnd\n{UNIT}\nWorldEnd\n"
    ))
    .scene;
    assert_eq!(s.solids.len(), 1);
    assert_eq!(
        s.solids[0].nodes,
        [
            SolidNode::Leaf(0),
            SolidNode::Leaf(1),
            SolidNode::Difference(2)
        ]
    );
    let leaf = |i: usize| s.attributes[s.patches[i].attributes as usize].solid;
    let at = |solid, leaf, inward| {
        Some(SolidLeaf {
            solid,
            leaf,
            inward,
        })
    };
    assert_eq!(leaf(0), at(0, 0, false));
    assert_eq!(leaf(1), at(0, 1, true));
    assert_eq!(leaf(2), at(0, 1, false));
    assert_eq!(leaf(3), None);
    // the translate, the colour and the mirror stayed inside their blocks
    assert_close(s.patches[3].points[0], [0.0, 0.0, 0.0]);
    assert_close(s.patches[3].points[3], [1.0, 0.0, 0.0]);
    assert_eq!(
        s.attributes[s.patches[3].attributes as usize].color,
        [1.0; 3]
    );
}

/// `TextureCoordinates` gives primitives without their own (s, t) the
/// bilinear map of the four pairs over their (u, v); `CoordSysTransform`
/// makes a named system current; `DetailRange` drops primitives whose
/// detail bound is outside the range and dissolves those in a transition.
#[test]
fn texture_coordinates_coordsys_transform_and_detail() {
    let s = job(&format!(
        "Format 100 100 1\nProjection \"orthographic\"\nScreenWindow -1 1 -1 1\nTranslate 0 0 5\n\
         WorldBegin\nTextureCoordinates 0 0 2 0 0 4 2 4\n{UNIT}\n\
         AttributeBegin Translate 3 0 0 CoordinateSystem \"shelf\" AttributeEnd\n\
         CoordSysTransform \"shelf\"\n{UNIT}\n\
         Identity\n\
         Detail [-0.5 0.5 -0.5 0.5 0 0]\n\
         DetailRange 0 0 100 1000\n{UNIT}\n\
         DetailRange 1000 2000 3000 4000\n{UNIT}\n\
         DetailRange 0 0 1000 3500\n{UNIT}\nWorldEnd\n"
    ))
    .scene;
    // the bound spans 50 x 50 pixels: 2500, so the second range drops it
    // and the third weighs it (3500 - 2500) / (3500 - 1000) = 0.4
    assert_eq!(s.patches.len(), 4);
    assert_eq!(
        s.patches[0].st,
        Some([[0.0, 0.0], [2.0, 0.0], [0.0, 4.0], [2.0, 4.0]])
    );
    assert_close(s.patches[1].points[0], [3.0, 0.0, 5.0]);
    let opacity = |i: usize| s.attributes[s.patches[i].attributes as usize].opacity[0];
    assert_eq!(opacity(2), 1.0);
    assert!((opacity(3) - 0.4).abs() < 1e-6, "{}", opacity(3));
}
