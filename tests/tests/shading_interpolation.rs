//! `ShadingInterpolation`, end to end (`tests/shading/shading_interpolation.rib`):
//! two patches with the same red ramp in u, the left one "smooth" (the
//! default), the right one "constant". Along a row, the smooth ramp takes
//! a new value at nearly every pixel; the constant one is a staircase of
//! one value per micropolygon, each the ramp's value at the micropolygon's
//! first (lower-u) grid point, so never above the smooth ramp there.
//! Built-in and RSL shading, both executors (which must agree exactly).

use reyes_pipeline::{Exec, Image, RenderSettings, Shading};
use reyes_tests::{load_scene, render, workspace_root};

const W: u32 = 64;
const ROW: u32 = 16;

/// World x of pixel column `px`'s centre: ScreenWindow -2 2 over 64.
fn world_x(px: u32) -> f64 {
    -2.0 + (px as f64 + 0.5) * 4.0 / W as f64
}

/// (u, red) along the middle row for the patch spanning `x0..x0 + 1.8`,
/// a pixel inside its edges.
fn ramp(image: &Image, x0: f64) -> Vec<(f64, f64)> {
    (0..W)
        .filter_map(|px| {
            let u = (world_x(px) - x0) / 1.8;
            (0.05..0.95).contains(&u).then(|| {
                let p = image.pixel(px, ROW);
                assert!(p[3] > 0.999, "pixel ({px}, {ROW}) is not covered");
                (u, f64::from(p[0]))
            })
        })
        .collect()
}

/// How many different values (to 1e-3) the ramp takes.
fn distinct(ramp: &[(f64, f64)]) -> usize {
    let mut v: Vec<i64> = ramp
        .iter()
        .map(|&(_, r)| (r * 1e3).round() as i64)
        .collect();
    v.dedup();
    v.len()
}

#[test]
fn constant_shading_gives_one_colour_per_micropolygon() {
    let path = workspace_root().join("tests/shading/shading_interpolation.rib");
    let scene = load_scene(&path, &Default::default());
    let flags: Vec<bool> = scene
        .patches
        .iter()
        .map(|p| scene.attributes[p.attributes as usize].constant_shading)
        .collect();
    assert_eq!(flags, [false, true]);
    for shading in [Shading::Builtin, Shading::Link] {
        let mut images = Vec::new();
        for exec in [Exec::Megakernel, Exec::Multipass] {
            let settings = RenderSettings {
                shading,
                exec,
                ..Default::default()
            };
            images.push(render("shading_interpolation", &scene, &settings).image);
        }
        assert_eq!(images[0], images[1], "{shading:?}: the executors differ");
        let image = &images[0];
        let smooth = ramp(image, -1.9);
        let constant = ramp(image, 0.1);
        let (ns, nc) = (distinct(&smooth), distinct(&constant));
        println!(
            "{shading:?}: smooth {ns} values, constant {nc} values over {} pixels",
            constant.len()
        );
        assert!(
            ns + 3 >= smooth.len(),
            "{shading:?}: the smooth ramp has only {ns} values"
        );
        // about 8 micropolygons across the patch
        assert!(
            (4..=12).contains(&nc),
            "{shading:?}: the constant ramp has {nc} values"
        );
        for w in constant.windows(2) {
            assert!(
                w[1].1 >= w[0].1 - 1e-3,
                "{shading:?}: the staircase goes down: {w:?}"
            );
        }
        for &(u, r) in &constant {
            // the value at the micropolygon's lower-u corner: at most the
            // ramp here, at least it a micropolygon (1/4 of the patch at
            // the coarsest dice) back; 0.01 for the colour store's rounding
            assert!(
                r <= u + 0.01 && r >= u - 0.25,
                "{shading:?}: u {u:.3}, red {r:.3}"
            );
        }
    }
}
