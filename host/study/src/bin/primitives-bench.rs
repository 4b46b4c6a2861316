//! The primitive-family benchmark (issue 14): one generated scene per
//! family of geometric primitives — Bezier patches (the baseline), the
//! quadrics, polygons, rational NURBS, the teapot, curves, points and a
//! blobby — each filling about the same part of the frame, rendered with
//! the built-in plastic shader. Per family: the input primitives, the
//! patch records the scene builder made of them, micropolygons, median GPU
//! ms per frame and micropolygons per second, for the megakernel and
//! multipass in the same run.
//!
//! Two rows compare 2,000 teapots written out with 2,000 instances of
//! one (GPU instancing): the scene's GPU bytes and the frame time.
//!
//! One more row measures what a patch kind costs a scene that does not use
//! it: the Bezier scene again with a sphere and a rational NuPatch placed
//! behind the camera (culled in the first bound), so the quadric and
//! rational code is compiled into its pipelines (`SceneKinds`, gpu/
//! shaders.rs) while the pictures stay the same.
//!
//! `cargo run --release -p reyes-study --bin primitives-bench -- [--frames N]
//! [--res W H] [--spp N] [--warmup-ms MS]` from anywhere (the scenes are
//! generated).

use clap::Parser;
use reyes::scene_builder::{build, BuildOptions, Overrides, RibSource};
use reyes_pipeline::{Exec, RenderSettings, Shading};
use reyes_study::bench::{median, renderer_or_exit, warm_up};
use std::fmt::Write;

/// One scene per primitive family, both executors, in one run; prints a
/// Markdown table.
#[derive(Parser)]
#[command(name = "primitives-bench")]
struct Args {
    /// Timed frames per case (after the warm-up).
    #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u64).range(1..))]
    frames: u64,
    /// Resolution: width and height.
    #[arg(long, num_args = 2, value_names = ["W", "H"], default_values_t = [1280, 720])]
    res: Vec<u32>,
    /// Samples per pixel as x y.
    #[arg(long, num_args = 2, value_names = ["X", "Y"], default_values_t = [1, 1])]
    spp: Vec<u32>,
    /// Untimed frames for at least this long before each case's timed ones.
    #[arg(long, default_value_t = 300)]
    warmup_ms: u64,
    /// Only the families whose names contain this.
    #[arg(long)]
    only: Option<String>,
}

/// A frame around `world`: the camera looks down at the xy plane (z up)
/// over a 12 x 7 area.
fn scene(world: &str) -> String {
    format!(
        "Format 1280 720 1\nPixelSamples 1 1\nShadingRate 1\nProjection \"perspective\" \"fov\" 40\n\
         Clipping 0.1 1000\nTranslate 0 0 11\nRotate -150 1 0 0\nWorldBegin\n\
         LightSource \"ambientlight\" 1 \"intensity\" 0.2\n\
         LightSource \"distantlight\" 2 \"from\" [2 4 8] \"to\" [0 0 0]\n\
         Surface \"plastic\"\n{world}WorldEnd\n"
    )
}

/// Centres of an `nx` x `ny` grid over x -5..5, y -3..3.
fn grid(nx: usize, ny: usize) -> impl Iterator<Item = (f64, f64)> {
    (0..ny).flat_map(move |j| {
        (0..nx).map(move |i| {
            (
                -5.0 + 10.0 * (i as f64 + 0.5) / nx as f64,
                -3.0 + 6.0 * (j as f64 + 0.5) / ny as f64,
            )
        })
    })
}

/// A wavy height field.
fn height(x: f64, y: f64) -> f64 {
    0.3 * (1.3 * x).sin() * (1.1 * y).cos()
}

fn bezier_sheet() -> (String, usize) {
    // a 61 x 37 bicubic PatchMesh (Bezier basis, step 3): 20 x 12 patches
    let (nu, nv) = (61, 37);
    let mut p = String::new();
    for j in 0..nv {
        for i in 0..nu {
            let (x, y) = (
                -6.0 + 12.0 * i as f64 / (nu - 1) as f64,
                -3.5 + 7.0 * j as f64 / (nv - 1) as f64,
            );
            let _ = write!(p, "{x:.4} {y:.4} {:.4} ", height(x, y));
        }
    }
    (
        format!("Basis \"bezier\" 3 \"bezier\" 3\nPatchMesh \"bicubic\" {nu} \"nonperiodic\" {nv} \"nonperiodic\" \"P\" [{p}]\n"),
        1,
    )
}

fn quadrics() -> (String, usize) {
    let mut w = String::new();
    let shapes = [
        "Sphere 0.5 -0.5 0.5 360",
        "Torus 0.4 0.12 0 360 360",
        "Cylinder 0.4 -0.4 0.4 360",
        "Cone 0.8 0.45 360",
        "Hyperboloid 0.3 -0.3 -0.4 0.3 0.3 0.4 360",
        "Paraboloid 0.45 0 0.8 360",
        "Disk 0 0.45 360",
    ];
    let mut n = 0;
    for (k, (x, y)) in grid(10, 6).enumerate() {
        let _ = writeln!(
            w,
            "TransformBegin Translate {x} {y} 0 {} TransformEnd",
            shapes[k % shapes.len()]
        );
        n += 1;
    }
    (w, n)
}

fn polygons() -> (String, usize) {
    // a triangulated wavy sheet: 60 x 36 quads as 2 triangles each
    let (nx, ny) = (60, 36);
    let mut p = String::new();
    for j in 0..=ny {
        for i in 0..=nx {
            let (x, y) = (
                -6.0 + 12.0 * i as f64 / nx as f64,
                -3.5 + 7.0 * j as f64 / ny as f64,
            );
            let _ = write!(p, "{x:.4} {y:.4} {:.4} ", height(x, y));
        }
    }
    let (mut counts, mut verts) = (String::new(), String::new());
    for j in 0..ny {
        for i in 0..nx {
            let v = |a: usize, b: usize| (j + b) * (nx + 1) + i + a;
            let _ = write!(counts, "3 3 ");
            let _ = write!(
                verts,
                "{} {} {} {} {} {} ",
                v(0, 0),
                v(1, 0),
                v(1, 1),
                v(0, 0),
                v(1, 1),
                v(0, 1)
            );
        }
    }
    (
        format!("PointsPolygons [{counts}] [{verts}] \"P\" [{p}]\n"),
        2 * nx * ny,
    )
}

/// The rational quadratic unit circle: 9 homogeneous-weight control points
/// (x, y, weight) of four quarter arcs, knots [0 0 0 .25 .25 .5 .5 .75 .75 1 1 1].
const UNIT_CIRCLE: [(f64, f64, f64); 9] = {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    [
        (1.0, 0.0, 1.0),
        (1.0, 1.0, s),
        (0.0, 1.0, 1.0),
        (-1.0, 1.0, s),
        (-1.0, 0.0, 1.0),
        (-1.0, -1.0, s),
        (0.0, -1.0, 1.0),
        (1.0, -1.0, s),
        (1.0, 0.0, 1.0),
    ]
};

/// The classic rational NURBS sphere (quadratic, 9 x 5 control points).
fn nurbs_sphere(r: f64) -> String {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let circle = UNIT_CIRCLE;
    let arc = [
        (0.0, -1.0, 1.0),
        (1.0, -1.0, s),
        (1.0, 0.0, 1.0),
        (1.0, 1.0, s),
        (0.0, 1.0, 1.0),
    ];
    let mut pw = String::new();
    for (ar, az, aw) in arc {
        for (cx, cy, cw) in circle {
            let w = aw * cw;
            let _ = write!(
                pw,
                "{} {} {} {w} ",
                cx * ar * r * w,
                cy * ar * r * w,
                az * r * w
            );
        }
    }
    format!(
        "NuPatch 9 3 [0 0 0 0.25 0.25 0.5 0.5 0.75 0.75 1 1 1] 0 1 5 3 [0 0 0 0.5 0.5 1 1 1] 0 1 \"Pw\" [{pw}]"
    )
}

fn nurbs() -> (String, usize) {
    let sphere = nurbs_sphere(0.5);
    let mut w = String::new();
    let mut n = 0;
    for (x, y) in grid(10, 6) {
        let _ = writeln!(
            w,
            "TransformBegin Translate {x} {y} 0 {sphere} TransformEnd"
        );
        n += 1;
    }
    (w, n)
}

/// A wavy NuPatch sheet of 24 x 14 control points and order `order` in
/// both directions (uniform clamped knots); with `trimmed`, a trim loop
/// around its border and 12 round holes.
fn nupatch_sheet(order: usize, trimmed: bool) -> (String, usize) {
    let (nu, nv) = (24usize, 14usize);
    let knots = |n: usize| {
        let spans = n - order + 1;
        let mut k = vec![0.0; order];
        k.extend((1..spans).map(|i| i as f64 / spans as f64));
        k.extend(vec![1.0; order]);
        k.iter()
            .map(|x| format!("{x:.6}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let mut p = String::new();
    for j in 0..nv {
        for i in 0..nu {
            let (x, y) = (
                -6.0 + 12.0 * i as f64 / (nu - 1) as f64,
                -3.5 + 7.0 * j as f64 / (nv - 1) as f64,
            );
            let _ = write!(p, "{x:.4} {y:.4} {:.4} ", height(x, y));
        }
    }
    let mut w = String::new();
    if trimmed {
        // the border (linear) and 12 circles (rational quadratic)
        let unit = UNIT_CIRCLE;
        let (mut u, mut v, mut wt) = (String::new(), String::new(), String::new());
        for (a, b) in [
            (0.02, 0.02),
            (0.98, 0.02),
            (0.98, 0.98),
            (0.02, 0.98),
            (0.02, 0.02),
        ] {
            let _ = write!(u, "{a} ");
            let _ = write!(v, "{b} ");
            let _ = write!(wt, "1 ");
        }
        let mut knot = String::from("0 0 1 2 3 4 4 ");
        let holes: Vec<(f64, f64)> = (0..12)
            .map(|k| (0.125 + 0.25 * (k % 4) as f64, 0.17 + 0.33 * (k / 4) as f64))
            .collect();
        for &(cu, cv) in &holes {
            for (x, y, ww) in unit {
                let _ = write!(u, "{} ", (cu + 0.08 * x) * ww);
                let _ = write!(v, "{} ", (cv + 0.12 * y) * ww);
                let _ = write!(wt, "{ww} ");
            }
            knot += "0 0 0 .25 .25 .5 .5 .75 .75 1 1 1 ";
        }
        let n = holes.len();
        let _ = writeln!(
            w,
            "TrimCurve [{}] [2 {}] [{knot}] [0 {}] [4 {}] [5 {}] [{u}] [{v}] [{wt}]",
            "1 ".repeat(n + 1),
            "3 ".repeat(n),
            "0 ".repeat(n),
            "1 ".repeat(n),
            "9 ".repeat(n)
        );
    }
    let _ = writeln!(
        w,
        "NuPatch {nu} {order} [{}] 0 1 {nv} {order} [{}] 0 1 \"P\" [{p}]",
        knots(nu),
        knots(nv)
    );
    (w, 1)
}

fn teapots() -> (String, usize) {
    let mut w = String::new();
    let mut n = 0;
    for (x, y) in grid(4, 3) {
        let _ = writeln!(
            w,
            "TransformBegin Translate {x} {y} 0 Scale 0.33 0.33 0.33 Geometry \"teapot\" TransformEnd"
        );
        n += 1;
    }
    (w, n)
}

/// 2,000 small teapots (32 patches each), each turned its own way: as
/// `ObjectInstance`s of one definition (GPU instancing: one copy of the
/// patches) or with the teapot written out for each.
fn teapot_crowd(instanced: bool) -> (String, usize) {
    let mut w = String::new();
    if instanced {
        w += "ObjectBegin 1 Geometry \"teapot\" ObjectEnd\n";
    }
    let mut n = 0;
    for (k, (x, y)) in grid(50, 40).enumerate() {
        let draw = if instanced {
            "ObjectInstance 1"
        } else {
            "Geometry \"teapot\""
        };
        let _ = writeln!(
            w,
            "TransformBegin Translate {x} {y} 0 Rotate {} 0 0 1 Scale 0.05 0.05 0.05 {draw} TransformEnd",
            k * 37 % 360
        );
        n += 1;
    }
    (w, n)
}

/// A simple deterministic generator (no dependency for the benchmark).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn curves() -> (String, usize) {
    // 4000 cubic hairs (4 control points) rising from the plane
    let mut rng = Lcg(7);
    let n = 4000;
    let mut p = String::new();
    for _ in 0..n {
        let (x, y) = (-5.5 + 11.0 * rng.next(), -3.2 + 6.4 * rng.next());
        let (dx, dy) = (rng.next() - 0.5, rng.next() - 0.5);
        for k in 0..4 {
            let t = k as f64 / 3.0;
            let _ = write!(
                p,
                "{:.4} {:.4} {:.4} ",
                x + dx * t * t,
                y + dy * t * t,
                0.8 * t
            );
        }
    }
    let counts = "4 ".repeat(n);
    (
        format!("Basis \"bezier\" 3 \"bezier\" 3\nCurves \"cubic\" [{counts}] \"nonperiodic\" \"P\" [{p}] \"constantwidth\" 0.01\n"),
        n,
    )
}

fn points() -> (String, usize) {
    let mut rng = Lcg(11);
    let n = 20000;
    let mut p = String::new();
    for _ in 0..n {
        let (x, y) = (-5.5 + 11.0 * rng.next(), -3.2 + 6.4 * rng.next());
        let _ = write!(p, "{x:.4} {y:.4} {:.4} ", height(x, y));
    }
    (format!("Points \"P\" [{p}] \"constantwidth\" 0.06\n"), n)
}

fn blobby() -> (String, usize) {
    // 24 ellipsoids added into one field
    let mut rng = Lcg(5);
    let n = 24;
    let (mut code, mut floats) = (String::new(), String::new());
    for k in 0..n {
        let (x, y, s) = (
            -4.5 + 9.0 * rng.next(),
            -2.5 + 5.0 * rng.next(),
            1.0 + 1.2 * rng.next(),
        );
        let _ = write!(code, "1001 {} ", k * 16);
        let _ = write!(floats, "{s} 0 0 0 0 {s} 0 0 0 0 {s} 0 {x} {y} 0 1 ");
    }
    let _ = write!(code, "0 {n} ");
    for k in 0..n {
        let _ = write!(code, "{k} ");
    }
    (format!("Blobby {n} [{code}] [{floats}] [\"\"]\n"), 1)
}

/// The Bezier sheet with a sphere and a rational NuPatch behind the
/// camera: every kind compiled in, nothing more drawn.
fn bezier_all_kinds() -> (String, usize) {
    let (sheet, n) = bezier_sheet();
    (
        format!(
            "{sheet}TransformBegin Translate 0 -40 40 Sphere 1 -1 1 360 {} TransformEnd\n",
            nurbs_sphere(1.0)
        ),
        n,
    )
}

/// A family's scene maker: its world block and how many primitives it has.
type Family = (&'static str, fn() -> (String, usize));

fn fail(m: String) -> ! {
    eprintln!("primitives-bench: {m}");
    std::process::exit(1)
}

/// 60 pairs of spheres, a bite out of each: as plain spheres, or each pair
/// a `SolidBegin "difference"` (what resolving solids costs).
fn sphere_pairs(solid: bool) -> (String, usize) {
    let mut w = String::new();
    let big = "Sphere 0.5 -0.5 0.5 360";
    let bite = "Translate 0.25 0.2 -0.3 Sphere 0.3 -0.3 0.3 360";
    for (x, y) in grid(10, 6) {
        let pair = if solid {
            format!(
                "SolidBegin \"difference\" SolidBegin \"primitive\" {big} SolidEnd \
                 SolidBegin \"primitive\" {bite} SolidEnd SolidEnd"
            )
        } else {
            format!("{big} {bite}")
        };
        let _ = writeln!(w, "TransformBegin Translate {x} {y} 0 {pair} TransformEnd");
    }
    (w, 120)
}

fn main() {
    let args = Args::parse();
    let frames = args.frames as usize;
    let families: [Family; 17] = [
        ("Bezier PatchMesh", bezier_sheet),
        ("Bezier PatchMesh + unused kinds", bezier_all_kinds),
        ("quadrics", quadrics),
        ("PointsPolygons", polygons),
        ("NuPatch (rational)", nurbs),
        ("Geometry teapot", teapots),
        ("Curves", curves),
        ("Points", points),
        ("Blobby", blobby),
        ("NuPatch sheet, order 4", || nupatch_sheet(4, false)),
        ("NuPatch sheet, order 6 (Bezier nets)", || {
            nupatch_sheet(6, false)
        }),
        ("NuPatch sheet, order 12 (Bezier nets)", || {
            nupatch_sheet(12, false)
        }),
        ("NuPatch sheet, order 4, trimmed (13 loops)", || {
            nupatch_sheet(4, true)
        }),
        ("sphere pairs", || sphere_pairs(false)),
        ("sphere pairs as solids (difference)", || sphere_pairs(true)),
        ("2,000 teapots as copies", || teapot_crowd(false)),
        ("2,000 teapots as instances", || teapot_crowd(true)),
    ];
    let mut renderer = renderer_or_exit("primitives-bench");
    println!("adapter: {}\n", renderer.adapter());
    println!(
        "{}x{}, {} sample(s) per pixel, ShadingRate 1, built-in plastic; {frames} frames after {} ms of warm-up, median\n",
        args.res[0],
        args.res[1],
        args.spp[0] * args.spp[1],
        args.warmup_ms
    );
    println!("| family | input primitives | patch records | scene GPU MB | exec | micropolygons | GPU ms/frame | Mmp/s | slices | pipeline build ms |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (name, make) in families {
        if args
            .only
            .as_ref()
            .is_some_and(|o| !name.contains(o.as_str()))
        {
            continue;
        }
        let (world, inputs) = make();
        let src = scene(&world);
        let overrides = Overrides {
            world: None,
            resolution: Some([args.res[0], args.res[1]]),
            pixel_samples: Some([args.spp[0], args.spp[1]]),
            ..Overrides::default()
        };
        let job = build(
            &[RibSource::new(format!("{name}.rib"), &src)],
            &BuildOptions::with_overrides(&overrides),
        )
        .map(|b| b.job)
        .unwrap_or_else(|e| fail(e.render(Some(&src))));
        for w in &job.warnings {
            eprintln!("{name}: {w}");
        }
        let records =
            job.scene.patches.len() + job.scene.quadrics.len() + job.scene.bezier_nets.len();
        for exec in [Exec::Megakernel, Exec::Multipass] {
            // a new renderer per case (see reyes_study::bench)
            renderer = renderer_or_exit("primitives-bench");
            let prepared = renderer
                .prepare(&job.scene)
                .unwrap_or_else(|e| fail(format!("{name}: {e}")));
            let settings = RenderSettings {
                exec,
                shading: Shading::Builtin,
                ..Default::default()
            };
            let build_ms = renderer.build_pipelines(&prepared, &settings);
            let warmup = std::time::Duration::from_millis(args.warmup_ms);
            warm_up(&mut renderer, &prepared, &settings, 1, warmup)
                .unwrap_or_else(|e| fail(format!("{name}: {e}")));
            let mut gpu = Vec::new();
            let mut last = None;
            for _ in 0..frames {
                let f = renderer
                    .render_prepared(&prepared, &settings)
                    .unwrap_or_else(|e| fail(format!("{name}: {e}")));
                gpu.push(f.stats.gpu_ms);
                last = Some(f.stats);
            }
            let s = last.expect("at least one frame");
            let g = median(&gpu);
            println!(
                "| {name} | {inputs} | {records} | {:.2} | {} | {} | {g:.3} | {:.3} | {} | {build_ms:.0} |",
                prepared.gpu_bytes() as f64 / 1e6,
                s.exec,
                s.micropolygons,
                s.micropolygons as f64 / (g * 1e3),
                s.slices,
            );
        }
    }
}
