//! Coordinate systems in RSL shaders, checked against values computed on
//! the CPU: `tests/shading/spaces.rib` colours a square by
//! `transform(space, P)` (shader `tests/shading/shaders/showspace.sl`), and
//! every fully covered pixel's colour is decoded back to coordinates and
//! compared with what that space must hold there — from the surface's own
//! (u, v) (object, shader, world, named spaces; s and t), or from the
//! pixel's position (raster, NDC, screen, camera).

use glam::{DMat4, DVec3};
use reyes_pipeline::{Image, RenderSettings, Shading};
use reyes_tests::{render, workspace_root};

const W: u32 = 64;
const H: u32 = 48;

struct Case {
    space: &'static str,
    scale: f64,
    offset: [f64; 3],
}

/// Renders the scene with `showspace` in `case`'s space and decodes each
/// pixel back to coordinates (None where the pixel is not fully covered).
fn decoded(case: &Case, shading: Shading) -> Vec<Option<DVec3>> {
    let dir = workspace_root().join("tests/shading");
    let path = dir.join("spaces.rib");
    let template = std::fs::read_to_string(&path).unwrap();
    let surface = format!(
        "Surface \"showspace\" \"space\" \"{}\" \"scale\" {} \"ox\" {} \"oy\" {} \"oz\" {}",
        case.space, case.scale, case.offset[0], case.offset[1], case.offset[2]
    );
    let src = template.replace("@SURFACE@", &surface);
    let job = reyes::scene_builder::build(
        &[reyes::scene_builder::RibSource::new(
            path.display().to_string(),
            &src,
        )],
        &reyes::scene_builder::BuildOptions::with_overrides(&Default::default()),
    )
    .map(|b| b.job)
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))));
    for w in &job.warnings {
        println!("warning: {}", w.render(Some(&src)));
    }
    let settings = RenderSettings {
        shading,
        ..Default::default()
    };
    let frame = render(case.space, &job.scene, &settings);
    decode(&frame.image, case)
}

fn decode(image: &Image, case: &Case) -> Vec<Option<DVec3>> {
    assert_eq!((image.width, image.height), (W, H));
    image
        .rgba
        .chunks(4)
        .map(|p| {
            (p[3] > 0.999).then(|| {
                DVec3::new(
                    p[0] as f64 / case.scale + case.offset[0],
                    p[1] as f64 / case.scale + case.offset[1],
                    p[2] as f64 / case.scale + case.offset[2],
                )
            })
        })
        .collect()
}

/// The transforms of spaces.rib, as RenderMan composes them (the last
/// request applies first to points).
fn object_to_world() -> DMat4 {
    DMat4::from_translation(DVec3::new(1.0, -2.0, 0.0))
        * DMat4::from_rotation_z(30f64.to_radians())
        * DMat4::from_scale(DVec3::new(4.0, 4.0, 1.0))
}

fn grid_to_world() -> DMat4 {
    DMat4::from_translation(DVec3::new(-1.0, 2.0, 0.0))
        * DMat4::from_scale(DVec3::new(3.0, 2.0, 1.0))
}

/// Compares decoded coordinates with `expected(pixel index, u, v)` on the
/// components `mask` selects; returns the largest error.
fn check(
    case: &Case,
    uv: &[Option<DVec3>],
    mask: [bool; 3],
    tolerance: f64,
    expected: impl Fn(u32, u32, f64, f64) -> DVec3,
) {
    for shading in [Shading::Link, Shading::Inline] {
        let got = decoded(case, shading);
        let mut worst = (0.0f64, 0u32, 0u32);
        let mut checked = 0;
        for y in 1..H - 1 {
            for x in 1..W - 1 {
                let i = (y * W + x) as usize;
                let (Some(g), Some(c)) = (got[i], uv[i]) else {
                    continue;
                };
                let e = expected(x, y, c.x, c.y);
                let d = g - e;
                let err = [d.x, d.y, d.z]
                    .iter()
                    .zip(mask)
                    .filter(|(_, m)| *m)
                    .map(|(v, _)| v.abs())
                    .fold(0.0, f64::max);
                if err > worst.0 {
                    worst = (err, x, y);
                }
                checked += 1;
            }
        }
        println!(
            "{:8} {shading:?}: {checked} pixels, worst error {:.4} at ({}, {})",
            case.space, worst.0, worst.1, worst.2
        );
        assert!(
            checked > 1000,
            "{}: only {checked} pixels covered",
            case.space
        );
        assert!(
            worst.0 <= tolerance,
            "{} ({shading:?}): error {:.4} > {tolerance} at pixel ({}, {})",
            case.space,
            worst.0,
            worst.1,
            worst.2
        );
    }
}

fn object_point(u: f64, v: f64) -> DVec3 {
    DVec3::new(-2.0 + 4.0 * u, -2.0 + 4.0 * v, 0.0)
}

/// The surface's (u, v) per pixel.
fn uv_map() -> Vec<Option<DVec3>> {
    decoded(
        &Case {
            space: "uv",
            scale: 0.5,
            offset: [-0.5, -0.5, -0.5],
        },
        Shading::Link,
    )
}

#[test]
fn object_shader_world_and_named_spaces() {
    let uv = uv_map();
    // the decoded u, v lose ~1/512 each: a world point moves ~0.03 per step
    check(
        &Case {
            space: "object",
            scale: 1.0 / 6.0,
            offset: [-3.0, -3.0, -3.0],
        },
        &uv,
        [true; 3],
        0.04,
        |_, _, u, v| object_point(u, v),
    );
    check(
        &Case {
            space: "shader",
            scale: 1.0 / 6.0,
            offset: [-3.0, -3.0, -3.0],
        },
        &uv,
        [true; 3],
        0.04,
        |_, _, u, v| object_point(u, v) - DVec3::new(0.5, 0.25, 0.0),
    );
    check(
        &Case {
            space: "world",
            scale: 1.0 / 30.0,
            offset: [-15.0, -15.0, -15.0],
        },
        &uv,
        [true; 3],
        0.25,
        |_, _, u, v| object_to_world().transform_point3(object_point(u, v)),
    );
    check(
        &Case {
            space: "grid",
            scale: 1.0 / 20.0,
            offset: [-10.0, -10.0, -10.0],
        },
        &uv,
        [true; 3],
        0.15,
        |_, _, u, v| {
            (grid_to_world().inverse() * object_to_world()).transform_point3(object_point(u, v))
        },
    );
    check(
        &Case {
            space: "st",
            scale: 0.5,
            offset: [-0.5, -0.5, -0.5],
        },
        &uv,
        [true, true, false],
        0.01,
        |_, _, u, v| DVec3::new(0.1 + 0.8 * u, 0.2 + 0.6 * v, 0.0),
    );
}

#[test]
fn raster_ndc_screen_and_camera_spaces() {
    let uv = uv_map();
    let centre = |x: u32, y: u32| (x as f64 + 0.5, y as f64 + 0.5);
    check(
        &Case {
            space: "raster",
            scale: 1.0 / 80.0,
            offset: [-8.0, -8.0, -8.0],
        },
        &uv,
        [true, true, false],
        0.2,
        |x, y, _, _| {
            let (cx, cy) = centre(x, y);
            DVec3::new(cx, cy, 0.0)
        },
    );
    check(
        &Case {
            space: "NDC",
            scale: 0.5,
            offset: [-0.5, -0.5, -0.5],
        },
        &uv,
        [true, true, false],
        0.004,
        |x, y, _, _| {
            let (cx, cy) = centre(x, y);
            DVec3::new(cx / W as f64, cy / H as f64, 0.0)
        },
    );
    let aspect = W as f64 / H as f64;
    let screen = |x: u32, y: u32| {
        let (cx, cy) = centre(x, y);
        (
            -aspect + 2.0 * aspect * cx / W as f64,
            1.0 - 2.0 * cy / H as f64,
        )
    };
    check(
        &Case {
            space: "screen",
            scale: 1.0 / 4.0,
            offset: [-2.0, -2.0, -2.0],
        },
        &uv,
        [true, true, false],
        0.01,
        |x, y, _, _| {
            let (sx, sy) = screen(x, y);
            DVec3::new(sx, sy, 0.0)
        },
    );
    // camera space: the point seen through the pixel centre, so its
    // projection is that centre (check x / z and y / z)
    let dir = workspace_root().join("tests/shading");
    let _ = dir;
    let case = Case {
        space: "camera",
        scale: 1.0 / 40.0,
        offset: [-20.0, -20.0, -5.0],
    };
    for shading in [Shading::Link, Shading::Inline] {
        let got = decoded(&case, shading);
        let focal = 1.0 / 20f64.to_radians().tan();
        let mut worst = 0.0f64;
        for y in 1..H - 1 {
            for x in 1..W - 1 {
                let Some(p) = got[(y * W + x) as usize] else {
                    continue;
                };
                let (sx, sy) = screen(x, y);
                let e = (p.x * focal / p.z - sx)
                    .abs()
                    .max((p.y * focal / p.z - sy).abs());
                worst = worst.max(e);
            }
        }
        println!("camera {shading:?}: worst projection error {worst:.4} (screen units)");
        assert!(
            worst < 0.02,
            "camera space projects {worst} away from the pixel centres"
        );
    }
}
