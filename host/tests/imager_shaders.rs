//! RSL imager shaders as a user runs them (`reyes render`, on the GPU:
//! lavapipe in CI): `Imager "name" ...` with a shader on the searchpath
//! runs over the final pixels, before exposure and quantization, with
//! Ci (premultiplied), Oi and alpha, P (the pixel's raster position) and
//! s, t (its centre), as Aqsis gives them; the pixel's alpha is the
//! shader's alpha, or the mean of its Oi where it sets only that (as Aqsis
//! takes it); derivatives are across neighbouring pixels. Checked against closed
//! forms per pixel, in bands (a frame taller than a workgroup), and a
//! runaway loop ends with a warning, the image written.

mod common;

use common::temp_dir;
use reyes::output::read_image;
use reyes_pipeline::Image;
use std::path::Path;
use std::process::Command;

const SHADERS: &[(&str, &str)] = &[
    (
        "tint.sl",
        "imager tint(color bg = 0; float gain = 1;)\n{\n    Ci = Ci * gain + (1 - alpha) * bg;\n    alpha = 1;\n    Oi = 1;\n}\n",
    ),
    (
        "ramp.sl",
        "imager ramp(float size = 1;)\n{\n    float x = xcomp(P);\n    Ci = color(x / size, Du(x), t / size);\n    alpha = 1;\n}\n",
    ),
    (
        "plate.sl",
        "imager plate(string map = \"\"; float size = 1;)\n{\n    color c = texture(map, xcomp(P) / size, ycomp(P) / size);\n    Ci += (1 - alpha) * c;\n    alpha = 1;\n}\n",
    ),
    (
        "sky.sl",
        "imager sky(color skycolor = 1;)\n{\n    Ci += (1 - Oi) * skycolor;\n    Oi = 1;\n}\n",
    ),
    (
        "spin.sl",
        "imager spin()\n{\n    float k = 0;\n    while (k >= 0) {\n        k += 1;\n    }\n    alpha = 0.5;\n}\n",
    ),
];

/// Renders a `size`² frame whose left half is covered by a white matte
/// square (constant, so Ci = 1 there), through `imager`; returns the
/// image and stderr.
fn render(dir: &Path, size: u32, imager: &str) -> (Image, String) {
    for (name, text) in SHADERS {
        std::fs::write(dir.join(name), text).unwrap();
    }
    let rib = format!(
        "Option \"searchpath\" \"shader\" [\".:@\"]\nDisplay \"out.tif\" \"file\" \"rgba\"\n\
         Format {size} {size} 1\nPixelSamples 1 1\nPixelFilter \"box\" 1 1\nQuantize \"rgba\" 0 0 0 0\n\
         Hider \"hidden\" \"jitter\" [0]\nProjection \"orthographic\"\nScreenWindow 0 1 0 1\n{imager}\n\
         Translate 0 0 5\nWorldBegin\nSurface \"constant\"\n\
         Patch \"bilinear\" \"P\" [-1 -1 0  0.5 -1 0  -1 2 0  0.5 2 0]\nWorldEnd\n"
    );
    std::fs::write(dir.join("imager.rib"), rib).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_reyes"))
        .args(["render", "imager.rib"])
        .current_dir(dir)
        .output()
        .expect("run reyes");
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(o.status.success(), "{err}");
    (read_image(&dir.join("out.tif")).unwrap(), err)
}

fn pixel(image: &Image, x: usize, y: usize) -> [f32; 4] {
    let i = (y * image.width as usize + x) * 4;
    image.rgba[i..i + 4].try_into().unwrap()
}

fn close(got: [f32; 4], want: [f32; 4], what: &str) {
    assert!(
        got.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-4),
        "{what}: {got:?}, expected {want:?}"
    );
}

#[test]
fn an_imager_shader_runs_over_the_final_pixels() {
    let dir = temp_dir("imager-tint");
    let (image, err) = render(&dir, 32, "Imager \"tint\" \"bg\" [0 0 1] \"gain\" 0.5");
    assert!(!err.contains("warning"), "{err}");
    for y in 0..32 {
        for x in 0..32 {
            // x < 16 is covered (Ci = 1, alpha = 1), the rest empty
            let want = if x < 16 {
                [0.5, 0.5, 0.5, 1.0]
            } else {
                [0.0, 0.0, 1.0, 1.0]
            };
            close(pixel(&image, x, y), want, &format!("pixel {x} {y}"));
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn imager_p_is_the_raster_position_and_du_spans_one_pixel() {
    let dir = temp_dir("imager-ramp");
    // 40 rows: three rows of 16x16 workgroups, the last one partial
    let (image, _) = render(&dir, 40, "Imager \"ramp\" \"size\" 40");
    for y in [0usize, 15, 16, 39] {
        for x in [0usize, 1, 17, 39] {
            let want = [x as f32 / 40.0, 1.0, (y as f32 + 0.5) / 40.0, 1.0];
            close(pixel(&image, x, y), want, &format!("pixel {x} {y}"));
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An imager that sets only Oi (Aqsis's `fakesky`, `bluescreen`) gives
/// the pixels the mean of its Oi as their alpha.
#[test]
fn an_imager_that_sets_only_oi_gives_its_mean_as_alpha() {
    let dir = temp_dir("imager-sky");
    let (image, _) = render(&dir, 16, "Imager \"sky\" \"skycolor\" [0.2 0.4 0.6]");
    close(pixel(&image, 12, 3), [0.2, 0.4, 0.6, 1.0], "background");
    close(pixel(&image, 3, 3), [1.0, 1.0, 1.0, 1.0], "covered");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An imager's texture lookups read the texture it names (a background
/// plate behind what was rendered): a 4x4-texel map of 2x2 blocks, red,
/// green / blue, white, seen through the uncovered right half.
#[test]
fn an_imager_looks_up_its_textures() {
    let dir = temp_dir("imager-plate");
    let blocks = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 1.0, 1.0],
    ];
    let texels = (0..16)
        .flat_map(|i| blocks[(i / 8) * 2 + (i % 4) / 2])
        .collect();
    let map = reyes_pipeline::Texture {
        name: "plate.tif".into(),
        width: 4,
        height: 4,
        channels: 3,
        texels,
        shadow: None,
    };
    reyes::texture_file::write_texture(&dir.join("plate.tif"), &map).unwrap();
    let (image, err) = render(
        &dir,
        32,
        "Imager \"plate\" \"map\" \"plate.tif\" \"size\" 32",
    );
    assert!(!err.contains("warning"), "{err}");
    close(pixel(&image, 24, 8), [0.0, 1.0, 0.0, 1.0], "top right");
    close(pixel(&image, 24, 24), [1.0, 1.0, 1.0, 1.0], "bottom right");
    close(pixel(&image, 4, 24), [1.0, 1.0, 1.0, 1.0], "covered");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_runaway_imager_loop_is_cut_with_a_warning() {
    let dir = temp_dir("imager-spin");
    let (image, err) = render(&dir, 16, "Imager \"spin\"");
    assert!(
        err.contains("imager shader \"spin\"") && err.contains("spin.sl:4:"),
        "{err}"
    );
    // the shader still ends, for every pixel
    close(pixel(&image, 3, 3), [1.0, 1.0, 1.0, 0.5], "covered pixel");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A frame taller than one band (the image is cut into bands of rows that
/// fit a storage binding) gives what one band gives.
#[test]
fn bands_of_rows_give_the_whole_image() {
    use reyes::output::imaging::Imager;
    use reyes::scene_builder::{build, BuildOptions, RibSource};
    let dir = temp_dir("imager-bands");
    for (name, text) in SHADERS {
        std::fs::write(dir.join(name), text).unwrap();
    }
    let src = format!(
        "Option \"searchpath\" \"shader\" [\"{}:@\"]\nFormat 20 50 1\nImager \"ramp\" \"size\" 50\nWorldBegin\nWorldEnd\n",
        dir.display()
    );
    let job = build(
        &[RibSource::new("bands.rib", &src)],
        &BuildOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{}", e.render(Some(&src))))
    .job;
    let Some(Imager::Shader(program)) = &job.imager else {
        panic!("no imager program: {:?}", job.warnings);
    };
    let mut renderer = reyes_pipeline::Renderer::new().expect("a Vulkan adapter");
    let blank = Image::new(20, 50);
    let (mut whole, mut banded) = (blank.clone(), blank);
    renderer
        .run_imager(&job.scene, program, &mut whole)
        .unwrap();
    renderer
        .run_imager_in_bands(&job.scene, program, &mut banded, 16)
        .unwrap();
    assert_eq!(whole.rgba, banded.rgba);
    close(
        pixel(&banded, 7, 41),
        [7.0 / 50.0, 1.0, 41.5 / 50.0, 1.0],
        "pixel 7 41",
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
