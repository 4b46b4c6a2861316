//! Primitive variables reach the shader parameters of their names (RISpec:
//! they override the instance's values), interpolated per class, on every
//! kind that carries them: `tests/shading/shaders/showprimvar.sl` shows a
//! float `foo`, a color `bar` or a point `pref`, and each pixel is checked
//! against the value the class and the primitive's (u, v) give there, in
//! link and in inline mode (which must not fold a fed parameter). The
//! image keeps colours in 0..1 at about 8-bit steps (the packed colour of
//! the z-test), hence the tolerances.

use reyes::scene_builder::{build, BuildOptions, RibSource};
use reyes_pipeline::{Image, RenderSettings, Shading};
use reyes_tests::{render, workspace_root};

const W: u32 = 64;
const H: u32 = 48;

/// Renders `world` (orthographic, world = camera space, ScreenWindow
/// -2 2 -1.5 1.5) with `showprimvar` showing `which`, in both modes
/// (which must agree).
fn image(which: u32, world: &str) -> Image {
    let shaders = workspace_root().join("tests/shading/shaders");
    let src = format!(
        "Option \"searchpath\" \"shader\" [\"{}:@\"]\nFormat {W} {H} 1\nPixelSamples 2 2\n\
         PixelFilter \"box\" 1 1\nShadingRate 0.5\nProjection \"orthographic\"\nScreenWindow -2 2 -1.5 1.5\n\
         Clipping 0.1 100\nWorldBegin\nSurface \"showprimvar\" \"which\" {which}\n{world}\nWorldEnd\n",
        shaders.display()
    );
    let built = build(
        &[RibSource::new("primvars.rib", &src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))));
    assert!(built.job.warnings.is_empty(), "{:?}", built.job.warnings);
    assert!(!built.job.scene.primvars.is_empty(), "nothing bound");
    let images: Vec<Image> = [Shading::Link, Shading::Inline]
        .into_iter()
        .map(|shading| {
            let settings = RenderSettings {
                shading,
                ..Default::default()
            };
            render("primvars", &built.job.scene, &settings).image
        })
        .collect();
    assert_eq!(images[0], images[1], "link and inline differ");
    images.into_iter().next().unwrap()
}

/// The camera-space (x, y) of pixel (px, py)'s centre.
fn centre(px: u32, py: u32) -> (f64, f64) {
    (
        -2.0 + (f64::from(px) + 0.5) * 4.0 / f64::from(W),
        1.5 - (f64::from(py) + 0.5) * 3.0 / f64::from(H),
    )
}

/// Checks every fully covered pixel whose centre `want` gives a value for
/// against its colour, to `tolerance`; returns the pixels checked.
fn check(image: &Image, want: impl Fn(f64, f64) -> Option<[f64; 3]>, tolerance: f64) -> usize {
    let mut checked = 0;
    for py in 0..H {
        for px in 0..W {
            let (x, y) = centre(px, py);
            let (Some(w), p) = (want(x, y), image.pixel(px, py)) else {
                continue;
            };
            if p[3] < 0.999 {
                continue;
            }
            for c in 0..3 {
                assert!(
                    (f64::from(p[c]) - w[c]).abs() < tolerance,
                    "pixel ({px}, {py}) at ({x:.3}, {y:.3}): {p:?}, expected {w:?}"
                );
            }
            checked += 1;
        }
    }
    checked
}

/// A bilinear patch over x -1.8..1.8, y -1.2..1.2 at z = 5 (u along x,
/// v along y).
const SQUARE: &str = "Patch \"bilinear\" \"P\" [-1.8 -1.2 5  1.8 -1.2 5  -1.8 1.2 5  1.8 1.2 5]";

fn uv(x: f64, y: f64) -> Option<(f64, f64)> {
    let (u, v) = ((x + 1.8) / 3.6, (y + 1.2) / 2.4);
    ((0.02..0.98).contains(&u) && (0.02..0.98).contains(&v)).then_some((u, v))
}

#[test]
fn varying_uniform_and_constant_floats_on_patches() {
    // varying: one value per corner, bilinear
    let img = image(0, &format!("{SQUARE} \"varying float foo\" [0 1 0.5 0.25]"));
    let n = check(
        &img,
        |x, y| {
            uv(x, y).map(|(u, v)| {
                let f = (1.0 - v) * u + v * (0.5 + u * (0.25 - 0.5));
                [f; 3]
            })
        },
        0.02,
    );
    assert!(n > 1000, "{n} pixels");
    // constant
    let img = image(0, &format!("{SQUARE} \"constant float foo\" [0.7]"));
    assert!(check(&img, |x, y| uv(x, y).map(|_| [0.7; 3]), 0.004) > 1000);
    // uniform on a 2x1-patch mesh: one value per patch
    let img = image(
        0,
        "PatchMesh \"bilinear\" 3 \"nonperiodic\" 2 \"nonperiodic\" \"P\" [-1.8 -1.2 5  0 -1.2 5  1.8 -1.2 5  \
         -1.8 1.2 5  0 1.2 5  1.8 1.2 5] \"uniform float foo\" [0.2 0.9]",
    );
    let n = check(
        &img,
        |x, y| {
            uv(x, y)
                .filter(|(u, _)| (u - 0.5).abs() > 0.03)
                .map(|(u, _)| [if u < 0.5 { 0.2 } else { 0.9 }; 3])
        },
        0.004,
    );
    assert!(n > 1000, "{n} pixels");
}

#[test]
fn vertex_colors_on_bicubic_patches_follow_the_basis() {
    // Bezier control values i/3 (red) and j/3 (green): the Bezier form of
    // (u, v), which the basis must reproduce exactly
    let mut p = String::new();
    let mut c = String::new();
    for j in 0..4 {
        for i in 0..4 {
            let (x, y) = (-1.8 + 1.2 * f64::from(i), -1.2 + 0.8 * f64::from(j));
            p += &format!("{x} {y} 5  ");
            c += &format!("{} {} 0.5  ", f64::from(i) / 3.0, f64::from(j) / 3.0);
        }
    }
    let img = image(
        1,
        &format!("Basis \"bezier\" 3 \"bezier\" 3\nPatch \"bicubic\" \"P\" [{p}] \"vertex color bar\" [{c}]"),
    );
    let n = check(&img, |x, y| uv(x, y).map(|(u, v)| [u, v, 0.5]), 0.02);
    assert!(n > 1000, "{n} pixels");
}

#[test]
fn points_move_to_camera_space_on_polygons_and_quadrics() {
    // pref = P in object space (translated by 5 in z): the shader sees it
    // in camera space, so it shows the pixel's own position
    let world = "Translate 0 0 5\n\
        Polygon \"P\" [-1.8 -1.2 0  -0.2 -1.2 0  -0.2 1.2 0  -1.8 1.2 0] \
        \"vertex point pref\" [-1.8 -1.2 0  -0.2 -1.2 0  -0.2 1.2 0  -1.8 1.2 0]\n\
        AttributeBegin Translate 1 0 0 Disk 0 0.8 360 \"varying point pref\" [1 0 0  1 0 0  1 0 0  1 0 0] AttributeEnd";
    let img = image(2, world);
    let n = check(
        &img,
        |x, y| {
            let shown = |p: [f64; 3]| {
                [
                    p[0] * 0.25 + 0.5,
                    p[1] * 0.25 + 0.5,
                    (p[2] - 5.0) * 0.25 + 0.5,
                ]
            };
            if x < -0.25 && x > -1.75 && y.abs() < 1.15 {
                Some(shown([x, y, 5.0]))
            } else if (x - 1.0).hypot(y) < 0.75 {
                // the disk's pref is its object-space point (1, 0, 0):
                // (2, 0, 5) in camera space
                Some(shown([2.0, 0.0, 5.0]))
            } else {
                None
            }
        },
        0.03,
    );
    assert!(n > 500, "{n} pixels");
}

#[test]
fn points_and_curves_take_per_element_values() {
    let world = "Points \"P\" [-1.2 0.6 5  0 0.6 5  1.2 0.6 5] \"constantwidth\" 0.5 \"varying float foo\" [0.1 0.5 0.9]\n\
        Curves \"linear\" [2] \"nonperiodic\" \"P\" [-1.6 -0.7 5  1.6 -0.7 5] \"constantwidth\" 0.4 \"varying float foo\" [0 1]";
    let img = image(0, world);
    let n = check(
        &img,
        |x, y| {
            for (k, cx) in [-1.2, 0.0, 1.2].into_iter().enumerate() {
                if (x - cx).hypot(y - 0.6) < 0.2 {
                    return Some([0.1 + 0.4 * k as f64; 3]);
                }
            }
            (x.abs() < 1.55 && (y + 0.7).abs() < 0.15).then(|| [(x + 1.6) / 3.2; 3])
        },
        0.02,
    );
    assert!(n > 150, "{n} pixels");
}

#[test]
fn blobby_leaves_give_their_values_blended_by_their_fields() {
    // two blobs too far apart to blend (spheres of radius 0.6 at x = -1.2
    // and 1.2): each shows its own leaf's value
    let blobs = |dx: f64| {
        format!(
            "Blobby 2 [1001 0 1001 16 0 2 0 1] [1.2 0 0 0 0 1.2 0 0 0 0 1.2 0 {} 0 5 1  1.2 0 0 0 0 1.2 0 0 0 0 1.2 0 {dx} 0 5 1] [\"\"] \"varying float foo\" [0.2 0.8]",
            -dx
        )
    };
    let img = image(0, &blobs(1.2));
    let n = check(
        &img,
        |x, y| {
            for (cx, v) in [(-1.2, 0.2), (1.2, 0.8)] {
                if (x - cx).hypot(y) < 0.5 {
                    return Some([v; 3]);
                }
            }
            None
        },
        0.02,
    );
    assert!(n > 150, "{n} pixels");
    // overlapping (centres at x = -0.5 and 0.5): the value where the eye's
    // ray meets the surface, blended by the two fields there
    let img = image(0, &blobs(0.5));
    let fields = |x: f64, y: f64, dz: f64| {
        [-0.5, 0.5].map(|c: f64| {
            let r2 = ((x - c).powi(2) + y * y + dz * dz) / 1.44;
            if r2 < 1.0 {
                (1.0 - r2).powi(3)
            } else {
                0.0
            }
        })
    };
    let n = check(
        &img,
        |x, y| {
            if x.abs() > 0.3 || y.abs() > 0.2 {
                return None;
            }
            // the surface's depth by bisection: inside at dz = 0
            let (mut inside, mut outside) = (0.0, 1.2);
            for _ in 0..60 {
                let mid = 0.5 * (inside + outside);
                let f = fields(x, y, mid);
                if f[0] + f[1] > 0.421875 {
                    inside = mid;
                } else {
                    outside = mid;
                }
            }
            let [l, r] = fields(x, y, inside);
            Some([(0.2 * l + 0.8 * r) / (l + r); 3])
        },
        0.03,
    );
    assert!(n >= 20, "{n} pixels");
}

/// A flat NuPatch at z = 5 over x -1.6..1.6, y -1.2..1.2 (quadratic and
/// non-uniform in u, cubic in v, control points irregularly spaced in the
/// plane) whose vertex `pref` is its own control points: interpolated as
/// P (through the spline's basis, rationally where the weights are not
/// 1), it is the pixel's own position everywhere.
fn nupatch_pref(rational: bool) -> String {
    let xs = [-1.6, -1.0, 0.2, 0.7, 1.6];
    let ys = [-1.2, -0.1, 0.5, 1.2];
    let (mut pw, mut pref) = (String::new(), String::new());
    for (j, y) in ys.iter().enumerate() {
        for (i, x) in xs.iter().enumerate() {
            let w: f64 = if rational {
                [1.0, 3.0, 0.5, 2.5, 1.0][i] * [1.0, 2.0, 0.7, 1.0][j]
            } else {
                1.0
            };
            pw += &format!("{} {} {} {w}  ", x * w, y * w, 5.0 * w);
            pref += &format!("{x} {y} 5  ");
        }
    }
    format!(
        "NuPatch 5 3 [0 0 0 0.3 0.45 1 1 1] 0 1 4 4 [0 0 0 0 1 1 1 1] 0 1 \
         \"Pw\" [{pw}] \"vertex point pref\" [{pref}]"
    )
}

#[test]
fn vertex_points_on_nupatches_follow_the_spline_rational_or_not() {
    for rational in [false, true] {
        let img = image(2, &nupatch_pref(rational));
        let n = check(
            &img,
            |x, y| {
                (x.abs() < 1.55 && y.abs() < 1.15).then_some([x * 0.25 + 0.5, y * 0.25 + 0.5, 0.5])
            },
            0.03,
        );
        assert!(n > 1500, "rational {rational}: {n} pixels");
    }
}
