//! Primitive-variable colours, end to end: `tests/shading/primvar_color.rib`
//! shows four flat primitives with the unlit `constant` surface (Ci = Cs)
//! through an orthographic camera, so every covered pixel's colour is the
//! primitive's `Cs` where the pixel centre lies:
//!
//! - a subdivision mesh with *vertex* Cs linear in x (Catmull-Clark
//!   reproduces linear data, with `interpolateboundary` too, so the colour
//!   must stay that linear function of x),
//! - a subdivision mesh with *facevarying* Cs, red on one face and blue on
//!   the other at their shared vertices (a seam: no blend across it),
//! - a subdivision mesh with *uniform* Cs (green | grey),
//! - a bilinear patch with *varying* Cs (r = u, g = v).
//!
//! Each is checked in RSL (link and inline) and built-in shading, on the
//! pixels at least one pixel inside its region (edges are partly covered)
//! and away from its seam.

use reyes_pipeline::{Image, RenderSettings, Shading};
use reyes_tests::{render, workspace_root};

const W: u32 = 64;
const H: u32 = 48;

/// World (= camera) x, y of pixel (px, py)'s centre: ScreenWindow
/// -2 2 -1.5 1.5 over 64x48.
fn world(px: u32, py: u32) -> (f64, f64) {
    (
        -2.0 + (px as f64 + 0.5) * 4.0 / W as f64,
        1.5 - (py as f64 + 0.5) * 3.0 / H as f64,
    )
}

/// A primitive's rectangle and the colour it must show at (x, y) (`None`:
/// not checked there).
struct Region {
    what: &'static str,
    x: [f64; 2],
    y: [f64; 2],
    expected: fn(f64, f64) -> Option<[f64; 3]>,
}

/// `a` left of `seam`, `b` right of it, unchecked next to it (the
/// facevarying and uniform meshes' faces meet at their middle x).
fn split(x: f64, seam: f64, a: [f64; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    if (x - seam).abs() < 0.1 {
        None
    } else {
        Some(if x < seam { a } else { b })
    }
}

fn regions() -> Vec<Region> {
    vec![
        Region {
            what: "vertex Cs (subdivision mesh)",
            x: [-1.9, -0.1],
            y: [0.2, 1.3],
            expected: |x, _| {
                let r = (x + 1.9) / 1.8;
                Some([r, 0.25, 1.0 - r])
            },
        },
        Region {
            what: "facevarying Cs (subdivision mesh)",
            x: [0.1, 1.9],
            y: [0.2, 1.3],
            expected: |x, _| split(x, 1.0, [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        },
        Region {
            what: "uniform Cs (subdivision mesh)",
            x: [-1.9, -0.1],
            y: [-1.3, -0.2],
            expected: |x, _| split(x, -1.0, [0.0, 1.0, 0.0], [0.5, 0.5, 0.5]),
        },
        Region {
            what: "varying Cs (bilinear patch)",
            x: [0.1, 1.9],
            y: [-1.3, -0.2],
            expected: |x, y| Some([(x - 0.1) / 1.8, (y + 1.3) / 1.1, 0.0]),
        },
    ]
}

/// The largest colour error and the number of pixels checked in `region`.
fn worst(image: &Image, region: &Region) -> (f64, usize) {
    let inset = 4.0 / W as f64;
    let (mut worst, mut count) = (0.0f64, 0);
    for py in 0..H {
        for px in 0..W {
            let (x, y) = world(px, py);
            let inside = x > region.x[0] + inset
                && x < region.x[1] - inset
                && y > region.y[0] + inset
                && y < region.y[1] - inset;
            let Some(want) = (region.expected)(x, y).filter(|_| inside) else {
                continue;
            };
            let got = image.pixel(px, py);
            assert!(
                got[3] > 0.999,
                "{}: pixel ({px}, {py}) is not covered (alpha {})",
                region.what,
                got[3]
            );
            for c in 0..3 {
                worst = worst.max((got[c] as f64 - want[c]).abs());
            }
            count += 1;
        }
    }
    (worst, count)
}

#[test]
fn primitive_colours_of_every_class_reach_the_shaders() {
    let path = workspace_root().join("tests/shading/primvar_color.rib");
    let src = std::fs::read_to_string(&path).unwrap();
    let job = reyes::scene_builder::build(
        &[reyes::scene_builder::RibSource::new(
            path.display().to_string(),
            &src,
        )],
        &reyes::scene_builder::BuildOptions::with_overrides(&Default::default()),
    )
    .map(|b| b.job)
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))));
    assert!(
        job.warnings.is_empty(),
        "unexpected warnings: {:?}",
        job.warnings
            .iter()
            .map(|w| w.render(Some(&src)))
            .collect::<Vec<_>>()
    );
    for shading in [Shading::Link, Shading::Inline, Shading::Builtin] {
        let settings = RenderSettings {
            shading,
            ..Default::default()
        };
        let frame = render("primvar_color", &job.scene, &settings);
        assert_eq!((frame.image.width, frame.image.height), (W, H));
        for region in regions() {
            let (error, count) = worst(&frame.image, &region);
            println!(
                "{shading:?} {}: {count} pixels, worst error {error:.4}",
                region.what
            );
            assert!(count > 40, "{}: only {count} pixels checked", region.what);
            // measured on lavapipe: at most 0.0125 (the colour store's
            // shared-exponent rounding and micropolygon interpolation)
            assert!(
                error < 0.03,
                "{shading:?} {}: worst error {error}",
                region.what
            );
        }
    }
}
