//! RSL that other RenderMan compilers accept beyond the RISpec
//! (`rslc/COMPAT.md`) renders as they render it. Parameter defaults that
//! are expressions are evaluated in order where the RIB does not give the
//! parameter (`tests/shading/shaders/exprdefault.sl`). A uniform loop
//! counter whose loop also stops on a varying condition (the classic fBm
//! loop) is varying: each point counts its own iterations
//! (`tests/shading/shaders/octaves.sl`: ceil(8 s) of them). Link and
//! inline modes, both executors; shaded at ShadingRate 0.01, finer than the
//! pixels, so that steps are not smoothed.

use reyes::scene_builder::{build, BuildOptions, RenderJob, RibSource};
use reyes_pipeline::{Exec, RenderSettings, Shading};
use reyes_tests::{render, workspace_root};

/// A 32x4 strip over a plane whose s runs across it (s = (x + 0.5) / 32 at
/// pixel centres) and t up it, shaded by `surface` (a Surface request).
fn strip(surface: &str) -> (String, RenderJob) {
    let shaders = workspace_root().join("tests/shading/shaders");
    let src = format!(
        "Option \"searchpath\" \"shader\" [\"{}:@\"]\nFormat 32 4 1\nPixelSamples 1 1\nPixelFilter \"box\" 1 1\n\
         Hider \"hidden\" \"jitter\" [0]\nProjection \"orthographic\"\nScreenWindow 0 1 0 0.125\n\
         Translate 0 0 5\nWorldBegin\nShadingRate 0.01\n{surface}\n\
         Patch \"bilinear\" \"P\" [-0.1 -0.1 0  1.1 -0.1 0  -0.1 0.3 0  1.1 0.3 0] \
         \"st\" [-0.1 0  1.1 0  -0.1 1  1.1 1]\nWorldEnd\n",
        shaders.display()
    );
    let built = build(
        &[RibSource::new("compat.rib", &src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))));
    (src, built.job)
}

/// `scene` rendered in each of [`MODES`], with the mode.
fn in_every_mode<'s>(
    what: &'static str,
    scene: &'s reyes_pipeline::Scene,
) -> impl Iterator<Item = (Shading, Exec, reyes_pipeline::Image)> + 's {
    MODES.into_iter().map(move |(shading, exec)| {
        let settings = RenderSettings {
            shading,
            exec,
            ..Default::default()
        };
        (shading, exec, render(what, scene, &settings).image)
    })
}

/// A shader whose every check is a colour channel that is 1 where the
/// check held: white across the strip's middle row in every mode.
fn every_check_holds(what: &'static str, scene: &reyes_pipeline::Scene) {
    for (shading, exec, image) in in_every_mode(what, scene) {
        for x in 0..32 {
            let got = image.pixel(x, 2);
            assert_eq!(
                &got[..3],
                &[1.0, 1.0, 1.0],
                "{shading:?} {exec:?}: pixel {x}: {got:?}"
            );
        }
    }
}

const MODES: [(Shading, Exec); 4] = [
    (Shading::Link, Exec::Megakernel),
    (Shading::Link, Exec::Multipass),
    (Shading::Inline, Exec::Megakernel),
    (Shading::Inline, Exec::Multipass),
];

#[test]
fn expression_defaults_are_evaluated_where_the_rib_gives_none() {
    // t at the centre of pixel row 2: y = 0.046875, t = (y + 0.1) / 0.4
    let t = (0.046875 + 0.1) / 0.4;
    for (given, r, b) in [
        ("", 0.5, 0.25),
        ("\"a\" 0.5", 1.0, 0.5),
        ("\"b\" 0.2", 0.2, 0.25),
    ] {
        let (_, job) = strip(&format!("Surface \"exprdefault\" {given}"));
        assert!(job.warnings.is_empty(), "{:?}", job.warnings);
        for (shading, exec, image) in in_every_mode("exprdefault", &job.scene) {
            for x in [3, 16, 28] {
                let p = image.pixel(x, 2);
                let want = [r, t, b];
                for k in 0..3 {
                    assert!(
                        (p[k] - want[k] as f32).abs() < 2e-3,
                        "{given:?} {shading:?} {exec:?}: pixel {x} is {p:?}, expected {want:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_uniform_counter_under_a_varying_loop_counts_per_point() {
    let (src, job) = strip("Surface \"octaves\"");
    let warnings: Vec<String> = job.warnings.iter().map(|w| w.render(Some(&src))).collect();
    assert!(
        !warnings.is_empty()
            && warnings
                .iter()
                .all(|w| w.contains("is assigned under a varying condition")),
        "{warnings:?}"
    );
    for (shading, exec, image) in in_every_mode("octaves", &job.scene) {
        for x in 0..32 {
            let s = (x as f64 + 0.5) / 32.0;
            let want = ((8.0 * s).ceil() / 8.0) as f32;
            let got = image.pixel(x, 2)[0];
            assert!(
                (got - want).abs() < 1.5 / 255.0,
                "{shading:?} {exec:?}: pixel {x} (s = {s}) counts {got}, expected {want}"
            );
        }
    }
}

/// `gather` compiles to its fallback (no ray hits: the `else` statement
/// runs once per sample, the hit statement never), with one warning.
#[test]
fn gather_runs_its_else_statement_once_per_sample() {
    let (src, job) = strip("Surface \"gathermiss\"");
    let warnings: Vec<String> = job.warnings.iter().map(|w| w.render(Some(&src))).collect();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("gather() is not supported"),
        "{warnings:?}"
    );
    for (shading, exec, image) in in_every_mode("gather", &job.scene) {
        for x in 0..32 {
            let s = (x as f64 + 0.5) / 32.0;
            let want = ((8.0 * s).ceil() / 8.0) as f32;
            let got = image.pixel(x, 2);
            assert!(
                (got[0] - want).abs() < 1.5 / 255.0 && got[1] == 0.0,
                "{shading:?} {exec:?}: pixel {x} (s = {s}): {got:?}, expected {want} misses, no hit"
            );
        }
    }
}

/// option(), rendererinfo() and textureinfo() answer what the RISpec's
/// table names (`tests/shading/shaders/lookups.sl` colours each answer),
/// into float arrays too; unknown names and missing files fail.
#[test]
fn option_rendererinfo_and_textureinfo_answer() {
    let map = workspace_root().join("tests/shading/stdlib/textures/checker.tif");
    let (src, job) = strip(&format!(
        "Surface \"lookups\" \"map\" \"{}\" \"size\" 64",
        map.display()
    ));
    // the missing texture it asks about is what textureinfo() finds out,
    // no fault: nothing is said
    let warnings: Vec<String> = job.warnings.iter().map(|w| w.render(Some(&src))).collect();
    assert!(warnings.is_empty(), "{warnings:?}");
    every_check_holds("lookups", &job.scene);
}

/// Message passing (`tests/shading/shaders/msg*.sl`): a surface reads the
/// displacement's output, two lights' parameters (one has the name, one
/// does not) and the output of the one that has it, which read the
/// surface's `Kd`; the atmosphere's parameter before it runs; and the
/// atmosphere reads the surface's output. Every check is a colour
/// channel, 1 where it held.
#[test]
fn message_passing_reads_the_other_shaders_values() {
    let (src, job) = strip(
        "LightSource \"msglight\" 1 \"__nonspecular\" 0.25\nLightSource \"distantlight\" 2\n\
         Atmosphere \"msgatmo\" \"density\" 0.7\nDisplacement \"msgdisp\"\n\
         Surface \"msgsurf\" \"Kd\" 0.6 \"density\" 0.3 \"atmodensity\" 0.7",
    );
    let warnings: Vec<String> = job.warnings.iter().map(|w| w.render(Some(&src))).collect();
    assert!(warnings.is_empty(), "{warnings:?}");
    every_check_holds("messages", &job.scene);
}

/// `attribute()` finds the primitive's attributes under the RISpec's names
/// (`tests/shading/shaders/attrs.sl`: every check a colour channel, 1
/// where it held): `Attribute` values of each type, points from object
/// space, the standard names, and nothing for a name never given or a
/// variable of the wrong type.
#[test]
fn attribute_finds_the_primitives_attributes() {
    let (src, job) = strip(
        "Sides 1\nAttribute \"identifier\" \"name\" \"strip\"\n\
         Attribute \"user\" \"float weight\" 0.25 \"color tint\" [0.1 0.2 0.3] \"float[2] pair\" [1 2]\n\
         Translate 0 0 1\nScale 2 2 2\n\
         Attribute \"user\" \"point where\" [1 2 3]\n\
         Surface \"attrs\"",
    );
    let warnings: Vec<String> = job.warnings.iter().map(|w| w.render(Some(&src))).collect();
    assert!(warnings.is_empty(), "{warnings:?}");
    every_check_holds("attributes", &job.scene);
}

/// `random()` stored in a uniform variable is one number per grid, in a
/// varying one one per point (`tests/shading/shaders/gridrandom.sl`): at
/// ShadingRate 0.25 a grid covers about 5x5 pixels of the 32x4 strip, so
/// the pixels show nearly as many greens as there are pixels but only as
/// many reds as grids (18 when this was written), and more than a few.
#[test]
fn random_in_a_uniform_variable_is_one_number_per_grid() {
    let (src, job) = strip("ShadingRate 0.25\nSurface \"gridrandom\"");
    let warnings: Vec<String> = job.warnings.iter().map(|w| w.render(Some(&src))).collect();
    assert!(warnings.is_empty(), "{warnings:?}");
    for (shading, exec, image) in in_every_mode("gridrandom", &job.scene) {
        let distinct = |k: usize| {
            let mut v: Vec<u32> = (0..4)
                .flat_map(|y| (0..32).map(move |x| (x, y)))
                .map(|(x, y)| image.pixel(x, y)[k].to_bits())
                .collect();
            v.sort_unstable();
            v.dedup();
            v.len()
        };
        let (reds, greens) = (distinct(0), distinct(1));
        assert!(
            reds >= 4 && reds * 4 <= greens && greens >= 100,
            "{shading:?} {exec:?}: {reds} reds, {greens} greens"
        );
    }
}

/// A light loop in a function that declares the light's `L` and `Cl`
/// `extern` (Advanced RenderMan's `LocIllum*` helpers) sees the light of
/// each iteration, as the loop written in the shader does
/// (`tests/shading/shaders/externlight.sl`); it saw the unset globals,
/// a black image, before.
#[test]
fn extern_light_globals_in_a_function_light_loop_are_the_lights() {
    let light = "LightSource \"distantlight\" 1 \"from\" [0 0 0] \"to\" [0.3 0.2 1]\n";
    let render_with = |inline: u32| {
        let (src, job) = strip(&format!(
            "{light}Surface \"externlight\" \"inline\" {inline}"
        ));
        let warnings: Vec<String> = job.warnings.iter().map(|w| w.render(Some(&src))).collect();
        assert!(warnings.is_empty(), "{warnings:?}");
        in_every_mode("externlight", &job.scene)
            .map(|(_, _, image)| image)
            .collect::<Vec<_>>()
    };
    let (function, inline) = (render_with(0), render_with(1));
    for (f, i) in function.iter().zip(&inline) {
        assert_eq!(f.rgba, i.rgba);
        // lit: the light falls on the strip at about 17 degrees
        let p = f.pixel(16, 2);
        assert!(p[0] > 0.9 && p[0] < 1.0, "{p:?}");
    }
}

/// The standard headers are on the default include path: a shader using
/// `noises.h`, `patterns.h` and `material.h` compiles and draws its
/// antialiased stripes (`tests/shading/shaders/headers.sl`), a noise that
/// varies and the matte material under the ambient light.
#[test]
fn the_standard_headers_are_found_and_work() {
    let (src, job) = strip("LightSource \"ambientlight\" 1 \"intensity\" 0.5\nSurface \"headers\"");
    let warnings: Vec<String> = job.warnings.iter().map(|w| w.render(Some(&src))).collect();
    assert!(warnings.is_empty(), "{warnings:?}");
    let image = render("headers", &job.scene, &RenderSettings::default()).image;
    // four periods over 32 pixels: pixels 0..3 are the first half of the
    // first period (0), 4..7 its second half (1)
    for x in 0..32 {
        let red = image.pixel(x, 2)[0];
        let inside = x % 8;
        if inside == 1 || inside == 2 {
            assert!(red < 0.05, "pixel {x}: {red} between the stripes");
        }
        if inside == 5 || inside == 6 {
            assert!(red > 0.95, "pixel {x}: {red} on a stripe");
        }
    }
    for x in 0..32 {
        let blue = image.pixel(x, 2)[2];
        assert!(
            (blue - 0.5).abs() < 0.01,
            "pixel {x}: matte {blue} under ambient 0.5"
        );
    }
    let greens: Vec<f32> = (0..32).map(|x| image.pixel(x, 2)[1]).collect();
    let (lo, hi) = greens
        .iter()
        .fold((1.0f32, 0.0f32), |(a, b), &g| (a.min(g), b.max(g)));
    assert!(
        hi - lo > 0.1 && lo >= 0.0 && hi <= 1.0,
        "fBm varies: {lo}..{hi}"
    );
}
