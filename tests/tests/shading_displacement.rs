//! Displacement shaders: a displaced patch's silhouette matches the
//! analytic one, and `displacementbound` keeps displaced geometry from
//! being culled, with a counted warning when the shader exceeds it.
//!
//! `tests/shading/displace.rib`: the square [-1, 1]^2 at camera z = 10 is
//! pushed towards the eye by h(u) = 2 + sin(2 PI u), u = (x + 1) / 2, so
//! the column of the square at x projects to screen x = f x / (10 - h) and
//! covers |screen y| <= f / (10 - h) (f = 1 / tan(fov / 2)).

use reyes_pipeline::{RenderSettings, Scene, Shading};
use reyes_tests::{render, workspace_root};

const W: u32 = 96;
const H: u32 = 72;

fn scene(bound: f64) -> Scene {
    let path = workspace_root().join("tests/shading/displace.rib");
    let src = std::fs::read_to_string(&path)
        .unwrap()
        .replace("@BOUND@", &bound.to_string());
    match reyes::scene_builder::build(
        &[reyes::scene_builder::RibSource::new(
            path.display().to_string(),
            &src,
        )],
        &reyes::scene_builder::BuildOptions::with_overrides(&Default::default()),
    )
    .map(|b| b.job)
    {
        Ok(job) => job.scene,
        Err(e) => panic!("{}", e.render(Some(&src))),
    }
}

fn focal() -> f64 {
    1.0 / 20f64.to_radians().tan()
}

/// Whether screen point (sx, sy) is covered by the displaced square
/// (`displaced` false: by the flat one).
fn inside(sx: f64, sy: f64, displaced: bool) -> bool {
    let f = focal();
    let h = |x: f64| {
        if displaced {
            2.0 + (std::f64::consts::PI * (x + 1.0)).sin()
        } else {
            0.0
        }
    };
    let g = |x: f64| f * x / (10.0 - h(x));
    if sx < g(-1.0) || sx > g(1.0) {
        return false;
    }
    // g is increasing (|x h'| < 10 - h): bisect for the column at sx
    let (mut lo, mut hi) = (-1.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if g(mid) < sx {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    sy.abs() <= f / (10.0 - h(0.5 * (lo + hi)))
}

/// Analytic coverage of every pixel (16x16 point samples per pixel).
fn coverage(displaced: bool) -> Vec<f64> {
    let aspect = W as f64 / H as f64;
    let mut out = Vec::with_capacity((W * H) as usize);
    for y in 0..H {
        for x in 0..W {
            let mut n = 0;
            for j in 0..16 {
                for i in 0..16 {
                    let px = x as f64 + (i as f64 + 0.5) / 16.0;
                    let py = y as f64 + (j as f64 + 0.5) / 16.0;
                    let sx = -aspect + 2.0 * aspect * px / W as f64;
                    let sy = 1.0 - 2.0 * py / H as f64;
                    n += inside(sx, sy, displaced) as u32;
                }
            }
            out.push(n as f64 / 256.0);
        }
    }
    out
}

/// Sum of |a - b| over the pixels, relative to the area of `b`.
fn area_error(a: &[f64], b: &[f64]) -> f64 {
    let diff: f64 = a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum();
    diff / b.iter().sum::<f64>()
}

#[test]
fn displaced_silhouette_matches_the_analytic_curve() {
    let expected = coverage(true);
    let flat = coverage(false);
    // the test can fail: the flat square's silhouette is far off
    let flat_error = area_error(&flat, &expected);
    assert!(
        flat_error > 0.3,
        "flat vs displaced differ by only {flat_error}"
    );
    for shading in [Shading::Link, Shading::Inline] {
        let settings = RenderSettings {
            shading,
            ..Default::default()
        };
        let frame = render("displaced square", &scene(3.0), &settings);
        let alpha: Vec<f64> = frame.image.rgba.chunks(4).map(|p| p[3] as f64).collect();
        let error = area_error(&alpha, &expected);
        println!(
            "{shading:?}: silhouette area error {error:.4} (flat square: {flat_error:.3}); \
             over-bound points {}",
            frame.stats.displacement_over_bound
        );
        assert!(
            error < 0.02,
            "{shading:?}: displaced silhouette off by {error}"
        );
        assert_eq!(
            frame.stats.displacement_over_bound, 0,
            "bound 3 holds h <= 3"
        );
    }
}

#[test]
fn exceeding_the_displacement_bound_is_counted() {
    let frame = render("bound too small", &scene(1.0), &RenderSettings::default());
    let over = frame.stats.displacement_over_bound;
    println!("bound 1: {over} points moved farther");
    assert!(over > 0);
    assert!(frame
        .stats
        .warnings()
        .iter()
        .any(|w| w.contains("displacementbound")));
}
