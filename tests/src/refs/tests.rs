//! Tests of reference checking (against a scratch folder, never the
//! checked-in `tests/refs/`) and of downsampling.

use super::*;

fn gradient(width: u32, height: u32) -> Image {
    let mut image = Image::new(width, height);
    for (i, p) in image.rgba.chunks_exact_mut(4).enumerate() {
        let a = (i % 5) as f32 / 4.0;
        // Premultiplied colour with a value no 8-bit level hits exactly.
        p.copy_from_slice(&[0.333 * a, 0.61 * a, a / 7.0, a]);
    }
    image
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("reyes-refs-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn missing_reference_names_the_fix() {
    let dir = scratch("missing");
    let err = check_ref_in(&dir, false, "nothing", &gradient(3, 3), Tolerance::EXACT);
    assert!(err.unwrap_err().contains("UPDATE_REFS=1"));
}

#[test]
fn update_then_check_matches_exactly() {
    let dir = scratch("update");
    let image = gradient(16, 8);
    check_ref_in(&dir, true, "grad", &image, Tolerance::EXACT).unwrap();
    assert!(dir.join("grad.png").is_file());
    // The unchanged render matches bit for bit despite the 8-bit storage.
    let c = check_ref_in(&dir, false, "grad", &image, Tolerance::EXACT).unwrap();
    assert_eq!(c.differing, 0);
    // A changed one does not.
    let mut changed = image.clone();
    changed.rgba[4 * 7..4 * 8].copy_from_slice(&[1.0; 4]);
    let err = check_ref_in(&dir, false, "grad", &changed, Tolerance::EXACT).unwrap_err();
    assert!(err.contains("1 of 128 pixels"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
    let _ = std::fs::remove_file(diff_dir().join("grad.png"));
}

#[test]
fn references_stay_small() {
    let dir = scratch("big");
    let err = check_ref_in(&dir, true, "big", &Image::new(640, 480), Tolerance::EXACT);
    assert!(err.unwrap_err().contains("too big"));
    assert!(!dir.exists());
}

#[test]
fn downsample_averages_blocks() {
    let mut image = Image::new(5, 4);
    for (i, v) in image.rgba.iter_mut().enumerate() {
        *v = (i / 4) as f32; // pixel index in every channel
    }
    let small = downsample(&image, 2);
    assert_eq!((small.width, small.height), (2, 2));
    // Top-left block: pixels 0, 1, 5, 6. The fifth column is dropped.
    assert_eq!(small.pixel(0, 0), [3.0; 4]);
    assert_eq!(small.pixel(1, 1), [(12 + 13 + 17 + 18) as f32 / 4.0; 4]);
    assert_eq!(downsample(&image, 1), image);
}
