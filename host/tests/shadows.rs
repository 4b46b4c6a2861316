//! Shadow maps as a user makes them, through `reyes render` on the GPU
//! (lavapipe in CI): a depth pass from the light (`Display "spot.z"
//! "zfile" "z"`), `MakeShadow`, then a beauty pass whose `shadowspot`
//! reads the map. The shadow a square occluder casts on the ground from a
//! point light is known exactly, so the rendered one is checked against
//! it in pixels; a `shadow` display writes the same map directly; blur
//! widens the penumbra by what it should; bias moves the test.

mod common;

use common::temp_dir;
use reyes::output::read_image;
use reyes_pipeline::Image;
use std::path::Path;
use std::process::{Command, Output};

fn reyes_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_reyes"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run reyes")
}

/// The light: a spot at (0, 0, 6) looking down at the ground (z = 0).
const LIGHT_HEIGHT: f64 = 6.0;
/// The occluder: a square at z = 2 over x in [0.1, 0.9], y in [-0.6, 0.2].
const OCCLUDER: [f64; 4] = [0.1, 0.9, -0.6, 0.2];
const OCCLUDER_HEIGHT: f64 = 2.0;
/// The beauty camera: orthographic, looking down at [-2, 2]², 128 pixels.
const SIZE: usize = 128;

const GROUND: &str = "Polygon \"P\" [-2 -2 0  2 -2 0  2 2 0  -2 2 0]\n";

fn occluder() -> String {
    let [x0, x1, y0, y1] = OCCLUDER;
    let z = OCCLUDER_HEIGHT;
    format!("Polygon \"P\" [{x0} {y0} {z}  {x1} {y0} {z}  {x1} {y1} {z}  {x0} {y1} {z}]\n")
}

/// The depth pass: `display` is its Display line.
fn depth_pass(display: &str) -> String {
    format!(
        "FrameBegin 1\n{display}\nFormat 256 256 1\nPixelSamples 1 1\nHider \"hidden\" \"jitter\" 0\n\
         Projection \"perspective\" \"fov\" 40\nScale 1 1 -1\nTranslate 0 0 -{LIGHT_HEIGHT}\n\
         WorldBegin\nSurface \"constant\"\n{}{GROUND}WorldEnd\nFrameEnd\n",
        occluder()
    )
}

/// The beauty pass, its shadowspot reading `map` ("" for none) with
/// `lookup` (the light's samples/blur/bias parameters).
fn beauty_pass(map: &str, lookup: &str) -> String {
    format!(
        "FrameBegin 2\nDisplay \"beauty.tif\" \"file\" \"rgba\"\nFormat {SIZE} {SIZE} 1\nPixelSamples 2 2\n\
         PixelFilter \"box\" 1 1\nQuantize \"rgba\" 0 0 0 0\nProjection \"orthographic\"\nScreenWindow -2 2 -2 2\n\
         Scale 1 1 -1\nTranslate 0 0 -10\nWorldBegin\n\
         LightSource \"shadowspot\" 1 \"intensity\" 36 \"from\" [0 0 {LIGHT_HEIGHT}] \"to\" [0 0 0] \"coneangle\" 0.8 \"shadowname\" \"{map}\" {lookup}\n\
         Surface \"matte\" \"Ka\" 0 \"Kd\" 1\n{GROUND}WorldEnd\nFrameEnd\n"
    )
}

/// Renders `rib` in `dir`, returning the beauty image.
fn render(dir: &Path, rib: &str) -> Image {
    std::fs::write(dir.join("shadow.rib"), rib).unwrap();
    let o = reyes_in(dir, &["render", "shadow.rib"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(!err.contains("error"), "{err}");
    read_image(&dir.join("beauty.tif")).unwrap()
}

/// The fraction of each pixel's light the shadow takes (1 - shadowed /
/// unshadowed, red channel), row-major.
fn shadow_fraction(shadowed: &Image, lit: &Image) -> Vec<f64> {
    (0..SIZE * SIZE)
        .map(|i| {
            let (s, l) = (shadowed.rgba[4 * i] as f64, lit.rgba[4 * i] as f64);
            assert!(l > 0.1, "pixel {i} unlit without shadows: {l}");
            1.0 - s / l
        })
        .collect()
}

/// The shadow on the ground: the occluder moved away from the light by
/// height / (height - occluder height).
fn exact_shadow() -> [f64; 4] {
    let k = LIGHT_HEIGHT / (LIGHT_HEIGHT - OCCLUDER_HEIGHT);
    OCCLUDER.map(|v| v * k)
}

/// Pixel (i, j)'s centre on the ground.
fn ground(i: usize, j: usize) -> [f64; 2] {
    let px = 4.0 / SIZE as f64;
    [(i as f64 + 0.5) * px - 2.0, 2.0 - (j as f64 + 0.5) * px]
}

/// How far (in pixels) pixel (i, j) is inside (+) or outside (-) the exact
/// shadow.
fn inside_by(i: usize, j: usize) -> f64 {
    let [x0, x1, y0, y1] = exact_shadow();
    let [x, y] = ground(i, j);
    let d = (x - x0).min(x1 - x).min(y - y0).min(y1 - y);
    d * SIZE as f64 / 4.0
}

#[test]
fn a_two_pass_file_shadows_the_ground_where_the_occluder_hides_the_light() {
    let dir = temp_dir("shadows-two-pass");
    let lit = render(&dir, &beauty_pass("", ""));
    let passes = format!(
        "{}MakeShadow \"spot.z\" \"spot.shd\"\n{}",
        depth_pass("Display \"spot.z\" \"zfile\" \"z\""),
        beauty_pass("spot.shd", "\"samples\" 16")
    );
    let shadowed = render(&dir, &passes);
    let f = shadow_fraction(&shadowed, &lit);
    let (mut wrong, mut band, mut inside) = (0, 0, 0);
    for j in 0..SIZE {
        for i in 0..SIZE {
            let d = inside_by(i, j);
            let v = f[j * SIZE + i];
            inside += (d > 0.0) as usize;
            if d.abs() < 1.5 {
                band += 1;
            } else if (v > 0.5) != (d > 0.0)
                || (d.abs() > 3.0 && (v - (d > 0.0) as u8 as f64).abs() > 0.02)
            {
                wrong += 1;
            }
        }
    }
    eprintln!("{inside} pixels in the exact shadow, {band} within 1.5 px of its edge, {wrong} wrong elsewhere");
    assert!(inside > 1000, "{inside}");
    assert_eq!(
        wrong, 0,
        "pixels away from the shadow's edge on the wrong side"
    );
    // the map is a zfile; MakeShadow made a shadow TIFF from it
    let z = std::fs::read(dir.join("spot.z")).unwrap();
    assert!(reyes::shadow_map::is_zfile(&z));
    let map = reyes::shadow_map::read_depth_map(&dir.join("spot.shd")).unwrap();
    assert_eq!((map.width, map.height), (256, 256));
    // the ground's depth from the light is its height (at the centre),
    // the occluder's 4 (over the occluder's middle)
    let centre = map.depths[128 * 256 + 128];
    assert!((centre - LIGHT_HEIGHT as f32).abs() < 1e-4, "{centre}");
    let pixel = |x: f64, y: f64| {
        // the light's screen: x/z, y/z over tan(20°), rows top first
        let t = 20f64.to_radians().tan();
        let (sx, sy) = (x / 4.0 / t, y / 4.0 / t);
        let (i, j) = ((sx + 1.0) / 2.0 * 256.0, (1.0 - sy) / 2.0 * 256.0);
        map.depths[j as usize * 256 + i as usize]
    };
    let over = pixel(
        (OCCLUDER[0] + OCCLUDER[1]) / 2.0,
        (OCCLUDER[2] + OCCLUDER[3]) / 2.0,
    );
    assert!((over - 4.0).abs() < 1e-4, "{over}");

    // A `shadow` display writes the same map directly: the same image.
    let direct = format!(
        "{}{}",
        depth_pass("Display \"spot.shd\" \"shadow\" \"z\""),
        beauty_pass("spot.shd", "\"samples\" 16")
    );
    std::fs::remove_file(dir.join("spot.shd")).unwrap();
    let again = render(&dir, &direct);
    assert_eq!(
        again.rgba, shadowed.rgba,
        "a shadow display and MakeShadow differ"
    );

    // with -o the one image goes there, unnumbered; the map where the RIB
    // names it
    std::fs::remove_file(dir.join("spot.shd")).unwrap();
    let o = reyes_in(&dir, &["render", "shadow.rib", "-o", "out.tif"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.join("out.tif").is_file() && dir.join("spot.shd").is_file());

    // a picture where a shadow map belongs: said, and unshadowed
    let mut picture = Image::new(4, 4);
    picture.rgba.fill(0.5);
    reyes::output::write_image(&dir.join("picture.png"), &picture, "rgba", false).unwrap();
    std::fs::write(dir.join("picture.rib"), beauty_pass("picture.png", "")).unwrap();
    let o = reyes_in(&dir, &["render", "picture.rib"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("calls shadow() on \"picture.png\", which is an image, not a shadow map"),
        "{err}"
    );
    let unshadowed = read_image(&dir.join("beauty.tif")).unwrap();
    assert_eq!(unshadowed.rgba, lit.rgba);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The partly shadowed pixels along row `j` (shadow fraction in 0.05..0.95).
fn penumbra(f: &[f64], j: usize) -> usize {
    (0..SIZE)
        .filter(|&i| (0.05..0.95).contains(&f[j * SIZE + i]))
        .count()
}

#[test]
fn blur_widens_the_penumbra_and_bias_moves_the_test() {
    let dir = temp_dir("shadows-blur-bias");
    let lit = render(&dir, &beauty_pass("", ""));
    let pass = |lookup: &str| {
        let rib = format!(
            "{}{}",
            depth_pass("Display \"spot.shd\" \"shadow\" \"z\""),
            beauty_pass("spot.shd", lookup)
        );
        shadow_fraction(&render(&dir, &rib), &lit)
    };
    // a row through the middle of the shadow, which it crosses twice
    let row = (0..SIZE)
        .find(|&j| (ground(0, j)[1] - (exact_shadow()[2] + exact_shadow()[3]) / 2.0).abs() < 0.02)
        .unwrap();
    let sharp = pass("\"samples\" 16");
    let blur = 0.05;
    let soft = pass(&format!("\"samples\" 64 \"blur\" {blur}"));
    // blur is in the map's (s, t): the map spans 2 h tan(20°) on the ground
    let spread = blur * 2.0 * LIGHT_HEIGHT * 20f64.to_radians().tan();
    let expected = 2.0 * spread * SIZE as f64 / 4.0;
    let (a, b) = (penumbra(&sharp, row), penumbra(&soft, row));
    eprintln!("row {row}: {a} partly shadowed pixels sharp, {b} blurred ({expected:.1} expected)");
    assert!(a <= 6, "{a}");
    assert!(
        (b as f64 - expected).abs() <= 0.25 * expected + 2.0,
        "{b} vs {expected}"
    );
    // the shadow's middle stays dark
    let [x0, x1, ..] = exact_shadow();
    let mid = ((x0 + x1) / 2.0 + 2.0) / 4.0 * SIZE as f64;
    assert!(soft[row * SIZE + mid as usize] > 0.98);
    // a bias past the occluder-to-ground distance (2) lights everything;
    // one short of it changes nothing
    let biased = pass("\"samples\" 16 \"bias\" 2.5");
    assert!(
        biased.iter().all(|&v| v.abs() < 1e-3),
        "bias 2.5 left shadow"
    );
    let short = pass("\"samples\" 16 \"bias\" 1.5");
    assert_eq!(short, sharp);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `Option "shadow" "bias"` is the bias of a `shadow()` call that gives
/// none (a user light: the standard ones pass theirs): past the occluder
/// it lights everything, as the call's own bias does; PRMan's
/// `"bias0"`/`"bias1"` give their middle. Without the option the call is
/// unbiased and the shadow stays.
#[test]
fn the_shadow_bias_option_biases_calls_that_give_none() {
    let dir = temp_dir("shadows-bias-option");
    std::fs::write(
        dir.join("plainshadow.sl"),
        "light plainshadow(float intensity = 1; point from = point \"shader\" (0, 0, 0);\n\
         point to = point \"shader\" (0, 0, 1); float coneangle = 0.8; string shadowname = \"\";)\n\
         {\n    illuminate(from, to - from, coneangle) {\n        Cl = intensity / (L . L);\n\
         \x20       if (shadowname != \"\")\n            Cl *= 1 - shadow(shadowname, Ps);\n    }\n}\n",
    )
    .unwrap();
    let with = |map: &str, option: &str| {
        let beauty = beauty_pass(map, "")
            .replace("LightSource \"shadowspot\"", "LightSource \"plainshadow\"")
            .replace(
                "FrameBegin 2\n",
                &format!("FrameBegin 2\nOption \"searchpath\" \"shader\" [\".:@\"]\n{option}\n"),
            );
        let rib = if map.is_empty() {
            beauty
        } else {
            format!(
                "{}{beauty}",
                depth_pass("Display \"spot.shd\" \"shadow\" \"z\"")
            )
        };
        render(&dir, &rib)
    };
    let lit = with("", "");
    let plain = shadow_fraction(&with("spot.shd", ""), &lit);
    let shadowed = plain.iter().filter(|&&v| v > 0.9).count();
    assert!(shadowed > 100, "{shadowed} shadowed pixels without a bias");
    for option in [
        "Option \"shadow\" \"float bias\" [2.5]",
        "Option \"shadow\" \"float bias0\" [2.4] \"float bias1\" [2.6]",
    ] {
        let f = shadow_fraction(&with("spot.shd", option), &lit);
        assert!(f.iter().all(|&v| v.abs() < 1e-3), "{option} left shadow");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
