//! Numbers for comparing renders: mask overlap, alpha masks, RMSE and
//! counts of differing pixels.
//!
//! Comparing two things of different sizes is a bug in the test, not a
//! measurement, so these panic on a size mismatch instead of returning a
//! number that would hide it.

use crate::image::Image;

/// Intersection over union of two coverage masks: 1 when they agree
/// exactly, including when both are empty (nothing to disagree about).
///
/// # Panics
/// If the masks differ in length.
pub fn iou(a: &[bool], b: &[bool]) -> f64 {
    assert_eq!(a.len(), b.len(), "iou of masks of different sizes");
    let (mut both, mut either) = (0usize, 0usize);
    for (&x, &y) in a.iter().zip(b) {
        both += usize::from(x && y);
        either += usize::from(x || y);
    }
    if either == 0 {
        1.0
    } else {
        both as f64 / either as f64
    }
}

/// How many entries two masks disagree on.
///
/// # Panics
/// If the masks differ in length.
pub fn mask_differences(a: &[bool], b: &[bool]) -> usize {
    assert_eq!(a.len(), b.len(), "comparing masks of different sizes");
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}

/// The pixels whose alpha exceeds `threshold`, rows top to bottom (the
/// layout of [`crate::cpu::raster::Coverage::mask`]).
pub fn alpha_mask(image: &Image, threshold: f32) -> Vec<bool> {
    image
        .rgba
        .chunks_exact(4)
        .map(|p| p[3] > threshold)
        .collect()
}

/// A mask as an opaque white-on-black image, for writing it out.
///
/// # Panics
/// If `mask` is not `width * height` long.
pub fn mask_image(mask: &[bool], width: u32, height: u32) -> Image {
    assert_eq!(mask.len(), width as usize * height as usize, "mask size");
    let mut image = Image::new(width, height);
    for (pixel, &m) in image.rgba.chunks_exact_mut(4).zip(mask) {
        let v = if m { 1.0 } else { 0.0 };
        pixel.copy_from_slice(&[v, v, v, 1.0]);
    }
    image
}

fn assert_same_size(a: &Image, b: &Image) {
    assert!(
        a.width == b.width && a.height == b.height,
        "comparing a {}x{} image with a {}x{} one",
        a.width,
        a.height,
        b.width,
        b.height
    );
}

/// Root-mean-square difference over every channel (RGBA) of every pixel.
///
/// # Panics
/// If the images differ in size.
pub fn rmse(a: &Image, b: &Image) -> f64 {
    rmse_channels(a, b, 4)
}

/// Root-mean-square difference over the colour channels only, for images
/// whose alpha is not of interest (or not written, as with "rgb" output).
///
/// # Panics
/// If the images differ in size.
pub fn rmse_rgb(a: &Image, b: &Image) -> f64 {
    rmse_channels(a, b, 3)
}

fn rmse_channels(a: &Image, b: &Image, channels: usize) -> f64 {
    assert_same_size(a, b);
    let mut sum = 0.0f64;
    for (p, q) in a.rgba.chunks_exact(4).zip(b.rgba.chunks_exact(4)) {
        for c in 0..channels {
            let d = f64::from(p[c]) - f64::from(q[c]);
            sum += d * d;
        }
    }
    let n = (a.rgba.len() / 4 * channels).max(1);
    (sum / n as f64).sqrt()
}

/// Whether any channel of two pixels differs by more than `tolerance`.
pub fn pixels_differ(p: [f32; 4], q: [f32; 4], tolerance: f32) -> bool {
    // A NaN on either side counts as a difference (it is not <= anything).
    p.iter().zip(&q).any(|(x, y)| {
        let d = (x - y).abs();
        d.is_nan() || d > tolerance
    })
}

/// How many pixels have some channel differing by more than `tolerance`.
///
/// # Panics
/// If the images differ in size.
pub fn count_differing(a: &Image, b: &Image, tolerance: f32) -> usize {
    assert_same_size(a, b);
    (0..a.height)
        .flat_map(|y| (0..a.width).map(move |x| (x, y)))
        .filter(|&(x, y)| pixels_differ(a.pixel(x, y), b.pixel(x, y), tolerance))
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(pixels: &[[f32; 4]], width: u32) -> Image {
        Image {
            width,
            height: pixels.len() as u32 / width,
            rgba: pixels.concat(),
        }
    }

    #[test]
    fn iou_counts_overlap() {
        assert_eq!(
            iou(&[true, true, false, false], &[true, false, true, false]),
            1.0 / 3.0
        );
        assert_eq!(iou(&[false; 3], &[false; 3]), 1.0);
        assert_eq!(iou(&[true, false], &[false, true]), 0.0);
        assert_eq!(
            mask_differences(&[true, true, false], &[true, false, true]),
            2
        );
    }

    #[test]
    #[should_panic(expected = "different sizes")]
    fn iou_rejects_size_mismatch() {
        iou(&[true], &[true, false]);
    }

    #[test]
    fn alpha_mask_thresholds() {
        let img = image(
            &[
                [0.0, 0.0, 0.0, 0.0],
                [0.1, 0.1, 0.1, 0.5],
                [1.0; 4],
                [0.0, 0.0, 0.0, 0.2],
            ],
            2,
        );
        assert_eq!(alpha_mask(&img, 0.2), vec![false, true, true, false]);
        let m = mask_image(&[true, false], 2, 1);
        assert_eq!(m.pixel(0, 0), [1.0; 4]);
        assert_eq!(m.pixel(1, 0), [0.0, 0.0, 0.0, 1.0]);
    }

    #[test]
    fn rmse_and_differing_counts() {
        let a = image(&[[0.0; 4], [1.0; 4]], 2);
        let b = image(&[[0.0, 0.0, 0.0, 0.5], [1.0, 1.0, 0.9, 1.0]], 2);
        // Squared errors 0.25 and 0.01 over 8 channels; 0.01 over 6 for rgb.
        assert!((rmse(&a, &b) - (0.26f64 / 8.0).sqrt()).abs() < 1e-7);
        assert!((rmse_rgb(&a, &b) - (0.01f64 / 6.0).sqrt()).abs() < 1e-7);
        assert_eq!(rmse(&a, &a), 0.0);
        assert_eq!(count_differing(&a, &b, 0.05), 2);
        assert_eq!(count_differing(&a, &b, 0.2), 1);
        assert_eq!(count_differing(&a, &b, 0.5), 0);
        assert!(pixels_differ([f32::NAN; 4], [0.0; 4], 1.0));
    }
}
