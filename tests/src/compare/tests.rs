//! Tests of the image comparison and its diff files.

use super::*;
use reyes::output::read_image;

fn grey(width: u32, height: u32, v: f32) -> Image {
    let mut image = Image::new(width, height);
    for p in image.rgba.chunks_exact_mut(4) {
        p.copy_from_slice(&[v, v, v, 1.0]);
    }
    image
}

#[test]
fn identical_images_match_exactly() {
    let a = grey(4, 3, 0.5);
    let c = compare_images("compare-identical", &a, &a, Tolerance::EXACT).unwrap();
    assert_eq!(
        (c.differing, c.pixels, c.max_difference, c.rmse),
        (0, 12, 0.0, 0.0)
    );
}

#[test]
fn tolerances_allow_small_and_few_differences() {
    let a = grey(10, 10, 0.5);
    let mut b = a.clone();
    b.rgba[0] = 0.52; // pixel (0, 0) off by 0.02
    b.rgba[4 * 55 + 1] = 0.9; // pixel (5, 5) off by 0.4
                              // Channel tolerance 0.05 leaves one differing pixel of 100.
    let c = compare_images("compare-tolerant", &b, &a, Tolerance::new(0.05, 0.01)).unwrap();
    assert_eq!(c.differing, 1);
    assert!((c.max_difference - 0.4).abs() < 1e-6);
    assert!((c.fraction() - 0.01).abs() < 1e-12);
}

#[test]
fn failure_writes_a_red_diff_and_names_it() {
    let name = "compare-failure";
    let a = grey(8, 4, 0.75);
    let mut b = a.clone();
    b.rgba[4 * 9 + 2] = 0.0; // pixel (1, 1), blue channel
    let err = compare_images(name, &b, &a, Tolerance::EXACT).unwrap_err();
    let diff_path = diff_dir().join(format!("{name}.png"));
    assert!(err.contains(&diff_path.display().to_string()), "{err}");
    assert!(err.contains("1 of 32 pixels"), "{err}");
    let diff = read_image(&diff_path).unwrap();
    assert_eq!(diff.pixel(1, 1), [1.0, 0.0, 0.0, 1.0]);
    let dim = diff.pixel(0, 0);
    assert!(dim[0] == dim[2] && dim[0] > 0.2 && dim[0] < 0.3, "{dim:?}");
    let actual = read_image(&diff_dir().join(format!("{name}.actual.png"))).unwrap();
    assert_eq!(actual.pixel(1, 1)[2], 0.0);

    // Once the images match again, the stale diff goes away.
    compare_images(name, &a, &a, Tolerance::EXACT).unwrap();
    assert!(!diff_path.exists());
}

#[test]
fn size_mismatch_and_nan_fail() {
    let a = grey(2, 2, 0.5);
    let err = compare_images(
        "compare-size",
        &grey(2, 3, 0.5),
        &a,
        Tolerance::new(1.0, 1.0),
    );
    assert!(err.unwrap_err().contains("2x3, expected 2x2"));
    let mut nan = a.clone();
    nan.rgba[0] = f32::NAN;
    let err = compare_images("compare-nan", &nan, &a, Tolerance::new(1.0, 0.0)).unwrap_err();
    assert!(err.contains("1 of 4 pixels"), "{err}");
    for path in diff_paths("compare-nan") {
        std::fs::remove_file(path).unwrap();
    }
}
