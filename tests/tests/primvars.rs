//! Primitive variables reach the shader parameters of their names (RISpec:
//! they override the instance's values), interpolated per class, on every
//! kind that carries them: `tests/shading/shaders/showprimvar.sl` shows a
//! float `foo`, a color `bar` or a point `pref`, and each pixel is checked
//! against the value the class and the primitive's (u, v) give there, in
//! link and in inline mode (which must not fold a fed parameter). The
//! image keeps colours in 0..1 at about 8-bit steps (the packed colour of
//! the z-test), hence the tolerances.

use reyes::scene_builder::{build, BuildOptions, RibSource};
use reyes_pipeline::{Image, RenderSettings, Shading, SubdivKinds};
use reyes_tests::{render, workspace_root};

const W: u32 = 64;
const H: u32 = 48;

/// Renders `world` (orthographic, world = camera space, ScreenWindow
/// -2 2 -1.5 1.5) with `showprimvar` showing `which`, in both modes
/// (which must agree).
fn image(which: u32, world: &str) -> Image {
    image_in(which, world, SubdivKinds::All, 0.5)
}

/// [`image`] with subdivision faces starting as `kinds` says, at `rate`.
fn image_in(which: u32, world: &str, kinds: SubdivKinds, rate: f64) -> Image {
    let shaders = workspace_root().join("tests/shading/shaders");
    let src = format!(
        "Option \"searchpath\" \"shader\" [\"{}:@\"]\nFormat {W} {H} 1\nPixelSamples 2 2\n\
         PixelFilter \"box\" 1 1\nShadingRate {rate}\nProjection \"orthographic\"\nScreenWindow -2 2 -1.5 1.5\n\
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
                subdiv_kinds: kinds,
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

/// The Greville abscissae of a knot vector of a spline of `order`: a
/// spline whose control points sit there is linear in its parameter.
fn greville(knots: &[f64], order: usize) -> Vec<f64> {
    let p = order - 1;
    (0..knots.len() - order)
        .map(|i| knots[i + 1..=i + p].iter().sum::<f64>() / p as f64)
        .collect()
}

/// A flat order-5 (degree 4: a Bezier net on the GPU) by order-4 NuPatch
/// at z = 5 over x -1.6..1.6, y -1.2..1.2, two spans in u (knot 0.45),
/// whose control points sit at their Greville abscissae (so x and y are
/// linear in u and v), with `extra` variables.
fn high_order_nupatch(rational: bool, extra: &str) -> String {
    nupatch_of_order(5, rational, extra)
}

/// The same NuPatch of order `order_u` in u.
fn nupatch_of_order(order_u: usize, rational: bool, extra: &str) -> String {
    let mut uk = vec![0.0; order_u];
    uk.push(0.45);
    uk.extend(vec![1.0; order_u]);
    let vk = [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0];
    let (gu, gv) = (greville(&uk, order_u), greville(&vk, 4));
    let (mut pw, mut pref) = (String::new(), String::new());
    for (j, v) in gv.iter().enumerate() {
        for (i, u) in gu.iter().enumerate() {
            let (x, y) = (-1.6 + 3.2 * u, -1.2 + 2.4 * v);
            let w: f64 = if rational {
                [1.0, 3.0, 0.5, 2.5, 1.2, 1.0][i % 6] * [1.0, 2.0, 0.7, 1.0][j]
            } else {
                1.0
            };
            pw += &format!("{} {} {} {w}  ", x * w, y * w, 5.0 * w);
            pref += &format!("{x} {y} 5  ");
        }
    }
    let knots = |k: &[f64]| {
        k.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    format!(
        "NuPatch {} {order_u} [{}] 0 1 4 4 [{}] 0 1 \"Pw\" [{pw}] \"vertex point pref\" [{pref}] {extra}",
        gu.len(),
        knots(&uk),
        knots(&vk)
    )
}

#[test]
fn every_class_reaches_shaders_on_nupatches_of_high_order() {
    // vertex: through the net's own basis, rational or not, up to nets of
    // 20 x 4 = 80 control values (order 20)
    for (order_u, rational) in [(5, false), (5, true), (20, false), (20, true)] {
        let img = image(2, &nupatch_of_order(order_u, rational, ""));
        let n = check(
            &img,
            |x, y| {
                (x.abs() < 1.55 && y.abs() < 1.15).then_some([x * 0.25 + 0.5, y * 0.25 + 0.5, 0.5])
            },
            0.03,
        );
        assert!(n > 1500, "order {order_u}, rational {rational}: {n} pixels");
    }
    // varying: bilinear over each segment (corners at knots 0, 0.45, 1)
    let foo = [0.0, 0.6, 1.0, 0.3, 0.9, 0.2];
    let list = foo.map(|x| x.to_string()).join(" ");
    let img = image(
        0,
        &high_order_nupatch(false, &format!("\"varying float foo\" [{list}]")),
    );
    let n = check(
        &img,
        |x, y| {
            let (u, v) = ((x + 1.6) / 3.2, (y + 1.2) / 2.4);
            if !(0.01..0.99).contains(&u) || !(0.01..0.99).contains(&v) {
                return None;
            }
            let (k, f) = if u < 0.45 {
                (0, u / 0.45)
            } else {
                (1, (u - 0.45) / 0.55)
            };
            let row = |r: usize| foo[3 * r + k] * (1.0 - f) + foo[3 * r + k + 1] * f;
            Some([row(0) * (1.0 - v) + row(1) * v; 3])
        },
        0.02,
    );
    assert!(n > 1500, "varying: {n} pixels");
    // uniform: one value per segment
    let img = image(
        0,
        &high_order_nupatch(false, "\"uniform float foo\" [0.25 0.75]"),
    );
    let n = check(
        &img,
        |x, y| {
            let u = (x + 1.6) / 3.2;
            ((u - 0.45).abs() > 0.03 && x.abs() < 1.55 && y.abs() < 1.15)
                .then_some([if u < 0.45 { 0.25 } else { 0.75 }; 3])
        },
        0.004,
    );
    assert!(n > 1500, "uniform: {n} pixels");
}

/// A flat 3 x 3-face SubdivisionMesh at z = 5 over x -1.8..1.8, y
/// -1.2..1.2 (vertex (i, j) at index 4j + i), boundaries sharp, with
/// `extra` variables.
fn grid_mesh(extra: &str) -> String {
    let mut faces = String::new();
    for j in 0..3 {
        for i in 0..3 {
            let v = |a: usize, b: usize| 4 * (j + b) + i + a;
            faces += &format!("{} {} {} {}  ", v(0, 0), v(1, 0), v(1, 1), v(0, 1));
        }
    }
    let points: String = (0..16)
        .map(|k| {
            format!(
                "{} {} 5  ",
                -1.8 + 1.2 * (k % 4) as f64,
                -1.2 + 0.8 * (k / 4) as f64
            )
        })
        .collect();
    format!(
        "SubdivisionMesh \"catmull-clark\" [4 4 4 4 4 4 4 4 4] [{faces}] \
         [\"interpolateboundary\"] [1 0] [1] [] \"P\" [{points}] {extra}"
    )
}

#[test]
fn every_class_reaches_shaders_on_subdivision_meshes() {
    // each way the faces start, at a rate that splits them (the children
    // read their face's values)
    for kinds in [
        SubdivKinds::All,
        SubdivKinds::InitAll,
        SubdivKinds::OnlyBorder,
    ] {
        subdivision_mesh_classes(|which, world| image_in(which, world, kinds, 0.05));
    }
}

fn subdivision_mesh_classes(image: impl Fn(u32, &str) -> Image) {
    // vertex: refined with the mesh; P itself gives each pixel its place
    let points: String = (0..16)
        .map(|k| {
            format!(
                "{} {} 5  ",
                -1.8 + 1.2 * (k % 4) as f64,
                -1.2 + 0.8 * (k / 4) as f64
            )
        })
        .collect();
    let img = image(2, &grid_mesh(&format!("\"vertex point pref\" [{points}]")));
    let n = check(
        &img,
        |x, y| (x.abs() < 1.75 && y.abs() < 1.15).then_some([x * 0.25 + 0.5, y * 0.25 + 0.5, 0.5]),
        0.03,
    );
    assert!(n > 2000, "vertex: {n} pixels");
    // the middle face (vertices 5, 6, 10, 9): varying bilinear over it,
    // facevarying per corner, uniform per face
    let inside = |x: f64, y: f64| {
        let (s, t) = ((x + 0.6) / 1.2, (y + 0.4) / 0.8);
        ((0.05..0.95).contains(&s) && (0.05..0.95).contains(&t)).then_some((s, t))
    };
    let bilinear = |c: [f64; 4], s: f64, t: f64| {
        (c[0] * (1.0 - s) + c[1] * s) * (1.0 - t) + (c[3] * (1.0 - s) + c[2] * s) * t
    };
    let varying: Vec<f64> = (0..16).map(|k| ((k * 7 + 3) % 11) as f64 / 10.0).collect();
    let list = varying
        .iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(" ");
    let img = image(0, &grid_mesh(&format!("\"varying float foo\" [{list}]")));
    let c = [varying[5], varying[6], varying[10], varying[9]];
    let n = check(
        &img,
        |x, y| inside(x, y).map(|(s, t)| [bilinear(c, s, t); 3]),
        0.02,
    );
    assert!(n > 100, "varying: {n} pixels");
    let fv: Vec<f64> = (0..36).map(|k| ((k * 5 + 1) % 13) as f64 / 12.0).collect();
    let list = fv
        .iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(" ");
    let img = image(
        0,
        &grid_mesh(&format!("\"facevarying float foo\" [{list}]")),
    );
    let c = [fv[16], fv[17], fv[18], fv[19]];
    let n = check(
        &img,
        |x, y| inside(x, y).map(|(s, t)| [bilinear(c, s, t); 3]),
        0.02,
    );
    assert!(n > 100, "facevarying: {n} pixels");
    let uniform: Vec<f64> = (0..9).map(|k| k as f64 / 8.0).collect();
    let list = uniform
        .iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(" ");
    let img = image(0, &grid_mesh(&format!("\"uniform float foo\" [{list}]")));
    let n = check(
        &img,
        |x, y| {
            let (fx, fy) = ((x + 1.8) / 1.2, (y + 1.2) / 0.8);
            let near_edge = (fx - fx.round()).abs() < 0.05 || (fy - fy.round()).abs() < 0.05;
            (!near_edge && x.abs() < 1.75 && y.abs() < 1.15)
                .then(|| [uniform[fy as usize * 3 + fx as usize]; 3])
        },
        0.004,
    );
    assert!(n > 1000, "uniform: {n} pixels");
}

#[test]
fn vertex_variables_on_curved_subdivision_meshes_are_refined_with_the_surface() {
    // pref = P on a bent grid (its middle face regular: a Bezier twin
    // where the faces start so) and on a cube (every face irregular):
    // refined as the surface is, pref is the shaded point itself (which 3
    // shows (pref - P) * 10 + 0.5)
    let mut points = String::new();
    for k in 0..16 {
        let (i, j) = ((k % 4) as f64, (k / 4) as f64);
        let z = 5.0 + 0.5 * ((i - 1.5) * (i - 1.5) - 0.6 * (j - 1.5) * (j - 1.5)) / 2.25;
        points += &format!("{} {} {z}  ", -1.8 + 1.2 * i, -1.2 + 0.8 * j);
    }
    let bent = grid_mesh(&format!("\"vertex point pref\" [{points}]")).replace(
        &(0..16)
            .map(|k| {
                format!(
                    "{} {} 5  ",
                    -1.8 + 1.2 * (k % 4) as f64,
                    -1.2 + 0.8 * (k / 4) as f64
                )
            })
            .collect::<String>(),
        &points,
    );
    let cube_p = "-1 -1 1  1 -1 1  -1 1 1  1 1 1  -1 1 -1  1 1 -1  -1 -1 -1  1 -1 -1";
    let cube = format!(
        "TransformBegin\nTranslate 0 0 5\nRotate 30 1 0 0\nRotate 40 0 1 0\n\
         SubdivisionMesh \"catmull-clark\" [4 4 4 4 4 4] \
         [0 1 3 2  2 3 5 4  4 5 7 6  6 7 1 0  1 7 5 3  6 0 2 4] [] [] [] [] \
         \"P\" [{cube_p}] \"vertex point pref\" [{cube_p}]\nTransformEnd"
    );
    for (name, world) in [("bent grid", &bent), ("cube", &cube)] {
        for kinds in [
            SubdivKinds::All,
            SubdivKinds::InitAll,
            SubdivKinds::OnlyBorder,
        ] {
            let img = image_in(3, world, kinds, 0.1);
            let n = check(&img, |_, _| Some([0.5; 3]), 0.02);
            println!("{name}, {kinds:?}: {n} pixels within 0.002 of P");
            assert!(n > 500, "{name}, {kinds:?}: {n} pixels");
        }
    }
}

#[test]
fn standard_variables_of_every_class_reach_the_shading_globals() {
    // a flat bicubic Bezier patch over the square whose control points sit
    // evenly, so (u, v) is linear in (x, y); vertex values i/3 and j/3 are
    // the Bezier form of u and v
    let mut p = String::new();
    let mut ramp = String::new();
    let mut st = String::new();
    for j in 0..4 {
        for i in 0..4 {
            let (u, v) = (f64::from(i) / 3.0, f64::from(j) / 3.0);
            p += &format!("{} {} 5  ", -1.8 + 3.6 * u, -1.2 + 2.4 * v);
            ramp += &format!("{u} {v} 0.5  ");
            st += &format!("{} {}  ", 1.0 - u, v * 0.5);
        }
    }
    let linear = |x: f64, y: f64| uv(x, y);
    for (which, var, want) in [
        (6, format!("\"vertex color Cs\" [{ramp}]"), [1.0, 1.0, 0.5]),
        (5, format!("\"vertex color Os\" [{ramp}]"), [1.0, 1.0, 0.5]),
        (
            4,
            format!("\"vertex float[2] st\" [{st}]"),
            [-1.0, 0.5, 0.0],
        ),
    ] {
        let img = image(which, &format!("Patch \"bicubic\" \"P\" [{p}] {var}"));
        let n = check(
            &img,
            |x, y| {
                linear(x, y).map(|(u, v)| {
                    if want[0] < 0.0 {
                        [1.0 - u, v * want[1], 0.0]
                    } else {
                        [u, v, 0.5]
                    }
                })
            },
            0.02,
        );
        assert!(n > 1500, "{var}: {n} pixels");
    }
    // varying Os on a bilinear patch: bilinear
    let img = image(
        5,
        &format!("{SQUARE} \"varying color Os\" [0 0 0  1 0 0  0 1 0  1 1 1]"),
    );
    let n = check(&img, |x, y| uv(x, y).map(|(u, v)| [u, v, u * v]), 0.02);
    assert!(n > 1500, "varying Os: {n} pixels");
    // uniform st on a 2x1 patch mesh: one pair per patch
    let img = image(
        4,
        "PatchMesh \"bilinear\" 3 \"nonperiodic\" 2 \"nonperiodic\" \"P\" [-1.8 -1.2 5  0 -1.2 5  1.8 -1.2 5  \
         -1.8 1.2 5  0 1.2 5  1.8 1.2 5] \"uniform float[2] st\" [0.2 0.3  0.9 0.4]",
    );
    let n = check(
        &img,
        |x, y| {
            uv(x, y)
                .filter(|(u, _)| (u - 0.5).abs() > 0.03)
                .map(|(u, _)| {
                    if u < 0.5 {
                        [0.2, 0.3, 0.0]
                    } else {
                        [0.9, 0.4, 0.0]
                    }
                })
        },
        0.004,
    );
    assert!(n > 1000, "uniform st: {n} pixels");
    // Os on a subdivision mesh (vertex: refined with it; a linear ramp
    // stays linear) and varying Os on a polygon
    let os: String = (0..16)
        .map(|k| format!("{} 0.5 0.5  ", f64::from(k % 4) / 3.0))
        .collect();
    let img = image(5, &grid_mesh(&format!("\"vertex color Os\" [{os}]")));
    let n = check(
        &img,
        |x, y| (x.abs() < 1.75 && y.abs() < 1.15).then_some([(x + 1.8) / 3.6, 0.5, 0.5]),
        0.02,
    );
    assert!(n > 1500, "subdivision Os: {n} pixels");
    let img = image(
        5,
        "Polygon \"P\" [-1.8 -1.2 5  1.8 -1.2 5  1.8 1.2 5  -1.8 1.2 5] \
         \"varying color Os\" [0 0 0  1 0 0  1 1 0  0 1 0]",
    );
    let n = check(&img, |x, y| uv(x, y).map(|(u, v)| [u, v, 0.0]), 0.02);
    assert!(n > 1500, "polygon Os: {n} pixels");
    // vertex Cs on a high-order NuPatch (control values at the Greville
    // points: linear)
    let uk = [0.0, 0.0, 0.0, 0.0, 0.0, 0.45, 1.0, 1.0, 1.0, 1.0, 1.0];
    let vk = [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0];
    let cs: String = greville(&vk, 4)
        .iter()
        .flat_map(|v| {
            greville(&uk, 5)
                .into_iter()
                .map(move |u| format!("{u} {v} 0.5  "))
        })
        .collect();
    let img = image(
        6,
        &high_order_nupatch(false, &format!("\"vertex color Cs\" [{cs}]")),
    );
    let n = check(
        &img,
        |x, y| {
            (x.abs() < 1.55 && y.abs() < 1.15).then_some([(x + 1.6) / 3.2, (y + 1.2) / 2.4, 0.5])
        },
        0.02,
    );
    assert!(n > 1500, "NuPatch Cs: {n} pixels");
    // s on points (one per point) and along a curve (vertex: linear)
    let img = image(
        4,
        "Points \"P\" [-1 0 5  1 0 5] \"constantwidth\" [1.2] \"varying float s\" [0.25 0.75]",
    );
    for (x, want) in [(-1.0, 0.25), (1.0, 0.75)] {
        let px = ((x + 2.0) / 4.0 * f64::from(W)) as u32;
        let got = img.pixel(px, H / 2)[0];
        assert!(
            (f64::from(got) - want).abs() < 0.01,
            "point at {x}: s {got}, expected {want}"
        );
    }
    let img = image(
        4,
        "Curves \"linear\" [2] \"nonperiodic\" \"P\" [-1.5 0 5  1.5 0 5] \"constantwidth\" [0.8] \"vertex float s\" [0 1]",
    );
    let mut n = 0;
    for px in 0..W {
        let (x, _) = centre(px, H / 2);
        let p = img.pixel(px, H / 2);
        if x.abs() < 1.4 && p[3] > 0.999 {
            let want = (x + 1.5) / 3.0;
            assert!(
                (f64::from(p[0]) - want).abs() < 0.02,
                "curve at {x}: s {}, expected {want}",
                p[0]
            );
            n += 1;
        }
    }
    assert!(n > 30, "curve s: {n} pixels");
}
